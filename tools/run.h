// A scene's run (crowdik/scene.h), what `crowdik run scene.json` and `crowdik crowd` do: the
// crowd animated frame after frame, each frame's ground state fed to the next, solved on the
// scene's backend, with progress on stderr, the report on stdout and the scene's outputs.
#pragma once

#include <crowdik/scene.h>
#include <crowdik/vk.h>

#include <string>

namespace crowdik {

struct RunOptions {
  std::string out_dir;       // the scene's outputs are written here (created when missing)
  std::string pictures_dir;  // when set (Vulkan only): the course pictures (crowd_pictures.h)
  vk::ContextDesc device;    // device_name is the scene's device unless set here
};

// Runs the scene. On the Vulkan backend the first `scene.check` humanoids are also solved by
// the CPU reference every frame, from their own ground state history, and compared bit for
// bit, and the first frames solve the whole crowd on the CPU as well, to time it. Returns 0, 1
// on an error (its message on stderr), or 2 when a lavapipe device disagreed with the CPU
// reference on any bit.
int RunScene(const Scene& scene, const RunOptions& options);

}  // namespace crowdik
