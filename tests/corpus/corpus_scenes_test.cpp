// Corpus rows of the user's own inputs (crowdik::import): scene files (LoadScene, the files they
// name read from tests/corpus/data/) and PNG heightfields (LoadPngHeightfield on the files of
// tests/corpus/data/, written by scripts/make_heightfields.py). Each bad input must be refused
// with one sentence naming it, and the scene or terrain left as it was; the good ones load.
#include "corpus.h"

#include <crowdik/heightfield.h>
#include <crowdik/scene.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace crowdik::corpus {

namespace {

const std::filesystem::path kData = CROWDIK_CORPUS_DATA;

// The row's check against what it expects, `who` naming the reader.
std::string CheckError(const Expected& expected, const Error& error, const char* who) {
  Report report;
  if (expected.outcome == Outcome::kRefused)
    CheckRefusal(expected, error, who, report);
  else if (error)
    report.Add(who, ": refused a good input: ", error.message);
  return report.text();
}

struct SceneRow {
  std::string name;
  std::string text;  // the scene file's text; files it names are in tests/corpus/data/
  Expected expected;
};

std::string CheckScene(const SceneRow& row) {
  Scene scene;
  scene.name = "untouched";
  const Error error = LoadScene(row.text, kData, scene);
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

std::vector<SceneRow> SceneRows() {
  const Expected missing = Refused("cannot read ", ErrorCode::kIo);
  return {
      {"scene.minimal.course", Course(), Solved()},
      {"scene.png.3x2", Png("heightfield_3x2.png", R"("cell": 0.5, "height": 2)"), Solved()},
      {"scene.everything",
       Course(R"("name": "all", "comment": "every key", "character": {"rig": "small_rig.json"},
                 "crowd": {"count": 10, "seed": 18446744073709551615, "area_min": [0.5, -1],
                 "area_max": [1, 1], "scale": [1, 1], "speed": [0, 20], "max_heading": 180},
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
       Refused("terrain type must be course, plane, stairs, slope or png, not 'moon'")},
      {"scene.terrain.key_of_another_type", R"({"terrain": {"type": "course", "angle": 5}})",
       Refused("terrain 'course' has an unknown key 'angle'")},
      {"scene.terrain.plane_too_many_cells",
       R"({"terrain": {"type": "plane", "length": 1000, "cell": 0.01}})",
       Refused("terrain 'plane': length and depth may be at most 4096 cells")},
      {"scene.terrain.png_missing_file", Png("no_such_heightfield.png"), missing},
      {"scene.terrain.png_directory", Png("."), missing},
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
      {"scene.crowd.scale_inverted", Course(R"("crowd": {"scale": [1.2, 0.8]})"),
       Refused("crowd scale must be [min, max]")},
      {"scene.crowd.speed_past_max", Course(R"("crowd": {"speed": [1, 21]})"),
       Refused("crowd speed must be [min, max]")},
      {"scene.frames.zero", Course(R"("frames": 0)"), Refused("frames must be at least 1")},
      {"scene.frames.fraction", Course(R"("frames": 2.5)"),
       Refused("frames must be a whole number")},
      {"scene.fps.zero", Course(R"("fps": 0)"), Refused("fps must be in (0")},
      {"scene.fps.string", Course(R"("fps": "60")"), Refused("fps must be a number")},
      {"scene.backend.unknown", Course(R"("backend": "metal")"),
       Refused("backend must be vulkan or cpu, not 'metal'")},
      {"scene.outputs.viewer_without_glb", Course(R"("outputs": {"viewer": true})"),
       Refused("outputs viewer needs outputs glb")},
      {"scene.outputs.viewer_not_flag", Course(R"("outputs": {"glb": "a.glb", "viewer": 1})"),
       Refused("outputs viewer must be true or false")},
      {"scene.outputs.empty_path", Course(R"("outputs": {"bvh": ""})"),
       Refused("outputs bvh must not be empty")},
      {"scene.outputs.glb_count_zero", Course(R"("outputs": {"glb": "a.glb", "glb_count": 0})"),
       Refused("outputs glb_count must be at least 1")},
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
  };
}

template <class Row>
bool Register(const std::vector<Row>& rows, const char* category,
              std::string (*check)(const Row&)) {
  for (const Row& row : rows)
    RegisterRow({row.name, category, row.expected.outcome, nullptr},
                [row, check] { return check(row); });
  return true;
}

[[maybe_unused]] const bool kScenes = Register(SceneRows(), "scenes", &CheckScene);
[[maybe_unused]] const bool kHeightfields =
    Register(HeightfieldRows(), "heightfields", &CheckHeightfield);

}  // namespace

}  // namespace crowdik::corpus
