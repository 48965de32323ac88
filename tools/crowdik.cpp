// crowdik: the command-line tool. This file parses the command line and dispatches; each
// subcommand is in its own file.
//   crowdik devices                  lists the Vulkan devices
//   crowdik chains [--count N] ...   solves a seeded batch on the device and the CPU reference,
//                                    prints how many chains matched and each one's throughput
//                                    (chains.h)
//   crowdik picture [--out F]         writes an SVG of a few solved chains (picture.h)
//   crowdik crowd [--count N] ...     walks a crowd over the demo course on the device, checks a
//                                    sample against the CPU reference, writes PNG pictures
//                                    (crowd.h)
//   crowdik run scene.json ...       runs a scene file (crowdik/scene.h) on its backend and
//                                    writes its outputs (run.h)
//   crowdik inspect FILE.glb ...     what crowdik makes of a glTF character: joints, size,
//                                    facing, animations, the inferred role map (inspect.h)
#include <crowdik/vk.h>

#include "chains.h"
#include "crowd.h"
#include "font_caches.h"
#include "inspect.h"
#include "picture.h"
#include "run.h"
#include "terminal.h"

#include <CLI/CLI.hpp>

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <new>
#include <string>
#include <vector>

using namespace crowdik;

namespace {

// An unsigned option given "-1" would wrap to 2^64 - 1, an index -5 mean "the default".
const CLI::Validator kNotNegative(
    [](const std::string& value) {
      return value.starts_with('-') ? std::string("must not be negative") : std::string();
    },
    "NOT NEGATIVE");
// A seed beyond 2^64 - 1 would be taken as 2^64 - 1 without a word.
const CLI::Validator kSeed(
    [](const std::string& value) {
      if (value.starts_with('-')) return std::string("must not be negative");
      std::uint64_t seed = 0;
      const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), seed);
      return error == std::errc() && end == value.data() + value.size()
                 ? std::string()
                 : std::string("must be a whole number from 0 to 18446744073709551615");
    },
    "SEED");

int ListDevices() {
  std::vector<vk::PhysicalDeviceInfo> devices;
  if (const Error error = vk::Context::ListDevices(devices)) {
    std::fprintf(stderr, "crowdik: %s\n", Printable(error.message).c_str());
    return 1;
  }
  for (const vk::PhysicalDeviceInfo& d : devices)
    std::printf("%u: %s (%s)\n", d.index, d.name.c_str(), d.type.c_str());
  return 0;
}

int RunPicture(const std::string& path) {
  const Error error = WritePicture(path);
  if (!error) return 0;
  std::fprintf(stderr, "crowdik: %s\n", Printable(error.message).c_str());
  return 1;
}

CLI::App* AddChainsCommand(CLI::App& app, ChainsOptions& chains) {
  CLI::App* command = app.add_subcommand(
      "chains", "Solve a seeded batch of random chains on the device and on the CPU reference");
  command->add_option("--count", chains.count, "Chains in the batch")
      ->check(CLI::Range(1u, 1u << 24));
  command->add_option("--seed", chains.seed, "Random seed")->check(kSeed);
  command->add_option("--max-joints", chains.max_joints, "Longest chain")
      ->check(CLI::Range(2, CROWDIK_MAX_JOINTS));
  command->add_option("--threads", chains.threads, "CPU reference threads (0 = all cores)");
  command->add_option("--device", chains.device.device_name,
                      "Use the device whose name contains this");
  command
      ->add_option("--device-index", chains.device.device_index, "Use the device with this index")
      ->check(kNotNegative);
  command->add_flag("--validation", chains.device.validation,
                    "Enable the Khronos validation layer");
  return command;
}

CLI::App* AddPictureCommand(CLI::App& app, std::string& picture_path) {
  CLI::App* command = app.add_subcommand("picture", "Write an SVG of a few solved chains");
  command->add_option("--out", picture_path, "Where to write the SVG");
  return command;
}

CLI::App* AddCrowdCommand(CLI::App& app, CrowdOptions& crowd) {
  CLI::App* command = app.add_subcommand(
      "crowd",
      "Walk a crowd over the demo course on the device, check a sample against the CPU "
      "reference every frame, and write PNG pictures");
  command->add_option("--count", crowd.count, "Humanoids in the crowd")
      ->check(CLI::Range(1u, 1u << 22));
  command->add_option("--frames", crowd.frames, "Frames at 60 fps")
      ->check(CLI::Range(1u, 1u << 20));
  command->add_option("--seed", crowd.seed, "Random seed")->check(kSeed);
  command->add_option("--sample", crowd.sample,
                      "Humanoids checked against the CPU reference each frame");
  command->add_option("--out-dir", crowd.out_dir, "Where to write the PNG pictures");
  command->add_option("--glb", crowd.glb,
                      "Write the solved walk of the first --glb-count humanoids, with the terrain, "
                      "to this binary glTF file");
  auto* glb_count =
      command->add_option("--glb-count", crowd.glb_count, "Humanoids in the --glb file")
          ->check(CLI::Range(1u, 100000u))
          ->capture_default_str();
  auto* viewer =
      command->add_flag("--viewer", crowd.viewer,
                        "Write the viewer page (a .html and viewer.js) beside the --glb file");
  command->add_option("--bvh", crowd.bvh,
                      "Write the solved walk of the first humanoid to this BVH file");
  glb_count->needs("--glb");
  viewer->needs("--glb");
  command->add_option("--device", crowd.device.device_name,
                      "Use the device whose name contains this");
  command->add_option("--device-index", crowd.device.device_index, "Use the device with this index")
      ->check(kNotNegative);
  command->add_flag("--validation", crowd.device.validation, "Enable the Khronos validation layer");
  return command;
}

// `crowdik run`: the scene file, and what the command line sets over it.
struct RunCommand {
  std::string scene;
  std::string out_dir = "crowdik_out";
  std::string backend;                  // empty: the scene's
  std::uint32_t count = 0, frames = 0;  // 0: the scene's
  RunOptions options;
};

CLI::App* AddRunCommand(CLI::App& app, RunCommand& run) {
  CLI::App* command = app.add_subcommand(
      "run",
      "Run a scene file (docs/SCENE_FORMAT.md): its crowd solved on its backend, its "
      "outputs written");
  command->add_option("scene", run.scene, "The scene file (JSON)")->required();
  command->add_option("--out-dir", run.out_dir, "Where the scene's outputs are written");
  command->add_option("--backend", run.backend, "vulkan or cpu (default: the scene's)")
      ->check(CLI::IsMember({"vulkan", "cpu"}));
  command->add_option("--count", run.count, "Humanoids (default: the scene's)")
      ->check(CLI::Range(1u, kMaxSceneHumanoids));
  command->add_option("--frames", run.frames, "Frames (default: the scene's)")
      ->check(CLI::Range(1u, kMaxSceneFrames));
  command->add_option("--device", run.options.device.device_name,
                      "Use the device whose name contains this (default: the scene's)");
  command
      ->add_option("--device-index", run.options.device.device_index,
                   "Use the device with this index")
      ->check(kNotNegative);
  command->add_flag("--validation", run.options.device.validation,
                    "Enable the Khronos validation layer");
  return command;
}

int RunSceneFile(RunCommand& run) {
  Scene scene;
  if (const Error error = ReadScene(run.scene, scene)) {
    std::fprintf(stderr, "crowdik: %s\n", Printable(error.message).c_str());
    return 1;
  }
  if (!run.backend.empty()) scene.backend = run.backend == "cpu" ? Backend::kCpu : Backend::kVulkan;
  if (run.count > 0) scene.crowd.count = run.count;
  if (run.frames > 0) scene.frames = run.frames;
  if (scene.area_fitted)
    FitCrowdArea(scene.terrain, static_cast<float>(scene.frames) / scene.fps, scene.crowd);
  if (const Error error = CheckGlbSize(scene)) {
    std::fprintf(stderr, "crowdik: %s\n", Printable(error.message).c_str());
    return 1;
  }
  run.options.out_dir = run.out_dir;
  return RunScene(scene, run.options);
}

// "crowdik foo" names the word, where CLI11 would say "A subcommand is required". Returns false
// (the message printed) when the first argument is a word that names no subcommand.
bool KnownCommand(const CLI::App& app, int argc, char** argv) {
  if (argc <= 1 || argv[1][0] == '-') return true;
  std::string known;
  bool found = false;
  for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; })) {
    found = found || command->get_name() == argv[1];
    known += (known.empty() ? "" : ", ") + command->get_name();
  }
  if (!found)
    std::fprintf(stderr, "crowdik: unknown command '%s' (commands: %s)\n",
                 Printable(argv[1]).c_str(), known.c_str());
  return found;
}

}  // namespace

int main(int argc, char** argv) {
  const FontCaches font_caches;
  CLI::App app{"crowdik: FABRIK inverse kinematics for crowds, on Vulkan and on the CPU"};
  app.set_version_flag("--version", "crowdik " CROWDIK_VERSION);
  // Every option's default in --help.
  app.option_defaults()->always_capture_default();
  app.require_subcommand(1);
  CLI::App* devices = app.add_subcommand("devices", "List the Vulkan devices");
  ChainsOptions chains;
  AddChainsCommand(app, chains);
  std::string picture_path = "crowdik_chains.svg";
  CLI::App* picture = AddPictureCommand(app, picture_path);
  CrowdOptions crowd;
  CLI::App* crowd_cmd = AddCrowdCommand(app, crowd);
  RunCommand run;
  CLI::App* run_cmd = AddRunCommand(app, run);
  InspectOptions inspect;
  CLI::App* inspect_cmd = AddInspectCommand(app, inspect);
  if (!KnownCommand(app, argc, argv)) return 1;  // 2 says that lavapipe disagreed
  CLI11_PARSE(app, argc, argv);
  // A batch larger than the process may allocate ends here with a sentence, not an abort.
  try {
    if (devices->parsed()) return ListDevices();
    if (crowd_cmd->parsed()) return RunCrowd(crowd);
    if (run_cmd->parsed()) return RunSceneFile(run);
    if (inspect_cmd->parsed()) return RunInspect(inspect);
    if (picture->parsed()) return RunPicture(picture_path);
    return RunChains(chains);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "crowdik: out of memory: the work asked for does not fit in the memory this "
                 "process may use; use a smaller --count (or fewer --frames and outputs)\n");
    return 3;
  }
}
