// The glTF animation a clip is read from (gltf_clip_tracks.cpp, for the clip reader
// gltf_clip.cpp): the animation a name or an index picks, its channels on the nodes that pose
// the rig, read and checked, and each channel's value at any time. Each throws
// json_reader::ReadError with a sentence naming the part of the file at fault.
#pragma once

#include "gltf_model.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace crowdik::gltf_clip {

inline constexpr std::uint64_t kMaxClipFloats = std::uint64_t{1} << 24;  // keys read, all channels

enum class Path { kTranslation, kRotation, kScale };
enum class Interpolation { kLinear, kStep, kCubic };

// One channel: a node's translation, rotation or scale keyed over time.
struct Track {
  std::size_t node;
  Path path;
  Interpolation interpolation;
  std::vector<float> times;
  std::vector<float> values;  // per key `components` floats (CUBICSPLINE: in-tangent, value,
                              // out-tangent)
  int components;
};

// The track's value at time t (before its first key: the first; after its last: the last). A
// time within float rounding of a key is at that key: the samples fall on the keys of a clip
// keyed at 60 per second, whose float times are a rounding off those of the samples.
glm::dvec4 Evaluate(const Track& t, double sample_time);

// The animation `name` picks (LoadGltfClip, crowdik/character.h): the file's only one for an
// empty name, else the one of that name, else, for a decimal number, the one of that index;
// `label` is set to how messages name it ('walk', or "animation 2" for one without a name).
// Refuses a file without animations, and a name that picks none, listing the names and indices.
const tinygltf::Animation& FindAnimation(const tinygltf::Model& m, std::string_view name,
                                         std::string& label);

// The animation's channels on the nodes that pose the rig (`posing`): each checked, read once,
// the keys of all of them together at most kMaxClipFloats floats.
std::vector<Track> ReadTracks(const tinygltf::Model& m, const tinygltf::Animation& animation,
                              const std::vector<char>& posing, const std::string& what);

}  // namespace crowdik::gltf_clip
