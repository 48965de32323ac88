// Invalid humanoids in crowdik::cpu::SolveHumanoids: bad inputs and walkers the walk cannot
// animate are flagged, their neighbours solved bit for bit as without them.
#include "humanoid_test_support.h"

#include <cstddef>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace {

template <class T>
bool SameBits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

}  // namespace

TEST_CASE("An invalid humanoid is flagged and leaves its neighbours bit for bit",
          "[humanoid][invalid]") {
  const Terrain t = CourseTerrain(0.02f);
  const Rig rig = DefaultHumanoidRig();
  CrowdDesc desc;
  desc.count = 7;
  desc.seed = 4242;
  const std::vector<Walker> walkers = MakeCrowd(desc);
  Frame f = Animate(rig, t, walkers, 1.3f, 1.0f / 60.0f);
  for (std::size_t h = 0; h < walkers.size(); ++h)
    f.states[h] = {-0.01f * static_cast<float>(h), {0.02f, -0.01f, 0.0f, 0.0f}};
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  const std::size_t bad = 3;
  const std::string kind =
      GENERATE(as<std::string>{}, "NaN root", "non-unit local", "scale 0", "NaN target",
               "NaN state", "tilt off the unit disc", "negative dt", "NaN floor");
  Frame corrupt = f;
  if (kind == "NaN root") corrupt.humanoids[bad].root_position_ws.y = kNaN;
  if (kind == "non-unit local")
    corrupt.locals[bad * joints + JointId("calf_r")] = glm::quat(1.2f, 0, 0, 0);
  if (kind == "scale 0") corrupt.humanoids[bad].scale = 0.0f;
  if (kind == "NaN target") corrupt.targets[bad * chains + ChainOf("arm_r")].position_ws.z = kNaN;
  if (kind == "NaN state") corrupt.states[bad].foot_offset[1] = kNaN;
  if (kind == "tilt off the unit disc")
    corrupt.states[bad].foot_tilt_x[0] = corrupt.states[bad].foot_tilt_z[0] = 0.75f;
  if (kind == "negative dt") corrupt.humanoids[bad].dt = -0.01f;
  if (kind == "NaN floor") corrupt.humanoids[bad].floor_y[ChainOf("leg_r")] = kNaN;
  INFO(kind);
  const Solved s = Solve(rig, t, corrupt);
  CHECK(s.statuses[bad].flags == CROWDIK_HUMANOID_INVALID);
  CHECK(SameBits(s.statuses[bad].state, corrupt.states[bad]));
  for (std::size_t c = 0; c < chains; ++c)
    CHECK(s.chains[bad * chains + c].flags == CROWDIK_STATUS_INVALID);
  for (std::size_t j = 0; j < joints; ++j) {
    CHECK(s.poses[bad * joints + j].position_ws == glm::vec3(0.0f));
    CHECK(s.poses[bad * joints + j].rotation_ws == glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  }
  // The batch without the invalid humanoid.
  Frame without = f;
  without.humanoids.erase(without.humanoids.begin() + static_cast<std::ptrdiff_t>(bad));
  without.states.erase(without.states.begin() + static_cast<std::ptrdiff_t>(bad));
  without.locals.erase(without.locals.begin() + static_cast<std::ptrdiff_t>(bad * joints),
                       without.locals.begin() + static_cast<std::ptrdiff_t>((bad + 1) * joints));
  without.targets.erase(without.targets.begin() + static_cast<std::ptrdiff_t>(bad * chains),
                        without.targets.begin() + static_cast<std::ptrdiff_t>((bad + 1) * chains));
  const Solved ref = Solve(rig, t, without, 3);
  std::size_t differing = 0;
  for (std::size_t h = 0, r = 0; h < walkers.size(); ++h) {
    if (h == bad) continue;
    differing +=
        std::memcmp(&s.poses[h * joints], &ref.poses[r * joints], joints * sizeof(JointPose)) != 0;
    differing += std::memcmp(&s.chains[h * chains], &ref.chains[r * chains],
                             chains * sizeof(ChainStatus)) != 0;
    differing += !SameBits(s.statuses[h], ref.statuses[r]);
    CHECK((s.statuses[h].flags & CROWDIK_HUMANOID_INVALID) == 0);
    ++r;
  }
  CHECK(differing == 0);
}

TEST_CASE("A walker the walk cannot animate becomes an invalid humanoid; the others are unchanged",
          "[humanoid][invalid]") {
  const Terrain t = CourseTerrain(0.02f);
  const Rig rig = DefaultHumanoidRig();
  CrowdDesc desc;
  desc.count = 5;
  desc.seed = 77;
  const std::vector<Walker> walkers = MakeCrowd(desc);
  const Frame good = Animate(rig, t, walkers, 0.7f, 1.0f / 60.0f);
  const std::string kind = GENERATE(as<std::string>{}, "stride 0", "NaN heading", "scale -1",
                                    "negative speed", "infinite start", "stride 1e8", "scale 1e4",
                                    "speed 1e3", "step height 5", "start 1e7");
  std::vector<Walker> bad_walkers = walkers;
  Walker& bad = bad_walkers[2];
  if (kind == "stride 0") bad.stride = 0.0f;
  if (kind == "NaN heading") bad.heading = kNaN;
  if (kind == "scale -1") bad.scale = -1.0f;
  if (kind == "negative speed") bad.speed = -0.5f;
  if (kind == "infinite start") bad.start_xz.x = std::numeric_limits<float>::infinity();
  // Too large to animate: a 1e8 m stride would profile 40 GB of terrain samples per swing.
  if (kind == "stride 1e8") bad.stride = 1e8f;
  if (kind == "scale 1e4") bad.scale = 1e4f;
  if (kind == "speed 1e3") bad.speed = 1e3f;
  if (kind == "step height 5") bad.step_height = 5.0f;
  if (kind == "start 1e7") bad.start_xz.y = 1e7f;
  INFO(kind);
  const Frame f = Animate(rig, t, bad_walkers, 0.7f, 1.0f / 60.0f);
  const Solved s = Solve(rig, t, f);
  CHECK(s.statuses[2].flags == CROWDIK_HUMANOID_INVALID);
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  for (std::size_t h = 0; h < walkers.size(); ++h) {
    if (h == 2) continue;
    CHECK(SameBits(f.humanoids[h], good.humanoids[h]));
    CHECK(std::memcmp(&f.locals[h * joints], &good.locals[h * joints],
                      joints * sizeof(glm::quat)) == 0);
    CHECK(std::memcmp(&f.targets[h * chains], &good.targets[h * chains],
                      chains * sizeof(HumanoidTarget)) == 0);
    CHECK((s.statuses[h].flags & CROWDIK_HUMANOID_INVALID) == 0);
  }
}
