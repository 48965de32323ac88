// glTF characters (crowdik/character.h): tinygltf reads the file; the skin's joints under the
// role map's root become the rig's joints, parents first, at their rest positions and with
// their own frames; the rig document that results (the role map's chains, sub-base and
// grounding with those joints) is loaded by LoadRig, so that a character's rig is checked by
// the same reader, with the same sentences, as a rig file.
#include <crowdik/character.h>
#include <crowdik/scene.h>

#include "gltf_model.h"
#include "json_reader.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <map>
#include <numbers>

namespace crowdik {

namespace {

using namespace json_reader;
using gltf::NodeName;

// The rotation about +y that turns the file's `forward` axis onto +z.
glm::dquat ToCrowdik(const std::string& forward) {
  const double quarter = std::numbers::pi / 2.0;
  const glm::dvec3 up(0.0, 1.0, 0.0);
  if (forward == "+z") return glm::dquat(1.0, 0.0, 0.0, 0.0);
  if (forward == "-z") return glm::angleAxis(2.0 * quarter, up);
  if (forward == "+x") return glm::angleAxis(-quarter, up);
  if (forward == "-x") return glm::angleAxis(quarter, up);
  throw ReadError("role map forward must be +z, -z, +x or -x, not '" + forward + "'");
}

}  // namespace

Error LoadGltfCharacter(std::span<const std::uint8_t> file, const std::filesystem::path& base,
                        std::string_view roles_text, Character& out) {
  return ReadBoundary("role map", [&]() -> Error {
    const json roles = Parse(roles_text, "role map");
    Keys(roles, "a role map",
         {"comment", "name", "forward", "skin", "root", "leave_out", "sub_base", "grounding",
          "chains"});
    const tinygltf::Model m = gltf::ReadModel(file, base);
    if (m.skins.empty())
      throw ReadError("glTF file has no skin: a character needs a skinned skeleton");
    const std::uint32_t skin_index =
        roles.contains("skin") ? Count(roles["skin"], "role map skin", 1u << 20) : 0u;
    if (skin_index >= m.skins.size())
      throw ReadError("role map skin " + std::to_string(skin_index) + " is not one of the file's " +
                      std::to_string(m.skins.size()) + " skins");
    const tinygltf::Skin& skin = m.skins[skin_index];
    std::vector<int> parent;
    const std::vector<glm::dmat4> world = gltf::WorldMatrices(m, parent);

    // The skin's joints by name (each name once), and those left out with their descendants.
    std::map<std::string, int> joint_of;
    std::vector<char> in_skin(m.nodes.size(), 0), left_out(m.nodes.size(), 0);
    for (const int j : skin.joints) {
      if (j < 0 || static_cast<std::size_t>(j) >= m.nodes.size())
        throw ReadError("glTF skin " + std::to_string(skin_index) + " names node " +
                        std::to_string(j) + ", which does not exist");
      if (!joint_of.emplace(NodeName(m, static_cast<std::size_t>(j)), j).second)
        throw ReadError("glTF skin " + std::to_string(skin_index) + " has two joints named '" +
                        NodeName(m, static_cast<std::size_t>(j)) + "'");
      in_skin[static_cast<std::size_t>(j)] = 1;
    }
    const auto joint_named = [&](const json& j, const std::string& what) {
      const std::string name = Text(j, what);
      const auto found = joint_of.find(name);
      if (found == joint_of.end())
        throw ReadError(what + " '" + name + "' is not a joint of the file's skin " +
                        std::to_string(skin_index));
      return found->second;
    };
    if (roles.contains("leave_out")) {
      if (!roles["leave_out"].is_array())
        throw ReadError("role map leave_out must be an array of joint names");
      for (const json& name : roles["leave_out"])
        left_out[static_cast<std::size_t>(joint_named(name, "role map leave_out joint"))] = 1;
    }
    const int root = joint_named(Field(roles, "root", "a role map"), "role map root");
    if (left_out[static_cast<std::size_t>(root)])
      throw ReadError("role map leave_out names the root '" +
                      NodeName(m, static_cast<std::size_t>(root)) + "'");

    // The rig's joints: the root and the skin's joints below it, depth first, parents first.
    // A node between two joints that is not a joint itself (a helper, a constraint's empty) is
    // walked through: the joint below it hangs from the nearest joint above.
    const glm::dquat to_crowdik =
        ToCrowdik(roles.contains("forward") ? Text(roles["forward"], "role map forward") : "+z");
    Character c;
    c.to_crowdik = glm::quat(to_crowdik);
    json joints = json::array();
    struct Visit {
      int node, rig_parent;  // the nearest joint above, -1 for the root
    };
    std::vector<Visit> stack = {{root, -1}};  // WorldMatrices refused cycles: the walk ends
    while (!stack.empty()) {
      const auto [node, rig_parent] = stack.back();
      stack.pop_back();
      const auto& children = m.nodes[static_cast<std::size_t>(node)].children;
      if (!in_skin[static_cast<std::size_t>(node)]) {  // a helper: walked through
        for (auto k = children.rbegin(); k != children.rend(); ++k)
          if (!left_out[static_cast<std::size_t>(*k)]) stack.push_back({*k, rig_parent});
        continue;
      }
      if (c.nodes.size() >= CROWDIK_MAX_RIG_JOINTS)
        throw ReadError("the skin has more than " + std::to_string(CROWDIK_MAX_RIG_JOINTS) +
                        " joints under '" + NodeName(m, static_cast<std::size_t>(root)) +
                        "', the most a rig may have: leave some out (role map leave_out)");
      const std::string name = NodeName(m, static_cast<std::size_t>(node));
      const glm::dmat4& w = world[static_cast<std::size_t>(node)];
      const glm::dvec3 position = to_crowdik * glm::dvec3(w[3]);
      if (!std::isfinite(position.x) || !std::isfinite(position.y) || !std::isfinite(position.z))
        throw ReadError("glTF joint '" + name + "' is not at a finite position at rest");
      const glm::dquat frame = to_crowdik * gltf::JointFrame(w, name, "at rest");
      json joint = {{"name", name},
                    {"position", {position.x, position.y, position.z}},
                    {"rotation", {frame.x, frame.y, frame.z, frame.w}}};
      joint["parent"] =
          rig_parent < 0 ? json(nullptr) : json(NodeName(m, static_cast<std::size_t>(rig_parent)));
      joints.push_back(joint);
      c.nodes.push_back(node);
      for (auto k = children.rbegin(); k != children.rend(); ++k)
        if (!left_out[static_cast<std::size_t>(*k)]) stack.push_back({*k, node});
    }
    json rig = {{"name", roles.value("name", json("character"))},
                {"joints", joints},
                {"chains", Field(roles, "chains", "a role map")}};
    for (const char* key : {"sub_base", "grounding"})
      if (roles.contains(key)) rig[key] = roles[key];
    if (Error error = LoadRig(rig.dump(), c.rig))
      throw ReadError(Error(error.code, "role map: " + error.message));
    out = std::move(c);
    return {};
  });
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
