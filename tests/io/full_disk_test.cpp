// A writer on a full disk says so (security_full_disk): the .glb and BVH writers, bypassing the
// run's pre-check, fail with the system's reason and leave nothing under the output's name.
// The full disk is a 64 KiB tmpfs, which root may mount; elsewhere the case says it did not run.
#include <crowdik/bvh.h>
#include <crowdik/crowd.h>
#include <crowdik/gltf.h>
#include <crowdik/humanoid_solver.h>
#include <crowdik/recording.h>

#include <catch2/catch.hpp>

#include <sys/mount.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace crowdik {
namespace {

// 20 walkers on the course for 30 frames, solved by the CPU reference and recorded: a .glb of
// larger than the 64 KiB disk, and a BVH smaller than it.
CrowdRecording Recorded(const Terrain& course) {
  const Rig& rig = DefaultHumanoidRig();
  const std::vector<Walker> walkers = MakeCrowd({.count = 20});
  HumanoidSession session(rig, course, walkers.size());
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
  HumanoidOutputs out(rig, walkers.size());
  CrowdRecording recording(rig, &course, std::vector<float>(walkers.size(), 1.0f), 60.0f);
  for (int f = 0; f < 30; ++f) {
    AnimateCrowd(rig, course, walkers, static_cast<float>(f) / 60.0f, f ? 1 / 60.0f : 0.0f,
                 humanoids, locals, targets);
    REQUIRE_FALSE(cpu::SolveHumanoids(session, {humanoids, locals, targets}, out.Output(), 0));
    REQUIRE_FALSE(recording.AddFrame(out.poses));
  }
  return recording;
}

TEST_CASE("full disk: the glb and BVH writers fail with the reason, leaving no file",
          "[full-disk][security]") {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("crowdik_full_disk_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=64k") != 0) {
    WARN("not run: no tmpfs can be mounted here");
    std::filesystem::remove(dir);
    return;
  }
  const Terrain course = CourseTerrain();
  const CrowdRecording recording = Recorded(course);
  const std::string glb = (dir / "crowd.glb").string(), bvh = (dir / "walker.bvh").string();
  const Error glb_error = WriteCrowdGlb(recording, glb);
  // The BVH is smaller than the disk: the disk is filled first.
  { std::ofstream(dir / "filler", std::ios::binary) << std::string(64 << 10, 'x'); }
  const Error bvh_error = WriteHumanoidBvh(recording, 0, bvh);
  const bool glb_left = std::filesystem::exists(glb) || std::filesystem::exists(glb + ".part");
  const bool bvh_left = std::filesystem::exists(bvh) || std::filesystem::exists(bvh + ".part");
  ::umount(dir.c_str());
  std::filesystem::remove(dir);
  INFO(glb_error.message);
  CHECK(glb_error.code == ErrorCode::kIo);
  CHECK(glb_error.message.find("No space left on device") != std::string::npos);
  CHECK_FALSE(glb_left);
  INFO(bvh_error.message);
  CHECK(bvh_error.code == ErrorCode::kIo);
  CHECK(bvh_error.message.find("No space left on device") != std::string::npos);
  CHECK_FALSE(bvh_left);
}

}  // namespace
}  // namespace crowdik
