// The model's types as users write them: Joint{} and JointLimit{} make valid records, the
// quaternion order of crowdik/layout.h and its helpers, the humanoid output sizes and the
// owning HumanoidOutputs, and the crowd animators' thread count.
#include <crowdik/chain_solver.h>
#include <crowdik/crowd.h>
#include <crowdik/humanoid_solver.h>
#include <crowdik/terrains.h>

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

namespace {

using namespace crowdik;

// A chain of `n` default joints, its positions set along +x, bones of 0.3 m.
std::vector<Joint> StraightJoints(std::uint32_t n) {
  std::vector<Joint> joints(n);
  for (std::uint32_t k = 0; k < n; ++k)
    joints[k].position_ws = glm::vec3(0.3f * static_cast<float>(k), 0.0f, 0.0f);
  return joints;
}

struct Solved {
  std::vector<JointPose> poses;
  ChainStatus status{};
};

Solved SolveOne(const Chain& chain, std::span<const Joint> joints,
                std::span<const JointLimit> limits) {
  Solved s;
  s.poses.resize(joints.size());
  const Error error = cpu::Solve({{&chain, 1}, joints, limits}, {s.poses, {&s.status, 1}});
  REQUIRE_FALSE(error);
  return s;
}

template <class T>
bool SameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  static_assert(std::is_trivially_copyable_v<T>);
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

}  // namespace

TEST_CASE("Joint{} is a joint at the origin, unit rotation, no orientation pull, no limit",
          "[types]") {
  const Joint j{};
  CHECK(j.position_ws == glm::vec3(0.0f));
  CHECK(j.rotation_ws == glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  CHECK(j.orientation_weight == 0.0f);
  CHECK(j.limit == CROWDIK_NO_LIMIT);
  const JointLimit l{};
  CHECK(l.type == 0u);
  CHECK(glm::length(l.axis_ls) == 1.0f);
  CHECK(glm::length(l.reference_ls) == 1.0f);
  CHECK(glm::dot(l.axis_ls, l.reference_ls) == 0.0f);
  // Positive hinge angles turn the reference toward +y: the axes are z and x of a right-handed
  // frame.
  CHECK(glm::cross(l.axis_ls, l.reference_ls) == glm::vec3(0.0f, 1.0f, 0.0f));
}

TEST_CASE("A chain of default joints with positions set solves and reaches its target", "[types]") {
  const std::vector<Joint> joints = StraightJoints(4);
  Chain chain{};
  chain.joint_count = 4;
  chain.effector = 3;
  chain.target_position_ws = glm::vec3(0.4f, 0.5f, 0.2f);  // 0.67 m away, reach 0.9 m
  const Solved s = SolveOne(chain, joints, {});
  CHECK((s.status.flags & CROWDIK_STATUS_REACHED) != 0u);
  CHECK((s.status.flags & CROWDIK_STATUS_INVALID) == 0u);
  CHECK(s.status.distance <= chain.tolerance);
  CHECK(glm::length(s.poses[3].position_ws - chain.target_position_ws) <= chain.tolerance);
  CHECK(s.poses[0].position_ws == joints[0].position_ws);
  for (std::uint32_t k = 0; k + 1 < 4; ++k)
    CHECK(std::abs(glm::length(s.poses[k + 1].position_ws - s.poses[k].position_ws) - 0.3f) <=
          1e-5f);

  SECTION("a default JointLimit limits nothing: the same solve, bit for bit") {
    std::vector<Joint> limited = joints;
    for (Joint& j : limited) j.limit = 0;
    const std::array<JointLimit, 1> limits{};
    const Solved l = SolveOne(chain, limited, limits);
    CHECK(std::memcmp(&l.status, &s.status, sizeof(ChainStatus)) == 0);
    CHECK(SameBytes(l.poses, s.poses));
  }
}

TEST_CASE("A default JointLimit with a type bit set and no angles locks that freedom", "[types]") {
  // The root's cone of half-angle 0 about +z (the root's parent frame is the identity): the
  // first bone points along +z whatever the target.
  std::vector<Joint> joints = StraightJoints(3);
  joints[0].limit = 0;
  std::array<JointLimit, 1> limits{};
  limits[0].type = CROWDIK_LIMIT_CONE;
  Chain chain{};
  chain.joint_count = 3;
  chain.effector = 2;
  chain.target_position_ws = glm::vec3(0.3f, 0.3f, 0.0f);
  const Solved s = SolveOne(chain, joints, limits);
  CHECK((s.status.flags & CROWDIK_STATUS_INVALID) == 0u);
  const glm::vec3 bone = glm::normalize(s.poses[1].position_ws - s.poses[0].position_ws);
  CHECK(glm::length(bone - glm::vec3(0.0f, 0.0f, 1.0f)) <= 1e-5f);
  CHECK((s.status.flags & CROWDIK_STATUS_LIMITED) != 0u);

  SECTION("a default hinge locks the bone at angle 0: along the reference, +x") {
    limits[0].type = CROWDIK_LIMIT_HINGE;
    chain.target_position_ws = glm::vec3(0.0f, 0.4f, 0.3f);
    const Solved h = SolveOne(chain, joints, limits);
    CHECK((h.status.flags & CROWDIK_STATUS_INVALID) == 0u);
    const glm::vec3 b = glm::normalize(h.poses[1].position_ws - h.poses[0].position_ws);
    CHECK(glm::length(b - glm::vec3(1.0f, 0.0f, 0.0f)) <= 1e-5f);
  }
}

// The mistake the helpers avoid: the identity written in storage order (w last) to glm's
// w-first constructor.
constexpr glm::quat kWLast(0.0f, 0.0f, 0.0f, 1.0f);  // quat-order: the mistake, on purpose

// The quaternion order, at compile time: QuatXYZW takes storage order, and the w-last literal
// is w = 0, z = 1, not the identity.
static_assert(QuatXYZW(0.0f, 0.0f, 0.0f, 1.0f).w == 1.0f);
static_assert(kWLast.w == 0.0f && kWLast.z == 1.0f,
              "glm::quat's constructor is w first: a w-last literal is a half turn about z");

TEST_CASE("QuatXYZW and kQuatIdentity take storage order; a w-last literal is a half turn",
          "[types]") {
  CHECK(kQuatIdentity == glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  CHECK(QuatXYZW(0.0f, 0.0f, 0.0f, 1.0f) == kQuatIdentity);
  // Storage is x, y, z, w: the words the GLSL float[4] reads.
  const glm::quat q = QuatXYZW(0.1f, 0.2f, 0.3f, 0.9f);
  float words[4];
  std::memcpy(words, &q, sizeof(words));
  CHECK(words[0] == 0.1f);
  CHECK(words[1] == 0.2f);
  CHECK(words[2] == 0.3f);
  CHECK(words[3] == 0.9f);

  // The w-last identity is a unit quaternion, so the solvers accept it, and it turns +x to -x.
  const glm::quat w_last = kWLast;
  CHECK(w_last != kQuatIdentity);
  CHECK(glm::length(w_last * glm::vec3(1.0f, 0.0f, 0.0f) - glm::vec3(-1.0f, 0.0f, 0.0f)) <= 1e-6f);
  CHECK(glm::length(kQuatIdentity * glm::vec3(1.0f, 0.0f, 0.0f) - glm::vec3(1.0f, 0.0f, 0.0f)) ==
        0.0f);
  std::vector<Joint> joints = StraightJoints(2);
  joints[1].rotation_ws = w_last;
  Chain chain{};
  chain.target_position_ws = glm::vec3(0.0f, 0.3f, 0.0f);
  const Solved s = SolveOne(chain, joints, {});
  CHECK((s.status.flags & CROWDIK_STATUS_INVALID) == 0u);
}

TEST_CASE("HumanoidOutputSizes and HumanoidOutputs fit a rig and a crowd size", "[types]") {
  const Rig& rig = DefaultHumanoidRig();
  const std::size_t n = 37;
  const HumanoidOutputCounts counts = HumanoidOutputSizes(rig, n);
  CHECK(counts.poses == n * rig.joints.size());
  CHECK(counts.chain_statuses == n * rig.chains.size());
  CHECK(counts.statuses == n);
  HumanoidOutputs outputs(rig, n);
  CHECK(outputs.poses.size() == counts.poses);
  CHECK(outputs.chain_statuses.size() == counts.chain_statuses);
  CHECK(outputs.statuses.size() == counts.statuses);
  const HumanoidOutput output = outputs.Output();
  CHECK(output.poses.data() == outputs.poses.data());
  CHECK(output.poses.size() == outputs.poses.size());
  CHECK(output.chain_statuses.size() == outputs.chain_statuses.size());
  CHECK(output.statuses.size() == outputs.statuses.size());
  outputs.Resize(rig, 3);
  CHECK(outputs.poses.size() == 3 * rig.joints.size());
  CHECK(HumanoidOutputSizes(rig, 0).poses == 0);

  SECTION("a solve into them: accepted, every record written, as into hand-sized vectors") {
    const Terrain terrain = CourseTerrain(0.05f);
    CrowdDesc desc;
    desc.count = static_cast<std::uint32_t>(n);
    FitCrowdArea(terrain, 1.0f, desc);
    std::vector<Humanoid> humanoids;
    std::vector<glm::quat> locals;
    std::vector<HumanoidTarget> targets;
    AnimateCrowd(rig, terrain, MakeCrowd(desc), 0.5f, 0.0f, humanoids, locals, targets);
    const HumanoidFrame frame{humanoids, locals, targets};

    outputs.Resize(rig, n);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (JointPose& p : outputs.poses) p = {glm::vec3(nan), glm::quat(nan, nan, nan, nan)};
    HumanoidSession session(rig, terrain, n);
    REQUIRE_FALSE(cpu::SolveHumanoids(session, frame, outputs.Output()));
    for (const HumanoidStatus& s : outputs.statuses)
      CHECK((s.flags & CROWDIK_HUMANOID_INVALID) == 0u);
    for (const JointPose& p : outputs.poses) CHECK(std::isfinite(p.position_ws.x));

    std::vector<JointPose> poses(n * rig.joints.size());
    std::vector<ChainStatus> chain_statuses(n * rig.chains.size());
    std::vector<HumanoidStatus> statuses(n);
    HumanoidSession by_hand(rig, terrain, n);
    REQUIRE_FALSE(cpu::SolveHumanoids(by_hand, frame, {poses, chain_statuses, statuses}));
    CHECK(SameBytes(poses, outputs.poses));
    CHECK(SameBytes(chain_statuses, outputs.chain_statuses));
    CHECK(SameBytes(statuses, outputs.statuses));

    SECTION("too few humanoids' room is refused") {
      outputs.Resize(rig, n - 1);
      HumanoidSession short_session(rig, terrain, n);
      CHECK(cpu::SolveHumanoids(short_session, frame, outputs.Output()).code ==
            ErrorCode::kInvalidInput);
    }
  }
}

TEST_CASE("AnimateCrowd gives the same bytes on 1 and 2 threads", "[types]") {
  const Rig& rig = DefaultHumanoidRig();
  const Terrain terrain = CourseTerrain(0.05f);
  CrowdDesc desc;
  desc.count = 301;
  desc.seed = 7;
  FitCrowdArea(terrain, 4.0f, desc);
  const std::vector<Walker> walkers = MakeCrowd(desc);
  struct Frame {
    std::vector<Humanoid> humanoids;
    std::vector<glm::quat> locals;
    std::vector<HumanoidTarget> targets;
  };
  for (const float time : {0.0f, 1.7f, 3.9f}) {
    Frame one, two, all;
    AnimateCrowd(rig, terrain, walkers, time, 1.0f / 60.0f, one.humanoids, one.locals, one.targets,
                 1);
    AnimateCrowd(rig, terrain, walkers, time, 1.0f / 60.0f, two.humanoids, two.locals, two.targets,
                 2);
    AnimateCrowd(rig, terrain, walkers, time, 1.0f / 60.0f, all.humanoids, all.locals, all.targets);
    REQUIRE(one.humanoids.size() == walkers.size());
    CHECK(SameBytes(one.humanoids, two.humanoids));
    CHECK(SameBytes(one.locals, two.locals));
    CHECK(SameBytes(one.targets, two.targets));
    CHECK(SameBytes(one.humanoids, all.humanoids));
    CHECK(SameBytes(one.locals, all.locals));
    CHECK(SameBytes(one.targets, all.targets));
  }
}
