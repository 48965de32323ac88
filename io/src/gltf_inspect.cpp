// What `crowdik inspect` reports of a glTF file (crowdik/role_map.h): the skin's joints, its
// rest pose and size, its animations' spans and root travel, and the inferred role map written
// as a person edits it.
#include <crowdik/character.h>
#include <crowdik/role_map.h>
#include <crowdik/scene.h>

#include "role_map_internal.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace crowdik {

namespace gltf {

using json_reader::ReadError;

namespace {

// The value of a channel at its first and last keys (a CUBICSPLINE key's middle element).
struct Ends {
  std::vector<float> first, last;
};
Ends ChannelEnds(const tinygltf::Model& m, const tinygltf::AnimationSampler& sampler,
                 int components, const std::string& what) {
  const std::vector<float> values = ReadFloats(m, sampler.output, components, what);
  const auto n = static_cast<std::size_t>(components);
  const bool cubic = sampler.interpolation == "CUBICSPLINE";
  const std::size_t keys = values.size() / n / (cubic ? 3 : 1);
  Ends ends;
  if (keys == 0) return ends;
  const std::size_t first = cubic ? 1 : 0, last = cubic ? 3 * (keys - 1) + 1 : keys - 1;
  ends.first.assign(values.begin() + static_cast<std::ptrdiff_t>(first * n),
                    values.begin() + static_cast<std::ptrdiff_t>((first + 1) * n));
  ends.last.assign(values.begin() + static_cast<std::ptrdiff_t>(last * n),
                   values.begin() + static_cast<std::ptrdiff_t>((last + 1) * n));
  return ends;
}

// Every node's world matrix from its local transforms (parents as WorldMatrices found them).
std::vector<glm::dmat4> Worlds(const std::vector<glm::dmat4>& local,
                               const std::vector<int>& parent) {
  std::vector<glm::dmat4> world(local.size());
  std::vector<char> done(local.size(), 0);
  std::vector<std::size_t> path;
  for (std::size_t i = 0; i < local.size(); ++i) {
    path.clear();
    for (int k = static_cast<int>(i); k >= 0 && !done[static_cast<std::size_t>(k)];
         k = parent[static_cast<std::size_t>(k)])
      path.push_back(static_cast<std::size_t>(k));
    for (auto k = path.rbegin(); k != path.rend(); ++k) {
      const int p = parent[*k];
      world[*k] = p < 0 ? local[*k] : world[static_cast<std::size_t>(p)] * local[*k];
      done[*k] = 1;
    }
  }
  return world;
}

InspectedAnimation InspectAnimation(const tinygltf::Model& m, std::size_t index,
                                    const std::vector<int>& parent, int root, double leg_length) {
  const tinygltf::Animation& a = m.animations[index];
  InspectedAnimation out;
  out.name = a.name;
  out.index = static_cast<std::uint32_t>(index);
  const std::string what =
      "glTF animation " + (a.name.empty() ? std::to_string(index) : "'" + a.name + "'");
  double begin = std::numeric_limits<double>::infinity(), end = -begin;
  std::vector<Trs> start(m.nodes.size()), finish(m.nodes.size());
  for (std::size_t n = 0; n < m.nodes.size(); ++n) start[n] = finish[n] = NodeTrs(m.nodes[n]);
  for (const tinygltf::AnimationChannel& c : a.channels) {
    if (c.sampler < 0 || static_cast<std::size_t>(c.sampler) >= a.samplers.size() ||
        c.target_node < 0 || static_cast<std::size_t>(c.target_node) >= m.nodes.size())
      throw ReadError(what + " has a channel whose sampler or node does not exist");
    const tinygltf::AnimationSampler& s = a.samplers[static_cast<std::size_t>(c.sampler)];
    const std::vector<float> times = ReadFloats(m, s.input, 1, what + " times");
    if (times.empty()) continue;
    begin = std::min(begin, static_cast<double>(times.front()));
    end = std::max(end, static_cast<double>(times.back()));
    out.keys = std::max(out.keys, times.size());
    const int components = c.target_path == "rotation" ? 4 : 3;
    if (c.target_path != "rotation" && c.target_path != "translation" && c.target_path != "scale")
      continue;
    const Ends e = ChannelEnds(m, s, components, what + " values");
    if (e.first.empty()) continue;
    Trs& a0 = start[static_cast<std::size_t>(c.target_node)];
    Trs& a1 = finish[static_cast<std::size_t>(c.target_node)];
    if (c.target_path == "translation") {
      a0.t = {e.first[0], e.first[1], e.first[2]}, a1.t = {e.last[0], e.last[1], e.last[2]};
    } else if (c.target_path == "scale") {
      a0.s = {e.first[0], e.first[1], e.first[2]}, a1.s = {e.last[0], e.last[1], e.last[2]};
    } else {
      a0.r = glm::normalize(glm::dquat(e.first[3], e.first[0], e.first[1], e.first[2]));
      a1.r = glm::normalize(glm::dquat(e.last[3], e.last[0], e.last[1], e.last[2]));
    }
  }
  out.duration = end > begin ? end - begin : 0.0;
  std::vector<glm::dmat4> l0(m.nodes.size()), l1(m.nodes.size());
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    const bool matrix = m.nodes[n].matrix.size() == 16;
    l0[n] = matrix ? LocalMatrix(m.nodes[n]) : start[n].Matrix();
    l1[n] = matrix ? LocalMatrix(m.nodes[n]) : finish[n].Matrix();
  }
  const glm::dvec3 d = Position(Worlds(l1, parent)[static_cast<std::size_t>(root)]) -
                       Position(Worlds(l0, parent)[static_cast<std::size_t>(root)]);
  out.root_travel = glm::length(glm::dvec2(d.x, d.z));
  out.in_place = out.root_travel < 0.05 * leg_length;
  return out;
}

// A value on one line, with a space after each comma and colon.
std::string Inline(const json& j) {
  if (j.is_primitive()) return j.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string out = j.is_object() ? "{ " : "[";
  std::size_t k = 0;
  for (auto it = j.begin(); it != j.end(); ++it, ++k) {
    if (k > 0) out += ", ";
    if (j.is_object())
      out += json(it.key()).dump(-1, ' ', false, json::error_handler_t::replace) + ": ";
    out += Inline(*it);
  }
  return out + (j.is_object() ? " }" : "]");
}

// A role map as a person edits it: an object's keys a line each down to a chain's limits, each
// joint's limit on one line, arrays of numbers or names on one line.
void WriteRoleMap(const json& j, int depth, std::string& out) {
  const bool flat = j.is_primitive() || depth >= 4 ||
                    (j.is_array() && std::all_of(j.begin(), j.end(),
                                                 [](const json& v) { return v.is_primitive(); }));
  if (flat) {
    out += Inline(j);
    return;
  }
  const std::string pad(static_cast<std::size_t>(2 * depth), ' ');
  const bool object = j.is_object();
  out += object ? "{\n" : "[\n";
  std::size_t k = 0;
  for (auto it = j.begin(); it != j.end(); ++it, ++k) {
    out += pad + "  ";
    if (object) out += json(it.key()).dump(-1, ' ', false, json::error_handler_t::replace) + ": ";
    WriteRoleMap(*it, depth + 1, out);
    out += k + 1 < j.size() ? ",\n" : "\n";
  }
  out += pad + (object ? "}" : "]");
}

}  // namespace

}  // namespace gltf

Error InspectGltf(std::span<const std::uint8_t> file, const std::filesystem::path& base,
                  std::uint32_t skin, GltfInspection& out) {
  using namespace json_reader;
  return ReadBoundary("glTF file", [&]() -> Error {
    std::string storage;
    const tinygltf::Model m = gltf::ReadModel(gltf::WithoutDracoIndices(file, storage), base);
    if (m.skins.empty())
      throw ReadError("glTF file has no skin: a character needs a skinned skeleton");
    if (skin >= m.skins.size())
      throw ReadError("skin " + std::to_string(skin) + " is not one of the file's " +
                      std::to_string(m.skins.size()) + " skins");
    const gltf::RestPose pose = gltf::ReadRestPose(m, skin, false);
    gltf::Inferred inferred = gltf::InferRoleMap(m, skin, pose);
    GltfInspection g;
    g.skins = static_cast<std::uint32_t>(m.skins.size());
    g.skin = skin;
    g.bind_pose = pose.from_bind;
    g.pose_gap = pose.gap;
    if (pose.gap_node >= 0)
      g.pose_gap_joint = gltf::NodeName(m, static_cast<std::size_t>(pose.gap_node));
    g.units = inferred.measures.units;
    g.height = inferred.measures.height;
    g.leg_length = inferred.measures.leg_length;
    g.height_from_mesh = inferred.measures.from_mesh;
    g.forward = inferred.roles["forward"].get<std::string>();
    // The joints, each after the one above it: depth first from the top joints, file order.
    const std::vector<int>& joints = m.skins[skin].joints;
    std::vector<int> up(m.nodes.size(), -1), index(m.nodes.size(), -1);
    std::vector<std::vector<int>> below(m.nodes.size());
    std::vector<int> tops;
    for (const int j : joints) {
      int k = pose.parent[static_cast<std::size_t>(j)];
      while (k >= 0 && !pose.in_skin[static_cast<std::size_t>(k)])
        k = pose.parent[static_cast<std::size_t>(k)];
      up[static_cast<std::size_t>(j)] = k;
      (k < 0 ? tops : below[static_cast<std::size_t>(k)]).push_back(j);
    }
    std::vector<std::pair<int, int>> stack;  // node, depth
    for (auto t = tops.rbegin(); t != tops.rend(); ++t) stack.push_back({*t, 0});
    while (!stack.empty()) {
      const auto [node, depth] = stack.back();
      stack.pop_back();
      const int parent = up[static_cast<std::size_t>(node)];
      index[static_cast<std::size_t>(node)] = static_cast<int>(g.joints.size());
      g.joints.push_back({gltf::NodeName(m, static_cast<std::size_t>(node)), node,
                          parent < 0 ? -1 : index[static_cast<std::size_t>(parent)], depth});
      const auto& children = below[static_cast<std::size_t>(node)];
      for (auto c = children.rbegin(); c != children.rend(); ++c) stack.push_back({*c, depth + 1});
    }
    int root = -1;
    for (const int j : joints)
      if (gltf::NodeName(m, static_cast<std::size_t>(j)) ==
          inferred.roles["root"].get<std::string>())
        root = j;
    for (std::size_t a = 0; a < m.animations.size(); ++a)
      g.animations.push_back(
          gltf::InspectAnimation(m, a, pose.parent, root, inferred.measures.leg_length));
    inferred.roles["comment"] =
        "Inferred by crowdik from the file's joints (docs/CHARACTER_FORMAT.md, \"The automatic "
        "role map\"): edit it and name it as the scene's character roles.";
    gltf::WriteRoleMap(inferred.roles, 0, g.roles);
    g.chains = std::move(inferred.lines);
    g.notes = std::move(inferred.notes);
    if (pose.from_bind && pose.gap > 0.03 * g.height)
      g.notes.push_back("the node pose is not the bind pose: joint '" + g.pose_gap_joint +
                        "' lies " + std::to_string(pose.gap) +
                        " m from it; the bind pose is the rest pose");
    out = std::move(g);
    return {};
  });
}

Error ReadGltfInspection(const std::filesystem::path& path, std::uint32_t skin,
                         GltfInspection& out) {
  std::string file;
  if (Error error = ReadFile(path, kMaxGltfBytes, file)) return error;
  if (Error error = InspectGltf({reinterpret_cast<const std::uint8_t*>(file.data()), file.size()},
                                path.parent_path(), skin, out))
    return {error.code, path.filename().string() + ": " + error.message};
  return {};
}

}  // namespace crowdik
