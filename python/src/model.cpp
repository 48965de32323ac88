// Rigs, terrains, characters and sessions as Python objects, and the readers that make them.
#include "objects.h"

#include <crowdik/character.h>
#include <crowdik/scene.h>
#include <crowdik/write_file.h>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace crowdik::python {

FrameArrays CheckFrame(const Rig& rig, const py::handle& humanoids, const py::handle& locals,
                       const py::handle& targets) {
  FrameArrays frame{Records<Humanoid>(humanoids, "humanoids", false), Quats(locals, "locals"),
                    Records<HumanoidTarget>(targets, "targets", false)};
  const std::size_t n = frame.humanoids.size();
  if (frame.locals.size() != n * rig.joints.size())
    Refuse("locals: expected " + std::to_string(n * rig.joints.size()) + " quaternions (" +
           std::to_string(n) + " humanoids x " + std::to_string(rig.joints.size()) +
           " joints), got " + std::to_string(frame.locals.size()));
  if (frame.targets.size() != n * rig.chains.size())
    Refuse("targets: expected " + std::to_string(n * rig.chains.size()) + " records (" +
           std::to_string(n) + " humanoids x " + std::to_string(rig.chains.size()) +
           " chains), got " + std::to_string(frame.targets.size()));
  return frame;
}

HumanoidOutput HumanoidArrays::Output() {
  return {Records<JointPose>(poses, "poses", true),
          Records<ChainStatus>(chain_statuses, "chain_statuses", true),
          Records<HumanoidStatus>(statuses, "statuses", true)};
}

HumanoidArrays HumanoidOutputsOrNew(const Rig& rig, std::size_t count, const py::object& poses,
                                    const py::object& chain_statuses, const py::object& statuses) {
  const auto n = static_cast<py::ssize_t>(count);
  return {OutputOrNew<JointPose>(poses, "poses", {n, static_cast<py::ssize_t>(rig.joints.size())}),
          OutputOrNew<ChainStatus>(chain_statuses, "chain_statuses",
                                   {n, static_cast<py::ssize_t>(rig.chains.size())}),
          OutputOrNew<HumanoidStatus>(statuses, "statuses", {n})};
}

namespace {

// The terrain of a scene document's "terrain" object (docs/SCENE_FORMAT.md), files relative to
// base_dir: the scene reader's own rules and sentences.
std::shared_ptr<Terrain> LoadTerrain(const py::object& description,
                                     const std::filesystem::path& base_dir) {
  const std::string terrain =
      py::module_::import("json").attr("dumps")(description).cast<std::string>();
  Scene scene;
  Check(LoadScene(R"({"terrain": )" + terrain + R"(, "crowd": {"count": 1}})", base_dir, scene));
  return std::make_shared<Terrain>(std::move(scene.terrain));
}

std::shared_ptr<Terrain> TerrainFromHeights(const py::array& heights, float cell,
                                            const py::sequence& origin) {
  if (!heights.dtype().equal(py::dtype::of<float>()) || heights.ndim() != 2 ||
      !(heights.flags() & py::array::c_style))
    Refuse("heights: expected a C-contiguous float32 array (samples_z, samples_x), got dtype " +
           py::str(heights.dtype()).cast<std::string>());
  if (py::len(origin) != 3) Refuse("origin_ws: expected 3 numbers");
  auto terrain = std::make_shared<Terrain>();
  terrain->origin_ws = {origin[0].cast<float>(), origin[1].cast<float>(), origin[2].cast<float>()};
  terrain->cell = cell;
  terrain->samples_z = static_cast<std::uint32_t>(heights.shape(0));
  terrain->samples_x = static_cast<std::uint32_t>(heights.shape(1));
  const auto* data = static_cast<const float*>(heights.data());
  terrain->heights.assign(data, data + heights.size());
  Check(terrain->Validate());
  return terrain;
}

std::shared_ptr<Rig> ReadRig(const std::filesystem::path& path) {
  std::string json;
  Check(ReadFile(path, std::size_t{1} << 30, json));
  auto rig = std::make_shared<Rig>();
  Check(LoadRig(json, *rig));
  return rig;
}

// A numpy view of a session's ground states, the session's Python object its base.
py::array StatesView(py::object owner, Session& s) {
  const std::span<GroundState> states = s.session.states();
  return py::array(RecordDtype<GroundState>(), {static_cast<py::ssize_t>(states.size())},
                   states.data(), owner);
}

}  // namespace

void BindModel(py::module_& m) {
  py::class_<Rig, std::shared_ptr<Rig>>(m, "Rig",
                                        "A humanoid skeleton whose chains are legs, a spine and\n"
                                        "arms (crowdik::Rig): from crowdik.load_rig,\n"
                                        "crowdik.default_rig() or a character's .rig.")
      .def_property_readonly("joint_names", [](const Rig& r) { return r.joint_names; })
      .def_property_readonly("chain_names", [](const Rig& r) { return r.chain_names; })
      .def_property_readonly("joint_count", [](const Rig& r) { return r.joints.size(); })
      .def_property_readonly("chain_count", [](const Rig& r) { return r.chains.size(); })
      .def("joint_index", &Rig::JointIndex, py::arg("name"), "The joint's index, or -1.")
      .def("chain_index", &Rig::ChainIndex, py::arg("name"), "The chain's index, or -1.")
      .def("__repr__", [](const Rig& r) {
        return "<crowdik.Rig: " + std::to_string(r.joints.size()) + " joints, " +
               std::to_string(r.chains.size()) + " chains>";
      });
  m.def(
      "default_rig", [] { return std::make_shared<Rig>(DefaultHumanoidRig()); },
      "The humanoid shipped with crowdik: 22 joints, legs, arms and spine.");
  m.def("load_rig", &ReadRig, py::arg("path"),
        "Reads a rig file (docs/RIG_FORMAT.md). Raises crowdik.Error naming the bad key, joint\n"
        "or chain.");

  py::class_<Terrain, std::shared_ptr<Terrain>>(
      m, "Terrain",
      "A heightfield (crowdik::Terrain): heights[z, x] at origin_ws + (x cell, 0, z cell), plus\n"
      "origin_ws.y. Made from heights (a float32 array, samples_z x samples_x) or read with\n"
      "crowdik.load_terrain.")
      .def(py::init(&TerrainFromHeights), py::arg("heights"), py::arg("cell"),
           py::arg("origin_ws") = std::vector<float>{0.0f, 0.0f, 0.0f})
      .def_property_readonly("cell", [](const Terrain& t) { return t.cell; })
      .def_property_readonly("origin_ws",
                             [](const Terrain& t) {
                               return py::make_tuple(t.origin_ws.x, t.origin_ws.y, t.origin_ws.z);
                             })
      .def_property_readonly(
          "heights",
          [](const Terrain& t) {
            py::array a(
                py::dtype::of<float>(),
                {static_cast<py::ssize_t>(t.samples_z), static_cast<py::ssize_t>(t.samples_x)},
                t.heights.data());
            return a;  // a copy: a solver holds the terrain it was given
          },
          "A copy of the heights, (samples_z, samples_x).");
  m.def("load_terrain", &LoadTerrain, py::arg("terrain"), py::arg("base_dir") = ".",
        "The ground a scene file's \"terrain\" object describes (docs/SCENE_FORMAT.md): a dict\n"
        "such as {\"type\": \"png\", \"file\": \"hills.png\", \"cell\": 0.1, \"height\": 3} or\n"
        "{\"type\": \"stairs\", \"steps\": 6}; files relative to base_dir, and inside it.");

  py::class_<Character, std::shared_ptr<Character>>(
      m, "Character",
      "A skinned humanoid read from a glTF file through its role map (crowdik::Character).")
      .def_property_readonly(
          "rig",
          [](const std::shared_ptr<Character>& c) { return std::shared_ptr<Rig>(c, &c->rig); })
      .def_readonly("height", &Character::height, "Metres, at the rest pose.")
      .def_readonly("leg_length", &Character::leg_length, "Metres, the longer leg's.")
      .def_readonly("units", &Character::units, "The file's unit in metres.")
      .def_readonly("inferred", &Character::inferred, "What the automatic role map inferred.")
      .def_readonly("notes", &Character::notes)
      .def_property_readonly("report", [](const Character& c) { return CharacterReport(c); });
  m.def(
      "load_character",
      [](const std::filesystem::path& gltf, const py::object& roles, float height, bool node_pose) {
        auto character = std::make_shared<Character>();
        const std::filesystem::path roles_path =
            roles.is_none() ? std::filesystem::path() : roles.cast<std::filesystem::path>();
        Check(ReadGltfCharacter(gltf, roles_path, {.node_pose = node_pose, .height = height},
                                *character));
        return character;
      },
      py::arg("gltf"), py::arg("roles") = py::none(), py::arg("height") = 0.0f,
      py::arg("node_pose") = false,
      "Reads a glTF character (.gltf or .glb) through its role map file; without `roles`, the\n"
      "role map is inferred from the file's joints (docs/CHARACTER_FORMAT.md). `height` (metres,\n"
      "0: the file's size) scales it; node_pose takes the nodes' pose as the rest pose.");

  py::class_<Session>(
      m, "HumanoidSession",
      "One crowd on one rig and one terrain, frame after frame (crowdik::HumanoidSession):\n"
      "each solve of the session takes its ground states and keeps the solved frame's for the\n"
      "next. `states` is a writable view of them (crowdik.GroundState records): zero one for a\n"
      "walker that teleports.")
      .def(py::init([](std::shared_ptr<const Rig> rig, std::shared_ptr<const Terrain> terrain,
                       std::size_t count) {
             return std::make_unique<Session>(std::move(rig), std::move(terrain), count);
           }),
           py::arg("rig"), py::arg("terrain"), py::arg("count"))
      .def_property_readonly(
          "states", [](py::object self) { return StatesView(self, self.cast<Session&>()); })
      .def_property_readonly("count", [](const Session& s) { return s.session.states().size(); })
      .def_property_readonly("rig",
                             [](const Session& s) { return std::const_pointer_cast<Rig>(s.rig); })
      .def_property_readonly(
          "terrain", [](const Session& s) { return std::const_pointer_cast<Terrain>(s.terrain); });

  m.def(
      "_write_bytes",
      [](const std::string& path, const py::bytes& bytes) {
        const std::string_view view = bytes;
        Error error;
        {
          py::gil_scoped_release release;
          error = WriteBytes(path, view);
        }
        Check(std::move(error));
      },
      py::arg("path"), py::arg("data"),
      "Writes the bytes to path whole or not at all: PATH.part, created new and never through a\n"
      "link, then renamed (docs/SECURITY.md, \"What crowdik writes\").");
}

}  // namespace crowdik::python
