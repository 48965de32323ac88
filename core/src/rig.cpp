// Rig descriptions: JSON (rigs/*.json) to crowdik::Rig, with a message naming the
// joint, chain or key at fault. nlohmann-json parses; the shape of the document is checked here,
// the rig that results by ValidateRig (rig_check.cpp).
#include <crowdik/humanoid.h>

#include <default_rig.h>  // kDefaultHumanoidRigJson, generated from rigs/humanoid.json

#include "json_reader.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace crowdik {

namespace {

using namespace json_reader;

constexpr float kDegree = std::numbers::pi_v<float> / 180.0f;

// A position or offset of a rig: metres, within 1 km, so that no sum of them overflows.
glm::vec3 RigVec3(const json& j, const std::string& what) {
  const glm::vec3 v = Vec3(j, what);
  if (std::abs(v.x) > 1e3f || std::abs(v.y) > 1e3f || std::abs(v.z) > 1e3f)
    throw ReadError(what + " must be within 1000 m");
  return v;
}

// A rest rotation: a unit quaternion [x, y, z, w] (glTF's order), within 1e-3 of unit length,
// stored normalised.
glm::quat RestRotation(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 4) throw ReadError(what + " must be a quaternion [x, y, z, w]");
  const glm::quat q(Number(j[3], what), Number(j[0], what), Number(j[1], what), Number(j[2], what));
  const float length = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!(std::abs(length - 1.0f) <= 1e-3f))
    throw ReadError(what + " must be a unit quaternion (length within 1e-3 of 1)");
  return q / length;
}

JointLimit ParseLimit(const json& j, const std::string& what) {
  Keys(j, what + " limit", {"hinge", "cone", "twist"});
  if (j.empty()) throw ReadError(what + " limit must have a hinge, cone or twist");
  JointLimit limit{};
  if (j.contains("hinge")) {
    const json& h = j["hinge"];
    Keys(h, what + " hinge", {"axis", "reference", "range"});
    const glm::vec3 axis = UnitVec3(Field(h, "axis", what + " hinge"), what + " hinge axis");
    const glm::vec3 ref =
        UnitVec3(Field(h, "reference", what + " hinge"), what + " hinge reference");
    if (std::abs(glm::dot(axis, ref)) > 1e-3f)
      throw ReadError(what + " hinge reference must be perpendicular to its axis");
    const json& range = Field(h, "range", what + " hinge");
    if (!range.is_array() || range.size() != 2)
      throw ReadError(what + " hinge range must be [min, max]");
    const float lo = Number(range[0], what + " hinge range"),
                hi = Number(range[1], what + " hinge range");
    if (lo > hi) throw ReadError(what + " hinge range must have min <= max");
    limit = HingeLimit(axis, ref, lo * kDegree, hi * kDegree);
  }
  if (j.contains("cone")) {
    if (j.contains("hinge")) throw ReadError(what + " cannot have both a hinge and a cone");
    const json& c = j["cone"];
    Keys(c, what + " cone", {"axis", "angle"});
    const float angle = Number(Field(c, "angle", what + " cone"), what + " cone angle");
    if (angle < 0.0f || angle > 180.0f) throw ReadError(what + " cone angle must be in [0, 180]");
    limit =
        ConeLimit(UnitVec3(Field(c, "axis", what + " cone"), what + " cone axis"), angle * kDegree);
  }
  if (j.contains("twist")) {
    const json& t = j["twist"];
    if (!t.is_array() || t.size() != 2) throw ReadError(what + " twist must be [min, max]");
    const float lo = Number(t[0], what + " twist"), hi = Number(t[1], what + " twist");
    if (lo < -180.0f || lo > 0.0f || hi < 0.0f || hi > 180.0f)
      throw ReadError(what + " twist must have -180 <= min <= 0 <= max <= 180");
    limit = TwistLimit(limit, lo * kDegree, hi * kDegree);
  }
  return limit;
}

std::uint32_t Role(const std::string& role, const std::string& what) {
  if (role == "leg") return CROWDIK_ROLE_LEG;
  if (role == "spine") return CROWDIK_ROLE_SPINE;
  if (role == "arm") return CROWDIK_ROLE_ARM;
  throw ReadError(what + " role must be leg, spine or arm, not '" + role + "'");
}

void ParseJoints(const json& doc, Rig& rig, std::vector<glm::vec3>& rest_ms) {
  const json& joints = Field(doc, "joints", "a rig");
  if (!joints.is_array() || joints.empty() || joints.size() > CROWDIK_MAX_RIG_JOINTS)
    throw ReadError("joints must be an array of 1 to " + std::to_string(CROWDIK_MAX_RIG_JOINTS) +
                    " joints");
  for (const json& j : joints) {
    if (!j.is_object()) throw ReadError("a joint must be an object");
    const std::string name = Text(Field(j, "name", "a joint"), "a joint's name");
    Keys(j, "joint '" + name + "'", {"name", "parent", "position", "rotation"});
    if (rig.JointIndex(name) >= 0) throw ReadError("joint '" + name + "' is defined twice");
    rig.joint_names.push_back(name);
  }
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const json& j = joints[i];
    const std::string& name = rig.joint_names[i];
    RigJoint joint{CROWDIK_NO_PARENT, glm::vec3(0.0f), CROWDIK_NO_CHAIN};
    rest_ms.push_back(
        RigVec3(Field(j, "position", "joint '" + name + "'"), "joint '" + name + "' position"));
    const json& parent = Field(j, "parent", "joint '" + name + "'");
    if (parent.is_null()) {
      if (i != 0)
        throw ReadError("joint '" + name + "' has no parent; only the first joint may be the root");
    } else {
      const std::string parent_name = Text(parent, "joint '" + name + "' parent");
      const int p = rig.JointIndex(parent_name);
      if (p < 0)
        throw ReadError("joint '" + name + "' has parent '" + parent_name +
                        "', which is not a joint");
      if (p >= static_cast<int>(i))
        throw ReadError("joint '" + name + "' comes before its parent '" + parent_name +
                        "': list parents first (this also rules out cycles)");
      joint.parent = static_cast<std::uint32_t>(p);
      joint.offset_ls = rest_ms[i] - rest_ms[static_cast<std::size_t>(p)];
    }
    if (i == 0 && !parent.is_null())
      throw ReadError("the first joint, '" + name + "', must be the root (parent null)");
    rig.joints.push_back(joint);
    if (j.contains("rotation")) {
      rig.rest_rotations.resize(joints.size(), glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
      rig.rest_rotations[i] = RestRotation(j["rotation"], "joint '" + name + "' rotation");
    }
  }
}

// A chain's "joints": a parent path of named joints, none in another chain, none the root's
// zero-length bone; each joint is marked as the chain's (the chain's index is the next one).
void ParseChainJoints(const json& c, const std::string& what, Rig& rig, RigChain& chain) {
  const json& names = Field(c, "joints", what);
  if (!names.is_array() || names.size() < 2 || names.size() > CROWDIK_MAX_RIG_CHAIN_JOINTS)
    throw ReadError(what + " must list 2 to " + std::to_string(CROWDIK_MAX_RIG_CHAIN_JOINTS) +
                    " joints");
  chain.joint_count = static_cast<std::uint32_t>(names.size());
  for (std::uint32_t k = 0; k < chain.joint_count; ++k) {
    const std::string joint_name = Text(names[k], what + " joint");
    const int j = rig.JointIndex(joint_name);
    if (j < 0) throw ReadError(what + " names joint '" + joint_name + "', which is not a joint");
    if (k > 0 && rig.joints[static_cast<std::size_t>(j)].parent != chain.joint[k - 1])
      throw ReadError(what + ": joint '" + joint_name + "' is not a child of '" +
                      rig.joint_names[chain.joint[k - 1]] + "': a chain must be a parent path");
    if (k > 0 && glm::dot(rig.joints[static_cast<std::size_t>(j)].offset_ls,
                          rig.joints[static_cast<std::size_t>(j)].offset_ls) < 1e-8f)
      throw ReadError(what + ": the bone to joint '" + joint_name +
                      "' has zero length, so it has no direction");
    RigJoint& joint = rig.joints[static_cast<std::size_t>(j)];
    if (joint.chain != CROWDIK_NO_CHAIN)
      throw ReadError(what + ": joint '" + joint_name + "' is already in chain '" +
                      rig.chain_names[joint.chain] + "'");
    joint.chain = static_cast<std::uint32_t>(rig.chains.size());
    chain.joint[k] = static_cast<std::uint32_t>(j);
    chain.limit[k] = CROWDIK_NO_LIMIT;
  }
}

// A chain's "limits": an object from the chain's joint names to limits, appended to rig.limits.
void ParseChainLimits(const json& limits, const std::string& what, Rig& rig, RigChain& chain) {
  if (!limits.is_object()) throw ReadError(what + " limits must be an object of joint names");
  for (const auto& [joint_name, limit] : limits.items()) {
    std::uint32_t k = 0;
    while (k < chain.joint_count && rig.joint_names[chain.joint[k]] != joint_name) ++k;
    if (k == chain.joint_count)
      throw ReadError(what + " limits joint '" + joint_name + "', which is not in the chain");
    chain.limit[k] = static_cast<std::uint32_t>(rig.limits.size());
    rig.limits.push_back(ParseLimit(limit, what + " joint '" + joint_name + "'"));
  }
}

void ParseChain(const json& c, Rig& rig) {
  if (!c.is_object()) throw ReadError("a chain must be an object");
  const std::string name = Text(Field(c, "name", "a chain"), "a chain's name");
  const std::string what = "chain '" + name + "'";
  Keys(c, what,
       {"name", "role", "joints", "effector", "pole", "pole_weight", "iterations", "tolerance",
        "weight", "heel", "toe", "limits"});
  if (rig.ChainIndex(name) >= 0) throw ReadError(what + " is defined twice");
  RigChain chain{};
  chain.role = Role(Text(Field(c, "role", what), what + " role"), what);
  ParseChainJoints(c, what, rig, chain);
  if (chain.joint[0] == 0)
    throw ReadError(what + " must not contain the root joint '" + rig.joint_names[0] + "'");
  const std::string effector = Text(Field(c, "effector", what), what + " effector");
  chain.effector = CROWDIK_NO_LIMIT;
  for (std::uint32_t k = 1; k < chain.joint_count; ++k)
    if (rig.joint_names[chain.joint[k]] == effector) chain.effector = k;
  if (chain.effector == CROWDIK_NO_LIMIT)
    throw ReadError(what + " effector '" + effector + "' is not one of its joints after the first");
  chain.max_iterations =
      Count(c.value("iterations", json(16u)), what + " iterations", CROWDIK_MAX_ITERATIONS);
  chain.tolerance = Number(c.value("tolerance", json(0.001)), what + " tolerance");
  chain.weight = Number(c.value("weight", json(0.0)), what + " weight");
  chain.pole_weight = Number(c.value("pole_weight", json(0.0)), what + " pole_weight");
  if (chain.tolerance < 0.0f || chain.weight < 0.0f || chain.pole_weight < 0.0f ||
      chain.pole_weight > 1.0f)
    throw ReadError(what + ": tolerance and weight must be >= 0, pole_weight in [0, 1]");
  chain.pole_ms =
      c.contains("pole") ? UnitVec3(c["pole"], what + " pole") : glm::vec3(0.0f, 0.0f, 1.0f);
  if (chain.role == CROWDIK_ROLE_LEG) {
    chain.heel_ls = RigVec3(Field(c, "heel", what), what + " heel");
    chain.toe_ls = RigVec3(Field(c, "toe", what), what + " toe");
  } else if (c.contains("heel") || c.contains("toe")) {  // a sole on another chain: a slip
    throw ReadError(what + " has a " + (c.contains("heel") ? "heel" : "toe") +
                    ", which only a leg has: its role is '" + Text(c["role"], what + " role") +
                    "'");
  }
  if (c.contains("limits")) ParseChainLimits(c["limits"], what, rig, chain);
  rig.chain_names.push_back(name);
  rig.chains.push_back(chain);
}

// The rig-wide fields: counts, the sub-base, the grounding settings. Their ranges and the
// structure (legs, then the spine, then arms, hanging from the sub-base) are ValidateRig's.
void ParseRigInfo(Rig& rig, const json& doc) {
  rig.info.joint_count = static_cast<std::uint32_t>(rig.joints.size());
  rig.info.chain_count = static_cast<std::uint32_t>(rig.chains.size());
  rig.info.leg_count = static_cast<std::uint32_t>(std::ranges::count_if(
      rig.chains, [](const RigChain& c) { return c.role == CROWDIK_ROLE_LEG; }));
  rig.info.sub_base = CROWDIK_NO_PARENT;
  if (doc.contains("sub_base")) {
    const std::string sub_base = Text(doc["sub_base"], "sub_base");
    const int j = rig.JointIndex(sub_base);
    if (j < 0) throw ReadError("sub_base '" + sub_base + "' is not a joint");
    rig.info.sub_base = static_cast<std::uint32_t>(j);
  }
  const json grounding = doc.value("grounding", json::object());
  Keys(grounding, "grounding",
       {"max_ankle_angle", "max_step", "max_pelvis_drop", "max_offset_speed", "tilt_fade_height",
        "max_tilt_speed", "soft_reach"});
  const float ankle =
      Number(grounding.value("max_ankle_angle", json(45.0)), "grounding max_ankle_angle");
  if (ankle < 0.0f || ankle > 90.0f)
    throw ReadError("grounding max_ankle_angle must be in [0, 90]");
  rig.info.max_ankle_cos = std::cos(ankle * kDegree);
  rig.info.max_ankle_sin = std::sin(ankle * kDegree);
  rig.info.max_step = Number(grounding.value("max_step", json(0.45)), "grounding max_step");
  rig.info.max_pelvis_drop =
      Number(grounding.value("max_pelvis_drop", json(0.4)), "grounding max_pelvis_drop");
  rig.info.max_offset_speed =
      Number(grounding.value("max_offset_speed", json(1.5)), "grounding max_offset_speed");
  rig.info.tilt_fade_height =
      Number(grounding.value("tilt_fade_height", json(0.15)), "grounding tilt_fade_height");
  rig.info.max_tilt_speed =
      Number(grounding.value("max_tilt_speed", json(6.0)), "grounding max_tilt_speed");
  rig.info.soft_reach = Number(grounding.value("soft_reach", json(0.97)), "grounding soft_reach");
}

}  // namespace

Error LoadRig(std::string_view text, Rig& rig) {
  rig = Rig{};
  Error error = ReadBoundary("rig", [&]() -> Error {
    const json doc = Parse(text, "rig");
    Keys(doc, "a rig", {"comment", "name", "sub_base", "grounding", "joints", "chains"});
    std::vector<glm::vec3> rest_ms;
    ParseJoints(doc, rig, rest_ms);
    const json& chains = Field(doc, "chains", "a rig");
    if (!chains.is_array() || chains.size() > CROWDIK_MAX_RIG_CHAINS)
      throw ReadError("chains must be an array of at most " +
                      std::to_string(CROWDIK_MAX_RIG_CHAINS) + " chains");
    for (const json& c : chains) ParseChain(c, rig);
    ParseRigInfo(rig, doc);
    if (Error invalid = ValidateRig(rig)) throw ReadError(std::move(invalid));
    return {};
  });
  if (error) rig = Rig{};
  return error;
}

const Rig& DefaultHumanoidRig() {
  static const Rig rig = [] {
    Rig r;
    if (Error error = LoadRig(kDefaultHumanoidRigJson, r))
      throw std::logic_error("the built-in humanoid rig is invalid: " + error.message);
    return r;
  }();
  return rig;
}

}  // namespace crowdik
