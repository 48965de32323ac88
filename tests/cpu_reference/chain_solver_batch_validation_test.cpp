// Input validation in the CPU reference solver: invalid chains flagged and kept apart from their
// neighbours, NaN and infinite fields, bad counts, batches that ValidateBatch refuses.
#include "chain_test_support.h"

#include <algorithm>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

bool UnitQuat(glm::quat q) { return std::abs(glm::dot(q, q) - 1.0f) <= 1e-3f; }
bool InUnitInterval(float w) { return w >= 0.0f && w <= 1.0f; }  // false for NaN

// What docs/ALGORITHM.md "Validate" rejects, as far as RandomChains and the hand-built cases
// below produce it: bad counts, non-finite floats, weights outside [0, 1], non-unit rotations,
// a pole of zero length, limit indices past the limit array.
bool ShouldBeInvalid(const ChainSet& set, const Chain& c) {
  if (c.joint_count < 2 || c.joint_count > CROWDIK_MAX_JOINTS || c.effector < 1 ||
      c.effector >= c.joint_count || c.max_iterations > CROWDIK_MAX_ITERATIONS)
    return true;
  if (!Finite(c.target_position_ws) || !Finite(c.pole_direction_ws) ||
      !Finite(c.target_rotation_ws) || !Finite(c.root_parent_rotation_ws) ||
      !std::isfinite(c.tolerance) || c.tolerance < 0.0f)
    return true;
  if (!InUnitInterval(c.orientation_weight) || !InUnitInterval(c.pole_weight) ||
      !InUnitInterval(c.ik_weight))
    return true;
  if (!UnitQuat(c.target_rotation_ws) || !UnitQuat(c.root_parent_rotation_ws)) return true;
  if (c.pole_weight > 0.0f && !(glm::length(c.pole_direction_ws) > 1e-6f)) return true;
  const Joint* in = InputOf(set, c);
  for (std::uint32_t i = 0; i < c.joint_count; ++i) {
    if (!Finite(in[i].position_ws) || !Finite(in[i].rotation_ws) || !UnitQuat(in[i].rotation_ws) ||
        !InUnitInterval(in[i].orientation_weight))
      return true;
    if (in[i].limit != CROWDIK_NO_LIMIT && in[i].limit >= set.limits.size()) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("Invalid chains are flagged and leave their neighbours alone", "[properties][invalid]") {
  for (const BatchKind kind : {kBatchKinds[2], kBatchKinds[3]}) {
    INFO(Describe(kind));
    const Solved s = SolveRandom(kind, 3000);
    // The same batch without its invalid chains, joints packed again.
    ChainSet valid_only;
    valid_only.limits = s.set.limits;
    std::vector<std::size_t> kept;
    Violations violations;
    for (std::size_t ci = 0; ci < s.set.chains.size(); ++ci) {
      const Chain& c = s.set.chains[ci];
      const ChainStatus& st = s.out.statuses[ci];
      const bool invalid = ShouldBeInvalid(s.set, c);
      if (invalid != IsFlagged(st, CROWDIK_STATUS_INVALID))
        violations.Add("chain ", ci, ": expected invalid ", invalid, ", flags ", st.flags);
      if (!invalid) {
        Chain moved = c;
        moved.joint_offset = static_cast<std::uint32_t>(valid_only.joints.size());
        valid_only.chains.push_back(moved);
        valid_only.joints.insert(valid_only.joints.end(), InputOf(s.set, c),
                                 InputOf(s.set, c) + c.joint_count);
        kept.push_back(ci);
        continue;
      }
      if (st.flags != CROWDIK_STATUS_INVALID || st.iterations != 0 || !SameBits(st.distance, 0.0f))
        violations.Add("chain ", ci, ": invalid with status ", st.flags, ", ", st.iterations, ", ",
                       st.distance);
      for (std::uint32_t i = 0; i < c.joint_count; ++i)
        if (!IsInputPose(OutputOf(s.out, c)[i], InputOf(s.set, c)[i]))
          violations.Add("chain ", ci, " joint ", i, ": invalid, but moved");
    }
    const std::size_t invalid_count = s.set.chains.size() - kept.size();
    WARN(Describe(kind) << ": " << invalid_count << " invalid chains of " << s.set.chains.size());
    REQUIRE(invalid_count > 30);
    REQUIRE_NONE(violations);

    const Output alone = SolveSet(valid_only);
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const Chain& c = s.set.chains[kept[k]];
      const JointPose* with = OutputOf(s.out, c);
      const JointPose* without = OutputOf(alone, valid_only.chains[k]);
      if (!SameBits(s.out.statuses[kept[k]], alone.statuses[k]) ||
          !std::equal(with, with + c.joint_count, without, SamePose))
        violations.Add("chain ", kept[k], ": differs when solved without the invalid chains");
    }
    REQUIRE_NONE(violations);
  }
}

namespace {

// A three-chain batch: good neighbours around chain 1, the one under test.
ChainSet Sandwich(const ChainSet& middle) {
  TestRng rng(70);
  ChainSet set = OneChain(BentPositions(rng, 5, {1, 0, 0}), {1.2f, 0.5f, 0.3f});
  set.Append(middle);
  set.Append(OneChain(BentPositions(rng, 6, {-1, 0, 0}), {-1.3f, 0.2f, 0.4f}));
  return set;
}

// Chain 1 of `set` is invalid: flagged, output = input, and chains 0 and 2 solve as they would
// without it.
void RequireInvalidMiddle(const ChainSet& set) {
  const Output out = SolveSet(set);
  const Chain& c = set.chains[1];
  REQUIRE(out.statuses[1].flags == CROWDIK_STATUS_INVALID);
  REQUIRE(out.statuses[1].iterations == 0);
  REQUIRE(SameBits(out.statuses[1].distance, 0.0f));
  for (std::uint32_t i = 0; i < c.joint_count; ++i)
    REQUIRE(IsInputPose(OutputOf(out, c)[i], InputOf(set, c)[i]));
  for (const std::size_t n : {0u, 2u}) {
    INFO("neighbour " << n);
    const Chain& nc = set.chains[n];
    ChainSet alone;
    alone.joints.assign(InputOf(set, nc), InputOf(set, nc) + nc.joint_count);
    alone.chains.push_back(nc);
    alone.chains[0].joint_offset = 0;
    const Output expected = SolveSet(alone);
    REQUIRE(std::equal(expected.poses.begin(), expected.poses.end(), OutputOf(out, nc), SamePose));
    REQUIRE(SameBits(expected.statuses[0], out.statuses[n]));
  }
}

}  // namespace

TEST_CASE("NaNOrInfInput", "[edge][invalid]") {
  TestRng rng(71);
  ChainSet base = OneChain(BentPositions(rng, 4, {0, 0, 0}), {0.3f, 0.4f, 0.2f});
  base.chains[0].pole_weight = 0.5f;
  base.chains[0].orientation_weight = 0.5f;
  base.joints[3].orientation_weight = 1.0f;
  base.joints[1].limit = 0;
  base.limits.push_back(crowdik::ConeLimit({0, 1, 0}, 60.0f * kDegree));
  {
    const ChainSet set = Sandwich(base);
    REQUIRE(SolveSet(set).statuses[1].flags != CROWDIK_STATUS_INVALID);  // valid before
  }
  using Put = std::function<void(ChainSet&, float)>;
  const std::pair<const char*, Put> fields[] = {
      {"root position", [](ChainSet& s, float v) { s.joints[0].position_ws.x = v; }},
      {"joint position", [](ChainSet& s, float v) { s.joints[2].position_ws.y = v; }},
      {"joint rotation", [](ChainSet& s, float v) { s.joints[1].rotation_ws.w = v; }},
      {"effector rotation", [](ChainSet& s, float v) { s.joints[3].rotation_ws.z = v; }},
      {"joint orientation weight",
       [](ChainSet& s, float v) { s.joints[2].orientation_weight = v; }},
      {"target position", [](ChainSet& s, float v) { s.chains[0].target_position_ws.z = v; }},
      {"target rotation", [](ChainSet& s, float v) { s.chains[0].target_rotation_ws.x = v; }},
      {"pole direction", [](ChainSet& s, float v) { s.chains[0].pole_direction_ws.y = v; }},
      {"root parent rotation",
       [](ChainSet& s, float v) { s.chains[0].root_parent_rotation_ws.y = v; }},
      {"tolerance", [](ChainSet& s, float v) { s.chains[0].tolerance = v; }},
      {"orientation weight", [](ChainSet& s, float v) { s.chains[0].orientation_weight = v; }},
      {"pole weight", [](ChainSet& s, float v) { s.chains[0].pole_weight = v; }},
      {"ik weight", [](ChainSet& s, float v) { s.chains[0].ik_weight = v; }},
      {"limit axis", [](ChainSet& s, float v) { s.limits[0].axis_ls.z = v; }},
      {"limit cone angle", [](ChainSet& s, float v) { s.limits[0].cone_sin = v; }},
  };
  for (const auto& [name, put] : fields) {
    for (const float bad : {kNaN, kInf, -kInf}) {
      INFO(name << " = " << bad);
      ChainSet middle = base;
      put(middle, bad);
      RequireInvalidMiddle(Sandwich(middle));
    }
  }
}

TEST_CASE("BadCounts", "[edge][invalid]") {
  TestRng rng(72);
  const auto chain_of = [&](std::size_t joints) {
    return OneChain(BentPositions(rng, joints, {0, 0, 0}), {0.2f, 0.3f, 0.1f});
  };
  SECTION("invalid") {
    std::vector<std::pair<const char*, ChainSet>> cases;
    ChainSet empty = chain_of(2);
    empty.joints.clear();
    empty.chains[0].joint_count = 0;
    empty.chains[0].effector = 0;
    cases.emplace_back("joint_count 0", empty);
    cases.emplace_back("joint_count 1", chain_of(1));
    for (const std::uint32_t effector : {0u, 4u, 5u, 1000u}) {
      ChainSet bad = chain_of(4);
      bad.chains[0].effector = effector;
      cases.emplace_back(effector == 0 ? "effector 0" : "effector >= joint_count", bad);
    }
    ChainSet many = chain_of(4);
    many.chains[0].max_iterations = CROWDIK_MAX_ITERATIONS + 1;
    cases.emplace_back("max_iterations 1025", many);
    for (const auto& [name, middle] : cases) {
      INFO(name);
      RequireInvalidMiddle(Sandwich(middle));
    }
  }
  SECTION("the limits themselves are valid") {
    std::vector<ChainSet> cases{chain_of(2), chain_of(CROWDIK_MAX_JOINTS)};
    ChainSet first = chain_of(4);
    first.chains[0].effector = 1;
    cases.push_back(first);
    ChainSet many = chain_of(4);
    many.chains[0].max_iterations = CROWDIK_MAX_ITERATIONS;
    cases.push_back(many);
    for (const ChainSet& set : cases) {
      INFO("joint_count " << set.chains[0].joint_count << ", effector " << set.chains[0].effector);
      const Output out = SolveSet(set);
      REQUIRE_FALSE(IsFlagged(out.statuses[0], CROWDIK_STATUS_INVALID));
      RequireSoundPose(set, out, 0);
    }
  }
}

TEST_CASE("ValidateBatchRejectsOverlap", "[edge][batch]") {
  TestRng rng(73);
  ChainSet set;
  for (int k = 0; k < 3; ++k) set.Append(OneChain(BentPositions(rng, 3, {}), {0.1f, 0.2f, 0.3f}));
  set.joints.push_back(set.joints.back());  // one joint no chain uses
  const JointPose sentinel{glm::vec3(7.0f), glm::quat(0.0f, 7.0f, 0.0f, 0.0f)};
  std::vector<JointPose> poses(set.joints.size(), sentinel);
  std::vector<ChainStatus> statuses(set.chains.size(), ChainStatus{7, 7, 7.0f});

  REQUIRE_FALSE(crowdik::cpu::Solve(set.Batch(), {poses, statuses}));
  REQUIRE(SamePose(poses.back(), sentinel));  // unreferenced joints are left untouched

  const auto message = [&](const ChainSet& bad, std::vector<JointPose>& p,
                           std::vector<ChainStatus>& s) {
    std::fill(p.begin(), p.end(), sentinel);
    const crowdik::Error refused = crowdik::ValidateBatch(bad.Batch(), {p, s});
    REQUIRE(refused.code == crowdik::ErrorCode::kInvalidInput);
    const crowdik::Error solved = crowdik::cpu::Solve(bad.Batch(), {p, s});
    REQUIRE(solved.code == refused.code);
    REQUIRE(solved.message == refused.message);
    const std::string text = refused.message;
    // Nothing solved.
    REQUIRE(
        std::all_of(p.begin(), p.end(), [&](const JointPose& j) { return SamePose(j, sentinel); }));
    return text;
  };
  SECTION("overlapping chains") {
    ChainSet bad = set;
    bad.chains[1].joint_offset = 2;
    REQUIRE_THAT(message(bad, poses, statuses), Catch::Contains("chain 1"));
  }
  SECTION("a chain before the previous one") {
    ChainSet bad = set;
    bad.chains[2].joint_offset = 0;
    REQUIRE_THAT(message(bad, poses, statuses), Catch::Contains("chain 2"));
  }
  SECTION("a chain longer than CROWDIK_MAX_JOINTS") {
    ChainSet bad;
    bad.Append(OneChain(BentPositions(rng, CROWDIK_MAX_JOINTS + 1, {}), {0.1f, 0.2f, 0.3f}));
    std::vector<JointPose> p(bad.joints.size());
    std::vector<ChainStatus> st(bad.chains.size());
    REQUIRE_THAT(message(bad, p, st), Catch::Contains("chain 0 has 65 joints"));
  }
  SECTION("a chain past the joint array") {
    ChainSet bad = set;
    bad.chains[2].joint_count = 5;
    REQUIRE_THAT(message(bad, poses, statuses), Catch::Contains("chain 2"));
  }
  SECTION("a limit after the effector, which could never act") {
    ChainSet bad = set;
    bad.chains[1].effector = 1;
    bad.limits.push_back(crowdik::ConeLimit({0, 1, 0}, 0.5f));
    bad.joints[bad.chains[1].joint_offset + 2].limit = 0;
    const std::string text = message(bad, poses, statuses);
    REQUIRE_THAT(text, Catch::Contains("chain 1: joint 2 comes after the effector"));
    REQUIRE_THAT(text, Catch::Contains("limit 0 could never act"));
    // A limit record of no type limits nothing, and is accepted there.
    bad.limits[0] = JointLimit{};
    REQUIRE_FALSE(crowdik::ValidateBatch(bad.Batch(), {poses, statuses}));
  }
  SECTION("a limit on an effector that is the last joint") {
    ChainSet bad = set;
    bad.limits.push_back(crowdik::TwistLimit(JointLimit{}, -0.5f, 0.5f));
    bad.joints[bad.chains[2].joint_offset + 2].limit = 0;
    REQUIRE_THAT(message(bad, poses, statuses),
                 Catch::Contains("chain 2: joint 2, its effector, is its last joint"));
  }
  SECTION("output spans of the wrong size") {
    std::vector<JointPose> short_poses(set.joints.size() - 1);
    REQUIRE_THAT(message(set, short_poses, statuses), Catch::Contains("poses"));
    std::vector<ChainStatus> long_statuses(set.chains.size() + 1);
    REQUIRE_THAT(message(set, poses, long_statuses), Catch::Contains("statuses"));
  }
}
