// The glTF animation a clip is read from (gltf_clip_tracks.h): the animation picked, its
// channels read and checked (glTF 2.0, "Animations"), and each channel evaluated as glTF
// interpolates it.
#include "gltf_clip_tracks.h"

#include "json_reader.h"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>

namespace crowdik::gltf_clip {

namespace {

using gltf::NodeName;
using json_reader::ReadError;

// An animation as messages name it: 'walk', or "animation 2" for one without a name.
std::string AnimationLabel(const tinygltf::Model& m, std::size_t a) {
  return m.animations[a].name.empty() ? "animation " + std::to_string(a) : m.animations[a].name;
}

// The accessor's element count, or 0 for one that does not exist (ReadFloats refuses it).
std::uint64_t Count(const tinygltf::Model& m, int accessor) {
  return accessor >= 0 && static_cast<std::size_t>(accessor) < m.accessors.size()
             ? m.accessors[static_cast<std::size_t>(accessor)].count
             : 0;
}

// A channel's target and sampler (`channel` names it): the node and path it animates, checked
// (a node's path animated by two channels is refused, as glTF requires; `animated` holds a bit
// per node and path), and its interpolation. Its keys are read by ReadKeys.
Track ReadTarget(const tinygltf::Model& m, const tinygltf::Animation& animation,
                 const tinygltf::AnimationChannel& ch, const std::string& channel,
                 std::vector<std::uint8_t>& animated) {
  Track t{};
  if (ch.target_path == "translation")
    t.path = Path::kTranslation, t.components = 3;
  else if (ch.target_path == "rotation")
    t.path = Path::kRotation, t.components = 4;
  else if (ch.target_path == "scale")
    t.path = Path::kScale, t.components = 3;
  else
    throw ReadError(channel + " animates '" + ch.target_path + "', not a node's transform");
  if (ch.target_node < 0 || static_cast<std::size_t>(ch.target_node) >= m.nodes.size())
    throw ReadError(channel + " targets node " + std::to_string(ch.target_node) +
                    ", which does not exist");
  t.node = static_cast<std::size_t>(ch.target_node);
  const auto bit = static_cast<std::uint8_t>(1u << static_cast<int>(t.path));
  if (animated[t.node] & bit)
    throw ReadError(channel + " animates the " + ch.target_path + " of node '" +
                    NodeName(m, t.node) + "' a second time");
  animated[t.node] |= bit;
  if (m.nodes[t.node].matrix.size() == 16)
    throw ReadError(channel + " animates node '" + NodeName(m, t.node) +
                    "', which has a matrix (glTF animates only nodes given by translation, "
                    "rotation and scale)");
  if (ch.sampler < 0 || static_cast<std::size_t>(ch.sampler) >= animation.samplers.size())
    throw ReadError(channel + " names sampler " + std::to_string(ch.sampler) +
                    ", which does not exist");
  const tinygltf::AnimationSampler& s = animation.samplers[static_cast<std::size_t>(ch.sampler)];
  if (s.interpolation == "LINEAR" || s.interpolation.empty())
    t.interpolation = Interpolation::kLinear;
  else if (s.interpolation == "STEP")
    t.interpolation = Interpolation::kStep;
  else if (s.interpolation == "CUBICSPLINE")
    t.interpolation = Interpolation::kCubic;
  else
    throw ReadError(channel + " interpolation must be LINEAR, STEP or CUBICSPLINE, not '" +
                    s.interpolation + "'");
  return t;
}

// The sampler's times and values into `t`, checked: times finite and increasing, one value (a
// cubic spline's: three) per time, values finite and within 1e6, rotation keys not of zero
// length.
void ReadKeys(const tinygltf::Model& m, const tinygltf::AnimationSampler& s,
              const std::string& channel, Track& t) {
  t.times = gltf::ReadFloats(m, s.input, 1, channel + " times");
  t.values = gltf::ReadFloats(m, s.output, t.components, channel + " values");
  if (t.times.empty()) throw ReadError(channel + " has no keys");
  for (std::size_t i = 0; i < t.times.size(); ++i)
    if (!std::isfinite(t.times[i]) || (i > 0 && !(t.times[i] > t.times[i - 1])))
      throw ReadError(channel + " times must be finite and increasing");
  const std::size_t per_key = t.interpolation == Interpolation::kCubic ? 3u : 1u;
  if (t.values.size() != t.times.size() * per_key * static_cast<std::size_t>(t.components))
    throw ReadError(
        channel + " has " + std::to_string(t.times.size()) + " times and values for " +
        std::to_string(t.values.size() / per_key / static_cast<std::size_t>(t.components)) +
        " keys");
  for (const float v : t.values)
    if (!std::isfinite(v) || std::abs(v) > 1e6f)
      throw ReadError(channel + " has a value not finite or beyond 1e6");
  if (t.path == Path::kRotation && t.interpolation != Interpolation::kCubic)
    for (std::size_t key = 0; key < t.times.size(); ++key) {
      const float* q = &t.values[4 * key];
      if (!(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] > 1e-12f))
        throw ReadError(channel + " turns node '" + NodeName(m, t.node) +
                        "' by a rotation of zero length (key " + std::to_string(key) + ")");
    }
}

}  // namespace

glm::dvec4 Evaluate(const Track& t, double sample_time) {
  const double time = sample_time + 1e-6 * std::max(1.0, std::abs(sample_time));
  const auto c = static_cast<std::size_t>(t.components);
  const std::size_t per_key = t.interpolation == Interpolation::kCubic ? 3 * c : c;
  const std::size_t value = t.interpolation == Interpolation::kCubic ? c : 0;
  const auto at = [&](std::size_t key, std::size_t part) {
    glm::dvec4 v(0.0);
    for (std::size_t i = 0; i < c; ++i) v[static_cast<int>(i)] = t.values[key * per_key + part + i];
    return v;
  };
  const std::size_t keys = t.times.size();
  if (time <= t.times.front()) return at(0, value);
  if (time >= t.times.back()) return at(keys - 1, value);
  // Compared as doubles, as above: the key after `time` is then one before the end.
  const auto upper = std::upper_bound(t.times.begin(), t.times.end(), time,
                                      [](double v, float key) { return v < key; });
  const std::size_t k1 = static_cast<std::size_t>(upper - t.times.begin()), k0 = k1 - 1;
  const double t0 = t.times[k0], t1 = t.times[k1], span = t1 - t0;
  const double u = span > 0.0 ? std::max(sample_time - t0, 0.0) / span : 0.0;
  if (t.interpolation == Interpolation::kStep) return at(k0, value);
  if (t.interpolation == Interpolation::kCubic) {
    // glTF's cubic Hermite spline: values and tangents (scaled by the keys' distance).
    const double u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * at(k0, c) + (u3 - 2 * u2 + u) * span * at(k0, 2 * c) +
           (-2 * u3 + 3 * u2) * at(k1, c) + (u3 - u2) * span * at(k1, 0);
  }
  if (t.path != Path::kRotation) return glm::mix(at(k0, 0), at(k1, 0), u);
  const glm::dvec4 a = at(k0, 0), b = at(k1, 0);
  const glm::dquat q = glm::slerp(glm::normalize(glm::dquat(a.w, a.x, a.y, a.z)),
                                  glm::normalize(glm::dquat(b.w, b.x, b.y, b.z)), u);
  return {q.x, q.y, q.z, q.w};
}

const tinygltf::Animation& FindAnimation(const tinygltf::Model& m, std::string_view name,
                                         std::string& label) {
  if (m.animations.empty()) throw ReadError("glTF file has no animation");
  std::string names;
  for (std::size_t a = 0; a < m.animations.size(); ++a)
    names += (a ? ", " : "") + (m.animations[a].name.empty()
                                    ? "index " + std::to_string(a) + " (unnamed)"
                                    : "'" + m.animations[a].name + "'");
  const std::string indices = m.animations.size() == 1
                                  ? "index 0"
                                  : "index 0 to " + std::to_string(m.animations.size() - 1);
  if (name.empty()) {
    if (m.animations.size() != 1)
      throw ReadError("glTF file has " + std::to_string(m.animations.size()) +
                      " animations: name one of " + names + " or give its " + indices);
    label = AnimationLabel(m, 0);
    return m.animations[0];
  }
  for (std::size_t a = 0; a < m.animations.size(); ++a)
    if (m.animations[a].name == name) {
      label = AnimationLabel(m, a);
      return m.animations[a];
    }
  const bool decimal = name.size() <= 9 && std::all_of(name.begin(), name.end(),
                                                       [](char c) { return c >= '0' && c <= '9'; });
  if (decimal) {
    const std::size_t a = std::stoul(std::string(name));
    if (a < m.animations.size()) {
      label = AnimationLabel(m, a);
      return m.animations[a];
    }
  }
  throw ReadError("glTF file has no animation '" + std::string(name) + "' (it has " + names +
                  "): name one, or give its " + indices);
}

std::vector<Track> ReadTracks(const tinygltf::Model& m, const tinygltf::Animation& animation,
                              const std::vector<char>& posing, const std::string& what) {
  std::vector<Track> tracks;
  std::vector<std::uint8_t> animated(m.nodes.size(), 0);  // bit per path
  std::uint64_t floats = 0;
  for (std::size_t k = 0; k < animation.channels.size(); ++k) {
    const tinygltf::AnimationChannel& ch = animation.channels[k];
    const std::string channel = what + " channel " + std::to_string(k);
    if (ch.target_path == "weights") continue;  // morph targets: not a skeleton's
    Track t = ReadTarget(m, animation, ch, channel, animated);
    if (!posing[t.node]) continue;  // a node that does not move the rig's joints
    const tinygltf::AnimationSampler& s = animation.samplers[static_cast<std::size_t>(ch.sampler)];
    floats += Count(m, s.input) + Count(m, s.output) * static_cast<std::uint64_t>(t.components);
    if (floats > kMaxClipFloats)
      throw ReadError(what + " has more than 2^24 floats of keys on the character's joints");
    ReadKeys(m, s, channel, t);
    tracks.push_back(std::move(t));
  }
  if (tracks.empty()) throw ReadError(what + " moves none of the character's joints");
  return tracks;
}

}  // namespace crowdik::gltf_clip
