// Scene files and their run (what `crowdik run` solves), the solved frames as numpy arrays, and
// the scene's .glb, BVH and stats written with the io library's writers.
#include "objects.h"

#include <crowdik/bvh.h>
#include <crowdik/gltf.h>
#include <crowdik/humanoid_solver.h>
#include <crowdik/recording.h>
#include <crowdik/scene.h>
#include <crowdik/vk.h>
#include <crowdik/write_file.h>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace crowdik::python {

namespace {

std::string BackendName(Backend backend) { return backend == Backend::kCpu ? "cpu" : "vulkan"; }

Backend ParseBackend(const std::string& name) {
  if (name == "cpu") return Backend::kCpu;
  if (name == "vulkan") return Backend::kVulkan;
  Refuse("backend: \"" + name + "\" is neither \"cpu\" nor \"vulkan\"");
}

// A scene document from a path or a dict (its files relative to base_dir).
std::shared_ptr<Scene> LoadSceneObject(const py::object& source, const py::object& base_dir) {
  auto scene = std::make_shared<Scene>();
  if (py::isinstance<py::dict>(source)) {
    const std::string json = py::module_::import("json").attr("dumps")(source).cast<std::string>();
    const std::filesystem::path base =
        base_dir.is_none() ? std::filesystem::path(".") : base_dir.cast<std::filesystem::path>();
    Check(LoadScene(json, base, *scene));
  } else {
    Check(ReadScene(source.cast<std::filesystem::path>(), *scene));
  }
  return scene;
}

// The area fitted again after a change of count or frames, as `crowdik run --count` does.
void Refit(Scene& scene) {
  if (scene.area_fitted)
    FitCrowdArea(scene.terrain, static_cast<float>(scene.frames) / scene.fps, scene.crowd);
}

// FNV-1a over bytes, continued from `hash`: the run's poses in one number, as `crowdik run`'s
// stats give it (pose_fnv1a).
std::uint64_t Fnv1a(std::uint64_t hash, const unsigned char* bytes, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 0x100000001b3ull;
  return hash;
}

std::string Hex(std::uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

// The path of output `name` under out_dir, resolved inside it (docs/SECURITY.md), its folder
// made.
std::string OutputPath(const std::string& out_dir, const std::string& name) {
  std::filesystem::path path;
  Check(ResolveOutput(out_dir, name, path));
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  if (ec)
    Check({ErrorCode::kIo,
           "cannot create the directory " + path.parent_path().string() + ": " + ec.message()});
  return path.string();
}

struct RunResult {
  py::array poses, chain_statuses, statuses;
  std::uint64_t hash = 0xcbf29ce484222325ull;
  double solve_s = 0.0;
  std::string device = "cpu";
};

void WriteOutputs(const Scene& scene, const std::string& out_dir, const RunResult& r,
                  std::size_t walkers, const std::vector<Walker>& crowd) {
  const Rig& rig = scene.rig;
  const std::size_t frame_poses = walkers * rig.joints.size();
  const SceneOutput* glb = scene.Output(OutputFormat::kGlb);
  const std::size_t recorded = std::min<std::size_t>(
      std::max<std::size_t>(glb ? glb->count : 0, scene.Output(OutputFormat::kBvh) ? 1 : 0),
      walkers);
  std::vector<float> scales(recorded);
  for (std::size_t h = 0; h < recorded; ++h) scales[h] = crowd[h].scale;
  CrowdRecording recording(rig, &scene.terrain, scales, scene.fps);
  const auto* poses = static_cast<const JointPose*>(r.poses.data());
  if (recorded > 0)
    for (std::uint32_t f = 0; f < scene.frames; ++f)
      Check(recording.AddFrame({poses + f * frame_poses, frame_poses}));
  for (const SceneOutput& file : scene.outputs) {
    switch (file.format) {
      case OutputFormat::kBvh:
        Check(WriteHumanoidBvh(recording, 0, OutputPath(out_dir, file.path)));
        break;
      case OutputFormat::kGlb: {
        CrowdGlbBody body;
        if (scene.character && !file.boxes) body = {scene.character_gltf, &*scene.character};
        const std::size_t step = file.per_file == 0 ? recording.humanoids() : file.per_file;
        for (std::size_t first = 0; first < recording.humanoids(); first += step) {
          const std::size_t count = std::min(step, recording.humanoids() - first);
          const std::string path =
              OutputPath(out_dir, file.per_file == 0 ? file.path : GlbPartPath(file, first));
          Check(WriteCrowdGlb(
              file.per_file == 0 ? recording : recording.Part(first, count, first == 0), path,
              body));
        }
        break;
      }
      case OutputFormat::kStats: {
        const auto* statuses = static_cast<const HumanoidStatus*>(r.statuses.data());
        std::size_t flags[5] = {};
        for (std::size_t i = 0; i < walkers * scene.frames; ++i)
          for (int b = 0; b < 5; ++b) flags[b] += (statuses[i].flags >> b) & 1u;
        const double solved = static_cast<double>(walkers) * scene.frames;
        const nlohmann::json j = {
            {"scene", scene.name},
            {"backend", BackendName(scene.backend)},
            {"device", r.device},
            {"humanoids", walkers},
            {"frames", scene.frames},
            {"fps", scene.fps},
            {"motion", scene.clip ? scene.clip->name : std::string("walk")},
            {"solve_seconds", r.solve_s},
            {"humanoids_per_second", solved / r.solve_s},
            {"flags",
             {{"invalid", flags[0]},
              {"off_terrain", flags[1]},
              {"step_too_high", flags[2]},
              {"foot_off_ground", flags[3]},
              {"foot_unreached", flags[4]}}},
            {"pose_fnv1a", Hex(r.hash)},
        };
        Check(WriteBytes(OutputPath(out_dir, file.path), j.dump(2) + "\n"));
        break;
      }
    }
  }
}

py::dict RunScene(const std::shared_ptr<Scene>& scene_ptr, const py::object& backend,
                  const py::object& out_dir, unsigned threads) {
  Scene scene = *scene_ptr;  // the backend chosen here leaves the caller's scene as it was
  if (!backend.is_none()) scene.backend = ParseBackend(backend.cast<std::string>());
  const Rig& rig = scene.rig;
  Check(ValidateCrowdInputs(rig, scene.terrain));
  Check(ValidateCrowd(scene.crowd));
  const std::vector<Walker> walkers = MakeCrowd(scene.crowd);
  const std::size_t n = walkers.size();
  const auto frames = static_cast<py::ssize_t>(scene.frames);
  const auto pn = static_cast<py::ssize_t>(n);
  const auto joints = static_cast<py::ssize_t>(rig.joints.size());
  const auto chains = static_cast<py::ssize_t>(rig.chains.size());
  RunResult r{py::array(py::dtype::of<float>(), {frames, pn, joints, py::ssize_t{7}}),
              NewRecords<ChainStatus>({frames, pn, chains}),
              NewRecords<HumanoidStatus>({frames, pn})};
  auto* poses = static_cast<JointPose*>(r.poses.mutable_data());
  auto* chain_statuses = static_cast<ChainStatus*>(r.chain_statuses.mutable_data());
  auto* statuses = static_cast<HumanoidStatus*>(r.statuses.mutable_data());
  Error error;
  {
    py::gil_scoped_release release;
    std::unique_ptr<vk::Context> context;
    std::unique_ptr<vk::HumanoidSolver> solver;
    if (scene.backend == Backend::kVulkan) {
      vk::ContextDesc device;
      device.device_name = scene.device;
      error = vk::Context::Create(device, context);
      if (!error) error = vk::HumanoidSolver::Create(*context, rig, scene.terrain, {}, solver);
      if (!error) r.device = context->device().name;
    }
    HumanoidSession session(rig, scene.terrain, n);
    std::vector<Humanoid> humanoids;
    std::vector<glm::quat> locals;
    std::vector<HumanoidTarget> targets;
    for (std::uint32_t f = 0; f < scene.frames && !error; ++f) {
      const float time = static_cast<float>(f) / scene.fps;
      const float dt = f == 0 ? 0.0f : 1.0f / scene.fps;
      if (scene.clip)
        AnimateClipCrowd(rig, *scene.clip, scene.terrain, walkers, time, dt, humanoids, locals,
                         targets, threads);
      else
        AnimateCrowd(rig, scene.terrain, walkers, time, dt, humanoids, locals, targets, threads);
      const HumanoidOutput output{
          {poses + f * n * rig.joints.size(), n * rig.joints.size()},
          {chain_statuses + f * n * rig.chains.size(), n * rig.chains.size()},
          {statuses + f * n, n}};
      const auto start = std::chrono::steady_clock::now();
      error = solver ? solver->Solve(session, {humanoids, locals, targets}, output)
                     : cpu::SolveHumanoids(session, {humanoids, locals, targets}, output, threads);
      r.solve_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      r.hash = Fnv1a(r.hash, reinterpret_cast<const unsigned char*>(output.poses.data()),
                     output.poses.size_bytes());
    }
  }
  Check(std::move(error));
  if (!out_dir.is_none()) WriteOutputs(scene, out_dir.cast<std::string>(), r, n, walkers);
  py::dict result;
  result["poses"] = r.poses;
  result["chain_statuses"] = r.chain_statuses;
  result["statuses"] = r.statuses;
  result["pose_fnv1a"] = Hex(r.hash);
  result["solve_seconds"] = r.solve_s;
  result["device"] = r.device;
  return result;
}

constexpr const char* kRunSceneDoc = R"(Runs the scene: its crowd animated frame after frame,
each frame's ground states fed to the next, solved on `backend` ("cpu", "vulkan", or None: the
scene's), the CPU's solves and animation on `threads` threads (0: all cores).

Returns a dict: "poses", float32 (frames, walkers, joints, 7), each joint's world position and
rotation (x, y, z, w); "chain_statuses", crowdik.ChainStatus (frames, walkers, chains);
"statuses", crowdik.HumanoidStatus (frames, walkers), each with its ground state; "pose_fnv1a",
the hash `crowdik run` reports of the same poses; "solve_seconds"; "device". With out_dir, the
scene's outputs are written there as `crowdik run` writes them (the .glb, in parts where the
scene says, and the BVH; the stats with the figures above; the viewer page is crowdik run's).
Unlike crowdik run, a Vulkan run is not compared with the CPU reference as it goes.)";

}  // namespace

void BindScene(py::module_& m) {
  py::class_<Scene, std::shared_ptr<Scene>>(
      m, "Scene",
      "A scene file (docs/SCENE_FORMAT.md): the character, its motion, the ground, the crowd,\n"
      "how long, on which backend, what to write. From crowdik.load_scene. Setting count or\n"
      "frames fits the start area again where the file gave none, as crowdik run --count does.")
      .def_readwrite("name", &Scene::name)
      .def_property_readonly(
          "rig", [](const std::shared_ptr<Scene>& s) { return std::shared_ptr<Rig>(s, &s->rig); })
      .def_property_readonly(
          "terrain",
          [](const std::shared_ptr<Scene>& s) { return std::shared_ptr<Terrain>(s, &s->terrain); })
      .def_property(
          "count", [](const Scene& s) { return s.crowd.count; },
          [](Scene& s, std::uint32_t count) {
            s.crowd.count = count;
            Refit(s);
          })
      .def_property(
          "frames", [](const Scene& s) { return s.frames; },
          [](Scene& s, std::uint32_t frames) {
            if (frames == 0 || frames > kMaxSceneFrames)
              Refuse("frames: " + std::to_string(frames) + " is not in 1 to " +
                     std::to_string(kMaxSceneFrames));
            s.frames = frames;
            Refit(s);
          })
      .def_property(
          "seed", [](const Scene& s) { return s.crowd.seed; },
          [](Scene& s, std::uint64_t seed) { s.crowd.seed = seed; })
      .def_property_readonly("fps", [](const Scene& s) { return s.fps; })
      .def_property(
          "backend", [](const Scene& s) { return BackendName(s.backend); },
          [](Scene& s, const std::string& name) { s.backend = ParseBackend(name); })
      .def_property_readonly("motion",
                             [](const Scene& s) { return s.clip ? s.clip->name : "walk"; })
      .def(
          "animate",
          [](const Scene& s, std::uint32_t frame, unsigned threads) {
            Check(ValidateCrowdInputs(s.rig, s.terrain));
            Check(ValidateCrowd(s.crowd));
            const std::vector<Walker> walkers = MakeCrowd(s.crowd);
            std::vector<Humanoid> humanoids;
            std::vector<glm::quat> locals;
            std::vector<HumanoidTarget> targets;
            const float time = static_cast<float>(frame) / s.fps;
            const float dt = frame == 0 ? 0.0f : 1.0f / s.fps;
            {
              py::gil_scoped_release release;
              if (s.clip)
                AnimateClipCrowd(s.rig, *s.clip, s.terrain, walkers, time, dt, humanoids, locals,
                                 targets, threads);
              else
                AnimateCrowd(s.rig, s.terrain, walkers, time, dt, humanoids, locals, targets,
                             threads);
            }
            const auto n = static_cast<py::ssize_t>(walkers.size());
            py::array h = NewRecords<Humanoid>({n});
            py::array l(py::dtype::of<float>(),
                        {n, static_cast<py::ssize_t>(s.rig.joints.size()), py::ssize_t{4}});
            py::array t =
                NewRecords<HumanoidTarget>({n, static_cast<py::ssize_t>(s.rig.chains.size())});
            std::copy(humanoids.begin(), humanoids.end(), static_cast<Humanoid*>(h.mutable_data()));
            std::copy(locals.begin(), locals.end(), static_cast<glm::quat*>(l.mutable_data()));
            std::copy(targets.begin(), targets.end(),
                      static_cast<HumanoidTarget*>(t.mutable_data()));
            return py::make_tuple(h, l, t);
          },
          py::arg("frame"), py::arg("threads") = 0,
          "The crowd's animated input at `frame` (time frame / fps, the walk or the clip):\n"
          "(humanoids, locals, targets), the arrays the humanoid solvers take.");
  m.def("load_scene", &LoadSceneObject, py::arg("scene"), py::arg("base_dir") = py::none(),
        "Reads a scene file (a path), or a scene document given as a dict whose files are\n"
        "relative to base_dir (default: the current folder). Raises crowdik.Error naming the\n"
        "key, value or file at fault.");
  m.def("run_scene", &RunScene, py::arg("scene"), py::arg("backend") = py::none(),
        py::arg("out_dir") = py::none(), py::arg("threads") = 0, kRunSceneDoc);
}

}  // namespace crowdik::python
