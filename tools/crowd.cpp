// `crowdik crowd`: the built-in scene (the demo course, the default rig, the built-in walk at
// 60 fps) run on the Vulkan device and checked against the CPU reference (run.h), with the
// course pictures.
#include "crowd.h"

#include "run.h"

namespace crowdik {

int RunCrowd(const CrowdOptions& o) {
  Scene scene;
  scene.name = "the course terrain";
  scene.rig = DefaultHumanoidRig();
  scene.terrain = CourseTerrain();
  scene.crowd.count = o.count;
  scene.crowd.seed = o.seed;
  scene.crowd.max_heading = 0.1f;
  scene.frames = o.frames;
  scene.fps = 60.0f;
  FitCrowdArea(scene.terrain, static_cast<float>(scene.frames) / scene.fps, scene.crowd);
  scene.check = o.sample;
  if (!o.bvh.empty()) scene.outputs.push_back({.format = OutputFormat::kBvh, .path = o.bvh});
  if (!o.glb.empty())
    scene.outputs.push_back(
        {.format = OutputFormat::kGlb, .path = o.glb, .count = o.glb_count, .viewer = o.viewer});
  return RunScene(scene, {.out_dir = "", .pictures_dir = o.out_dir, .device = o.device});
}

}  // namespace crowdik
