// crowdik_bench: throughput of the CPU reference (1 thread, all cores) and of the Vulkan kernels
// (dispatch only, and end to end with upload and readback), side by side in one process, for
// chains and for whole humanoids. Each cell is the median of several runs after a warm-up
// (lavapipe compiles a kernel at its first dispatch). Prints tables, writes JSON and a log-log
// plot of humanoids per second against crowd size.
#include <crowdik/compare.h>
#include <crowdik/crowd.h>
#include <crowdik/humanoid_solver.h>
#include <crowdik/scenarios.h>
#include <crowdik/vk.h>

#include <crowdik/write_file.h>
#include "font_caches.h"
#include "plot.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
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
  std::vector<double> cpu_1, cpu_all, dispatch, end_to_end, in_place;
};

struct Row {
  std::string kind;  // "chains" or "humanoids"
  std::uint32_t count, joints;
  double cpu_1, cpu_all, dispatch, end_to_end;  // seconds per batch (median)
  bool matched;
  double generic_end_to_end = 0.0;  // chains: the generic chain kernel, end to end
  // Humanoids: the kernel in place (written into its mapped inputs, read from its records); 0
  // when the crowd is larger than one chunk, which is all it takes.
  double in_place = 0.0;
};

void PrintRow(const Row& r) {
  const double n = r.count;
  if (r.kind == "chains")
    std::printf("| %u | %u | %.3g | %.3g | %.3g | %.3g | %.3g | %.2fx | %.2fx | %s |\n", r.count,
                r.joints, n / r.cpu_1, n / r.cpu_all, n / r.generic_end_to_end, n / r.dispatch,
                n / r.end_to_end, r.cpu_1 / r.end_to_end, r.cpu_all / r.end_to_end,
                r.matched ? "yes" : "no");
  else {
    std::printf("| %u | %.3g (%.3g ms) | %.3g (%.3g ms) | %.3g (%.3g ms) | %.3g (%.3g ms) | ",
                r.count, n / r.cpu_1, r.cpu_1 * 1e3, n / r.cpu_all, r.cpu_all * 1e3, n / r.dispatch,
                r.dispatch * 1e3, n / r.end_to_end, r.end_to_end * 1e3);
    if (r.in_place > 0.0)
      std::printf("%.3g (%.3g ms) | %.2fx | %.2fx | ", n / r.in_place, r.in_place * 1e3,
                  r.cpu_1 / r.in_place, r.cpu_all / r.in_place);
    else
      std::printf("- | - | - | ");
    std::printf("%.2fx | %s |\n", r.cpu_all / r.end_to_end, r.matched ? "yes" : "no");
  }
  std::fflush(stdout);
}

// Runs `runs` rounds of the ways to solve, each on the batch prepare(round) makes (untimed):
// the CPU reference on 1 thread and on all cores, the kernel end to end (and its dispatch),
// and, where there is one (in_place returns false when there is none), the kernel in place.
// Returns false (with the message printed) on a Vulkan error.
template <class Prepare, class Cpu, class Gpu, class InPlace>
bool Measure(int runs, unsigned cores, Timing& t, const Prepare& prepare, const Cpu& cpu,
             const Gpu& gpu, const InPlace& in_place) {
  for (int r = 0; r < runs; ++r) {
    prepare(r);
    Error error, cpu_error;
    t.cpu_1.push_back(SecondsOf([&] { error = cpu(1u); }));
    t.cpu_all.push_back(SecondsOf([&] { cpu_error = cpu(cores); }));
    if (!error) error = cpu_error;
    double dispatch_s = 0.0, in_place_s = 0.0;
    if (!error) t.end_to_end.push_back(SecondsOf([&] { error = gpu(dispatch_s); }));
    if (!error && in_place(in_place_s, error)) t.in_place.push_back(in_place_s);
    if (error) {
      std::fprintf(stderr, "crowdik_bench: %s\n", error.message.c_str());
      return false;
    }
    t.dispatch.push_back(dispatch_s);
  }
  return true;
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
// last solved). The kernel runs twice a round, end to end (`solver`: the batch copied in, the
// results copied out into arrays) and in place (`in_place`, a solver of its own with its own
// order: the frame written into its mapped inputs, untimed as the animation that would write
// it there, and the results read from its records), when the crowd fits one chunk. Returns
// false (with the message printed) on a Vulkan error.
bool HumanoidRow(vk::HumanoidSolver& solver, vk::HumanoidSolver& in_place, const Rig& rig,
                 const Terrain& terrain, std::uint32_t size, bool reaching, int runs,
                 unsigned cores, Row& row) {
  CrowdDesc crowd_desc;
  crowd_desc.count = size;
  crowd_desc.seed = 7;
  const std::vector<Walker> walkers = MakeCrowd(crowd_desc);
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
  const std::vector<GroundState> states(size, GroundState{});
  vk::MappedHumanoids mapped;
  const bool fits = size <= in_place.max_mapped_humanoids();
  const auto frame = [&](int r) {  // resizes nothing after the first call: `batch` stays valid
    AnimateCrowd(rig, terrain, walkers, 1.0f + static_cast<float>(r) / 60.0f, 1.0f / 60.0f,
                 humanoids, locals, targets);
    if (reaching) ReachWithArms(rig, targets);
    if (!fits) return;
    std::copy(humanoids.begin(), humanoids.end(), mapped.humanoids.begin());
    std::copy(locals.begin(), locals.end(), mapped.locals.begin());
    std::copy(targets.begin(), targets.end(), mapped.targets.begin());
    std::copy(states.begin(), states.end(), mapped.states.begin());
  };
  if (fits) {
    if (Error e = in_place.MapHumanoids(size, mapped)) {
      std::fprintf(stderr, "crowdik_bench: %s\n", e.message.c_str());
      return false;
    }
  }
  frame(0);
  const HumanoidBatch batch{&rig, &terrain, humanoids, locals, targets, states};
  const HumanoidBatch mapped_batch{&rig,          &terrain,       mapped.humanoids,
                                   mapped.locals, mapped.targets, mapped.states};
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  std::vector<JointPose> cpu_poses(size * joints), gpu_poses(size * joints);
  std::vector<ChainStatus> cpu_chains(size * chains), gpu_chains(size * chains);
  std::vector<HumanoidStatus> cpu_status(size), gpu_status(size);
  const HumanoidOutput cpu_out{cpu_poses, cpu_chains, cpu_status};
  const HumanoidOutput gpu_out{gpu_poses, gpu_chains, gpu_status};
  vk::HumanoidRecords records;
  Timing t;
  if (!Measure(
          runs, cores, t, frame,
          [&](unsigned threads) { return cpu::SolveHumanoids(batch, cpu_out, threads); },
          [&](double& dispatch_s) {
            Error e = solver.Solve(batch, gpu_out);
            dispatch_s = solver.last_timings().dispatch_ms * 1e-3;
            return e;
          },
          [&](double& seconds, Error& e) {
            if (fits) seconds = SecondsOf([&] { e = in_place.Solve(mapped_batch, records); });
            return fits;
          }))
    return false;
  bool matched = HumanoidsDiffering(rig, cpu_out, gpu_out, size) == 0;
  if (fits) {  // the records of the last frame, against the CPU reference's
    for (std::size_t h = 0; h < size; ++h) {
      std::ranges::copy(records.poses(h), gpu_poses.begin() + h * joints);
      std::ranges::copy(records.chain_statuses(h), gpu_chains.begin() + h * chains);
      gpu_status[h] = records.status(h);
    }
    matched = matched && HumanoidsDiffering(rig, cpu_out, gpu_out, size) == 0;
  }
  row = {reaching ? "humanoids reaching" : "humanoids",
         size,
         static_cast<std::uint32_t>(joints),
         Median(t.cpu_1),
         Median(t.cpu_all),
         Median(t.dispatch),
         Median(t.end_to_end),
         matched};
  if (fits) row.in_place = Median(t.in_place);
  return true;
}

struct Options {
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
  bool no_chains = false, no_humanoids = false;

  // Runs per cell for a batch of n: 3 at most past 100k; three times as many up to 10k, whose
  // runs last a few milliseconds each and are the ones a burst of the VM's load can take whole.
  int RunsFor(std::uint32_t n) const {
    return n > 100000 ? std::min(runs, 3) : n <= 10000 ? 3 * runs : runs;
  }
};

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

// The device and the kernels the rows run.
struct Solvers {
  std::unique_ptr<vk::Context> context;
  vk::ChainSolverDesc shaped_desc;
  std::unique_ptr<vk::ChainSolver> chain, generic_chain;
  std::unique_ptr<vk::HumanoidSolver> humanoid, humanoid_in_place;
};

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

// One chain row: `size` random chains of `joints` joints, timed on the kernels built for their
// shape, the generic kernel timed end to end beside them; both must match the CPU reference.
// Returns false (with the message printed) on a Vulkan error.
bool ChainRow(const Solvers& s, bool plain, std::uint32_t size, std::uint32_t joints, int runs,
              unsigned cores, Row& row) {
  RandomChainsDesc desc;
  desc.count = size;
  desc.seed = 2026u + size + joints;
  desc.min_joints = desc.max_joints = joints;
  desc.degenerate = false;
  desc.features = !plain;
  ChainSet set = RandomChains(desc);
  // Round r is a frame of the same chains: every target 1 cm further along its own direction
  // than in the round before (the chain solver orders each batch by the last one's iterations,
  // so a round must not repeat the batch it last solved).
  const std::vector<Chain> first_frame = set.chains;
  const auto frame = [&](int r) {
    for (std::size_t k = 0; k < set.chains.size(); ++k) {
      const float angle = static_cast<float>(k);
      set.chains[k].target_position_ws =
          first_frame[k].target_position_ws +
          0.01f * static_cast<float>(r) * glm::vec3(std::sin(angle), 0.0f, std::cos(angle));
    }
  };
  std::vector<JointPose> cpu_poses(set.joints.size()), gpu_poses(set.joints.size());
  std::vector<ChainStatus> cpu_statuses(size), gpu_statuses(size);
  const ChainOutput cpu_out{cpu_poses, cpu_statuses}, gpu_out{gpu_poses, gpu_statuses};
  Timing t;
  if (!Measure(
          runs, cores, t, frame,
          [&](unsigned threads) { return cpu::Solve(set.Batch(), cpu_out, threads); },
          [&](double& dispatch_s) {
            Error e = s.chain->Solve(set.Batch(), gpu_out);
            dispatch_s = s.chain->last_timings().dispatch_ms * 1e-3;
            return e;
          },
          [](double&, Error&) { return false; }))
    return false;
  const bool shaped_matched = CompareOutputs(set.Batch(), cpu_out, gpu_out).BitIdentical();
  std::vector<double> generic;
  for (int r = 0; r < runs; ++r) {
    frame(runs + r);  // frames the generic kernel's solver has not solved either
    Error e;
    generic.push_back(SecondsOf([&] { e = s.generic_chain->Solve(set.Batch(), gpu_out); }));
    if (e) {
      std::fprintf(stderr, "crowdik_bench: %s\n", e.message.c_str());
      return false;
    }
  }
  if (Error e = cpu::Solve(set.Batch(), cpu_out, cores)) {  // the generic kernel's last frame
    std::fprintf(stderr, "crowdik_bench: %s\n", e.message.c_str());
    return false;
  }
  row = {"chains",
         size,
         joints,
         Median(t.cpu_1),
         Median(t.cpu_all),
         Median(t.dispatch),
         Median(t.end_to_end),
         shaped_matched && CompareOutputs(set.Batch(), cpu_out, gpu_out).BitIdentical(),
         Median(generic)};
  return true;
}

// The chain table: a row per joint count and batch size. Returns false on a Vulkan error.
bool ChainRows(const Options& o, const Solvers& s, unsigned cores, std::vector<Row>& rows) {
  if (o.sizes.empty() || o.joint_counts.empty()) return true;
  std::printf("\nChains per second (%s):\n\n", o.plain ? "plain FABRIK" : "full feature mix");
  std::printf(
      "| chains | joints | CPU 1 thread | CPU %u threads | generic kernel end to end | kernel "
      "dispatch | kernel end to end | end to end / CPU 1 | end to end / CPU %u | bit-identical |\n",
      cores, cores);
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---:|\n");
  for (const std::uint32_t joints : o.joint_counts)
    for (const std::uint32_t size : o.sizes) {
      rows.push_back({});
      if (!ChainRow(s, o.plain, size, joints, o.RunsFor(size), cores, rows.back())) return false;
      PrintRow(rows.back());
    }
  return true;
}

// The two humanoid tables: the walk, then the walk with both hands reaching. Returns false on a
// Vulkan error.
bool HumanoidRows(const Options& o, const Solvers& s, const Rig& rig, const Terrain& terrain,
                  unsigned cores, std::vector<Row>& rows) {
  for (const bool reaching : {false, true}) {
    const std::vector<std::uint32_t>& crowd_sizes = reaching ? o.reaching_sizes : o.humanoid_sizes;
    if (crowd_sizes.empty()) continue;
    std::printf(
        reaching ? "\nThe same with both hands reaching for a target 0.3 m above the walk's, IK\n"
                   "weight 1 (every humanoid on the full pipeline, both arms solved):\n\n"
                 : "\nHumanoids per second (and time per frame): one frame of a crowd walking the\n"
                   "stairs-and-slopes course, full solve (FK, grounding, 2 legs, spine; the arms\n"
                   "where the walk swings them, IK weight 0):\n\n");
    std::printf(
        "| humanoids | CPU 1 thread | CPU %u threads | kernel dispatch | kernel end to end, "
        "copied | kernel end to end, in place | in place / CPU 1 | in place / CPU %u | copied / "
        "CPU %u | bit-identical |\n",
        cores, cores, cores);
    std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---:|\n");
    for (const std::uint32_t size : crowd_sizes) {
      rows.push_back({});
      if (!HumanoidRow(*s.humanoid, *s.humanoid_in_place, rig, terrain, size, reaching,
                       o.RunsFor(size), cores, rows.back()))
        return false;
      PrintRow(rows.back());
    }
  }
  return true;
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
