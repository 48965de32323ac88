// ValidateRig (crowdik/humanoid.h): every field of a Rig, which a caller may edit, checked in
// range and consistent before any solver indexes with it; and the name lookups of Rig.
#include <crowdik/humanoid.h>

#include "validate.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace crowdik {

namespace {

using detail::Finite;

// A joint or chain as messages name it: by its name when the rig has one, else by index.
std::string JointName(const Rig& rig, std::size_t j) {
  return j < rig.joint_names.size() ? "joint '" + rig.joint_names[j] + "'"
                                    : "joint " + std::to_string(j);
}
std::string ChainName(const Rig& rig, std::size_t c) {
  return c < rig.chain_names.size() ? "chain '" + rig.chain_names[c] + "'"
                                    : "chain " + std::to_string(c);
}

// The counts against the layout's maxima and rig.info's copies of them.
std::string CountProblem(const Rig& rig) {
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size(),
                    limits = rig.limits.size();
  if (joints < 1 || joints > CROWDIK_MAX_RIG_JOINTS)
    return "a rig has 1 to " + std::to_string(CROWDIK_MAX_RIG_JOINTS) + " joints, this one " +
           std::to_string(joints);
  if (chains > CROWDIK_MAX_RIG_CHAINS)
    return "a rig has at most " + std::to_string(CROWDIK_MAX_RIG_CHAINS) + " chains, this one " +
           std::to_string(chains);
  if (limits > CROWDIK_MAX_RIG_LIMITS)
    return "a rig has at most " + std::to_string(CROWDIK_MAX_RIG_LIMITS) +
           " joint limits, this one " + std::to_string(limits);
  if (rig.info.joint_count != joints || rig.info.chain_count != chains)
    return "rig.info.joint_count and chain_count must be the sizes of rig.joints and rig.chains";
  return {};
}

// Parents before children, offsets in range, chain indices that exist.
std::string JointProblem(const Rig& rig) {
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    const RigJoint& joint = rig.joints[j];
    if ((j == 0) != (joint.parent == CROWDIK_NO_PARENT) || (j > 0 && joint.parent >= j))
      return JointName(rig, j) +
             ": the root is joint 0 and every other joint's parent comes before it";
    if (!Finite(joint.offset_ls) || std::abs(joint.offset_ls.x) > 2e3f ||
        std::abs(joint.offset_ls.y) > 2e3f || std::abs(joint.offset_ls.z) > 2e3f)
      return JointName(rig, j) + " offset must be finite, within 2000 m";
    if (joint.chain != CROWDIK_NO_CHAIN && joint.chain >= rig.chains.size())
      return JointName(rig, j) + " names a chain that does not exist";
  }
  if (!rig.rest_rotations.empty() && rig.rest_rotations.size() != rig.joints.size())
    return "a rig's rest_rotations hold " + std::to_string(rig.rest_rotations.size()) +
           " rotations, one per joint (" + std::to_string(rig.joints.size()) + ") or none";
  for (std::size_t j = 0; j < rig.rest_rotations.size(); ++j) {
    const glm::quat q = rig.rest_rotations[j];
    const float norm = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
    if (!(std::abs(norm - 1.0f) <= 2e-3f))
      return JointName(rig, j) + " rest rotation must be a unit quaternion";
  }
  return {};
}

// Chain c's joints: a parent path of bones with a direction, each joint in this chain only,
// its limits valid.
std::string ChainJointProblem(const Rig& rig, std::size_t c) {
  const RigChain& chain = rig.chains[c];
  const std::string what = ChainName(rig, c);
  for (std::uint32_t k = 0; k < chain.joint_count; ++k) {
    const std::uint32_t j = chain.joint[k];
    if (j == 0 || j >= rig.joints.size())
      return what + " joint " + std::to_string(k) +
             " must be a joint of the rig other than the root";
    if (rig.joints[j].chain != c)
      return what + ": " + JointName(rig, j) + " does not say it belongs to this chain";
    if (k > 0 && rig.joints[j].parent != chain.joint[k - 1]) return what + " must be a parent path";
    if (k > 0 && !(glm::dot(rig.joints[j].offset_ls, rig.joints[j].offset_ls) >= 1e-8f))
      return what + ": the bone to " + JointName(rig, j) + " has zero length";
    if (chain.limit[k] != CROWDIK_NO_LIMIT &&
        (chain.limit[k] >= rig.limits.size() || !detail::ValidLimit(rig.limits[chain.limit[k]])))
      return what + " limit of " + JointName(rig, j) + " must index a valid limit of rig.limits";
    // A limit that could never act (ALGORITHM.md, "Validate").
    const bool idle = k > chain.effector || (k == chain.effector && k + 1 == chain.joint_count);
    if (idle && chain.limit[k] != CROWDIK_NO_LIMIT && rig.limits[chain.limit[k]].type != 0)
      return what + ": the limit of " + JointName(rig, j) + " could never act: " +
             (k == chain.effector
                  ? "it is the effector and the chain's last joint, with no bone after it to "
                    "bound; remove the limit, or end the chain with a joint after the effector"
                  : "it comes after the effector, which carries it rigidly; remove the limit, "
                    "or make a later joint the effector");
  }
  if (std::count_if(rig.joints.begin(), rig.joints.end(), [c](const RigJoint& j) {
        return j.chain == c;
      }) != static_cast<std::ptrdiff_t>(chain.joint_count))
    return what + ": a joint outside it says it belongs to it";
  return {};
}

// Every chain: roles in solve order (legs, the spine, arms), its joints, its settings in range.
std::string ChainProblem(const Rig& rig) {
  std::uint32_t legs = 0, previous_role = CROWDIK_ROLE_LEG;
  bool spine = false;
  for (std::size_t c = 0; c < rig.chains.size(); ++c) {
    const RigChain& chain = rig.chains[c];
    const std::string what = ChainName(rig, c);
    if (chain.role > CROWDIK_ROLE_ARM) return what + " role must be leg, spine or arm";
    if (chain.role < previous_role)
      return what + " must come earlier: list legs, then the spine, then arms";
    previous_role = chain.role;
    legs += chain.role == CROWDIK_ROLE_LEG;
    if (chain.role == CROWDIK_ROLE_SPINE && std::exchange(spine, true))
      return "a rig has at most one spine chain";
    if (chain.joint_count < 2 || chain.joint_count > CROWDIK_MAX_RIG_CHAIN_JOINTS)
      return what + " must have 2 to " + std::to_string(CROWDIK_MAX_RIG_CHAIN_JOINTS) + " joints";
    if (chain.effector < 1 || chain.effector >= chain.joint_count)
      return what + " effector must be one of its joints after the first";
    if (std::string problem = ChainJointProblem(rig, c); !problem.empty()) return problem;
    if (chain.max_iterations > CROWDIK_MAX_ITERATIONS)
      return what + " max_iterations must be at most " + std::to_string(CROWDIK_MAX_ITERATIONS);
    if (!(Finite(chain.tolerance) && chain.tolerance >= 0.0f) ||
        !(Finite(chain.weight) && chain.weight >= 0.0f) || !detail::Weight(chain.pole_weight))
      return what + ": tolerance and weight must be finite and >= 0, pole_weight in [0, 1]";
    if (!Finite(chain.pole_ms) || !detail::Unit(chain.pole_ms))
      return what + " pole must be a unit direction";
    if (!Finite(chain.heel_ls) || !Finite(chain.toe_ls))
      return what + " heel and toe must be finite";
  }
  if (legs > CROWDIK_MAX_LEGS)
    return "a rig has at most " + std::to_string(CROWDIK_MAX_LEGS) + " legs";
  if (rig.info.leg_count != legs) return "rig.info.leg_count must be the number of leg chains";
  return {};
}

// The sub-base: the spine's effector, and the joint every arm hangs from.
std::string SubBaseProblem(const Rig& rig) {
  const RigInfo& info = rig.info;
  if (info.sub_base != CROWDIK_NO_PARENT && info.sub_base >= rig.joints.size())
    return "rig.info.sub_base must be a joint or none";
  for (std::size_t c = 0; c < rig.chains.size(); ++c) {
    const RigChain& chain = rig.chains[c];
    if (chain.role == CROWDIK_ROLE_SPINE && chain.joint[chain.effector] != info.sub_base)
      return "spine " + ChainName(rig, c) + " must have the sub_base joint as its effector";
    if (chain.role == CROWDIK_ROLE_ARM) {
      // The arm must hang from the sub-base through joints outside every chain, so that
      // forward kinematics can carry its root after the spine moved.
      std::uint32_t j = rig.joints[chain.joint[0]].parent;
      while (j != CROWDIK_NO_PARENT && j != info.sub_base &&
             rig.joints[j].chain == CROWDIK_NO_CHAIN)
        j = rig.joints[j].parent;
      if (j == CROWDIK_NO_PARENT)
        return "arm " + ChainName(rig, c) + " does not hang below the sub_base joint";
      if (j != info.sub_base)
        return "arm " + ChainName(rig, c) + " hangs from " + JointName(rig, j) + " of " +
               ChainName(rig, rig.joints[j].chain) +
               ": an arm must hang from the sub_base through joints outside chains";
    }
  }
  return {};
}

std::string GroundingProblem(const RigInfo& info) {
  const auto positive = [](float v) { return Finite(v) && v > 0.0f; };
  const auto non_negative = [](float v) { return Finite(v) && v >= 0.0f; };
  if (!detail::Weight(info.max_ankle_cos) || !detail::Weight(info.max_ankle_sin) ||
      !detail::UnitPair(info.max_ankle_cos, info.max_ankle_sin) || !non_negative(info.max_step) ||
      !non_negative(info.max_pelvis_drop) || !positive(info.max_offset_speed) ||
      !positive(info.tilt_fade_height) || !positive(info.max_tilt_speed) ||
      !(positive(info.soft_reach) && info.soft_reach <= 1.0f))
    return "grounding: max_step and max_pelvis_drop must be >= 0, max_offset_speed, "
           "tilt_fade_height "
           "and max_tilt_speed > 0, soft_reach in (0, 1], all finite, the ankle's cos and sin a "
           "unit pair "
           "in [0, 1]";
  return {};
}

// ValidateRig's sentence, empty when the rig is usable: the first problem, in this order (each
// check relies on the ones before it for its indices).
std::string RigProblem(const Rig& rig) {
  if (std::string problem = CountProblem(rig); !problem.empty()) return problem;
  if (std::string problem = JointProblem(rig); !problem.empty()) return problem;
  if (std::string problem = ChainProblem(rig); !problem.empty()) return problem;
  if (std::string problem = SubBaseProblem(rig); !problem.empty()) return problem;
  if (std::string problem = GroundingProblem(rig.info); !problem.empty()) return problem;
  return CheckLoopTrips(rig).message;
}

}  // namespace

Error ValidateRig(const Rig& rig) { return InvalidInput(RigProblem(rig)); }

int Rig::JointIndex(std::string_view name) const {
  for (std::size_t i = 0; i < joint_names.size(); ++i)
    if (joint_names[i] == name) return static_cast<int>(i);
  return -1;
}

int Rig::ChainIndex(std::string_view name) const {
  for (std::size_t i = 0; i < chain_names.size(); ++i)
    if (chain_names[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace crowdik
