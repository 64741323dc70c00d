// node-ar-drone (the npm package `ar-drone`, 0.3.3) flying a dronecine emulator, driven by
// tests/interop/ardrone_interop_test.cpp. Usage:
//   node ardrone_client.js fly AT_PORT NAVDATA_PORT NAVDATA_LOG   (the flight below)
//   node ardrone_client.js parse FILE                             (the package's parser on FILE)
// Talks to 127.0.0.1 only. Progress goes to stdout as "EVENT <name>" lines, which the test
// answers (it cuts the emulator's radio on "radio_off"); every navdata object the client
// parsed goes to NAVDATA_LOG, one JSON object a line.
'use strict';
const fs = require('fs');
const arDrone = require('ar-drone');

const mode = process.argv[2];
if (mode === 'parse') {
  const parse = require('ar-drone/lib/navdata/parseNavdata');
  process.stdout.write(JSON.stringify(parse(fs.readFileSync(process.argv[3]))) + '\n');
  process.exit(0);
}

const atPort = Number(process.argv[3]), navPort = Number(process.argv[4]);
const log = fs.openSync(process.argv[5], 'w');
const ip = '127.0.0.1';
const client = new arDrone.Client({
  ip: ip,
  udpControl: new arDrone.UdpControl({ip: ip, port: atPort}),
  udpNavdataStream: new arDrone.UdpNavdataStream({ip: ip, port: navPort}),
});
let last = null;
client.on('navdata', (nd) => {
  last = nd;
  fs.writeSync(log, JSON.stringify(nd) + '\n');
});

const event = (name) => process.stdout.write('EVENT ' + name + '\n');
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
function fail(why) {
  process.stdout.write('FAIL ' + why + '\n');
  process.exit(1);
}
// Resolves when pred(last navdata) holds, fails the run after timeoutMs.
async function until(what, pred, timeoutMs) {
  const end = Date.now() + timeoutMs;
  while (!(last && pred(last))) {
    if (Date.now() > end) fail(what + ' not seen within ' + timeoutMs + ' ms (last: ' +
                               (last && last.demo ? last.demo.controlState : 'no demo') + ')');
    await sleep(10);
  }
}
const state = (s) => (nd) => nd.demo && nd.demo.controlState === s;
const airborne = (nd) => nd.demo && (nd.demo.controlState === 'CTRL_HOVERING' || nd.demo.controlState === 'CTRL_FLYING');

async function move(name, fn, ms) {
  event(name + '_start');
  fn();
  await sleep(ms);
  client.stop();
  event(name + '_end');
  await sleep(300);
}

async function main() {
  client.resume();
  await until('navdata_demo', (nd) => !!nd.demo, 5000);
  event('connected');
  client.ftrim();
  await sleep(400);
  event('takeoff');
  client.takeoff();
  await until('hovering after take-off', state('CTRL_HOVERING'), 10000);
  event('hovering');
  await move('front', () => client.front(0.4), 1000);
  await move('right', () => client.right(0.4), 1000);
  await move('up', () => client.up(0.6), 800);
  await move('clockwise', () => client.clockwise(0.6), 1000);
  // The link drops for 3 s while the client keeps sending (still holding take-off); the drone
  // lands by itself, and stays landed when the radio returns.
  event('radio_off');
  await sleep(3200);
  await until('landed after the link loss', state('CTRL_LANDED'), 6000);
  event('landed_by_itself');
  await sleep(1000);
  if (!state('CTRL_LANDED')(last)) fail('the drone took off again by itself: ' + last.demo.controlState);
  event('still_landed');
  // Recovery: land (clears the take-off bit), then take off again.
  client.land();
  await sleep(300);
  event('takeoff_again');
  client.takeoff();
  await until('airborne after recovery', airborne, 10000);
  event('airborne_again');
  await move('counter_clockwise', () => client.counterClockwise(0.6), 800);
  event('land');
  client.land();
  await until('landed', state('CTRL_LANDED'), 10000);
  event('landed');
  await sleep(200);
  fs.closeSync(log);
  process.exit(0);
}
main().catch((e) => fail(e.stack || String(e)));
