// The chain batch's structural check and the joint-limit builders (crowdik/chain.h).
#include <crowdik/chain.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace crowdik {

namespace {

// Hinge ranges narrower than this (radians) are locked, ranges within this of a full turn free.
constexpr float kHingeTinyWidth = 1e-5f;

// A limit that could never act (ALGORITHM.md, "Validate"): on a joint after chain c's effector,
// which CarryTail carries rigidly, or on an effector that is the chain's last joint, with no
// bone to bound. Chains whose effector is out of range are left to be flagged INVALID.
std::string IdleLimitProblem(const ChainBatch& batch, std::size_t c) {
  const Chain& chain = batch.chains[c];
  if (chain.effector < 1 || chain.effector >= chain.joint_count) return {};
  const std::uint32_t last = chain.joint_count - 1;
  for (std::uint32_t i = chain.effector == last ? last : chain.effector + 1; i <= last; ++i) {
    const std::uint32_t limit = batch.joints[chain.joint_offset + i].limit;
    if (limit == CROWDIK_NO_LIMIT || limit >= batch.limits.size() || batch.limits[limit].type == 0)
      continue;
    const std::string where = "chain " + std::to_string(c) + ": joint " + std::to_string(i);
    if (i == chain.effector)
      return where + ", its effector, is its last joint, so its limit " + std::to_string(limit) +
             " has no bone to bound and could never act; remove the limit or give the chain a "
             "joint after the effector";
    return where + " comes after the effector (joint " + std::to_string(chain.effector) +
           "), which carries it rigidly, so its limit " + std::to_string(limit) +
           " could never act; remove the limit or move the effector past the joint";
  }
  return {};
}

// ValidateBatch's sentence, empty when the batch is usable.
std::string BatchProblem(const ChainBatch& batch, const ChainOutput& output) {
  if (output.poses.size() != batch.joints.size())
    return "output.poses has " + std::to_string(output.poses.size()) + " entries, batch.joints " +
           std::to_string(batch.joints.size());
  if (output.statuses.size() != batch.chains.size())
    return "output.statuses has " + std::to_string(output.statuses.size()) +
           " entries, batch.chains " + std::to_string(batch.chains.size());
  std::uint64_t previous_end = 0;
  for (std::size_t c = 0; c < batch.chains.size(); ++c) {
    const Chain& chain = batch.chains[c];
    const std::uint64_t begin = chain.joint_offset;
    const std::uint64_t end = begin + chain.joint_count;
    if (chain.joint_count > CROWDIK_MAX_JOINTS)
      return "chain " + std::to_string(c) + " has " + std::to_string(chain.joint_count) +
             " joints, more than CROWDIK_MAX_JOINTS (" + std::to_string(CROWDIK_MAX_JOINTS) + ")";
    if (end > batch.joints.size())
      return "chain " + std::to_string(c) + ": joints [" + std::to_string(begin) + ", " +
             std::to_string(end) + ") pass the end of batch.joints (" +
             std::to_string(batch.joints.size()) + ")";
    if (begin < previous_end)
      return "chain " + std::to_string(c) + ": joint_offset " + std::to_string(begin) +
             " overlaps or precedes the previous chain's joints (which end at " +
             std::to_string(previous_end) + "); chains must index ascending, disjoint ranges";
    previous_end = end;
    if (std::string problem = IdleLimitProblem(batch, c); !problem.empty()) return problem;
  }
  return {};
}

}  // namespace

Error ValidateBatch(const ChainBatch& batch, const ChainOutput& output) {
  return InvalidInput(BatchProblem(batch, output));
}

JointLimit HingeLimit(glm::vec3 axis_ls, glm::vec3 reference_ls, float min_angle, float max_angle) {
  JointLimit l{};
  l.type = CROWDIK_LIMIT_HINGE;
  l.axis_ls = axis_ls;
  l.reference_ls = reference_ls;
  const float width = max_angle - min_angle;
  // A full turn or more constrains nothing: no hinge (the rounded sines of min and min + 2 pi
  // differ, and would make a tiny arc of it).
  if (width >= 2.0f * std::numbers::pi_v<float> - kHingeTinyWidth) l.type = 0;
  // A range too narrow for the range test to tell from its complement locks the joint at its
  // middle: the solvers read equal ends as a locked joint.
  const bool locked = width < kHingeTinyWidth;
  const float lo = locked ? 0.5f * (min_angle + max_angle) : min_angle;
  const float hi = locked ? lo : max_angle;
  l.hinge_min_cos = std::cos(lo);
  l.hinge_min_sin = std::sin(lo);
  l.hinge_max_cos = std::cos(hi);
  l.hinge_max_sin = std::sin(hi);
  return l;
}

JointLimit ConeLimit(glm::vec3 axis_ls, float half_angle) {
  JointLimit l{};
  l.type = CROWDIK_LIMIT_CONE;
  l.axis_ls = axis_ls;
  l.cone_cos = std::cos(half_angle);
  l.cone_sin = std::sin(half_angle);
  return l;
}

JointLimit TwistLimit(JointLimit limit, float min_angle, float max_angle) {
  limit.type |= CROWDIK_LIMIT_TWIST;
  // cos(pi / 2) rounds to -4e-8 in float; the half angles are within [-pi/2, pi/2].
  limit.twist_min_half_cos = std::max(0.0f, std::cos(0.5f * min_angle));
  limit.twist_min_half_sin = std::sin(0.5f * min_angle);
  limit.twist_max_half_cos = std::max(0.0f, std::cos(0.5f * max_angle));
  limit.twist_max_half_sin = std::sin(0.5f * max_angle);
  return limit;
}

}  // namespace crowdik
