// Scene files (crowdik/scene.h): JSON to a Scene, every key checked by the readers rig files use
// (json_reader.h), the files a scene names read relative to it. docs/SCENE_FORMAT.md is the
// format's reference; its keys, defaults and ranges are the ones below.
#include <crowdik/scene.h>

#include <crowdik/character.h>
#include <crowdik/heightfield.h>

#include "file_rules.h"
#include "json_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <span>
#include <string>

namespace crowdik {

namespace {

using namespace json_reader;

constexpr float kDegree = std::numbers::pi_v<float> / 180.0f;
// A heightfield image may be this large on disk (a 4097 x 4097 16-bit PNG stored without
// compression is 32 MiB).
constexpr std::size_t kMaxPngBytes = std::size_t{64} << 20;

// An Error from inside the reader (a file that cannot be read, a heightfield refused), thrown
// to the reader's boundary as it is.
void Throw(Error error) {
  if (error) throw ReadError(std::move(error));
}

float NumberIn(const json& j, const std::string& what, float lo, float hi, bool open_lo = false) {
  const float v = Number(j, what);
  if (v < lo || v > hi || (open_lo && v == lo))
    throw ReadError(what + " must be in " + (open_lo ? "(" : "[") + std::to_string(lo) + ", " +
                    std::to_string(hi) + "]");
  return v;
}

// An optional number of `j`, `fallback` when absent.
float OptionalIn(const json& j, const char* key, const std::string& what, float fallback, float lo,
                 float hi, bool open_lo = false) {
  return j.contains(key) ? NumberIn(j[key], what + " " + key, lo, hi, open_lo) : fallback;
}

glm::vec2 Pair(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 2) throw ReadError(what + " must be an array of 2 numbers");
  return {Number(j[0], what), Number(j[1], what)};
}

// [min, max] within [lo, hi].
glm::vec2 Range(const json& j, const std::string& what, float lo, float hi) {
  const glm::vec2 r = Pair(j, what);
  if (r.x > r.y || r.x < lo || r.y > hi)
    throw ReadError(what + " must be [min, max] with " + std::to_string(lo) +
                    " <= min <= max <= " + std::to_string(hi));
  return r;
}

std::string Path(const json& j, const std::string& what) {
  std::string path = Text(j, what);
  if (path.empty()) throw ReadError(what + " must not be empty");
  return path;
}

// An output's file name: relative, and within the output directory (no "..": a scene from
// someone else must not write over a file elsewhere).
std::string OutputPath(const json& j, const std::string& what) {
  std::string path = Path(j, what);
  const std::filesystem::path p(path);
  if (p.is_absolute())
    throw ReadError(what + " must be a path within the output directory, not '" + path + "'");
  for (const auto& part : p.lexically_normal())
    if (part == "..")
      throw ReadError(what + " must be a path within the output directory, not '" + path + "'");
  // Output names go into the viewer page's HTML and onto the terminal: a small alphabet keeps
  // them inert in both.
  for (const char c : path)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-' &&
        c != '/')
      throw ReadError(what + " may hold only letters, digits, '.', '_', '-' and '/': rename '" +
                      path + "'");
  // The writers' own files beside an output (write_file.h).
  if (p.extension() == ".part" || p.extension() == ".probe")
    throw ReadError(what + " must not end in .part or .probe, the names crowdik writes through");
  return path;
}

// The character: a rig file, or a glTF character, with its role map or with one inferred (its
// file kept in `gltf`, where clips may come from), read at its bind pose or its node pose and
// scaled to `height` metres when given.
Character ReadCharacter(const json& j, const std::filesystem::path& base,
                        std::filesystem::path& gltf) {
  Keys(j, "character", {"rig", "gltf", "roles", "height", "pose"});
  Character character;
  character.rig = DefaultHumanoidRig();
  if (j.contains("rig")) {
    if (j.contains("gltf") || j.contains("roles"))
      throw ReadError("character names a rig or a glTF file with its roles, not both");
    if (j.contains("height") || j.contains("pose"))
      throw ReadError(
          "character height and pose are a glTF character's: a rig file is in metres "
          "at its rest pose already");
    const std::string file = Path(j["rig"], "character rig");
    std::string text;
    Throw(ReadFile(file_rules::Inside(base, file, "character rig"), kMaxDocumentBytes, text));
    if (Error error = LoadRig(text, character.rig))
      throw ReadError(Error(error.code, "character rig " + file + ": " + error.message));
    return character;
  }
  if (!j.contains("gltf")) {
    for (const char* key : {"roles", "height", "pose"})
      if (j.contains(key))
        throw ReadError(std::string("character ") + key +
                        " needs the character's glTF file (character gltf)");
    return character;
  }
  CharacterOptions options;
  if (j.contains("height")) {
    options.height = Number(j["height"], "character height");
    if (options.height < 0.1f || options.height > 10.0f)
      throw ReadError("character height must be in [0.1, 10] m");
  }
  if (j.contains("pose")) {
    const std::string pose = Text(j["pose"], "character pose");
    if (pose != "bind" && pose != "node")
      throw ReadError("character pose must be \"bind\" or \"node\", not '" + pose + "'");
    options.node_pose = pose == "node";
  }
  gltf = file_rules::Inside(base, Path(j["gltf"], "character gltf"), "character gltf");
  const std::filesystem::path roles =
      j.contains("roles")
          ? file_rules::Inside(base, Path(j["roles"], "character roles"), "character roles")
          : std::filesystem::path();
  Throw(ReadGltfCharacter(gltf, roles, options, character));
  return character;
}

// The clip the crowd plays, from the character's glTF file or another; its playback rates. The
// clip is an animation's name, or its index as a whole number (passed on as its decimal text).
Clip ReadMotion(const json& j, const std::filesystem::path& base, const Character& character,
                const std::filesystem::path& character_gltf, glm::vec2& rate) {
  Keys(j, "motion", {"clip", "gltf", "rate"});
  const json& clip_key = Field(j, "clip", "motion");
  std::string name;
  if (clip_key.is_number()) {
    if (!clip_key.is_number_unsigned() || clip_key.get<std::uint64_t>() >= (1u << 20))
      throw ReadError(
          "motion clip must be an animation's name or its index, a whole number "
          "from 0");
    name = std::to_string(clip_key.get<std::uint64_t>());
  } else {
    name = Text(clip_key, "motion clip");
    if (name.empty()) throw ReadError("motion clip must name an animation, not be empty");
  }
  std::filesystem::path file = character_gltf;
  if (j.contains("gltf"))
    file = file_rules::Inside(base, Path(j["gltf"], "motion gltf"), "motion gltf");
  if (file.empty())
    throw ReadError("motion gltf must name the clip's file: the character is not a glTF file");
  rate = j.contains("rate") ? Range(j["rate"], "motion rate", 0.01f, 10.0f) : glm::vec2(0.9f, 1.1f);
  Clip clip;
  Throw(ReadGltfClip(file, character, name, clip));
  return clip;
}

// The built-in walk's strides (1.25 s a cycle at its speed: crowd.h's kCycleSeconds) must be
// within the reach of a glTF character's legs: the feet a quarter stride ahead of and behind
// the hips at double support, so a quarter stride of the fastest walker, at most 90 % of the
// leg's length (both scale with the walker's scale). A character from a file in other units,
// or a doll's size, is refused here rather than walked in the splits.
void CheckStride(const Scene& scene, float leg_length) {
  if (scene.clip || !(leg_length > 0.0f)) return;
  const float quarter = 0.25f * 1.25f * scene.crowd.max_speed;
  if (quarter > 0.9f * leg_length)
    throw ReadError("crowd speed up to " + std::to_string(scene.crowd.max_speed) +
                    " m/s asks the built-in walk for steps of " + std::to_string(2.0f * quarter) +
                    " m, beyond the reach of the character's legs (" + std::to_string(leg_length) +
                    " m): give the character its height in metres (character height) or a "
                    "lower crowd speed");
}

// The built-in terrains' extent and cell: at most kMaxHeightfieldSide samples a side.
struct Extent {
  float length, depth, cell;
};
Extent ReadExtent(const json& j, const std::string& what) {
  Extent e{OptionalIn(j, "length", what, 16.0f, 0.0f, 1e4f, true),
           OptionalIn(j, "depth", what, 4.0f, 0.0f, 1e4f, true),
           OptionalIn(j, "cell", what, 0.05f, 1e-3f, 100.0f)};
  const float side = static_cast<float>(kMaxHeightfieldSide - 1) * e.cell;
  if (e.length > side || e.depth > side)
    throw ReadError(what + ": length and depth may be at most " +
                    std::to_string(kMaxHeightfieldSide - 1) + " cells");
  return e;
}

// The scene's terrain kinds: a kind's "type", its keys ("type" among them) and its reader, given
// the terrain's JSON, its name for messages and the scene's folder. One table dispatches and
// lists the kinds in the refusal (docs/EXTENDING.md: adding a ground type).
struct TerrainKind {
  std::string_view type;
  std::span<const std::string_view> keys;
  Terrain (*read)(const json& j, const std::string& what, const std::filesystem::path& base);
};

constexpr std::string_view kCourseKeys[] = {"type", "cell"};
Terrain ReadCourse(const json& j, const std::string& what, const std::filesystem::path&) {
  // The course is 16 m long: at most 4096 cells.
  return CourseTerrain(OptionalIn(j, "cell", what, 0.01f, 0.004f, 1.0f));
}

constexpr std::string_view kPlaneKeys[] = {"type", "length", "depth", "cell", "height"};
Terrain ReadPlane(const json& j, const std::string& what, const std::filesystem::path&) {
  const Extent e = ReadExtent(j, what);
  return PlaneTerrain(e.length, e.depth, e.cell, OptionalIn(j, "height", what, 0.0f, -1e6f, 1e6f));
}

constexpr std::string_view kStairsKeys[] = {"type",     "length", "depth", "cell",
                                            "approach", "steps",  "rise",  "run"};
Terrain ReadStairs(const json& j, const std::string& what, const std::filesystem::path&) {
  const Extent e = ReadExtent(j, what);
  return StairsTerrain(e.length, e.depth, e.cell, OptionalIn(j, "approach", what, 2.0f, 0.0f, 1e4f),
                       j.contains("steps") ? Count(j["steps"], what + " steps", 1000) : 6u,
                       OptionalIn(j, "rise", what, 0.15f, -10.0f, 10.0f),
                       OptionalIn(j, "run", what, 0.30f, 0.0f, 100.0f, true));
}

constexpr std::string_view kSlopeKeys[] = {"type", "length", "depth", "cell", "approach", "angle"};
Terrain ReadSlope(const json& j, const std::string& what, const std::filesystem::path&) {
  const Extent e = ReadExtent(j, what);
  return SlopeTerrain(e.length, e.depth, e.cell, OptionalIn(j, "approach", what, 2.0f, 0.0f, 1e4f),
                      OptionalIn(j, "angle", what, 10.0f, -60.0f, 60.0f));
}

constexpr std::string_view kPngKeys[] = {"type", "file", "origin", "cell", "height"};
Terrain ReadPng(const json& j, const std::string& what, const std::filesystem::path& base) {
  const std::string file = Path(Field(j, "file", what), what + " file");
  HeightfieldPlacement placement;
  if (j.contains("origin")) placement.origin_ws = Vec3(j["origin"], what + " origin");
  placement.cell = OptionalIn(j, "cell", what, placement.cell, 0.0f, 100.0f, true);
  placement.height = OptionalIn(j, "height", what, placement.height, 0.0f, 1e4f);
  std::string bytes;
  Throw(ReadFile(file_rules::Inside(base, file, what + " file"), kMaxPngBytes, bytes));
  Terrain terrain;
  if (Error error = LoadPngHeightfield(
          {reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, placement, terrain))
    throw ReadError(Error(error.code, what + " file " + file + ": " + error.message));
  return terrain;
}

constexpr std::string_view kGltfKeys[] = {"type", "file", "origin", "cell"};
Terrain ReadGltfGround(const json& j, const std::string& what, const std::filesystem::path& base) {
  const std::string file = Path(Field(j, "file", what), what + " file");
  const glm::vec3 origin =
      j.contains("origin") ? Vec3(j["origin"], what + " origin") : glm::vec3(0.0f);
  const float cell = OptionalIn(j, "cell", what, 0.05f, 0.0f, 100.0f, true);
  const std::filesystem::path path = file_rules::Inside(base, file, what + " file");
  std::string bytes;
  Throw(ReadFile(path, kMaxGltfBytes, bytes));
  Terrain terrain;
  if (Error error =
          LoadGltfHeightfield({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()},
                              path.parent_path(), cell, origin, terrain))
    throw ReadError(Error(error.code, what + " file " + file + ": " + error.message));
  return terrain;
}

constexpr TerrainKind kTerrainKinds[] = {
    {"course", kCourseKeys, ReadCourse}, {"plane", kPlaneKeys, ReadPlane},
    {"stairs", kStairsKeys, ReadStairs}, {"slope", kSlopeKeys, ReadSlope},
    {"png", kPngKeys, ReadPng},          {"gltf", kGltfKeys, ReadGltfGround},
};

Terrain ReadTerrain(const json& j, const std::filesystem::path& base) {
  if (!j.is_object()) throw ReadError("terrain must be an object");
  const std::string type = Text(Field(j, "type", "terrain"), "terrain type");
  const std::string what = "terrain '" + type + "'";
  for (const TerrainKind& kind : kTerrainKinds) {
    if (kind.type != type) continue;
    Keys(j, what, kind.keys);
    return kind.read(j, what, base);
  }
  std::string types;
  for (std::size_t k = 0; k < std::size(kTerrainKinds); ++k)
    types += std::string(k == 0                              ? ""
                         : k + 1 == std::size(kTerrainKinds) ? " or "
                                                             : ", ") +
             std::string(kTerrainKinds[k].type);
  throw ReadError("terrain type must be " + types + ", not '" + type + "'");
}

void ReadCrowd(const json& j, Scene& scene) {
  Keys(j, "crowd",
       {"count", "seed", "area_min", "area_max", "scale", "speed", "max_heading", "spacing"});
  CrowdDesc& d = scene.crowd;
  if (j.contains("count")) {
    d.count = Count(j["count"], "crowd count", kMaxSceneHumanoids);
    if (d.count == 0) throw ReadError("crowd count must be at least 1");
  }
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned())
      throw ReadError("crowd seed must be a whole number from 0 to 18446744073709551615");
    d.seed = j["seed"].get<std::uint64_t>();
  }
  if (j.contains("area_min") != j.contains("area_max"))
    throw ReadError("crowd area_min and area_max must be given together");
  if (j.contains("area_min")) {
    scene.area_fitted = false;
    d.area_min = Pair(j["area_min"], "crowd area_min");
    d.area_max = Pair(j["area_max"], "crowd area_max");
    if (d.area_min.x > d.area_max.x || d.area_min.y > d.area_max.y)
      throw ReadError("crowd area_min must not be beyond area_max");
    if (std::abs(d.area_min.x) > 1e6f || std::abs(d.area_min.y) > 1e6f ||
        std::abs(d.area_max.x) > 1e6f || std::abs(d.area_max.y) > 1e6f)
      throw ReadError("crowd area must be within 1e6 m");
  }
  if (j.contains("scale")) {
    const glm::vec2 r = Range(j["scale"], "crowd scale", 0.01f, 100.0f);
    d.min_scale = r.x, d.max_scale = r.y;
  }
  if (j.contains("speed")) {
    const glm::vec2 r = Range(j["speed"], "crowd speed", 0.0f, 20.0f);
    d.min_speed = r.x, d.max_speed = r.y;
  }
  d.max_heading = OptionalIn(j, "max_heading", "crowd", 6.0f, 0.0f, 180.0f) * kDegree;
  d.spacing = OptionalIn(j, "spacing", "crowd", kShoulderWidth, 0.0f, 100.0f);
}

// The scene's output formats: a format's key in "outputs" and its options' keys (docs/EXTENDING.md:
// adding an output format).
struct OutputKind {
  std::string_view key;
  OutputFormat format;
};
// In the order a run writes them: the small BVH first, the .glb, then the stats.
constexpr OutputKind kOutputKinds[] = {
    {"bvh", OutputFormat::kBvh}, {"glb", OutputFormat::kGlb}, {"stats", OutputFormat::kStats}};
std::string_view OutputKey(OutputFormat format) {
  for (const OutputKind& kind : kOutputKinds)
    if (kind.format == format) return kind.key;
  return "?";
}

constexpr std::string_view kOutputKeys[] = {"glb",    "glb_count", "glb_body", "glb_per_file",
                                            "viewer", "bvh",       "stats"};

}  // namespace

std::string GlbPartPath(const SceneOutput& glb, std::size_t first) {
  const std::filesystem::path path(glb.path);
  std::string index = std::to_string(first);
  if (index.size() < 4) index.insert(0, 4 - index.size(), '0');
  const std::string stem = path.stem().string();
  std::string name = stem;
  name += '_';
  name += index;
  name += ".glb";
  return (path.parent_path() / stem / name).string();
}

namespace {

// Every file the run writes, with the output that writes it: each output's file, and beside a
// glb with the viewer its page (the glb's stem, .html) and viewer.js (tools/viewer_page.h).
// Refuses two of them under one name, which would silently leave only the last one written.
void RefuseSharedNames(const std::vector<SceneOutput>& outputs) {
  // By name, so that a .glb in thousands of parts is checked in n log n.
  std::map<std::filesystem::path, std::string> files;
  const auto add = [&files](const std::filesystem::path& path, std::string what) {
    const auto [it, added] = files.emplace(path.lexically_normal(), what);
    if (!added)
      throw ReadError(it->second + " and " + what + " are both '" + it->first.string() +
                      "': name them apart");
  };
  for (const SceneOutput& o : outputs) {
    const std::filesystem::path path(o.path);
    const std::string key(OutputKey(o.format));
    add(path, "outputs " + key);
    for (std::size_t first = 0; o.per_file > 0 && first < o.count; first += o.per_file)
      add(GlbPartPath(o, first), "a part of outputs " + key);
    if (!o.viewer) continue;
    add(path.parent_path() / (path.stem().string() + ".html"), "the viewer page of outputs " + key);
    add(path.parent_path() / "viewer.js", "the viewer script of outputs " + key);
  }
}

void ReadOutputs(const json& j, std::vector<SceneOutput>& outputs) {
  Keys(j, "outputs", kOutputKeys);
  outputs.clear();
  for (const OutputKind& kind : kOutputKinds) {
    const std::string key(kind.key);
    if (!j.contains(key)) continue;
    SceneOutput& o = outputs.emplace_back();
    o.format = kind.format;
    o.path = OutputPath(j[key], "outputs " + key);
  }
  SceneOutput* glb = nullptr;
  for (SceneOutput& o : outputs)
    if (o.format == OutputFormat::kGlb) glb = &o;
  if (j.contains("glb_count")) {
    const std::uint32_t count = Count(j["glb_count"], "outputs glb_count", 100000);
    if (count == 0) throw ReadError("outputs glb_count must be at least 1");
    if (glb) glb->count = count;
  }
  if (j.contains("glb_body")) {
    const std::string body = Text(j["glb_body"], "outputs glb_body");
    if (body != "character" && body != "boxes")
      throw ReadError("outputs glb_body must be \"character\" or \"boxes\", not '" + body + "'");
    if (!glb) throw ReadError("outputs glb_body needs outputs glb");
    glb->boxes = body == "boxes";
  }
  if (j.contains("glb_per_file")) {
    const std::uint32_t per_file = Count(j["glb_per_file"], "outputs glb_per_file", 100000);
    if (per_file == 0) throw ReadError("outputs glb_per_file must be at least 1");
    if (!glb) throw ReadError("outputs glb_per_file needs outputs glb");
    glb->per_file = per_file;
  }
  const bool viewer = j.contains("viewer") && Flag(j["viewer"], "outputs viewer");
  if (viewer && !glb) throw ReadError("outputs viewer needs outputs glb");
  if (viewer && glb->per_file > 0)
    throw ReadError("outputs viewer shows one .glb, and glb_per_file writes several: drop one");
  if (glb) glb->viewer = viewer;
  RefuseSharedNames(outputs);
}

Backend ReadBackend(const json& j) {
  const std::string name = Text(j, "backend");
  if (name == "vulkan") return Backend::kVulkan;
  if (name == "cpu") return Backend::kCpu;
  throw ReadError("backend must be vulkan or cpu, not '" + name + "'");
}

}  // namespace

const SceneOutput* Scene::Output(OutputFormat format) const {
  for (const SceneOutput& o : outputs)
    if (o.format == format) return &o;
  return nullptr;
}

std::uint64_t GlbAnimationBytes(const Scene& scene) {
  const SceneOutput* glb = scene.Output(OutputFormat::kGlb);
  if (!glb) return 0;
  const std::uint64_t humanoids = std::min(glb->count, scene.crowd.count);
  return humanoids * scene.rig.joints.size() * scene.frames * 28;
}

Error CheckGlbSize(const Scene& scene) {
  const SceneOutput* glb = scene.Output(OutputFormat::kGlb);
  if (!glb) return {};
  // glTF's binary chunk has a 32-bit length.
  const std::uint64_t humanoids = std::min(glb->count, scene.crowd.count);
  const std::uint64_t bytes = GlbAnimationBytes(scene);
  if (bytes > (std::uint64_t{3} << 30))
    return InvalidInput("outputs glb: " + std::to_string(humanoids) + " humanoids of " +
                        std::to_string(scene.rig.joints.size()) + " joints over " +
                        std::to_string(scene.frames) + " frames make " +
                        std::to_string(bytes >> 20) +
                        " MiB of animation, more than a .glb holds (3 GiB here): lower glb_count "
                        "or frames");
  return {};
}

Error ReadFile(const std::filesystem::path& path, std::size_t max_bytes, std::string& bytes) {
  return file_rules::ReadRegularFile(path, max_bytes, bytes);
}

Error LoadScene(std::string_view text, const std::filesystem::path& base, Scene& out) {
  return ReadBoundary("scene", [&]() -> Error {
    const json doc = Parse(text, "scene");
    Keys(doc, "a scene",
         {"comment", "name", "character", "motion", "terrain", "crowd", "frames", "fps", "backend",
          "device", "check", "outputs"});
    Scene scene;
    if (doc.contains("name")) scene.name = Text(doc["name"], "name");
    std::filesystem::path character_gltf;
    Character character;
    character.rig = DefaultHumanoidRig();
    if (doc.contains("character"))
      character = ReadCharacter(doc["character"], base, character_gltf);
    if (!character_gltf.empty()) scene.character_report = CharacterReport(character);
    if (std::ranges::none_of(character.rig.chains,
                             [](const RigChain& c) { return c.role == CROWDIK_ROLE_LEG; }))
      throw ReadError("character rig has no leg chain, which the walk needs");
    glm::vec2 rate(1.0f);
    if (doc.contains("motion"))
      scene.clip = ReadMotion(doc["motion"], base, character, character_gltf, rate);
    scene.rig = character.rig;
    if (!character_gltf.empty()) {
      scene.character_gltf = character_gltf;
      scene.character = std::move(character);
    }
    scene.terrain = ReadTerrain(Field(doc, "terrain", "a scene"), base);
    if (doc.contains("frames")) {
      scene.frames = Count(doc["frames"], "frames", kMaxSceneFrames);
      if (scene.frames == 0) throw ReadError("frames must be at least 1");
    }
    if (doc.contains("fps")) scene.fps = NumberIn(doc["fps"], "fps", 1.0f, 1000.0f);
    // A crowd that the default terrains (16 m x 4 m) hold at shoulder width over the default
    // run, with room to spare: about 100 fit there.
    scene.crowd.count = 50;
    scene.crowd.max_heading = 6.0f * kDegree;
    scene.crowd.spacing = kShoulderWidth;
    if (doc.contains("crowd")) ReadCrowd(doc["crowd"], scene);
    if (scene.character) CheckStride(scene, scene.character->leg_length);
    if (scene.clip) {
      // A clip's walkers go at its speed times their rate.
      if (doc.contains("crowd") && doc["crowd"].contains("speed"))
        throw ReadError(
            "crowd speed is the built-in walk's: a clip's crowd plays it at the motion's "
            "rate");
      scene.crowd.min_speed = scene.clip->Speed() * rate.x;
      scene.crowd.max_speed = scene.clip->Speed() * rate.y;
      if (scene.crowd.max_speed > 20.0f)
        throw ReadError("motion rate makes the clip's walkers faster than 20 m/s");
    }
    if (scene.area_fitted)
      FitCrowdArea(scene.terrain, static_cast<float>(scene.frames) / scene.fps, scene.crowd);
    if (doc.contains("backend")) scene.backend = ReadBackend(doc["backend"]);
    if (doc.contains("device")) scene.device = Text(doc["device"], "device");
    if (doc.contains("check")) scene.check = Count(doc["check"], "check", kMaxSceneHumanoids);
    if (doc.contains("outputs")) ReadOutputs(doc["outputs"], scene.outputs);
    if (Error error = CheckGlbSize(scene)) throw ReadError(std::move(error));
    if (Error error = ValidateCrowd(scene.crowd)) throw ReadError(std::move(error));
    out = std::move(scene);
    return {};
  });
}

Error ReadScene(const std::filesystem::path& path, Scene& scene) {
  std::string text;
  if (Error error = ReadFile(path, kMaxDocumentBytes, text)) return error;
  if (Error error = LoadScene(text, path.parent_path(), scene))
    return {error.code, path.string() + ": " + error.message};
  return {};
}

}  // namespace crowdik
