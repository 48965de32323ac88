// crowdik/scene.h: scene files (crowdik::io), what `crowdik run scene.json` solves: the
// character, its motion, the ground, the crowd, how long, on which backend, and what to write.
// Every key, unit and default: docs/SCENE_FORMAT.md.
#pragma once

#include <crowdik/character.h>
#include <crowdik/clip.h>
#include <crowdik/crowd.h>
#include <crowdik/error.h>
#include <crowdik/humanoid.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace crowdik {

enum class Backend { kVulkan, kCpu };

// The kinds of file a run writes (docs/EXTENDING.md: adding one).
enum class OutputFormat {
  kGlb,    // the solved crowd as binary glTF (crowdik/gltf.h)
  kBvh,    // humanoid 0 as BVH (crowdik/bvh.h)
  kStats,  // the run's figures as JSON
};

// One file a run writes, under the run's output directory.
struct SceneOutput {
  OutputFormat format = OutputFormat::kStats;
  std::string path;           // relative, within the output directory
  std::uint32_t count = 100;  // kGlb: its first humanoids
  bool viewer = false;        // kGlb: the viewer page beside it (.html and viewer.js)
  bool boxes = false;         // kGlb: box bodies even for a glTF character ("glb_body": "boxes")
  // kGlb: 0, one file; else the humanoids in files of at most this many each, named by
  // GlbPartPath, the terrain in the first.
  std::uint32_t per_file = 0;
};

// The .glb of `glb`'s humanoids from `first` on, when it writes them in parts (per_file): in a
// folder named after the file's stem beside it, the stem and the first humanoid's index in
// four digits or more ("crowd.glb", first 100: crowd_0100.glb in the folder crowd).
std::string GlbPartPath(const SceneOutput& glb, std::size_t first);

struct Scene {
  std::string name;
  Rig rig;  // the character's (a rig file's, or a glTF character's, crowdik/character.h),
            // DefaultHumanoidRig() when the scene names none
  // A glTF character's lines for the run to print (CharacterReport: its size, each inferred
  // chain, each note); empty for a rig file's.
  std::vector<std::string> character_report;
  // A glTF character and the file it was read from (resolved), for the .glb's bodies
  // (crowdik/gltf.h, CrowdGlbBody): its rig is `rig`. Empty for a rig file's or the default rig.
  std::filesystem::path character_gltf;
  std::optional<Character> character;
  Terrain terrain;
  // What the walkers play: a glTF clip of the character (crowdik/clip.h), or none: the
  // built-in walk (crowdik/crowd.h).
  std::optional<Clip> clip;
  CrowdDesc crowd;  // count, seed, where walkers start, their size and speed ranges (with a
                    // clip: its speed times the motion's rates), their spacing (kShoulderWidth
                    // when the file gives none)
  // The start area was fitted to the terrain (FitCrowdArea), the file giving none: a change of
  // frames or fps is to fit it again, and a change of those or of the count is for
  // ValidateCrowd to check again.
  bool area_fitted = true;
  std::uint32_t frames = 240;
  float fps = 60.0f;
  Backend backend = Backend::kVulkan;
  std::string device;        // the Vulkan device whose name contains this (empty: the first)
  std::uint32_t check = 64;  // Vulkan: this many humanoids checked against the CPU every frame
  // What the run writes: at most one file of each format, no two of them the same path.
  std::vector<SceneOutput> outputs;

  // The output of that format, or null when the scene writes none.
  const SceneOutput* Output(OutputFormat format) const;
};

// Upper bounds of a scene's sizes.
inline constexpr std::uint32_t kMaxSceneHumanoids = 1u << 22;
inline constexpr std::uint32_t kMaxSceneFrames = 1u << 20;

// Reads a regular file whole: kIo naming the path and the system's reason when it cannot be
// read, kInvalidInput when it is larger than `max_bytes` or not a regular file (a FIFO, device or
// folder is refused without waiting on it).
Error ReadFile(const std::filesystem::path& path, std::size_t max_bytes, std::string& bytes);

// Parses a scene document. Files it names (a rig, a character, a clip, a heightfield) are read
// relative to `base_dir` and must resolve inside it once their links are followed (refused,
// naming the file, when absolute or outside: docs/SECURITY.md). kInvalidInput (kIo for a file that
// cannot be read), `scene` left as it was, naming the key, value or file at fault: unknown keys
// with a "did you mean" where one is close; a start area that cannot hold the crowd at its
// spacing in ValidateCrowd's sentence (crowdik/crowd.h).
Error LoadScene(std::string_view json, const std::filesystem::path& base_dir, Scene& scene);

// The bytes of the scene's .glb animation: glb_count humanoids (at most the crowd) of the rig's
// joints over the frames, 28 bytes each joint-frame (a rotation and a translation key); 0 with no
// .glb output.
std::uint64_t GlbAnimationBytes(const Scene& scene);

// No error when the scene's .glb output fits in a .glb (its animation at most 3 GiB: glb_count
// humanoids of the rig's joints over the frames, 28 bytes each joint-frame), else
// kInvalidInput naming glb_count and frames. LoadScene checks it; a caller that changes the
// count or the frames checks it again.
Error CheckGlbSize(const Scene& scene);

// ReadFile and LoadScene, the named files relative to the scene file's directory.
Error ReadScene(const std::filesystem::path& path, Scene& scene);

}  // namespace crowdik
