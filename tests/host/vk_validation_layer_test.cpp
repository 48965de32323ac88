// Runs under the Khronos validation layer: repeated, chunked chain and humanoid solves, and
// contexts with and without the layer side by side.
#include "chain_solver_vk_support.h"

#include <crowdik/crowd.h>
#include <dlfcn.h>

#include <vector>

namespace {

// The layer leaks a few objects of its own per instance, and the Vulkan loader unloads it when
// the instance goes: LeakSanitizer would then report them from an unknown module, which no
// suppression can name. Loaded here for good (RTLD_NODELETE), its frames keep their library's
// name for tests/lsan.supp. Does nothing outside the sanitizer build's leak check.
void PinLayer() { dlopen("libVkLayer_khronos_validation.so", RTLD_NOW | RTLD_NODELETE); }

}  // namespace

TEST_CASE("The validation layer reports nothing for repeated, chunked solves", "[validation]") {
  vk::ContextDesc context_desc;
  PinLayer();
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
  PinLayer();
  context_desc.validation = true;
  auto context = MakeContext(context_desc);
  vk::HumanoidSolverDesc solver_desc;
  solver_desc.max_buffer_bytes = 64 << 10;  // the terrain fits, the crowd needs chunks
  const Rig rig = DefaultHumanoidRig();
  const Terrain terrain = StairsTerrain(6.0f, 2.0f, 0.05f, 1.0f, 4, 0.15f, 0.3f);
  std::unique_ptr<vk::HumanoidSolver> solver;
  Error error = vk::HumanoidSolver::Create(*context, rig, terrain, solver_desc, solver);
  INFO(error.message);
  REQUIRE(solver);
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
  PinLayer();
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
