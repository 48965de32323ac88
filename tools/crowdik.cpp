// crowdik: the command-line tool.
//   crowdik devices                  lists the Vulkan devices
//   crowdik chains [--count N] ...   solves a seeded batch on the device and the CPU reference,
//                                    prints how many chains matched and each one's throughput
//   crowdik picture [--out F]         writes an SVG of a few solved chains
//   crowdik crowd [--count N] ...     walks a crowd over the demo course on the device, checks a
//                                    sample against the CPU reference, writes PNG pictures
#include <crowdik/compare.h>
#include <crowdik/scenarios.h>
#include <crowdik/vk.h>

#include "crowd.h"
#include "picture.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <new>
#include <thread>
#include <vector>

using namespace crowdik;

namespace {

struct ChainsOptions {
  std::uint32_t count = 100000;
  std::uint64_t seed = 1;
  std::uint32_t max_joints = CROWDIK_MAX_JOINTS;
  unsigned threads = 0;
  bool wide = false;
  vk::ContextDesc device;
};

int ListDevices() {
  std::vector<vk::PhysicalDeviceInfo> devices;
  if (const Error error = vk::Context::ListDevices(devices)) {
    std::fprintf(stderr, "crowdik: %s\n", error.message.c_str());
    return 1;
  }
  for (const vk::PhysicalDeviceInfo& d : devices)
    std::printf("%u: %s (%s)\n", d.index, d.name.c_str(), d.type.c_str());
  return 0;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

int SolveChains(const ChainsOptions& o) {
  std::unique_ptr<vk::Context> context;
  Error error = vk::Context::Create(o.device, context);
  std::unique_ptr<vk::ChainSolver> solver;
  if (!error) error = vk::ChainSolver::Create(*context, {}, solver);
  if (error) {
    std::fprintf(stderr, "crowdik: %s\n", error.message.c_str());
    return 1;
  }
  RandomChainsDesc desc;
  desc.count = o.count;
  desc.seed = o.seed;
  desc.max_joints = o.max_joints;
  desc.wide = o.wide;
  const ChainSet set = RandomChains(desc);
  std::vector<JointPose> cpu_poses(set.joints.size()), gpu_poses(set.joints.size());
  std::vector<ChainStatus> cpu_statuses(set.chains.size()), gpu_statuses(set.chains.size());
  const ChainOutput cpu_out{cpu_poses, cpu_statuses}, gpu_out{gpu_poses, gpu_statuses};

  auto start = std::chrono::steady_clock::now();
  if (const Error cpu_error = cpu::Solve(set.Batch(), cpu_out, o.threads)) {
    std::fprintf(stderr, "crowdik: %s\n", cpu_error.message.c_str());
    return 1;
  }
  const double cpu_s = Seconds(start);
  start = std::chrono::steady_clock::now();
  error = solver->Solve(set.Batch(), gpu_out);
  const double gpu_s = Seconds(start);
  if (error) {
    std::fprintf(stderr, "crowdik: %s\n", error.message.c_str());
    return 1;
  }
  const OutputDifference d = CompareOutputs(set.Batch(), cpu_out, gpu_out);
  const vk::SolveTimings& t = solver->last_timings();
  const unsigned threads = o.threads == 0 ? std::thread::hardware_concurrency() : o.threads;
  std::printf("device: %s (%s, %s)\n", context->device().name.c_str(),
              context->device().type.c_str(), context->driver().c_str());
  std::printf("chains: %u (seed %llu, 2-%u joints, %zu joints in all%s)\n", o.count,
              static_cast<unsigned long long>(o.seed), o.max_joints, set.joints.size(),
              o.wide ? ", wide distributions" : "");
  std::printf("matched: %zu of %zu chains bit for bit (largest difference: position %.3g m, "
              "rotation %.3g)\n", d.chains - d.chains_differing, d.chains, d.max_position,
              d.max_rotation);
  std::printf("cpu reference (%u threads): %.0f chains/s\n", threads, o.count / cpu_s);
  std::printf("vulkan kernel: %.0f chains/s end to end, %.0f chains/s dispatch only "
              "(%u chunks, %u dispatches)\n", o.count / gpu_s, o.count / (t.dispatch_ms * 1e-3),
              t.chunks, t.dispatches);
  return d.BitIdentical() || !context->is_lavapipe() ? 0 : 2;
}

}  // namespace

// An unsigned option given "-1" would wrap to 2^64 - 1, an index -5 mean "the default".
const CLI::Validator kNotNegative(
    [](const std::string& value) { return value.starts_with('-') ? std::string("must not be negative") : std::string(); },
    "NOT NEGATIVE");

int main(int argc, char** argv) {
  CLI::App app{"crowdik: FABRIK inverse kinematics for crowds, on Vulkan and on the CPU"};
  app.require_subcommand(1);
  CLI::App* devices = app.add_subcommand("devices", "List the Vulkan devices");
  ChainsOptions chains;
  CLI::App* chains_cmd = app.add_subcommand(
      "chains", "Solve a seeded batch of random chains on the device and on the CPU reference");
  chains_cmd->add_option("--count", chains.count, "Chains in the batch")->check(CLI::Range(1u, 1u << 24));
  chains_cmd->add_option("--seed", chains.seed, "Random seed")->check(kNotNegative);
  chains_cmd->add_option("--max-joints", chains.max_joints, "Longest chain")
      ->check(CLI::Range(2, CROWDIK_MAX_JOINTS));
  chains_cmd->add_option("--threads", chains.threads, "CPU reference threads (0 = all cores)");
  chains_cmd->add_option("--device", chains.device.device_name, "Use the device whose name contains this");
  chains_cmd->add_option("--device-index", chains.device.device_index, "Use the device with this index")
      ->check(kNotNegative);
  chains_cmd->add_flag("--validation", chains.device.validation, "Enable the Khronos validation layer");
  chains_cmd->add_flag("--wide", chains.wide,
                       "Draw from wide distributions: bones 1e-3 to 1e2 m, roots to 1e9 m, "
                       "iteration caps to the maximum, locked hinges, rotations at the unit tolerance");
  std::string picture_path = "crowdik_chains.svg";
  CLI::App* picture = app.add_subcommand("picture", "Write an SVG of a few solved chains");
  picture->add_option("--out", picture_path, "Where to write the SVG");
  CrowdOptions crowd;
  CLI::App* crowd_cmd = app.add_subcommand(
      "crowd", "Walk a crowd over the demo course on the device, check a sample against the CPU "
               "reference every frame, and write PNG pictures");
  crowd_cmd->add_option("--count", crowd.count, "Humanoids in the crowd")->check(CLI::Range(1u, 1u << 22));
  crowd_cmd->add_option("--frames", crowd.frames, "Frames at 60 fps")->check(CLI::Range(1u, 1u << 20));
  crowd_cmd->add_option("--seed", crowd.seed, "Random seed")->check(kNotNegative);
  crowd_cmd->add_option("--sample", crowd.sample, "Humanoids checked against the CPU reference each frame");
  crowd_cmd->add_option("--out-dir", crowd.out_dir, "Where to write the PNG pictures");
  crowd_cmd->add_option("--device", crowd.device.device_name, "Use the device whose name contains this");
  crowd_cmd->add_option("--device-index", crowd.device.device_index, "Use the device with this index")
      ->check(kNotNegative);
  crowd_cmd->add_flag("--validation", crowd.device.validation, "Enable the Khronos validation layer");
  // "crowdik foo" names the word, where CLI11 would say "A subcommand is required".
  if (argc > 1 && argv[1][0] != '-') {
    std::string known;
    bool found = false;
    for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; })) {
      found = found || command->get_name() == argv[1];
      known += (known.empty() ? "" : ", ") + command->get_name();
    }
    if (!found) {
      std::fprintf(stderr, "crowdik: unknown command '%s' (commands: %s)\n", argv[1], known.c_str());
      return 2;
    }
  }
  CLI11_PARSE(app, argc, argv);
  // A batch larger than the process may allocate ends here with a sentence, not an abort.
  try {
    if (devices->parsed()) return ListDevices();
    if (crowd_cmd->parsed()) return RunCrowd(crowd);
    if (picture->parsed()) {
      if (WritePicture(picture_path)) return 0;
      std::fprintf(stderr, "crowdik: cannot write %s\n", picture_path.c_str());
      return 1;
    }
    return SolveChains(chains);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "crowdik: out of memory: the batch does not fit in the memory this process "
                         "may use; use a smaller --count\n");
    return 3;
  }
}
