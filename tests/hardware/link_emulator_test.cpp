// The link against the emulator on loopback: real UDP sockets, fake time.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "dronecine_hw/ardrone_emulator.hpp"
#include "dronecine_hw/ardrone_link.hpp"
#include "dronecine_hw/clock.hpp"

using namespace dronecine::hw;

namespace {

constexpr double kDt = 0.01;  // fake-clock step: the host loop at 100 Hz

LinkConfig link_to(const ArDroneEmulator& emu) {
  LinkConfig c;
  c.drone_ip = "127.0.0.1";
  c.local_ip = "127.0.0.1";
  c.at_port = emu.at_port();
  c.navdata_port = emu.navdata_port();
  return c;
}

struct Rig {
  FakeClock clock;
  ArDroneEmulator emu;
  ArDroneLink link;
  bool link_paused = false;
  Rig() : emu(EmulatorConfig{}), link(link_to(emu)) {}
  explicit Rig(EmulatorConfig ec) : emu(ec), link(link_to(emu)) {}
  void step() {
    clock.advance(kDt);
    if (!link_paused) link.tick(clock.now());
    emu.tick(clock.now());
  }
  // Steps until pred() holds; false if it did not within `seconds` of fake time.
  bool run_until(const std::function<bool()>& pred, double seconds) {
    const int steps = static_cast<int>(seconds / kDt);
    for (int i = 0; i < steps; ++i) {
      if (pred()) return true;
      step();
    }
    return pred();
  }
  void run_for(double seconds) {
    run_until([] { return false; }, seconds);
  }
  bool connect() {
    link.connect(clock.now());
    return run_until([&] { return link.state() == LinkState::Landed; }, 3.0);
  }
};

}  // namespace

TEST(LinkEmulator, HandshakeConfiguresNavdataDemoWithAck) {
  Rig r;
  ASSERT_TRUE(r.connect()) << to_string(r.link.state()) << ": " << r.link.last_error();
  EXPECT_TRUE(r.emu.demo_mode());
  EXPECT_GE(r.emu.stats().triggers, 1);
  EXPECT_GE(r.emu.stats().ctrl_acks, 1);
  EXPECT_FALSE(r.emu.state_bits() & navdata::kCommandAck);
  EXPECT_TRUE(r.link.telemetry().valid);
  EXPECT_EQ(r.link.telemetry().control, navdata::ControlState::Landed);
  // CONFIG_IDS immediately precedes the CONFIG it qualifies.
  const auto& log = r.emu.log();
  bool saw_config = false;
  for (std::size_t i = 0; i < log.size(); ++i)
    if (log[i].command.name == "CONFIG") {
      saw_config = true;
      ASSERT_GT(i, 0u);
      EXPECT_EQ(log[i - 1].command.name, "CONFIG_IDS");
      EXPECT_EQ(log[i].command.args[0], "general:navdata_demo");
    }
  EXPECT_TRUE(saw_config);
}

TEST(LinkEmulator, FullEmulatedFlightIsCorrectlySequenced) {
  Rig r;
  ASSERT_TRUE(r.connect());
  EXPECT_FALSE(r.link.takeoff()) << "takeoff must need a flat trim first";
  ASSERT_TRUE(r.link.trim());
  r.step();
  EXPECT_TRUE(r.emu.trimmed());
  ASSERT_TRUE(r.link.takeoff()) << r.link.last_error();
  ASSERT_TRUE(r.run_until([&] { return r.link.state() == LinkState::Flying; }, 8.0)) << r.link.last_error();
  EXPECT_NEAR(r.link.telemetry().altitude_m, 1.0, 0.1);
  const double y0 = r.emu.truth().position.y();
  r.link.move({0, -0.5, 0, 0});  // pitch forward (nose down) -> along +Y at yaw 0
  r.run_for(1.5);
  EXPECT_GT(r.emu.truth().position.y(), y0 + 0.2);
  EXPECT_EQ(r.emu.control_state(), navdata::ControlState::Flying);
  r.link.move({0, 0, 0.8, 0});  // climb
  const double z0 = r.emu.truth().position.z();
  r.run_for(1.0);
  EXPECT_GT(r.emu.truth().position.z(), z0 + 0.3);
  EXPECT_NEAR(r.link.telemetry().altitude_m, r.emu.truth().position.z(), 0.1);
  r.link.hover();
  r.run_for(0.5);
  EXPECT_EQ(r.emu.control_state(), navdata::ControlState::Hovering);
  ASSERT_TRUE(r.link.land());
  ASSERT_TRUE(r.run_until([&] { return r.link.state() == LinkState::Landed; }, 10.0)) << to_string(r.link.state());
  EXPECT_TRUE(r.emu.truth().on_ground);

  // Every command reached the emulator in order, numbered 1, 2, 3, ... with none rejected.
  const auto& log = r.emu.log();
  ASSERT_FALSE(log.empty());
  for (std::size_t i = 0; i < log.size(); ++i) {
    EXPECT_EQ(log[i].command.seq, i + 1) << "at command " << i;
    EXPECT_TRUE(log[i].accepted);
  }
  EXPECT_EQ(r.emu.stats().out_of_sequence, 0);
  EXPECT_EQ(r.emu.stats().malformed, 0);
  EXPECT_EQ(r.link.stats().navdata_corrupt, 0);
  EXPECT_EQ(r.link.stats().late_sends, 0);
  EXPECT_EQ(static_cast<int>(log.size()), r.link.stats().commands_sent);
  // Commands flowed at least every 30 ms once configured.
  for (std::size_t i = 1; i < log.size(); ++i) EXPECT_LE(log[i].time - log[i - 1].time, 0.03 + 1e-9);
}

TEST(LinkEmulator, ComWatchdogIsAnsweredWithComwdg) {
  Rig r;
  ASSERT_TRUE(r.connect());
  ASSERT_TRUE(r.link.trim());
  ASSERT_TRUE(r.link.takeoff());
  ASSERT_TRUE(r.run_until([&] { return r.link.state() == LinkState::Flying; }, 8.0));
  r.link.move({0.3, 0, 0, 0});
  r.link_paused = true;  // the host stalls: no commands for 0.4 s
  r.run_for(0.4);
  EXPECT_TRUE(r.emu.state_bits() & navdata::kComWatchdog);
  EXPECT_EQ(r.emu.control_state(), navdata::ControlState::Hovering) << "watchdog must make the drone hover";
  r.link_paused = false;
  ASSERT_TRUE(r.run_until([&] { return !(r.emu.state_bits() & navdata::kComWatchdog); }, 1.0));
  EXPECT_GE(r.link.stats().watchdog_resets, 1);
  EXPECT_GE(r.emu.stats().watchdog_resets, 1);
  r.run_for(0.3);
  EXPECT_EQ(r.emu.control_state(), navdata::ControlState::Flying) << "PCMD obeyed again after AT*COMWDG";
  EXPECT_EQ(r.link.state(), LinkState::Flying);
}

TEST(LinkEmulator, LinkLossLandsAndTheTriggerIsResent) {
  Rig r;
  ASSERT_TRUE(r.connect());
  ASSERT_TRUE(r.link.trim());
  ASSERT_TRUE(r.link.takeoff());
  ASSERT_TRUE(r.run_until([&] { return r.link.state() == LinkState::Flying; }, 8.0));
  const int triggers = r.link.stats().triggers_sent;
  r.emu.set_radio_silent(true);
  r.run_for(0.5);
  EXPECT_EQ(r.link.state(), LinkState::Flying) << "0.5 s of silence is not yet link loss";
  EXPECT_GT(r.link.stats().triggers_sent, triggers) << "trigger re-sent after silence";
  r.run_for(0.6);
  EXPECT_TRUE(r.link.link_lost());
  EXPECT_EQ(r.link.state(), LinkState::Landing);
  EXPECT_NE(r.link.last_error().find("link lost"), std::string::npos);
  // The radio comes back: navdata resumes, the landing the link insisted on is carried out.
  r.emu.set_radio_silent(false);
  ASSERT_TRUE(r.run_until([&] { return r.link.state() == LinkState::Landed; }, 10.0)) << to_string(r.link.state());
  EXPECT_FALSE(r.link.link_lost());
  EXPECT_TRUE(r.emu.truth().on_ground);
}

TEST(LinkEmulator, DroneLandsByItselfWhenCommandsStop) {
  EmulatorConfig ec;
  ec.com_lost_after = 1.0;
  Rig r(ec);
  ASSERT_TRUE(r.connect());
  ASSERT_TRUE(r.link.trim());
  ASSERT_TRUE(r.link.takeoff());
  ASSERT_TRUE(r.run_until([&] { return r.link.state() == LinkState::Flying; }, 8.0));
  r.link_paused = true;
  ASSERT_TRUE(r.run_until([&] { return r.emu.truth().on_ground; }, 6.0));
  EXPECT_TRUE(r.emu.state_bits() & navdata::kComLost);
}

TEST(LinkEmulator, EmergencyCutsTheMotors) {
  Rig r;
  ASSERT_TRUE(r.connect());
  ASSERT_TRUE(r.link.trim());
  ASSERT_TRUE(r.link.takeoff());
  ASSERT_TRUE(r.run_until([&] { return r.link.state() == LinkState::Flying; }, 8.0));
  r.link.emergency();
  ASSERT_TRUE(r.run_until([&] { return r.emu.emergency(); }, 0.5));
  r.run_for(1.0);
  EXPECT_TRUE(r.emu.emergency()) << "the toggle must not be re-sent once the drone reports emergency";
  EXPECT_TRUE(r.emu.truth().on_ground);
  EXPECT_EQ(r.link.state(), LinkState::Emergency);
  EXPECT_FALSE(r.link.takeoff());
}

TEST(LinkEmulator, ConnectTimesOutWithoutADrone) {
  FakeClock clock;
  UdpSocket nobody(Endpoint{"127.0.0.1", 0});  // a port no drone answers on
  LinkConfig c;
  c.drone_ip = c.local_ip = "127.0.0.1";
  c.at_port = c.navdata_port = nobody.local_port();
  c.connect_timeout = 1.0;
  ArDroneLink link(c);
  link.connect(clock.now());
  for (int i = 0; i < 150 && link.state() != LinkState::Failed; ++i) {
    clock.advance(kDt);
    link.tick(clock.now());
    while (nobody.receive()) {
    }
  }
  EXPECT_EQ(link.state(), LinkState::Failed);
  EXPECT_NE(link.last_error().find("no navdata"), std::string::npos) << link.last_error();
  EXPECT_GE(link.stats().triggers_sent, 3) << "the trigger is re-sent while waiting";
}

TEST(LinkEmulator, ReorderedAndCorruptNavdataAreDroppedAndCounted) {
  FakeClock clock;
  UdpSocket drone_at(Endpoint{"127.0.0.1", 0}), drone_nav(Endpoint{"127.0.0.1", 0});
  LinkConfig c;
  c.drone_ip = c.local_ip = "127.0.0.1";
  c.at_port = drone_at.local_port();
  c.navdata_port = drone_nav.local_port();
  ArDroneLink link(c);
  link.connect(clock.now());
  auto trigger = drone_nav.receive();
  ASSERT_TRUE(trigger);
  EXPECT_EQ(trigger->bytes, (std::vector<uint8_t>{1, 0, 0, 0}));
  auto send = [&](uint32_t seq, int32_t alt_mm) {
    navdata::Packet p;
    p.sequence = seq;
    p.state = navdata::kNavdataDemo;
    navdata::Demo d;
    d.ctrl_state = static_cast<uint32_t>(navdata::ControlState::Landed) << 16;
    d.altitude_mm = alt_mm;
    p.demo = d;
    drone_nav.send_to(trigger->from, navdata::encode(p));
  };
  send(10, 100);
  clock.advance(kDt);
  link.tick(clock.now());
  EXPECT_EQ(link.telemetry().sequence, 10u);
  send(9, 999);  // older: must not overwrite
  send(10, 999);  // duplicate
  auto bad = navdata::encode(navdata::Packet{});
  bad[5] ^= 0xFF;  // checksum no longer matches
  drone_nav.send_to(trigger->from, bad);
  drone_nav.send_to(trigger->from, std::vector<uint8_t>{0x88, 0x77});  // short
  send(12, 300);
  clock.advance(kDt);
  link.tick(clock.now());
  EXPECT_EQ(link.stats().navdata_out_of_order, 2);
  EXPECT_EQ(link.stats().navdata_corrupt, 2);
  EXPECT_EQ(link.stats().navdata_ok, 2);
  EXPECT_EQ(link.telemetry().sequence, 12u);
  EXPECT_NEAR(link.telemetry().altitude_m, 0.3, 1e-9);
}

TEST(LinkEmulator, SeveralEmulatorsRunSideBySide) {
  FakeClock clock;
  ArDroneEmulator a, b;
  ASSERT_NE(a.at_port(), b.at_port());
  ArDroneLink la(link_to(a)), lb(link_to(b));
  la.connect(0);
  lb.connect(0);
  for (int i = 0; i < 300 && !(la.state() == LinkState::Landed && lb.state() == LinkState::Landed); ++i) {
    clock.advance(kDt);
    la.tick(clock.now());
    lb.tick(clock.now());
    a.tick(clock.now());
    b.tick(clock.now());
  }
  EXPECT_EQ(la.state(), LinkState::Landed);
  EXPECT_EQ(lb.state(), LinkState::Landed);
  ASSERT_TRUE(la.trim());
  ASSERT_TRUE(la.takeoff());
  for (int i = 0; i < 600 && la.state() != LinkState::Flying; ++i) {
    clock.advance(kDt);
    la.tick(clock.now());
    lb.tick(clock.now());
    a.tick(clock.now());
    b.tick(clock.now());
  }
  EXPECT_EQ(la.state(), LinkState::Flying);
  EXPECT_EQ(lb.state(), LinkState::Landed) << "commands for one drone must not reach the other";
  EXPECT_TRUE(b.truth().on_ground);
}

TEST(LinkEmulator, BadConfigurationIsRejectedWithItsName) {
  LinkConfig c;
  c.drone_ip = "not-an-ip";
  EXPECT_THROW(ArDroneLink{c}, std::invalid_argument);
  LinkConfig d;
  d.local_ip = "127.0.0.1";
  d.send_interval = -1;
  try {
    ArDroneLink link(d);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("send_interval"), std::string::npos);
  }
}

TEST(LinkEmulator, NonFiniteMotionHovers) {
  Rig r;
  ASSERT_TRUE(r.connect());
  r.link.move({std::nan(""), 0, 0, 0});
  EXPECT_NE(r.link.last_error().find("non-finite"), std::string::npos);
}

TEST(LinkEmulator, AltitudeIsMeasuredFromTheFloorItStartsOn) {
  EmulatorConfig ec;
  ec.start_position = {1, 1, 0.5};  // a stage floor 0.5 m above the world origin
  Rig r(ec);
  ASSERT_TRUE(r.connect());
  ASSERT_TRUE(r.link.trim());
  ASSERT_TRUE(r.link.takeoff());
  ASSERT_TRUE(r.run_until([&] { return r.link.state() == LinkState::Flying; }, 8.0));
  EXPECT_NEAR(r.link.telemetry().altitude_m, 1.0, 0.1);
  EXPECT_NEAR(r.emu.truth().position.z(), 1.5, 0.1);
  ASSERT_TRUE(r.link.land());
  ASSERT_TRUE(r.run_until([&] { return r.link.state() == LinkState::Landed; }, 10.0));
  EXPECT_NEAR(r.emu.truth().position.z(), 0.5, 1e-9) << "it lands on its floor, not at z = 0";
}

TEST(LinkEmulator, LimitsAreConfiguredOneAcknowledgementAtATime) {
  EmulatorConfig ec;
  FakeClock clock;
  ArDroneEmulator emu(ec);
  LinkConfig lc = link_to(emu);
  DroneLimits want;
  want.max_tilt = 0.25;
  want.max_vertical_speed = 1.0;
  want.max_yaw_rate = 2.0;
  want.altitude_max = 2.5;
  lc.limits = want;
  ArDroneLink link(lc);
  link.connect(clock.now());
  for (int i = 0; i < 400 && link.state() != LinkState::Landed && link.state() != LinkState::Failed; ++i) {
    clock.advance(kDt);
    link.tick(clock.now());
    emu.tick(clock.now());
  }
  ASSERT_EQ(link.state(), LinkState::Landed) << link.last_error();
  ASSERT_TRUE(link.configured_limits());
  EXPECT_NEAR(emu.airframe_limits().max_tilt, 0.25, 1e-6);
  EXPECT_NEAR(emu.airframe_limits().max_vertical_speed, 1.0, 1e-9);
  EXPECT_NEAR(emu.airframe_limits().max_yaw_rate, 2.0, 1e-6);
  EXPECT_NEAR(emu.settings().limits().altitude_max, 2.5, 1e-9);
  EXPECT_EQ(emu.settings().get("control:outdoor"), "FALSE");
  // In the log: each CONFIG (after its CONFIG_IDS) is followed by the CTRL ack before the
  // next CONFIG, in the order outdoor flag first (it reloads the others), then the limits.
  std::vector<std::string> keys;
  bool acked = true;
  for (const auto& r : emu.log()) {
    if (r.command.name == "CONFIG") {
      EXPECT_TRUE(acked) << "CONFIG " << r.command.args[0] << " sent before the previous one was acknowledged";
      keys.push_back(r.command.args[0]);
      acked = false;
    } else if (r.command.name == "CTRL" && !r.command.args.empty() && r.command.args[0] == "5") {
      acked = true;
    }
    EXPECT_TRUE(r.accepted);
  }
  EXPECT_EQ(keys, (std::vector<std::string>{"general:navdata_demo", "control:outdoor", "control:euler_angle_max",
                                            "control:control_vz_max", "control:control_yaw", "control:altitude_max"}));
  EXPECT_EQ(emu.stats().config_rejected, 0);
}

TEST(LinkEmulator, OutOfRangeLimitsAreRefusedBeforeAnythingIsSent) {
  LinkConfig lc;
  lc.drone_ip = lc.local_ip = "127.0.0.1";
  DroneLimits l;
  l.max_vertical_speed = 3.0;
  lc.limits = l;
  try {
    ArDroneLink link(lc);
    FAIL() << "3 m/s was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_vertical_speed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("control:control_vz_max"), std::string::npos) << e.what();
  }
}

// A drone that answers navdata but acknowledges only general:navdata_demo: the first limit
// times out with an error naming it.
TEST(LinkEmulator, AnUnacknowledgedLimitFailsTheLinkNamingIt) {
  FakeClock clock;
  UdpSocket drone_at(Endpoint{"127.0.0.1", 0}), drone_nav(Endpoint{"127.0.0.1", 0});
  LinkConfig c;
  c.drone_ip = c.local_ip = "127.0.0.1";
  c.at_port = drone_at.local_port();
  c.navdata_port = drone_nav.local_port();
  c.config_timeout = 1.0;
  c.limits = DroneLimits{};
  ArDroneLink link(c);
  link.connect(clock.now());
  std::optional<Endpoint> client;
  bool ack = false, demo = false;
  uint32_t seq = 0;
  int configs = 0;
  for (int i = 0; i < 500 && link.state() != LinkState::Failed; ++i) {
    clock.advance(kDt);
    link.tick(clock.now());
    while (auto t = drone_nav.receive()) client = t->from;
    while (auto d = drone_at.receive()) {
      const std::string text(d->bytes.begin(), d->bytes.end());
      for (const auto& cmd : at::parse_datagram(text)) {
        if (cmd.name == "CONFIG") {
          ++configs;
          if (cmd.args[0] == "general:navdata_demo") ack = demo = true;
        }
        if (cmd.name == "CTRL") ack = false;
      }
    }
    if (client && i % 5 == 0) {
      navdata::Packet p;
      p.sequence = ++seq;
      p.state = static_cast<uint32_t>(demo ? navdata::kNavdataDemo : navdata::kNavdataBootstrap) |
                (ack ? static_cast<uint32_t>(navdata::kCommandAck) : 0u);
      if (demo) p.demo = navdata::Demo{};
      drone_nav.send_to(*client, navdata::encode(p));
    }
  }
  ASSERT_EQ(link.state(), LinkState::Failed);
  EXPECT_NE(link.last_error().find("control:outdoor"), std::string::npos) << link.last_error();
  EXPECT_NE(link.last_error().find("not acknowledged"), std::string::npos) << link.last_error();
  EXPECT_GE(configs, 3) << "the unanswered CONFIG is re-sent before giving up";
  EXPECT_FALSE(link.configured_limits());
}

TEST(LinkEmulator, SendGapsAreRecordedAndSummarised) {
  Rig r;
  ASSERT_TRUE(r.connect());
  r.run_for(1.0);
  r.link_paused = true;
  r.run_for(0.05);
  r.link_paused = false;
  r.run_for(0.2);
  const auto s = summarise_gaps(r.link.send_gaps());
  EXPECT_GT(s.count, 50);
  EXPECT_EQ(s.over_30ms, 1);
  EXPECT_EQ(r.link.stats().late_sends, 1);
  EXPECT_GE(s.max, 0.04 - 1e-9);  // the pause plus up to two 10 ms ticks around it
  EXPECT_LE(s.max, 0.08 + 1e-9);
  EXPECT_NEAR(r.link.stats().max_send_gap, s.max, 1e-12);
  EXPECT_LE(s.p50, 0.02 + 1e-9);
  EXPECT_GE(s.p99, s.p50);
}
