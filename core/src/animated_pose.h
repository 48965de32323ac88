// AnimatedPose of docs/ALGORITHM.md, the one forward kinematics of crowdik: the CPU solver's
// first stage, ForwardKinematics (crowdik/humanoid.h: the walk and the figures call it) and the
// kernel's AnimatedPose (shaders/humanoid_solver.comp) do the same operations. Inline, in a
// header: the CPU solver runs it per humanoid, and calls across translation units are not
// inlined without LTO.
#pragma once

#include <crowdik/humanoid.h>

#include "fabrik_math.h"

#include <cstdint>

namespace crowdik::detail {

// Every joint's world position p[j] and rotation q[j] from the humanoid's root, its local
// rotations (used normalised) and the rig's offsets times h.scale. Requires a rig ValidateRig
// accepts and rig.joints.size() entries in local, p and q.
inline void AnimatedPose(const Rig& rig, const Humanoid& h, const glm::quat* local, Vec3* p,
                         Quat* q) {
  for (std::uint32_t j = 0; j < rig.info.joint_count; ++j) {
    const RigJoint& joint = rig.joints[j];
    const Quat local_j = QuatNormalize(ToQuat(local[j]));
    if (joint.parent == CROWDIK_NO_PARENT) {
      p[j] = h.root_position_ws;
      q[j] = QuatMul(QuatNormalize(ToQuat(h.root_rotation_ws)), local_j);
    } else {
      q[j] = QuatMul(q[joint.parent], local_j);
      p[j] = p[joint.parent] + QuatRotate(q[joint.parent], joint.offset_ls * h.scale);
    }
  }
}

}  // namespace crowdik::detail
