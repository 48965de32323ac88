// `crowdik crowd`: a crowd walking over the demo course (crowdik/crowd.h) on the Vulkan
// device, frame after frame at 60 fps, each frame's ground state fed to the next. A sample of
// the crowd is solved by the CPU reference too, from its own ground state history, and compared
// bit for bit; the first frames solve the whole crowd on the CPU as well, to time it.
#include "crowd.h"

#include "crowd_pictures.h"
#include "viewer_page.h"

#include <crowdik/bvh.h>
#include <crowdik/compare.h>
#include <crowdik/crowd.h>
#include <crowdik/gltf.h>
#include <crowdik/humanoid_solver.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <span>
#include <thread>
#include <vector>

namespace crowdik {

namespace {

constexpr float kFps = 60.0f;
// Frames at the start of the run whose whole crowd the CPU reference solves too (on one thread
// and on all cores), for its throughput.
constexpr std::uint32_t kCpuTimedFrames = 3;
// How far beyond a walker's root its feet and the walk's floor window reach, metres.
constexpr float kFootMargin = 0.6f;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

int Fail(const std::string& message) {
  std::fprintf(stderr, "crowdik: %s\n", message.c_str());
  return 1;
}

// A crowd that stays on the course for the whole run: walkers start far enough from its far
// end and its sides for the longest walk the run allows, the biggest walker at full speed
// drifting sideways at the largest heading. (A run too long for the course leaves the area at
// its start and some walkers walk off the end: their statuses say OFF_TERRAIN.)
CrowdDesc CourseCrowd(const CrowdOptions& o, const Terrain& course) {
  CrowdDesc desc;
  desc.count = o.count;
  desc.seed = o.seed;
  desc.max_heading = 0.1f;
  const float longest = static_cast<float>(o.frames) / kFps * desc.max_speed * desc.max_scale;
  const float length = static_cast<float>(course.samples_x - 1) * course.cell;
  const float depth = static_cast<float>(course.samples_z - 1) * course.cell;
  const float drift = longest * std::sin(desc.max_heading);
  const float x0 = course.origin_ws.x + kFootMargin;
  const float z_mid = course.origin_ws.z + 0.5f * depth;
  const float z_half = std::max(0.5f * depth - kFootMargin - drift, 0.0f);
  desc.area_min = glm::vec2(x0, z_mid - z_half);
  desc.area_max =
      glm::vec2(std::max(x0, course.origin_ws.x + length - kFootMargin - longest), z_mid + z_half);
  return desc;
}

// One solver's side of the run: the first `count` humanoids of the crowd, their ground state
// carried from frame to frame by a session, and the last frame's outputs.
struct Solution {
  HumanoidSession session;
  std::vector<JointPose> poses;
  std::vector<ChainStatus> chain_statuses;
  std::vector<HumanoidStatus> statuses;

  Solution(std::size_t count, const Rig& rig, const Terrain& terrain)
      : session(rig, terrain, count),
        poses(count * rig.joints.size()),
        chain_statuses(count * rig.chains.size()),
        statuses(count) {}
  HumanoidOutput Output() { return {poses, chain_statuses, statuses}; }
  std::size_t size() const { return statuses.size(); }
};

// One frame's animated input, whole crowd.
struct CrowdFrame {
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;

  // The first `count` humanoids.
  HumanoidFrame First(const Rig& rig, std::size_t count) const {
    return {std::span<const Humanoid>(humanoids).first(count),
            std::span<const glm::quat>(locals).first(count * rig.joints.size()),
            std::span<const HumanoidTarget>(targets).first(count * rig.chains.size())};
  }
};

// The run's tallies: humanoid-frames checked and mismatching, grounding flags, times.
struct Tally {
  double gpu_s = 0.0, dispatch_ms = 0.0, cpu_one_s = 0.0, cpu_all_s = 0.0;
  std::size_t checked = 0, mismatched = 0, full_checked = 0, one_mismatched = 0, all_mismatched = 0;
  std::size_t off_terrain = 0, step_too_high = 0, off_ground = 0, unreached = 0, invalid = 0;

  void CountFlags(std::span<const HumanoidStatus> statuses) {
    for (const HumanoidStatus& s : statuses) {
      off_terrain += (s.flags & CROWDIK_HUMANOID_OFF_TERRAIN) != 0;
      step_too_high += (s.flags & CROWDIK_HUMANOID_STEP_TOO_HIGH) != 0;
      off_ground += (s.flags & CROWDIK_HUMANOID_FOOT_OFF_GROUND) != 0;
      unreached += (s.flags & CROWDIK_HUMANOID_FOOT_UNREACHED) != 0;
      invalid += (s.flags & CROWDIK_HUMANOID_INVALID) != 0;
    }
  }
  std::size_t Mismatched() const { return mismatched + one_mismatched + all_mismatched; }
};

// The first `count` humanoids of a solution's outputs differing in any bit from the kernel's.
std::size_t Mismatches(Solution& cpu, Solution& gpu, const Rig& rig) {
  return HumanoidsDiffering(rig, cpu.Output(), gpu.Output(), cpu.size());
}

// The CPU reference on the whole crowd, timed: `seconds` grows by the solve's time.
Error TimeCpu(Solution& cpu, const CrowdFrame& frame, const Rig& rig, unsigned threads,
              double& seconds) {
  const auto start = std::chrono::steady_clock::now();
  Error error =
      cpu::SolveHumanoids(cpu.session, frame.First(rig, cpu.size()), cpu.Output(), threads);
  seconds += Seconds(start);
  return error;
}

void Report(const CrowdOptions& o, const vk::Context& context, const Tally& t, std::size_t n,
            std::size_t sample, std::uint32_t cpu_frames, const PictureReport& pictures) {
  const double solved = static_cast<double>(n) * o.frames;
  const unsigned cores = std::max(std::thread::hardware_concurrency(), 1u);
  std::printf("device: %s (%s, %s)\n", context.device().name.c_str(), context.device().type.c_str(),
              context.driver().c_str());
  std::printf("crowd: %zu humanoids (seed %llu) on the course terrain, %u frames at 60 fps\n", n,
              static_cast<unsigned long long>(o.seed), o.frames);
  std::printf(
      "mismatching: %zu of %zu humanoid-frames checked (the first %zu humanoids every "
      "frame, against the CPU reference)\n",
      t.mismatched, t.checked, sample);
  if (cpu_frames > 0)
    std::printf(
        "mismatching: %zu and %zu of %zu humanoid-frames of the whole crowd in frames 0-%u "
        "(CPU on 1 thread and on %u)\n",
        t.one_mismatched, t.all_mismatched, t.full_checked, cpu_frames - 1, cores);
  std::printf(
      "grounding: %zu humanoid-frames off the terrain, %zu with a step too high, %zu with "
      "a foot held off the ground, %zu with a foot unreached, %zu invalid\n",
      t.off_terrain, t.step_too_high, t.off_ground, t.unreached, t.invalid);
  std::printf("vulkan kernel: %.0f humanoids/s end to end, %.0f humanoids/s dispatch only\n",
              solved / t.gpu_s, solved / (t.dispatch_ms * 1e-3));
  if (cpu_frames > 0) {
    const double timed = static_cast<double>(n) * cpu_frames;
    std::printf(
        "cpu reference: %.0f humanoids/s on 1 thread, %.0f humanoids/s on %u threads "
        "(whole crowd, frames 0-%u)\n",
        timed / t.cpu_one_s, timed / t.cpu_all_s, cores, cpu_frames - 1);
  }
  if (o.device.validation)
    std::printf("validation: %u warnings or errors\n", context.validation_messages());
  std::printf("pictures: %zu in %s (scenes: %zu humanoid-frames, %zu mismatching the CPU)\n",
              pictures.files.size(), o.out_dir.c_str(), pictures.humanoid_frames,
              pictures.mismatches);
  for (const std::string& file : pictures.files) std::printf("  %s\n", file.c_str());
}

// The run's sides: the kernel on the whole crowd, the CPU reference on the sample every frame
// and on the whole crowd in the timed frames (empty when there are none).
struct Sides {
  Solution gpu, cpu_sample, cpu_one, cpu_all;
};

// Frame f of the walk: animated, solved by the kernel and the CPU reference, compared, tallied.
Error RunFrame(vk::HumanoidSolver& solver, const Rig& rig, const Terrain& course,
               const std::vector<Walker>& walkers, std::uint32_t f, std::uint32_t cpu_frames,
               CrowdFrame& frame, Sides& s, Tally& t) {
  const float time = static_cast<float>(f) / kFps;
  const float dt = f == 0 ? 0.0f : 1.0f / kFps;
  AnimateCrowd(rig, course, walkers, time, dt, frame.humanoids, frame.locals, frame.targets);

  const auto start = std::chrono::steady_clock::now();
  if (Error e = solver.Solve(s.gpu.session, frame.First(rig, s.gpu.size()), s.gpu.Output()))
    return e;
  t.gpu_s += Seconds(start);
  t.dispatch_ms += solver.last_timings().dispatch_ms;
  t.CountFlags(s.gpu.statuses);

  const HumanoidFrame sample = frame.First(rig, s.cpu_sample.size());
  if (Error e = cpu::SolveHumanoids(s.cpu_sample.session, sample, s.cpu_sample.Output(), 0))
    return e;
  t.checked += s.cpu_sample.size();
  t.mismatched += Mismatches(s.cpu_sample, s.gpu, rig);

  if (f < cpu_frames) {
    if (Error e = TimeCpu(s.cpu_one, frame, rig, 1, t.cpu_one_s)) return e;
    if (Error e = TimeCpu(s.cpu_all, frame, rig, 0, t.cpu_all_s)) return e;
    t.full_checked += s.gpu.size();
    t.one_mismatched += Mismatches(s.cpu_one, s.gpu, rig);
    t.all_mismatched += Mismatches(s.cpu_all, s.gpu, rig);
  }
  return {};
}

}  // namespace

int RunCrowd(const CrowdOptions& o) {
  const Rig& rig = DefaultHumanoidRig();
  const Terrain course = CourseTerrain();
  std::unique_ptr<vk::Context> context;
  std::unique_ptr<vk::HumanoidSolver> solver;
  Error error = vk::Context::Create(o.device, context);
  if (!error) error = vk::HumanoidSolver::Create(*context, rig, course, {}, solver);
  if (error) return Fail(error.message);
  std::fprintf(stderr, "crowdik crowd: humanoid kernel built for the rig in %.0f ms\n",
               solver->creation_ms());
  const std::vector<Walker> walkers = MakeCrowd(CourseCrowd(o, course));
  const std::size_t n = walkers.size();
  const std::size_t sample = std::min<std::size_t>(o.sample, n);
  const std::uint32_t cpu_frames = std::min(kCpuTimedFrames, o.frames);
  const std::size_t timed = cpu_frames > 0 ? n : 0;
  Sides sides{{n, rig, course}, {sample, rig, course}, {timed, rig, course}, {timed, rig, course}};
  CrowdFrame frame;

  // The pictures first, so that a bad --out-dir fails early. Progress on stderr (the run takes a
  // while): the report on stdout stays what it was.
  const auto run_start = std::chrono::steady_clock::now();
  std::fprintf(stderr, "crowdik crowd: %zu humanoids, %u frames; pictures first\n", n, o.frames);
  PictureReport pictures;
  if (std::string message = WriteCrowdPictures(*solver, o.out_dir, pictures); !message.empty())
    return Fail(message);
  if (Error e = solver->SetTerrain(course)) return Fail(e.message);  // the pictures set theirs
  const std::uint32_t progress_every = std::max(o.frames / 10u, 1u);

  // The solved walk of the first glb_count humanoids (--glb) or of the first one (--bvh),
  // recorded frame after frame.
  const std::size_t recorded = std::min<std::size_t>(
      std::max<std::size_t>(o.glb.empty() ? 0 : o.glb_count, o.bvh.empty() ? 0 : 1), n);
  std::vector<float> scales(recorded);
  for (std::size_t h = 0; h < recorded; ++h) scales[h] = walkers[h].scale;
  CrowdRecording recording(rig, &course, scales, kFps);

  Tally t;
  for (std::uint32_t f = 0; f < o.frames; ++f) {
    if (Error e = RunFrame(*solver, rig, course, walkers, f, cpu_frames, frame, sides, t))
      return Fail(e.message);
    if (recorded > 0)
      if (Error e = recording.AddFrame(sides.gpu.poses)) return Fail(e.message);
    if ((f + 1) % progress_every == 0 || f + 1 == o.frames)
      std::fprintf(stderr, "crowdik crowd: frame %u of %u, %zu mismatching so far, %.1f s\n", f + 1,
                   o.frames, t.Mismatched(), Seconds(run_start));
  }
  Report(o, *context, t, n, sample, cpu_frames, pictures);
  if (!o.bvh.empty()) {
    if (Error e = WriteHumanoidBvh(recording, 0, o.bvh)) return Fail(e.message);
    std::printf("bvh: %s (humanoid 0, %u frames)\n", o.bvh.c_str(), o.frames);
  }
  if (!o.glb.empty()) {
    if (Error e = WriteCrowdGlb(recording, o.glb)) return Fail(e.message);
    std::printf("glb: %s (%zu humanoids, %u frames)\n", o.glb.c_str(), recorded, o.frames);
    if (o.viewer) {
      if (std::string e = WriteViewerPage(o.glb); !e.empty()) return Fail(e);
      std::printf("viewer: the page beside it (.html, viewer.js)\n");
    }
  }

  const bool identical = t.Mismatched() == 0 && pictures.mismatches == 0;
  if (!identical && !context->is_lavapipe())
    std::printf("note: not lavapipe, where bit-identical results are not expected\n");
  return identical || !context->is_lavapipe() ? 0 : 2;
}

}  // namespace crowdik
