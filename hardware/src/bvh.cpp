// The BVH reader (Biovision hierarchy) shared by the replay tracker and the host's scripted
// actors.
#include "dronecine_hw/bvh.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "dronecine_hw/tracker.hpp"

namespace dronecine::hw {

namespace {

// Bounds so a corrupt file cannot make us allocate without limit or overflow an int.
constexpr int kMaxJoints = 1024;
constexpr double kMaxFrames = 10'000'000;
constexpr long kMaxChannels = 6 * kMaxJoints;
constexpr double kMaxMotionValues = 200'000'000;  // 1.6 GB of doubles

class Reader {
 public:
  Reader(std::istream& in, std::string path) : in_(in), path_(std::move(path)) {}
  std::string word() {
    std::string w;
    if (!(in_ >> w)) throw error("unexpected end of file");
    return w;
  }
  double number() {
    const std::string w = word();
    try {
      std::size_t used = 0;
      const double v = std::stod(w, &used);
      if (used == w.size() && std::isfinite(v)) return v;
    } catch (const std::exception&) {
    }
    throw error("expected a number, got '" + w + "'");
  }
  // A whole number in [lo, hi]: checked as a double, so a huge value cannot wrap an int.
  int count(double lo, double hi, const std::string& what) {
    const double v = number();
    if (v < lo || v > hi || v != std::floor(v)) throw error(what + " must be a whole number in [" + std::to_string(static_cast<long>(lo)) + ", " + std::to_string(static_cast<long>(hi)) + "]");
    return static_cast<int>(v);
  }
  void expect(const std::string& w) {
    const std::string got = word();
    if (got != w) throw error("expected '" + w + "', got '" + got + "'");
  }
  std::runtime_error error(const std::string& what) const { return std::runtime_error("BVH file '" + path_ + "': " + what); }

 private:
  std::istream& in_;
  std::string path_;
};

int channel_code(Reader& r, const std::string& c) {
  static const char* names[6] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
  for (int i = 0; i < 6; ++i)
    if (c == names[i]) return i;
  throw r.error("unknown channel '" + c + "'");
}

// Y up to Z up, right-handed: (x, y, z) -> (x, -z, y).
Eigen::Matrix3d y_up_to_z_up() {
  Eigen::Matrix3d C;
  C << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return C;
}

}  // namespace

class BvhParser {
 public:
  // Reads "NAME { OFFSET ... [CHANNELS ...] (JOINT ... | End Site {...})* }" after ROOT/JOINT.
  static void joint(Reader& r, BvhClip& clip, int parent, bool end_site, int depth) {
    if (depth > kMaxJoints || static_cast<int>(clip.joints_.size()) >= kMaxJoints) throw r.error("too many joints");
    BvhClip::Joint j;
    j.parent = parent;
    if (end_site) {
      r.expect("Site");
      j.name = (parent >= 0 ? clip.joints_[static_cast<size_t>(parent)].name : std::string()) + "_End";
    } else {
      j.name = r.word();
    }
    r.expect("{");
    r.expect("OFFSET");
    for (int a = 0; a < 3; ++a) j.offset[a] = r.number();
    std::string w = r.word();
    if (w == "CHANNELS") {
      const int n = r.count(0, 6, "the channel count of joint '" + j.name + "'");
      j.first_channel = clip.channel_count_;
      for (int c = 0; c < n; ++c) j.channels.push_back(channel_code(r, r.word()));
      clip.channel_count_ += n;
      if (clip.channel_count_ > kMaxChannels) throw r.error("too many channels");
      w = r.word();
    }
    const int self = static_cast<int>(clip.joints_.size());
    clip.joints_.push_back(j);
    for (;; w = r.word()) {
      if (w == "}") return;
      if (w == "JOINT") joint(r, clip, self, false, depth + 1);
      else if (w == "End") joint(r, clip, self, true, depth + 1);
      else throw r.error("unexpected '" + w + "' in joint '" + j.name + "'");
    }
  }
};

BvhClip BvhClip::load(const std::string& path, double scale) {
  if (!(std::isfinite(scale) && scale > 0)) throw std::invalid_argument("BVH scale must be a finite number > 0, got " + std::to_string(scale));
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open BVH file '" + path + "'");
  Reader r(in, path);
  BvhClip clip;
  clip.scale_ = scale;
  r.expect("HIERARCHY");
  r.expect("ROOT");
  BvhParser::joint(r, clip, -1, false, 0);
  r.expect("MOTION");
  r.expect("Frames:");
  clip.frames_ = r.count(1, kMaxFrames, "the frame count");
  r.expect("Frame");
  r.expect("Time:");
  clip.frame_time_ = r.number();
  if (!(clip.frame_time_ > 0)) throw r.error("the frame time must be positive");
  if (static_cast<double>(clip.frames_) * clip.channel_count_ > kMaxMotionValues) throw r.error("too much motion data");
  clip.motion_.resize(static_cast<size_t>(clip.frames_) * static_cast<size_t>(clip.channel_count_));
  for (double& v : clip.motion_) v = r.number();
  return clip;
}

int BvhClip::joint(const std::string& name) const {
  for (size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  return -1;
}

Eigen::Isometry3d BvhClip::world(int joint, int frame) const {
  if (joint < 0 || joint >= static_cast<int>(joints_.size())) throw std::out_of_range("BVH joint index out of range");
  frame = std::clamp(frame, 0, frames_ - 1);
  const double* row = motion_.data() + static_cast<size_t>(frame) * static_cast<size_t>(channel_count_);
  // Channels apply in the order the file lists them; compose from the joint up to the root.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int j = joint; j >= 0; j = joints_[static_cast<size_t>(j)].parent) {
    const Joint& J = joints_[static_cast<size_t>(j)];
    Eigen::Vector3d t = J.offset;
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    for (size_t c = 0; c < J.channels.size(); ++c) {
      const double v = row[J.first_channel + static_cast<int>(c)];
      const int code = J.channels[c];
      if (code < 3) t[code] += v;  // the root's position channels add to its offset
      else R = R * Eigen::AngleAxisd(v * M_PI / 180, Eigen::Vector3d::Unit(code - 3)).toRotationMatrix();
    }
    Eigen::Isometry3d L = Eigen::Isometry3d::Identity();
    L.linear() = R;
    L.translation() = t;
    T = L * T;
  }
  return T;
}

Eigen::Vector3d BvhClip::position(int joint, int frame) const {
  return y_up_to_z_up() * world(joint, frame).translation() * scale_;
}

Eigen::Quaterniond BvhClip::orientation(int joint, int frame) const {
  const Eigen::Matrix3d C = y_up_to_z_up();
  return Eigen::Quaterniond(C * world(joint, frame).linear() * C.transpose()).normalized();
}

Eigen::Vector3d BvhClip::sample(int joint, double t, bool loop) const {
  if (!std::isfinite(t)) throw std::invalid_argument("BVH sample time is not finite");
  const double d = duration();
  if (d <= 0) return position(joint, 0);
  t = loop ? t - d * std::floor(t / d) : std::clamp(t, 0.0, d);
  double f = t / frame_time_;
  if (!(f >= 0)) f = 0;  // NaN from an extreme frame time: the first frame, not UB
  const int i = f >= frames_ - 1 ? frames_ - 1 : static_cast<int>(f);
  const double w = f - i;
  return (1 - w) * position(joint, i) + w * position(joint, std::min(i + 1, frames_ - 1));
}

Track load_bvh_track(const std::string& path, const std::string& joint, double scale) {
  const BvhClip clip = BvhClip::load(path, scale);
  const int j = clip.joint(joint);
  if (j < 0) throw std::runtime_error("BVH file '" + path + "' has no joint named '" + joint + "'");
  Track track;
  track.reserve(static_cast<size_t>(clip.frame_count()));
  for (int f = 0; f < clip.frame_count(); ++f) {
    TrackSample s;
    s.t = f * clip.frame_time();
    s.position = clip.position(j, f);
    s.orientation = clip.orientation(j, f);
    track.push_back(s);
  }
  return track;
}

}  // namespace dronecine::hw
