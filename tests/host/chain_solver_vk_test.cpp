// The kernel against the CPU reference, element by element, plus the host's error paths and a
// run under the Khronos validation layer.
#include <crowdik/compare.h>
#include <crowdik/crowd.h>
#include <crowdik/scenarios.h>
#include <crowdik/vk.h>

#include <catch2/catch.hpp>

#include "../test_support.h"

#include <cstdio>
#include <cstring>
#include <vector>

using namespace crowdik;

using namespace crowdik::test;

namespace {

struct Outputs {
  std::vector<JointPose> poses;
  std::vector<ChainStatus> statuses;

  explicit Outputs(const ChainSet& set) : poses(set.joints.size()), statuses(set.chains.size()) {}
  ChainOutput View() { return {poses, statuses}; }
};

std::unique_ptr<vk::Context> MakeContext(const vk::ContextDesc& desc = {}) {
  std::unique_ptr<vk::Context> context;
  const Error error = vk::Context::Create(desc, context);
  INFO(error.message);
  REQUIRE(context);
  return context;
}

std::unique_ptr<vk::ChainSolver> MakeSolver(vk::Context& context,
                                            const vk::ChainSolverDesc& desc = {}) {
  std::unique_ptr<vk::ChainSolver> solver;
  const Error error = vk::ChainSolver::Create(context, desc, solver);
  INFO(error.message);
  REQUIRE(solver);
  return solver;
}

std::size_t CountFlag(const std::vector<ChainStatus>& statuses, std::uint32_t flag) {
  std::size_t n = 0;
  for (const ChainStatus& s : statuses) n += (s.flags & flag) != 0;
  return n;
}


void RequireEquivalent(const vk::Context& context, const ChainSet& set, const Outputs& cpu,
                       const Outputs& gpu) {
  Outputs cpu_copy = cpu, gpu_copy = gpu;
  const OutputDifference d = CompareOutputs(set.Batch(), cpu_copy.View(), gpu_copy.View());
  std::printf(
      "equivalence on %s (%s): %zu chains, %zu joints; differing chains %zu, iteration "
      "mismatches %zu, flag mismatches %zu; largest differences: position %.9g m, rotation %.9g, "
      "distance %.9g m (worst chain %zu)\n",
      context.device().name.c_str(), context.driver().c_str(), d.chains, set.joints.size(),
      d.chains_differing, d.iteration_mismatches, d.flag_mismatches, d.max_position,
      d.max_rotation, d.max_distance, d.worst_chain);
  if (context.is_lavapipe()) {
    REQUIRE(d.BitIdentical());
  } else {
    REQUIRE(d.max_position <= kOtherDevicePositionBound);
    REQUIRE(d.max_rotation <= kOtherDeviceRotationBound);
  }
}

// Solves `set` on the CPU reference (all cores) and with `solver`, and requires them alike.
void RequireSolvedAlike(const vk::Context& context, vk::ChainSolver& solver, const ChainSet& set) {
  Outputs cpu_out(set), gpu(set);
  REQUIRE_FALSE(cpu::Solve(set.Batch(), cpu_out.View(), 0));
  const Error error = solver.Solve(set.Batch(), gpu.View());
  INFO(error.message);
  REQUIRE_FALSE(error);
  RequireEquivalent(context, set, cpu_out, gpu);
}

}  // namespace

TEST_CASE("The kernel matches the CPU reference on every output of a mixed batch",
          "[equivalence]") {
  auto context = MakeContext();
  auto solver = MakeSolver(*context);
  RandomChainsDesc desc;
  desc.count = 120000;
  desc.seed = 20261212;
  const ChainSet set = RandomChains(desc);
  Outputs cpu(set), gpu(set);
  REQUIRE_FALSE(cpu::Solve(set.Batch(), cpu.View(), 0));
  const Error error = solver->Solve(set.Batch(), gpu.View());
  INFO(error.message);
  REQUIRE_FALSE(error);

  // The batch must really contain what the equivalence claims to cover.
  const std::size_t invalid = CountFlag(cpu.statuses, CROWDIK_STATUS_INVALID);
  const std::size_t unreachable = CountFlag(cpu.statuses, CROWDIK_STATUS_UNREACHABLE);
  const std::size_t limited = CountFlag(cpu.statuses, CROWDIK_STATUS_LIMITED);
  const std::size_t reached = CountFlag(cpu.statuses, CROWDIK_STATUS_REACHED);
  std::printf("batch: %zu reached, %zu unreachable, %zu limited, %zu invalid\n", reached,
              unreachable, limited, invalid);
  CHECK(invalid > 0);
  CHECK(unreachable > 0);
  CHECK(limited > 0);
  CHECK(reached > 0);
  RequireEquivalent(*context, set, cpu, gpu);
}

TEST_CASE("Plain FABRIK chains of every length match, in chunks and odd workgroups",
          "[equivalence]") {
  auto context = MakeContext();
  vk::ChainSolverDesc solver_desc;
  solver_desc.local_size = 7;  // a partial last workgroup in every chunk
  solver_desc.max_buffer_bytes = 64 << 10;  // forces many chunks
  auto solver = MakeSolver(*context, solver_desc);
  RandomChainsDesc desc;
  desc.count = 20000;
  desc.seed = 7;
  desc.features = false;
  desc.degenerate = false;
  const ChainSet set = RandomChains(desc);
  Outputs cpu(set), gpu(set);
  REQUIRE_FALSE(cpu::Solve(set.Batch(), cpu.View(), 0));
  const Error error = solver->Solve(set.Batch(), gpu.View());
  INFO(error.message);
  REQUIRE_FALSE(error);
  CHECK(solver->last_timings().chunks > 10);
  RequireEquivalent(*context, set, cpu, gpu);
}

namespace {

// A chain that iterates to its cap: a random bent limb whose target it cannot reach, a pole.
ChainSet LongSolve(std::uint32_t joints, std::uint32_t iterations, std::uint64_t seed) {
  RandomChainsDesc desc;
  desc.count = 1;
  desc.seed = seed;
  desc.min_joints = desc.max_joints = joints;
  desc.features = false;
  desc.degenerate = false;
  ChainSet set = RandomChains(desc);
  Chain& c = set.chains[0];
  c.max_iterations = iterations;
  c.tolerance = 0.0f;
  // A first bone of 50 m and the target 0.1 m from the root, well inside the inner radius:
  // no iteration ever reaches it.
  const glm::vec3 root = set.joints[0].position_ws;
  const glm::vec3 along = glm::normalize(set.joints[1].position_ws - root) * 50.0f;
  for (std::uint32_t i = 1; i < joints; ++i) set.joints[i].position_ws += along;
  c.target_position_ws = root + glm::vec3(0.1f, 0.0f, 0.0f);
  c.pole_direction_ws = {0.0f, 0.0f, 1.0f};
  c.pole_weight = 1.0f;
  return set;
}

}  // namespace

TEST_CASE("Long solves next to short chains in one SIMD group match, at every workgroup size",
          "[equivalence]") {
  // llvmpipe cuts every loop of a SIMD group short once the group has made 65,535 loop trips;
  // a 64-joint chain at 1,024 iterations makes about 200,000. The host splits such solves over
  // dispatches: the long chains and their 7 neighbours in the group must all come out as on the
  // CPU, and nothing may be left unwritten (the outputs are poisoned first).
  auto context = MakeContext();
  ChainSet set;
  RandomChainsDesc short_desc;
  short_desc.count = 1;
  short_desc.max_joints = 4;
  for (std::uint32_t k = 0; k < 96; ++k) {
    if (k % 8 == 3) {
      const std::uint32_t joints = k % 16 == 3 ? CROWDIK_MAX_JOINTS : 32;
      set.Append(LongSolve(joints, CROWDIK_MAX_ITERATIONS, 500 + k));
    } else {
      short_desc.seed = 600 + k;
      set.Append(RandomChains(short_desc));
    }
  }
  Outputs cpu_out(set);
  REQUIRE_FALSE(cpu::Solve(set.Batch(), cpu_out.View()));
  std::size_t at_cap = 0;
  for (const ChainStatus& st : cpu_out.statuses) at_cap += st.iterations == CROWDIK_MAX_ITERATIONS;
  REQUIRE(at_cap == 12);  // every long chain ran every iteration
  for (const std::uint32_t local_size : {1u, 8u, 32u, 64u, 256u}) {
    INFO("local_size " << local_size);
    vk::ChainSolverDesc desc;
    desc.local_size = local_size;
    desc.poison_outputs = true;
    auto solver = MakeSolver(*context, desc);
    Outputs gpu(set);
    const Error error = solver->Solve(set.Batch(), gpu.View());
    INFO(error.message);
    REQUIRE_FALSE(error);
    CHECK(solver->last_timings().dispatches > 1);
    RequireEquivalent(*context, set, cpu_out, gpu);
  }
}

TEST_CASE("Chains drawn from wide distributions match on every output bit", "[equivalence]") {
  // Bones 1e-3 to 1e2 m in one chain, roots to 1e9 m, caps to 1,024 iterations, locked hinges,
  // rotations at the edge of the unit tolerance (crowdik chains --wide runs a million of them).
  auto context = MakeContext();
  vk::ChainSolverDesc desc;
  desc.poison_outputs = true;
  auto solver = MakeSolver(*context, desc);
  for (const std::uint64_t seed : {71u, 72u}) {
    RandomChainsDesc wide;
    wide.count = 6000;
    wide.seed = seed;
    wide.wide = true;
    RequireSolvedAlike(*context, *solver, RandomChains(wide));
  }
}

TEST_CASE("Chains solved by kernels built for their shape match on every output bit, beside the generic kernel",
          "[equivalence]") {
  // Shaped and generic chains share chunks, SIMD groups of a dispatch never: each shape runs
  // from its own run of the order buffer. Long solves at the cap (tolerance 0) make the shaped
  // 16-joint kernel resume over two dispatches.
  auto context = MakeContext();
  vk::ChainSolverDesc desc;
  desc.poison_outputs = true;
  desc.local_size = 7;                      // partial workgroups in every run
  desc.max_buffer_bytes = 2 << 20;          // several chunks
  desc.shapes = {{2, 1}, {3, 1}, {3, 2}, {4, 1}, {4, 3}, {8, 7}, {16, 9}};
  auto solver = MakeSolver(*context, desc);
  std::printf("chain solver with %zu shapes built in %.0f ms\n", desc.shapes.size(), solver->creation_ms());
  auto shaped = [&](const Chain& c) {
    for (const vk::ChainShape& shape : desc.shapes)
      if (shape.joint_count == c.joint_count && shape.effector == c.effector) return true;
    return false;
  };
  ChainSet set;
  for (const std::uint32_t max_joints : {4u, 8u, 16u}) {
    RandomChainsDesc mix;  // features and degenerate and invalid chains
    mix.count = 8000;
    mix.seed = 90 + max_joints;
    mix.max_joints = max_joints;
    set.Append(RandomChains(mix));
    RandomChainsDesc wide = mix;
    wide.count = 3000;
    wide.wide = true;
    set.Append(RandomChains(wide));
  }
  for (std::uint32_t k = 0; k < 8; ++k) {
    ChainSet long_solve = LongSolve(16, CROWDIK_MAX_ITERATIONS, 700 + k);
    long_solve.chains[0].effector = 9;
    set.Append(long_solve);
  }
  std::size_t shaped_count = 0;
  for (const Chain& c : set.chains) shaped_count += shaped(c);
  INFO(shaped_count << " of " << set.chains.size() << " chains have a shaped kernel");
  REQUIRE(shaped_count > set.chains.size() / 4);
  REQUIRE(shaped_count < set.chains.size() - set.chains.size() / 4);
  Outputs cpu_out(set), gpu(set);
  REQUIRE_FALSE(cpu::Solve(set.Batch(), cpu_out.View(), 0));
  std::size_t at_cap = 0;
  for (std::size_t k = 0; k < set.chains.size(); ++k)
    at_cap += shaped(set.chains[k]) && cpu_out.statuses[k].iterations == CROWDIK_MAX_ITERATIONS;
  REQUIRE(at_cap >= 8);
  const Error error = solver->Solve(set.Batch(), gpu.View());
  INFO(error.message);
  REQUIRE_FALSE(error);
  CHECK(solver->last_timings().chunks > 1);
  CHECK(solver->last_timings().dispatches > solver->last_timings().chunks * desc.shapes.size());
  RequireEquivalent(*context, set, cpu_out, gpu);
  // The shaped kernels' 32-bit build (devices without shaderInt64) on the same batch: records
  // stored 4 words at a time, padded (4 and 16 joints) or not (3), the 16-joint ones resumed.
  vk::ChainSolverDesc words32 = desc;
  words32.int64_words = false;
  words32.shapes = {{3, 2}, {4, 3}, {16, 9}};
  auto solver32 = MakeSolver(*context, words32);
  Outputs gpu32(set);
  const Error error32 = solver32->Solve(set.Batch(), gpu32.View());
  INFO(error32.message);
  REQUIRE_FALSE(error32);
  RequireEquivalent(*context, set, cpu_out, gpu32);
}

TEST_CASE("Bones turned by 179 to 180 degrees match on every output bit", "[equivalence]") {
  // SwingBetween's half-turn branch (docs/ALGORITHM.md, Helpers) on both sides.
  auto context = MakeContext();
  vk::ChainSolverDesc desc;
  desc.poison_outputs = true;
  auto solver = MakeSolver(*context, desc);
  RequireSolvedAlike(*context, *solver, HalfTurnChains(20000, 181));
}

TEST_CASE("The validation layer reports nothing for repeated, chunked solves", "[validation]") {
  vk::ContextDesc context_desc;
  context_desc.validation = true;
  auto context = MakeContext(context_desc);
  vk::ChainSolverDesc solver_desc;
  solver_desc.max_buffer_bytes = 1 << 20;  // the limits fit one buffer, the joints need chunks
  auto solver = MakeSolver(*context, solver_desc);
  RandomChainsDesc desc;
  desc.count = 3000;
  desc.seed = 99;
  const ChainSet set = RandomChains(desc);
  Outputs cpu(set), gpu(set);
  REQUIRE_FALSE(cpu::Solve(set.Batch(), cpu.View()));
  for (int repeat = 0; repeat < 2; ++repeat) {
    const Error error = solver->Solve(set.Batch(), gpu.View());
    INFO(error.message);
    REQUIRE_FALSE(error);
  }
  CHECK(solver->last_timings().chunks > 1);
  RequireEquivalent(*context, set, cpu, gpu);
  solver.reset();
  REQUIRE(context->validation_messages() == 0);
}

TEST_CASE("The validation layer reports nothing for chunked humanoid solves", "[validation]") {
  vk::ContextDesc context_desc;
  context_desc.validation = true;
  auto context = MakeContext(context_desc);
  vk::HumanoidSolverDesc solver_desc;
  solver_desc.max_buffer_bytes = 64 << 10;  // the terrain fits, the crowd needs chunks
  std::unique_ptr<vk::HumanoidSolver> solver;
  Error error = vk::HumanoidSolver::Create(*context, DefaultHumanoidRig(), solver_desc, solver);
  INFO(error.message);
  REQUIRE(solver);
  Rig rig = DefaultHumanoidRig();
  const Terrain terrain = StairsTerrain(6.0f, 2.0f, 0.05f, 1.0f, 4, 0.15f, 0.3f);
  terrain.Apply(rig.info);
  REQUIRE_FALSE(solver->SetTerrain(terrain));
  CrowdDesc crowd;
  crowd.count = 300;
  crowd.area_min = {0.2f, -0.5f};
  crowd.area_max = {1.0f, 0.5f};
  const std::vector<Walker> walkers = MakeCrowd(crowd);
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
  std::vector<GroundState> states(crowd.count);
  std::vector<JointPose> poses(crowd.count * rig.joints.size());
  std::vector<ChainStatus> chains(crowd.count * rig.chains.size());
  std::vector<HumanoidStatus> statuses(crowd.count);
  for (int frame = 0; frame < 2; ++frame) {
    AnimateCrowd(rig, terrain, walkers, static_cast<float>(frame) / 60.0f,
                 frame == 0 ? 0.0f : 1.0f / 60.0f, humanoids, locals, targets);
    error = solver->Solve({&rig, &terrain, humanoids, locals, targets, states},
                          {poses, chains, statuses});
    INFO(error.message);
    REQUIRE_FALSE(error);
    CHECK(solver->last_timings().chunks > 1);
    for (std::size_t i = 0; i < states.size(); ++i) states[i] = statuses[i].state;
  }
  solver.reset();
  REQUIRE(context->validation_messages() == 0);
}

TEST_CASE("Contexts with and without validation coexist", "[validation]") {
  vk::ContextDesc with_validation;
  with_validation.validation = true;
  auto first = MakeContext(with_validation);
  std::vector<vk::PhysicalDeviceInfo> devices;
  REQUIRE_FALSE(vk::Context::ListDevices(devices));
  REQUIRE_FALSE(devices.empty());
  auto second = MakeContext();
  auto solver = MakeSolver(*second);
  solver.reset();
  first.reset();  // destroys its debug messenger after another instance was created
  second.reset();
}

TEST_CASE("The humanoid host refuses a humanoid larger than a buffer, and solves chainless rigs",
          "[errors]") {
  // 30 joints in a line, no chains: the rig's buffers fit 700 bytes, one humanoid's output
  // record (layout.h CROWDIK_HUMANOID_RECORD_WORDS: 30 poses of 7 words and a status of 14,
  // 224 words) does not.
  std::string json = R"({"joints": [{"name": "j0", "parent": null, "position": [0, 0, 0]})";
  for (int j = 1; j < 30; ++j)
    json += ", {\"name\": \"j" + std::to_string(j) + "\", \"parent\": \"j" + std::to_string(j - 1) +
            "\", \"position\": [0, " + std::to_string(0.1 * j) + ", 0]}";
  json += R"(], "chains": []})";
  Rig rig;
  REQUIRE_FALSE(LoadRig(json, rig));
  const Terrain terrain;  // one cell
  terrain.Apply(rig.info);
  const std::vector<Humanoid> humanoids(3, Humanoid{{0.0f, 1.0f, 0.0f}, 1.0f, glm::quat(1, 0, 0, 0), 0.0f, 1.0f, 0.0f});
  const std::vector<glm::quat> locals(3 * rig.joints.size(), glm::quat(1, 0, 0, 0));
  const std::vector<GroundState> states(3, GroundState{});
  std::vector<JointPose> poses(3 * rig.joints.size());
  std::vector<HumanoidStatus> statuses(3);
  const HumanoidBatch batch{&rig, &terrain, humanoids, locals, {}, states};
  const HumanoidOutput output{poses, {}, statuses};
  auto context = MakeContext();
  vk::HumanoidSolverDesc small;
  small.max_buffer_bytes = 700;
  std::unique_ptr<vk::HumanoidSolver> solver;
  Error error = vk::HumanoidSolver::Create(*context, rig, small, solver);
  REQUIRE(solver);
  REQUIRE_FALSE(solver->SetTerrain(terrain));
  error = solver->Solve(batch, output);
  REQUIRE(error);
  CHECK(error.code == ErrorCode::kUnsupported);
  CHECK_THAT(error.message, Catch::Contains("one humanoid needs 896 bytes"));
  // With room, the chainless rig is just forward kinematics, the same on both solvers.
  REQUIRE_FALSE(vk::HumanoidSolver::Create(*context, rig, {}, solver));
  REQUIRE(solver);
  REQUIRE_FALSE(solver->SetTerrain(terrain));
  error = solver->Solve(batch, output);
  INFO(error.message);
  REQUIRE_FALSE(error);
  std::vector<JointPose> cpu_poses(poses.size());
  std::vector<HumanoidStatus> cpu_statuses(3);
  REQUIRE_FALSE(cpu::SolveHumanoids(batch, {cpu_poses, {}, cpu_statuses}));
  CHECK(std::memcmp(cpu_poses.data(), poses.data(), poses.size() * sizeof(JointPose)) == 0);
  CHECK(poses[29].position_ws.y == Approx(3.9f));
}

TEST_CASE("The host refuses bad batches and settings with a message", "[errors]") {
  auto context = MakeContext();
  RandomChainsDesc desc;
  desc.count = 10;
  desc.min_joints = 64;
  desc.features = false;
  desc.degenerate = false;
  ChainSet set = RandomChains(desc);

  SECTION("output sized wrongly") {
    auto solver = MakeSolver(*context);
    Outputs out(set);
    out.poses.pop_back();
    const Error error = solver->Solve(set.Batch(), out.View());
    REQUIRE(error);
    CHECK(error.code == ErrorCode::kInvalidInput);
    CHECK_THAT(error.message, Catch::Contains("output.poses"));
  }
  SECTION("overlapping chains") {
    auto solver = MakeSolver(*context);
    set.chains[3].joint_offset = set.chains[2].joint_offset + 1;
    Outputs out(set);
    const Error error = solver->Solve(set.Batch(), out.View());
    REQUIRE(error);
    CHECK_THAT(error.message, Catch::Contains("chain 3"));
  }
  SECTION("a chain larger than a buffer") {
    vk::ChainSolverDesc solver_desc;
    solver_desc.max_buffer_bytes = 1024;
    auto solver = MakeSolver(*context, solver_desc);
    Outputs out(set);
    const Error error = solver->Solve(set.Batch(), out.View());
    REQUIRE(error);
    CHECK(error.code == ErrorCode::kUnsupported);
    CHECK_THAT(error.message, Catch::Contains("chain 0 has 64 joints"));
  }
  SECTION("joint limits larger than a buffer: named in the message") {
    vk::ChainSolverDesc solver_desc;
    solver_desc.max_buffer_bytes = 4096;  // the chains fit, 100 limits of 68 bytes do not
    auto solver = MakeSolver(*context, solver_desc);
    set.limits.assign(100, JointLimit{});
    Outputs out(set);
    const Error error = solver->Solve(set.Batch(), out.View());
    REQUIRE(error);
    CHECK(error.code == ErrorCode::kUnsupported);
    CHECK_THAT(error.message, Catch::Contains("6816-byte buffer for the joint limits"));  // a texel of padding
  }
  SECTION("a chain longer than any chain may be refuses the batch, as on the CPU") {
    auto solver = MakeSolver(*context);
    RandomChainsDesc long_desc = desc;
    long_desc.count = 3;
    long_desc.min_joints = long_desc.max_joints = 4;
    ChainSet three = RandomChains(long_desc);
    // Make chain 1 claim 200 joints (more than CROWDIK_MAX_JOINTS).
    const std::uint32_t extra = 200 - three.chains[1].joint_count;
    three.joints.insert(three.joints.begin() + three.chains[2].joint_offset, extra,
                        three.joints[three.chains[1].joint_offset]);
    three.chains[1].joint_count = 200;
    three.chains[2].joint_offset += extra;
    Outputs gpu(three), cpu_out(three);
    const Error error = solver->Solve(three.Batch(), gpu.View());
    REQUIRE(error);
    CHECK_THAT(error.message, Catch::Contains("chain 1 has 200 joints"));
    CHECK(cpu::Solve(three.Batch(), cpu_out.View()).message == error.message);
  }
  SECTION("chain shapes outside what a shaped kernel is built for") {
    for (const auto& [shape, words] :
         {std::pair{vk::ChainShape{1, 0}, "shapes[1]: joint_count 1 is outside 2 .. 16 (CROWDIK_MAX_SHAPE_JOINTS)"},
          std::pair{vk::ChainShape{17, 16}, "shapes[1]: joint_count 17 is outside 2 .. 16 (CROWDIK_MAX_SHAPE_JOINTS)"},
          std::pair{vk::ChainShape{4, 0}, "shapes[1]: effector 0 is outside 1 .. joint_count - 1 (3)"},
          std::pair{vk::ChainShape{4, 4}, "shapes[1]: effector 4 is outside 1 .. joint_count - 1 (3)"},
          std::pair{vk::ChainShape{4, 3}, "shapes[1] repeats shapes[0]"}}) {
      vk::ChainSolverDesc solver_desc;
      solver_desc.shapes = {{4, 3}, shape};
      std::unique_ptr<vk::ChainSolver> solver;
      const Error error = vk::ChainSolver::Create(*context, solver_desc, solver);
      REQUIRE_FALSE(solver);
      CHECK(error.code == ErrorCode::kInvalidInput);
      CHECK(error.message == words);
    }
  }
  SECTION("unsupported workgroup size") {
    vk::ChainSolverDesc solver_desc;
    solver_desc.local_size = 0;
    std::unique_ptr<vk::ChainSolver> solver;
    const Error error = vk::ChainSolver::Create(*context, solver_desc, solver);
    REQUIRE_FALSE(solver);
    CHECK(error.code == ErrorCode::kUnsupported);
    CHECK_THAT(error.message, Catch::Contains("local_size 0"));
  }
  SECTION("no such device") {
    vk::ContextDesc context_desc;
    context_desc.device_name = "no-such-device";
    std::unique_ptr<vk::Context> none;
    const Error error = vk::Context::Create(context_desc, none);
    REQUIRE_FALSE(none);
    CHECK(error.code == ErrorCode::kNoDevice);
    CHECK_THAT(error.message, Catch::Contains("no-such-device"));
    CHECK_THAT(error.message, Catch::Contains(context->device().name));
  }
}
