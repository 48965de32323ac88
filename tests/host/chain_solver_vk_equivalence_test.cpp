// The chain kernel against the CPU reference, element by element: mixed, plain, long, wide,
// shaped and half-turn batches, in chunks and at every workgroup size.
#include "chain_solver_vk_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace {

std::size_t CountFlag(const std::vector<ChainStatus>& statuses, std::uint32_t flag) {
  std::size_t n = 0;
  for (const ChainStatus& s : statuses) n += (s.flags & flag) != 0;
  return n;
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
  solver_desc.local_size = 7;               // a partial last workgroup in every chunk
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

TEST_CASE(
    "Chains solved by kernels built for their shape match on every output bit, beside the generic "
    "kernel",
    "[equivalence]") {
  // Shaped and generic chains share chunks, SIMD groups of a dispatch never: each shape runs
  // from its own run of the order buffer. Long solves at the cap (tolerance 0) make the shaped
  // 16-joint kernel resume over two dispatches.
  auto context = MakeContext();
  vk::ChainSolverDesc desc;
  desc.poison_outputs = true;
  desc.local_size = 7;              // partial workgroups in every run
  desc.max_buffer_bytes = 2 << 20;  // several chunks
  desc.shapes = {{2, 1}, {3, 1}, {3, 2}, {4, 1}, {4, 3}, {8, 7}, {16, 9}};
  auto solver = MakeSolver(*context, desc);
  std::printf("chain solver with %zu shapes built in %.0f ms\n", desc.shapes.size(),
              solver->creation_ms());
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
  // The next frames of the same chains, each solved in the order of the last one's iterations:
  // every target moved 1 cm, then every target handed to the next chain (the order gone stale).
  for (int frame = 0; frame < 2; ++frame) {
    const std::vector<Chain> last = set.chains;
    for (std::size_t k = 0; k < set.chains.size(); ++k)
      set.chains[k].target_position_ws =
          frame == 0 ? last[k].target_position_ws + glm::vec3(0.01f, 0.0f, -0.01f)
                     : last[(k + 1) % last.size()].target_position_ws;
    REQUIRE_FALSE(cpu::Solve(set.Batch(), cpu_out.View(), 0));
    const Error next_error = solver->Solve(set.Batch(), gpu.View());
    INFO(next_error.message);
    REQUIRE_FALSE(next_error);
    RequireEquivalent(*context, set, cpu_out, gpu);
  }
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

namespace {

// Every bone of the chains that are not INVALID in `out`: how many, how many turned by 179 to
// 180 degrees, and the worst BoneSwingError past what float positions can hold. The output bone
// is the difference of two float positions, each rounded by up to half an ulp per coordinate,
// so its direction is only known within eps * (|from| + |to|) / |bone| (4.8e-5 for a 5 cm bone
// 10 m out); each bone off by more than 1e-5 beyond that is a violation.
struct SwingCheck {
  std::size_t bones = 0, near_half_turn = 0;
  double worst = 0.0, worst_past_rounding = 0.0;
  std::vector<std::string> violations;
};

double MaxAbs(glm::vec3 v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

SwingCheck CheckSwings(const ChainSet& set, const Outputs& out) {
  SwingCheck check;
  const float cos_179 = std::cos(179.0f * std::numbers::pi_v<float> / 180.0f);
  for (std::size_t ci = 0; ci < set.chains.size(); ++ci) {
    if (out.statuses[ci].flags & CROWDIK_STATUS_INVALID) continue;
    const Chain& c = set.chains[ci];
    const Joint* in = set.joints.data() + c.joint_offset;
    const JointPose* o = out.poses.data() + c.joint_offset;
    for (std::uint32_t i = 0; i + 1 < c.joint_count; ++i) {
      const glm::vec3 a = in[i + 1].position_ws - in[i].position_ws;
      const glm::vec3 b = o[i + 1].position_ws - o[i].position_ws;
      if (glm::dot(a, a) == 0.0f) continue;  // a zero-length bone has no direction
      ++check.bones;
      check.near_half_turn += glm::dot(glm::normalize(a), glm::normalize(b)) < cos_179;
      const double error =
          test::BoneSwingError(in[i].position_ws, in[i + 1].position_ws, in[i].rotation_ws,
                               o[i].position_ws, o[i + 1].position_ws, o[i].rotation_ws);
      const double rounding = std::numeric_limits<float>::epsilon() *
                              (MaxAbs(o[i].position_ws) + MaxAbs(o[i + 1].position_ws)) /
                              glm::length(glm::dvec3(b));
      check.worst = std::max(check.worst, error);
      check.worst_past_rounding = std::max(check.worst_past_rounding, error - rounding);
      if (!(error <= 1e-5 + rounding) && check.violations.size() < 10)
        check.violations.push_back("chain " + std::to_string(ci) + " joint " + std::to_string(i) +
                                   ": off by " + std::to_string(error));
    }
  }
  return check;
}

}  // namespace

TEST_CASE("A million chains: every bone's rotation carries its input bone onto its output one",
          "[equivalence]") {
  // docs/ALGORITHM.md, SwingBetween: 500,000 bones turned by 179 to 180 degrees and 500,000
  // chains of the feature mix (2-16 joints, limits, poles, orientation targets, partial weights,
  // degenerate and invalid chains), on both solvers, bit for bit. (A quarter of each in the
  // sanitizer run, CROWDIK_TEST_SCALE.)
  const auto half = static_cast<std::uint32_t>(Scaled(500000));
  ChainSet set = HalfTurnChains(half, 182);
  RandomChainsDesc desc;
  desc.count = half;
  desc.seed = 183;
  desc.max_joints = 16;
  set.Append(RandomChains(desc));
  REQUIRE(set.chains.size() >= 2 * std::size_t{half});
  auto context = MakeContext();
  auto solver = MakeSolver(*context);
  Outputs cpu_out(set), gpu(set);
  REQUIRE_FALSE(cpu::Solve(set.Batch(), cpu_out.View(), 0));
  const Error error = solver->Solve(set.Batch(), gpu.View());
  INFO(error.message);
  REQUIRE_FALSE(error);
  RequireEquivalent(*context, set, cpu_out, gpu);
  for (const Outputs* out : {&cpu_out, &gpu}) {
    const SwingCheck check = CheckSwings(set, *out);
    std::printf(
        "%s: %zu bones, %zu turned by 179-180 degrees, worst |change(a) - b| %.3g, %.3g past "
        "the positions' rounding\n",
        out == &cpu_out ? "cpu" : "kernel", check.bones, check.near_half_turn, check.worst,
        check.worst_past_rounding);
    CHECK(check.near_half_turn > half / 10 * 9);
    for (const std::string& v : check.violations) FAIL_CHECK(v);
  }
}

TEST_CASE("Limited chains keep every limit on the kernel, their limit array in chunks",
          "[equivalence]") {
  // crowdik::LimitedChains (every width down to zero, a twist range on every limited joint, the
  // effector's own limit, parents turned up to half a turn) on a solver of 1 MiB buffers: the
  // limit array (3.5 MB at the sanitizer run's quarter) goes up a chunk's span at a time. The
  // generic kernel and two shaped ones, bit for bit the CPU reference, every limit held.
  const ChainSet set = LimitedChains(static_cast<std::uint32_t>(Scaled(60000)), 20261226);
  REQUIRE(set.limits.size() * sizeof(JointLimit) > (std::size_t{17} << 20) / 10);
  auto context = MakeContext();
  vk::ChainSolverDesc desc;
  desc.max_buffer_bytes = 1 << 20;
  desc.shapes = {{4, 3}, {4, 2}};
  auto solver = MakeSolver(*context, desc);
  Outputs cpu_out(set), gpu(set);
  REQUIRE_FALSE(cpu::Solve(set.Batch(), cpu_out.View(), 0));
  const Error error = solver->Solve(set.Batch(), gpu.View());
  INFO(error.message);
  REQUIRE_FALSE(error);
  std::printf("%zu chains, %zu limits (%zu bytes) in %u chunks\n", set.chains.size(),
              set.limits.size(), set.limits.size() * sizeof(JointLimit),
              solver->last_timings().chunks);
  CHECK(solver->last_timings().chunks > 1);
  RequireEquivalent(*context, set, cpu_out, gpu);
  const LimitExcess e = MeasureLimitExcess(set, gpu.poses, gpu.statuses, 1e-5);
  std::printf(
      "kernel: %zu hinges, %zu cones, %zu twists; largest excess hinge %.3g, cone %.3g, "
      "twist %.3g rad\n",
      e.hinges, e.cones, e.twists, e.hinge, e.cone, e.twist);
  for (const std::string& x : e.examples) UNSCOPED_INFO(x);
  CHECK(e.over == 0);
}

TEST_CASE("A chain whose limits lie further apart than one buffer is refused", "[equivalence]") {
  // Two joints of one chain index the first and the last of 20,000 limits (1.36 MB): no chunk of
  // a 1 MiB solver holds that span.
  ChainSet set = LimitedChains(1, 5);
  set.limits.resize(20000, set.limits[0]);
  set.joints[set.chains[0].joint_offset + 1].limit = 19999;
  auto context = MakeContext();
  vk::ChainSolverDesc desc;
  desc.max_buffer_bytes = 1 << 20;
  auto solver = MakeSolver(*context, desc);
  Outputs gpu(set);
  const Error error = solver->Solve(set.Batch(), gpu.View());
  CHECK(error.code == ErrorCode::kUnsupported);
  CHECK_THAT(error.message, Catch::Contains("chain 0's joints index joint limits further apart"));
}
