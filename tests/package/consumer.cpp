// Links crowdik::vk alone: solves a batch through an installed crowdik on both solvers; exits 0
// when they agree (bit for bit on lavapipe).
#include "chains.h"

#include <crowdik/vk.h>

#include <cstdio>
#include <cstring>

int main() {
  const HandMadeChains set = MakeChains(100);
  std::vector<crowdik::JointPose> cpu_poses(set.joints.size()), gpu_poses(set.joints.size());
  std::vector<crowdik::ChainStatus> cpu_statuses(set.chains.size()), gpu_statuses(set.chains.size());
  std::unique_ptr<crowdik::vk::Context> context;
  std::unique_ptr<crowdik::vk::ChainSolver> solver;
  crowdik::Error error = crowdik::vk::Context::Create({}, context);
  if (!error) error = crowdik::vk::ChainSolver::Create(*context, {}, solver);
  if (!error) error = solver->Solve(set.Batch(), {gpu_poses, gpu_statuses});
  if (error) {
    std::fprintf(stderr, "consumer: %s\n", error.message.c_str());
    return 1;
  }
  crowdik::cpu::Solve(set.Batch(), {cpu_poses, cpu_statuses});
  const bool same = std::memcmp(cpu_poses.data(), gpu_poses.data(), cpu_poses.size() * sizeof(crowdik::JointPose)) == 0 &&
                    std::memcmp(cpu_statuses.data(), gpu_statuses.data(),
                                cpu_statuses.size() * sizeof(crowdik::ChainStatus)) == 0;
  std::printf("consumer: the kernel's outputs are %s the CPU reference's\n", same ? "bit-identical to" : "not those of");
  return same || !context->is_lavapipe() ? 0 : 1;
}
