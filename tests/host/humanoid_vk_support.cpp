#include "humanoid_vk_support.h"

namespace crowdik::test {

vk::Context& SharedHumanoidContext() {
  static const std::unique_ptr<vk::Context> context = MakeHumanoidContext();
  return *context;
}

vk::HumanoidSolver& SharedDefaultSolver(const Terrain& terrain) {
  // Destroyed before the context: statics go in the reverse order of their construction.
  static const std::unique_ptr<vk::HumanoidSolver> solver =
      MakeHumanoidSolver(SharedHumanoidContext(), Terrain{});
  const Error error = solver->SetTerrain(terrain);
  INFO(error.message);
  REQUIRE_FALSE(error);
  return *solver;
}

}  // namespace crowdik::test
