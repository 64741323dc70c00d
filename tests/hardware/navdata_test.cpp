#include <gtest/gtest.h>

#include <random>

#include "dronecine_hw/navdata.hpp"

using namespace dronecine::hw;
using namespace dronecine::hw::navdata;

namespace {
Packet sample() {
  Packet p;
  p.state = kFlying | kNavdataDemo | kComWatchdog;
  p.sequence = 4242;
  p.vision_defined = 1;
  Demo d;
  d.ctrl_state = static_cast<uint32_t>(ControlState::Hovering) << 16 | 3;
  d.battery_percent = 87;
  d.theta_mdeg = -1234.5f;
  d.phi_mdeg = 987.25f;
  d.psi_mdeg = 179000.0f;
  d.altitude_mm = 1050;
  d.vx_mm_s = 120.5f;
  d.vy_mm_s = -33.0f;
  d.vz_mm_s = 7.0f;
  d.num_frames = 99;
  p.demo = d;
  return p;
}
}  // namespace

TEST(Navdata, RoundTripThroughEncoderAndParser) {
  const auto bytes = encode(sample());
  EXPECT_EQ(bytes.size(), kHeaderSize + kDemoSize + kChecksumSize);
  const auto r = parse(bytes);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.packet.state, sample().state);
  EXPECT_EQ(r.packet.sequence, 4242u);
  EXPECT_EQ(r.packet.vision_defined, 1u);
  ASSERT_TRUE(r.packet.demo);
  EXPECT_EQ(r.packet.demo->major(), ControlState::Hovering);
  EXPECT_EQ(r.packet.demo->battery_percent, 87u);
  EXPECT_EQ(r.packet.demo->theta_mdeg, -1234.5f);
  EXPECT_EQ(r.packet.demo->phi_mdeg, 987.25f);
  EXPECT_EQ(r.packet.demo->psi_mdeg, 179000.0f);
  EXPECT_EQ(r.packet.demo->altitude_mm, 1050);
  EXPECT_EQ(r.packet.demo->vy_mm_s, -33.0f);
  EXPECT_EQ(r.packet.demo->num_frames, 99u);
  EXPECT_EQ(r.packet.tags, (std::vector<uint16_t>{kDemoTag, kChecksumTag}));
}

TEST(Navdata, WireLayoutIsLittleEndianWithTheSdkMagic) {
  const auto b = encode(sample());
  EXPECT_EQ(b[0], 0x88);
  EXPECT_EQ(b[1], 0x77);
  EXPECT_EQ(b[2], 0x66);
  EXPECT_EQ(b[3], 0x55);
  EXPECT_EQ(b[8] | b[9] << 8, 4242);  // sequence
  EXPECT_EQ(b[16] | b[17] << 8, kDemoTag);
  EXPECT_EQ(b[18] | b[19] << 8, kDemoSize);
  const std::size_t cks_at = b.size() - kChecksumSize;
  EXPECT_EQ(b[cks_at] | b[cks_at + 1] << 8, 0xFFFF);
  const uint32_t stored = b[cks_at + 4] | b[cks_at + 5] << 8 | b[cks_at + 6] << 16 | uint32_t(b[cks_at + 7]) << 24;
  EXPECT_EQ(stored, checksum(b.data(), cks_at));
}

TEST(Navdata, BootstrapPacketWithoutDemoParses) {
  Packet p;
  p.state = kNavdataBootstrap;
  p.sequence = 1;
  const auto r = parse(encode(p));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.packet.demo);
}

TEST(Navdata, CorruptPacketsAreRejectedWithTheRightReason) {
  const auto good = encode(sample());
  auto flipped = good;
  flipped[40] ^= 0x01;
  EXPECT_EQ(parse(flipped).error, ParseError::BadChecksum);
  auto magic = good;
  magic[0] = 0;
  EXPECT_EQ(parse(magic).error, ParseError::BadMagic);
  EXPECT_EQ(parse(good.data(), 10).error, ParseError::TooShort);
  // Cut in the middle of the demo option: its declared size runs past the end.
  EXPECT_EQ(parse(good.data(), 100).error, ParseError::BadOption);
  auto bad_size = good;
  bad_size[18] = 3;  // option size below its own 4-byte header
  bad_size[19] = 0;
  EXPECT_EQ(parse(bad_size).error, ParseError::BadOption);
  // Drop the checksum option entirely.
  EXPECT_EQ(parse(good.data(), good.size() - kChecksumSize).error, ParseError::MissingChecksum);
  std::vector<uint8_t> huge(kMaxPacketSize + 1, 0);
  EXPECT_EQ(parse(huge).error, ParseError::TooLong);
}

TEST(Navdata, WrongDemoSizeIsRejectedEvenWithAValidChecksum) {
  auto b = encode(sample());
  // Rewrite as a demo option of 144 bytes followed by a fresh checksum.
  b.resize(kHeaderSize + 144);
  b[18] = 144;
  const uint32_t cks = checksum(b.data(), b.size());
  for (uint8_t v : {0xFF, 0xFF, 8, 0}) b.push_back(v);
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(cks >> (8 * i)));
  EXPECT_EQ(parse(b).error, ParseError::BadDemoSize);
}

TEST(Navdata, RandomBytesNeverCrashTheParser) {
  std::mt19937 rng(7);
  const auto good = encode(sample());
  for (int i = 0; i < 2000; ++i) {
    auto b = good;
    b.resize(rng() % (good.size() + 20));
    for (int k = 0; k < 3 && !b.empty(); ++k) b[rng() % b.size()] = static_cast<uint8_t>(rng());
    const auto r = parse(b);
    if (r.ok()) EXPECT_EQ(r.packet.tags.back(), kChecksumTag);
    else EXPECT_FALSE(r.message.empty());
  }
}
