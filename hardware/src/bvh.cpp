// BVH (Biovision hierarchy) reader: just enough to follow one joint's world path.
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dronecine_hw/tracker.hpp"

namespace dronecine::hw {

namespace {

// Bounds so a corrupt file cannot make us allocate without limit.
constexpr int kMaxJoints = 1024;
constexpr long kMaxFrames = 10'000'000;
constexpr long kMaxChannels = 6 * kMaxJoints;

enum class Channel { Xpos, Ypos, Zpos, Xrot, Yrot, Zrot };

struct Joint {
  std::string name;
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<Channel> channels;
  int first_channel = 0;
};

struct Bvh {
  std::vector<Joint> joints;
  int channel_count = 0;
  double frame_time = 0;
  std::vector<std::vector<double>> frames;
};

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
    throw error("'" + w + "' is not a finite number");
  }
  void expect(const std::string& w) {
    const std::string got = word();
    if (got != w) throw error("expected '" + w + "', got '" + got + "'");
  }
  std::runtime_error error(const std::string& what) const { return std::runtime_error("BVH '" + path_ + "': " + what); }

 private:
  std::istream& in_;
  std::string path_;
};

Channel parse_channel(Reader& r, const std::string& w) {
  if (w == "Xposition") return Channel::Xpos;
  if (w == "Yposition") return Channel::Ypos;
  if (w == "Zposition") return Channel::Zpos;
  if (w == "Xrotation") return Channel::Xrot;
  if (w == "Yrotation") return Channel::Yrot;
  if (w == "Zrotation") return Channel::Zrot;
  throw r.error("unknown channel '" + w + "'");
}

// Reads "NAME { OFFSET ... CHANNELS ... (JOINT ...)* (End Site {...})? }" after ROOT/JOINT.
void read_joint(Reader& r, Bvh& b, int parent, int depth) {
  if (depth > kMaxJoints || static_cast<int>(b.joints.size()) >= kMaxJoints) throw r.error("too many joints");
  Joint j;
  j.name = r.word();
  j.parent = parent;
  r.expect("{");
  r.expect("OFFSET");
  for (int i = 0; i < 3; ++i) j.offset[i] = r.number();
  r.expect("CHANNELS");
  const double n = r.number();
  if (n < 0 || n > 6 || n != std::floor(n)) throw r.error("joint '" + j.name + "' has a bad channel count");
  for (int i = 0; i < static_cast<int>(n); ++i) j.channels.push_back(parse_channel(r, r.word()));
  j.first_channel = b.channel_count;
  b.channel_count += static_cast<int>(n);
  const int self = static_cast<int>(b.joints.size());
  b.joints.push_back(j);
  for (;;) {
    const std::string w = r.word();
    if (w == "}") return;
    if (w == "JOINT") read_joint(r, b, self, depth + 1);
    else if (w == "End") {
      r.expect("Site");
      r.expect("{");
      r.expect("OFFSET");
      for (int i = 0; i < 3; ++i) r.number();
      r.expect("}");
    } else throw r.error("unexpected '" + w + "' in joint '" + j.name + "'");
  }
}

Bvh read_bvh(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open BVH file '" + path + "'");
  Reader r(in, path);
  Bvh b;
  r.expect("HIERARCHY");
  r.expect("ROOT");
  read_joint(r, b, -1, 0);
  r.expect("MOTION");
  r.expect("Frames:");
  const double frames = r.number();
  if (frames < 1 || frames > kMaxFrames || frames != std::floor(frames)) throw r.error("bad frame count");
  r.expect("Frame");
  r.expect("Time:");
  b.frame_time = r.number();
  if (b.frame_time <= 0) throw r.error("frame time must be positive");
  if (b.channel_count > kMaxChannels) throw r.error("too many channels");
  b.frames.assign(static_cast<std::size_t>(frames), std::vector<double>(b.channel_count));
  for (auto& f : b.frames)
    for (auto& v : f) v = r.number();
  return b;
}

// Local transform of a joint in one frame: channels apply in the order the file lists them.
Eigen::Isometry3d local(const Joint& j, const std::vector<double>& frame) {
  Eigen::Vector3d t = j.offset;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (std::size_t i = 0; i < j.channels.size(); ++i) {
    const double v = frame[j.first_channel + i];
    const double a = v * M_PI / 180;
    switch (j.channels[i]) {
      case Channel::Xpos: t.x() += v; break;
      case Channel::Ypos: t.y() += v; break;
      case Channel::Zpos: t.z() += v; break;
      case Channel::Xrot: R = R * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); break;
      case Channel::Yrot: R = R * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); break;
      case Channel::Zrot: R = R * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); break;
    }
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

}  // namespace

Track load_bvh_track(const std::string& path, const std::string& joint, double scale) {
  if (!std::isfinite(scale) || scale <= 0) throw std::invalid_argument("BVH scale must be positive, got " + std::to_string(scale));
  const Bvh b = read_bvh(path);
  int target = -1;
  for (std::size_t i = 0; i < b.joints.size(); ++i)
    if (b.joints[i].name == joint) target = static_cast<int>(i);
  if (target < 0) throw std::runtime_error("BVH '" + path + "' has no joint named '" + joint + "'");
  std::vector<int> chain;
  for (int j = target; j >= 0; j = b.joints[j].parent) chain.insert(chain.begin(), j);
  // Y up to Z up, right-handed: (x, y, z) -> (x, -z, y).
  Eigen::Matrix3d C;
  C << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  Track track;
  track.reserve(b.frames.size());
  for (std::size_t f = 0; f < b.frames.size(); ++f) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int j : chain) T = T * local(b.joints[j], b.frames[f]);
    TrackSample s;
    s.t = static_cast<double>(f) * b.frame_time;
    s.position = C * T.translation() * scale;
    s.orientation = Eigen::Quaterniond(C * T.linear() * C.transpose()).normalized();
    track.push_back(s);
  }
  return track;
}

}  // namespace dronecine::hw
