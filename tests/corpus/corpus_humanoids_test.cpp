// Corpus rows of humanoid batches: spans ValidateHumanoidBatch refuses, and humanoids the
// solvers flag INVALID (docs/ALGORITHM.md, "ValidateHumanoid") beside their neighbours, solved
// bit for bit as without them. Each row damages humanoid kSubjectHumanoid of BaseHumanoids()
// unless it names others.
#include "corpus_humanoids.h"

#include <cmath>

namespace crowdik::corpus {

namespace {

const std::vector<std::size_t> kSubjectOnly{kSubjectHumanoid};

Humanoid& Subject(HumanoidCase& c) { return c.humanoids[kSubjectHumanoid]; }
GroundState& SubjectState(HumanoidCase& c) { return c.states[kSubjectHumanoid]; }
glm::quat& SubjectLocal(HumanoidCase& c, const char* joint) {
  return c
      .locals[kSubjectHumanoid * c.joints() + static_cast<std::size_t>(c.rig.JointIndex(joint))];
}
HumanoidTarget& SubjectTarget(HumanoidCase& c, const char* chain) {
  return c
      .targets[kSubjectHumanoid * c.chains() + static_cast<std::size_t>(c.rig.ChainIndex(chain))];
}

// The table of this category's rows, one entry each: as long as the category has cases.
std::vector<HumanoidRow> Rows() {
  std::vector<HumanoidRow> rows = {
      {"humanoid.clean", [](HumanoidCase&) {}, Solved()},
      {"humanoid.batch.empty",
       [](HumanoidCase& c) {
         c.walkers.clear(), c.reaching.clear(), c.states.clear();
         Animate(c);
       },
       Solved()},
      {"humanoid.batch.one",
       [](HumanoidCase& c) {
         c.walkers.resize(1), c.reaching.resize(1), c.states.resize(1);
         Animate(c);
       },
       Solved()},
      {"humanoid.batch.no_rig", [](HumanoidCase& c) { c.no_rig = true; },
       Refused("the batch needs a rig and a terrain")},
      {"humanoid.batch.locals_short", [](HumanoidCase& c) { c.locals.pop_back(); },
       Refused("locals has 351 entries, 352 expected")},
      {"humanoid.batch.targets_long",
       [](HumanoidCase& c) { c.targets.push_back(c.targets.back()); },
       Refused("targets has 81 entries, 80 expected")},
      {"humanoid.batch.states_empty", [](HumanoidCase& c) { c.states.clear(); },
       Refused("states has 0 entries, 16 expected")},
      {"humanoid.output.poses_short", [](HumanoidCase& c) { --c.poses; },
       Refused("output.poses has 351 entries")},
      {"humanoid.output.chain_statuses_empty", [](HumanoidCase& c) { c.chain_statuses = 0; },
       Refused("output.chain_statuses has 0 entries")},
      {"humanoid.output.statuses_long", [](HumanoidCase& c) { ++c.statuses; },
       Refused("output.statuses has 17 entries")},
      {"humanoid.root_position.1e9", [](HumanoidCase& c) { Subject(c).root_position_ws.z = 1e9f; },
       Solved()},
      {"humanoid.root_position.past_1e9",
       [](HumanoidCase& c) { Subject(c).root_position_ws.z = std::nextafter(1e9f, 2e9f); },
       Invalid(kSubjectOnly)},
      {"humanoid.root_rotation.x.nan",
       [](HumanoidCase& c) { Subject(c).root_rotation_ws.x = kNaN; }, Invalid(kSubjectOnly)},
      {"humanoid.root_rotation.norm2_1.0009",
       [](HumanoidCase& c) { Subject(c).root_rotation_ws *= std::sqrt(1.0009f); }, Solved()},
      {"humanoid.root_rotation.norm2_1.0011",
       [](HumanoidCase& c) { Subject(c).root_rotation_ws *= std::sqrt(1.0011f); },
       Invalid(kSubjectOnly)},
      {"humanoid.root_rotation.norm2_0.9989",
       [](HumanoidCase& c) { Subject(c).root_rotation_ws *= std::sqrt(0.9989f); },
       Invalid(kSubjectOnly)},
      {"humanoid.scale.zero", [](HumanoidCase& c) { Subject(c).scale = 0.0f; },
       Invalid(kSubjectOnly)},
      {"humanoid.scale.negative", [](HumanoidCase& c) { Subject(c).scale = -1.0f; },
       Invalid(kSubjectOnly)},
      {"humanoid.scale.1000", [](HumanoidCase& c) { Subject(c).scale = 1000.0f; }, Solved()},
      {"humanoid.scale.past_1000",
       [](HumanoidCase& c) { Subject(c).scale = std::nextafter(1000.0f, 2000.0f); },
       Invalid(kSubjectOnly)},
      {"humanoid.local.nan", [](HumanoidCase& c) { SubjectLocal(c, "calf_r").y = kNaN; },
       Invalid(kSubjectOnly)},
      {"humanoid.local.zero",
       [](HumanoidCase& c) { SubjectLocal(c, "spine_02") = glm::quat(0, 0, 0, 0); },
       Invalid(kSubjectOnly)},
      {"humanoid.local.norm2_1.0009",
       [](HumanoidCase& c) { SubjectLocal(c, "hand_l") *= std::sqrt(1.0009f); }, Solved()},
      {"humanoid.local.norm2_1.0011",
       [](HumanoidCase& c) { SubjectLocal(c, "hand_l") *= std::sqrt(1.0011f); },
       Invalid(kSubjectOnly)},
      {"humanoid.target.position.nan",
       [](HumanoidCase& c) { SubjectTarget(c, "arm_r").position_ws.z = kNaN; },
       Invalid(kSubjectOnly)},
      {"humanoid.target.position.past_1e9",
       [](HumanoidCase& c) { SubjectTarget(c, "arm_l").position_ws.x = -2e9f; },
       Invalid(kSubjectOnly)},
      {"humanoid.leg_target.position.inf",
       [](HumanoidCase& c) { SubjectTarget(c, "leg_l").position_ws.y = kInf; },
       Invalid(kSubjectOnly)},
      {"humanoid.target.weight.nan",
       [](HumanoidCase& c) { SubjectTarget(c, "arm_l").weight = kNaN; }, Invalid(kSubjectOnly)},
      {"humanoid.target.weight.negative",
       [](HumanoidCase& c) { SubjectTarget(c, "arm_r").weight = -0.1f; }, Invalid(kSubjectOnly)},
      {"humanoid.target.weight.above_one",
       [](HumanoidCase& c) { SubjectTarget(c, "spine").weight = 1.5f; }, Invalid(kSubjectOnly)},
      {"humanoid.target.rotation_weight.nan",
       [](HumanoidCase& c) { SubjectTarget(c, "arm_l").rotation_weight = kNaN; },
       Invalid(kSubjectOnly)},
      {"humanoid.target.rotation.norm2_1.0011",
       [](HumanoidCase& c) { SubjectTarget(c, "arm_r").rotation_ws *= std::sqrt(1.0011f); },
       Invalid(kSubjectOnly)},
      {"humanoid.dt.nan", [](HumanoidCase& c) { Subject(c).dt = kNaN; }, Invalid(kSubjectOnly)},
      {"humanoid.dt.negative", [](HumanoidCase& c) { Subject(c).dt = -0.01f; },
       Invalid(kSubjectOnly)},
      {"humanoid.dt.past_one", [](HumanoidCase& c) { Subject(c).dt = std::nextafter(1.0f, 2.0f); },
       Invalid(kSubjectOnly)},
      {"humanoid.dt.zero", [](HumanoidCase& c) { Subject(c).dt = 0.0f; }, Solved()},
      {"humanoid.dt.one", [](HumanoidCase& c) { Subject(c).dt = 1.0f; }, Solved()},
      {"humanoid.ground_weight.nan", [](HumanoidCase& c) { Subject(c).ground_weight = kNaN; },
       Invalid(kSubjectOnly)},
      {"humanoid.ground_weight.1.5", [](HumanoidCase& c) { Subject(c).ground_weight = 1.5f; },
       Invalid(kSubjectOnly)},
      {"humanoid.ground_weight.-0.5", [](HumanoidCase& c) { Subject(c).ground_weight = -0.5f; },
       Invalid(kSubjectOnly)},
      {"humanoid.ground_weight.zero", [](HumanoidCase& c) { Subject(c).ground_weight = 0.0f; },
       Solved()},
      {"humanoid.floor_y.nan", [](HumanoidCase& c) { Subject(c).floor_y[0] = kNaN; },
       Invalid(kSubjectOnly)},
      {"humanoid.floor_y.past_1e9", [](HumanoidCase& c) { Subject(c).floor_y[1] = -2e9f; },
       Invalid(kSubjectOnly)},
      // The rig has 2 legs: floor_y of legs 2 and 3 is not read.
      {"humanoid.floor_y.unused_leg.nan", [](HumanoidCase& c) { Subject(c).floor_y[3] = kNaN; },
       Solved()},
      {"humanoid.state.pelvis_offset.nan",
       [](HumanoidCase& c) { SubjectState(c).pelvis_offset = kNaN; }, Invalid(kSubjectOnly)},
      {"humanoid.state.pelvis_offset.-1e30",
       [](HumanoidCase& c) { SubjectState(c).pelvis_offset = -1e30f; }, Invalid(kSubjectOnly)},
      {"humanoid.state.pelvis_offset.1e6",
       [](HumanoidCase& c) { SubjectState(c).pelvis_offset = 1e6f; }, Solved()},
      {"humanoid.state.foot_offset.inf",
       [](HumanoidCase& c) { SubjectState(c).foot_offset[1] = kInf; }, Invalid(kSubjectOnly)},
      // Every leg slot of a ground state is checked, used or not (the state is passed through).
      {"humanoid.state.foot_offset.unused_leg.nan",
       [](HumanoidCase& c) { SubjectState(c).foot_offset[3] = kNaN; }, Invalid(kSubjectOnly)},
      {"humanoid.state.tilt.off_disc",
       [](HumanoidCase& c) {
         SubjectState(c).foot_tilt_x[0] = SubjectState(c).foot_tilt_z[0] = 0.75f;
       },
       Invalid(kSubjectOnly)},
      {"humanoid.state.tilt.nan", [](HumanoidCase& c) { SubjectState(c).foot_tilt_z[1] = kNaN; },
       Invalid(kSubjectOnly)},
      {"humanoid.state.tilt.on_circle",
       [](HumanoidCase& c) {
         SubjectState(c).foot_tilt_x[1] = 1.0f, SubjectState(c).foot_tilt_z[1] = 0.0f;
       },
       Solved()},
      {"humanoid.invalid.first_middle_last",
       [](HumanoidCase& c) {
         for (const std::size_t h : {std::size_t{0}, kSubjectHumanoid, kHumanoidCount - 1})
           c.humanoids[h].scale = kNaN;
       },
       Invalid({0, kSubjectHumanoid, kHumanoidCount - 1})},
      {"humanoid.invalid.all",
       [](HumanoidCase& c) {
         for (Humanoid& h : c.humanoids) h.dt = -1.0f;
       },
       Invalid({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15})},
  };
  // The root position meets every bad float value (a denormal is a valid coordinate).
  for (const BadFloat& bad : kBadFloats) {
    const float value = bad.value;
    rows.push_back({std::string("humanoid.root_position.") + bad.name,
                    [value](HumanoidCase& c) { Subject(c).root_position_ws.y = value; },
                    value == kDenormal ? Solved() : Invalid(kSubjectOnly)});
  }
  // And the scale (a denormal is > 0, a valid scale: a humanoid of 1e-45 m).
  for (const BadFloat& bad : kBadFloats) {
    const float value = bad.value;
    rows.push_back({std::string("humanoid.scale.") + bad.name,
                    [value](HumanoidCase& c) { Subject(c).scale = value; },
                    value == kDenormal ? Solved() : Invalid(kSubjectOnly)});
  }
  return rows;
}

[[maybe_unused]] const bool kRegistered = AddHumanoidRows("humanoids", Rows());

}  // namespace

}  // namespace crowdik::corpus
