// crowdik_bench: throughput of the CPU reference (1 thread, all cores) and of the Vulkan kernels
// (dispatch only, and end to end with upload and readback), side by side in one process, for
// chains and for whole humanoids. Each cell is the median of several runs after a warm-up
// (lavapipe compiles a kernel at its first dispatch). Prints tables, writes JSON and a log-log
// plot of humanoids per second against crowd size.
#include <crowdik/compare.h>
#include <crowdik/crowd.h>
#include <crowdik/scenarios.h>
#include <crowdik/vk.h>

#include "../tools/write_whole.h"
#include "plot.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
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

// Median seconds per run of each way to solve one batch.
struct Timing {
  std::vector<double> cpu_1, cpu_all, dispatch, end_to_end;
};

struct Row {
  std::string kind;  // "chains" or "humanoids"
  std::uint32_t count, joints;
  double cpu_1, cpu_all, dispatch, end_to_end;  // seconds per batch (median)
  bool matched;
  double generic_end_to_end = 0.0;  // chains: the generic chain kernel, end to end
};

void PrintRow(const Row& r) {
  const double n = r.count;
  if (r.kind == "chains")
    std::printf("| %u | %u | %.3g | %.3g | %.3g | %.3g | %.3g | %.2fx | %.2fx | %s |\n", r.count,
                r.joints, n / r.cpu_1, n / r.cpu_all, n / r.generic_end_to_end, n / r.dispatch,
                n / r.end_to_end, r.cpu_1 / r.end_to_end, r.cpu_all / r.end_to_end,
                r.matched ? "yes" : "no");
  else
    std::printf("| %u | %.3g (%.3g ms) | %.3g (%.3g ms) | %.3g (%.3g ms) | %.3g (%.3g ms) | %.2fx | %.2fx | %s |\n",
                r.count, n / r.cpu_1, r.cpu_1 * 1e3, n / r.cpu_all, r.cpu_all * 1e3,
                n / r.dispatch, r.dispatch * 1e3, n / r.end_to_end, r.end_to_end * 1e3,
                r.cpu_1 / r.end_to_end, r.cpu_all / r.end_to_end, r.matched ? "yes" : "no");
  std::fflush(stdout);
}

// Runs `runs` rounds of the four ways, each on the batch prepare(round) makes (untimed);
// returns false (with the message printed) on a Vulkan error.
template <class Prepare, class Cpu, class Gpu>
bool Measure(int runs, unsigned cores, Timing& t, const Prepare& prepare, const Cpu& cpu, const Gpu& gpu) {
  for (int r = 0; r < runs; ++r) {
    prepare(r);
    t.cpu_1.push_back(SecondsOf([&] { cpu(1u); }));
    t.cpu_all.push_back(SecondsOf([&] { cpu(cores); }));
    Error error;
    double dispatch_s = 0.0;
    t.end_to_end.push_back(SecondsOf([&] { error = gpu(dispatch_s); }));
    if (error) {
      std::fprintf(stderr, "crowdik_bench: %s\n", error.message.c_str());
      return false;
    }
    t.dispatch.push_back(dispatch_s);
  }
  return true;
}

template <class T>
bool SameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// Both hands of every humanoid reach for a target 0.3 m above where the walk puts them, IK
// weight 1: the humanoid solver then runs its full pipeline, the arms' FABRIK included (a walk
// whose arms weigh 0 runs the pipeline without it: vk::HumanoidSolver).
void ReachWithArms(const Rig& rig, std::vector<HumanoidTarget>& targets) {
  const std::size_t chains = rig.chains.size();
  for (std::size_t k = 0; k < targets.size(); ++k)
    if (rig.chains[k % chains].role == CROWDIK_ROLE_ARM) {
      targets[k].position_ws.y += 0.3f;
      targets[k].weight = 1.0f;
    }
}

// One humanoid row: `size` walkers on the course, round r solving frame 60 + r of the walk (the
// humanoid solver orders each frame by the one before, so a round must not repeat the frame it
// last solved). Returns false (with the message printed) on a Vulkan error.
bool HumanoidRow(vk::HumanoidSolver& solver, const Rig& rig, const Terrain& terrain, std::uint32_t size,
                 bool reaching, int runs, unsigned cores, Row& row) {
  CrowdDesc crowd_desc;
  crowd_desc.count = size;
  crowd_desc.seed = 7;
  const std::vector<Walker> walkers = MakeCrowd(crowd_desc);
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
  const std::vector<GroundState> states(size, GroundState{});
  const auto frame = [&](int r) {  // resizes nothing after the first call: `batch` stays valid
    AnimateCrowd(rig, terrain, walkers, 1.0f + static_cast<float>(r) / 60.0f, 1.0f / 60.0f,
                 humanoids, locals, targets);
    if (reaching) ReachWithArms(rig, targets);
  };
  frame(0);
  const HumanoidBatch batch{&rig, &terrain, humanoids, locals, targets, states};
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  std::vector<JointPose> cpu_poses(size * joints), gpu_poses(size * joints);
  std::vector<ChainStatus> cpu_chains(size * chains), gpu_chains(size * chains);
  std::vector<HumanoidStatus> cpu_status(size), gpu_status(size);
  const HumanoidOutput cpu_out{cpu_poses, cpu_chains, cpu_status};
  const HumanoidOutput gpu_out{gpu_poses, gpu_chains, gpu_status};
  Timing t;
  if (!Measure(runs, cores, t, frame,
               [&](unsigned threads) { cpu::SolveHumanoids(batch, cpu_out, threads); },
               [&](double& dispatch_s) {
                 Error e = solver.Solve(batch, gpu_out);
                 dispatch_s = solver.last_timings().dispatch_ms * 1e-3;
                 return e;
               }))
    return false;
  const bool matched = SameBytes(cpu_poses, gpu_poses) && SameBytes(cpu_chains, gpu_chains) &&
                       SameBytes(cpu_status, gpu_status);
  row = {reaching ? "humanoids reaching" : "humanoids", size, static_cast<std::uint32_t>(joints), Median(t.cpu_1),
         Median(t.cpu_all), Median(t.dispatch), Median(t.end_to_end), matched};
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"crowdik_bench: chains and humanoids per second, CPU reference vs Vulkan kernel"};
  std::vector<std::uint32_t> sizes{1000, 10000, 100000, 1000000};
  std::vector<std::uint32_t> joint_counts{4, 8};
  // The seed paper's crowd sizes, then crowds.
  std::vector<std::uint32_t> humanoid_sizes{1, 50, 100, 150, 200, 1000, 10000, 100000, 1000000};
  std::vector<std::uint32_t> reaching_sizes{10000, 100000};
  int runs = 5;
  std::string json_path = "crowdik_bench.json";
  std::string plot_path = "crowdik_bench.png";
  vk::ContextDesc device;
  bool plain = false;
  app.add_flag("--plain", plain, "Plain FABRIK chains (no pole, limit, orientation target or weight)");
  bool no_chains = false, no_humanoids = false;
  app.add_option("--sizes", sizes, "Chain batch sizes")->delimiter(',')->check(CLI::Range(1u, 100000000u));
  app.add_flag("--no-chains", no_chains, "Skip the chain rows");
  app.add_flag("--no-humanoids", no_humanoids, "Skip the humanoid rows");
  app.add_option("--joints", joint_counts, "Joints per chain")->delimiter(',')->check(CLI::Range(2, CROWDIK_MAX_JOINTS));
  app.add_option("--humanoids", humanoid_sizes, "Crowd sizes")->delimiter(',')->check(CLI::Range(1u, 100000000u));
  app.add_option("--reaching", reaching_sizes, "Crowd sizes with both hands reaching for a target")
      ->delimiter(',')->check(CLI::Range(1u, 100000000u));
  app.add_option("--runs", runs, "Runs per cell (the median is reported; 3 at most past 100k)")->check(CLI::Range(1, 101));
  app.add_option("--json", json_path, "Where to write the results");
  app.add_option("--plot", plot_path, "Where to write the humanoid plot (PNG)");
  app.add_option("--device", device.device_name, "Use the device whose name contains this");
  CLI11_PARSE(app, argc, argv);
  if (no_chains) sizes.clear();
  if (no_humanoids) humanoid_sizes.clear(), reaching_sizes.clear();

  std::unique_ptr<vk::Context> context;
  Error error = vk::Context::Create(device, context);
  // The chain rows run the kernels built for their shapes (every effector of each joint count
  // up to CROWDIK_MAX_SHAPE_JOINTS), and the generic kernel beside them.
  vk::ChainSolverDesc shaped_desc;
  for (const std::uint32_t joints : sizes.empty() ? std::vector<std::uint32_t>{} : joint_counts)
    for (std::uint32_t effector = 1; joints <= CROWDIK_MAX_SHAPE_JOINTS && effector < joints; ++effector)
      shaped_desc.shapes.push_back({joints, effector});
  std::unique_ptr<vk::ChainSolver> chain_solver, generic_chain_solver;
  std::unique_ptr<vk::HumanoidSolver> humanoid_solver;
  if (!error) error = vk::ChainSolver::Create(*context, shaped_desc, chain_solver);
  if (!error) error = vk::ChainSolver::Create(*context, {}, generic_chain_solver);
  if (!error) error = vk::HumanoidSolver::Create(*context, DefaultHumanoidRig(), {}, humanoid_solver);
  if (error) {
    std::fprintf(stderr, "crowdik_bench: %s\n", error.message.c_str());
    return 1;
  }
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::printf("device: %s (%s, %s); CPU: %u hardware threads; median of %d runs\n",
              context->device().name.c_str(), context->device().type.c_str(),
              context->driver().c_str(), cores, runs);
  // Its pipeline is built for the rig at creation, the compile included: no row pays for it.
  std::printf("humanoid kernel built for the default rig in %.0f ms\n", humanoid_solver->creation_ms());
  std::printf("chain kernels built for %zu shapes in %.0f ms\n", shaped_desc.shapes.size(),
              chain_solver->creation_ms());
  auto runs_for = [&](std::uint32_t n) { return n > 100000 ? std::min(runs, 3) : runs; };
  std::vector<Row> rows;

  if (!sizes.empty() && !joint_counts.empty()) {
    std::printf("\nChains per second (%s):\n\n", plain ? "plain FABRIK" : "full feature mix");
    std::printf("| chains | joints | CPU 1 thread | CPU %u threads | generic kernel end to end | kernel dispatch | kernel end to end | end to end / CPU 1 | end to end / CPU %u | bit-identical |\n",
                cores, cores);
    std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---:|\n");
  }
  for (const std::uint32_t joints : sizes.empty() ? std::vector<std::uint32_t>{} : joint_counts)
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
      Timing t;
      if (!Measure(runs_for(size), cores, t, [](int) {},
                   [&](unsigned threads) { cpu::Solve(set.Batch(), cpu_out, threads); },
                   [&](double& dispatch_s) {
                     Error e = chain_solver->Solve(set.Batch(), gpu_out);
                     dispatch_s = chain_solver->last_timings().dispatch_ms * 1e-3;
                     return e;
                   }))
        return 1;
      const bool shaped_matched = CompareOutputs(set.Batch(), cpu_out, gpu_out).BitIdentical();
      std::vector<double> generic;
      for (int r = 0; r < runs_for(size); ++r) {
        Error e;
        generic.push_back(SecondsOf([&] { e = generic_chain_solver->Solve(set.Batch(), gpu_out); }));
        if (e) {
          std::fprintf(stderr, "crowdik_bench: %s\n", e.message.c_str());
          return 1;
        }
      }
      rows.push_back({"chains", size, joints, Median(t.cpu_1), Median(t.cpu_all),
                      Median(t.dispatch), Median(t.end_to_end),
                      shaped_matched && CompareOutputs(set.Batch(), cpu_out, gpu_out).BitIdentical(),
                      Median(generic)});
      PrintRow(rows.back());
    }

  Rig rig = DefaultHumanoidRig();
  const Terrain terrain = CourseTerrain();
  terrain.Apply(rig.info);
  if (Error e = humanoid_solver->SetTerrain(terrain)) {
    std::fprintf(stderr, "crowdik_bench: %s\n", e.message.c_str());
    return 1;
  }
  for (const bool reaching : {false, true}) {
    const std::vector<std::uint32_t>& crowd_sizes = reaching ? reaching_sizes : humanoid_sizes;
    if (crowd_sizes.empty()) continue;
    std::printf(reaching ? "\nThe same with both hands reaching for a target 0.3 m above the walk's, IK\n"
                           "weight 1 (every humanoid on the full pipeline, both arms solved):\n\n"
                         : "\nHumanoids per second (and time per frame): one frame of a crowd walking the\n"
                           "stairs-and-slopes course, full solve (FK, grounding, 2 legs, spine; the arms\n"
                           "where the walk swings them, IK weight 0):\n\n");
    std::printf("| humanoids | CPU 1 thread | CPU %u threads | kernel dispatch | kernel end to end | end to end / CPU 1 | end to end / CPU %u | bit-identical |\n",
                cores, cores);
    std::printf("|---:|---:|---:|---:|---:|---:|---:|:---:|\n");
    for (const std::uint32_t size : crowd_sizes) {
      rows.push_back({});
      if (!HumanoidRow(*humanoid_solver, rig, terrain, size, reaching, runs_for(size), cores, rows.back()))
        return 1;
      PrintRow(rows.back());
    }
  }

  nlohmann::json out;
  out["device"] = {{"name", context->device().name},
                   {"type", context->device().type},
                   {"driver", context->driver()}};
  out["cpu_threads"] = cores;
  out["humanoid_kernel_creation_ms"] = humanoid_solver->creation_ms();
  out["chain_kernel_creation_ms"] = chain_solver->creation_ms();
  out["chain_kernel_shapes"] = shaped_desc.shapes.size();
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
  }
  const std::string written = WriteWhole(json_path, [&](const std::string& to) {
    std::ofstream file(to);
    file << out.dump(2) << '\n';
    file.close();
    return file ? std::string() : "cannot write " + to;
  });
  if (!written.empty()) {
    std::fprintf(stderr, "crowdik_bench: %s\n", written.c_str());
    return 1;
  }
  std::printf("\nwrote %s\n", json_path.c_str());
  std::vector<bench::Series> series{{"CPU 1 thread", {}}, {"CPU " + std::to_string(cores) + " threads", {}},
                                    {"kernel dispatch", {}}, {"kernel end to end", {}}};
  for (const Row& r : rows) {
    if (r.kind != "humanoids") continue;
    const double n = r.count;
    series[0].points.push_back({n, n / r.cpu_1});
    series[1].points.push_back({n, n / r.cpu_all});
    series[2].points.push_back({n, n / r.dispatch});
    series[3].points.push_back({n, n / r.end_to_end});
  }
  if (!series[0].points.empty()) {
    const std::string title = "Humanoids per second, full solve: " + context->device().name;
    if (std::string e = bench::WriteLogLogPlot(plot_path, title, "humanoids in the frame",
                                               "humanoids per second", series);
        !e.empty()) {
      std::fprintf(stderr, "crowdik_bench: %s\n", e.c_str());
      return 1;
    }
    std::printf("wrote %s\n", plot_path.c_str());
  }
  // On lavapipe the kernels must agree with the CPU reference bit for bit (docs/ALGORITHM.md).
  const bool all_matched = std::all_of(rows.begin(), rows.end(), [](const Row& r) { return r.matched; });
  return all_matched || !context->is_lavapipe() ? 0 : 2;
}
