// The emulator against a client that writes AT commands the way node-ar-drone does (no REF
// base bits, numbering from 0, FTRIM without the comma, never AT*COMWDG): everything a real
// drone accepts from it must work here, and what a real drone ignores must be ignored.
#include <gtest/gtest.h>

#include <string>

#include "dronecine_hw/ardrone_emulator.hpp"
#include "dronecine_hw/clock.hpp"

using namespace dronecine::hw;

namespace {

constexpr double kDt = 0.01;

// A bare UDP client: the tests write every byte it sends.
struct RawClient {
  FakeClock clock;
  ArDroneEmulator emu;
  UdpSocket sock{Endpoint{"127.0.0.1", 0}};
  uint32_t seq = 0;
  explicit RawClient(EmulatorConfig ec = {}) : emu(ec) {
    static constexpr uint8_t kTrigger[1] = {1};
    sock.send_to(Endpoint{"127.0.0.1", emu.navdata_port()}, kTrigger, 1);
    step();
  }
  void send(const std::string& datagram) { sock.send_to(Endpoint{"127.0.0.1", emu.at_port()}, datagram); }
  // One command numbered by the client's own counter, as node-ar-drone numbers them.
  void cmd(const std::string& name, const std::string& args = "") {
    send("AT*" + name + "=" + std::to_string(seq++) + (args.empty() ? "" : "," + args) + "\r");
  }
  void step() {
    clock.advance(kDt);
    emu.tick(clock.now());
    while (sock.receive()) {
    }
  }
  // Sends REF and PCMD every 30 ms (node-ar-drone's interval) for `seconds`.
  void fly_for(double seconds, int ref, const std::string& pcmd = "0,0,0,0,0") {
    for (double t = 0; t < seconds; t += 0.03) {
      cmd("REF", std::to_string(ref));
      cmd("PCMD", pcmd);
      for (int i = 0; i < 3; ++i) step();
    }
  }
  void silent_for(double seconds) {
    for (double t = 0; t < seconds; t += kDt) step();
  }
};

std::string bits(float f) { return std::to_string(at::float_bits(f)); }

}  // namespace

TEST(EmulatorFidelity, RefWithoutBaseBitsTakesOffAndLands) {
  RawClient c;
  c.cmd("CTRL", "5,0");  // sequence 0, node-ar-drone's first command
  c.cmd("FTRIM");        // no trailing comma
  c.step();
  EXPECT_EQ(c.emu.stats().malformed, 0);
  EXPECT_EQ(c.emu.stats().out_of_sequence, 0);
  EXPECT_TRUE(c.emu.trimmed());
  c.fly_for(0.3, 0);
  c.fly_for(6.0, 512);
  EXPECT_EQ(c.emu.control_state(), navdata::ControlState::Hovering);
  EXPECT_GT(c.emu.truth().position.z(), 0.9);
  c.fly_for(6.0, 0);
  EXPECT_EQ(c.emu.control_state(), navdata::ControlState::Landed);
  EXPECT_TRUE(c.emu.truth().on_ground);
  EXPECT_EQ(c.emu.stats().malformed, 0);
}

TEST(EmulatorFidelity, RefWithTheGuidesBaseBitsStillWorks) {
  RawClient c;
  c.fly_for(0.1, at::ref_value(at::RefAction::Land));
  c.fly_for(6.0, at::ref_value(at::RefAction::Takeoff));
  EXPECT_EQ(c.emu.control_state(), navdata::ControlState::Hovering);
}

TEST(EmulatorFidelity, FreshPcmdIsObeyedWhileTheWatchdogBitIsSet) {
  RawClient c;
  c.fly_for(0.1, 0);
  c.fly_for(6.0, 512);
  c.silent_for(0.4);  // the client stalls; it never sends AT*COMWDG
  EXPECT_TRUE(c.emu.state_bits() & navdata::kComWatchdog);
  EXPECT_EQ(c.emu.control_state(), navdata::ControlState::Hovering) << "stale commands: the drone hovers";
  const double x0 = c.emu.truth().position.x();
  c.fly_for(1.5, 512, "1," + bits(0.5f) + ",0,0,0");  // bank right
  EXPECT_TRUE(c.emu.state_bits() & navdata::kComWatchdog) << "only AT*COMWDG clears the bit";
  EXPECT_EQ(c.emu.control_state(), navdata::ControlState::Flying);
  EXPECT_GT(c.emu.truth().position.x(), x0 + 0.2) << "fresh PCMD must steer despite the bit";
  c.cmd("COMWDG");
  c.step();
  EXPECT_FALSE(c.emu.state_bits() & navdata::kComWatchdog);
}

TEST(EmulatorFidelity, AfterALinkLossLandingTakeOffNeedsTheBitToRiseAgain) {
  RawClient c;
  c.fly_for(0.1, 0);
  c.fly_for(6.0, 512);
  ASSERT_EQ(c.emu.control_state(), navdata::ControlState::Hovering);
  c.silent_for(2.2);  // the radio drops for more than 2 s
  EXPECT_TRUE(c.emu.state_bits() & navdata::kComLost);
  c.silent_for(4.0);
  ASSERT_TRUE(c.emu.truth().on_ground);
  ASSERT_EQ(c.emu.control_state(), navdata::ControlState::Landed);
  // The client comes back still holding take-off, numbering from 0 again: the count was
  // reset by the silence, so its commands run, but the drone stays down.
  c.seq = 0;
  c.fly_for(1.0, 512);
  EXPECT_EQ(c.emu.control_state(), navdata::ControlState::Landed);
  EXPECT_FALSE(c.emu.state_bits() & navdata::kComLost);
  EXPECT_GT(c.emu.stats().takeoffs_held, 0);
  EXPECT_GE(c.emu.stats().sequence_resets, 1);
  EXPECT_EQ(c.emu.stats().out_of_sequence, 0);
  c.fly_for(0.1, 0);
  c.fly_for(0.5, 512);
  EXPECT_NE(c.emu.control_state(), navdata::ControlState::Landed) << "a rising edge takes off again";
}

TEST(EmulatorFidelity, SequenceRulesFollowTheGuide) {
  RawClient c;
  c.send("AT*REF=10,0\rAT*REF=9,512\r");  // lower than the last: ignored
  c.step();
  EXPECT_EQ(c.emu.stats().out_of_sequence, 1);
  EXPECT_EQ(c.emu.control_state(), navdata::ControlState::Landed);
  c.send("AT*REF=10,512\r");  // not lower: run
  c.step();
  EXPECT_EQ(c.emu.control_state(), navdata::ControlState::TakingOff);
  c.send("AT*REF=1,0\r");  // a 1 restarts the count
  c.step();
  EXPECT_EQ(c.emu.control_state(), navdata::ControlState::Landing);
  EXPECT_EQ(c.emu.stats().sequence_resets, 1);
  c.send("AT*REF=2147483648,512\rAT*REF=-3,512\r");  // beyond the drone's int32: malformed
  c.step();
  EXPECT_EQ(c.emu.stats().malformed, 2);
}

TEST(EmulatorFidelity, ConfiguredLimitsReachTheAirframeAndAreAcknowledged) {
  RawClient c;
  EXPECT_NEAR(c.emu.airframe_limits().max_vertical_speed, 0.7, 1e-9) << "factory 700 mm/s";
  c.cmd("CONFIG", "\"control:control_vz_max\",\"1500\"");
  c.step();
  EXPECT_TRUE(c.emu.state_bits() & navdata::kCommandAck);
  EXPECT_NEAR(c.emu.airframe_limits().max_vertical_speed, 1.5, 1e-9);
  c.cmd("CTRL", "5,0");
  c.step();
  EXPECT_FALSE(c.emu.state_bits() & navdata::kCommandAck);
  c.cmd("CONFIG", "\"control:euler_angle_max\",\"0.3\"");
  c.cmd("CONFIG", "\"control:control_yaw\",\"3.0\"");
  c.step();
  EXPECT_NEAR(c.emu.airframe_limits().max_tilt, 0.3, 1e-9);
  EXPECT_NEAR(c.emu.airframe_limits().max_yaw_rate, 3.0, 1e-9);
  // control:outdoor loads the stored outdoor set, replacing the current values.
  c.cmd("CONFIG", "\"control:outdoor\",\"TRUE\"");
  c.step();
  EXPECT_NEAR(c.emu.airframe_limits().max_tilt, 0.35, 1e-9);
  EXPECT_EQ(c.emu.settings().get("control:outdoor"), "TRUE");
  c.cmd("CONFIG", "\"control:outdoor\",\"FALSE\"");
  c.step();
  EXPECT_NEAR(c.emu.airframe_limits().max_tilt, 0.3, 1e-9) << "the indoor set kept what was set while indoor";
}

TEST(EmulatorFidelity, OutOfRangeLimitsAreRefusedAndNotAcknowledged) {
  RawClient c;
  c.cmd("CONFIG", "\"control:control_vz_max\",\"9000\"");
  c.cmd("CONFIG", "\"control:euler_angle_max\",\"fast\"");
  c.step();
  EXPECT_EQ(c.emu.stats().config_rejected, 2);
  EXPECT_FALSE(c.emu.state_bits() & navdata::kCommandAck);
  EXPECT_NE(c.emu.last_config_error().find("control:euler_angle_max"), std::string::npos) << c.emu.last_config_error();
  EXPECT_NEAR(c.emu.airframe_limits().max_vertical_speed, 0.7, 1e-9);
}

TEST(EmulatorFidelity, AltitudeMaxStopsTheClimb) {
  RawClient c;
  c.cmd("CONFIG", "\"control:altitude_max\",\"1500\"");
  c.fly_for(0.1, 0);
  c.fly_for(5.0, 512);
  c.fly_for(5.0, 512, "1,0,0," + bits(1.0f) + ",0");  // full climb
  EXPECT_GT(c.emu.truth().position.z(), 1.3);
  EXPECT_LT(c.emu.truth().position.z(), 1.55);
}

TEST(EmulatorFidelity, PcmdBeyondOneIsClampedNotDropped) {
  RawClient c;
  c.fly_for(0.1, 0);
  c.fly_for(6.0, 512);
  c.fly_for(1.0, 512, "1," + bits(3.0f) + ",0,0,0");
  EXPECT_GT(c.emu.stats().pcmd_clamped, 0);
  EXPECT_EQ(c.emu.stats().malformed, 0);
  EXPECT_LE(std::abs(c.emu.truth().roll), c.emu.airframe_limits().max_tilt + 1e-6);
  EXPECT_EQ(c.emu.control_state(), navdata::ControlState::Flying);
}
