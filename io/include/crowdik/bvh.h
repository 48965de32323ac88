// crowdik/bvh.h: one solved humanoid out as BVH, the motion-capture text format that Blender,
// MotionBuilder and most animation tools import.
#pragma once

#include <crowdik/recording.h>

#include <string>

namespace crowdik {

// Writes humanoid `humanoid` of the recording to `path` as BVH, whole or not at all (a
// temporary name renamed when complete). The hierarchy is the rig's, depth first, each joint
// with its rest offset (the rig's offset at the humanoid's scale) and six channels,
// "Xposition Yposition Zposition Zrotation Xrotation Yrotation": its whole local translation
// (the root's: its world position) and its local rotation R = Rz * Rx * Ry in degrees, from
// WorldToLocal with the rig's rest rotations left out (BVH's joints rest in the world's frame);
// leaves end in an End Site. Every joint carries positions so that the file gives
// back the solved world poses exactly (FABRIK keeps bone lengths to float rounding, not to the
// bit), as Blender reads them: absolute, not added to the offset. One frame per recorded frame
// at 1 / fps. kInvalidInput for no frame or a humanoid past the recording's; kIo naming the
// path when it cannot be written.
Error WriteHumanoidBvh(const CrowdRecording& recording, std::size_t humanoid,
                       const std::string& path);

}  // namespace crowdik
