// Links crowdik::cpu alone (no Vulkan): solves a batch on the CPU reference; exits 0 when
// every chain reached its target.
#include "chains.h"

#include <crowdik/chain_solver.h>

#include <cstdio>

int main() {
  const HandMadeChains set = MakeChains(100);
  std::vector<crowdik::JointPose> poses(set.joints.size());
  std::vector<crowdik::ChainStatus> statuses(set.chains.size());
  if (const crowdik::Error error = crowdik::cpu::Solve(set.Batch(), {poses, statuses})) {
    std::fprintf(stderr, "consumer_cpu: %s\n", error.message.c_str());
    return 1;
  }
  unsigned reached = 0;
  for (const crowdik::ChainStatus& s : statuses) reached += (s.flags & CROWDIK_STATUS_REACHED) != 0;
  std::printf("consumer_cpu: %u of %zu chains reached their target\n", reached, statuses.size());
  return reached == statuses.size() ? 0 : 1;
}
