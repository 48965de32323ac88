// crowdik/recording.h: a solved crowd's world poses frame after frame, for the writers of
// crowdik::io (crowdik/gltf.h, crowdik/bvh.h).
#pragma once

#include <crowdik/error.h>
#include <crowdik/humanoid.h>

#include <cstddef>
#include <span>
#include <vector>

namespace crowdik {

// A crowd's solved poses, frame after frame: what WriteCrowdGlb and WriteHumanoidBvh write. The rig
// (and the terrain, when given) must outlive it.
class CrowdRecording {
 public:
  // `scales`: each humanoid's Humanoid::scale (the body's boxes are drawn at it). `first`: the
  // crowd's index of the recording's first humanoid (a part of a crowd: Part), which names it in
  // the files written.
  CrowdRecording(const Rig& rig, const Terrain* terrain, std::vector<float> scales, float fps,
                 std::size_t first = 0);

  // Appends one frame: the first humanoids() * joints of `poses` (a solve's output poses).
  // kInvalidInput when `poses` holds fewer, or a pose that is not finite.
  Error AddFrame(std::span<const JointPose> poses);

  const Rig& rig() const { return *rig_; }
  const Terrain* terrain() const { return terrain_; }
  std::size_t humanoids() const { return scales_.size(); }
  std::size_t frames() const { return frames_; }
  float fps() const { return fps_; }
  float scale(std::size_t humanoid) const { return scales_[humanoid]; }
  std::size_t first_humanoid() const { return first_; }
  // Humanoid h's poses in frame f (rig.joints.size() of them).
  std::span<const JointPose> Poses(std::size_t frame, std::size_t humanoid) const;

  // Humanoids first .. first + count - 1 (within humanoids()) over every frame, as a recording
  // of their own (first_humanoid() counted in the crowd), with the terrain or without it.
  CrowdRecording Part(std::size_t first, std::size_t count, bool with_terrain) const;

 private:
  const Rig* rig_;
  const Terrain* terrain_;
  std::vector<float> scales_;
  float fps_;
  std::size_t first_;
  std::size_t frames_ = 0;
  std::vector<JointPose> poses_;  // frames_ * humanoids * joints
};

}  // namespace crowdik
