// Corpus rows of the user's own inputs (crowdik::io): scene files (LoadScene, the files they
// name read from tests/corpus/data/), PNG heightfields (LoadPngHeightfield on the files of
// tests/corpus/data/, written by scripts/make_heightfields.py) and glTF mesh grounds
// (LoadGltfHeightfield). Each bad input must be refused with one sentence naming it, and the
// scene or terrain left as it was; the good ones load. The characters' and clips' rows:
// corpus_characters_test.cpp.
#include "corpus_files.h"

#include <crowdik/heightfield.h>
#include <crowdik/scene.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace crowdik::corpus {

namespace {

const std::filesystem::path kData = CROWDIK_CORPUS_DATA;
// The shipped scene's folder, which holds the test characters (a scene names only files in its
// own folder or below).
const std::filesystem::path kSceneDir = CROWDIK_SCENE_DIR;

struct SceneRow {
  std::string name;
  std::string text;  // the scene file's text
  Expected expected;
  std::filesystem::path base = kData;  // the scene file's folder: where the files it names are
};

std::string CheckScene(const SceneRow& row) {
  Scene scene;
  scene.name = "untouched";
  const Error error = LoadScene(row.text, row.base, scene);
  std::string report = CheckError(row.expected, error, "LoadScene");
  if (error && scene.name != "untouched") report += "LoadScene changed the scene it refused\n";
  if (!error && (ValidateRig(scene.rig) || scene.terrain.Validate()))
    report += "LoadScene gave a rig or terrain that does not validate\n";
  return report;
}

// A scene of the course terrain with `more` keys added at its top level.
std::string Course(const std::string& more = "") {
  return R"({"terrain": {"type": "course"})" + (more.empty() ? "" : ", " + more) + "}";
}
std::string Png(const std::string& file, const std::string& more = "") {
  return R"({"terrain": {"type": "png", "file": ")" + file + "\"" +
         (more.empty() ? "" : ", " + more) + "}}";
}

// The tall test character, of a scene in scenes/ (base kSceneDir).
const std::string kTall =
    R"("character": {"gltf": "characters/tall.gltf", "roles": "characters/tall.roles.json"})";

std::vector<SceneRow> SceneRows() {
  const Expected missing = Refused("cannot read ", ErrorCode::kIo);
  return {
      {"scene.minimal.course", Course(), Solved()},
      // A ground of 1 m x 0.5 m has room for one walker.
      {"scene.png.3x2",
       R"({"terrain": {"type": "png", "file": "heightfield_3x2.png", "cell": 0.5, "height": 2},
           "crowd": {"count": 1}})",
       Solved()},
      {"scene.everything",
       Course(R"("name": "all", "comment": "every key", "character": {"rig": "small_rig.json"},
                 "crowd": {"count": 10, "seed": 18446744073709551615, "area_min": [0.5, -1],
                 "area_max": [1, 1], "scale": [1, 1], "speed": [0, 20], "max_heading": 180,
                 "spacing": 0.2},
                 "frames": 1, "fps": 1000, "backend": "cpu", "device": "llvmpipe", "check": 0,
                 "outputs": {"glb": "a.glb", "glb_count": 1, "viewer": true, "bvh": "a.bvh",
                 "stats": "s.json"})"),
       Solved()},
      {"scene.not_json", "{\"terrain\": ", Refused("scene JSON: [json.exception.parse_error")},
      {"scene.top_level_array", "[]", Refused("a scene must be an object")},
      {"scene.no_terrain", "{}", Refused("a scene has no 'terrain'")},
      {"scene.misspelt_key", Course(R"("frmaes": 10)"),
       Refused("a scene has an unknown key 'frmaes' (did you mean 'frames'?)")},
      {"scene.misspelt_output", Course(R"("outputs": {"bhv": "a.bvh"})"),
       Refused("outputs has an unknown key 'bhv' (did you mean 'bvh'?)")},
      {"scene.misspelt_crowd_key", Course(R"("crowd": {"cuont": 5})"),
       Refused("crowd has an unknown key 'cuont' (did you mean 'count'?)")},
      {"scene.duplicate_key", Course(R"("fps": 30, "fps": 60)"),
       Refused("key 'fps' appears twice in one object")},
      {"scene.terrain.unknown_type", R"({"terrain": {"type": "moon"}})",
       Refused("terrain type must be course, plane, stairs, slope, png or gltf, not 'moon'")},
      {"scene.terrain.key_of_another_type", R"({"terrain": {"type": "course", "angle": 5}})",
       Refused("terrain 'course' has an unknown key 'angle'")},
      {"scene.terrain.plane_too_many_cells",
       R"({"terrain": {"type": "plane", "length": 1000, "cell": 0.01}})",
       Refused("terrain 'plane': length and depth may be at most 4096 cells")},
      {"scene.terrain.png_missing_file", Png("no_such_heightfield.png"), missing},
      {"scene.motion.clip",
       Course(kTall + R"(, "motion": {"clip": "run", "rate": [0.5, 2]}, "crowd": {"count": 10},
                        "frames": 60)"),
       Solved(), kSceneDir},
      {"scene.motion.misspelt_key", Course(kTall + R"(, "motion": {"clpi": "walk"})"),
       Refused("motion has an unknown key 'clpi' (did you mean 'clip'?)"), kSceneDir},
      {"scene.motion.no_clip", Course(kTall + R"(, "motion": {})"), Refused("motion has no 'clip'"),
       kSceneDir},
      {"scene.motion.clip_empty", Course(kTall + R"(, "motion": {"clip": ""})"),
       Refused("motion clip must name an animation, not be empty"), kSceneDir},
      {"scene.motion.crowd_speed",
       Course(kTall + R"(, "motion": {"clip": "walk"}, "crowd": {"speed": [1, 2]})"),
       Refused("crowd speed is the built-in walk's: a clip's crowd plays it at the motion's rate"),
       kSceneDir},
      {"scene.motion.rate_zero", Course(kTall + R"(, "motion": {"clip": "walk", "rate": [0, 1]})"),
       Refused("motion rate must be [min, max] with 0.01"), kSceneDir},
      {"scene.motion.too_fast", Course(kTall + R"(, "motion": {"clip": "run", "rate": [1, 10]})"),
       Refused("motion rate makes the clip's walkers faster than 20 m/s"), kSceneDir},
      {"scene.motion.rig_character_without_gltf",
       Course(R"("character": {"rig": "small_rig.json"}, "motion": {"clip": "walk"})"),
       Refused("motion gltf must name the clip's file: the character is not a glTF file")},
      {"scene.motion.missing_file",
       Course(kTall + R"(, "motion": {"clip": "walk", "gltf": "no_such_clip.glb"})"), missing,
       kSceneDir},
      {"scene.motion.clip_for_another_skeleton",
       Course(kTall + R"(, "motion": {"clip": "walk", "gltf": "characters/stocky.gltf"})"),
       Refused("stocky.gltf: clip 'walk' is for another skeleton"), kSceneDir},
      {"scene.terrain.gltf_mesh",
       R"({"terrain": {"type": "gltf", "file": "heightfield_mesh.gltf", "cell": 0.1},
           "crowd": {"count": 1}})",
       Solved()},
      {"scene.terrain.gltf_not_gltf",
       R"({"terrain": {"type": "gltf", "file": "heightfield_3x2.png"}})",
       Refused("terrain 'gltf' file heightfield_3x2.png: glTF file: ")},
      {"scene.terrain.gltf_missing_file",
       R"({"terrain": {"type": "gltf", "file": "no_such_ground.glb"}})", missing},
      {"scene.terrain.png_directory", Png("."), Refused("is not a regular file")},
      {"scene.terrain.png_8_bit", Png("heightfield_gray8.png"),
       Refused("file heightfield_gray8.png: heightfield PNG must be 16-bit grayscale; this one "
               "is 8-bit with 1 channel")},
      {"scene.terrain.png_cell_zero", Png("heightfield_3x2.png", R"("cell": 0)"),
       Refused("terrain 'png' cell must be in (0")},
      {"scene.terrain.png_origin_nan", Png("heightfield_3x2.png", R"("origin": [0, NaN, 0])"),
       Refused("scene JSON: [json.exception.parse_error")},
      {"scene.terrain.png_origin_far", Png("heightfield_3x2.png", R"("origin": [2e6, 0, 0])"),
       Refused("heightfield origin must be finite, within 1e6 m")},
      {"scene.character.missing_rig", Course(R"("character": {"rig": "no_such_rig.json"})"),
       missing},
      {"scene.character.bad_rig", Course(R"("character": {"rig": "misspelt_top_key.json"})"),
       Refused("character rig misspelt_top_key.json: a rig has an unknown key")},
      {"scene.character.not_json_rig", Course(R"("character": {"rig": "not_json.txt"})"),
       Refused("character rig not_json.txt: rig JSON:")},
      {"scene.crowd.count_zero", Course(R"("crowd": {"count": 0})"),
       Refused("crowd count must be at least 1")},
      {"scene.crowd.count_past_max", Course(R"("crowd": {"count": 4194305})"),
       Refused("crowd count must be a whole number from 0 to 4194304")},
      {"scene.crowd.count_negative", Course(R"("crowd": {"count": -1})"),
       Refused("crowd count must be a whole number")},
      {"scene.crowd.seed_negative", Course(R"("crowd": {"seed": -1})"),
       Refused("crowd seed must be a whole number")},
      {"scene.crowd.area_half", Course(R"("crowd": {"area_min": [0, 0]})"),
       Refused("crowd area_min and area_max must be given together")},
      {"scene.crowd.area_inverted", Course(R"("crowd": {"area_min": [2, 0], "area_max": [1, 1]})"),
       Refused("crowd area_min must not be beyond area_max")},
      {"scene.crowd.area_too_small",
       Course(R"("crowd": {"count": 100, "area_min": [0, -0.5], "area_max": [2, 0.5]})"),
       Refused("a crowd of 100 walkers does not fit its start area of 2 m x 1 m at a spacing of "
               "0.45 m (it holds ")},
      {"scene.crowd.fitted_too_small", Course(R"("crowd": {"count": 1000})"),
       Refused("a crowd of 1000 walkers does not fit its start area of 10.2 m x 1.84 m at a "
               "spacing of 0.45 m")},
      {"scene.crowd.spacing_negative", Course(R"("crowd": {"spacing": -0.1})"),
       Refused("crowd spacing must be")},
      {"scene.crowd.scale_inverted", Course(R"("crowd": {"scale": [1.2, 0.8]})"),
       Refused("crowd scale must be [min, max]")},
      {"scene.crowd.speed_past_max", Course(R"("crowd": {"speed": [1, 21]})"),
       Refused("crowd speed must be [min, max]")},
      {"scene.frames.zero", Course(R"("frames": 0)"), Refused("frames must be at least 1")},
      {"scene.frames.fraction", Course(R"("frames": 2.5)"),
       Refused("frames must be a whole number")},
      {"scene.fps.zero", Course(R"("fps": 0)"), Refused("fps must be in [1")},
      {"scene.fps.tiny", Course(R"("fps": 1e-40)"), Refused("fps must be in [1")},
      {"scene.terrain.course_cell_too_fine", R"({"terrain": {"type": "course", "cell": 0.001}})",
       Refused("terrain 'course' cell must be in [0.004")},
      {"scene.key.16_mib", "{\"" + std::string(16 << 20, 'k') + "\": 1}",
       Refused("a scene file may have at most 16 MiB")},
      {"scene.key.1_mib", "{\"" + std::string(1 << 20, 'k') + "\": 1, \"terrain\": {}}",
       Refused("a scene has an unknown key "
               "'kkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkk...'")},
      {"scene.fps.string", Course(R"("fps": "60")"), Refused("fps must be a number")},
      {"scene.backend.unknown", Course(R"("backend": "metal")"),
       Refused("backend must be vulkan or cpu, not 'metal'")},
      {"scene.outputs.viewer_without_glb", Course(R"("outputs": {"viewer": true})"),
       Refused("outputs viewer needs outputs glb")},
      {"scene.outputs.viewer_not_flag", Course(R"("outputs": {"glb": "a.glb", "viewer": 1})"),
       Refused("outputs viewer must be true or false")},
      {"scene.outputs.empty_path", Course(R"("outputs": {"bvh": ""})"),
       Refused("outputs bvh must not be empty")},
      {"scene.outputs.absolute_path", Course(R"("outputs": {"stats": "/home/u/.profile"})"),
       Refused("outputs stats must be a path within the output directory, not '/home/u/.profile'")},
      {"scene.outputs.parent_path", Course(R"("outputs": {"glb": "out/../../x.glb"})"),
       Refused("outputs glb must be a path within the output directory")},
      {"scene.outputs.one_file_twice", Course(R"("outputs": {"glb": "a", "stats": "./a"})"),
       Refused("outputs glb and outputs stats are both 'a': name them apart")},
      // Files from strangers (docs/SECURITY.md): outputs that would overwrite the viewer's own
      // files, names that would carry markup into the page, the writers' part names.
      {"scene.outputs.glb_is_viewer_js",
       Course(R"("outputs": {"glb": "viewer.js", "viewer": true})"),
       Refused("outputs glb and the viewer script of outputs glb are both 'viewer.js'")},
      {"scene.outputs.stats_is_viewer_page",
       Course(R"("outputs": {"glb": "crowd.glb", "viewer": true, "stats": "crowd.html"})"),
       Refused("the viewer page of outputs glb and outputs stats are both 'crowd.html'")},
      {"scene.outputs.markup_in_name",
       Course(R"json("outputs": {"glb": "crowd.glb\" onload=\"alert(1)", "viewer": true})json"),
       Refused("outputs glb may hold only letters, digits, '.', '_', '-' and '/'")},
      {"scene.outputs.part_name", Course(R"("outputs": {"stats": "stats.json.part"})"),
       Refused("outputs stats must not end in .part or .probe")},
      {"scene.files.png_climbs_out", Png("../outside.png"),
       Refused(
           "terrain 'png' file '../outside.png' is outside the folder of the file that names it")},
      {"scene.files.png_absolute", Png("/etc/passwd"),
       Refused("terrain 'png' file '/etc/passwd' is an absolute path")},
      {"scene.files.ground_climbs_out",
       R"({"terrain": {"type": "gltf", "file": "../../../scenes/characters/tall.gltf"}})",
       Refused("terrain 'gltf' file '../../../scenes/characters/tall.gltf' is outside the folder")},
      {"scene.files.character_climbs_out",
       Course(R"("character": {"gltf": "../hills.png", "roles": "tall.roles.json"})"),
       Refused("character gltf '../hills.png' is outside the folder"), kSceneDir / "characters"},
      {"scene.files.rig_absolute", Course(R"("character": {"rig": "/etc/passwd"})"),
       Refused("character rig '/etc/passwd' is an absolute path")},
      {"scene.outputs.glb_too_large",
       Course(R"("crowd": {"count": 1000}, "frames": 10000, "outputs": {"glb": "a.glb",
                 "glb_count": 1000})"),
       Refused("outputs glb: 1000 humanoids of 22 joints over 10000 frames make 5874 MiB")},
      {"scene.outputs.glb_largest",
       Course(R"("crowd": {"count": 1000, "spacing": 0}, "frames": 5000, "outputs": {"glb": "a.glb",
                 "glb_count": 1000})"),
       Solved()},
      {"scene.outputs.glb_count_zero", Course(R"("outputs": {"glb": "a.glb", "glb_count": 0})"),
       Refused("outputs glb_count must be at least 1")},
      {"scene.outputs.glb_body_unknown",
       Course(R"("outputs": {"glb": "a.glb", "glb_body": "capsules"})"),
       Refused("outputs glb_body must be \"character\" or \"boxes\", not 'capsules'")},
      {"scene.outputs.glb_per_file_zero",
       Course(R"("outputs": {"glb": "a.glb", "glb_per_file": 0})"),
       Refused("outputs glb_per_file must be at least 1")},
      {"scene.outputs.glb_per_file_without_glb", Course(R"("outputs": {"glb_per_file": 10})"),
       Refused("outputs glb_per_file needs outputs glb")},
      {"scene.outputs.glb_per_file_with_viewer",
       Course(R"("outputs": {"glb": "a.glb", "glb_per_file": 10, "viewer": true})"),
       Refused("outputs viewer shows one .glb, and glb_per_file writes several: drop one")},
      {"scene.outputs.glb_part_named_by_another",
       Course(R"("outputs": {"glb": "a.glb", "glb_per_file": 10, "stats": "a/a_0000.glb"})"),
       Refused("a part of outputs glb and outputs stats are both 'a/a_0000.glb'")},
      {"scene.outputs.glb_body_without_glb", Course(R"("outputs": {"glb_body": "boxes"})"),
       Refused("outputs glb_body needs outputs glb")},
  };
}

struct HeightfieldRow {
  std::string name;
  std::string file;  // in tests/corpus/data/
  Expected expected;
};

std::string CheckHeightfield(const HeightfieldRow& row) {
  std::string bytes;
  if (Error error = ReadFile(kData / row.file, std::size_t{1} << 20, bytes))
    return "cannot read the row's file: " + error.message + "\n";
  Terrain terrain;
  terrain.cell = 0.125f;  // not the default: a refusal must leave it
  const Error error = LoadPngHeightfield(
      {reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, {}, terrain);
  std::string report = CheckError(row.expected, error, "LoadPngHeightfield");
  if (error && terrain.cell != 0.125f) report += "the refused load changed the terrain\n";
  return report;
}

struct MeshRow {
  std::string name;
  std::function<std::string()> gltf;
  float cell;
  Expected expected;
};

std::function<std::string()> Mesh(JsonEdit edit = {}) {
  return Edited(kData / "heightfield_mesh.gltf", std::move(edit));
}

std::string CheckMesh(const MeshRow& row) {
  const std::string bytes = row.gltf();
  Terrain terrain;
  terrain.cell = 0.125f;
  const Error error =
      LoadGltfHeightfield({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()},
                          kData, row.cell, glm::vec3(0.0f), terrain);
  std::string report = CheckError(row.expected, error, "LoadGltfHeightfield");
  if (error && terrain.cell != 0.125f) report += "the refused load changed the terrain\n";
  return report;
}

std::vector<MeshRow> MeshRows() {
  using nlohmann::json;
  return {
      {"heightfield.mesh.steps", Mesh(), 0.1f, Solved()},
      {"heightfield.mesh.not_gltf", [] { return std::string("solid ground\n"); }, 0.1f,
       Refused("glTF file: ")},
      {"heightfield.mesh.no_meshes", Mesh([](json& d) {
         for (json& n : d["nodes"]) n.erase("mesh");
       }),
       0.1f, Refused("glTF file has no triangles to make ground of")},
      {"heightfield.mesh.points_only", Mesh([](json& d) {
         for (json& m : d["meshes"]) m["primitives"][0]["mode"] = 0;
       }),
       0.1f, Refused("glTF file has no triangles to make ground of")},
      {"heightfield.mesh.index_past_vertices",
       Mesh([](json& d) { d["accessors"][1]["componentType"] = 5125; }), 0.1f,
       Refused("mesh 'ground' indices: accessor 1 reads past its buffer view or buffer")},
      {"heightfield.mesh.accessor_past_view",
       Mesh([](json& d) { d["accessors"][0]["count"] = 40; }), 0.1f,
       Refused("mesh 'ground' POSITION: accessor 0 reads past its buffer view or buffer")},
      {"heightfield.mesh.position_not_float",
       Mesh([](json& d) { d["accessors"][0]["componentType"] = 5123; }), 0.1f,
       Refused("mesh 'ground' POSITION must be an accessor of float VEC3")},
      {"heightfield.mesh.node_mesh_missing", Mesh([](json& d) { d["nodes"][1]["mesh"] = 9; }), 0.1f,
       Refused("glTF node 'box' names a mesh that does not exist")},
      {"heightfield.mesh.far_vertex", Mesh([](json& d) {
         d["nodes"][1]["translation"] = {2e6, 0, 0};
       }),
       0.1f, Refused("mesh 'box' has a vertex beyond 1e6 m or not finite")},
      {"heightfield.mesh.too_many_samples", Mesh(), 0.0005f,
       Refused("samples a side; use a larger cell")},
      {"heightfield.mesh.cell_zero", Mesh(), 0.0f,
       Refused("mesh heightfield cell must be in (0, 100] m")},
      // The ground as one strip and the box top as a fan: the same heightfield.
      {"heightfield.mesh.strip_and_fan", Mesh([](json& d) {
         d["meshes"][0]["primitives"][0]["mode"] = 5;
         d["meshes"][1]["primitives"][0]["mode"] = 6;
       }),
       0.1f, Solved()},
      // 100,000 nodes naming one mesh: 200,000 triangles, each over the 4 m x 2 m ground at
      // 1 cm, 80,000 samples.
      {"heightfield.mesh.one_mesh_everywhere", Mesh([](json& d) {
         for (int k = 0; k < 100000; ++k) d["nodes"].push_back({{"mesh", 0}});
       }),
       0.01f, Refused("the meshes' triangles cover more than 2^30 samples between them")},
      {"heightfield.mesh.too_many_triangles", Mesh([](json& d) {
         for (int k = 0; k < 1100000; ++k) d["nodes"].push_back({{"mesh", 1}});
       }),
       0.1f, Refused("the meshes have more than 2097152 triangles")},
  };
}

std::vector<HeightfieldRow> HeightfieldRows() {
  return {
      {"heightfield.png.3x2", "heightfield_3x2.png", Solved()},
      {"heightfield.png.gray8", "heightfield_gray8.png",
       Refused("heightfield PNG must be 16-bit grayscale; this one is 8-bit with 1 channel")},
      {"heightfield.png.rgb16", "heightfield_rgb16.png",
       Refused("heightfield PNG must be 16-bit grayscale; this one is 16-bit with 3 channels")},
      {"heightfield.png.gray_alpha16", "heightfield_gray_alpha16.png",
       Refused("heightfield PNG must be 16-bit grayscale; this one is 16-bit with 2 channels")},
      {"heightfield.png.1x5", "heightfield_1x5.png",
       Refused("heightfield PNG is 1 x 5 pixels; each side must be 2 to 4097")},
      {"heightfield.png.truncated", "heightfield_truncated.png",
       Refused("heightfield PNG cannot be decoded")},
      {"heightfield.png.not_png", "heightfield_not_png.png",
       Refused("heightfield PNG is not a PNG image")},
      {"heightfield.png.empty", "empty.json", Refused("heightfield PNG is not a PNG image")},
      // 128 KiB that inflate to 128 MiB: stb_image's allocations are capped (80 MiB a block).
      {"heightfield.png.zlib_bomb", "heightfield_zlib_bomb.png",
       Refused("heightfield PNG cannot be decoded (outofmem)")},
      // Found by fuzz_heightfield: a first IDAT chunk of length 0, where stb_image calls
      // memcpy(NULL, p, 0) (io/CMakeLists.txt); the rest is not a valid image.
      {"heightfield.png.empty_idat", "heightfield_empty_idat.png",
       Refused("heightfield PNG cannot be decoded")},
  };
}

[[maybe_unused]] const bool kScenes = Register(SceneRows(), "scenes", &CheckScene);
[[maybe_unused]] const bool kHeightfields =
    Register(HeightfieldRows(), "heightfields", &CheckHeightfield);
[[maybe_unused]] const bool kMeshes = Register(MeshRows(), "heightfields", &CheckMesh);

}  // namespace

}  // namespace crowdik::corpus
