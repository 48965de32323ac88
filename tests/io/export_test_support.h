// Helpers shared by the tests of crowdik::io: a crowd solved and recorded by the CPU
// reference, a scratch path, the angle between rotations.
#pragma once

#include <crowdik/crowd.h>
#include <crowdik/humanoid_solver.h>
#include <crowdik/recording.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <string>
#include <vector>

using namespace crowdik;

namespace {

// The default rig with every joint given a rest rotation of its own (seeded, far from the
// identity), as a skeleton from a file whose joints have frames of their own.
Rig OrientedRig() {
  Rig rig = DefaultHumanoidRig();
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    const float a = 0.7f + 0.37f * static_cast<float>(j);
    const glm::vec3 axis = glm::normalize(glm::vec3(std::sin(3.0f * a), std::cos(a), 0.5f));
    rig.rest_rotations.push_back(glm::angleAxis(a, axis));
  }
  return rig;
}

// A crowd solved by the CPU reference for `frames` frames at 60 fps on the course, recorded.
struct Recorded {
  Rig rig = DefaultHumanoidRig();
  Terrain course = CourseTerrain(0.02f);
  std::vector<Walker> walkers;
  std::vector<std::vector<JointPose>> poses;  // per frame
};

Recorded SolveCrowd(std::size_t count, int frames, const Rig& rig = DefaultHumanoidRig()) {
  Recorded r;
  r.rig = rig;
  CrowdDesc desc;
  desc.count = static_cast<std::uint32_t>(count);
  desc.seed = 31;
  desc.area_min = {0.8f, -1.0f};
  desc.area_max = {2.0f, 1.0f};
  r.walkers = MakeCrowd(desc);
  HumanoidSession session(r.rig, r.course, count);
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
  std::vector<JointPose> poses(count * r.rig.joints.size());
  std::vector<ChainStatus> chains(count * r.rig.chains.size());
  std::vector<HumanoidStatus> statuses(count);
  for (int f = 0; f < frames; ++f) {
    AnimateCrowd(r.rig, r.course, r.walkers, static_cast<float>(f) / 60.0f, f ? 1.0f / 60.0f : 0.0f,
                 humanoids, locals, targets);
    const Error error =
        cpu::SolveHumanoids(session, {humanoids, locals, targets}, {poses, chains, statuses}, 0);
    INFO(error.message);
    REQUIRE_FALSE(error);
    r.poses.push_back(poses);
  }
  return r;
}

std::string ScratchPath(const char* name) {
  const auto dir = std::filesystem::temp_directory_path() / "crowdik_gltf_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// The angle between two rotations, radians.
double Angle(glm::quat a, glm::quat b) {
  const glm::quat d = glm::conjugate(a) * b;
  return 2.0 * std::atan2(static_cast<double>(glm::length(glm::vec3(d.x, d.y, d.z))),
                          std::abs(static_cast<double>(d.w)));
}

// The recording of a solved crowd, each humanoid at its walker's scale.
CrowdRecording Record(const Recorded& r, const Terrain* terrain) {
  std::vector<float> scales;
  for (const Walker& w : r.walkers) scales.push_back(w.scale);
  CrowdRecording recording(r.rig, terrain, scales, 60.0f);
  for (const auto& frame : r.poses) REQUIRE_FALSE(recording.AddFrame(frame));
  return recording;
}

}  // namespace
