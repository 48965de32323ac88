// The benchmark's rows (rows.h): the chain rows on random chains, the humanoid rows on a crowd
// walking the course, each timed on the CPU reference and the kernels and checked against the
// CPU reference, and their tables.
#include "rows.h"

#include <crowdik/compare.h>
#include <crowdik/crowd.h>
#include <crowdik/humanoid_solver.h>
#include <crowdik/scenarios.h>
#include <crowdik/terrains.h>

#include <cmath>

namespace crowdik::bench {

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

namespace {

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

// The inputs of a humanoid row, frame after frame: `size` walkers on the course, round r
// animating frame 60 + r of the walk (the humanoid solver orders each frame by the one before,
// so a round must not repeat the frame it last solved), copied into the in-place solver's
// mapped inputs when the crowd fits them (`fits`, MapHumanoids).
struct CrowdFrames {
  CrowdFrames(const Rig& r, const Terrain& t, std::uint32_t size, bool reach)
      : rig(r), terrain(t), reaching(reach), states(size, GroundState{}) {
    CrowdDesc crowd_desc;
    crowd_desc.count = size;
    crowd_desc.seed = 7;
    walkers = MakeCrowd(crowd_desc);
  }
  // Resizes nothing after the first call: batches of these arrays stay valid.
  void Animate(int r) {
    AnimateCrowd(rig, terrain, walkers, 1.0f + static_cast<float>(r) / 60.0f, 1.0f / 60.0f,
                 humanoids, locals, targets);
    if (reaching) ReachWithArms(rig, targets);
    if (!fits) return;
    std::copy(humanoids.begin(), humanoids.end(), mapped.humanoids.begin());
    std::copy(locals.begin(), locals.end(), mapped.locals.begin());
    std::copy(targets.begin(), targets.end(), mapped.targets.begin());
    std::copy(states.begin(), states.end(), mapped.states.begin());
  }
  HumanoidBatch Batch() const { return {&rig, &terrain, humanoids, locals, targets, states}; }
  HumanoidBatch MappedBatch() const {
    return {&rig, &terrain, mapped.humanoids, mapped.locals, mapped.targets, mapped.states};
  }

  const Rig& rig;
  const Terrain& terrain;
  bool reaching;
  std::vector<Walker> walkers;
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
  const std::vector<GroundState> states;
  vk::MappedHumanoids mapped;
  bool fits = false;
};

// One solver's output arrays for a crowd of `size` humanoids of `rig`.
struct CrowdOutput {
  CrowdOutput(const Rig& rig, std::size_t size)
      : poses(size * rig.joints.size()), chains(size * rig.chains.size()), statuses(size) {}
  HumanoidOutput View() { return {poses, chains, statuses}; }
  std::vector<JointPose> poses;
  std::vector<ChainStatus> chains;
  std::vector<HumanoidStatus> statuses;
};

// Copies the in-place solver's records of `size` humanoids into `out`, to compare them.
void CopyRecords(const Rig& rig, const vk::HumanoidRecords& records, std::size_t size,
                 CrowdOutput& out) {
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  for (std::size_t h = 0; h < size; ++h) {
    std::ranges::copy(records.poses(h), out.poses.begin() + h * joints);
    std::ranges::copy(records.chain_statuses(h), out.chains.begin() + h * chains);
    out.statuses[h] = records.status(h);
  }
}

// One humanoid row: the frames of CrowdFrames. The kernel runs twice a round, end to end
// (`solver`: the batch copied in, the results copied out into arrays) and in place (`in_place`,
// a solver of its own with its own order: the frame written into its mapped inputs, untimed as
// the animation that would write it there, and the results read from its records), when the
// crowd fits one chunk. Returns false (with the message printed) on a Vulkan error.
bool HumanoidRow(vk::HumanoidSolver& solver, vk::HumanoidSolver& in_place, const Rig& rig,
                 const Terrain& terrain, std::uint32_t size, bool reaching, int runs,
                 unsigned cores, Row& row) {
  CrowdFrames crowd(rig, terrain, size, reaching);
  const bool fits = crowd.fits = size <= in_place.max_mapped_humanoids();
  if (fits) {
    if (Error e = in_place.MapHumanoids(size, crowd.mapped)) {
      std::fprintf(stderr, "crowdik_bench: %s\n", e.message.c_str());
      return false;
    }
  }
  crowd.Animate(0);
  const HumanoidBatch batch = crowd.Batch(), mapped_batch = crowd.MappedBatch();
  CrowdOutput cpu(rig, size), gpu(rig, size);
  const HumanoidOutput cpu_out = cpu.View(), gpu_out = gpu.View();
  vk::HumanoidRecords records;
  Timing t;
  if (!Measure(
          runs, cores, t, [&](int r) { crowd.Animate(r); },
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
    CopyRecords(rig, records, size, gpu);
    matched = matched && HumanoidsDiffering(rig, cpu_out, gpu_out, size) == 0;
  }
  row = {reaching ? "humanoids reaching" : "humanoids",
         size,
         static_cast<std::uint32_t>(rig.joints.size()),
         Median(t.cpu_1),
         Median(t.cpu_all),
         Median(t.dispatch),
         Median(t.end_to_end),
         matched};
  if (fits) row.in_place = Median(t.in_place);
  return true;
}

}  // namespace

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

}  // namespace crowdik::bench
