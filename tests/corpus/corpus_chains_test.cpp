// Corpus rows of chain batches: counts, indices and spans that ValidateBatch refuses, chains
// that the solvers flag INVALID (docs/ALGORITHM.md, "Validate"), and the extremes that are
// still valid. Each row damages chain kSubject of BaseChains() unless it names another.
#include "corpus_chains.h"

#include <cmath>
#include <glm/gtc/quaternion.hpp>

namespace crowdik::corpus {

namespace {

const std::vector<std::size_t> kSubjectOnly{kSubject};

// A float field of the subject chain or of one of its joints.
struct FloatField {
  const char* name;
  std::function<void(ChainCase&, float)> put;
  bool any_non_negative;  // a tolerance: every finite value >= 0 is valid, FLT_MAX too
};

std::vector<FloatField> FloatFields() {
  return {
      {"target_position.x", [](ChainCase& c, float v) { Subject(c).target_position_ws.x = v; },
       false},
      {"tolerance", [](ChainCase& c, float v) { Subject(c).tolerance = v; }, true},
      {"target_rotation.x", [](ChainCase& c, float v) { Subject(c).target_rotation_ws.x = v; },
       false},
      {"orientation_weight", [](ChainCase& c, float v) { Subject(c).orientation_weight = v; },
       false},
      {"pole_direction.y", [](ChainCase& c, float v) { Subject(c).pole_direction_ws.y = v; },
       false},
      {"pole_weight", [](ChainCase& c, float v) { Subject(c).pole_weight = v; }, false},
      {"root_parent_rotation.x",
       [](ChainCase& c, float v) { Subject(c).root_parent_rotation_ws.x = v; }, false},
      {"ik_weight", [](ChainCase& c, float v) { Subject(c).ik_weight = v; }, false},
      {"joint.position.y", [](ChainCase& c, float v) { SubjectJoint(c, 2).position_ws.y = v; },
       false},
      {"joint.rotation.x", [](ChainCase& c, float v) { SubjectJoint(c, 1).rotation_ws.x = v; },
       false},
      {"joint.orientation_weight",
       [](ChainCase& c, float v) { SubjectJoint(c, 3).orientation_weight = v; }, false},
      // The tail joint (past the effector, carried rigidly) is checked like the others.
      {"tail_joint.position.z", [](ChainCase& c, float v) { SubjectJoint(c, 5).position_ws.z = v; },
       false},
  };
}

// A rotation of the subject, which a row scales off unit length.
struct RotationField {
  const char* name;
  std::function<glm::quat&(ChainCase&)> get;
};

// The table of this category's rows, one entry each: as long as the category has cases.
std::vector<ChainRow> Rows() {
  std::vector<ChainRow> rows = {
      {"chain.clean", [](ChainCase&) {}, Solved()},
      {"chain.batch.empty", [](ChainCase& c) { c = ChainCase{}; }, Solved()},
      {"chain.batch.unreferenced_joints",
       [](ChainCase& c) {
         c.set.joints.insert(c.set.joints.end(), 3, c.set.joints.back());
         c.poses = c.set.joints.size();
       },
       Solved()},
      {"chain.joint_count.zero", [](ChainCase& c) { Subject(c).joint_count = 0; },
       Invalid(kSubjectOnly)},
      // The last chain empty and past its joints' end: a valid batch, the chain INVALID.
      {"chain.joint_count.zero.at_the_end",
       [](ChainCase& c) {
         c.set.chains.back().joint_count = 0;
         c.set.chains.back().joint_offset = static_cast<std::uint32_t>(c.set.joints.size());
       },
       Invalid({kChainCount - 1})},
      {"chain.joint_count.one", [](ChainCase& c) { Subject(c).joint_count = 1; },
       Invalid(kSubjectOnly)},
      {"chain.joint_count.two", [](ChainCase& c) { ResizeSubject(c, 2); }, Solved()},
      {"chain.joint_count.max", [](ChainCase& c) { ResizeSubject(c, CROWDIK_MAX_JOINTS); },
       Solved()},
      // The longest solve there is: the kernel splits it over dispatches (layout.h).
      {"chain.joint_count.max.iterations_max",
       [](ChainCase& c) {
         ResizeSubject(c, CROWDIK_MAX_JOINTS);
         Subject(c).max_iterations = CROWDIK_MAX_ITERATIONS;
         Subject(c).tolerance = 0.0f;
       },
       Solved()},
      {"chain.joint_count.max_plus_1",
       [](ChainCase& c) { ResizeSubject(c, CROWDIK_MAX_JOINTS + 1); },
       Refused("chain 7 has 65 joints, more than CROWDIK_MAX_JOINTS")},
      {"chain.joint_count.uint32_max", [](ChainCase& c) { Subject(c).joint_count = UINT32_MAX; },
       Refused("chain 7 has 4294967295 joints")},
      {"chain.joint_count.past_the_end", [](ChainCase& c) { ++c.set.chains.back().joint_count; },
       Refused("chain 15: joints [")},
      {"chain.effector.zero", [](ChainCase& c) { Subject(c).effector = 0; }, Invalid(kSubjectOnly)},
      {"chain.effector.joint_count",
       [](ChainCase& c) { Subject(c).effector = Subject(c).joint_count; }, Invalid(kSubjectOnly)},
      {"chain.effector.uint32_max", [](ChainCase& c) { Subject(c).effector = UINT32_MAX; },
       Invalid(kSubjectOnly)},
      {"chain.effector.first", [](ChainCase& c) { Subject(c).effector = 1; }, Solved()},
      {"chain.effector.tip", [](ChainCase& c) { Subject(c).effector = Subject(c).joint_count - 1; },
       Solved()},
      {"chain.joint_offset.past_the_end",
       [](ChainCase& c) {
         Subject(c).joint_offset = static_cast<std::uint32_t>(c.set.joints.size());
       },
       Refused("chain 7: joints [")},
      {"chain.joint_offset.uint32_max", [](ChainCase& c) { Subject(c).joint_offset = UINT32_MAX; },
       Refused("chain 7: joints [4294967295, 4294967301) pass the end of batch.joints")},
      {"chain.joint_offset.overlap",
       [](ChainCase& c) { Subject(c).joint_offset = c.set.chains[kSubject - 1].joint_offset + 1; },
       Refused("chain 7: joint_offset")},
      {"chain.joint_offset.before_previous", [](ChainCase& c) { Subject(c).joint_offset = 0; },
       Refused("chain 7: joint_offset 0 overlaps or precedes")},
      {"chain.output.poses_short", [](ChainCase& c) { --c.poses; }, Refused("output.poses has")},
      {"chain.output.poses_empty", [](ChainCase& c) { c.poses = 0; },
       Refused("output.poses has 0 entries")},
      {"chain.output.statuses_long", [](ChainCase& c) { ++c.statuses; },
       Refused("output.statuses has 17 entries")},
      {"chain.output.statuses_empty", [](ChainCase& c) { c.statuses = 0; },
       Refused("output.statuses has 0 entries")},
      {"chain.max_iterations.zero", [](ChainCase& c) { Subject(c).max_iterations = 0; }, Solved()},
      {"chain.max_iterations.max",
       [](ChainCase& c) {
         Subject(c).max_iterations = CROWDIK_MAX_ITERATIONS;
         Subject(c).tolerance = 0.0f;
       },
       Solved()},
      {"chain.max_iterations.max_plus_1",
       [](ChainCase& c) { Subject(c).max_iterations = CROWDIK_MAX_ITERATIONS + 1; },
       Invalid(kSubjectOnly)},
      {"chain.max_iterations.uint32_max",
       [](ChainCase& c) { Subject(c).max_iterations = UINT32_MAX; }, Invalid(kSubjectOnly)},
      {"chain.tolerance.negative", [](ChainCase& c) { Subject(c).tolerance = -1e-4f; },
       Invalid(kSubjectOnly)},
      {"chain.tolerance.zero", [](ChainCase& c) { Subject(c).tolerance = 0.0f; }, Solved()},
      {"chain.orientation_weight.negative",
       [](ChainCase& c) { Subject(c).orientation_weight = -0.5f; }, Invalid(kSubjectOnly)},
      {"chain.ik_weight.negative_zero", [](ChainCase& c) { Subject(c).ik_weight = -0.0f; },
       Solved()},
      {"chain.ik_weight.above_one",
       [](ChainCase& c) { Subject(c).ik_weight = std::nextafter(1.0f, 2.0f); },
       Invalid(kSubjectOnly)},
      {"chain.pole.zero_with_weight",
       [](ChainCase& c) { Subject(c).pole_direction_ws = glm::vec3(0.0f); }, Invalid(kSubjectOnly)},
      {"chain.pole.zero_without_weight",
       [](ChainCase& c) {
         Subject(c).pole_direction_ws = glm::vec3(0.0f);
         Subject(c).pole_weight = 0.0f;
       },
       Solved()},
      {"chain.target.1e9", [](ChainCase& c) { Subject(c).target_position_ws.x = 1e9f; }, Solved()},
      {"chain.target.past_1e9",
       [](ChainCase& c) { Subject(c).target_position_ws.x = std::nextafter(1e9f, 2e9f); },
       Invalid(kSubjectOnly)},
      {"chain.target.at_root",
       [](ChainCase& c) { Subject(c).target_position_ws = SubjectJoint(c, 0).position_ws; },
       Solved()},
      {"chain.joint.position.1e9", [](ChainCase& c) { SubjectJoint(c, 2).position_ws.y = 1e9f; },
       Solved()},
      {"chain.bone.zero_length",
       [](ChainCase& c) { SubjectJoint(c, 2).position_ws = SubjectJoint(c, 1).position_ws; },
       Solved()},
      {"chain.bone.all_zero_length",
       [](ChainCase& c) {
         for (std::uint32_t i = 1; i < Subject(c).joint_count; ++i)
           SubjectJoint(c, i).position_ws = SubjectJoint(c, 0).position_ws;
       },
       Solved()},
      {"chain.invalid.first_middle_last",
       [](ChainCase& c) {
         for (const std::uint32_t k : {0u, kSubject, kChainCount - 1})
           c.set.chains[k].target_position_ws.y = kNaN;
       },
       Invalid({0, kSubject, kChainCount - 1})},
      {"chain.invalid.all",
       [](ChainCase& c) {
         for (Chain& chain : c.set.chains) chain.ik_weight = -1.0f;
       },
       Invalid({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15})},
  };
  // Every float field meets NaN, both infinities, FLT_MAX (past a coordinate's 1e9, a weight's 1,
  // a rotation's unit length; a tolerance has no bound) and a denormal (valid wherever 0 is).
  for (const FloatField& field : FloatFields())
    for (const BadFloat& bad : kBadFloats) {
      const bool valid = bad.value == kDenormal || (field.any_non_negative && bad.value == kMax);
      const auto put = field.put;
      const float value = bad.value;
      rows.push_back({std::string("chain.") + field.name + "." + bad.name,
                      [put, value](ChainCase& c) { put(c, value); },
                      valid ? Solved() : Invalid(kSubjectOnly)});
    }
  // Rotations just inside and just outside the unit tolerance, abs(|q|^2 - 1) <= 1e-3.
  const RotationField rotations[] = {
      {"target_rotation", [](ChainCase& c) -> glm::quat& { return Subject(c).target_rotation_ws; }},
      {"root_parent_rotation",
       [](ChainCase& c) -> glm::quat& { return Subject(c).root_parent_rotation_ws; }},
      {"joint.rotation", [](ChainCase& c) -> glm::quat& { return SubjectJoint(c, 1).rotation_ws; }},
  };
  const std::pair<const char*, float> norms[] = {{"norm2_1.0009", 1.0009f},
                                                 {"norm2_1.0011", 1.0011f},
                                                 {"norm2_0.9991", 0.9991f},
                                                 {"norm2_0.9989", 0.9989f}};
  for (const RotationField& rotation : rotations)
    for (const auto& [norm_name, norm2] : norms) {
      const auto get = rotation.get;
      const float scale = std::sqrt(norm2);
      rows.push_back({std::string("chain.") + rotation.name + "." + norm_name,
                      [get, scale](ChainCase& c) { get(c) = get(c) * scale; },
                      std::abs(norm2 - 1.0f) < 1e-3f ? Solved() : Invalid(kSubjectOnly)});
    }
  return rows;
}

[[maybe_unused]] const bool kRegistered = AddChainRows("chains", Rows());

}  // namespace

}  // namespace crowdik::corpus
