// glTF characters (crowdik/character.h): tinygltf reads the file; the skin's joints under the
// role map's root become the rig's joints, parents first, at their rest positions and with
// their own frames; the rig document that results (the role map's chains, sub-base and
// grounding with those joints) is loaded by LoadRig, so that a character's rig is checked by
// the same reader, with the same sentences, as a rig file.
#include <crowdik/character.h>
#include <crowdik/scene.h>

#include "json_reader.h"

#include <tiny_gltf.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <map>
#include <numbers>

namespace crowdik {

namespace {

using namespace json_reader;

// Images are never decoded: a character's textures play no part in its rig.
bool SkipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int,
               const unsigned char*, int, void*) {
  return true;
}

std::string NodeName(const tinygltf::Model& m, std::size_t node) {
  const std::string& name = m.nodes[node].name;
  return name.empty() ? "node " + std::to_string(node) : name;
}

// A node's local transform: its matrix, or T * R * S.
glm::dmat4 LocalMatrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    glm::dmat4 m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = n.matrix[static_cast<std::size_t>(c * 4 + r)];
    return m;
  }
  glm::dmat4 m(1.0);
  if (n.translation.size() == 3)
    m = glm::translate(m, glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4)
    m *= glm::mat4_cast(
        glm::normalize(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2])));
  if (n.scale.size() == 3) m = glm::scale(m, glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
  return m;
}

// Every node's world matrix, from its parents (a node is the child of at most one, and no node
// its own ancestor: refused otherwise, as glTF requires).
std::vector<glm::dmat4> WorldMatrices(const tinygltf::Model& m, std::vector<int>& parent) {
  const std::size_t n = m.nodes.size();
  parent.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    for (const int c : m.nodes[i].children) {
      if (c < 0 || static_cast<std::size_t>(c) >= n)
        throw JsonError("glTF node '" + NodeName(m, i) + "' has a child that does not exist");
      if (parent[static_cast<std::size_t>(c)] >= 0)
        throw JsonError("glTF node '" + NodeName(m, static_cast<std::size_t>(c)) +
                        "' has two parents");
      parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
    }
  std::vector<glm::dmat4> world(n);
  std::vector<char> done(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::size_t> path;  // i and its ancestors not yet done, nearest first
    for (int k = static_cast<int>(i); k >= 0 && !done[static_cast<std::size_t>(k)];
         k = parent[static_cast<std::size_t>(k)]) {
      if (path.size() > n)
        throw JsonError("glTF node '" + NodeName(m, i) + "' is its own ancestor");
      path.push_back(static_cast<std::size_t>(k));
    }
    for (auto k = path.rbegin(); k != path.rend(); ++k) {
      const int p = parent[*k];
      const glm::dmat4 local = LocalMatrix(m.nodes[*k]);
      world[*k] = p < 0 ? local : world[static_cast<std::size_t>(p)] * local;
      done[*k] = 1;
    }
  }
  return world;
}

// The rotation about +y that turns the file's `forward` axis onto +z.
glm::dquat ToCrowdik(const std::string& forward) {
  const double quarter = std::numbers::pi / 2.0;
  const glm::dvec3 up(0.0, 1.0, 0.0);
  if (forward == "+z") return glm::dquat(1.0, 0.0, 0.0, 0.0);
  if (forward == "-z") return glm::angleAxis(2.0 * quarter, up);
  if (forward == "+x") return glm::angleAxis(-quarter, up);
  if (forward == "-x") return glm::angleAxis(quarter, up);
  throw JsonError("role map forward must be +z, -z, +x or -x, not '" + forward + "'");
}

// A joint's frame at rest from its world matrix: a rotation and one positive scale, refused
// when the scale is uneven, sheared or mirrored (a rig's joints turn, they do not stretch).
glm::dquat JointFrame(const glm::dmat4& world, const std::string& name) {
  glm::dmat3 r(world);
  const double sx = glm::length(r[0]), sy = glm::length(r[1]), sz = glm::length(r[2]);
  const double s = (sx + sy + sz) / 3.0;
  if (!(s > 1e-9) || std::abs(sx - s) > 1e-3 * s || std::abs(sy - s) > 1e-3 * s ||
      std::abs(sz - s) > 1e-3 * s || glm::determinant(r) <= 0.0 ||
      std::abs(glm::dot(r[0], r[1])) > 1e-3 * s * s ||
      std::abs(glm::dot(r[1], r[2])) > 1e-3 * s * s ||
      std::abs(glm::dot(r[0], r[2])) > 1e-3 * s * s)
    throw JsonError("glTF joint '" + name +
                    "' is scaled unevenly, sheared or mirrored at rest: a joint may only be "
                    "turned and scaled evenly");
  return glm::normalize(glm::quat_cast(r / s));
}

tinygltf::Model ReadModel(std::span<const std::uint8_t> file, const std::filesystem::path& base) {
  if (file.size() > kMaxGltfBytes)
    throw JsonError("a glTF file may have at most 256 MiB, this one has " +
                    std::to_string(file.size()) + " bytes");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&SkipImage, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const bool binary =
      file.size() >= 4 && file[0] == 'g' && file[1] == 'l' && file[2] == 'T' && file[3] == 'F';
  const std::string dir = base.string();
  const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, file.data(),
                                                       static_cast<unsigned int>(file.size()), dir)
                         : loader.LoadASCIIFromString(&model, &err, &warn,
                                                      reinterpret_cast<const char*>(file.data()),
                                                      static_cast<unsigned int>(file.size()), dir);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw JsonError(std::string("glTF file: ") + (err.empty() ? "cannot be read" : err));
  }
  return model;
}

}  // namespace

Error LoadGltfCharacter(std::span<const std::uint8_t> file, const std::filesystem::path& base,
                        std::string_view roles_text, Character& out) {
  try {
    const json roles = Parse(roles_text, "role map");
    Keys(roles, "a role map",
         {"comment", "name", "forward", "skin", "root", "leave_out", "sub_base", "grounding",
          "chains"});
    const tinygltf::Model m = ReadModel(file, base);
    if (m.skins.empty())
      throw JsonError("glTF file has no skin: a character needs a skinned skeleton");
    const std::uint32_t skin_index =
        roles.contains("skin") ? Count(roles["skin"], "role map skin", 1u << 20) : 0u;
    if (skin_index >= m.skins.size())
      throw JsonError("role map skin " + std::to_string(skin_index) + " is not one of the file's " +
                      std::to_string(m.skins.size()) + " skins");
    const tinygltf::Skin& skin = m.skins[skin_index];
    std::vector<int> parent;
    const std::vector<glm::dmat4> world = WorldMatrices(m, parent);

    // The skin's joints by name (each name once), and those left out with their descendants.
    std::map<std::string, int> joint_of;
    std::vector<char> in_skin(m.nodes.size(), 0), left_out(m.nodes.size(), 0);
    for (const int j : skin.joints) {
      if (j < 0 || static_cast<std::size_t>(j) >= m.nodes.size())
        throw JsonError("glTF skin " + std::to_string(skin_index) +
                        " names a node that does not exist");
      if (!joint_of.emplace(NodeName(m, static_cast<std::size_t>(j)), j).second)
        throw JsonError("glTF skin " + std::to_string(skin_index) + " has two joints named '" +
                        NodeName(m, static_cast<std::size_t>(j)) + "'");
      in_skin[static_cast<std::size_t>(j)] = 1;
    }
    const auto joint_named = [&](const json& j, const std::string& what) {
      const std::string name = Text(j, what);
      const auto found = joint_of.find(name);
      if (found == joint_of.end())
        throw JsonError(what + " '" + name + "' is not a joint of the file's skin " +
                        std::to_string(skin_index));
      return found->second;
    };
    if (roles.contains("leave_out")) {
      if (!roles["leave_out"].is_array())
        throw JsonError("role map leave_out must be an array of joint names");
      for (const json& name : roles["leave_out"])
        left_out[static_cast<std::size_t>(joint_named(name, "role map leave_out joint"))] = 1;
    }
    const int root = joint_named(Field(roles, "root", "a role map"), "role map root");

    // The rig's joints: the root and the skin's joints below it, depth first, parents first.
    const glm::dquat to_crowdik =
        ToCrowdik(roles.contains("forward") ? Text(roles["forward"], "role map forward") : "+z");
    Character c;
    c.to_crowdik = glm::quat(to_crowdik);
    json joints = json::array();
    std::vector<int> stack = {root};
    while (!stack.empty()) {
      const int node = stack.back();
      stack.pop_back();
      if (c.nodes.size() >= CROWDIK_MAX_RIG_JOINTS)
        throw JsonError("the skin has more than " + std::to_string(CROWDIK_MAX_RIG_JOINTS) +
                        " joints under '" + NodeName(m, static_cast<std::size_t>(root)) +
                        "', the most a rig may have: leave some out (role map leave_out)");
      const std::string name = NodeName(m, static_cast<std::size_t>(node));
      const glm::dmat4& w = world[static_cast<std::size_t>(node)];
      const glm::dvec3 position = to_crowdik * glm::dvec3(w[3]);
      const glm::dquat frame = to_crowdik * JointFrame(w, name);
      json joint = {{"name", name},
                    {"position", {position.x, position.y, position.z}},
                    {"rotation", {frame.x, frame.y, frame.z, frame.w}}};
      joint["parent"] =
          node == root
              ? json(nullptr)
              : json(NodeName(m, static_cast<std::size_t>(parent[static_cast<std::size_t>(node)])));
      joints.push_back(joint);
      c.nodes.push_back(node);
      const auto& children = m.nodes[static_cast<std::size_t>(node)].children;
      for (auto k = children.rbegin(); k != children.rend(); ++k)
        if (in_skin[static_cast<std::size_t>(*k)] && !left_out[static_cast<std::size_t>(*k)])
          stack.push_back(*k);
    }
    json rig = {{"name", roles.value("name", json("character"))},
                {"joints", joints},
                {"chains", Field(roles, "chains", "a role map")}};
    for (const char* key : {"sub_base", "grounding"})
      if (roles.contains(key)) rig[key] = roles[key];
    if (Error error = LoadRig(rig.dump(), c.rig)) throw JsonError("role map: " + error.message);
    out = std::move(c);
  } catch (const JsonError& e) {
    return InvalidInput(e.what());
  } catch (const json::exception& e) {
    return InvalidInput(std::string("role map JSON: ") + e.what());
  }
  return {};
}

Error ReadGltfCharacter(const std::filesystem::path& gltf, const std::filesystem::path& roles,
                        Character& character) {
  std::string file, text;
  if (Error error = ReadFile(gltf, kMaxGltfBytes, file)) return error;
  if (Error error = ReadFile(roles, json_reader::kMaxDocumentBytes, text)) return error;
  if (Error error =
          LoadGltfCharacter({reinterpret_cast<const std::uint8_t*>(file.data()), file.size()},
                            gltf.parent_path(), text, character))
    return {error.code,
            gltf.filename().string() + " with " + roles.filename().string() + ": " + error.message};
  return {};
}

}  // namespace crowdik
