#include "bvh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dronecine::sim {

namespace {

class Tokens {
 public:
  Tokens(std::istream& in, std::string path) : in_(in), path_(std::move(path)) {}
  std::string next() {
    std::string t;
    if (!(in_ >> t)) error("unexpected end of file");
    return t;
  }
  double number() {
    const std::string t = next();
    try {
      size_t used = 0;
      const double v = std::stod(t, &used);
      if (used != t.size() || !std::isfinite(v)) throw std::invalid_argument(t);
      return v;
    } catch (const std::exception&) {
      error("expected a number, got '" + t + "'");
    }
  }
  void expect(const std::string& word) {
    const std::string t = next();
    if (t != word) error("expected '" + word + "', got '" + t + "'");
  }
  [[noreturn]] void error(const std::string& what) const {
    throw std::runtime_error("BVH file '" + path_ + "': " + what);
  }

 private:
  std::istream& in_;
  std::string path_;
};

int channel_code(const std::string& c, const Tokens& tk) {
  static const char* names[6] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
  for (int i = 0; i < 6; ++i)
    if (c == names[i]) return i;
  tk.error("unknown channel '" + c + "'");
}

// A day of capture at 120 Hz; a count beyond it is a forged or broken file.
constexpr int kMaxFrames = 10'000'000;
// 10 kHz to one frame a minute: the range motion capture systems record at.
constexpr double kMinFrameTime = 1e-4, kMaxFrameTime = 60;

}  // namespace

BvhClip BvhClip::load(const std::string& path, double scale) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open BVH file '" + path + "'");
  if (!(scale > 0 && std::isfinite(scale))) throw std::invalid_argument("BVH scale must be > 0");
  Tokens tk(in, path);
  BvhClip clip;
  clip.scale_ = scale;
  tk.expect("HIERARCHY");
  std::vector<int> stack;
  std::string word = tk.next();
  if (word != "ROOT") tk.error("expected ROOT, got '" + word + "'");
  // Joints and End Sites in file order; the brace depth gives the parent.
  while (true) {
    Joint j;
    j.parent = stack.empty() ? -1 : stack.back();
    const bool end_site = word == "End";
    j.name = end_site ? (stack.empty() ? "" : clip.joints_[static_cast<size_t>(stack.back())].name + "_End") : tk.next();
    if (end_site) tk.expect("Site");
    tk.expect("{");
    tk.expect("OFFSET");
    for (int a = 0; a < 3; ++a) j.offset[a] = tk.number();
    std::string t = tk.next();
    if (t == "CHANNELS") {
      const double channels = tk.number();
      if (!(channels >= 0 && channels <= 6 && channels == std::floor(channels)))
        tk.error("joint '" + j.name + "' has " + std::to_string(channels) + " channels (0 to 6)");
      const int n = static_cast<int>(channels);
      j.first_channel = clip.channel_count_;
      for (int c = 0; c < n; ++c) j.channels.push_back(channel_code(tk.next(), tk));
      clip.channel_count_ += n;
      t = tk.next();
    }
    clip.joints_.push_back(j);
    stack.push_back(static_cast<int>(clip.joints_.size()) - 1);
    // Close finished joints, then find the next joint or the motion section.
    while (t == "}") {
      if (stack.empty()) tk.error("a '}' with no joint open in the hierarchy");
      stack.pop_back();
      t = tk.next();
    }
    if (t == "MOTION") break;
    if (stack.empty()) tk.error("'" + t + "' after the ROOT joint closed (one ROOT per file)");
    if (t != "JOINT" && t != "End") tk.error("unexpected '" + t + "' in the hierarchy");
    word = t;
  }
  if (!stack.empty()) tk.error("unbalanced braces in the hierarchy");
  tk.expect("Frames:");
  const double frames = tk.number();
  // Checked before the motion table is allocated: a forged count must not allocate first.
  if (!(frames >= 1 && frames <= kMaxFrames && frames == std::floor(frames)))
    tk.error("Frames: must be a whole number in 1.." + std::to_string(kMaxFrames) + ", got " + std::to_string(frames));
  clip.frames_ = static_cast<int>(frames);
  tk.expect("Frame");
  tk.expect("Time:");
  clip.frame_time_ = tk.number();
  if (!(clip.frame_time_ >= kMinFrameTime && clip.frame_time_ <= kMaxFrameTime))
    tk.error("Frame Time: must be in [" + std::to_string(kMinFrameTime) + ", " + std::to_string(kMaxFrameTime) + "] s");
  // Grown as numbers arrive, so memory follows the file's size, not its claimed frame count.
  const size_t values = static_cast<size_t>(clip.frames_) * static_cast<size_t>(clip.channel_count_);
  for (size_t k = 0; k < values; ++k) clip.motion_.push_back(tk.number());
  return clip;
}

int BvhClip::joint(const std::string& name) const {
  for (size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  return -1;
}

Eigen::Vector3d BvhClip::position(int joint, int frame) const {
  if (joint < 0 || joint >= static_cast<int>(joints_.size())) throw std::out_of_range("BVH joint index out of range");
  frame = std::clamp(frame, 0, frames_ - 1);
  const double* row = motion_.data() + static_cast<size_t>(frame) * static_cast<size_t>(channel_count_);
  // Chain from the joint up to the root, then compose root-first.
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int j = joint; j >= 0; j = joints_[static_cast<size_t>(j)].parent) {
    const Joint& J = joints_[static_cast<size_t>(j)];
    Eigen::Vector3d translation = J.offset;
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    for (size_t c = 0; c < J.channels.size(); ++c) {
      const double v = row[J.first_channel + static_cast<int>(c)];
      const int code = J.channels[c];
      if (code < 3) translation[code] += v;  // root: position channels add to the offset
      else R = R * Eigen::AngleAxisd(v * 3.14159265358979323846 / 180, Eigen::Vector3d::Unit(code - 3)).toRotationMatrix();
    }
    p = translation + R * p;
  }
  p *= scale_;
  return {p.x(), -p.z(), p.y()};
}

Eigen::Vector3d BvhClip::sample(int joint, double t, bool loop) const {
  if (!std::isfinite(t)) throw std::invalid_argument("BVH sample time is not finite");
  const double d = duration();
  if (d <= 0) return position(joint, 0);
  t = loop ? t - d * std::floor(t / d) : std::clamp(t, 0.0, d);
  const double f = std::min(t / frame_time_, static_cast<double>(frames_ - 1));
  const int i = static_cast<int>(f);
  const double w = f - i;
  return (1 - w) * position(joint, i) + w * position(joint, std::min(i + 1, frames_ - 1));
}

}  // namespace dronecine::sim
