// Fuzz target: rig files. LoadRig either refuses with a sentence or gives a rig that ValidateRig
// accepts and that both solvers take: one humanoid standing on flat ground is solved by the CPU
// reference without a crash (the kernel's pipeline build per rig takes seconds, too slow here;
// fuzz_humanoids covers the kernel).
#include <crowdik/humanoid_solver.h>

#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

using namespace crowdik;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view json(reinterpret_cast<const char*>(data), size);
  Rig rig;
  if (const Error error = LoadRig(json, rig)) {
    if (error.message.empty() || error.code != ErrorCode::kInvalidInput) {
      std::fprintf(
          stderr,
          "LoadRig refused a rig without a message or with another code than kInvalidInput\n");
      std::abort();
    }
    return 0;
  }
  if (const Error problem = ValidateRig(rig)) {
    std::fprintf(stderr, "LoadRig accepted a rig ValidateRig refuses: %s\n",
                 problem.message.c_str());
    std::abort();
  }
  const Terrain terrain;
  const std::vector<Humanoid> humanoids(
      1, Humanoid{{0.0f, 1.0f, 0.0f}, 1.0f, glm::quat(1.0f, 0.0f, 0.0f, 0.0f), {}, 1.0f, 0.0f});
  const std::vector<glm::quat> locals(rig.joints.size(), glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  std::vector<HumanoidTarget> targets(rig.chains.size());
  for (HumanoidTarget& t : targets) t.rotation_ws = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  const std::vector<GroundState> states(1);
  std::vector<JointPose> poses(rig.joints.size());
  std::vector<ChainStatus> chains(rig.chains.size());
  std::vector<HumanoidStatus> statuses(1);
  if (const Error problem = cpu::SolveHumanoids(
          {&rig, &terrain, humanoids, locals, targets, states}, {poses, chains, statuses}, 1)) {
    std::fprintf(stderr, "a loaded rig's humanoid was refused: %s\n", problem.message.c_str());
    std::abort();
  }
  return 0;
}
