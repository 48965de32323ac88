// Helpers shared by the tests of the chain kernel (vk::ChainSolver) and the hosts: a Vulkan
// context and solver, output buffers, and the element-by-element comparison with the CPU reference.
#pragma once

#include <crowdik/chain_solver.h>
#include <crowdik/compare.h>
#include <crowdik/scenarios.h>
#include <crowdik/vk.h>

#include <catch2/catch.hpp>

#include "test_support.h"

#include <cstdio>
#include <memory>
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

inline std::unique_ptr<vk::Context> MakeContext(const vk::ContextDesc& desc = {}) {
  std::unique_ptr<vk::Context> context;
  const Error error = vk::Context::Create(desc, context);
  INFO(error.message);
  REQUIRE(context);
  return context;
}

inline std::unique_ptr<vk::ChainSolver> MakeSolver(vk::Context& context,
                                                   const vk::ChainSolverDesc& desc = {}) {
  std::unique_ptr<vk::ChainSolver> solver;
  const Error error = vk::ChainSolver::Create(context, desc, solver);
  INFO(error.message);
  REQUIRE(solver);
  return solver;
}

inline void RequireEquivalent(const vk::Context& context, const ChainSet& set, const Outputs& cpu,
                              const Outputs& gpu) {
  Outputs cpu_copy = cpu, gpu_copy = gpu;
  const OutputDifference d = CompareOutputs(set.Batch(), cpu_copy.View(), gpu_copy.View());
  std::printf(
      "equivalence on %s (%s): %zu chains, %zu joints; differing chains %zu, iteration "
      "mismatches %zu, flag mismatches %zu; largest differences: position %.9g m, rotation %.9g, "
      "distance %.9g m (worst chain %zu)\n",
      context.device().name.c_str(), context.driver().c_str(), d.chains, set.joints.size(),
      d.chains_differing, d.iteration_mismatches, d.flag_mismatches, d.max_position, d.max_rotation,
      d.max_distance, d.worst_chain);
  if (context.is_lavapipe()) {
    REQUIRE(d.BitIdentical());
  } else {
    REQUIRE(d.max_position <= kOtherDevicePositionBound);
    REQUIRE(d.max_rotation <= kOtherDeviceRotationBound);
  }
}

}  // namespace
