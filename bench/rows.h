// The benchmark's rows (crowdik_bench.cpp prints them, writes them as JSON and plots them): the
// options that pick them, the solvers they run on, and how one is timed.
#pragma once

#include <crowdik/humanoid.h>
#include <crowdik/vk.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace crowdik::bench {

inline double Median(std::vector<double> v) {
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

void PrintRow(const Row& r);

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

// The device and the kernels the rows run.
struct Solvers {
  std::unique_ptr<vk::Context> context;
  vk::ChainSolverDesc shaped_desc;
  std::unique_ptr<vk::ChainSolver> chain, generic_chain;
  std::unique_ptr<vk::HumanoidSolver> humanoid, humanoid_in_place;
};

// The chain table: a row per joint count and batch size. Returns false on a Vulkan error.
bool ChainRows(const Options& o, const Solvers& s, unsigned cores, std::vector<Row>& rows);

// The two humanoid tables: the walk, then the walk with both hands reaching. Returns false on a
// Vulkan error.
bool HumanoidRows(const Options& o, const Solvers& s, const Rig& rig, const Terrain& terrain,
                  unsigned cores, std::vector<Row>& rows);

}  // namespace crowdik::bench
