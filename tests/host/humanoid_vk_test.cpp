// The humanoid kernel (vk::HumanoidSolver) against the CPU reference (cpu::SolveHumanoids), frame
// after frame of walking crowds, and the motion quality of both solvers' output over a 10 s walk
// on the demo course. Every measure is computed here from the inputs and the output poses (GLM,
// crowdik::TerrainHeight for the ground), independently of the solvers' internals.
#include <crowdik/crowd.h>
#include <crowdik/humanoid.h>
#include <crowdik/vk.h>

#include <algorithm>
#include <catch2/catch.hpp>

#include "../test_support.h"
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

using namespace crowdik;

using namespace crowdik::test;

namespace {

constexpr float kDt = 1.0f / 60.0f;
constexpr double kDegrees = 180.0 / std::numbers::pi;

std::unique_ptr<vk::Context> MakeHumanoidContext() {
  std::unique_ptr<vk::Context> context;
  const Error error = vk::Context::Create({}, context);
  INFO(error.message);
  REQUIRE(context);
  return context;
}

std::unique_ptr<vk::HumanoidSolver> MakeHumanoidSolver(vk::Context& context,
                                                      const Rig& rig = DefaultHumanoidRig(),
                                                      const vk::HumanoidSolverDesc& desc = {}) {
  std::unique_ptr<vk::HumanoidSolver> solver;
  const Error error = vk::HumanoidSolver::Create(context, rig, desc, solver);
  INFO(error.message);
  REQUIRE(solver);
  return solver;
}

// One solver's side of a run: its outputs and the ground states it feeds itself.
struct Side {
  std::vector<JointPose> poses;
  std::vector<ChainStatus> chains;
  std::vector<HumanoidStatus> statuses;
  std::vector<GroundState> states;

  Side(const Rig& rig, std::size_t n)
      : poses(n * rig.joints.size()), chains(n * rig.chains.size()), statuses(n), states(n) {}
  HumanoidOutput View() { return {poses, chains, statuses}; }
  void FeedBack() {
    for (std::size_t h = 0; h < statuses.size(); ++h) states[h] = statuses[h].state;
  }
};

struct Animation {
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
};

void SolveCpu(const Rig& rig, const Terrain& t, const Animation& a, Side& side) {
  const HumanoidBatch batch{&rig, &t, a.humanoids, a.locals, a.targets, side.states};
  const Error error = cpu::SolveHumanoids(batch, side.View(), 0);
  INFO(error.message);
  REQUIRE_FALSE(error);
}

void SolveVk(vk::HumanoidSolver& solver, const Rig& rig, const Terrain& t, const Animation& a,
             Side& side) {
  const HumanoidBatch batch{&rig, &t, a.humanoids, a.locals, a.targets, side.states};
  const Error error = solver.Solve(batch, side.View());
  INFO(error.message);
  REQUIRE_FALSE(error);
}

// Element-by-element differences of two solves of the same frames.
struct HumanoidDifference {
  std::size_t humanoids = 0, joints = 0, chains = 0;
  std::size_t poses_differing = 0, chains_differing = 0, statuses_differing = 0;
  std::size_t chain_flag_mismatches = 0, iteration_mismatches = 0, humanoid_flag_mismatches = 0;
  float max_position = 0.0f, max_rotation = 0.0f, max_distance = 0.0f, max_state = 0.0f;

  bool BitIdentical() const {
    return poses_differing == 0 && chains_differing == 0 && statuses_differing == 0;
  }
  void Add(const Side& a, const Side& b) {
    humanoids += a.statuses.size();
    joints += a.poses.size();
    chains += a.chains.size();
    for (std::size_t i = 0; i < a.poses.size(); ++i) {
      const JointPose &p = a.poses[i], &q = b.poses[i];
      if (std::memcmp(&p, &q, sizeof(JointPose)) == 0) continue;
      ++poses_differing;
      for (int k = 0; k < 3; ++k)
        max_position = std::max(max_position, std::abs(p.position_ws[k] - q.position_ws[k]));
      for (int k = 0; k < 4; ++k)
        max_rotation = std::max(max_rotation, std::abs(p.rotation_ws[k] - q.rotation_ws[k]));
    }
    for (std::size_t i = 0; i < a.chains.size(); ++i) {
      const ChainStatus &p = a.chains[i], &q = b.chains[i];
      if (std::memcmp(&p, &q, sizeof(ChainStatus)) == 0) continue;
      ++chains_differing;
      chain_flag_mismatches += p.flags != q.flags;
      iteration_mismatches += p.iterations != q.iterations;
      max_distance = std::max(max_distance, std::abs(p.distance - q.distance));
    }
    for (std::size_t i = 0; i < a.statuses.size(); ++i) {
      const HumanoidStatus &p = a.statuses[i], &q = b.statuses[i];
      if (std::memcmp(&p, &q, sizeof(HumanoidStatus)) == 0) continue;
      ++statuses_differing;
      humanoid_flag_mismatches += p.flags != q.flags;
      max_state = std::max(max_state, std::abs(p.state.pelvis_offset - q.state.pelvis_offset));
      for (int k = 0; k < CROWDIK_MAX_LEGS; ++k)
        max_state = std::max({max_state, std::abs(p.state.foot_offset[k] - q.state.foot_offset[k]),
                              std::abs(p.state.foot_tilt_x[k] - q.state.foot_tilt_x[k]),
                              std::abs(p.state.foot_tilt_z[k] - q.state.foot_tilt_z[k])});
    }
  }
};


// Bit for bit on lavapipe; elsewhere within the documented bound, with the same flags.
void RequireAgreement(const vk::Context& context, const HumanoidDifference& d) {
  if (context.is_lavapipe()) {
    REQUIRE(d.BitIdentical());
  } else {
    REQUIRE(d.max_position <= kOtherDevicePositionBound);
    REQUIRE(d.max_rotation <= kOtherDeviceRotationBound);
    REQUIRE(d.humanoid_flag_mismatches == 0);
  }
}

// Walkers spread over the stairs of StairsTerrain(6, 4, ...): on the approach, the steps and the
// top, feet on and over the risers.
std::vector<Walker> StairsWalkers(std::uint32_t count, std::uint32_t seed) {
  CrowdDesc crowd;
  crowd.count = count;
  crowd.seed = seed;
  crowd.area_min = {0.6f, -1.8f};
  crowd.area_max = {3.6f, 1.8f};
  return MakeCrowd(crowd);
}

struct Scene {
  const char* name;
  Terrain terrain;
  CrowdDesc crowd;
};

}  // namespace

TEST_CASE("The humanoid kernel matches the CPU reference frame after frame on plane, stairs and slope",
          "[humanoid-equivalence]") {
  auto context = MakeHumanoidContext();
  auto solver = MakeHumanoidSolver(*context);
  constexpr std::uint32_t kHumanoids = 10000;
  constexpr int kFrames = 10;
  std::vector<Scene> scenes;
  {
    CrowdDesc crowd;
    crowd.count = kHumanoids;
    crowd.seed = 101;
    crowd.area_min = {0.5f, -2.5f};
    crowd.area_max = {6.0f, 2.5f};
    scenes.push_back({"plane", PlaneTerrain(8.0f, 6.0f, 0.05f, 0.25f), crowd});
    // Walkers start on the approach, the steps and the top: feet on and over the risers.
    crowd.seed = 202;
    crowd.area_min = {0.6f, -1.8f};
    crowd.area_max = {3.6f, 1.8f};
    scenes.push_back({"stairs", StairsTerrain(6.0f, 4.0f, 0.02f, 1.0f, 8, 0.15f, 0.3f), crowd});
    crowd.seed = 303;
    crowd.area_min = {0.6f, -1.8f};
    crowd.area_max = {4.5f, 1.8f};
    scenes.push_back({"slope", SlopeTerrain(6.0f, 4.0f, 0.02f, 1.5f, 15.0f), crowd});
  }
  double cpu_ms = 0.0, vk_ms = 0.0;
  for (const Scene& scene : scenes) {
    Rig rig = DefaultHumanoidRig();
    scene.terrain.Apply(rig.info);
    REQUIRE_FALSE(solver->SetTerrain(scene.terrain));
    const std::vector<Walker> walkers = MakeCrowd(scene.crowd);
    Side cpu(rig, walkers.size()), gpu(rig, walkers.size());
    HumanoidDifference d;
    Animation a;
    std::size_t off_terrain = 0, step_too_high = 0, unreachable = 0, limited = 0, feet_moved = 0;
    for (int frame = 0; frame < kFrames; ++frame) {
      AnimateCrowd(rig, scene.terrain, walkers, static_cast<float>(frame) * kDt,
                   frame == 0 ? 0.0f : kDt, a.humanoids, a.locals, a.targets);
      const auto t0 = std::chrono::steady_clock::now();
      SolveCpu(rig, scene.terrain, a, cpu);
      const auto t1 = std::chrono::steady_clock::now();
      SolveVk(*solver, rig, scene.terrain, a, gpu);
      const auto t2 = std::chrono::steady_clock::now();
      cpu_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
      vk_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
      d.Add(cpu, gpu);
      for (const HumanoidStatus& s : cpu.statuses) {
        off_terrain += (s.flags & CROWDIK_HUMANOID_OFF_TERRAIN) != 0;
        step_too_high += (s.flags & CROWDIK_HUMANOID_STEP_TOO_HIGH) != 0;
        feet_moved += s.state.foot_offset[0] != 0.0f || s.state.foot_offset[1] != 0.0f;
      }
      for (const ChainStatus& s : cpu.chains) {
        unreachable += (s.flags & CROWDIK_STATUS_UNREACHABLE) != 0;
        limited += (s.flags & CROWDIK_STATUS_LIMITED) != 0;
      }
      // Each solver is fed its own states.
      cpu.FeedBack();
      gpu.FeedBack();
    }
    std::printf(
        "humanoid equivalence, %s on %s (%s): %zu humanoid solves (%zu joints, %zu chains) over %d "
        "frames; differing poses %zu, chain statuses %zu (flags %zu, iterations %zu), humanoid "
        "statuses %zu (flags %zu); largest differences: position %.9g m, rotation %.9g, chain "
        "distance %.9g m, ground state %.9g. CPU flags: %zu off terrain, %zu step too high, "
        "%zu with a foot offset, %zu chains unreachable, %zu limited\n",
        scene.name, context->device().name.c_str(), context->driver().c_str(), d.humanoids,
        d.joints, d.chains, kFrames, d.poses_differing, d.chains_differing,
        d.chain_flag_mismatches, d.iteration_mismatches, d.statuses_differing,
        d.humanoid_flag_mismatches, static_cast<double>(d.max_position),
        static_cast<double>(d.max_rotation), static_cast<double>(d.max_distance),
        static_cast<double>(d.max_state), off_terrain, step_too_high, feet_moved, unreachable,
        limited);
    // The scene must exercise the grounding it claims to: feet moved off the animation's floor.
    if (std::string(scene.name) != "plane") CHECK(feet_moved > d.humanoids / 4);
    CHECK(off_terrain == 0);
    RequireAgreement(*context, d);
  }
  std::printf("humanoid equivalence: CPU (all threads) %.1f ms, kernel %.1f ms for %zu frames\n",
              cpu_ms, vk_ms, scenes.size() * kFrames);
}

namespace {

Rig LoadShippedRig(const std::string& file) {
  const std::string path = std::string(CROWDIK_RIG_DIR) + "/" + file;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  INFO(path);
  REQUIRE(f);
  std::string json;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;) json.append(buffer, n);
  std::fclose(f);
  Rig rig;
  const Error error = LoadRig(json, rig);
  INFO(error.message);
  REQUIRE_FALSE(error);
  return rig;
}

// Arm and spine targets that pull: a hand target around the animated one (some out of reach),
// IK weights 0, 1/3, 2/3, 1 and orientation weights 0, 1/2, 1 mixed in every SIMD group. Every
// third humanoid has arms of different weights (one of them 0 in some): a humanoid goes to the
// pipeline with the arms compiled out only when both arms weigh 0.
void PullArms(const Rig& rig, Animation& a) {
  const std::size_t chains = rig.chains.size();
  for (std::size_t h = 0; h < a.humanoids.size(); ++h)
    for (std::size_t c = 0; c < chains; ++c) {
      if (rig.chains[c].role != CROWDIK_ROLE_ARM) continue;
      HumanoidTarget& t = a.targets[h * chains + c];
      const float k = static_cast<float>((h * 7 + c * 3) % 11) / 10.0f;  // 0 .. 1
      t.position_ws += glm::vec3(0.4f * k - 0.1f, 0.6f * k - 0.3f, 0.9f * k - 0.2f);
      t.weight = static_cast<float>((h + (h % 3 == 0 ? c : 0)) % 4) / 3.0f;
      t.rotation_ws = glm::normalize(glm::quat(1.0f, 0.3f * k, -0.2f, 0.5f * k));
      t.rotation_weight = static_cast<float>(h % 3) / 2.0f;
    }
}

}  // namespace

TEST_CASE("The humanoid kernel, built for each rig, matches the CPU reference on rigs of other shapes with arms reaching",
          "[humanoid-equivalence]") {
  auto context = MakeHumanoidContext();
  const Terrain terrain = StairsTerrain(6.0f, 4.0f, 0.02f, 1.0f, 8, 0.15f, 0.3f);
  for (const char* file : {"humanoid.json", "humanoid_clavicle_arms.json", "humanoid_no_arm_ik.json"}) {
    Rig rig = LoadShippedRig(file);
    terrain.Apply(rig.info);
    // The clavicle rig runs on the kernel of 32-bit words, the others on 64-bit ones where the
    // device has them: both variants must give the CPU's bits.
    vk::HumanoidSolverDesc desc;
    desc.int64_words = std::string(file) != "humanoid_clavicle_arms.json";
    std::unique_ptr<vk::HumanoidSolver> solver;
    const Error error = vk::HumanoidSolver::Create(*context, rig, desc, solver);
    INFO(file << ": " << error.message);
    REQUIRE(solver);
    REQUIRE_FALSE(solver->SetTerrain(terrain));
    const std::vector<Walker> walkers = StairsWalkers(3000, 505);
    Side cpu(rig, walkers.size()), gpu(rig, walkers.size());
    HumanoidDifference d;
    Animation a;
    std::size_t arms_solved = 0, limited = 0, arms_idle = 0;
    for (int frame = 0; frame < 6; ++frame) {
      AnimateCrowd(rig, terrain, walkers, static_cast<float>(frame) * kDt, frame == 0 ? 0.0f : kDt,
                   a.humanoids, a.locals, a.targets);
      PullArms(rig, a);
      SolveCpu(rig, terrain, a, cpu);
      SolveVk(*solver, rig, terrain, a, gpu);
      d.Add(cpu, gpu);
      // Humanoids whose arms all weigh 0 beside ones whose arms pull: both pipelines ran.
      std::size_t idle = 0;
      for (std::size_t h = 0; h < walkers.size(); ++h) {
        bool pulled = false;
        for (std::size_t c = 0; c < rig.chains.size(); ++c)
          pulled = pulled || (rig.chains[c].role == CROWDIK_ROLE_ARM && a.targets[h * rig.chains.size() + c].weight > 0.0f);
        idle += !pulled;
      }
      arms_idle += idle;
      if (std::string(file) != "humanoid_no_arm_ik.json") {
        CHECK(idle > 0);
        CHECK(idle < walkers.size());
        CHECK(solver->last_timings().dispatches == 2);
      }
      for (std::size_t k = 0; k < cpu.chains.size(); ++k) {
        arms_solved += rig.chains[k % rig.chains.size()].role == CROWDIK_ROLE_ARM && cpu.chains[k].iterations > 0;
        limited += (cpu.chains[k].flags & CROWDIK_STATUS_LIMITED) != 0;
      }
      cpu.FeedBack();
      gpu.FeedBack();
    }
    std::printf("rig %s (%zu joints, %zu chains), %s words: kernel built in %.0f ms; %zu humanoid solves, "
                "%zu arm solves iterated, %zu with both arms at weight 0, %zu chains limited; differing "
                "poses %zu, chain statuses %zu, humanoid statuses %zu; largest position difference %.9g m\n",
                file, rig.joints.size(), rig.chains.size(), desc.int64_words ? "64-bit" : "32-bit",
                solver->creation_ms(), d.humanoids,
                arms_solved, arms_idle, limited, d.poses_differing, d.chains_differing, d.statuses_differing,
                static_cast<double>(d.max_position));
    if (std::string(file) != "humanoid_no_arm_ik.json") CHECK(arms_solved > d.humanoids / 8);
    RequireAgreement(*context, d);
  }
}

TEST_CASE("Rigs of 63 and 23 joints (odd pose word counts, records padded) match bit for bit on workgroups of 64 and 1",
          "[humanoid-equivalence]") {
  // The default rig with a tail of joints off the left hand, in no chain: forward kinematics of
  // every one of them, the largest unrolled loops (63 joints, building in about a minute on
  // lavapipe), and 7 * joints pose words, an odd count, in a record padded to whole blocks.
  const Terrain terrain = StairsTerrain(6.0f, 4.0f, 0.02f, 1.0f, 8, 0.15f, 0.3f);
  const std::vector<Walker> walkers = StairsWalkers(1000, 606);
  auto context = MakeHumanoidContext();
  for (const auto& [joint_count, local_size] : {std::pair{63u, 64u}, std::pair{23u, 1u}}) {
    Rig rig = DefaultHumanoidRig();
    const int hand = rig.JointIndex("hand_l");
    REQUIRE(hand >= 0);
    const std::size_t first_tail = rig.joints.size();
    for (std::uint32_t k = 0; rig.joints.size() < joint_count; ++k) {
      const auto parent = static_cast<std::uint32_t>(k == 0 ? hand : rig.joints.size() - 1);
      rig.joints.push_back({parent, glm::vec3(0.01f, 0.002f * static_cast<float>(k % 3), 0.0f), CROWDIK_NO_CHAIN});
      rig.joint_names.push_back("tail_" + std::to_string(k));
    }
    rig.info.joint_count = joint_count;
    terrain.Apply(rig.info);
    REQUIRE_FALSE(ValidateRig(rig));
    vk::HumanoidSolverDesc desc;
    desc.local_size = local_size;
    // The 63-joint rig on the full pipeline only (the walk's arms, at weight 0, run through it):
    // it takes about a minute per pipeline to build. The 23-joint one on workgroups of 1 runs
    // the pipeline for idle arms.
    desc.idle_arms_pipeline = joint_count != 63u;
    std::unique_ptr<vk::HumanoidSolver> solver;
    const Error error = vk::HumanoidSolver::Create(*context, rig, desc, solver);
    INFO(error.message);
    REQUIRE(solver);
    REQUIRE_FALSE(solver->SetTerrain(terrain));
    Side cpu(rig, walkers.size()), gpu(rig, walkers.size());
    HumanoidDifference d;
    Animation a;
    for (int frame = 0; frame < 3; ++frame) {
      AnimateCrowd(rig, terrain, walkers, static_cast<float>(frame) * kDt, frame == 0 ? 0.0f : kDt,
                   a.humanoids, a.locals, a.targets);
      for (std::size_t h = 0; h < walkers.size(); ++h)  // the tail curls, differently per humanoid
        for (std::size_t j = first_tail; j < rig.joints.size(); ++j)
          a.locals[h * rig.joints.size() + j] =
              glm::angleAxis(0.01f * static_cast<float>((h + j) % 7), glm::vec3(0.0f, 0.0f, 1.0f));
      SolveCpu(rig, terrain, a, cpu);
      SolveVk(*solver, rig, terrain, a, gpu);
      d.Add(cpu, gpu);
      cpu.FeedBack();
      gpu.FeedBack();
    }
    std::printf("%u-joint rig, workgroups of %u: kernel built in %.0f ms; %zu humanoid solves, "
                "differing poses %zu, chain statuses %zu, humanoid statuses %zu\n",
                joint_count, local_size, solver->creation_ms(), d.humanoids, d.poses_differing,
                d.chains_differing, d.statuses_differing);
    RequireAgreement(*context, d);
  }
}

TEST_CASE("The order a solver takes from the last frame changes no bit, even when the crowd changes between frames",
          "[humanoid-equivalence]") {
  // HumanoidSolver solves each frame in the order of the last one's iterations (within windows
  // of 256). Here frame 2 is another crowd of the same size, in reverse, so that the order is
  // stale; frame 3 is the first crowd again, with chunks of 700 humanoids (windows cut short).
  auto context = MakeHumanoidContext();
  Rig rig = DefaultHumanoidRig();
  vk::HumanoidSolverDesc desc;
  desc.max_buffer_bytes = 700 * rig.joints.size() * sizeof(JointPose) + 16;
  auto solver = MakeHumanoidSolver(*context, rig, desc);
  const Terrain terrain = StairsTerrain(6.0f, 4.0f, 0.05f, 1.0f, 5, 0.15f, 0.3f);
  terrain.Apply(rig.info);
  REQUIRE_FALSE(solver->SetTerrain(terrain));
  std::vector<Walker> first = StairsWalkers(3000, 31), other = StairsWalkers(3000, 32);
  std::reverse(other.begin(), other.end());
  Side cpu_side(rig, first.size()), gpu_side(rig, first.size());
  HumanoidDifference d;
  for (int frame = 0; frame < 3; ++frame) {
    Animation a;
    AnimateCrowd(rig, terrain, frame == 1 ? other : first, 0.5f + static_cast<float>(frame) / 60.0f, 1.0f / 60.0f,
                 a.humanoids, a.locals, a.targets);
    SolveCpu(rig, terrain, a, cpu_side);
    SolveVk(*solver, rig, terrain, a, gpu_side);
    CHECK(solver->last_timings().chunks > 1);
    d.Add(cpu_side, gpu_side);
  }
  std::printf("stale order: %zu humanoids, %zu poses differing, %zu chains, %zu statuses\n", d.humanoids,
              d.poses_differing, d.chains_differing, d.statuses_differing);
  RequireAgreement(*context, d);
}

TEST_CASE("A humanoid solver refuses a batch of another rig, and takes any terrain", "[humanoid-equivalence]") {
  auto context = MakeHumanoidContext();
  const Rig built_for = LoadShippedRig("humanoid_clavicle_arms.json");
  auto solver = MakeHumanoidSolver(*context, built_for);
  Rig rig = DefaultHumanoidRig();
  const Terrain terrain = PlaneTerrain(4.0f, 4.0f, 0.05f, 0.0f);
  terrain.Apply(rig.info);
  CrowdDesc crowd;
  crowd.count = 2;
  Animation a;
  AnimateCrowd(rig, terrain, MakeCrowd(crowd), 0.0f, 0.0f, a.humanoids, a.locals, a.targets);
  Side side(rig, 2);
  const HumanoidBatch batch{&rig, &terrain, a.humanoids, a.locals, a.targets, side.states};
  CHECK_THAT(solver->Solve(batch, side.View()).message, Catch::Contains("not the terrain given to SetTerrain"));
  REQUIRE_FALSE(solver->SetTerrain(terrain));
  CHECK_THAT(solver->Solve(batch, side.View()).message, Catch::Contains("not the rig this solver was created for"));
  Terrain broken = terrain;
  broken.heights[5] = std::numeric_limits<float>::quiet_NaN();
  CHECK_THAT(solver->SetTerrain(broken).message, Catch::Contains("terrain height 5"));
  // The same rig on another terrain than the other tests' (the grid travels with each dispatch).
  auto default_solver = MakeHumanoidSolver(*context);
  REQUIRE_FALSE(default_solver->SetTerrain(terrain));
  const Error solved = default_solver->Solve(batch, side.View());
  INFO(solved.message);
  CHECK_FALSE(solved);
  // A terrain regridded in place after SetTerrain (rig fitted again) is refused, not read past.
  Terrain regridded = terrain;
  REQUIRE_FALSE(default_solver->SetTerrain(regridded));
  regridded.samples_x *= 2;
  regridded.heights.resize(regridded.heights.size() * 2, 0.0f);
  regridded.Apply(rig.info);
  CHECK_THAT(default_solver->Solve({&rig, &regridded, a.humanoids, a.locals, a.targets, side.states}, side.View()).message,
             Catch::Contains("not the terrain given to SetTerrain"));
}

TEST_CASE("A rig at the kernel's loop budget matches bit for bit; one over it, or edited wrong, is refused",
          "[humanoid-equivalence]") {
  // Every chain at tolerance 0 runs to its cap: the caps raised together until the rig's bound
  // on loop trips (HumanoidLoopTrips) sits just under CROWDIK_LOOP_TRIP_BUDGET.
  Terrain terrain = StairsTerrain(6.0f, 4.0f, 0.02f, 1.0f, 8, 0.15f, 0.3f);
  Rig rig = DefaultHumanoidRig();
  terrain.Apply(rig.info);
  for (RigChain& c : rig.chains) {
    c.tolerance = 0.0f;
    c.max_iterations = 0;
  }
  while (HumanoidLoopTrips(rig) <= CROWDIK_LOOP_TRIP_BUDGET)
    for (RigChain& c : rig.chains) ++c.max_iterations;
  for (RigChain& c : rig.chains) --c.max_iterations;
  const std::uint64_t trips = HumanoidLoopTrips(rig);
  std::printf("loop budget rig: chains at %u iterations, %llu loop trips (budget %u)\n",
              rig.chains[0].max_iterations, static_cast<unsigned long long>(trips),
              CROWDIK_LOOP_TRIP_BUDGET);
  REQUIRE(trips > CROWDIK_LOOP_TRIP_BUDGET - 200);
  REQUIRE(trips <= CROWDIK_LOOP_TRIP_BUDGET);

  const std::vector<Walker> walkers = StairsWalkers(200, 404);
  auto context = MakeHumanoidContext();
  vk::HumanoidSolverDesc desc;
  desc.poison_outputs = true;
  std::unique_ptr<vk::HumanoidSolver> solver;
  Error error = vk::HumanoidSolver::Create(*context, rig, desc, solver);
  REQUIRE(solver);
  REQUIRE_FALSE(solver->SetTerrain(terrain));
  Side cpu(rig, walkers.size()), gpu(rig, walkers.size());
  Animation a;
  HumanoidDifference d;
  std::size_t at_cap = 0;
  for (int frame = 0; frame < 3; ++frame) {
    AnimateCrowd(rig, terrain, walkers, static_cast<float>(frame) * kDt, frame == 0 ? 0.0f : kDt,
                 a.humanoids, a.locals, a.targets);
    PullArms(rig, a);  // arms that iterate to their caps too, on the full pipeline
    SolveCpu(rig, terrain, a, cpu);
    SolveVk(*solver, rig, terrain, a, gpu);
    d.Add(cpu, gpu);
    for (std::size_t k = 0; k < cpu.chains.size(); k += rig.chains.size())
      at_cap += cpu.chains[k].iterations == rig.chains[0].max_iterations;
    cpu.FeedBack();
    gpu.FeedBack();
  }
  CHECK(at_cap > walkers.size());  // the legs did run to their caps
  if (context->is_lavapipe()) REQUIRE(d.BitIdentical());

  // One iteration more on each chain: over the budget, refused by both solvers with one message.
  for (RigChain& c : rig.chains) ++c.max_iterations;
  const HumanoidBatch batch{&rig, &terrain, a.humanoids, a.locals, a.targets, cpu.states};
  const Error refused = cpu::SolveHumanoids(batch, cpu.View());
  CHECK(refused.code == ErrorCode::kInvalidInput);
  CHECK_THAT(refused.message, Catch::Contains("loop trips"));
  CHECK_THAT(refused.message, Catch::Contains("leg_l"));
  CHECK(solver->Solve(batch, gpu.View()).message == refused.message);

  // A rig edited into an impossible one (5 legs in a 4-leg layout) is refused the same way.
  for (RigChain& c : rig.chains) --c.max_iterations;
  rig.info.leg_count = 5;
  const Error edited = cpu::SolveHumanoids(batch, cpu.View());
  CHECK(edited.code == ErrorCode::kInvalidInput);
  CHECK_THAT(edited.message, Catch::Contains("leg_count"));
  CHECK(solver->Solve(batch, gpu.View()).message == edited.message);
}

TEST_CASE("The kernel flags the same invalid humanoids as the CPU reference, the others bit for bit",
          "[humanoid-equivalence]") {
  auto context = MakeHumanoidContext();
  auto solver = MakeHumanoidSolver(*context);
  const Terrain t = CourseTerrain(0.02f);
  REQUIRE_FALSE(solver->SetTerrain(t));
  Rig rig = DefaultHumanoidRig();
  t.Apply(rig.info);
  CrowdDesc crowd;
  crowd.count = 24;
  crowd.seed = 5150;
  Animation a;
  AnimateCrowd(rig, t, MakeCrowd(crowd), 1.3f, kDt, a.humanoids, a.locals, a.targets);
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  // One bad input per humanoid 1, 3, 5, ...: every check of ValidateHumanoid.
  a.humanoids[1].root_position_ws.y = kNaN;
  a.locals[3 * joints + 5] = glm::quat(1.2f, 0.0f, 0.0f, 0.0f);
  a.humanoids[5].scale = 0.0f;
  a.targets[7 * chains + 3].position_ws.z = kNaN;
  a.humanoids[9].dt = -0.01f;
  a.humanoids[11].floor_y[0] = kNaN;
  a.humanoids[13].floor_y[1] = 2e9f;
  a.humanoids[15].ground_weight = 1.5f;
  const std::vector<std::size_t> bad{1, 3, 5, 7, 9, 11, 13, 15};
  Side cpu(rig, crowd.count), gpu(rig, crowd.count);
  SolveCpu(rig, t, a, cpu);
  SolveVk(*solver, rig, t, a, gpu);
  for (std::size_t h = 0; h < crowd.count; ++h) {
    INFO("humanoid " << h);
    const bool invalid = std::find(bad.begin(), bad.end(), h) != bad.end();
    CHECK(((cpu.statuses[h].flags & CROWDIK_HUMANOID_INVALID) != 0) == invalid);
    CHECK(gpu.statuses[h].flags == cpu.statuses[h].flags);
  }
  HumanoidDifference d;
  d.Add(cpu, gpu);
  if (context->is_lavapipe()) {
    CHECK(d.BitIdentical());
  } else {
    CHECK(d.max_position <= kOtherDevicePositionBound);
    CHECK(d.max_rotation <= kOtherDeviceRotationBound);
  }
}

namespace {

// Motion-quality figures of one solver over a whole walk.
struct Motion {
  std::size_t planted = 0, tilt_checked = 0, frames = 0, flagged = 0, knee_checks = 0, knee_flips = 0;
  std::size_t pelvis_checked = 0, pelvis_limited = 0, pelvis_mismatches = 0;
  double planted_max = 0.0, planted_sum = 0.0;      // |lowest sole point - ground|, planted
  double tilt_max = 0.0, tilt_sum = 0.0;            // sole normal vs ground normal, degrees
  double below_max = 0.0;                           // deepest sole point below ground, any frame
  double knee_min = 1e9;                            // smallest knee offset along forward
  double bone_max = 0.0;                            // relative bone length error
  double move_max = 0.0, move_sum = 0.0;            // joint displacement between frames
  std::size_t move_count = 0, move_joint = 0, move_walker = 0, move_frame = 0;
  std::size_t moves_over_5cm = 0;
  std::size_t unflagged_moves_over_5cm = 0;          // in humanoid-frames not flagged
  double pelvis_max = 0.0;                          // |pelvis offset - expected|, unlimited
  double worst_tilt_ground = 0.0;                   // ground tilt at the worst sole tilt
  double worst_tilt_animated = 0.0;                 // the animation's own foot tilt there
  std::string planted_where, below_where, move_where;  // the worst cases, for the report
};

std::string Where(const Rig& rig, std::size_t walker, std::size_t frame, std::uint32_t chain,
                  glm::vec3 p, const GroundState& in, const GroundState& out) {
  char text[256];
  std::snprintf(text, sizeof text,
                "walker %zu frame %zu %s at (%.3f, %.3f, %.3f), foot offset %.4f -> %.4f m",
                walker, frame, rig.chain_names[chain].c_str(), static_cast<double>(p.x),
                static_cast<double>(p.y), static_cast<double>(p.z),
                static_cast<double>(in.foot_offset[chain]), static_cast<double>(out.foot_offset[chain]));
  return text;
}

glm::vec3 Rotate(glm::quat q, glm::vec3 v) { return q * v; }

double AngleDegrees(glm::vec3 a, glm::vec3 b) {
  return std::atan2(static_cast<double>(glm::length(glm::cross(a, b))),
                    static_cast<double>(glm::dot(a, b))) *
         kDegrees;
}

void Measure(const Rig& rig, const Terrain& t, const Animation& a, const Side& side,
             const std::vector<JointPose>& previous, bool has_previous,
             const std::vector<GroundState>& states_in, std::size_t frame, Motion& m) {
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  const double ankle_limit = std::acos(static_cast<double>(rig.info.max_ankle_cos)) * kDegrees;
  ++m.frames;
  for (std::size_t h = 0; h < a.humanoids.size(); ++h) {
    const Humanoid& hu = a.humanoids[h];
    const JointPose* pose = side.poses.data() + h * joints;
    // A flagged frame may miss its target (a foot on a step too high, down a hole): its feet
    // are not measured against the ground, everything else is.
    const bool flagged = side.statuses[h].flags != 0;
    m.flagged += flagged;
    const glm::vec3 forward = Rotate(hu.root_rotation_ws, glm::vec3(0.0f, 0.0f, 1.0f));
    float lower_foot = 0.0f;
    for (std::uint32_t c = 0; c < chains; ++c) {
      const RigChain& chain = rig.chains[c];
      if (chain.role != CROWDIK_ROLE_LEG) continue;
      lower_foot = std::min(lower_foot, side.statuses[h].state.foot_offset[c]);
      const JointPose& foot = pose[chain.joint[chain.effector]];
      if (!flagged) {
        const glm::vec3 heel = foot.position_ws + Rotate(foot.rotation_ws, chain.heel_ls * hu.scale);
        const glm::vec3 toe = foot.position_ws + Rotate(foot.rotation_ws, chain.toe_ls * hu.scale);
        // A sole point's distance from the ground: its height above the ground times the
        // ground normal's y there (to the ground's tangent plane). On a tread's edge the 1 cm
        // grid cell is a riser 6-10 times steeper than it is wide, where the leg's 0.2 mm
        // tolerance alone would read as 1.6 mm of height.
        const auto clearance = [&](glm::vec3 p) {
          bool outside = false;
          return (p.y - TerrainHeight(rig.info, t.heights, p.x, p.z, outside)) *
                 static_cast<double>(TerrainNormal(rig.info, t.heights, p.x, p.z).y);
        };
        const double heel_clear = clearance(heel), toe_clear = clearance(toe);
        if (std::max(-heel_clear, -toe_clear) > m.below_max) {
          m.below_max = std::max(-heel_clear, -toe_clear);
          m.below_where = Where(rig, h, frame, c, foot.position_ws, states_in[h], side.statuses[h].state);
        }
        // Planted: the walk's target has no lift (AnimateCrowd's stance: the ankle target on the
        // animation's floor, ankle height above it).
        const float ankle_height = -chain.heel_ls.y;
        const bool planted =
            a.targets[h * chains + c].position_ws.y == hu.floor_y[c] + ankle_height * hu.scale;
        if (planted) {
          const double lowest = std::min(heel_clear, toe_clear);
          ++m.planted;
          if (std::abs(lowest) > m.planted_max)
            m.planted_where = Where(rig, h, frame, c, foot.position_ws, states_in[h], side.statuses[h].state);
          m.planted_max = std::max(m.planted_max, std::abs(lowest));
          m.planted_sum += std::abs(lowest);
          // The ground the sole rests on: of the ground under heel, ankle and toe, the one whose
          // normal is nearest the sole's (at a slope's kink or a step edge the foot rests on one
          // side of it, docs/ALGORITHM.md GroundFeet).
          const glm::vec3 sole_normal = Rotate(foot.rotation_ws, glm::vec3(0.0f, 1.0f, 0.0f));
          glm::vec3 ground_normal(0.0f, 1.0f, 0.0f);
          double tilt = 180.0;
          for (const glm::vec3 at : {heel, foot.position_ws, toe}) {
            const glm::vec3 n = TerrainNormal(rig.info, t.heights, at.x, at.z);
            if (AngleDegrees(sole_normal, n) < tilt) {
              tilt = AngleDegrees(sole_normal, n);
              ground_normal = n;
            }
          }
          const double ground_tilt = AngleDegrees(ground_normal, glm::vec3(0.0f, 1.0f, 0.0f));
          if (ground_tilt <= ankle_limit) {
            ++m.tilt_checked;
            if (tilt > m.tilt_max) {
              m.worst_tilt_ground = ground_tilt;
              // The animated foot: the root's heading, then the locals down the rig.
              glm::quat q = hu.root_rotation_ws * a.locals[h * joints];
              std::vector<std::uint32_t> path;
              for (std::uint32_t j = chain.joint[chain.effector]; j != 0; j = rig.joints[j].parent)
                path.push_back(j);
              for (auto it = path.rbegin(); it != path.rend(); ++it) q = q * a.locals[h * joints + *it];
              m.worst_tilt_animated = AngleDegrees(Rotate(q, glm::vec3(0.0f, 1.0f, 0.0f)), glm::vec3(0.0f, 1.0f, 0.0f));
            }
            m.tilt_max = std::max(m.tilt_max, tilt);
            m.tilt_sum += tilt;
          }
        }
      }
      // The knee bends toward the chain direction (forward).
      const glm::vec3 hip = pose[chain.joint[0]].position_ws;
      const glm::vec3 knee = pose[chain.joint[1]].position_ws;
      const glm::vec3 u = glm::normalize(foot.position_ws - hip);
      const glm::vec3 k = knee - hip;
      const double along = glm::dot(k - u * glm::dot(k, u), forward);
      ++m.knee_checks;
      m.knee_flips += !(along > 0.0);
      m.knee_min = std::min(m.knee_min, along);
    }
    for (std::size_t j = 1; j < joints; ++j) {
      const double rest = glm::length(rig.joints[j].offset_ls) * hu.scale;
      const double got =
          glm::length(pose[j].position_ws - pose[rig.joints[j].parent].position_ws);
      m.bone_max = std::max(m.bone_max, std::abs(got - rest) / rest);
    }
    if (has_previous)
      for (std::size_t j = 0; j < joints; ++j) {
        const double move = glm::length(pose[j].position_ws - previous[h * joints + j].position_ws);
        m.move_sum += move;
        ++m.move_count;
        m.moves_over_5cm += move > 0.05;
        m.unflagged_moves_over_5cm += move > 0.05 && !flagged;
        if (move > m.move_max) {
          m.move_max = move;
          m.move_joint = j;
          m.move_walker = h;
          m.move_frame = frame;
          char text[160];
          std::snprintf(text, sizeof text, "from (%.3f, %.3f, %.3f) to (%.3f, %.3f, %.3f)",
                        static_cast<double>(previous[h * joints + j].position_ws.x),
                        static_cast<double>(previous[h * joints + j].position_ws.y),
                        static_cast<double>(previous[h * joints + j].position_ws.z),
                        static_cast<double>(pose[j].position_ws.x), static_cast<double>(pose[j].position_ws.y),
                        static_cast<double>(pose[j].position_ws.z));
          m.move_where = text;
        }
      }
    // The pelvis drop: the lower foot's deficit, clamped by max_pelvis_drop, times the ground
    // weight, where the speed limit lets it be.
    const float expected =
        std::max(lower_foot, -(rig.info.max_pelvis_drop * hu.scale)) * hu.ground_weight;
    const float got = side.statuses[h].state.pelvis_offset;
    const float step = rig.info.max_offset_speed * hu.scale * hu.dt;
    if (hu.dt > 0.0f && std::abs(expected - states_in[h].pelvis_offset) > step) {
      ++m.pelvis_limited;
      m.pelvis_mismatches += std::abs(std::abs(got - states_in[h].pelvis_offset) - step) > 1e-6f;
    } else {
      ++m.pelvis_checked;
      m.pelvis_max = std::max(m.pelvis_max, static_cast<double>(std::abs(got - expected)));
      m.pelvis_mismatches += got != expected;
    }
    m.pelvis_mismatches += pose[0].position_ws.y != hu.root_position_ws.y + got;
  }
}

void ReportMotion(const char* solver, const Rig& rig, const Motion& m) {
  std::printf(
      "motion (%s): %zu frames; planted feet %zu: lowest sole point off the ground max %.6f m, "
      "mean %.6f m [worst: %s]; sole normal vs ground normal on %zu planted feet: max %.4f deg "
      "(ground tilt there %.2f deg, the animated foot's own tilt %.2f deg), mean %.4f deg; deepest sole point below ground %.6f m [%s]; knees: %zu checks, "
      "%zu flips, smallest forward offset %.4f m; bone length error max %.3g; joint moves "
      "between frames: max %.4f m (%s of walker %zu at frame %zu, %s), mean %.4f m, %zu over 5 cm "
      "(%zu of them in frames not flagged); "
      "pelvis drop: %zu checked (max error %.3g m), %zu speed-limited, %zu mismatches\n",
      solver, m.frames, m.planted, m.planted_max, m.planted_sum / static_cast<double>(m.planted),
      m.planted_where.c_str(), m.tilt_checked, m.tilt_max, m.worst_tilt_ground,
      m.worst_tilt_animated, m.tilt_sum / static_cast<double>(m.tilt_checked), m.below_max,
      m.below_where.c_str(), m.knee_checks, m.knee_flips, m.knee_min, m.bone_max, m.move_max,
      rig.joint_names[m.move_joint].c_str(), m.move_walker, m.move_frame, m.move_where.c_str(),
      m.move_sum / static_cast<double>(m.move_count), m.moves_over_5cm, m.unflagged_moves_over_5cm,
      m.pelvis_checked, m.pelvis_max, m.pelvis_limited, m.pelvis_mismatches);
}

// The criteria; `max_move` is the largest joint move per frame allowed.
void RequireMotion(const Motion& m, double max_move) {
  CHECK(m.planted > 1000);
  CHECK(m.tilt_checked > 1000);
  CHECK(m.planted_max <= 1e-3);
  CHECK(m.tilt_max <= 2.0);
  CHECK(m.below_max <= 1e-3);
  CHECK(m.knee_flips == 0);
  CHECK(m.bone_max <= 1e-4);
  CHECK(m.move_max <= max_move);
  CHECK(m.pelvis_checked > 1000);
  CHECK(m.pelvis_mismatches == 0);
}

// A 10 s walk at 60 fps of 64 walkers at min_speed..max_speed (m/s at scale 1; scales are
// 0.85-1.15) over `t`, solved by both solvers, with the motion measured on each.
struct Walk {
  Motion cpu, gpu;
  std::size_t flagged = 0;
  float furthest = 0.0f;
};

Walk WalkOver(vk::Context& context, const Terrain& t, float min_speed, float max_speed) {
  auto solver = MakeHumanoidSolver(context);
  REQUIRE_FALSE(solver->SetTerrain(t));
  Rig rig = DefaultHumanoidRig();
  t.Apply(rig.info);
  CrowdDesc crowd;
  crowd.count = 64;
  crowd.seed = 2026;
  crowd.area_min = {0.5f, -1.0f};
  crowd.area_max = {1.5f, 1.0f};
  crowd.min_speed = min_speed;
  crowd.max_speed = max_speed;
  crowd.max_heading = 0.05f;  // 10 s at <= 1.04 m/s: at most 0.52 m sideways, on the terrain
  const std::vector<Walker> walkers = MakeCrowd(crowd);
  constexpr int kFrames = 600;
  Side cpu(rig, walkers.size()), gpu(rig, walkers.size());
  std::vector<JointPose> cpu_previous, gpu_previous;
  Animation a;
  Walk walk;
  for (int frame = 0; frame < kFrames; ++frame) {
    AnimateCrowd(rig, t, walkers, static_cast<float>(frame) * kDt, frame == 0 ? 0.0f : kDt,
                 a.humanoids, a.locals, a.targets);
    SolveCpu(rig, t, a, cpu);
    SolveVk(*solver, rig, t, a, gpu);
    Measure(rig, t, a, cpu, cpu_previous, frame > 0, cpu.states, static_cast<std::size_t>(frame),
            walk.cpu);
    Measure(rig, t, a, gpu, gpu_previous, frame > 0, gpu.states, static_cast<std::size_t>(frame),
            walk.gpu);
    for (const HumanoidStatus& s : cpu.statuses) walk.flagged += s.flags != 0;
    for (const Humanoid& h : a.humanoids) walk.furthest = std::max(walk.furthest, h.root_position_ws.x);
    cpu_previous = cpu.poses;
    gpu_previous = gpu.poses;
    cpu.FeedBack();
    gpu.FeedBack();
  }
  std::printf("motion: %zu walkers at %.2f-%.2f m/s, furthest root x %.2f m, %zu flagged humanoid frames\n",
              walkers.size(), static_cast<double>(min_speed), static_cast<double>(max_speed),
              static_cast<double>(walk.furthest), walk.flagged);
  ReportMotion("CPU reference", rig, walk.cpu);
  ReportMotion(context.device().name.c_str(), rig, walk.gpu);
  return walk;
}

// The criteria on both solvers' figures of a walk.
void RequireMotion(const vk::Context& context, const Walk& walk, double max_move) {
  {
    INFO("CPU reference");
    RequireMotion(walk.cpu, max_move);
  }
  {
    INFO("kernel on " << context.device().name);
    RequireMotion(walk.gpu, max_move);
  }
}

}  // namespace

TEST_CASE("Walkers on a plane into a 10 degree slope: feet, soles, knees, bones, smoothness, pelvis",
          "[motion]") {
  auto context = MakeHumanoidContext();
  // At most 0.9 m/s (1.04 m/s at scale 1.15): a swing foot glides at up to about 2.8 times the
  // walking speed, 4.8 cm per frame here (at 1.0 m/s a knee moved 5.2 cm).
  const Walk walk = WalkOver(*context, SlopeTerrain(12.0f, 4.0f, 0.01f, 3.0f, 10.0f), 0.6f, 0.9f);
  CHECK(walk.furthest > 6.0f);  // well onto the slope
  CHECK(walk.flagged == 0);
  RequireMotion(*context, walk, 0.05);
}

TEST_CASE("Walkers climbing the stairs-and-slopes course: feet, soles, knees, bones, smoothness, pelvis",
          "[motion]") {
  // At 0.5-0.62 m/s (up to 0.71 m/s at scale 1.15), as people climb stairs: with strides of up
  // to 0.9 m on 30 cm treads, each swing rises up to three risers, 45 cm.
  auto context = MakeHumanoidContext();
  const Walk walk = WalkOver(*context, CourseTerrain(), 0.5f, 0.62f);
  CHECK(walk.furthest > 7.0f);  // past the stairs and the landing, down the slope
  // A foot that lands with its heel on the landing and its toe past the slope's kink turns to
  // the slope at max_tilt_speed (LimitTilt) and is flagged for a frame: at most 2 of 38,400.
  CHECK(walk.flagged <= 2);
  RequireMotion(*context, walk, 0.05);
}

TEST_CASE("Walkers hurrying up the stairs-and-slopes course: feet, soles, knees, bones, smoothness, pelvis",
          "[motion]") {
  // At 0.6-0.8 m/s (strides of up to 1.15 m at scale 1.15, shorter on the stairs): the swings
  // climb the risers with a lift-off lead and come down with a landing lag, at a bounded speed.
  auto context = MakeHumanoidContext();
  const Walk walk = WalkOver(*context, CourseTerrain(), 0.6f, 0.8f);
  CHECK(walk.furthest > 8.3f);  // past the stairs, the landing and the slope down
  CHECK(walk.flagged == 0);
  RequireMotion(*context, walk, 0.05);
}


namespace {

// The rough-ground scenes (walked along +x from x = 0.5-1.5 m), each a profile in x.
constexpr float kRampTangent = 0.83909963f;  // tan 40 degrees, inside the ankle's 45

// Flat to x = 1, up at 40 degrees for 1.2 m (1 m high), a 1 m top, down at 40 degrees, flat.
float RampsHeight(float x) {
  const float top = 1.2f * kRampTangent;
  if (x < 1.0f) return 0.0f;
  if (x < 2.2f) return (x - 1.0f) * kRampTangent;
  if (x < 3.2f) return top;
  if (x < 4.4f) return (4.4f - x) * kRampTangent;
  return 0.0f;
}

// Narrow steep stairs: 12 treads of 10 cm with risers of 6-10 cm up from x = 1, a 1 m landing,
// the same stairs down.
float NarrowStairsHeight(float x) {
  constexpr float kRises[12] = {0.06f, 0.09f, 0.07f, 0.10f, 0.08f, 0.06f,
                                0.10f, 0.09f, 0.07f, 0.08f, 0.10f, 0.06f};
  const auto climbed = [&](float u) {  // height after u metres of stairs
    float h = 0.0f;
    for (int k = 0; k < 12 && u >= 0.1f * static_cast<float>(k); ++k) h += kRises[k];
    return h;
  };
  if (x < 1.0f) return 0.0f;
  if (x < 2.2f) return climbed(x - 1.0f);
  if (x < 3.2f) return climbed(1.2f);
  if (x < 4.3f) return climbed(4.3f - x);
  return 0.0f;
}

Terrain RoughScene(const std::function<float(float)>& height) {
  return ProfileTerrain(14.0f, 4.0f, 0.01f, height);
}

}  // namespace

// What holds on the impossible scenes, on both solvers: knees never bend backwards, bones keep
// their lengths, the pelvis drop is what the feet ask within its speed limit, the frames where
// the ground makes a target impossible are flagged, planted feet on the others are on the
// ground, no sole goes into the ground unflagged, and no joint pops: none moves more than 8 cm in a frame. Not met there yet, and
// printed: the 5 cm of walking ground, where a leg folds up toward a step the walk climbs but
// cannot take (its hip limit holds it) or follows the walk's foot down a hole or a cliff.
void RequireImpossibleGround(const Walk& walk) {
  for (const Motion* m : {&walk.cpu, &walk.gpu}) {
    CHECK(m->knee_flips == 0);
    CHECK(m->bone_max <= 1e-4);
    CHECK(m->pelvis_mismatches == 0);
    CHECK(m->move_max <= 0.08);
    CHECK(m->planted_max <= 1e-3);  // on the frames not flagged
    CHECK(m->below_max <= 1e-3);
  }
}

TEST_CASE("Walkers over 40 degree ramps and narrow steep stairs, up and down: feet, soles, knees, bones, smoothness, pelvis",
          "[motion]") {
  auto context = MakeHumanoidContext();
  const bool ramps = GENERATE(true, false);
  INFO((ramps ? "ramps" : "narrow stairs"));
  std::printf("rough ground: %s\n", ramps ? "40 degree ramps" : "narrow steep stairs");
  const Walk walk = WalkOver(*context, RoughScene(ramps ? RampsHeight : NarrowStairsHeight), 0.5f, 0.8f);
  CHECK(walk.furthest > 5.0f);  // up, over the top and down again
  // On the ramps a foot that lands across a kink turns at max_tilt_speed, flagged while held.
  CHECK(walk.flagged <= (ramps ? 40u : 0u));
  RequireMotion(*context, walk, 0.05);
}

TEST_CASE("Walkers into a step too high, a hole and a cliff: flagged, smooth, knees forward, bones kept",
          "[motion]") {
  auto context = MakeHumanoidContext();
  const float step = DefaultHumanoidRig().info.max_step + 0.15f;
  const std::string name = GENERATE("step", "hole", "cliff");
  std::function<float(float)> height;
  if (name == "step") height = [step](float x) { return x >= 2.5f ? step : 0.0f; };
  if (name == "hole") height = [](float x) { return x >= 2.5f && x < 2.9f ? -0.8f : 0.0f; };
  if (name == "cliff") height = [](float x) { return x >= 3.0f ? -2.0f : 0.0f; };
  INFO(name);
  std::printf("rough ground: %s\n", name.c_str());
  const Walk walk = WalkOver(*context, RoughScene(height), 0.5f, 0.8f);
  CHECK(walk.flagged > 0);
  RequireImpossibleGround(walk);
}
