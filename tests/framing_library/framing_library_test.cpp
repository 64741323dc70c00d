// The framing library file: the shipped one is valid and complete; bad files are rejected
// with a sentence naming the framing and the field.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "framing/framing_library.hpp"

using namespace dronecine;
using namespace dronecine::framing;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_framing_library(text, "test");
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::BadFormat);
    return e.what();
  }
  return "";
}

std::string one(const std::string& framing) { return R"({"framings": [)" + framing + "]}"; }

}  // namespace

TEST(FramingLibrary, ShippedFileHasSeventeenDistinctFramings) {
  const auto lib = load_framing_library(std::string(DC_SAMPLES_DIR) + "/framings.json");
  ASSERT_EQ(lib.framings.size(), 17u);
  int one_target = 0, two_target = 0;
  for (const auto& f : lib.framings) {
    (f.target_count == 1 ? one_target : two_target)++;
    EXPECT_LT(f.phi.lo, f.phi.hi);
    EXPECT_GE(f.theta.lo, -1.0);
    EXPECT_LE(f.theta.hi, 1.0);
    if (f.target_count == 2) {
      EXPECT_GT(f.alpha.lo, 0.1) << f.name << ": alpha is stored in radians";
      EXPECT_LT(f.alpha.hi, 1.6) << f.name;
    }
  }
  EXPECT_EQ(one_target, 8);
  EXPECT_EQ(two_target, 9);
  EXPECT_GE(lib.find("over-the-shoulder A"), 0);
  EXPECT_EQ(lib.find("no such framing"), -1);
  // Distinct: no two two-target framings have the same box.
  for (size_t i = 0; i < lib.framings.size(); ++i)
    for (size_t j = i + 1; j < lib.framings.size(); ++j) {
      const auto &a = lib.framings[i], &b = lib.framings[j];
      const bool same = a.target_count == b.target_count && a.subject == b.subject && a.alpha.lo == b.alpha.lo &&
                        a.phi.lo == b.phi.lo && a.theta.lo == b.theta.lo && a.theta.hi == b.theta.hi;
      EXPECT_FALSE(same) << a.name << " and " << b.name;
    }
}

TEST(FramingLibrary, RejectsBadFilesWithSentences) {
  EXPECT_NE(error_of("{not json").find("not valid JSON"), std::string::npos);
  EXPECT_NE(error_of(R"({"framings": []})").find("no framings"), std::string::npos);
  EXPECT_NE(error_of(R"({"nothing": 1})").find("\"framings\" array"), std::string::npos);
  const std::string e1 = error_of(one(R"({"name": "x", "targets": 3, "alpha_deg": [10, 20], "phi": [0, 0.1], "theta": [0, 0.2]})"));
  EXPECT_NE(e1.find("unknown target count 3"), std::string::npos) << e1;
  EXPECT_NE(e1.find("'x'"), std::string::npos) << "names the framing: " << e1;
  const std::string e2 = error_of(one(R"({"name": "x", "targets": 2, "alpha_deg": [30, 20], "phi": [0, 0.1], "theta": [0, 0.2]})"));
  EXPECT_NE(e2.find("\"alpha_deg\" is inverted"), std::string::npos) << e2;
  const std::string e3 = error_of(one(R"({"name": "x", "targets": 2, "alpha_deg": [20, 30], "phi": [0.1, 0.1], "theta": [0, 0.2]})"));
  EXPECT_NE(e3.find("\"phi\" is empty"), std::string::npos) << e3;
  const std::string e4 = error_of(one(R"({"name": "x", "targets": 2, "alpha_deg": [20, 30], "phi": [0, 0.1], "theta": [0, 1.5]})"));
  EXPECT_NE(e4.find("leaves"), std::string::npos) << e4;
  const std::string e5 = error_of(one(R"({"name": "x", "targets": 1, "distance_m": [2, 3], "phi": [0, 0.1]})"));
  EXPECT_NE(e5.find("missing \"theta\""), std::string::npos) << e5;
  const std::string e6 = error_of(one(R"({"name": "x", "targets": 1, "subject": "C", "distance_m": [2, 3], "phi": [0, 0.1], "theta": [0, 0.2]})"));
  EXPECT_NE(e6.find("subject"), std::string::npos) << e6;
  const std::string dup = R"({"name": "x", "targets": 1, "distance_m": [2, 3], "phi": [0, 0.1], "theta": [0, 0.2]})";
  EXPECT_NE(error_of(R"({"framings": [)" + dup + "," + dup + "]}").find("duplicate name"), std::string::npos);
  try {
    load_framing_library("/no/such/framings.json");
    ADD_FAILURE() << "missing file accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::Io);
  }
}
