#include "dronecine_hw/navdata.hpp"

#include <bit>
#include <cstring>

#include "wire.hpp"

namespace dronecine::hw::navdata {

static_assert(std::endian::native == std::endian::little,
              "navdata and tracker packets are little-endian; big-endian hosts need byte swapping here");

namespace {

using wire::get;
using wire::put;

void put_demo(std::vector<uint8_t>& out, const Demo& d) {
  const auto start = out.size();
  put<uint16_t>(out, kDemoTag);
  put<uint16_t>(out, kDemoSize);
  put(out, d.ctrl_state);
  put(out, d.battery_percent);
  put(out, d.theta_mdeg);
  put(out, d.phi_mdeg);
  put(out, d.psi_mdeg);
  put(out, d.altitude_mm);
  put(out, d.vx_mm_s);
  put(out, d.vy_mm_s);
  put(out, d.vz_mm_s);
  put(out, d.num_frames);
  // Detection and drone camera rotation/translation (unused by us): zeros to the full size.
  out.resize(start + kDemoSize, 0);
}

Demo get_demo(const uint8_t* p) {
  Demo d;
  d.ctrl_state = get<uint32_t>(p + 4);
  d.battery_percent = get<uint32_t>(p + 8);
  d.theta_mdeg = get<float>(p + 12);
  d.phi_mdeg = get<float>(p + 16);
  d.psi_mdeg = get<float>(p + 20);
  d.altitude_mm = get<int32_t>(p + 24);
  d.vx_mm_s = get<float>(p + 28);
  d.vy_mm_s = get<float>(p + 32);
  d.vz_mm_s = get<float>(p + 36);
  d.num_frames = get<uint32_t>(p + 40);
  return d;
}

ParseResult fail(ParseError e, std::string msg) {
  ParseResult r;
  r.error = e;
  r.message = std::move(msg);
  return r;
}

}  // namespace

const char* to_string(ControlState s) {
  switch (s) {
    case ControlState::Default: return "default";
    case ControlState::Init: return "init";
    case ControlState::Landed: return "landed";
    case ControlState::Flying: return "flying";
    case ControlState::Hovering: return "hovering";
    case ControlState::Test: return "test";
    case ControlState::TakingOff: return "taking-off";
    case ControlState::GotoFix: return "goto-fix";
    case ControlState::Landing: return "landing";
    case ControlState::Looping: return "looping";
  }
  return "unknown";
}

const char* to_string(ParseError e) {
  switch (e) {
    case ParseError::None: return "ok";
    case ParseError::TooShort: return "too short";
    case ParseError::TooLong: return "too long";
    case ParseError::BadMagic: return "bad header magic";
    case ParseError::BadOption: return "bad option size";
    case ParseError::BadDemoSize: return "bad navdata_demo size";
    case ParseError::MissingChecksum: return "missing checksum option";
    case ParseError::BadChecksum: return "checksum mismatch";
  }
  return "unknown";
}

uint32_t checksum(const uint8_t* data, std::size_t size) {
  uint32_t sum = 0;
  for (std::size_t i = 0; i < size; ++i) sum += data[i];
  return sum;
}

std::vector<uint8_t> encode(const Packet& p) {
  std::vector<uint8_t> out;
  out.reserve(kHeaderSize + kDemoSize + kChecksumSize);
  put(out, kHeaderMagic);
  put(out, p.state);
  put(out, p.sequence);
  put(out, p.vision_defined);
  if (p.demo) put_demo(out, *p.demo);
  const uint32_t cks = checksum(out.data(), out.size());
  put<uint16_t>(out, kChecksumTag);
  put<uint16_t>(out, kChecksumSize);
  put(out, cks);
  return out;
}

ParseResult parse(const uint8_t* data, std::size_t size) {
  if (size < kHeaderSize + kChecksumSize)
    return fail(ParseError::TooShort, "navdata of " + std::to_string(size) + " bytes is shorter than header + checksum (" +
                                          std::to_string(kHeaderSize + kChecksumSize) + ")");
  if (size > kMaxPacketSize)
    return fail(ParseError::TooLong, "navdata of " + std::to_string(size) + " bytes exceeds " + std::to_string(kMaxPacketSize));
  const uint32_t magic = get<uint32_t>(data);
  if (magic != kHeaderMagic)
    return fail(ParseError::BadMagic, "navdata header is " + std::to_string(magic) + ", expected 0x55667788");
  ParseResult r;
  r.packet.state = get<uint32_t>(data + 4);
  r.packet.sequence = get<uint32_t>(data + 8);
  r.packet.vision_defined = get<uint32_t>(data + 12);
  std::size_t at = kHeaderSize;
  // Each pass consumes >= 4 bytes, so the loop ends within size / 4 passes.
  while (at + 4 <= size) {
    const uint16_t tag = get<uint16_t>(data + at);
    const uint16_t len = get<uint16_t>(data + at + 2);
    if (len < 4 || at + len > size)
      return fail(ParseError::BadOption, "navdata option tag " + std::to_string(tag) + " at byte " + std::to_string(at) +
                                             " has size " + std::to_string(len) + " (packet " + std::to_string(size) + " bytes)");
    r.packet.tags.push_back(tag);
    if (tag == kChecksumTag) {
      if (len != kChecksumSize || at + len != size)
        return fail(ParseError::BadOption, "navdata checksum option at byte " + std::to_string(at) + " has size " +
                                               std::to_string(len) + " or is not last");
      const uint32_t want = get<uint32_t>(data + at + 4), have = checksum(data, at);
      if (want != have)
        return fail(ParseError::BadChecksum, "navdata checksum " + std::to_string(want) + " but bytes sum to " + std::to_string(have));
      return r;
    }
    if (tag == kDemoTag) {
      if (len != kDemoSize)
        return fail(ParseError::BadDemoSize, "navdata_demo option has size " + std::to_string(len) + ", expected 148");
      r.packet.demo = get_demo(data + at);
    }
    at += len;
  }
  return fail(ParseError::MissingChecksum, "navdata of " + std::to_string(size) + " bytes has no checksum option");
}

}  // namespace dronecine::hw::navdata
