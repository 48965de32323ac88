// Fuzz target: a frame of walkers on the default rig over stairs, damaged word by word, fed to
// the CPU reference and the humanoid kernel (both pipelines), every output bit compared: the
// same refusal sentence, or the same bits (INVALID on exactly the bad humanoids included).
#include "fuzz_input.h"

#include <crowdik/crowd.h>
#include <crowdik/humanoid_solver.h>
#include <crowdik/vk.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace crowdik;

namespace {
// Never destroyed: destroying the context at exit unloads the Vulkan driver before
// LeakSanitizer's exit check, which then cannot name the driver's allocations (lsan.supp).
vk::Context* context = nullptr;
vk::HumanoidSolver* solver = nullptr;
Rig rig;
Terrain terrain;

template <class T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  rig = DefaultHumanoidRig();
  terrain = StairsTerrain(6.0f, 4.0f, 0.05f, 1.0f, 6, 0.15f, 0.3f);
  std::unique_ptr<vk::Context> owned_context;
  Error error = vk::Context::Create({}, owned_context);
  context = owned_context.release();
  if (context) {
    vk::HumanoidSolverDesc desc;
    desc.poison_outputs = true;  // an output the kernel missed shows as NaN bits
    std::unique_ptr<vk::HumanoidSolver> owned_solver;
    error = vk::HumanoidSolver::Create(*context, rig, terrain, desc, owned_solver);
    solver = owned_solver.release();
  }
  fuzz::RequireSolver(solver != nullptr, "fuzz_humanoids", error);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Input in(data, size);
  CrowdDesc crowd;
  crowd.count = 1 + in.Take<std::uint8_t>() % 24;
  crowd.seed = in.Take<std::uint32_t>();
  const float time = static_cast<float>(in.Take<std::uint16_t>()) / 1000.0f;  // 0 .. 65 s
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
  AnimateCrowd(rig, terrain, MakeCrowd(crowd), time, 1.0f / 60.0f, humanoids, locals, targets);
  std::vector<GroundState> states(humanoids.size());
  // Arms reaching for some, so that both pipelines run.
  const std::uint8_t reach = in.Take<std::uint8_t>();
  for (std::size_t h = 0; h < humanoids.size(); ++h)
    if ((reach >> (h % 8)) & 1)
      for (std::size_t c = 0; c < rig.chains.size(); ++c)
        if (rig.chains[c].role == CROWDIK_ROLE_ARM)
          targets[h * rig.chains.size() + c].weight = 1.0f;
  in.Damage(std::span(humanoids), 6);
  in.Damage(std::span(locals), 6);
  in.Damage(std::span(targets), 6);
  in.Damage(std::span(states), 6);

  const std::size_t n = humanoids.size();
  std::vector<JointPose> cpu_poses(n * rig.joints.size()), vk_poses(cpu_poses.size());
  std::vector<ChainStatus> cpu_chains(n * rig.chains.size()), vk_chains(cpu_chains.size());
  std::vector<HumanoidStatus> cpu_statuses(n), vk_statuses(n);
  const HumanoidBatch batch{&rig, &terrain, humanoids, locals, targets, states};
  const Error cpu_error = cpu::SolveHumanoids(batch, {cpu_poses, cpu_chains, cpu_statuses}, 1);
  const Error vk_error = solver->Solve(batch, {vk_poses, vk_chains, vk_statuses});
  if (fuzz::BothRefused(cpu_error, vk_error)) return 0;  // with the batch's sentence
  if (!SameBits(cpu_poses, vk_poses) || !SameBits(cpu_chains, vk_chains) ||
      !SameBits(cpu_statuses, vk_statuses)) {
    std::fprintf(stderr, "CPU and kernel outputs differ for %zu humanoids\n", n);
    std::abort();
  }
  return 0;
}
