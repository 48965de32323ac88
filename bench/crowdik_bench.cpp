// crowdik_bench: chains per second of the CPU reference (1 thread, all cores) and of the Vulkan
// kernel (dispatch only, and end to end with upload and readback), side by side in one process.
// Each cell is the median of several runs after a warm-up (lavapipe compiles the kernel at its
// first dispatch). Prints a table and writes JSON.
#include <crowdik/compare.h>
#include <crowdik/scenarios.h>
#include <crowdik/vk.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <thread>
#include <vector>

using namespace crowdik;

namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

template <class F>
double SecondsOf(F&& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct Row {
  std::uint32_t chains, joints;
  double cpu_1, cpu_all, gpu_dispatch, gpu_end_to_end;  // chains per second
  bool matched;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"crowdik_bench: chains per second, CPU reference vs Vulkan kernel"};
  std::vector<std::uint32_t> sizes{1000, 10000, 100000, 1000000};
  std::vector<std::uint32_t> joint_counts{4, 8};
  int runs = 5;
  std::string json_path = "crowdik_bench.json";
  vk::ContextDesc device;
  bool plain = false;
  app.add_flag("--plain", plain, "Plain FABRIK chains (no pole, limit, orientation target or weight)");
  app.add_option("--sizes", sizes, "Batch sizes (chains)")->delimiter(',');
  app.add_option("--joints", joint_counts, "Joints per chain")->delimiter(',')->check(CLI::Range(2, CROWDIK_MAX_JOINTS));
  app.add_option("--runs", runs, "Runs per cell (the median is reported)")->check(CLI::Range(1, 101));
  app.add_option("--json", json_path, "Where to write the results");
  app.add_option("--device", device.device_name, "Use the device whose name contains this");
  CLI11_PARSE(app, argc, argv);

  vk::Error error;
  auto context = vk::Context::Create(device, error);
  std::unique_ptr<vk::ChainSolver> solver;
  if (!error) solver = vk::ChainSolver::Create(*context, {}, error);
  if (!error) error = solver->WarmUp();
  if (error) {
    std::fprintf(stderr, "crowdik_bench: %s\n", error.message.c_str());
    return 1;
  }
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::printf("device: %s (%s, %s); CPU: %u hardware threads; median of %d runs\n\n",
              context->device().name.c_str(), context->device().type.c_str(),
              context->driver().c_str(), cores, runs);
  std::printf("| chains | joints | CPU 1 thread | CPU %u threads | kernel dispatch | kernel end to end | end to end / CPU 1 | bit-identical |\n",
              cores);
  std::printf("|---:|---:|---:|---:|---:|---:|---:|:---:|\n");

  std::vector<Row> rows;
  for (const std::uint32_t joints : joint_counts)
    for (const std::uint32_t size : sizes) {
      RandomChainsDesc desc;
      desc.count = size;
      desc.seed = 2026u + size + joints;
      desc.min_joints = desc.max_joints = joints;
      desc.degenerate = false;
      desc.features = !plain;
      const ChainSet set = RandomChains(desc);
      std::vector<JointPose> cpu_poses(set.joints.size()), gpu_poses(set.joints.size());
      std::vector<ChainStatus> cpu_statuses(size), gpu_statuses(size);
      const ChainOutput cpu_out{cpu_poses, cpu_statuses}, gpu_out{gpu_poses, gpu_statuses};
      std::vector<double> cpu_1, cpu_all, dispatch, end_to_end;
      for (int r = 0; r < runs; ++r) {
        cpu_1.push_back(SecondsOf([&] { cpu::Solve(set.Batch(), cpu_out, 1); }));
        cpu_all.push_back(SecondsOf([&] { cpu::Solve(set.Batch(), cpu_out, cores); }));
        end_to_end.push_back(SecondsOf([&] { error = solver->Solve(set.Batch(), gpu_out); }));
        if (error) {
          std::fprintf(stderr, "crowdik_bench: %s\n", error.message.c_str());
          return 1;
        }
        dispatch.push_back(solver->last_timings().dispatch_ms * 1e-3);
      }
      const bool matched = CompareOutputs(set.Batch(), cpu_out, gpu_out).BitIdentical();
      const Row row{size, joints, size / Median(cpu_1), size / Median(cpu_all),
                    size / Median(dispatch), size / Median(end_to_end), matched};
      rows.push_back(row);
      std::printf("| %u | %u | %.3g | %.3g | %.3g | %.3g | %.2fx | %s |\n", row.chains, row.joints,
                  row.cpu_1, row.cpu_all, row.gpu_dispatch, row.gpu_end_to_end,
                  row.gpu_end_to_end / row.cpu_1, row.matched ? "yes" : "no");
      std::fflush(stdout);
    }
  std::printf("\nunits: chains per second\n");

  nlohmann::json out;
  out["device"] = {{"name", context->device().name},
                   {"type", context->device().type},
                   {"driver", context->driver()}};
  out["cpu_threads"] = cores;
  out["runs"] = runs;
  out["unit"] = "chains per second (median)";
  for (const Row& r : rows)
    out["rows"].push_back({{"chains", r.chains},
                           {"joints", r.joints},
                           {"cpu_1_thread", r.cpu_1},
                           {"cpu_all_threads", r.cpu_all},
                           {"kernel_dispatch", r.gpu_dispatch},
                           {"kernel_end_to_end", r.gpu_end_to_end},
                           {"bit_identical", r.matched}});
  std::ofstream(json_path) << out.dump(2) << '\n';
  std::printf("wrote %s\n", json_path.c_str());
  // On lavapipe the kernel must agree with the CPU reference bit for bit (docs/ALGORITHM.md).
  const bool all_matched = std::all_of(rows.begin(), rows.end(), [](const Row& r) { return r.matched; });
  return all_matched || !context->is_lavapipe() ? 0 : 2;
}
