// crowdik/character.h: the user's own character (crowdik::io): a skinned humanoid from a
// glTF 2.0 file (.gltf or .glb) becomes a Rig for both solvers through a role map, a small
// JSON document that says which of the file's joints is the root, which chains are legs, the
// spine and arms, with their limits and weights (docs/CHARACTER_FORMAT.md); and its animation
// clips, a walk or a run, as the crowd plays them (crowdik/clip.h).
#pragma once

#include <crowdik/clip.h>
#include <crowdik/error.h>
#include <crowdik/humanoid.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace crowdik {

// A character as the solvers take it: the rig, in crowdik's frame (metres, y up, facing +z,
// the file's frame turned about y by `to_crowdik`), each joint's rest position from the file's
// rest pose (its bind pose, or its node pose; node and armature scales applied) and its own frame
// at rest (Rig::rest_rotations, turned the same way), so that WorldToLocal and the .glb writer pose
// the file's joints as the file has them; the rig's joint names are the file's node names.
struct Character {
  Rig rig;
  std::vector<int> nodes;  // per rig joint, its node in the file
  glm::quat to_crowdik{1.0f, 0.0f, 0.0f, 0.0f};
  // The rig's lengths are the file's world lengths (node and armature scales applied) times
  // `scale`: 1, or what CharacterOptions::height asked for.
  float scale = 1.0f;
  float height = 0.0f;      // metres, the rig's, at the rest pose (the mesh's top, or the joints')
  float leg_length = 0.0f;  // metres, the rig's, the longer leg's hip to ankle along the bones
  float units = 1.0f;       // the file's unit in metres: the skeleton's parent's scale (armature)
  bool bind_pose = false;   // the rest pose came from the skin's inverse bind matrices
  // One line per chain the role map did not give and was inferred ("leg_l: LeftUpLeg > ...").
  std::vector<std::string> inferred;
  // What a run should tell the user, one sentence each: a node pose that is not the bind pose,
  // a mesh skipped.
  std::vector<std::string> notes;
};

// How a character is read (the scene's "character" keys "pose" and "height").
struct CharacterOptions {
  // The rest pose from the nodes' transforms (translation, rotation, scale), not from the
  // skin's inverse bind matrices (the bind pose, the default: the pose the mesh is skinned in).
  bool node_pose = false;
  // Metres: the character is scaled to this height at its rest pose; 0 keeps the file's size.
  float height = 0.0f;
};

// The lines a run prints about a character: its size (in metres and in the file's units), each
// inferred chain, each note.
std::vector<std::string> CharacterReport(const Character& character);

// The largest glTF file a character may be read from.
inline constexpr std::size_t kMaxGltfBytes = std::size_t{256} << 20;

// Reads the character in `gltf` (a .glb's bytes, or a .gltf's JSON text whose external buffers
// are read from `base_dir`) through the role map `roles` (JSON text). kInvalidInput, `character`
// left as it was, with a sentence naming the part at fault: a file that is not glTF, truncated
// or inconsistent (tinygltf's own message), no skin, a role naming a joint the skin does not
// have, a joint scaled unevenly or mirrored, more joints than a rig may have, and every
// refusal LoadRig makes of the rig that results.
// `roles` may be empty or lack `chains`: what it lacks (the root, the chains, the sub-base,
// what is left out, grounding settings one by one) is inferred from the file
// (crowdik/role_map.h) and listed in Character::inferred; a role map with chains is taken as
// it is. The rest pose is the skin's bind pose unless `options` asks for the node pose; a node
// pose more than 3 % of the height from the bind pose is noted (Character::notes), as is a
// mesh that cannot be decoded (the skeleton is read without it). Also refused: a role-map
// chain naming a skin joint outside the root's subtree (naming where it hangs), no chains, no
// pelvis with two legs where they are inferred, `options.height` not 0 nor in [0.1, 10] m.
Error LoadGltfCharacter(std::span<const std::uint8_t> gltf, const std::filesystem::path& base_dir,
                        std::string_view roles, Character& character);
Error LoadGltfCharacter(std::span<const std::uint8_t> gltf, const std::filesystem::path& base_dir,
                        std::string_view roles, const CharacterOptions& options,
                        Character& character);

// Reads both files (kIo naming one that cannot be read; an empty `roles` path: the role map is
// inferred) and loads them as above.
Error ReadGltfCharacter(const std::filesystem::path& gltf, const std::filesystem::path& roles,
                        Character& character);
Error ReadGltfCharacter(const std::filesystem::path& gltf, const std::filesystem::path& roles,
                        const CharacterOptions& options, Character& character);

// Reads the animation `animation` of the glTF file `gltf` as a clip of `character`: the one of
// that name, else, when no animation has that name and it is a decimal number ("0", "12"), the
// one of that index (so that unnamed animations can be picked; messages name them "animation
// N"); empty: the file's only one. Sampled at 60 samples a second (at least two a loop) over the
// animation's time span, its plants found (FindPlants: a clip recorded in place gets its root
// motion from its plants, Clip::root_motion). The file may be the character's own or
// another whose skeleton has the character's joint names (a skin's joints first, then other
// nodes), bone lengths (within 2 % plus 1 mm) and rest pose (each bone within 10 degrees of
// the character's direction): each rig joint's rotation is taken relative to that file's rest
// pose (the clip's joints need not have the character's joint frames), the root's place is
// its world position (any node above it may move it: root motion), all turned by
// character.to_crowdik. Channels may be LINEAR, STEP or CUBICSPLINE, on translation, rotation
// and scale (morph weights, and nodes that do not pose the rig's joints, are skipped); joints
// below the root keep their bone lengths: only their rotations are read. The last sample is
// made to close the loop: what it misses of the first pose is spread over the clip, linearly in
// time (at most 15 degrees at a joint that moves a foot or the pelvis: the leg chains' joints
// and those above them; any miss elsewhere, the upper body's, whatever its size; at most 5 cm
// of root height), the largest miss reported in Clip::loop_gap_degrees and loop_gap_joint.
// kInvalidInput, `clip` left as it was, naming what is wrong: a rig ValidateRig refuses, no
// such animation (the message lists the names and the indices), a joint the file lacks, a
// bone of another length ("for another skeleton") or direction ("for another rest pose"), a
// channel's data (a node's path animated twice, times not increasing, values not float or
// beyond 1e6, counts that do not match, a rotation key of zero length, more than 2^24 floats
// of keys), a joint scaled unevenly in the clip, a span shorter than a tenth of a second or
// longer than an hour, a clip too long to sample (over 2^22 joint-samples, or 2^26 samples of
// posing nodes and channels), one that does not loop (a joint that moves a foot or the pelvis
// ending more than 15 degrees from where it started, the root more than 5 cm higher or lower),
// a foot never planted or dragged (FindPlants).
Error LoadGltfClip(std::span<const std::uint8_t> gltf, const std::filesystem::path& base_dir,
                   const Character& character, std::string_view animation, Clip& clip);

// Reads the file (kIo naming it when it cannot be read) and loads its clip as above.
Error ReadGltfClip(const std::filesystem::path& gltf, const Character& character,
                   std::string_view animation, Clip& clip);

}  // namespace crowdik
