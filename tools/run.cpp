// A scene's run (run.h): the whole crowd on the scene's backend, frame after frame; on Vulkan a
// sample solved by the CPU reference too and compared bit for bit, and the first frames' whole
// crowd on the CPU as well, to time it.
#include "run.h"

#include <crowdik/write_file.h>
#include "crowd_pictures.h"
#include "progress.h"
#include "terminal.h"
#include "viewer_page.h"

#include <crowdik/bvh.h>
#include <crowdik/compare.h>
#include <crowdik/gltf.h>
#include <crowdik/humanoid_solver.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <span>
#include <thread>
#include <vector>

namespace crowdik {

namespace {

// Frames at the start of a Vulkan run whose whole crowd the CPU reference solves too (on one
// thread and on all cores), for its throughput.
constexpr std::uint32_t kCpuTimedFrames = 3;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

int Fail(const Error& error) {
  std::fprintf(stderr, "crowdik: %s\n", Printable(error.message).c_str());
  return 1;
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

// FNV-1a over bytes, continued from `hash`: the run's poses in one number, so that two runs
// (two backends) are compared by their reports.
std::uint64_t Fnv1a(std::uint64_t hash, std::span<const JointPose> poses) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(poses.data());
  for (std::size_t i = 0; i < poses.size_bytes(); ++i) hash = (hash ^ bytes[i]) * 0x100000001b3ull;
  return hash;
}

std::string Hex(std::uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

// Where two walkers' roots came nearest in x and z over the run: metres, frame, walkers.
struct Approach {
  double metres = std::numeric_limits<double>::infinity();
  std::uint32_t frame = 0;
  std::size_t a = 0, b = 0;
};

// The nearest two roots of one frame, in x and z, into `best` when nearer than it. The roots
// are bucketed in a grid of cells no smaller than the nearest pair found so far could be, so
// that each root is compared with its neighbours only (a cell and the next ones); where no two
// roots share a neighbourhood the cells double, down to one cell, every pair.
void ClosestRoots(std::span<const Humanoid> humanoids, std::uint32_t frame, Approach& best) {
  const std::size_t n = humanoids.size();
  if (n < 2) return;
  glm::dvec2 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  std::vector<glm::dvec2> xz(n);
  for (std::size_t h = 0; h < n; ++h) {
    xz[h] = glm::dvec2(humanoids[h].root_position_ws.x, humanoids[h].root_position_ws.z);
    // A walker the animators could not animate (a NaN root) is nowhere.
    if (std::isfinite(xz[h].x) && std::isfinite(xz[h].y))
      lo = glm::min(lo, xz[h]), hi = glm::max(hi, xz[h]);
  }
  if (!(lo.x <= hi.x)) return;
  const glm::dvec2 extent = glm::max(hi - lo, glm::dvec2(1e-9));
  // About one root a cell over the crowd's box: sqrt(n) cells a side at most.
  auto side = static_cast<std::size_t>(std::sqrt(static_cast<double>(n))) + 1;
  for (;; side = (side + 1) / 2) {
    const glm::dvec2 cell = extent / static_cast<double>(side);
    std::vector<std::size_t> first(side * side + 1, 0), order(n);
    std::vector<std::size_t> home(n, side * side);
    for (std::size_t h = 0; h < n; ++h) {
      if (!std::isfinite(xz[h].x) || !std::isfinite(xz[h].y)) continue;
      const auto cx = std::min(static_cast<std::size_t>((xz[h].x - lo.x) / cell.x), side - 1);
      const auto cz = std::min(static_cast<std::size_t>((xz[h].y - lo.y) / cell.y), side - 1);
      home[h] = cz * side + cx;
      ++first[home[h] + 1];
    }
    for (std::size_t c = 0; c < side * side; ++c) first[c + 1] += first[c];
    std::vector<std::size_t> fill(first.begin(), first.end() - 1);
    for (std::size_t h = 0; h < n; ++h)
      if (home[h] < side * side) order[fill[home[h]]++] = h;
    // Pairs within one cell's width are all found; nearer than that, the nearest is exact.
    const double reach = std::min(cell.x, cell.y);
    Approach found;
    for (std::size_t c = 0; c < side * side; ++c) {
      const std::size_t cx = c % side, cz = c / side;
      for (std::size_t k = first[c]; k < first[c + 1]; ++k)
        for (std::size_t z = cz; z <= std::min(cz + 1, side - 1); ++z)
          for (std::size_t x = cx > 0 && z > cz ? cx - 1 : cx; x <= std::min(cx + 1, side - 1);
               ++x) {
            const std::size_t other = z * side + x;
            for (std::size_t m = other == c ? k + 1 : first[other]; m < first[other + 1]; ++m) {
              const std::size_t i = std::min(order[k], order[m]), j = std::max(order[k], order[m]);
              const double d = glm::distance(xz[i], xz[j]);
              if (d < found.metres ||
                  (d == found.metres && (i < found.a || (i == found.a && j < found.b))))
                found = {d, frame, i, j};
            }
          }
    }
    if (found.metres <= reach || side == 1) {
      if (found.metres < best.metres) best = found;
      return;
    }
  }
}

// The run's tallies: humanoid-frames checked and mismatching, grounding flags, times, the hash.
struct Tally {
  double solve_s = 0.0, dispatch_ms = 0.0, cpu_one_s = 0.0, cpu_all_s = 0.0;
  std::size_t checked = 0, mismatched = 0, full_checked = 0, one_mismatched = 0, all_mismatched = 0;
  std::size_t off_terrain = 0, step_too_high = 0, off_ground = 0, unreached = 0, invalid = 0;
  std::uint64_t pose_hash = 0xcbf29ce484222325ull;
  Approach closest;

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

// The CPU reference on a solution's humanoids, timed: `seconds` grows by the solve's time.
Error TimeCpu(Solution& cpu, const CrowdFrame& frame, const Rig& rig, unsigned threads,
              double& seconds) {
  const auto start = std::chrono::steady_clock::now();
  Error error =
      cpu::SolveHumanoids(cpu.session, frame.First(rig, cpu.size()), cpu.Output(), threads);
  seconds += Seconds(start);
  return error;
}

// The run's sides: the whole crowd on the backend; on Vulkan, the CPU reference on the sample
// every frame and on the whole crowd in the timed frames (none when there are none, and none
// once they are over).
struct Sides {
  Solution main, cpu_sample;
  std::unique_ptr<Solution> cpu_one, cpu_all;
};

struct Run {
  const Scene& scene;
  const RunOptions& options;
  std::unique_ptr<vk::Context> context;        // Vulkan only
  std::unique_ptr<vk::HumanoidSolver> solver;  // Vulkan only
  std::vector<Walker> walkers;
  std::uint32_t cpu_frames = 0;
  Tally t;

  bool vulkan() const { return solver != nullptr; }
  std::string Output(const std::string& name) const {
    return options.out_dir.empty() ? name
                                   : (std::filesystem::path(options.out_dir) / name).string();
  }

  // Frame f: animated, solved on the backend (and on Vulkan by the CPU reference), compared,
  // tallied.
  Error Frame(std::uint32_t f, CrowdFrame& frame, Sides& s) {
    const Rig& rig = scene.rig;
    const float time = static_cast<float>(f) / scene.fps;
    const float dt = f == 0 ? 0.0f : 1.0f / scene.fps;
    if (scene.clip)
      AnimateClipCrowd(rig, *scene.clip, scene.terrain, walkers, time, dt, frame.humanoids,
                       frame.locals, frame.targets);
    else
      AnimateCrowd(rig, scene.terrain, walkers, time, dt, frame.humanoids, frame.locals,
                   frame.targets);
    ClosestRoots(frame.humanoids, f, t.closest);
    const HumanoidFrame whole = frame.First(rig, s.main.size());
    const auto start = std::chrono::steady_clock::now();
    if (Error e = vulkan() ? solver->Solve(s.main.session, whole, s.main.Output())
                           : cpu::SolveHumanoids(s.main.session, whole, s.main.Output(), 0))
      return e;
    t.solve_s += Seconds(start);
    if (vulkan()) t.dispatch_ms += solver->last_timings().dispatch_ms;
    t.CountFlags(s.main.statuses);
    t.pose_hash = Fnv1a(t.pose_hash, s.main.poses);
    if (!vulkan()) return {};

    const HumanoidFrame sample = frame.First(rig, s.cpu_sample.size());
    if (Error e = cpu::SolveHumanoids(s.cpu_sample.session, sample, s.cpu_sample.Output(), 0))
      return e;
    t.checked += s.cpu_sample.size();
    t.mismatched +=
        HumanoidsDiffering(rig, s.cpu_sample.Output(), s.main.Output(), s.cpu_sample.size());
    if (f < cpu_frames) {
      if (Error e = TimeCpu(*s.cpu_one, frame, rig, 1, t.cpu_one_s)) return e;
      if (Error e = TimeCpu(*s.cpu_all, frame, rig, 0, t.cpu_all_s)) return e;
      t.full_checked += s.main.size();
      t.one_mismatched +=
          HumanoidsDiffering(rig, s.cpu_one->Output(), s.main.Output(), s.main.size());
      t.all_mismatched +=
          HumanoidsDiffering(rig, s.cpu_all->Output(), s.main.Output(), s.main.size());
      if (f + 1 == cpu_frames) s.cpu_one.reset(), s.cpu_all.reset();  // timed: memory back
    }
    return {};
  }

  void Report(std::size_t sample, const PictureReport* pictures) const {
    const std::size_t n = walkers.size();
    const double solved = static_cast<double>(n) * scene.frames;
    const unsigned cores = std::max(std::thread::hardware_concurrency(), 1u);
    if (vulkan())
      std::printf("device: %s (%s, %s)\n", context->device().name.c_str(),
                  context->device().type.c_str(), context->driver().c_str());
    else
      std::printf("backend: the CPU reference on %u threads\n", cores);
    std::printf("crowd: %zu humanoids (seed %llu) on %s, %u frames at %g fps, %s\n", n,
                static_cast<unsigned long long>(scene.crowd.seed),
                Printable(scene.name.empty() ? "the scene's terrain" : scene.name).c_str(),
                scene.frames, static_cast<double>(scene.fps), Printable(Motion()).c_str());
    if (vulkan()) {
      std::printf(
          "mismatching: %zu of %zu humanoid-frames checked (the first %zu humanoids every "
          "frame, against the CPU reference)\n",
          t.mismatched, t.checked, sample);
      if (cpu_frames > 0)
        std::printf(
            "mismatching: %zu and %zu of %zu humanoid-frames of the whole crowd in frames 0-%u "
            "(CPU on 1 thread and on %u)\n",
            t.one_mismatched, t.all_mismatched, t.full_checked, cpu_frames - 1, cores);
    }
    std::printf("room: %s\n", Room().c_str());
    std::printf(
        "grounding: %zu humanoid-frames off the terrain, %zu with a step too high, %zu with "
        "a foot held off the ground, %zu with a foot unreached, %zu invalid\n",
        t.off_terrain, t.step_too_high, t.off_ground, t.unreached, t.invalid);
    if (vulkan()) {
      std::printf("vulkan kernel: %.0f humanoids/s end to end, %.0f humanoids/s dispatch only\n",
                  solved / t.solve_s, solved / (t.dispatch_ms * 1e-3));
      if (cpu_frames > 0) {
        const double timed = static_cast<double>(n) * cpu_frames;
        std::printf(
            "cpu reference: %.0f humanoids/s on 1 thread, %.0f humanoids/s on %u threads "
            "(whole crowd, frames 0-%u)\n",
            timed / t.cpu_one_s, timed / t.cpu_all_s, cores, cpu_frames - 1);
      }
      if (options.device.validation)
        std::printf("validation: %u warnings or errors\n", context->validation_messages());
    } else {
      std::printf("cpu reference: %.0f humanoids/s on %u threads\n", solved / t.solve_s, cores);
    }
    std::printf("poses: FNV-1a %s over every pose of every frame\n", Hex(t.pose_hash).c_str());
    if (pictures) {
      std::printf("pictures: %zu in %s (scenes: %zu humanoid-frames, %zu mismatching the CPU)\n",
                  pictures->files.size(), options.pictures_dir.c_str(), pictures->humanoid_frames,
                  pictures->mismatches);
      for (const std::string& file : pictures->files) std::printf("  %s\n", file.c_str());
    }
  }

  // The start area and its walkers per square metre.
  glm::dvec2 AreaSize() const {
    return glm::dvec2(scene.crowd.area_max) - glm::dvec2(scene.crowd.area_min);
  }
  double Density() const {
    const glm::dvec2 size = AreaSize();
    return static_cast<double>(walkers.size()) / (size.x * size.y);
  }

  // The report's line on room: density, spacing, closest approach.
  std::string Room() const {
    const glm::dvec2 size = AreaSize();
    char text[320];
    int used = std::snprintf(text, sizeof text,
                             "%.3g walkers per square metre of the %.3g m x %.3g m start area "
                             "(spacing %.3g m)",
                             Density(), size.x, size.y, static_cast<double>(scene.crowd.spacing));
    if (std::isfinite(t.closest.metres))
      std::snprintf(text + used, sizeof text - static_cast<std::size_t>(used),
                    "; closest approach %.3g m, walkers %zu and %zu at frame %u", t.closest.metres,
                    t.closest.a, t.closest.b, t.closest.frame);
    return text;
  }

  // What the walkers play, with what was done to a clip to play it (crowdik/clip.h).
  std::string Motion() const {
    if (!scene.clip) return "the built-in walk";
    const Clip& clip = *scene.clip;
    std::string text = "playing the clip '" + clip.name + "'";
    if (clip.root_motion == RootMotion::kFromPlants)
      text += " (recorded in place: its root moved by its planted feet)";
    if (clip.loop_gap_degrees >= 0.05f) {
      char gap[32];
      std::snprintf(gap, sizeof gap, "%.1f", static_cast<double>(clip.loop_gap_degrees));
      text += ", its loop closed over the clip (" + clip.loop_gap_joint + " " + gap +
              " degrees apart at the wrap)";
    }
    return text;
  }

  Error WriteStats(const std::string& path) const {
    const double solved = static_cast<double>(walkers.size()) * scene.frames;
    nlohmann::json j = {
        {"scene", scene.name},
        {"backend", vulkan() ? "vulkan" : "cpu"},
        {"device", vulkan() ? context->device().name : std::string("cpu")},
        {"humanoids", walkers.size()},
        {"frames", scene.frames},
        {"fps", scene.fps},
        {"motion", scene.clip ? scene.clip->name : std::string("walk")},
        {"solve_seconds", t.solve_s},
        {"humanoids_per_second", solved / t.solve_s},
        {"checked_humanoid_frames", t.checked + t.full_checked},
        {"mismatching_humanoid_frames", t.Mismatched()},
        {"flags",
         {{"off_terrain", t.off_terrain},
          {"step_too_high", t.step_too_high},
          {"foot_off_ground", t.off_ground},
          {"foot_unreached", t.unreached},
          {"invalid", t.invalid}}},
        {"pose_fnv1a", Hex(t.pose_hash)},
        {"start_area_m", {AreaSize().x, AreaSize().y}},
        {"density_per_m2", Density()},
        {"spacing_m", scene.crowd.spacing},
        {"closest_approach", nullptr},
    };
    // JSON has no infinity: a whole area of 0 m^2 has no density, one walker no approach.
    if (!std::isfinite(Density())) j["density_per_m2"] = nullptr;
    if (std::isfinite(t.closest.metres))
      j["closest_approach"] = {{"metres", t.closest.metres},
                               {"frame", t.closest.frame},
                               {"walkers", {t.closest.a, t.closest.b}}};
    return WriteBytes(path, j.dump(2) + "\n");
  }
};

// About how many bytes an output will take, so that a full disk fails before the first frame:
// a .glb's animation (GlbAnimationBytes) and a MiB for its meshes, a BVH's frames (a line of
// numbers a frame, about 12 bytes each), the stats.
std::uint64_t OutputBytes(const Scene& scene, const SceneOutput& file) {
  switch (file.format) {
    case OutputFormat::kGlb: {
      // The character's file, copied once, and each walker's inverse bind matrices.
      std::uint64_t body = 0;
      if (scene.character && !file.boxes) {
        std::error_code ec;
        const std::uintmax_t size = std::filesystem::file_size(scene.character_gltf, ec);
        body = (ec ? 0 : size) + std::uint64_t{file.count} * scene.rig.joints.size() * 64;
      }
      return GlbAnimationBytes(scene) + body + (std::uint64_t{1} << 20);
    }
    case OutputFormat::kBvh:
      return std::uint64_t{scene.frames} * (3 * scene.rig.joints.size() + 3) * 12;
    case OutputFormat::kStats:
      return 4096;
  }
  return 0;
}

// Creates the folder that will hold the output `name` (relative to `out_dir`) and checks that
// `bytes` fit there, or says why not: before the run, not after it. The output must resolve
// inside the output folder before its folders are made and after (a linked sub-folder pointing
// elsewhere is refused, not followed).
Error MakeParent(const std::string& out_dir, const std::string& name, std::uint64_t bytes) {
  // An absolute name is the command line's own choice (crowdik crowd --glb): its folder is the
  // output folder. A scene's outputs are relative (scene.h).
  const std::filesystem::path written(name);
  const std::filesystem::path folder = written.is_absolute() ? written.parent_path()
                                       : out_dir.empty()     ? std::filesystem::path(".")
                                                             : std::filesystem::path(out_dir);
  const std::string relative = written.is_absolute() ? written.filename().string() : name;
  std::filesystem::path path;
  if (Error e = ResolveOutput(folder, relative, path)) return e;
  const std::filesystem::path parent = path.parent_path();
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec)
    return {ErrorCode::kIo, "cannot create the directory " + parent.string() + ": " + ec.message()};
  if (Error e = ResolveOutput(folder, relative, path)) return e;
  if (Error e = CheckRoomFor(path.string(), bytes)) return e;
  return {};
}

// The parts a .glb output writes of `recorded` humanoids: (first, count) each, one part of all
// of them unless it writes files of per_file.
std::vector<std::pair<std::size_t, std::size_t>> GlbParts(const SceneOutput& glb,
                                                          std::size_t recorded) {
  if (glb.per_file == 0) return {{0, recorded}};
  std::vector<std::pair<std::size_t, std::size_t>> parts;
  for (std::size_t first = 0; first < recorded; first += glb.per_file)
    parts.emplace_back(first, std::min<std::size_t>(glb.per_file, recorded - first));
  return parts;
}

// Writes the .glb of `recording` to `path`: the character's own body where it came from a glTF
// file, else (or by choice) boxes. A body that cannot be copied (a compressed mesh, an image
// outside the character's folder) gives way to boxes, saying why: the solved crowd is not lost
// for it.
Error WriteGlb(const Scene& scene, const CrowdRecording& recording, const SceneOutput& file,
               const std::string& path) {
  CrowdGlbBody body;
  if (scene.character && !file.boxes) body = {scene.character_gltf, &*scene.character};
  Error written = WriteCrowdGlb(recording, path, body);
  if (written.code == ErrorCode::kInvalidInput && body.character) {
    std::printf("glb: box bodies, as the character's own cannot be copied: %s\n",
                Printable(written.message).c_str());
    written = WriteCrowdGlb(recording, path);
  }
  if (written) return written;
  std::printf("glb: %s (%zu humanoids from %zu, %zu frames)\n", Printable(path).c_str(),
              recording.humanoids(), recording.first_humanoid(), recording.frames());
  return {};
}

// Writes one of the scene's outputs from the run and its recording, and says so on stdout: one
// writer per format (docs/EXTENDING.md: adding an output format).
Error WriteOutput(const Run& run, const CrowdRecording& recording, const SceneOutput& file) {
  const std::string path = run.Output(file.path);
  const std::uint32_t frames = run.scene.frames;
  switch (file.format) {
    case OutputFormat::kBvh:
      if (Error e = WriteHumanoidBvh(recording, 0, path)) return e;
      std::printf("bvh: %s (humanoid 0, %u frames)\n", Printable(path).c_str(), frames);
      return {};
    case OutputFormat::kGlb: {
      if (file.per_file == 0) {
        if (Error e = WriteGlb(run.scene, recording, file, path)) return e;
      } else {
        for (const auto& [first, count] : GlbParts(file, recording.humanoids()))
          if (Error e = WriteGlb(run.scene, recording.Part(first, count, first == 0), file,
                                 run.Output(GlbPartPath(file, first))))
            return e;
      }
      if (!file.viewer) return {};
      if (Error e = WriteViewerPage(path)) return e;
      std::printf("viewer: the page beside it (.html, viewer.js)\n");
      return {};
    }
    case OutputFormat::kStats:
      if (Error e = run.WriteStats(path)) return e;
      std::printf("stats: %s\n", Printable(path).c_str());
      return {};
  }
  return {ErrorCode::kInvalidInput, "unknown output format"};
}

}  // namespace

int RunScene(const Scene& scene, const RunOptions& o) {
  const Rig& rig = scene.rig;
  // The animators give a walker they cannot animate a NaN root and say nothing: a rig or
  // terrain they refuse is said here, before anything is built.
  if (Error e = ValidateCrowdInputs(rig, scene.terrain)) return Fail(e);
  // The area may have been fitted again for a count or frames of the command line's.
  if (Error e = ValidateCrowd(scene.crowd)) return Fail(e);
  Run run{scene, o, nullptr, nullptr, MakeCrowd(scene.crowd), 0, {}};
  PictureReport pictures;
  if (scene.backend == Backend::kVulkan) {
    vk::ContextDesc device = o.device;
    if (device.device_name.empty()) device.device_name = scene.device;
    Error error = vk::Context::Create(device, run.context);
    if (!error)
      error = vk::HumanoidSolver::Create(*run.context, rig, scene.terrain, {}, run.solver);
    if (error) return Fail(error);
    std::fprintf(stderr, "crowdik: humanoid kernel built for the rig in %.0f ms\n",
                 run.solver->creation_ms());
    // The pictures first, so that a bad directory fails early.
    if (!o.pictures_dir.empty()) {
      std::fprintf(stderr, "crowdik: the pictures first, into %s\n", o.pictures_dir.c_str());
      if (Error e = WriteCrowdPictures(*run.context, o.pictures_dir, pictures)) return Fail(e);
    }
    run.cpu_frames = std::min(kCpuTimedFrames, scene.frames);
  }
  for (const SceneOutput& file : scene.outputs) {
    if (file.format == OutputFormat::kGlb && file.per_file > 0) {
      // Each part's room: its share of the whole.
      const std::size_t recorded = std::min<std::size_t>(file.count, run.walkers.size());
      const std::uint64_t whole = OutputBytes(scene, file);
      for (const auto& [first, count] : GlbParts(file, recorded))
        if (Error e = MakeParent(o.out_dir, GlbPartPath(file, first),
                                 whole * count / recorded + (1u << 20)))
          return Fail(e);
      continue;
    }
    if (Error e = MakeParent(o.out_dir, file.path, OutputBytes(scene, file))) return Fail(e);
  }

  const std::size_t n = run.walkers.size();
  const std::size_t sample = run.vulkan() ? std::min<std::size_t>(scene.check, n) : 0;
  const Terrain& terrain = scene.terrain;
  Sides sides{{n, rig, terrain}, {sample, rig, terrain}, nullptr, nullptr};
  if (run.cpu_frames > 0) {
    sides.cpu_one = std::make_unique<Solution>(n, rig, terrain);
    sides.cpu_all = std::make_unique<Solution>(n, rig, terrain);
  }
  CrowdFrame frame;

  // The solved walk of the first glb_count humanoids (.glb) or of the first one (BVH), recorded
  // frame after frame.
  const SceneOutput* glb = scene.Output(OutputFormat::kGlb);
  const std::size_t recorded = std::min<std::size_t>(
      std::max<std::size_t>(glb ? glb->count : 0, scene.Output(OutputFormat::kBvh) ? 1 : 0), n);
  std::vector<float> scales(recorded);
  for (std::size_t h = 0; h < recorded; ++h) scales[h] = run.walkers[h].scale;
  CrowdRecording recording(rig, &terrain, scales, scene.fps);

  // What was read of a glTF character (its size, the role map inferred, notes) before the run.
  for (const std::string& line : scene.character_report)
    std::printf("%s\n", Printable(line).c_str());
  std::fflush(stdout);
  std::fprintf(stderr, "crowdik: %zu humanoids, %u frames on the %s\n", n, scene.frames,
               run.vulkan() ? "Vulkan kernel" : "CPU reference");
  Progress progress("crowdik", scene.frames, n);
  for (std::uint32_t f = 0; f < scene.frames; ++f) {
    Error e = run.Frame(f, frame, sides);
    if (!e && recorded > 0) e = recording.AddFrame(sides.main.poses);
    if (e) {
      progress.Close();
      return Fail(e);
    }
    // The CPU reference's timing of the first frames' whole crowd is not the run's pace.
    progress.Frame(f + 1,
                   run.vulkan() ? std::to_string(run.t.Mismatched()) + " mismatching so far"
                                : std::string("CPU"),
                   run.t.cpu_one_s + run.t.cpu_all_s);
  }
  run.Report(sample, o.pictures_dir.empty() ? nullptr : &pictures);
  for (const SceneOutput& file : scene.outputs)
    if (Error e = WriteOutput(run, recording, file)) return Fail(e);
  if (!run.vulkan()) return 0;
  const bool identical = run.t.Mismatched() == 0 && pictures.mismatches == 0;
  if (!identical && !run.context->is_lavapipe())
    std::printf("note: not lavapipe, where bit-identical results are not expected\n");
  return identical || !run.context->is_lavapipe() ? 0 : 2;
}

}  // namespace crowdik
