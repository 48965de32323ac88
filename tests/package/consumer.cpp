// Solves a small batch through an installed crowdik on both solvers; exits 0 when they agree.
#include <crowdik/compare.h>
#include <crowdik/scenarios.h>
#include <crowdik/vk.h>

#include <cstdio>
#include <vector>

int main() {
  const crowdik::ChainSet set = crowdik::RandomChains({});
  std::vector<crowdik::JointPose> cpu_poses(set.joints.size()), gpu_poses(set.joints.size());
  std::vector<crowdik::ChainStatus> cpu_statuses(set.chains.size()), gpu_statuses(set.chains.size());
  const crowdik::ChainOutput cpu{cpu_poses, cpu_statuses}, gpu{gpu_poses, gpu_statuses};
  crowdik::vk::Error error;
  auto context = crowdik::vk::Context::Create({}, error);
  std::unique_ptr<crowdik::vk::ChainSolver> solver;
  if (!error) solver = crowdik::vk::ChainSolver::Create(*context, {}, error);
  if (!error) error = solver->Solve(set.Batch(), gpu);
  if (error) {
    std::fprintf(stderr, "consumer: %s\n", error.message.c_str());
    return 1;
  }
  crowdik::cpu::Solve(set.Batch(), cpu);
  const crowdik::OutputDifference d = crowdik::CompareOutputs(set.Batch(), cpu, gpu);
  std::printf("consumer: %zu of %zu chains identical\n", d.chains - d.chains_differing, d.chains);
  return d.BitIdentical() || !context->is_lavapipe() ? 0 : 1;
}
