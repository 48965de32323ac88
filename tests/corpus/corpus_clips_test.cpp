// Corpus rows of clips as they come from elsewhere (LoadGltfClip): recorded in place, missing
// their loop at the upper body or at a leg, and animations picked by index or left unnamed. The
// tall test character's file (scenes/characters) edited: each row either loads, with the root
// motion and loop miss it must report, or is refused with one sentence naming the cause, the
// clip left as it was. The rows of the committed clips and their other refusals:
// corpus_characters_test.cpp.
#include "corpus.h"

#include <crowdik/character.h>
#include <crowdik/clip.h>

#include <tiny_gltf.h>

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace crowdik::corpus {

namespace {

const std::filesystem::path kCharacterFiles = CROWDIK_CHARACTER_DIR;

using Edit = std::function<void(tinygltf::Model&)>;

struct InPlaceRow {
  std::string name;
  Edit edit;  // of the tall character's model; written as a .glb
  std::string animation;
  Expected expected;
  // What a clip that loads must be: its root motion and the joint of its largest loop miss,
  // at least `gap` degrees ("" and 0: any).
  RootMotion root_motion = RootMotion::kOwn;
  std::string gap_joint;
  float gap = 0.0f;
};

int NodeOf(const tinygltf::Model& m, const std::string& name) {
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    if (m.nodes[i].name == name) return static_cast<int>(i);
  return -1;
}

// The floats of the output (or, with `input`, the times) of the channel of `animation` that
// animates `path` of `node`, and how many elements it has; null when there is none.
float* ChannelFloats(tinygltf::Model& m, const std::string& animation, const std::string& node,
                     const std::string& path, std::size_t& count, bool input = false) {
  for (const tinygltf::Animation& a : m.animations) {
    if (a.name != animation) continue;
    for (const tinygltf::AnimationChannel& ch : a.channels) {
      if (ch.target_node != NodeOf(m, node) || ch.target_path != path) continue;
      const tinygltf::AnimationSampler& s = a.samplers[static_cast<std::size_t>(ch.sampler)];
      const tinygltf::Accessor& acc =
          m.accessors[static_cast<std::size_t>(input ? s.input : s.output)];
      const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(acc.bufferView)];
      count = acc.count;
      return reinterpret_cast<float*>(m.buffers[static_cast<std::size_t>(v.buffer)].data.data() +
                                      v.byteOffset + acc.byteOffset);
    }
  }
  count = 0;
  return nullptr;
}

// The animation in place: the Hips' translation keys less the share of the loop's travel
// their time has come to.
void InPlace(tinygltf::Model& m, const std::string& animation) {
  std::size_t keys = 0, times_count = 0;
  float* t = ChannelFloats(m, animation, "Hips", "translation", keys);
  const float* times = ChannelFloats(m, animation, "Hips", "translation", times_count, true);
  if (t == nullptr || keys < 2 || times_count != keys) return;
  float travel[3];
  for (int i = 0; i < 3; ++i) travel[i] = t[3 * (keys - 1) + i] - t[i];
  for (std::size_t k = 0; k < keys; ++k)
    for (int i = 0; i < 3; ++i)
      t[3 * k + i] -= (times[k] - times[0]) / (times[keys - 1] - times[0]) * travel[i];
}

// The rotation keys of `joint` (with `last_only`, its last key) turned by `degrees` more about
// the joint's own x.
void Turn(tinygltf::Model& m, const std::string& animation, const std::string& joint,
          double degrees, bool last_only) {
  std::size_t keys = 0;
  float* q = ChannelFloats(m, animation, joint, "rotation", keys);
  const glm::dquat turn = glm::angleAxis(degrees * std::acos(-1.0) / 180.0, glm::dvec3(1, 0, 0));
  for (std::size_t k = last_only ? keys - 1 : 0; q != nullptr && k < keys; ++k) {
    float* e = q + 4 * k;
    const glm::dquat r = glm::dquat(e[3], e[0], e[1], e[2]) * turn;
    e[0] = static_cast<float>(r.x), e[1] = static_cast<float>(r.y);
    e[2] = static_cast<float>(r.z), e[3] = static_cast<float>(r.w);
  }
}

std::string CheckInPlace(const InPlaceRow& row) {
  Character tall;
  if (Error error = ReadGltfCharacter(kCharacterFiles / "tall.gltf",
                                      kCharacterFiles / "tall.roles.json", tall))
    return "the character does not load: " + error.message + "\n";
  tinygltf::Model model;
  tinygltf::TinyGLTF gltf;
  std::string err, warn;
  if (!gltf.LoadASCIIFromFile(&model, &err, &warn, (kCharacterFiles / "tall.gltf").string()))
    return "tall.gltf does not load: " + err + "\n";
  if (row.edit) row.edit(model);
  std::ostringstream glb;
  gltf.WriteGltfSceneToStream(&model, glb, false, true);
  const std::string file = glb.str();
  Clip clip;
  clip.name = "untouched";
  const Error error =
      LoadGltfClip({reinterpret_cast<const std::uint8_t*>(file.data()), file.size()},
                   kCharacterFiles, tall, row.animation, clip);
  Report report;
  if (row.expected.outcome == Outcome::kRefused)
    CheckRefusal(row.expected, error, "LoadGltfClip", report);
  else if (error)
    report.Add("LoadGltfClip: refused a good input: ", error.message);
  if (error && clip.name != "untouched") report.Add("the refused load changed the clip");
  if (error) return report.text();
  if (ValidateClip(tall.rig, clip)) report.Add("the clip does not validate");
  if (clip.root_motion != row.root_motion)
    report.Add("root motion ", static_cast<int>(clip.root_motion), ", expected ",
               static_cast<int>(row.root_motion));
  if (!row.gap_joint.empty() &&
      (clip.loop_gap_joint != row.gap_joint || !(clip.loop_gap_degrees >= row.gap)))
    report.Add("loop miss ", clip.loop_gap_degrees, " degrees at '", clip.loop_gap_joint,
               "', expected at least ", row.gap, " at '", row.gap_joint, "'");
  return report.text();
}

std::vector<InPlaceRow> InPlaceRows() {
  const std::string choices = "(it has 'walk', 'run'): name one, or give its index 0 to 1";
  const Edit unnamed = [](tinygltf::Model& m) {
    for (tinygltf::Animation& a : m.animations) a.name.clear();
  };
  return {
      {"clip.in_place_walk", [](tinygltf::Model& m) { InPlace(m, "walk"); }, "walk", Solved(),
       RootMotion::kFromPlants},
      {"clip.in_place_run", [](tinygltf::Model& m) { InPlace(m, "run"); }, "run", Solved(),
       RootMotion::kFromPlants},
      // In place, and the left leg lifted 60 degrees forward throughout: the right foot carries
      // the root, the left one never touches the floor.
      {"clip.in_place_foot_never_down",
       [](tinygltf::Model& m) {
         InPlace(m, "walk");
         Turn(m, "walk", "LeftUpLeg", 60.0, false);
       },
       "walk", Refused("clip 'walk': the foot of leg_l is never planted")},
      // The upper body's miss at the wrap is spread, whatever its size; a leg's or the
      // pelvis's over 15 degrees is refused.
      {"clip.arm_misses_loop", [](tinygltf::Model& m) { Turn(m, "run", "LeftArm", 20.0, true); },
       "run", Solved(), RootMotion::kOwn, "LeftArm", 19.5f},
      {"clip.head_misses_loop_by_90",
       [](tinygltf::Model& m) { Turn(m, "walk", "Head", 90.0, true); }, "walk", Solved(),
       RootMotion::kOwn, "Head", 89.5f},
      {"clip.knee_misses_loop", [](tinygltf::Model& m) { Turn(m, "run", "LeftLeg", 20.0, true); },
       "run", Refused("clip 'run' does not loop: joint 'LeftLeg' ends 19.9")},
      {"clip.pelvis_misses_loop", [](tinygltf::Model& m) { Turn(m, "walk", "Hips", 20.0, true); },
       "walk", Refused("clip 'walk' does not loop: joint 'Hips' ends 20.0")},
      {"clip.toe_misses_loop",
       [](tinygltf::Model& m) { Turn(m, "walk", "LeftToeBase", 20.0, true); }, "walk",
       Refused("(at most 15 for a joint that moves a foot or the pelvis)")},
      // Picked by index where no animation has the name; unnamed ones named by their index.
      {"clip.by_index", {}, "1", Solved()},
      {"clip.index_past_end", {}, "2", Refused("glTF file has no animation '2' " + choices)},
      {"clip.index_negative", {}, "-1", Refused("glTF file has no animation '-1' " + choices)},
      {"clip.index_huge",
       {},
       "99999999999999999999",
       Refused("glTF file has no animation '99999999999999999999' " + choices)},
      {"clip.unnamed_by_index", unnamed, "0", Solved()},
      {"clip.unnamed_by_name", unnamed, "walk",
       Refused("glTF file has no animation 'walk' (it has index 0 (unnamed), index 1 "
               "(unnamed)): name one, or give its index 0 to 1")},
      {"clip.unnamed_of_two_none_asked", unnamed, "",
       Refused("glTF file has 2 animations: name one of index 0 (unnamed), index 1 (unnamed) or "
               "give its index 0 to 1")},
  };
}

[[maybe_unused]] const bool kInPlaceRows = [] {
  for (const InPlaceRow& row : InPlaceRows())
    RegisterRow({row.name, "clips", row.expected.outcome, nullptr},
                [row] { return CheckInPlace(row); });
  return true;
}();

}  // namespace

}  // namespace crowdik::corpus
