// crowdik/gltf.h: the solved crowd out, as one binary glTF 2.0 file (.glb) that Blender, three.js
// and engines open: each humanoid's skeleton, a simple skinned body, one animation of every
// joint's local rotation and translation over the recorded frames, and the terrain as a mesh.
#pragma once

#include <crowdik/error.h>
#include <crowdik/humanoid.h>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace crowdik {

// A crowd's solved poses, frame after frame: what WriteCrowdGlb writes. The rig (and the
// terrain, when given) must outlive it.
class CrowdRecording {
 public:
  // `scales`: each humanoid's Humanoid::scale (the body's boxes are drawn at it).
  CrowdRecording(const Rig& rig, const Terrain* terrain, std::vector<float> scales, float fps);

  // Appends one frame: the first humanoids() * joints of `poses` (a solve's output poses).
  // kInvalidInput when `poses` holds fewer, or a pose that is not finite.
  Error AddFrame(std::span<const JointPose> poses);

  const Rig& rig() const { return *rig_; }
  const Terrain* terrain() const { return terrain_; }
  std::size_t humanoids() const { return scales_.size(); }
  std::size_t frames() const { return frames_; }
  float fps() const { return fps_; }
  float scale(std::size_t humanoid) const { return scales_[humanoid]; }
  // Humanoid h's poses in frame f (rig.joints.size() of them).
  std::span<const JointPose> Poses(std::size_t frame, std::size_t humanoid) const;

 private:
  const Rig* rig_;
  const Terrain* terrain_;
  std::vector<float> scales_;
  float fps_;
  std::size_t frames_ = 0;
  std::vector<JointPose> poses_;  // frames_ * humanoids * joints
};

// Writes the recording to `path` as a .glb, whole or not at all (a temporary name renamed when
// complete). Per humanoid h: joint nodes "h<h>/<joint name>" in the rig's hierarchy, posed by
// their local transforms (WorldToLocal) at frame 0; a body, one box per bone bound to the
// bone's parent joint, skinned to that skeleton; and channels of the animation "crowd" that
// key every joint's rotation and translation at every frame (time frame / fps, linear). The
// terrain, when the recording has one, is a grey mesh of its heightfield (at most 257 x 257
// vertices: coarser grids are sampled every k-th sample). kInvalidInput for a recording with no
// frame or no humanoid; kIo naming the path when it cannot be written.
Error WriteCrowdGlb(const CrowdRecording& recording, const std::string& path);

}  // namespace crowdik
