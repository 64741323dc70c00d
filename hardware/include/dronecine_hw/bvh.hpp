#pragma once
// BVH motion capture (HIERARCHY + MOTION), the one reader the tracker and the host share: per
// frame, any joint's world pose by forward kinematics. BVH is Y up (right-handed); poses come
// out in dronecine's Z-up frame as (x, -z, y), positions times `scale` (the CMU files in
// samples/mocap are in metres). End Sites are joints named "<parent>_End".
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace dronecine::hw {

class BvhClip {
 public:
  // Throws std::runtime_error naming the file on a malformed or oversized file, and
  // std::invalid_argument for a scale that is not a finite number > 0.
  static BvhClip load(const std::string& path, double scale = 1.0);

  int frame_count() const { return frames_; }
  double frame_time() const { return frame_time_; }
  double duration() const { return frames_ > 1 ? (frames_ - 1) * frame_time_ : 0.0; }
  // Index of a joint by name (e.g. "Hips", "Head"); -1 if absent.
  int joint(const std::string& name) const;
  // World pose of a joint at a frame (clamped), Z up, metres; std::out_of_range for a bad joint.
  Eigen::Vector3d position(int joint, int frame) const;
  Eigen::Quaterniond orientation(int joint, int frame) const;
  // Linear interpolation between frames; t looped over the clip or clamped to it.
  Eigen::Vector3d sample(int joint, double t, bool loop) const;

 private:
  struct Joint {
    std::string name;
    int parent = -1;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    std::vector<int> channels;  // 0..2 position x,y,z; 3..5 rotation x,y,z
    int first_channel = 0;
  };
  Eigen::Isometry3d world(int joint, int frame) const;  // in the file's Y-up frame, unscaled

  std::vector<Joint> joints_;
  std::vector<double> motion_;  // frames_ x channel_count_
  int frames_ = 0, channel_count_ = 0;
  double frame_time_ = 0, scale_ = 1;

  friend class BvhParser;
};

}  // namespace dronecine::hw
