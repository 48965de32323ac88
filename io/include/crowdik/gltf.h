// crowdik/gltf.h: the solved crowd out, as one binary glTF 2.0 file (.glb) that Blender, three.js
// and engines open: each humanoid's skeleton, a simple skinned body, one animation of every
// joint's local rotation and translation over the recorded frames, and the terrain as a mesh.
#pragma once

#include <crowdik/recording.h>

#include <string>

namespace crowdik {

// Writes the recording to `path` as a .glb, whole or not at all (a temporary name renamed when
// complete). Per humanoid h: joint nodes "h<h>/<joint name>" in the rig's hierarchy, posed by
// their local transforms (WorldToLocal) at frame 0; a body, one box per bone bound to the
// bone's parent joint, skinned to that skeleton; and channels of the animation "crowd" at every
// frame (time frame / fps, linear, one time accessor for all): the root's translation, every
// other joint's translation where it leaves the joint's rest offset by more than 1e-6 m (the
// node holds that offset otherwise), and each rotation where it leaves its first frame's by more
// than 1e-6 rad (the node holds that rotation otherwise). The
// terrain, when the recording has one, is a grey mesh of its heightfield over its whole extent:
// a grid of every k-th sample, at most 257 per side, with the last row and column, and both
// samples of each step (neighbours more than a cell apart in height) so that risers stay one
// cell wide, as the solvers' heights have them (at most 513 per side with steps). kInvalidInput
// for a recording with no frame or no humanoid; kIo naming the path when it cannot be written.
Error WriteCrowdGlb(const CrowdRecording& recording, const std::string& path);

}  // namespace crowdik
