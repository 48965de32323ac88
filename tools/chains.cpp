// `crowdik chains`: a seeded batch of random chains (random_chains.h) solved by the CPU
// reference and by the Vulkan kernel, timed, and compared element by element.
#include "chains.h"

#include "random_chains.h"

#include <crowdik/chain_solver.h>
#include <crowdik/compare.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

namespace crowdik {

namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

int Fail(const Error& error) {
  std::fprintf(stderr, "crowdik: %s\n", error.message.c_str());
  return 1;
}

}  // namespace

int RunChains(const ChainsOptions& o) {
  std::unique_ptr<vk::Context> context;
  Error error = vk::Context::Create(o.device, context);
  std::unique_ptr<vk::ChainSolver> solver;
  if (!error) error = vk::ChainSolver::Create(*context, {}, solver);
  if (error) return Fail(error);
  const RandomChainSet set = MakeRandomChains(o.count, o.seed, o.max_joints);
  std::vector<JointPose> cpu_poses(set.joints.size()), gpu_poses(set.joints.size());
  std::vector<ChainStatus> cpu_statuses(set.chains.size()), gpu_statuses(set.chains.size());
  const ChainOutput cpu_out{cpu_poses, cpu_statuses}, gpu_out{gpu_poses, gpu_statuses};

  auto start = std::chrono::steady_clock::now();
  if (const Error cpu_error = cpu::Solve(set.Batch(), cpu_out, o.threads)) return Fail(cpu_error);
  const double cpu_s = Seconds(start);
  start = std::chrono::steady_clock::now();
  error = solver->Solve(set.Batch(), gpu_out);
  const double gpu_s = Seconds(start);
  if (error) return Fail(error);
  const OutputDifference d = CompareOutputs(set.Batch(), cpu_out, gpu_out);
  const vk::SolveTimings& t = solver->last_timings();
  const unsigned threads = o.threads == 0 ? std::thread::hardware_concurrency() : o.threads;
  std::printf("device: %s (%s, %s)\n", context->device().name.c_str(),
              context->device().type.c_str(), context->driver().c_str());
  std::printf("chains: %u (seed %llu, 2-%u joints, %zu joints in all)\n", o.count,
              static_cast<unsigned long long>(o.seed), o.max_joints, set.joints.size());
  std::printf(
      "matched: %zu of %zu chains bit for bit (largest difference: position %.3g m, "
      "rotation %.3g)\n",
      d.chains - d.chains_differing, d.chains, d.max_position, d.max_rotation);
  std::printf("cpu reference (%u threads): %.0f chains/s\n", threads, o.count / cpu_s);
  std::printf(
      "vulkan kernel: %.0f chains/s end to end, %.0f chains/s dispatch only "
      "(%u chunks, %u dispatches)\n",
      o.count / gpu_s, o.count / (t.dispatch_ms * 1e-3), t.chunks, t.dispatches);
  return d.BitIdentical() || !context->is_lavapipe() ? 0 : 2;
}

}  // namespace crowdik
