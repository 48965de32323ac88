#include <crowdik/recording.h>

#include <cmath>
#include <string>

namespace crowdik {

CrowdRecording::CrowdRecording(const Rig& rig, const Terrain* terrain, std::vector<float> scales,
                               float fps, std::size_t first)
    : rig_(&rig), terrain_(terrain), scales_(std::move(scales)), fps_(fps), first_(first) {}

CrowdRecording CrowdRecording::Part(std::size_t first, std::size_t count, bool with_terrain) const {
  const auto from = scales_.begin() + static_cast<std::ptrdiff_t>(first);
  CrowdRecording part(*rig_, with_terrain ? terrain_ : nullptr,
                      std::vector<float>(from, from + static_cast<std::ptrdiff_t>(count)), fps_,
                      first_ + first);
  const std::size_t joints = rig_->joints.size();
  part.poses_.reserve(frames_ * count * joints);
  for (std::size_t f = 0; f < frames_; ++f) {
    const JointPose* start = Poses(f, first).data();
    part.poses_.insert(part.poses_.end(), start, start + count * joints);
  }
  part.frames_ = frames_;
  return part;
}

Error CrowdRecording::AddFrame(std::span<const JointPose> poses) {
  const std::size_t n = humanoids() * rig_->joints.size();
  if (poses.size() < n)
    return InvalidInput("recording: a frame of " + std::to_string(poses.size()) +
                        " poses, fewer than the " + std::to_string(n) + " of its humanoids");
  for (std::size_t i = 0; i < n; ++i) {
    const JointPose& p = poses[i];
    bool finite = true;
    for (int k = 0; k < 3; ++k) finite = finite && std::isfinite(p.position_ws[k]);
    for (int k = 0; k < 4; ++k) finite = finite && std::isfinite(p.rotation_ws[k]);
    if (!finite)
      return InvalidInput("recording: frame " + std::to_string(frames_) + ", pose " +
                          std::to_string(i) + " is not finite");
  }
  poses_.insert(poses_.end(), poses.begin(), poses.begin() + static_cast<std::ptrdiff_t>(n));
  ++frames_;
  return {};
}

std::span<const JointPose> CrowdRecording::Poses(std::size_t frame, std::size_t humanoid) const {
  const std::size_t joints = rig_->joints.size();
  return std::span<const JointPose>(poses_).subspan((frame * humanoids() + humanoid) * joints,
                                                    joints);
}

}  // namespace crowdik
