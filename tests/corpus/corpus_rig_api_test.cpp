// Corpus rows of rigs edited through the API: Rig's fields are public, and ValidateRig refuses
// every edit that would reach an index out of range or solve wrong. Both solvers refuse a batch
// of such a rig in its sentence, prefixed "rig: ", and so does vk::HumanoidSolver::Create; the
// rows named ".animated" animate the frame on the edited rig first (AnimateCrowd checks it
// before it indexes). Each row edits the default rig of BaseHumanoids(): chains leg_l, leg_r,
// spine, arm_l, arm_r (0-4).
#include "corpus_humanoids.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace crowdik::corpus {

namespace {

constexpr std::size_t kLegL = 0, kLegR = 1, kArmL = 3;

// The limit record of joint k of a chain.
JointLimit& LimitOf(HumanoidCase& c, std::size_t chain, std::uint32_t k) {
  return c.rig.limits[c.rig.chains[chain].limit[k]];
}

// The table of this category's rows, one entry each: as long as the category has cases.
std::vector<HumanoidRow> Rows() {
  const Expected grounding = Refused("grounding: max_step and max_pelvis_drop must be >= 0");
  const Expected leg_l_joints = Refused("chain 'leg_l' must have 2 to 16 joints");
  const Expected leg_l_effector =
      Refused("chain 'leg_l' effector must be one of its joints after the first");
  const Expected leg_l_numbers =
      Refused("chain 'leg_l': tolerance and weight must be finite and >= 0");
  const Expected arm_l_numbers =
      Refused("chain 'arm_l': tolerance and weight must be finite and >= 0");
  const Expected leg_l_pole = Refused("chain 'leg_l' pole must be a unit direction");
  const Expected leg_l_sole = Refused("chain 'leg_l' heel and toe must be finite");
  const Expected calf_l_limit =
      Refused("chain 'leg_l' limit of joint 'calf_l' must index a valid limit");
  return {
      // A leg count of 5 through the API: one clear error naming the field.
      {"rig.api.leg_count.5", [](HumanoidCase& c) { c.rig.info.leg_count = 5; },
       Refused("rig.info.leg_count must be the number of leg chains")},
      {"rig.api.leg_count.0", [](HumanoidCase& c) { c.rig.info.leg_count = 0; },
       Refused("rig.info.leg_count")},
      {"rig.api.legs.5",
       [](HumanoidCase& c) {
         for (RigChain& chain : c.rig.chains) chain.role = CROWDIK_ROLE_LEG;
         c.rig.info.leg_count = 5;
       },
       Refused("a rig has at most 4 legs")},
      {"rig.api.joint_count.40", [](HumanoidCase& c) { c.rig.info.joint_count = 40; },
       Refused(
           "rig.info.joint_count and chain_count must be the sizes of rig.joints and rig.chains")},
      {"rig.api.chain_count.uint32_max",
       [](HumanoidCase& c) { c.rig.info.chain_count = UINT32_MAX; },
       Refused("rig.info.joint_count and chain_count")},
      {"rig.api.joints.65",
       [](HumanoidCase& c) {
         while (c.rig.joints.size() < CROWDIK_MAX_RIG_JOINTS + 1)
           c.rig.joints.push_back({0, glm::vec3(0.1f), CROWDIK_NO_CHAIN});
         c.rig.info.joint_count = CROWDIK_MAX_RIG_JOINTS + 1;
       },
       Refused("a rig has 1 to 64 joints, this one 65")},
      {"rig.api.joints.empty",
       [](HumanoidCase& c) {
         c.rig.joints.clear();
         c.rig.info.joint_count = 0;
       },
       Refused("a rig has 1 to 64 joints, this one 0")},
      {"rig.api.chains.9",
       [](HumanoidCase& c) {
         while (c.rig.chains.size() < CROWDIK_MAX_RIG_CHAINS + 1)
           c.rig.chains.push_back(c.rig.chains.back());
         c.rig.info.chain_count = CROWDIK_MAX_RIG_CHAINS + 1;
       },
       Refused("a rig has at most 8 chains, this one 9")},
      {"rig.api.limits.65",
       [](HumanoidCase& c) { c.rig.limits.resize(CROWDIK_MAX_RIG_LIMITS + 1, c.rig.limits[0]); },
       Refused("a rig has at most 64 joint limits, this one 65")},
      {"rig.api.parent.1000", [](HumanoidCase& c) { c.rig.joints[5].parent = 1000; },
       Refused("joint 'head': the root is joint 0 and every other joint's parent comes before it")},
      // The same edits with the frame animated on the edited rig: the walk checks the rig
      // before it indexes (every walker a NaN root), the solvers refuse it in its sentence.
      {"rig.api.parent.1000.animated", [](HumanoidCase& c) { c.rig.joints[5].parent = 1000; },
       Refused("joint 'head': the root is joint 0 and every other joint's parent comes before it"),
       nullptr, true},
      {"rig.api.joint_count.40.animated", [](HumanoidCase& c) { c.rig.info.joint_count = 40; },
       Refused(
           "rig.info.joint_count and chain_count must be the sizes of rig.joints and rig.chains"),
       nullptr, true},
      {"rig.api.chain.effector.uint32_max.animated",
       [](HumanoidCase& c) { c.rig.chains[kLegL].effector = UINT32_MAX; }, leg_l_effector, nullptr,
       true},
      {"rig.api.chain.joint.200.animated",
       [](HumanoidCase& c) { c.rig.chains[kLegL].joint[1] = 200; },
       Refused("chain 'leg_l' joint 1 must be a joint of the rig other than the root"), nullptr,
       true},
      {"rig.api.parent.after_child", [](HumanoidCase& c) { c.rig.joints[1].parent = 3; },
       Refused("joint 'spine_01': the root")},
      {"rig.api.parent.none_on_a_child",
       [](HumanoidCase& c) { c.rig.joints[4].parent = CROWDIK_NO_PARENT; },
       Refused("joint 'neck': the root")},
      {"rig.api.parent.on_the_root", [](HumanoidCase& c) { c.rig.joints[0].parent = 0; },
       Refused("joint 'pelvis': the root")},
      {"rig.api.offset.nan", [](HumanoidCase& c) { c.rig.joints[3].offset_ls.y = kNaN; },
       Refused("joint 'chest' offset must be finite, within 2000 m")},
      {"rig.api.offset.3000", [](HumanoidCase& c) { c.rig.joints[9].offset_ls.x = 3000.0f; },
       Refused("joint 'hand_l' offset must be finite, within 2000 m")},
      {"rig.api.joint.chain_past_the_end", [](HumanoidCase& c) { c.rig.joints[6].chain = 7; },
       Refused("joint 'clavicle_l' names a chain that does not exist")},
      {"rig.api.joint.claims_a_chain", [](HumanoidCase& c) { c.rig.joints[6].chain = 2; },
       Refused("chain 'spine': a joint outside it says it belongs to it")},
      {"rig.api.sub_base.99", [](HumanoidCase& c) { c.rig.info.sub_base = 99; },
       Refused("rig.info.sub_base must be a joint or none")},
      {"rig.api.sub_base.none", [](HumanoidCase& c) { c.rig.info.sub_base = CROWDIK_NO_PARENT; },
       Refused("spine chain 'spine' must have the sub_base joint as its effector")},
      {"rig.api.chain.joint.200", [](HumanoidCase& c) { c.rig.chains[kLegL].joint[1] = 200; },
       Refused("chain 'leg_l' joint 1 must be a joint of the rig other than the root")},
      {"rig.api.chain.joint.root", [](HumanoidCase& c) { c.rig.chains[kLegL].joint[0] = 0; },
       Refused("chain 'leg_l' joint 0 must be a joint of the rig other than the root")},
      {"rig.api.chain.joint.of_another_chain",
       [](HumanoidCase& c) { c.rig.chains[kLegL].joint[3] = 21; },
       Refused("chain 'leg_l': joint 'toe_r' does not say it belongs to this chain")},
      {"rig.api.chain.joint_count.17",
       [](HumanoidCase& c) { c.rig.chains[kLegL].joint_count = 17; }, leg_l_joints},
      {"rig.api.chain.joint_count.zero",
       [](HumanoidCase& c) { c.rig.chains[kLegL].joint_count = 0; }, leg_l_joints},
      {"rig.api.chain.joint_count.uint32_max",
       [](HumanoidCase& c) { c.rig.chains[kLegL].joint_count = UINT32_MAX; }, leg_l_joints},
      {"rig.api.chain.effector.zero", [](HumanoidCase& c) { c.rig.chains[kLegL].effector = 0; },
       leg_l_effector},
      {"rig.api.chain.effector.uint32_max",
       [](HumanoidCase& c) { c.rig.chains[kLegL].effector = UINT32_MAX; }, leg_l_effector},
      {"rig.api.chain.role.7", [](HumanoidCase& c) { c.rig.chains[kLegL].role = 7; },
       Refused("chain 'leg_l' role must be leg, spine or arm")},
      {"rig.api.chain.role.arm_before_leg",
       [](HumanoidCase& c) { c.rig.chains[kLegL].role = CROWDIK_ROLE_ARM; },
       Refused("chain 'leg_r' must come earlier: list legs, then the spine, then arms")},
      {"rig.api.chain.role.two_spines",
       [](HumanoidCase& c) { c.rig.chains[kArmL].role = CROWDIK_ROLE_SPINE; },
       Refused("a rig has at most one spine chain")},
      {"rig.api.chain.bone.zero_length",
       [](HumanoidCase& c) { c.rig.joints[16].offset_ls = glm::vec3(0.0f); },
       Refused("chain 'leg_l': the bone to joint 'foot_l' has zero length")},
      {"rig.api.chain.arm_not_below_sub_base", [](HumanoidCase& c) { c.rig.joints[10].parent = 0; },
       Refused("arm chain 'arm_r' does not hang below the sub_base joint")},
      {"rig.api.chain.limit.past_the_end",
       [](HumanoidCase& c) { c.rig.chains[kLegL].limit[1] = 50; }, calf_l_limit},
      {"rig.api.chain.limit.uint32_max_minus_1",
       [](HumanoidCase& c) { c.rig.chains[kLegL].limit[1] = UINT32_MAX - 1; }, calf_l_limit},
      {"rig.api.limit.unknown_type", [](HumanoidCase& c) { LimitOf(c, kLegL, 0).type = 64; },
       Refused("chain 'leg_l' limit of joint 'thigh_l' must index a valid limit")},
      {"rig.api.limit.axis.nan", [](HumanoidCase& c) { LimitOf(c, kLegL, 1).axis_ls.x = kNaN; },
       calf_l_limit},
      {"rig.api.limit.hinge_and_cone",
       [](HumanoidCase& c) { LimitOf(c, kArmL, 1).type |= CROWDIK_LIMIT_CONE; },
       Refused("chain 'arm_l' limit of joint 'lowerarm_l' must index a valid limit")},
      {"rig.api.chain.max_iterations.2000",
       [](HumanoidCase& c) { c.rig.chains[kLegL].max_iterations = 2000; },
       Refused("chain 'leg_l' max_iterations must be at most 1024")},
      // Every chain at 1,024 iterations: more loop trips than llvmpipe runs in a dispatch.
      {"rig.api.loop_budget",
       [](HumanoidCase& c) {
         for (RigChain& chain : c.rig.chains) chain.max_iterations = CROWDIK_MAX_ITERATIONS;
       },
       Refused("the rig's chains iterate too long for one kernel dispatch")},
      {"rig.api.chain.tolerance.nan", [](HumanoidCase& c) { c.rig.chains[kLegL].tolerance = kNaN; },
       leg_l_numbers},
      {"rig.api.chain.tolerance.negative",
       [](HumanoidCase& c) { c.rig.chains[kLegL].tolerance = -1e-3f; }, leg_l_numbers},
      {"rig.api.chain.weight.-1", [](HumanoidCase& c) { c.rig.chains[kArmL].weight = -1.0f; },
       arm_l_numbers},
      {"rig.api.chain.weight.inf", [](HumanoidCase& c) { c.rig.chains[kArmL].weight = kInf; },
       arm_l_numbers},
      {"rig.api.chain.pole_weight.1.5",
       [](HumanoidCase& c) { c.rig.chains[kLegL].pole_weight = 1.5f; }, leg_l_numbers},
      {"rig.api.chain.pole.nan", [](HumanoidCase& c) { c.rig.chains[kLegL].pole_ms.x = kNaN; },
       leg_l_pole},
      {"rig.api.chain.pole.zero",
       [](HumanoidCase& c) { c.rig.chains[kLegL].pole_ms = glm::vec3(0.0f); }, leg_l_pole},
      {"rig.api.chain.heel.nan", [](HumanoidCase& c) { c.rig.chains[kLegL].heel_ls.y = kNaN; },
       leg_l_sole},
      {"rig.api.chain.toe.inf", [](HumanoidCase& c) { c.rig.chains[kLegR].toe_ls.z = kInf; },
       Refused("chain 'leg_r' heel and toe must be finite")},
      {"rig.api.grounding.max_offset_speed.nan",
       [](HumanoidCase& c) { c.rig.info.max_offset_speed = kNaN; }, grounding},
      {"rig.api.grounding.max_step.-1", [](HumanoidCase& c) { c.rig.info.max_step = -1.0f; },
       grounding},
      {"rig.api.grounding.max_pelvis_drop.nan",
       [](HumanoidCase& c) { c.rig.info.max_pelvis_drop = kNaN; }, grounding},
      {"rig.api.grounding.tilt_fade_height.zero",
       [](HumanoidCase& c) { c.rig.info.tilt_fade_height = 0.0f; }, grounding},
      {"rig.api.grounding.max_tilt_speed.inf",
       [](HumanoidCase& c) { c.rig.info.max_tilt_speed = kInf; }, grounding},
      {"rig.api.grounding.soft_reach.2", [](HumanoidCase& c) { c.rig.info.soft_reach = 2.0f; },
       grounding},
      {"rig.api.grounding.soft_reach.zero", [](HumanoidCase& c) { c.rig.info.soft_reach = 0.0f; },
       grounding},
      {"rig.api.grounding.max_ankle_cos.2",
       [](HumanoidCase& c) { c.rig.info.max_ankle_cos = 2.0f; }, grounding},
  };
}

[[maybe_unused]] const bool kRegistered = AddHumanoidRows("rig_api", Rows());

// The default rig with only the chains `keep`, every joint's chain renumbered: a rig that
// ValidateRig accepts, with fewer chains.
Rig KeepChains(const std::vector<std::uint32_t>& keep) {
  const Rig& full = DefaultHumanoidRig();
  Rig rig = full;
  rig.chains.clear(), rig.chain_names.clear();
  rig.info.leg_count = 0;
  for (const std::uint32_t c : keep) {
    rig.chains.push_back(full.chains[c]);
    rig.chain_names.push_back(full.chain_names[c]);
    rig.info.leg_count += full.chains[c].role == CROWDIK_ROLE_LEG;
  }
  rig.info.chain_count = static_cast<std::uint32_t>(keep.size());
  for (RigJoint& joint : rig.joints) {
    const auto at = std::find(keep.begin(), keep.end(), joint.chain);
    joint.chain =
        at == keep.end() ? CROWDIK_NO_CHAIN : static_cast<std::uint32_t>(at - keep.begin());
  }
  return rig;
}

// Rigs the solvers take and the crowd animators refuse (the walk plants feet): ValidateCrowdInputs
// says why, and AnimateCrowd gives every walker of BaseHumanoids() a NaN root (which the solvers
// flag INVALID). Checked on the CPU: the animators have no kernel.
struct AnimatorRow {
  const char* name;
  std::vector<std::uint32_t> chains;
  Expected expected;
};

std::string CheckAnimatorRow(const AnimatorRow& row) {
  HumanoidCase c = BaseHumanoids();
  c.rig = KeepChains(row.chains);
  Report report;
  if (Error valid = ValidateRig(c.rig)) report.Add("ValidateRig refuses the rig: ", valid.message);
  CheckRefusal(row.expected, ValidateCrowdInputs(c.rig, c.terrain), "ValidateCrowdInputs", report);
  AnimateCrowd(c.rig, c.terrain, c.walkers, c.time, c.dt, c.humanoids, c.locals, c.targets);
  for (std::size_t h = 0; h < c.humanoids.size(); ++h)
    if (!std::isnan(c.humanoids[h].root_position_ws.x))
      report.Add("AnimateCrowd: walker ", h, " has a root that is not NaN");
  if (c.humanoids.size() != c.walkers.size())
    report.Add("AnimateCrowd: ", c.humanoids.size(), " humanoids for ", c.walkers.size(),
               " walkers");
  return report.text();
}

[[maybe_unused]] const bool kAnimatorRows = [] {
  const std::vector<AnimatorRow> rows = {
      {"rig.api.chains.none.animated",
       {},
       Refused("rig: the rig has no chains; the crowd "
               "animators plant feet on leg chains")},
      {"rig.api.chains.no_leg.animated",
       {2, 3, 4},
       Refused("rig: none of the rig's 3 chains is a leg; the crowd animators plant feet")},
  };
  for (const AnimatorRow& row : rows)
    RegisterRow({row.name, "rig_api", row.expected.outcome, nullptr},
                [row] { return CheckAnimatorRow(row); });
  return true;
}();

}  // namespace

}  // namespace crowdik::corpus
