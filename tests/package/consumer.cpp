// Links crowdik::vk alone (no CPU reference): solves a batch on the kernel through an installed
// crowdik; exits 0 when every chain reached its target.
#include "chains.h"

#include <crowdik/vk.h>

#include <cstdio>

int main() {
  const HandMadeChains set = MakeChains(100);
  std::vector<crowdik::JointPose> poses(set.joints.size());
  std::vector<crowdik::ChainStatus> statuses(set.chains.size());
  std::unique_ptr<crowdik::vk::Context> context;
  std::unique_ptr<crowdik::vk::ChainSolver> solver;
  crowdik::Error error = crowdik::vk::Context::Create({}, context);
  if (!error) error = crowdik::vk::ChainSolver::Create(*context, {}, solver);
  if (!error) error = solver->Solve(set.Batch(), {poses, statuses});
  if (error) {
    std::fprintf(stderr, "consumer: %s\n", error.message.c_str());
    return 1;
  }
  unsigned reached = 0;
  for (const crowdik::ChainStatus& s : statuses) reached += (s.flags & CROWDIK_STATUS_REACHED) != 0;
  std::printf("consumer: %u of %zu chains reached their target on the kernel\n", reached,
              statuses.size());
  return reached == statuses.size() ? 0 : 1;
}
