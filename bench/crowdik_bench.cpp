// crowdik_bench: throughput of the CPU reference (1 thread, all cores) and of the Vulkan kernels
// (dispatch only, and end to end with upload and readback), side by side in one process, for
// chains and for whole humanoids. Each cell is the median of several runs after a warm-up
// (lavapipe compiles a kernel at its first dispatch). Prints tables, writes JSON and a log-log
// plot of humanoids per second against crowd size.
#include <crowdik/terrains.h>
#include <crowdik/vk.h>

#include <crowdik/write_file.h>
#include "font_caches.h"
#include "plot.h"
#include "rows.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <thread>
#include <vector>

using namespace crowdik;
using namespace crowdik::bench;

namespace {

void AddOptions(CLI::App& app, Options& o) {
  app.add_flag("--plain", o.plain,
               "Plain FABRIK chains (no pole, limit, orientation target or weight)");
  app.add_option("--sizes", o.sizes, "Chain batch sizes")
      ->delimiter(',')
      ->check(CLI::Range(1u, 100000000u));
  app.add_flag("--no-chains", o.no_chains, "Skip the chain rows");
  app.add_flag("--no-humanoids", o.no_humanoids, "Skip the humanoid rows");
  app.add_option("--joints", o.joint_counts, "Joints per chain")
      ->delimiter(',')
      ->check(CLI::Range(2, CROWDIK_MAX_JOINTS));
  app.add_option("--humanoids", o.humanoid_sizes, "Crowd sizes")
      ->delimiter(',')
      ->check(CLI::Range(1u, 100000000u));
  app.add_option("--reaching", o.reaching_sizes,
                 "Crowd sizes with both hands reaching for a target")
      ->delimiter(',')
      ->check(CLI::Range(1u, 100000000u));
  app.add_option("--runs", o.runs,
                 "Runs per cell (the median is reported; 3 at most past 100k, 3x up to 10k)")
      ->check(CLI::Range(1, 101));
  app.add_option("--json", o.json_path, "Where to write the results");
  app.add_option("--plot", o.plot_path, "Where to write the humanoid plot (PNG)");
  app.add_option("--device", o.device.device_name, "Use the device whose name contains this");
}

Error CreateSolvers(const Options& o, const Rig& rig, const Terrain& terrain, Solvers& s) {
  Error error = vk::Context::Create(o.device, s.context);
  // The chain rows run the kernels built for their shapes (every effector of each joint count
  // up to CROWDIK_MAX_SHAPE_JOINTS), and the generic kernel beside them.
  for (const std::uint32_t joints : o.sizes.empty() ? std::vector<std::uint32_t>{} : o.joint_counts)
    for (std::uint32_t effector = 1; joints <= CROWDIK_MAX_SHAPE_JOINTS && effector < joints;
         ++effector)
      s.shaped_desc.shapes.push_back({joints, effector});
  if (!error) error = vk::ChainSolver::Create(*s.context, s.shaped_desc, s.chain);
  if (!error) error = vk::ChainSolver::Create(*s.context, {}, s.generic_chain);
  if (!error) error = vk::HumanoidSolver::Create(*s.context, rig, terrain, {}, s.humanoid);
  if (!error) error = vk::HumanoidSolver::Create(*s.context, rig, terrain, {}, s.humanoid_in_place);
  return error;
}

void PrintHeader(const Solvers& s, unsigned cores, int runs) {
  std::printf(
      "device: %s (%s, %s); CPU: %u hardware threads; median of %d runs (3x up to "
      "10,000, 3 past 100,000)\n",
      s.context->device().name.c_str(), s.context->device().type.c_str(),
      s.context->driver().c_str(), cores, runs);
  // Its pipeline is built for the rig at creation, the compile included: no row pays for it.
  std::printf("humanoid kernel built for the default rig in %.0f ms\n", s.humanoid->creation_ms());
  std::printf("humanoid kernel in place: up to %zu humanoids (one chunk)\n",
              s.humanoid_in_place->max_mapped_humanoids());
  std::printf("chain kernels built for %zu shapes in %.0f ms\n", s.shaped_desc.shapes.size(),
              s.chain->creation_ms());
}

nlohmann::json ResultsJson(const Solvers& s, unsigned cores, int runs,
                           const std::vector<Row>& rows) {
  nlohmann::json out;
  out["device"] = {{"name", s.context->device().name},
                   {"type", s.context->device().type},
                   {"driver", s.context->driver()}};
  out["cpu_threads"] = cores;
  out["humanoid_kernel_creation_ms"] = s.humanoid->creation_ms();
  out["chain_kernel_creation_ms"] = s.chain->creation_ms();
  out["chain_kernel_shapes"] = s.shaped_desc.shapes.size();
  out["runs"] = runs;
  out["unit"] = "items per second (median of runs), and seconds per batch";
  for (const Row& r : rows) {
    out["rows"].push_back({{"kind", r.kind},
                           {"count", r.count},
                           {"joints", r.joints},
                           {"cpu_1_thread_per_s", r.count / r.cpu_1},
                           {"cpu_all_threads_per_s", r.count / r.cpu_all},
                           {"kernel_dispatch_per_s", r.count / r.dispatch},
                           {"kernel_end_to_end_per_s", r.count / r.end_to_end},
                           {"cpu_1_thread_s", r.cpu_1},
                           {"cpu_all_threads_s", r.cpu_all},
                           {"kernel_dispatch_s", r.dispatch},
                           {"kernel_end_to_end_s", r.end_to_end},
                           {"bit_identical", r.matched}});
    if (r.kind == "chains")
      out["rows"].back()["generic_kernel_end_to_end_per_s"] = r.count / r.generic_end_to_end;
    if (r.in_place > 0.0) {
      out["rows"].back()["kernel_in_place_per_s"] = r.count / r.in_place;
      out["rows"].back()["kernel_in_place_s"] = r.in_place;
    }
  }
  return out;
}

// Writes the results as JSON to `path`. Returns false (with the message printed) when it cannot.
bool WriteJson(const std::string& path, const nlohmann::json& out) {
  if (const Error written = WriteBytes(path, out.dump(2) + "\n")) {
    std::fprintf(stderr, "crowdik_bench: %s\n", written.message.c_str());
    return false;
  }
  std::printf("\nwrote %s\n", path.c_str());
  return true;
}

// Plots the walk's rows (humanoids per second against crowd size), when there are any. Returns
// false (with the message printed) when the plot cannot be written.
bool WritePlot(const std::string& path, const std::string& device_name, unsigned cores,
               const std::vector<Row>& rows) {
  std::vector<bench::Series> series{{"CPU 1 thread", {}},
                                    {"CPU " + std::to_string(cores) + " threads", {}},
                                    {"kernel dispatch", {}},
                                    {"end to end, copied", {}},
                                    {"end to end, in place", {}}};
  for (const Row& r : rows) {
    if (r.kind != "humanoids") continue;
    const double n = r.count;
    series[0].points.push_back({n, n / r.cpu_1});
    series[1].points.push_back({n, n / r.cpu_all});
    series[2].points.push_back({n, n / r.dispatch});
    series[3].points.push_back({n, n / r.end_to_end});
    if (r.in_place > 0.0) series[4].points.push_back({n, n / r.in_place});
  }
  if (series[0].points.empty()) return true;
  const std::string title = "Humanoids per second, full solve: " + device_name;
  if (const Error e = bench::WriteLogLogPlot(path, title, "humanoids in the frame",
                                             "humanoids per second", series)) {
    std::fprintf(stderr, "crowdik_bench: %s\n", e.message.c_str());
    return false;
  }
  std::printf("wrote %s\n", path.c_str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const FontCaches font_caches;
  CLI::App app{"crowdik_bench: chains and humanoids per second, CPU reference vs Vulkan kernel"};
  Options o;
  AddOptions(app, o);
  CLI11_PARSE(app, argc, argv);
  if (o.no_chains) o.sizes.clear();
  if (o.no_humanoids) o.humanoid_sizes.clear(), o.reaching_sizes.clear();

  // Declared before the solvers, to outlive them: the humanoid solver takes batches on this
  // terrain object (vk::HumanoidSolver::SetTerrain).
  const Rig& rig = DefaultHumanoidRig();
  const Terrain terrain = CourseTerrain();
  Solvers s;
  if (const Error error = CreateSolvers(o, rig, terrain, s)) {
    std::fprintf(stderr, "crowdik_bench: %s\n", error.message.c_str());
    return 1;
  }
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  PrintHeader(s, cores, o.runs);
  std::vector<Row> rows;
  if (!ChainRows(o, s, cores, rows) || !HumanoidRows(o, s, rig, terrain, cores, rows)) return 1;
  if (!WriteJson(o.json_path, ResultsJson(s, cores, o.runs, rows))) return 1;
  if (!WritePlot(o.plot_path, s.context->device().name, cores, rows)) return 1;
  // On lavapipe the kernels must agree with the CPU reference bit for bit (docs/ALGORITHM.md).
  const bool all_matched =
      std::all_of(rows.begin(), rows.end(), [](const Row& r) { return r.matched; });
  return all_matched || !s.context->is_lavapipe() ? 0 : 2;
}
