// The public entries that read a rig or a terrain check what they index by before they index
// (crowdik/humanoid.h, crowdik/crowd.h, crowdik/clip.h): a Rig's and a Terrain's fields are
// public, so a rig edited in code or a terrain built by hand reaches them unchecked. The void
// entries refuse with NaN outputs (the animators: a NaN root per walker, which the solvers flag
// INVALID), and ValidateCrowdInputs says why in the solvers' own sentence.
#include <crowdik/clip.h>
#include <crowdik/crowd.h>
#include <crowdik/humanoid_solver.h>
#include <crowdik/terrains.h>

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace {

using namespace crowdik;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// The default rig with only the chains `keep` (in their order), every joint's chain renumbered:
// a rig ValidateRig accepts with fewer chains.
Rig KeepChains(const std::vector<std::uint32_t>& keep) {
  const Rig& full = DefaultHumanoidRig();
  Rig rig = full;
  rig.chains.clear();
  rig.chain_names.clear();
  rig.info.leg_count = 0;
  for (const std::uint32_t c : keep) {
    rig.chains.push_back(full.chains[c]);
    rig.chain_names.push_back(full.chain_names[c]);
    rig.info.leg_count += full.chains[c].role == CROWDIK_ROLE_LEG;
  }
  rig.info.chain_count = static_cast<std::uint32_t>(keep.size());
  for (RigJoint& joint : rig.joints) {
    std::uint32_t chain = CROWDIK_NO_CHAIN;
    for (std::uint32_t k = 0; k < keep.size(); ++k)
      if (joint.chain == keep[k]) chain = k;
    joint.chain = chain;
  }
  return rig;
}

// The edits of the default rig that ValidateRig refuses and that would send forward kinematics
// or the walk out of range, by name.
struct RigEdit {
  const char* name;
  std::function<void(Rig&)> edit;
  bool joints;  // the edit breaks the joints (forward kinematics reads no chain)
};
std::vector<RigEdit> OutOfRangeEdits() {
  return {
      {"joints[5].parent = 1000", [](Rig& r) { r.joints[5].parent = 1000; }, true},
      {"info.joint_count = 40", [](Rig& r) { r.info.joint_count = 40; }, true},
      {"joints[3].parent = 3", [](Rig& r) { r.joints[3].parent = 3; }, true},
      {"chains[0].effector = UINT32_MAX", [](Rig& r) { r.chains[0].effector = UINT32_MAX; }, false},
      {"chains[1].joint[1] = 200", [](Rig& r) { r.chains[1].joint[1] = 200; }, false},
      {"joints cleared", [](Rig& r) { r.joints.clear(), r.info.joint_count = 0; }, true},
  };
}

std::vector<Walker> SomeWalkers(const Terrain& terrain, std::uint32_t n) {
  CrowdDesc desc;
  desc.count = n;
  desc.seed = 77;
  FitCrowdArea(terrain, 1.0f, desc);
  return MakeCrowd(desc);
}

struct Frame {
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
};

bool AllRootsNaN(const Frame& f) {
  for (const Humanoid& h : f.humanoids)
    if (!std::isnan(h.root_position_ws.x)) return false;
  return !f.humanoids.empty();
}
bool AllRootsFinite(const Frame& f) {
  for (const Humanoid& h : f.humanoids)
    if (!std::isfinite(h.root_position_ws.x)) return false;
  return !f.humanoids.empty();
}

// A clip of two samples that fits `rig` in size (as AnimateClipCrowd checks a clip): standing
// still, rising 1 m along +z over its loop, no foot planted.
Clip StandingClip(const Rig& rig) {
  Clip clip;
  clip.name = "standing";
  clip.samples = 2;
  clip.locals.assign(2 * rig.joints.size(), glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  clip.root_positions = {glm::vec3(0.0f, 1.0f, 0.0f), glm::vec3(0.0f, 1.0f, 1.0f)};
  const std::size_t legs = 2;
  clip.planted.assign(2 * legs, 0);
  clip.plant_xz.assign(2 * legs, glm::vec2(0.0f));
  clip.ankle_xz.assign(2 * legs, glm::vec2(0.0f));
  clip.sole_lift.assign(2 * legs, 0.0f);
  return clip;
}

// The CPU reference's sentence for a frame of the rig on the terrain.
std::string SolverSentence(const Rig& rig, const Terrain& terrain, const Frame& f) {
  HumanoidSession session(rig, terrain, f.humanoids.size());
  HumanoidOutputs outputs(rig, f.humanoids.size());
  return cpu::SolveHumanoids(session, {f.humanoids, f.locals, f.targets}, outputs.Output()).message;
}

}  // namespace

TEST_CASE("The crowd animators on a rig edited out of range: every walker a NaN root",
          "[entry-checks]") {
  const Terrain terrain = CourseTerrain(0.05f);
  const std::vector<Walker> walkers = SomeWalkers(terrain, 8);
  Frame clean;
  AnimateCrowd(DefaultHumanoidRig(), terrain, walkers, 0.7f, 0.0f, clean.humanoids, clean.locals,
               clean.targets);
  REQUIRE(AllRootsFinite(clean));  // the walkers themselves are fine
  for (const RigEdit& e : OutOfRangeEdits()) {
    INFO(e.name);
    Rig rig = DefaultHumanoidRig();
    e.edit(rig);
    const Error refused = ValidateRig(rig);
    REQUIRE(refused);
    // The animators' sentence is the solvers' own.
    const Error why = ValidateCrowdInputs(rig, terrain);
    CHECK(why.code == ErrorCode::kInvalidInput);
    CHECK(why.message == "rig: " + refused.message);

    Frame walk;
    AnimateCrowd(rig, terrain, walkers, 0.7f, 1.0f / 60.0f, walk.humanoids, walk.locals,
                 walk.targets);
    CHECK(AllRootsNaN(walk));
    CHECK(walk.locals.size() == walkers.size() * rig.joints.size());
    CHECK(walk.targets.size() == walkers.size() * rig.chains.size());
    if (!rig.joints.empty()) CHECK(SolverSentence(rig, terrain, walk) == why.message);

    Frame played;
    AnimateClipCrowd(rig, StandingClip(DefaultHumanoidRig()), terrain, walkers, 0.7f, 1.0f / 60.0f,
                     played.humanoids, played.locals, played.targets);
    CHECK(AllRootsNaN(played));
  }
}

TEST_CASE("A clip played on the default rig has walkers; the same clip on an edited rig none",
          "[entry-checks]") {
  const Terrain terrain = PlaneTerrain(20.0f, 4.0f, 0.05f);
  const std::vector<Walker> walkers = SomeWalkers(terrain, 4);
  const Clip clip = StandingClip(DefaultHumanoidRig());
  Frame played;
  AnimateClipCrowd(DefaultHumanoidRig(), clip, terrain, walkers, 0.3f, 0.0f, played.humanoids,
                   played.locals, played.targets);
  CHECK(AllRootsFinite(played));
  Rig rig = DefaultHumanoidRig();
  rig.joints[5].parent = 1000;
  AnimateClipCrowd(rig, clip, terrain, walkers, 0.3f, 0.0f, played.humanoids, played.locals,
                   played.targets);
  CHECK(AllRootsNaN(played));
}

TEST_CASE("A rig without chains or without legs is refused by the crowd animators",
          "[entry-checks]") {
  const Terrain terrain = PlaneTerrain(20.0f, 4.0f, 0.05f);
  const std::vector<Walker> walkers = SomeWalkers(terrain, 4);
  struct Case {
    Rig rig;
    const char* sentence;
  };
  const Case cases[] = {
      {KeepChains({}),
       "rig: the rig has no chains; the crowd animators plant feet on leg chains: give the rig "
       "at least one chain of role leg"},
      {KeepChains({2, 3, 4}),
       "rig: none of the rig's 3 chains is a leg; the crowd animators plant feet on leg chains: "
       "give the rig at least one chain of role leg"},
  };
  for (const Case& c : cases) {
    INFO(c.sentence);
    // The solvers take such a rig: only the walk needs legs.
    const Error valid = ValidateRig(c.rig);
    INFO(valid.message);
    REQUIRE_FALSE(valid);
    const Error why = ValidateCrowdInputs(c.rig, terrain);
    CHECK(why.code == ErrorCode::kInvalidInput);
    CHECK(why.message == c.sentence);
    Frame walk;
    AnimateCrowd(c.rig, terrain, walkers, 0.5f, 0.0f, walk.humanoids, walk.locals, walk.targets);
    CHECK(AllRootsNaN(walk));
    Frame played;
    AnimateClipCrowd(c.rig, StandingClip(c.rig), terrain, walkers, 0.5f, 0.0f, played.humanoids,
                     played.locals, played.targets);
    CHECK(AllRootsNaN(played));
  }
  // One leg is enough.
  CHECK_FALSE(ValidateCrowdInputs(KeepChains({0}), terrain));
}

TEST_CASE("A terrain cell below 1e-6 m is refused; at 1e-6 m every ground normal is finite",
          "[entry-checks]") {
  const Terrain plane = PlaneTerrain(20.0f, 4.0f, 0.05f);
  for (const float cell :
       {1e-40f, std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::min(), 1e-30f,
        1e-13f, std::nextafter(kMinTerrainCell, 0.0f)}) {
    INFO("cell " << cell);
    Terrain t = plane;
    t.cell = cell;
    const Error refused = t.Validate();
    CHECK(refused.code == ErrorCode::kInvalidInput);
    CHECK(refused.message.find("terrain cell must be a positive number of at least 1e-6 m") == 0);
    CHECK(ValidateCrowdInputs(DefaultHumanoidRig(), t).message == refused.message);
    Frame walk;
    AnimateCrowd(DefaultHumanoidRig(), t, SomeWalkers(plane, 3), 0.5f, 0.0f, walk.humanoids,
                 walk.locals, walk.targets);
    CHECK(AllRootsNaN(walk));
    // The public samplers refuse it too.
    bool outside = false;
    CHECK(std::isnan(TerrainHeight(t, 0.0f, 0.0f, outside)));
    CHECK(outside);
    CHECK(std::isnan(TerrainNormal(t, 0.0f, 0.0f).y));
  }
  {
    Terrain t = plane;
    t.cell = 1e-30f;
    CHECK(t.Validate().message ==
          "terrain cell must be a positive number of at least 1e-6 m, not 1e-30");
  }

  // The smallest cell, the steepest heights: slopes of 2e12 stay within float, the normal unit.
  std::mt19937 rng(20261225);
  std::uniform_real_distribution<float> height(-1e6f, 1e6f), unit(-0.5f, 1.5f);
  for (int trial = 0; trial < 50; ++trial) {
    Terrain t;
    t.cell = kMinTerrainCell;
    t.samples_x = t.samples_z = 4;
    t.heights.resize(16);
    for (float& h : t.heights) h = trial % 2 ? height(rng) : (rng() % 2 ? 1e6f : -1e6f);
    REQUIRE_FALSE(t.Validate());
    for (int k = 0; k < 20; ++k) {
      const float x = unit(rng) * 3.0f * t.cell, z = unit(rng) * 3.0f * t.cell;
      const glm::vec3 n = TerrainNormal(t, x, z);
      INFO("trial " << trial << " at " << x << ", " << z << ": " << n.x << " " << n.y << " "
                    << n.z);
      REQUIRE(std::isfinite(n.x));
      REQUIRE(std::isfinite(n.y));
      REQUIRE(std::isfinite(n.z));
      CHECK(std::abs(glm::length(n) - 1.0f) <= 1e-5f);
    }
  }
}

TEST_CASE("TerrainHeight and TerrainNormal on a grid they cannot sample read nothing: NaN",
          "[entry-checks]") {
  Terrain t = PlaneTerrain(6.0f, 4.0f, 0.02f);
  bool outside = false;
  REQUIRE(std::isfinite(TerrainHeight(t, 1.0f, 0.0f, outside)));
  SECTION("heights far fewer than samples_x * samples_z") { t.heights.resize(4); }
  SECTION("no heights") { t.heights.clear(); }
  SECTION("samples_x of 1") {
    t.samples_x = 1;
    t.heights.resize(t.samples_z);
  }
  SECTION("samples_x * samples_z past the heights by overflow of 32 bits") {
    t.samples_x = 65536;
    t.samples_z = 65536;
  }
  SECTION("a point that is NaN") {
    CHECK(std::isnan(TerrainHeight(t, kNaN, 0.0f, outside)));
    CHECK(std::isnan(TerrainNormal(t, 1.0f, kNaN).x));
    return;
  }
  CHECK(std::isnan(TerrainHeight(t, 1.0f, 0.0f, outside)));
  CHECK(outside);
  CHECK(std::isnan(TerrainNormal(t, 1.0f, 0.0f).y));
}

TEST_CASE("ForwardKinematics and WorldToLocal on an edited rig or wrong spans: NaN outputs",
          "[entry-checks]") {
  const Rig& good = DefaultHumanoidRig();
  const std::size_t n = good.joints.size();
  Humanoid h{};
  h.root_position_ws = glm::vec3(1.0f, 1.0f, 0.0f);
  const std::vector<glm::quat> locals(n, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  std::vector<JointPose> pose(n);
  ForwardKinematics(good, h, locals, pose);
  for (const JointPose& p : pose) REQUIRE(std::isfinite(p.position_ws.x));
  std::vector<glm::quat> rotations(n);
  std::vector<glm::vec3> translations(n);
  WorldToLocal(good, pose, rotations, translations);
  for (const glm::quat& q : rotations) REQUIRE(std::isfinite(q.w));

  const auto all_nan = [](const std::vector<JointPose>& poses) {
    for (const JointPose& p : poses)
      if (!std::isnan(p.position_ws.x) || !std::isnan(p.rotation_ws.w)) return false;
    return true;
  };
  for (const RigEdit& e : OutOfRangeEdits()) {
    Rig rig = good;
    e.edit(rig);
    if (!e.joints) continue;
    INFO(e.name);
    std::vector<JointPose> out(n, pose[0]);
    ForwardKinematics(rig, h, std::span(locals).first(rig.joints.size()),
                      std::span(out).first(rig.joints.size()));
    if (!rig.joints.empty()) CHECK(all_nan(out));
    std::vector<glm::quat> r(n, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
    std::vector<glm::vec3> t(n, glm::vec3(0.0f));
    WorldToLocal(rig, std::span(pose).first(rig.joints.size()),
                 std::span(r).first(rig.joints.size()), std::span(t).first(rig.joints.size()));
    if (!rig.joints.empty()) CHECK((std::isnan(r[0].w) && std::isnan(t[0].x)));
  }
  SECTION("spans of the wrong size") {
    std::vector<JointPose> out(n - 1, pose[0]);
    ForwardKinematics(good, h, locals, out);
    CHECK(all_nan(out));
    ForwardKinematics(good, h, std::span(locals).first(n - 1), pose);
    CHECK(all_nan(pose));
    WorldToLocal(good, std::span(pose).first(n - 1), rotations, translations);
    CHECK(std::isnan(rotations[0].w));
  }
  SECTION("rest rotations neither one per joint nor none") {
    Rig rig = good;
    rig.rest_rotations.assign(3, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
    WorldToLocal(rig, pose, rotations, translations);
    CHECK(std::isnan(rotations[n - 1].w));
    CHECK(std::isnan(translations[n - 1].x));
  }
}
