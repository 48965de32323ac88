// `crowdik crowd`: a crowd walking over the demo course (crowdik/crowd.h) on the Vulkan
// device, frame after frame at 60 fps, each frame's ground state fed to the next. A sample of
// the crowd is solved by the CPU reference too, from its own ground state history, and compared
// bit for bit; the first frames solve the whole crowd on the CPU as well, to time it.
#include "crowd.h"

#include "crowd_pictures.h"

#include <crowdik/crowd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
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
  desc.area_max = glm::vec2(std::max(x0, course.origin_ws.x + length - kFootMargin - longest),
                            z_mid + z_half);
  return desc;
}

// One solver's output for the first `count` humanoids of the crowd, and the ground state it
// feeds itself from one frame to the next.
struct Solution {
  std::vector<GroundState> states;
  std::vector<JointPose> poses;
  std::vector<ChainStatus> chain_statuses;
  std::vector<HumanoidStatus> statuses;

  Solution(std::size_t count, const Rig& rig)
      : states(count, GroundState{}), poses(count * rig.joints.size()),
        chain_statuses(count * rig.chains.size()), statuses(count) {}
  HumanoidOutput Output() { return {poses, chain_statuses, statuses}; }
  void FeedBack() {
    for (std::size_t i = 0; i < states.size(); ++i) states[i] = statuses[i].state;
  }
};

// One frame's animated input, whole crowd.
struct CrowdFrame {
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;

  // The first `count` humanoids with these ground states.
  HumanoidBatch Batch(const Rig& rig, const Terrain& terrain, std::span<const GroundState> states,
                      std::size_t count) const {
    return {&rig,
            &terrain,
            std::span<const Humanoid>(humanoids).first(count),
            std::span<const glm::quat>(locals).first(count * rig.joints.size()),
            std::span<const HumanoidTarget>(targets).first(count * rig.chains.size()),
            states.first(count)};
  }
};

template <class T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b, std::size_t first, std::size_t n) {
  return std::memcmp(a.data() + first, b.data() + first, n * sizeof(T)) == 0;
}

// Humanoids among the first `count` whose poses, chain statuses or status differ in any bit.
std::size_t Mismatches(const Solution& a, const Solution& b, std::size_t count, const Rig& rig) {
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  std::size_t differing = 0;
  for (std::size_t i = 0; i < count; ++i)
    if (!SameBits(a.poses, b.poses, i * joints, joints) ||
        !SameBits(a.chain_statuses, b.chain_statuses, i * chains, chains) ||
        !SameBits(a.statuses, b.statuses, i, 1))
      ++differing;
  return differing;
}

}  // namespace

int RunCrowd(const CrowdOptions& o) {
  std::unique_ptr<vk::Context> context;
  Error error = vk::Context::Create(o.device, context);
  Rig rig = DefaultHumanoidRig();
  const Terrain course = CourseTerrain();
  course.Apply(rig.info);
  std::unique_ptr<vk::HumanoidSolver> solver;
  if (!error) error = vk::HumanoidSolver::Create(*context, rig, {}, solver);
  if (error) return Fail(error.message);
  std::fprintf(stderr, "crowdik crowd: humanoid kernel built for the rig in %.0f ms\n", solver->creation_ms());
  const std::vector<Walker> walkers = MakeCrowd(CourseCrowd(o, course));
  const std::size_t n = walkers.size();
  const std::size_t sample = std::min<std::size_t>(o.sample, n);
  const std::uint32_t cpu_frames = std::min(kCpuTimedFrames, o.frames);

  Solution gpu(n, rig), cpu_sample(sample, rig);
  Solution cpu_one(cpu_frames > 0 ? n : 0, rig), cpu_all(cpu_frames > 0 ? n : 0, rig);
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

  double gpu_s = 0.0, dispatch_ms = 0.0, cpu_one_s = 0.0, cpu_all_s = 0.0;
  std::size_t checked = 0, mismatched = 0, full_checked = 0, one_mismatched = 0, all_mismatched = 0;
  std::size_t off_terrain = 0, step_too_high = 0, off_ground = 0, unreached = 0, invalid = 0;
  for (std::uint32_t f = 0; f < o.frames; ++f) {
    const float time = static_cast<float>(f) / kFps;
    const float dt = f == 0 ? 0.0f : 1.0f / kFps;
    AnimateCrowd(rig, course, walkers, time, dt, frame.humanoids, frame.locals, frame.targets);

    auto start = std::chrono::steady_clock::now();
    error = solver->Solve(frame.Batch(rig, course, gpu.states, n), gpu.Output());
    gpu_s += Seconds(start);
    if (error) return Fail(error.message);
    dispatch_ms += solver->last_timings().dispatch_ms;

    error = cpu::SolveHumanoids(frame.Batch(rig, course, cpu_sample.states, sample), cpu_sample.Output(), 0);
    if (error) return Fail(error.message);
    checked += sample;
    mismatched += Mismatches(cpu_sample, gpu, sample, rig);

    if (f < cpu_frames) {
      start = std::chrono::steady_clock::now();
      error = cpu::SolveHumanoids(frame.Batch(rig, course, cpu_one.states, n), cpu_one.Output(), 1);
      cpu_one_s += Seconds(start);
      if (error) return Fail(error.message);
      start = std::chrono::steady_clock::now();
      error = cpu::SolveHumanoids(frame.Batch(rig, course, cpu_all.states, n), cpu_all.Output(), 0);
      cpu_all_s += Seconds(start);
      if (error) return Fail(error.message);
      full_checked += n;
      one_mismatched += Mismatches(cpu_one, gpu, n, rig);
      all_mismatched += Mismatches(cpu_all, gpu, n, rig);
      cpu_one.FeedBack();
      cpu_all.FeedBack();
    }

    for (const HumanoidStatus& s : gpu.statuses) {
      off_terrain += (s.flags & CROWDIK_HUMANOID_OFF_TERRAIN) != 0;
      step_too_high += (s.flags & CROWDIK_HUMANOID_STEP_TOO_HIGH) != 0;
      off_ground += (s.flags & CROWDIK_HUMANOID_FOOT_OFF_GROUND) != 0;
      unreached += (s.flags & CROWDIK_HUMANOID_FOOT_UNREACHED) != 0;
      invalid += (s.flags & CROWDIK_HUMANOID_INVALID) != 0;
    }
    gpu.FeedBack();
    cpu_sample.FeedBack();
    if ((f + 1) % progress_every == 0 || f + 1 == o.frames)
      std::fprintf(stderr, "crowdik crowd: frame %u of %u, %zu mismatching so far, %.1f s\n", f + 1, o.frames,
                   mismatched + one_mismatched + all_mismatched, Seconds(run_start));
  }

  const double solved = static_cast<double>(n) * o.frames;
  const unsigned cores = std::max(std::thread::hardware_concurrency(), 1u);
  std::printf("device: %s (%s, %s)\n", context->device().name.c_str(), context->device().type.c_str(),
              context->driver().c_str());
  std::printf("crowd: %zu humanoids (seed %llu) on the course terrain, %u frames at 60 fps\n", n,
              static_cast<unsigned long long>(o.seed), o.frames);
  std::printf("mismatching: %zu of %zu humanoid-frames checked (the first %zu humanoids every "
              "frame, against the CPU reference)\n", mismatched, checked, sample);
  if (cpu_frames > 0)
    std::printf("mismatching: %zu and %zu of %zu humanoid-frames of the whole crowd in frames 0-%u "
                "(CPU on 1 thread and on %u)\n", one_mismatched, all_mismatched, full_checked,
                cpu_frames - 1, cores);
  std::printf("grounding: %zu humanoid-frames off the terrain, %zu with a step too high, %zu with "
              "a foot held off the ground, %zu with a foot unreached, %zu invalid\n",
              off_terrain, step_too_high, off_ground, unreached, invalid);
  std::printf("vulkan kernel: %.0f humanoids/s end to end, %.0f humanoids/s dispatch only\n",
              solved / gpu_s, solved / (dispatch_ms * 1e-3));
  if (cpu_frames > 0) {
    const double timed = static_cast<double>(n) * cpu_frames;
    std::printf("cpu reference: %.0f humanoids/s on 1 thread, %.0f humanoids/s on %u threads "
                "(whole crowd, frames 0-%u)\n", timed / cpu_one_s, timed / cpu_all_s, cores,
                cpu_frames - 1);
  }
  if (o.device.validation)
    std::printf("validation: %u warnings or errors\n", context->validation_messages());
  std::printf("pictures: %zu in %s (scenes: %zu humanoid-frames, %zu mismatching the CPU)\n",
              pictures.files.size(), o.out_dir.c_str(), pictures.humanoid_frames, pictures.mismatches);
  for (const std::string& file : pictures.files) std::printf("  %s\n", file.c_str());

  const bool identical =
      mismatched == 0 && one_mismatched == 0 && all_mismatched == 0 && pictures.mismatches == 0;
  if (!identical && !context->is_lavapipe())
    std::printf("note: not lavapipe, where bit-identical results are not expected\n");
  return identical || !context->is_lavapipe() ? 0 : 2;
}

}  // namespace crowdik
