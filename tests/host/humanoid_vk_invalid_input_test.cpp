// The humanoid kernel against the CPU reference on input refused or flagged: another rig or
// terrain, a rig at and over the loop budget or edited wrong, invalid humanoids.
#include "humanoid_vk_support.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

TEST_CASE("A humanoid solver refuses a batch of another rig, and takes any terrain",
          "[humanoid-equivalence]") {
  auto context = MakeHumanoidContext();
  // The default rig's shared solver (no kernel of its own to build), set to a terrain the
  // batches are not on, then given a batch of another rig.
  const Terrain created_on = PlaneTerrain(2.0f, 2.0f, 0.1f, 0.0f);
  vk::HumanoidSolver* default_solver = &SharedDefaultSolver(created_on);
  Rig rig = DefaultHumanoidRig();
  const Terrain terrain = PlaneTerrain(4.0f, 4.0f, 0.05f, 0.0f);
  CrowdDesc crowd;
  crowd.count = 2;
  Animation a;
  AnimateCrowd(rig, terrain, MakeCrowd(crowd), 0.0f, 0.0f, a.humanoids, a.locals, a.targets);
  Side side(rig, 2);
  const HumanoidBatch batch{&rig, &terrain, a.humanoids, a.locals, a.targets, side.states};
  CHECK_THAT(default_solver->Solve(batch, side.View()).message,
             Catch::Contains("not the solver's terrain"));
  REQUIRE_FALSE(default_solver->SetTerrain(terrain));
  const Rig other = LoadShippedRig("humanoid_clavicle_arms.json");
  Animation other_a;
  AnimateCrowd(other, terrain, MakeCrowd(crowd), 0.0f, 0.0f, other_a.humanoids, other_a.locals,
               other_a.targets);
  Side other_side(other, 2);
  CHECK_THAT(default_solver
                 ->Solve({&other, &terrain, other_a.humanoids, other_a.locals, other_a.targets,
                          other_side.states},
                         other_side.View())
                 .message,
             Catch::Contains("not the rig this solver was created for"));
  Terrain broken = terrain;
  broken.heights[5] = std::numeric_limits<float>::quiet_NaN();
  CHECK_THAT(default_solver->SetTerrain(broken).message, Catch::Contains("terrain height 5"));
  // Refused, it still has `terrain` (another than the other tests': the grid travels with
  // each dispatch).
  const Error solved = default_solver->Solve(batch, side.View());
  INFO(solved.message);
  CHECK_FALSE(solved);
  // Frame after frame through sessions, the kernel's and the CPU's, the same bits.
  HumanoidSession gpu_session(rig, terrain, 2), cpu_session(rig, terrain, 2);
  Side cpu_side(rig, 2);
  for (int frame = 1; frame <= 5; ++frame) {
    AnimateCrowd(rig, terrain, MakeCrowd(crowd), static_cast<float>(frame) * kDt, kDt, a.humanoids,
                 a.locals, a.targets);
    REQUIRE_FALSE(
        default_solver->Solve(gpu_session, {a.humanoids, a.locals, a.targets}, side.View()));
    REQUIRE_FALSE(
        cpu::SolveHumanoids(cpu_session, {a.humanoids, a.locals, a.targets}, cpu_side.View()));
    HumanoidDifference d;
    d.Add(cpu_side, side);
    RequireAgreement(*context, d);
    if (context->is_lavapipe())
      CHECK(std::memcmp(gpu_session.states().data(), cpu_session.states().data(),
                        2 * sizeof(GroundState)) == 0);
  }
  // A terrain regridded in place after SetTerrain is refused, not read past.
  Terrain regridded = terrain;
  REQUIRE_FALSE(default_solver->SetTerrain(regridded));
  regridded.samples_x *= 2;
  regridded.heights.resize(regridded.heights.size() * 2, 0.0f);
  CHECK_THAT(
      default_solver
          ->Solve({&rig, &regridded, a.humanoids, a.locals, a.targets, side.states}, side.View())
          .message,
      Catch::Contains("not the solver's terrain"));
}

TEST_CASE(
    "A rig at the kernel's loop budget matches bit for bit; one over it, or edited wrong, is "
    "refused",
    "[humanoid-equivalence]") {
  // Every chain at tolerance 0 runs to its cap: the caps raised together until the rig's bound
  // on loop trips (HumanoidLoopTrips) sits just under CROWDIK_LOOP_TRIP_BUDGET.
  Terrain terrain = StairsTerrain(6.0f, 4.0f, 0.02f, 1.0f, 8, 0.15f, 0.3f);
  Rig rig = DefaultHumanoidRig();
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
  Error error = vk::HumanoidSolver::Create(*context, rig, terrain, desc, solver);
  REQUIRE(solver);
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

TEST_CASE(
    "The kernel flags the same invalid humanoids as the CPU reference, the others bit for bit",
    "[humanoid-equivalence]") {
  vk::Context& context = SharedHumanoidContext();
  const Terrain t = CourseTerrain(0.02f);
  vk::HumanoidSolver* solver = &SharedDefaultSolver(t);
  Rig rig = DefaultHumanoidRig();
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
  if (context.is_lavapipe()) {
    CHECK(d.BitIdentical());
  } else {
    CHECK(d.max_position <= kOtherDevicePositionBound);
    CHECK(d.max_rotation <= kOtherDeviceRotationBound);
  }
}

TEST_CASE(
    "In place: a batch whose span points into the mapped inputs other than at their start is "
    "refused, naming the span; the mapped spans mixed with arrays of the caller's are taken",
    "[humanoid-equivalence]") {
  const Terrain t = CourseTerrain(0.02f);
  vk::HumanoidSolver& solver = SharedDefaultSolver(t);
  const Rig& rig = DefaultHumanoidRig();
  CrowdDesc crowd;
  crowd.count = 24;
  crowd.seed = 5151;
  Animation a;
  AnimateCrowd(rig, t, MakeCrowd(crowd), 1.3f, kDt, a.humanoids, a.locals, a.targets);
  vk::MappedHumanoids mapped;
  REQUIRE_FALSE(solver.MapHumanoids(crowd.count, mapped));
  std::ranges::copy(a.humanoids, mapped.humanoids.begin());
  std::ranges::copy(a.locals, mapped.locals.begin());
  std::ranges::copy(a.targets, mapped.targets.begin());
  std::ranges::fill(mapped.states, GroundState{});
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  // Humanoids 1 .. 23 of the mapped buffers: each would be copied onto itself, shifted.
  const HumanoidBatch shifted{&rig,
                              &t,
                              mapped.humanoids.subspan(1),
                              mapped.locals.subspan(joints),
                              mapped.targets.subspan(chains),
                              mapped.states.subspan(1)};
  vk::HumanoidRecords records;
  const Error error = solver.Solve(shifted, records);
  CHECK(error.code == ErrorCode::kInvalidInput);
  CHECK_THAT(error.message, Catch::StartsWith("batch.humanoids points into the solver's mapped "
                                              "inputs other than at their start"));
  CHECK(records.size() == 0);
  // The 24 humanoids' spans after a MapHumanoids of 23 (the same buffers): one too many.
  vk::MappedHumanoids fewer;
  REQUIRE_FALSE(solver.MapHumanoids(crowd.count - 1, fewer));
  REQUIRE(fewer.humanoids.data() == mapped.humanoids.data());
  const HumanoidBatch more{&rig,           &t,           mapped.humanoids, mapped.locals,
                           mapped.targets, mapped.states};
  const Error more_error = solver.Solve(more, records);
  CHECK(more_error.code == ErrorCode::kInvalidInput);
  CHECK_THAT(more_error.message,
             Catch::StartsWith("batch.humanoids starts at the solver's mapped inputs but holds "
                               "more than the 23 humanoids MapHumanoids gave"));
  REQUIRE_FALSE(solver.MapHumanoids(crowd.count, mapped));
  // The mapped locals with the caller's humanoids and targets: the CPU reference's results.
  Side cpu(rig, crowd.count), gpu(rig, crowd.count);
  SolveCpu(rig, t, a, cpu);
  const HumanoidBatch mixed{&rig, &t, a.humanoids, mapped.locals, a.targets, mapped.states};
  const Error mixed_error = solver.Solve(mixed, gpu.View());
  INFO(mixed_error.message);
  REQUIRE_FALSE(mixed_error);
  HumanoidDifference d;
  d.Add(cpu, gpu);
  RequireAgreement(SharedHumanoidContext(), d);
}
