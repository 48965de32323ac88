// glTF characters (crowdik/character.h): tinygltf reads the file; the skin's joints under the
// role map's root become the rig's joints, parents first, at their rest positions and with
// their own frames; the rig document that results (the role map's chains, sub-base and
// grounding with those joints) is loaded by LoadRig, so that a character's rig is checked by
// the same reader, with the same sentences, as a rig file.
#include <crowdik/character.h>
#include <crowdik/scene.h>

#include "gltf_model.h"
#include "json_reader.h"
#include "role_map_internal.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace crowdik {

namespace {

using namespace json_reader;
using gltf::NodeName;

// Multiplies the lengths of a role map's chains (tolerance, heel, toe) and grounding (max_step,
// max_pelvis_drop, max_offset_speed, tilt_fade_height) by k; values of the wrong type are left
// for LoadRig to refuse.
void ScaleLengths(json& rig, double k) {
  const auto scale = [k](json& v) {
    if (v.is_number()) v = v.get<double>() * k;
    if (v.is_array())
      for (json& x : v)
        if (x.is_number()) x = x.get<double>() * k;
  };
  if (rig.contains("chains") && rig["chains"].is_array())
    for (json& chain : rig["chains"])
      if (chain.is_object())
        for (const char* key : {"tolerance", "heel", "toe"})
          if (chain.contains(key)) scale(chain[key]);
  if (rig.contains("grounding") && rig["grounding"].is_object())
    for (const char* key : {"max_step", "max_pelvis_drop", "max_offset_speed", "tilt_fade_height"})
      if (rig["grounding"].contains(key)) scale(rig["grounding"][key]);
}

std::string Figure(double value, int digits = 3) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return text;
}

}  // namespace

std::vector<std::string> CharacterReport(const Character& c) {
  std::vector<std::string> lines;
  std::string size = "character: " + Figure(c.height) + " m tall at its " +
                     (c.bind_pose ? "bind pose" : "node pose") + ", legs " + Figure(c.leg_length) +
                     " m";
  if (c.units != 1.0f)
    size += "; the file's unit is " + Figure(c.units) + " m (" +
            Figure(c.height / c.scale / c.units) + " units tall)";
  if (c.scale != 1.0f) size += "; scaled by " + Figure(c.scale) + " to the height asked";
  lines.push_back(size);
  for (const std::string& line : c.inferred) lines.push_back("inferred " + line);
  for (const std::string& note : c.notes) lines.push_back("note: " + note);
  return lines;
}

Error LoadGltfCharacter(std::span<const std::uint8_t> file, const std::filesystem::path& base,
                        std::string_view roles_text, Character& out) {
  return LoadGltfCharacter(file, base, roles_text, CharacterOptions{}, out);
}

Error LoadGltfCharacter(std::span<const std::uint8_t> file, const std::filesystem::path& base,
                        std::string_view roles_text, const CharacterOptions& options,
                        Character& out) {
  return ReadBoundary("role map", [&]() -> Error {
    const bool given = roles_text.find_first_not_of(" \t\r\n") != std::string_view::npos;
    json roles = given ? Parse(roles_text, "role map") : json::object();
    Keys(roles, "a role map",
         {"comment", "name", "forward", "skin", "root", "leave_out", "sub_base", "grounding",
          "chains"});
    if (!(options.height == 0.0f || (options.height >= 0.1f && options.height <= 10.0f)))
      throw ReadError("character height must be in [0.1, 10] m (or 0: the file's own size), not " +
                      Figure(options.height));
    std::string storage;
    const tinygltf::Model m = gltf::ReadModel(gltf::WithoutDracoIndices(file, storage), base);
    if (m.skins.empty())
      throw ReadError("glTF file has no skin: a character needs a skinned skeleton");
    const std::uint32_t skin_index =
        roles.contains("skin") ? Count(roles["skin"], "role map skin", 1u << 20) : 0u;
    if (skin_index >= m.skins.size())
      throw ReadError("role map skin " + std::to_string(skin_index) + " is not one of the file's " +
                      std::to_string(m.skins.size()) + " skins");
    const tinygltf::Skin& skin = m.skins[skin_index];
    const gltf::RestPose pose = gltf::ReadRestPose(m, skin_index, options.node_pose);
    const std::vector<glm::dmat4>& world = pose.world;
    Character c;

    // A role map without chains is completed from the inferred one, key by key (grounding's
    // keys one by one); one with chains is taken as it is.
    const gltf::Inferred inferred =
        gltf::InferOrMeasure(m, skin_index, pose, !roles.contains("chains"));
    for (const auto& [key, value] : inferred.roles.items()) {
      if (!roles.contains(key)) {
        roles[key] = value;
        if (key == "chains") c.inferred = inferred.lines;
      } else if (key == "grounding" && roles[key].is_object()) {
        for (const auto& [k, v] : value.items())
          if (!roles[key].contains(k)) roles[key][k] = v;
      }
    }
    c.notes = inferred.notes;
    if (roles.contains("chains") && roles["chains"].is_array() && roles["chains"].empty())
      throw ReadError("role map chains is empty: a character needs at least its legs");

    // The skin's joints by name (each name once), and those left out with their descendants.
    std::map<std::string, int> joint_of;
    std::vector<char> in_skin(m.nodes.size(), 0), left_out(m.nodes.size(), 0);
    for (const int j : skin.joints) {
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
    const glm::dquat to_crowdik = gltf::ToCrowdik(
        roles.contains("forward") ? Text(roles["forward"], "role map forward") : "+z");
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

    // A chain naming a joint of the skin that hangs outside the root's subtree (an IK control,
    // a second hierarchy): said where it hangs.
    std::vector<char> in_rig(m.nodes.size(), 0);
    for (const int n : c.nodes) in_rig[static_cast<std::size_t>(n)] = 1;
    if (roles.contains("chains") && roles["chains"].is_array())
      for (const json& chain : roles["chains"]) {
        if (!chain.is_object() || !chain.contains("joints") || !chain["joints"].is_array())
          continue;
        for (const json& name : chain["joints"]) {
          if (!name.is_string()) continue;
          const auto found = joint_of.find(name.get<std::string>());
          if (found == joint_of.end() || in_rig[static_cast<std::size_t>(found->second)]) continue;
          bool under_root = false;
          for (int k = found->second; k >= 0; k = pose.parent[static_cast<std::size_t>(k)])
            under_root = under_root || k == root;
          if (under_root) continue;  // left out: LoadRig names it
          const int up = pose.parent[static_cast<std::size_t>(found->second)];
          throw ReadError(
              "role map: chain '" + chain.value("name", std::string("?")) + "' names joint '" +
              found->first + "', which is not a joint of the rig: it hangs from " +
              (up < 0 ? std::string("no node (a root of the scene)")
                      : "'" + NodeName(m, static_cast<std::size_t>(up)) + "'") +
              ", outside the subtree of the root '" + NodeName(m, static_cast<std::size_t>(root)) +
              "'; name the joint below the root that the mesh follows, or a root above both");
        }
      }

    // Sizes: the file's, then what the options ask.
    double height = inferred.measures.height;
    double k = 1.0;
    if (options.height > 0.0f) {
      if (!(height > 0.0))
        throw ReadError("the character has no height at rest to scale to " +
                        Figure(options.height) + " m");
      k = options.height / height;
    }
    if (k != 1.0)
      for (json& joint : joints)
        for (json& x : joint["position"]) x = x.get<double>() * k;
    json rig = {{"name", roles.value("name", json("character"))},
                {"joints", joints},
                {"chains", Field(roles, "chains", "a role map")}};
    for (const char* key : {"sub_base", "grounding"})
      if (roles.contains(key)) rig[key] = roles[key];
    if (k != 1.0) ScaleLengths(rig, k);
    if (Error error = LoadRig(rig.dump(), c.rig))
      throw ReadError(Error(error.code, "role map: " + error.message));
    c.scale = static_cast<float>(k);
    c.height = static_cast<float>(height * k);
    c.units = static_cast<float>(inferred.measures.units);
    c.bind_pose = pose.from_bind && !options.node_pose;
    for (const RigChain& chain : c.rig.chains) {
      if (chain.role != CROWDIK_ROLE_LEG) continue;
      float length = 0.0f;
      for (std::uint32_t j = 1; j <= chain.effector; ++j)
        length += glm::length(c.rig.joints[chain.joint[j]].offset_ls);
      c.leg_length = std::max(c.leg_length, length);
    }
    if (pose.gap > 0.03 * height)
      c.notes.push_back(
          std::string("the file's node pose is not its bind pose: joint '") +
          NodeName(m, static_cast<std::size_t>(pose.gap_node)) + "' lies " + Figure(pose.gap * k) +
          " m (" + Figure(100.0 * pose.gap / height, 2) +
          " % of the height) from where the mesh is bound; " +
          (options.node_pose
               ? "the node pose is the rest pose, as the scene asks (\"pose\": \"node\")"
               : "the bind pose is the rest pose (a scene's character \"pose\": \"node\" chooses "
                 "the node pose)"));
    out = std::move(c);
    return {};
  });
}

Error ReadGltfCharacter(const std::filesystem::path& gltf, const std::filesystem::path& roles,
                        Character& character) {
  return ReadGltfCharacter(gltf, roles, CharacterOptions{}, character);
}

Error ReadGltfCharacter(const std::filesystem::path& gltf, const std::filesystem::path& roles,
                        const CharacterOptions& options, Character& character) {
  std::string file, text;
  if (Error error = ReadFile(gltf, kMaxGltfBytes, file)) return error;
  if (!roles.empty())
    if (Error error = ReadFile(roles, json_reader::kMaxDocumentBytes, text)) return error;
  if (Error error =
          LoadGltfCharacter({reinterpret_cast<const std::uint8_t*>(file.data()), file.size()},
                            gltf.parent_path(), text, options, character))
    return {error.code, gltf.filename().string() +
                            (roles.empty() ? std::string() : " with " + roles.filename().string()) +
                            ": " + error.message};
  return {};
}

}  // namespace crowdik
