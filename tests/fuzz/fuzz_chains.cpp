// Fuzz target: chain batches fed to the CPU reference and the kernel (generic and shaped), every
// output bit compared. A batch either is refused by both with the same sentence, or is solved
// by both to the same bits (INVALID flags on the bad chains included). Any difference, crash or
// sanitizer report stops the fuzzer.
#include "fuzz_input.h"

#include <crowdik/chain_solver.h>
#include <crowdik/compare.h>
#include <crowdik/scenarios.h>
#include <crowdik/vk.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace crowdik;

namespace {
// Never destroyed: destroying the context at exit unloads the Vulkan driver before
// LeakSanitizer's exit check, which then cannot name the driver's allocations (lsan.supp).
vk::Context* context = nullptr;
vk::ChainSolver* solver = nullptr;
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::unique_ptr<vk::Context> owned_context;
  Error error = vk::Context::Create({}, owned_context);
  context = owned_context.release();
  if (context) {
    vk::ChainSolverDesc desc;
    desc.local_size = 8;
    desc.poison_outputs = true;  // an output the kernel missed shows as NaN bits
    desc.shapes = {{3, 2}, {4, 3}, {5, 4}};
    std::unique_ptr<vk::ChainSolver> owned_solver;
    error = vk::ChainSolver::Create(*context, desc, owned_solver);
    solver = owned_solver.release();
  }
  fuzz::RequireSolver(solver != nullptr, "fuzz_chains", error);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Input in(data, size);
  RandomChainsDesc desc;
  desc.count = 1 + in.Take<std::uint8_t>() % 40;
  desc.seed = in.Take<std::uint32_t>();
  const auto shape = in.Take<std::uint8_t>();
  desc.min_joints = 2 + shape % 4;
  desc.max_joints = desc.min_joints + (shape >> 4) % 8;
  desc.features = (shape & 0x40) != 0;
  desc.degenerate = (shape & 0x80) != 0;
  desc.wide = (in.Take<std::uint8_t>() & 1) != 0;
  ChainSet set = RandomChains(desc);
  if (set.limits.empty()) set.limits.push_back(JointLimit{});
  in.Damage(std::span(set.chains), 8);
  in.Damage(std::span(set.joints), 8);
  in.Damage(std::span(set.limits), 8);

  std::vector<JointPose> cpu_poses(set.joints.size()), vk_poses(set.joints.size());
  std::vector<ChainStatus> cpu_statuses(set.chains.size()), vk_statuses(set.chains.size());
  const Error cpu_error = cpu::Solve(set.Batch(), {cpu_poses, cpu_statuses}, 1);
  const Error vk_error = solver->Solve(set.Batch(), {vk_poses, vk_statuses});
  if (fuzz::BothRefused(cpu_error, vk_error)) return 0;  // with the batch's sentence
  const OutputDifference diff =
      CompareOutputs(set.Batch(), {cpu_poses, cpu_statuses}, {vk_poses, vk_statuses});
  if (!diff.BitIdentical()) {
    std::fprintf(stderr, "%zu of %zu chains differ (chain %zu by %g m)\n", diff.chains_differing,
                 diff.chains, diff.worst_chain, static_cast<double>(diff.max_position));
    std::abort();
  }
  return 0;
}
