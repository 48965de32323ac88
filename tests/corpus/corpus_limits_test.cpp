// Corpus rows of joint limits: records the solvers refuse to apply (the chain INVALID: type
// bits, indices, non-finite or non-unit fields, ambiguous hinge ends, docs/ALGORITHM.md
// "Validate"), and odd records that are still valid. Each row damages a limit of chain kSubject
// of BaseChains(): SubjectCone (cone and twist, joint 0) or SubjectHinge (joint 1).
#include "corpus_chains.h"

#include <cmath>
#include <numbers>

namespace crowdik::corpus {

namespace {

const std::vector<std::size_t> kSubjectOnly{kSubject};

// Every float of a limit record, by name.
struct LimitField {
  const char* name;
  float JointLimit::*member;
};
constexpr LimitField kScalarFields[] = {
    {"hinge_min_cos", &JointLimit::hinge_min_cos},
    {"hinge_min_sin", &JointLimit::hinge_min_sin},
    {"hinge_max_cos", &JointLimit::hinge_max_cos},
    {"hinge_max_sin", &JointLimit::hinge_max_sin},
    {"cone_cos", &JointLimit::cone_cos},
    {"cone_sin", &JointLimit::cone_sin},
    {"twist_min_half_cos", &JointLimit::twist_min_half_cos},
    {"twist_min_half_sin", &JointLimit::twist_min_half_sin},
    {"twist_max_half_cos", &JointLimit::twist_max_half_cos},
    {"twist_max_half_sin", &JointLimit::twist_max_half_sin},
};

// The table of this category's rows, one entry each: as long as the category has cases.
std::vector<ChainRow> Rows() {
  constexpr float kPi = std::numbers::pi_v<float>;
  std::vector<ChainRow> rows = {
      {"limit.type.hinge_and_cone",
       [](ChainCase& c) { SubjectHinge(c).type |= CROWDIK_LIMIT_CONE; }, Invalid(kSubjectOnly)},
      {"limit.type.unknown_bit", [](ChainCase& c) { SubjectHinge(c).type |= 8u; },
       Invalid(kSubjectOnly)},
      {"limit.type.top_bit", [](ChainCase& c) { SubjectCone(c).type |= 0x80000000u; },
       Invalid(kSubjectOnly)},
      // A twist bit on a record whose twist range was zeroed: its half-angle pairs (0, 0) are no
      // unit pairs.
      {"limit.type.twist_without_range",
       [](ChainCase& c) {
         JointLimit& limit = SubjectHinge(c);
         limit.type |= CROWDIK_LIMIT_TWIST;
         limit.twist_min_half_cos = limit.twist_min_half_sin = 0.0f;
         limit.twist_max_half_cos = limit.twist_max_half_sin = 0.0f;
       },
       Invalid(kSubjectOnly)},
      // A twist bit on a hinge whose twist range is JointLimit's default, [0, 0]: twist locked.
      {"limit.type.twist_default_range",
       [](ChainCase& c) { SubjectHinge(c).type |= CROWDIK_LIMIT_TWIST; }, Solved()},
      {"limit.type.none", [](ChainCase& c) { SubjectHinge(c).type = 0; }, Solved()},
      {"limit.index.past_the_end",
       [](ChainCase& c) {
         SubjectJoint(c, 1).limit = static_cast<std::uint32_t>(c.set.limits.size());
       },
       Invalid(kSubjectOnly)},
      {"limit.index.uint32_max_minus_1",
       [](ChainCase& c) { SubjectJoint(c, 1).limit = UINT32_MAX - 1; }, Invalid(kSubjectOnly)},
      // UINT32_MAX is CROWDIK_NO_LIMIT: no limit, not an index past the end.
      {"limit.index.uint32_max", [](ChainCase& c) { SubjectJoint(c, 1).limit = UINT32_MAX; },
       Solved()},
      // Chains may share limit records.
      {"limit.index.shared", [](ChainCase& c) { SubjectJoint(c, 1).limit = 1; }, Solved()},
      {"limit.index.on_tail_joint", [](ChainCase& c) { SubjectJoint(c, 5).limit = UINT32_MAX - 1; },
       Invalid(kSubjectOnly)},
      // A limit that could never act refuses the batch (docs/ALGORITHM.md, "Validate"): on a
      // joint after the effector (joint 4 of the subject's 6), or on an effector that is the
      // last joint. A record of no type limits nothing and is accepted there.
      {"limit.after_effector", [](ChainCase& c) { SubjectJoint(c, 5).limit = 0; },
       Refused("chain 7: joint 5 comes after the effector (joint 4), which carries it rigidly, "
               "so its limit 0 could never act")},
      {"limit.effector_last_joint",
       [](ChainCase& c) {
         Subject(c).effector = 5;
         SubjectJoint(c, 5).limit = 2 * kSubject;
       },
       Refused("chain 7: joint 5, its effector, is its last joint, so its limit 14 has no bone")},
      {"limit.after_effector.type_none",
       [](ChainCase& c) {
         SubjectJoint(c, 5).limit = static_cast<std::uint32_t>(c.set.limits.size());
         c.set.limits.push_back(JointLimit{});
       },
       Solved()},
      {"limit.axis.x.nan", [](ChainCase& c) { SubjectHinge(c).axis_ls.x = kNaN; },
       Invalid(kSubjectOnly)},
      {"limit.axis.y.inf", [](ChainCase& c) { SubjectCone(c).axis_ls.y = kInf; },
       Invalid(kSubjectOnly)},
      {"limit.reference.z.nan", [](ChainCase& c) { SubjectHinge(c).reference_ls.z = kNaN; },
       Invalid(kSubjectOnly)},
      // Every float is checked, even one the record's type does not use.
      {"limit.cone.reference.nan", [](ChainCase& c) { SubjectCone(c).reference_ls.x = kNaN; },
       Invalid(kSubjectOnly)},
      {"limit.axis.zero", [](ChainCase& c) { SubjectHinge(c).axis_ls = glm::vec3(0.0f); },
       Invalid(kSubjectOnly)},
      {"limit.axis.norm2_1.0009",
       [](ChainCase& c) { SubjectCone(c).axis_ls *= std::sqrt(1.0009f); }, Solved()},
      {"limit.axis.norm2_1.0011",
       [](ChainCase& c) { SubjectCone(c).axis_ls *= std::sqrt(1.0011f); }, Invalid(kSubjectOnly)},
      {"limit.hinge.reference_not_perpendicular",
       [](ChainCase& c) {
         SubjectHinge(c).reference_ls = glm::normalize(glm::vec3(0.1f, 1.0f, 0.0f));
       },
       Invalid(kSubjectOnly)},
      {"limit.hinge.min_pair_not_unit", [](ChainCase& c) { SubjectHinge(c).hinge_min_cos *= 1.1f; },
       Invalid(kSubjectOnly)},
      // Different ends that could be a tiny arc or nearly a full turn, depending on a rounding.
      {"limit.hinge.ambiguous_ends",
       [](ChainCase& c) {
         JointLimit& l = SubjectHinge(c);
         l.hinge_min_cos = 1.0f, l.hinge_min_sin = 0.0f, l.hinge_max_cos = 1.0f,
         l.hinge_max_sin = 5e-7f;
       },
       Invalid(kSubjectOnly)},
      {"limit.hinge.locked",
       [](ChainCase& c) {
         SubjectHinge(c) = HingeLimit({1, 0, 0}, {0, 1, 0}, 0.5f, 0.5f);
       },
       Solved()},
      // A record's range runs counter-clockwise from min to max: ends given as max > min are the
      // long way round, a valid range.
      {"limit.hinge.min_above_max",
       [](ChainCase& c) {
         JointLimit& l = SubjectHinge(c);
         std::swap(l.hinge_min_cos, l.hinge_max_cos);
         std::swap(l.hinge_min_sin, l.hinge_max_sin);
       },
       Solved()},
      {"limit.hinge.full_turn",
       [](ChainCase& c) {
         SubjectHinge(c) = HingeLimit({1, 0, 0}, {0, 1, 0}, -kPi, kPi);
       },
       Solved()},
      {"limit.cone.pair_not_unit",
       [](ChainCase& c) { SubjectCone(c).cone_cos = 0.5f, SubjectCone(c).cone_sin = 0.5f; },
       Invalid(kSubjectOnly)},
      // Angles outside [0, pi] still make unit pairs: a cone of sin < 0 or beyond a half turn.
      {"limit.cone.angle_negative",
       [](ChainCase& c) {
         SubjectCone(c) = TwistLimit(ConeLimit({0, 1, 0}, -0.3f), -0.5f, 0.5f);
       },
       Solved()},
      {"limit.cone.angle_above_pi",
       [](ChainCase& c) {
         SubjectCone(c) = TwistLimit(ConeLimit({0, 1, 0}, 3.5f), -0.5f, 0.5f);
       },
       Solved()},
      {"limit.cone.angle_zero",
       [](ChainCase& c) {
         SubjectCone(c) = ConeLimit({0, 1, 0}, 0.0f);
       },
       Solved()},
      {"limit.cone.angle_pi",
       [](ChainCase& c) {
         SubjectCone(c) = ConeLimit({0, 1, 0}, kPi);
       },
       Solved()},
      // TwistLimit clamps a half-angle cosine below 0 to 0, which leaves no unit pair.
      {"limit.twist.outside_half_turn",
       [](ChainCase& c) {
         SubjectCone(c) = TwistLimit(ConeLimit({0, 1, 0}, 1.0f), -4.0f, 4.0f);
       },
       Invalid(kSubjectOnly)},
      {"limit.twist.half_cos_negative",
       [](ChainCase& c) {
         SubjectCone(c).twist_max_half_cos = -0.6f, SubjectCone(c).twist_max_half_sin = 0.8f;
       },
       Invalid(kSubjectOnly)},
      {"limit.twist.min_above_max",
       [](ChainCase& c) {
         SubjectCone(c) = TwistLimit(ConeLimit({0, 1, 0}, 1.0f), 0.5f, -0.5f);
       },
       Solved()},
  };
  for (const LimitField& field : kScalarFields) {
    const auto member = field.member;
    rows.push_back({std::string("limit.") + field.name + ".nan",
                    [member](ChainCase& c) { SubjectHinge(c).*member = kNaN; },
                    Invalid(kSubjectOnly)});
    rows.push_back({std::string("limit.") + field.name + ".-inf",
                    [member](ChainCase& c) { SubjectCone(c).*member = -kInf; },
                    Invalid(kSubjectOnly)});
  }
  return rows;
}

[[maybe_unused]] const bool kRegistered = AddChainRows("limits", Rows());

}  // namespace

}  // namespace crowdik::corpus
