// The humanoid kernel (vk::HumanoidSolver) against the CPU reference (cpu::SolveHumanoids), frame
// after frame of walking crowds: plane, stairs and slope, rigs of other shapes, stale orders.
#include "humanoid_vk_support.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace {

struct Scene {
  const char* name;
  Terrain terrain;
  CrowdDesc crowd;
};

}  // namespace

TEST_CASE(
    "The humanoid kernel matches the CPU reference frame after frame on plane, stairs and slope",
    "[humanoid-equivalence]") {
  vk::Context& context = SharedHumanoidContext();
  const auto humanoids = static_cast<std::uint32_t>(Scaled(10000));
  constexpr int kFrames = 10;
  std::vector<Scene> scenes;
  {
    CrowdDesc crowd;
    crowd.count = humanoids;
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
    vk::HumanoidSolver& solver = SharedDefaultSolver(scene.terrain);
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
      SolveVk(solver, rig, scene.terrain, a, gpu);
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
        scene.name, context.device().name.c_str(), context.driver().c_str(), d.humanoids, d.joints,
        d.chains, kFrames, d.poses_differing, d.chains_differing, d.chain_flag_mismatches,
        d.iteration_mismatches, d.statuses_differing, d.humanoid_flag_mismatches,
        static_cast<double>(d.max_position), static_cast<double>(d.max_rotation),
        static_cast<double>(d.max_distance), static_cast<double>(d.max_state), off_terrain,
        step_too_high, feet_moved, unreachable, limited);
    // The scene must exercise the grounding it claims to: feet moved off the animation's floor.
    if (std::string(scene.name) != "plane") CHECK(feet_moved > d.humanoids / 4);
    CHECK(off_terrain == 0);
    RequireAgreement(context, d);
  }
  std::printf("humanoid equivalence: CPU (all threads) %.1f ms, kernel %.1f ms for %zu frames\n",
              cpu_ms, vk_ms, scenes.size() * kFrames);
}

TEST_CASE(
    "The humanoid kernel, built for each rig, matches the CPU reference on rigs of other shapes "
    "with arms reaching",
    "[humanoid-equivalence][rig-shapes]") {
  auto context = MakeHumanoidContext();
  const Terrain terrain = StairsTerrain(6.0f, 4.0f, 0.02f, 1.0f, 8, 0.15f, 0.3f);
  for (const char* file :
       {"humanoid.json", "humanoid_clavicle_arms.json", "humanoid_no_arm_ik.json"}) {
    Rig rig = LoadShippedRig(file);
    // The clavicle rig runs on the kernel of 32-bit words, the others on 64-bit ones where the
    // device has them: both variants must give the CPU's bits.
    vk::HumanoidSolverDesc desc;
    desc.int64_words = std::string(file) != "humanoid_clavicle_arms.json";
    // The shipped default rig on the shared solver of the default rig, the others on their own.
    std::unique_ptr<vk::HumanoidSolver> own;
    vk::HumanoidSolver* solver = nullptr;
    if (std::string(file) == "humanoid.json") {
      solver = &SharedDefaultSolver(terrain);
    } else {
      const Error error = vk::HumanoidSolver::Create(*context, rig, terrain, desc, own);
      INFO(file << ": " << error.message);
      REQUIRE(own);
      solver = own.get();
    }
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
          pulled = pulled || (rig.chains[c].role == CROWDIK_ROLE_ARM &&
                              a.targets[h * rig.chains.size() + c].weight > 0.0f);
        idle += !pulled;
      }
      arms_idle += idle;
      if (std::string(file) != "humanoid_no_arm_ik.json") {
        CHECK(idle > 0);
        CHECK(idle < walkers.size());
        CHECK(solver->last_timings().dispatches == 2);
      }
      for (std::size_t k = 0; k < cpu.chains.size(); ++k) {
        arms_solved += rig.chains[k % rig.chains.size()].role == CROWDIK_ROLE_ARM &&
                       cpu.chains[k].iterations > 0;
        limited += (cpu.chains[k].flags & CROWDIK_STATUS_LIMITED) != 0;
      }
      cpu.FeedBack();
      gpu.FeedBack();
    }
    std::printf(
        "rig %s (%zu joints, %zu chains), %s words: kernel built in %.0f ms; %zu humanoid solves, "
        "%zu arm solves iterated, %zu with both arms at weight 0, %zu chains limited; differing "
        "poses %zu, chain statuses %zu, humanoid statuses %zu; largest position difference %.9g "
        "m\n",
        file, rig.joints.size(), rig.chains.size(), desc.int64_words ? "64-bit" : "32-bit",
        solver->creation_ms(), d.humanoids, arms_solved, arms_idle, limited, d.poses_differing,
        d.chains_differing, d.statuses_differing, static_cast<double>(d.max_position));
    if (std::string(file) != "humanoid_no_arm_ik.json") CHECK(arms_solved > d.humanoids / 8);
    RequireAgreement(*context, d);
  }
}

TEST_CASE(
    "Rigs of 63 and 23 joints (odd pose word counts, records padded) match bit for bit on "
    "workgroups of 64 and 1",
    "[humanoid-equivalence][rig-shapes]") {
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
      rig.joints.push_back(
          {parent, glm::vec3(0.01f, 0.002f * static_cast<float>(k % 3), 0.0f), CROWDIK_NO_CHAIN});
      rig.joint_names.push_back("tail_" + std::to_string(k));
    }
    rig.info.joint_count = joint_count;
    REQUIRE_FALSE(ValidateRig(rig));
    vk::HumanoidSolverDesc desc;
    desc.local_size = local_size;
    // The 63-joint rig on the full pipeline only (the walk's arms, at weight 0, run through it):
    // it takes about a minute per pipeline to build. The 23-joint one on workgroups of 1 runs
    // the pipeline for idle arms.
    desc.idle_arms_pipeline = joint_count != 63u;
    std::unique_ptr<vk::HumanoidSolver> solver;
    const Error error = vk::HumanoidSolver::Create(*context, rig, terrain, desc, solver);
    INFO(error.message);
    REQUIRE(solver);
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
    std::printf(
        "%u-joint rig, workgroups of %u: kernel built in %.0f ms; %zu humanoid solves, "
        "differing poses %zu, chain statuses %zu, humanoid statuses %zu\n",
        joint_count, local_size, solver->creation_ms(), d.humanoids, d.poses_differing,
        d.chains_differing, d.statuses_differing);
    RequireAgreement(*context, d);
  }
}

TEST_CASE(
    "The order a solver takes from the last frame changes no bit, even when the crowd changes "
    "between frames",
    "[humanoid-equivalence]") {
  // HumanoidSolver solves each frame in the order of the last one's iterations (chain by chain,
  // within windows of 4,096). Here frame 2 is another crowd of the same size, in reverse, so that
  // the order is stale; frame 3 is the first crowd again, with chunks of 700 humanoids (windows cut
  // short).
  auto context = MakeHumanoidContext();
  Rig rig = DefaultHumanoidRig();
  vk::HumanoidSolverDesc desc;
  desc.max_buffer_bytes = 700 * rig.joints.size() * sizeof(JointPose) + 16;
  const Terrain terrain = StairsTerrain(6.0f, 4.0f, 0.05f, 1.0f, 5, 0.15f, 0.3f);
  auto solver = MakeHumanoidSolver(*context, terrain, rig, desc);
  std::vector<Walker> first = StairsWalkers(3000, 31), other = StairsWalkers(3000, 32);
  std::reverse(other.begin(), other.end());
  Side cpu_side(rig, first.size()), gpu_side(rig, first.size());
  HumanoidDifference d;
  for (int frame = 0; frame < 3; ++frame) {
    Animation a;
    AnimateCrowd(rig, terrain, frame == 1 ? other : first, 0.5f + static_cast<float>(frame) / 60.0f,
                 1.0f / 60.0f, a.humanoids, a.locals, a.targets);
    SolveCpu(rig, terrain, a, cpu_side);
    SolveVk(*solver, rig, terrain, a, gpu_side);
    CHECK(solver->last_timings().chunks > 1);
    d.Add(cpu_side, gpu_side);
  }
  std::printf("stale order: %zu humanoids, %zu poses differing, %zu chains, %zu statuses\n",
              d.humanoids, d.poses_differing, d.chains_differing, d.statuses_differing);
  RequireAgreement(*context, d);
  // In place, a batch is one chunk at most: this one is five.
  const std::size_t chunk = solver->max_mapped_humanoids();
  CHECK(chunk > 0);
  CHECK(chunk < first.size());
  vk::MappedHumanoids mapped;
  const Error map_error = solver->MapHumanoids(chunk + 1, mapped);
  CHECK(map_error.code == ErrorCode::kInvalidInput);
  CHECK_THAT(map_error.message, Catch::Contains("at most " + std::to_string(chunk)));
  CHECK(mapped.humanoids.empty());
  Animation a;
  AnimateCrowd(rig, terrain, first, 0.6f, kDt, a.humanoids, a.locals, a.targets);
  const HumanoidBatch whole{&rig, &terrain, a.humanoids, a.locals, a.targets, cpu_side.states};
  vk::HumanoidRecords records;
  const Error solve_error = solver->Solve(whole, records);
  CHECK(solve_error.code == ErrorCode::kInvalidInput);
  CHECK_THAT(solve_error.message, Catch::Contains("at most " + std::to_string(chunk)) &&
                                      Catch::Contains("has " + std::to_string(first.size())));
  CHECK(records.size() == 0);
}

TEST_CASE(
    "In place: frames animated into a solver's mapped inputs and read from its records match the "
    "CPU reference bit for bit",
    "[humanoid-equivalence]") {
  // vk::HumanoidSolver::MapHumanoids and Solve(batch, records): nothing copied in or out. Each
  // frame alternates how: mapped inputs into records, mapped inputs into arrays, arrays into
  // records (copied in, read in place).
  vk::Context& context = SharedHumanoidContext();
  const Rig& rig = DefaultHumanoidRig();
  const Terrain terrain = StairsTerrain(6.0f, 4.0f, 0.05f, 1.0f, 5, 0.15f, 0.3f);
  vk::HumanoidSolver& solver = SharedDefaultSolver(terrain);
  const std::vector<Walker> walkers = StairsWalkers(1500, 41);
  const std::size_t n = walkers.size(), joints = rig.joints.size(), chains = rig.chains.size();
  vk::MappedHumanoids mapped;
  const Error mapped_error = solver.MapHumanoids(n, mapped);
  INFO(mapped_error.message);
  REQUIRE_FALSE(mapped_error);
  REQUIRE(mapped.humanoids.size() == n);
  REQUIRE(mapped.locals.size() == n * joints);
  REQUIRE(mapped.targets.size() == n * chains);
  REQUIRE(mapped.states.size() == n);
  Side cpu_side(rig, n), gpu_side(rig, n);
  HumanoidDifference d;
  Animation a;
  for (int frame = 0; frame < 6; ++frame) {
    AnimateCrowd(rig, terrain, walkers, 0.5f + static_cast<float>(frame) * kDt,
                 frame == 0 ? 0.0f : kDt, a.humanoids, a.locals, a.targets);
    SolveCpu(rig, terrain, a, cpu_side);
    std::ranges::copy(a.humanoids, mapped.humanoids.begin());
    std::ranges::copy(a.locals, mapped.locals.begin());
    std::ranges::copy(a.targets, mapped.targets.begin());
    std::ranges::copy(gpu_side.states, mapped.states.begin());
    const HumanoidBatch in_place{&rig,          &terrain,       mapped.humanoids,
                                 mapped.locals, mapped.targets, mapped.states};
    const HumanoidBatch copied{&rig, &terrain, a.humanoids, a.locals, a.targets, gpu_side.states};
    vk::HumanoidRecords records;
    Error error;
    if (frame % 3 == 1) {
      error = solver.Solve(in_place, gpu_side.View());
    } else {
      error = solver.Solve(frame % 3 == 0 ? in_place : copied, records);
      REQUIRE(records.size() == n);
      for (std::size_t h = 0; h < n; ++h) {
        REQUIRE(records.poses(h).size() == joints);
        REQUIRE(records.chain_statuses(h).size() == chains);
        std::ranges::copy(records.poses(h), gpu_side.poses.begin() + h * joints);
        std::ranges::copy(records.chain_statuses(h), gpu_side.chains.begin() + h * chains);
        gpu_side.statuses[h] = records.status(h);
      }
    }
    INFO(error.message);
    REQUIRE_FALSE(error);
    d.Add(cpu_side, gpu_side);
    cpu_side.FeedBack();
    gpu_side.FeedBack();
  }
  std::printf("in place: %zu humanoids, %zu poses differing, %zu chains, %zu statuses\n",
              d.humanoids, d.poses_differing, d.chains_differing, d.statuses_differing);
  RequireAgreement(context, d);
}

TEST_CASE(
    "The iteration balance counts each humanoid's iterations and each workgroup's slowest lane, "
    "and the order by the last frame brings the two together",
    "[humanoid-equivalence]") {
  // vk::HumanoidSolver::last_iteration_balance, from the counts the kernel writes beside its
  // records (layout.h, CROWDIK_HUMANOID_COST_WORDS). The first frame is solved in crowd order
  // (no last frame of this size), the second in the order of the first.
  const Rig& rig = DefaultHumanoidRig();
  const Terrain terrain = CourseTerrain(0.02f);
  vk::HumanoidSolver& solver = SharedDefaultSolver(terrain);
  CrowdDesc crowd;
  crowd.count = 4003;  // a size no other test solves on the shared solver
  crowd.seed = 77;
  const std::vector<Walker> walkers = MakeCrowd(crowd);
  const std::size_t n = walkers.size(), chains = rig.chains.size();
  constexpr std::size_t kWorkgroup = 8;  // HumanoidSolverDesc::local_size's default
  Side gpu(rig, n);
  Animation a;
  // Per humanoid, its iterations (each chain's up to 255), and per workgroup of 8 in batch order,
  // the most each chain ran.
  const auto crowd_order = [&](double& humanoid, double& workgroup) {
    humanoid = workgroup = 0.0;
    std::size_t groups = 0;
    for (std::size_t g = 0; g < n; g += kWorkgroup, ++groups)
      for (std::size_t c = 0; c < chains; ++c) {
        std::uint32_t most = 0;
        for (std::size_t h = g; h < std::min(n, g + kWorkgroup); ++h) {
          const std::uint32_t count = std::min(gpu.chains[h * chains + c].iterations, 255u);
          most = std::max(most, count);
          humanoid += count;
        }
        workgroup += most;
      }
    humanoid /= static_cast<double>(n);
    workgroup /= static_cast<double>(groups);
  };
  double unordered = 0.0;
  for (int frame = 0; frame < 2; ++frame) {
    AnimateCrowd(rig, terrain, walkers, 1.0f + static_cast<float>(frame) * kDt, kDt, a.humanoids,
                 a.locals, a.targets);
    // The walk's arms weigh 0: every humanoid on the idle-arms pipeline, one part of the order.
    for (std::size_t k = 0; k < a.targets.size(); ++k)
      if (rig.chains[k % chains].role == CROWDIK_ROLE_ARM) REQUIRE(a.targets[k].weight == 0.0f);
    SolveVk(solver, rig, terrain, a, gpu);
    gpu.FeedBack();
    const vk::IterationBalance& balance = solver.last_iteration_balance();
    double humanoid = 0.0, workgroup = 0.0;
    crowd_order(humanoid, workgroup);
    std::printf(
        "iteration balance, frame %d: %.3f per humanoid, %.3f per workgroup (%.3f in crowd "
        "order)\n",
        frame, balance.humanoid, balance.workgroup, workgroup);
    CHECK(balance.humanoid == Approx(humanoid).epsilon(1e-12));
    CHECK(balance.humanoid > 10.0);  // the legs iterate
    if (frame == 0) {
      CHECK(balance.workgroup == Approx(workgroup).epsilon(1e-12));
      unordered = workgroup;
    } else {
      CHECK(balance.workgroup >= balance.humanoid);
      CHECK(balance.workgroup < 0.8 * workgroup);
    }
  }
  CHECK(unordered > 0.0);
}

TEST_CASE("Rigs with no joint limit and with the 64 a rig may have match bit for bit",
          "[humanoid-equivalence][rig-shapes]") {
  // The kernel builds the rig's limit records up to its own count (CROWDIK_SPEC_RIG_LIMIT_COUNT,
  // rig_load.glsl): none at all, and all 64, with the ones the chains use at the last indices.
  const Terrain terrain = StairsTerrain(6.0f, 4.0f, 0.02f, 1.0f, 8, 0.15f, 0.3f);
  const std::vector<Walker> walkers = StairsWalkers(500, 707);
  auto context = MakeHumanoidContext();
  Rig none = DefaultHumanoidRig();
  none.limits.clear();
  for (RigChain& chain : none.chains)
    for (std::uint32_t& limit : chain.limit) limit = CROWDIK_NO_LIMIT;
  Rig all = DefaultHumanoidRig();
  const std::uint32_t used = static_cast<std::uint32_t>(all.limits.size());
  const std::uint32_t shift = CROWDIK_MAX_RIG_LIMITS - used;
  std::vector<JointLimit> limits(shift, all.limits[0]);
  limits.insert(limits.end(), all.limits.begin(), all.limits.end());
  all.limits = limits;
  for (RigChain& chain : all.chains)
    for (std::uint32_t& limit : chain.limit)
      if (limit != CROWDIK_NO_LIMIT) limit += shift;
  // One pipeline each: the humanoids whose arms are idle run through the full one (the same
  // bits); the idle-arms pipeline reads the same limit records.
  vk::HumanoidSolverDesc desc;
  desc.idle_arms_pipeline = false;
  for (const Rig* rig : {&none, &all}) {
    auto solver = MakeHumanoidSolver(*context, terrain, *rig, desc);
    Side cpu(*rig, walkers.size()), gpu(*rig, walkers.size());
    HumanoidDifference d;
    Animation a;
    std::size_t limited = 0;
    for (int frame = 0; frame < 6; ++frame) {
      AnimateCrowd(*rig, terrain, walkers, static_cast<float>(frame) * kDt, frame == 0 ? 0.0f : kDt,
                   a.humanoids, a.locals, a.targets);
      PullArms(*rig, a);
      SolveCpu(*rig, terrain, a, cpu);
      SolveVk(*solver, *rig, terrain, a, gpu);
      d.Add(cpu, gpu);
      for (const ChainStatus& s : cpu.chains) limited += (s.flags & CROWDIK_STATUS_LIMITED) != 0;
      cpu.FeedBack();
      gpu.FeedBack();
    }
    std::printf(
        "rig with %zu limits: %zu humanoid solves, %zu chains limited, %zu poses differing\n",
        rig->limits.size(), d.humanoids, limited, d.poses_differing);
    if (rig == &none) CHECK(limited == 0);
    if (rig == &all) CHECK(limited > 0);
    RequireAgreement(*context, d);
  }
}
