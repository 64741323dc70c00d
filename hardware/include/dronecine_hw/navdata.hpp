#pragma once
// AR.Drone 2.0 navdata (SDK 2.0 developer guide, chapter 7), little-endian:
//   header   u32 0x55667788 | u32 drone state bits | u32 sequence | u32 vision flag
//   options  u16 tag | u16 size (bytes, including these 4) | payload ...
//   checksum option (tag 0xFFFF, size 8): u32 = sum of every byte before this option.
// The encoder serves the emulator and tests; the parser is what the link trusts.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dronecine::hw::navdata {

inline constexpr uint32_t kHeaderMagic = 0x55667788;
inline constexpr uint16_t kDemoTag = 0;
inline constexpr uint16_t kChecksumTag = 0xFFFF;
inline constexpr uint16_t kDemoSize = 148;     // tag+size, 10 scalars, two camera rot/trans sets
inline constexpr uint16_t kChecksumSize = 8;
inline constexpr std::size_t kHeaderSize = 16;
inline constexpr std::size_t kMaxPacketSize = 4096;  // NAVDATA_MAX_SIZE in the SDK

// Drone state bits in the header (ardrone_state_mask_t).
enum StateBit : uint32_t {
  kFlying = 1u << 0,
  kCommandAck = 1u << 6,
  kNavdataDemo = 1u << 10,
  kNavdataBootstrap = 1u << 11,
  kMotorsProblem = 1u << 12,
  kComLost = 1u << 13,
  kBatteryLow = 1u << 15,
  kComWatchdog = 1u << 30,
  kEmergency = 1u << 31,
};

// Major control state: the high 16 bits of Demo::ctrl_state (CTRL_STATES in the SDK).
enum class ControlState : uint16_t {
  Default = 0, Init, Landed, Flying, Hovering, Test, TakingOff, GotoFix, Landing, Looping
};
const char* to_string(ControlState s);

// The navdata_demo option, in the drone's units.
struct Demo {
  uint32_t ctrl_state = 0;        // major << 16 | minor
  uint32_t battery_percent = 0;   // 0..100
  float theta_mdeg = 0;           // pitch, millidegrees
  float phi_mdeg = 0;             // roll, millidegrees
  float psi_mdeg = 0;             // yaw, millidegrees
  int32_t altitude_mm = 0;
  float vx_mm_s = 0, vy_mm_s = 0, vz_mm_s = 0;  // body frame: forward, right, up
  uint32_t num_frames = 0;
  ControlState major() const { return static_cast<ControlState>(ctrl_state >> 16); }
};

struct Packet {
  uint32_t state = 0;
  uint32_t sequence = 0;
  uint32_t vision_defined = 0;
  std::optional<Demo> demo;
  std::vector<uint16_t> tags;  // every option tag seen while parsing, checksum included
};

// Header, the demo option if present, then the checksum option.
std::vector<uint8_t> encode(const Packet& p);

enum class ParseError { None, TooShort, TooLong, BadMagic, BadOption, BadDemoSize, MissingChecksum, BadChecksum };
const char* to_string(ParseError e);

struct ParseResult {
  ParseError error = ParseError::None;
  std::string message;  // names the offset and the values seen
  Packet packet;
  bool ok() const { return error == ParseError::None; }
};

ParseResult parse(const uint8_t* data, std::size_t size);
inline ParseResult parse(const std::vector<uint8_t>& bytes) { return parse(bytes.data(), bytes.size()); }

// Sum of the bytes, as the SDK's navdata_compute_cks does it.
uint32_t checksum(const uint8_t* data, std::size_t size);

}  // namespace dronecine::hw::navdata
