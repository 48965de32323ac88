// crowdik/bvh.h: one solved humanoid out as BVH, the motion-capture text format that Blender,
// MotionBuilder and most animation tools import.
#pragma once

#include <crowdik/recording.h>

#include <string>
#include <vector>

namespace crowdik {

// The names WriteHumanoidBvh gives the rig's joints, one per joint: BVH is read as words split at
// white space, so a name from a file ("Left Arm", a glTF node's "node 1", one with a line break
// and "MOTION" after it) must be one word. Each character that a reader splits at (the C0 and C1
// controls, DEL, and every Unicode white space: JavaScript's \s as three.js reads it, Python's
// str.split as Blender does) and each byte that is not valid UTF-8 becomes '_'; other UTF-8 is
// kept. An empty or missing name becomes "joint_<index>". Names stay unique: one equal to an
// earlier joint's (as given or as made) takes the first free suffix "_2", "_3", ...
std::vector<std::string> BvhJointNames(const Rig& rig);

// Writes humanoid `humanoid` of the recording to `path` as BVH, whole or not at all (a
// temporary name renamed when complete). The hierarchy is the rig's, depth first, each joint
// but the root with its rest offset as OFFSET (the rig's offset at the humanoid's scale) and
// three channels, "Zrotation Xrotation Yrotation": its local rotation R = Rz * Rx * Ry in
// degrees, from WorldToLocal with the rig's rest rotations left out (BVH's joints rest in the
// world's frame). The root has OFFSET 0 0 0 and six channels, "Xposition Yposition Zposition"
// (its world position) before the same three rotations. Leaves end in an End Site. Position
// channels on the root alone are read alike by three.js (which adds them to OFFSET), Blender and
// assimp (which replace OFFSET with them); every other joint lies at its rest offset from its
// parent, so the file gives back the solved world poses to within the float rounding of the
// bone lengths (FABRIK keeps them to that, not to the bit). One frame per recorded frame at
// 1 / fps. Joints are named as BvhJointNames says. kInvalidInput for no frame, a humanoid past
// the recording's or a rig ValidateRig refuses; kIo naming the path when it cannot be written.
Error WriteHumanoidBvh(const CrowdRecording& recording, std::size_t humanoid,
                       const std::string& path);

}  // namespace crowdik
