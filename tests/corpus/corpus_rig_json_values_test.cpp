// Corpus rows of rig files, the values: numbers out of range or of the wrong kind (iterations
// 4294967296, 1e19, 2.9, -1), joints and chains that do not make a rig (parents, paths,
// effectors, roles, the sub-base), limits and grounding settings out of range. Each row edits
// rigs/humanoid.json, or loads a file of tests/corpus/data/.
#include "corpus_rig_files.h"

namespace crowdik::corpus {

namespace {

using nlohmann::json;

// A row that edits the default rig's document.
RigFileRow EditRow(std::string name, JsonEdit edit, Expected expected,
                   const char* fixme = nullptr) {
  return LoadRow(
      std::move(name), [edit] { return EditedRig(edit); }, std::move(expected), fixme);
}

// A row that sets one value of chain `chain`'s object.
RigFileRow ChainValueRow(std::string name, const char* chain, const char* key, json value,
                         Expected expected) {
  return EditRow(
      std::move(name), [chain, key, value](json& doc) { ChainNamed(doc, chain)[key] = value; },
      std::move(expected));
}

// The table of this category's rows, one entry each: as long as the category has cases.
std::vector<RigFileRow> Rows() {
  const Expected iterations =
      Refused("chain 'leg_l' iterations must be a whole number from 0 to 1024");
  const Expected chest_position = Refused("joint 'chest' position must be an array of 3 numbers");
  const Expected grounding = Refused("grounding: max_step and max_pelvis_drop must be >= 0");
  std::vector<RigFileRow> rows = {
      LoadRow(
          "rig.json.iterations.1e19", [] { return DataFile("iterations_1e19.json"); },
          Refused("chain 'leg' iterations must be a whole number from 0 to 1024")),
      ChainValueRow("rig.json.iterations.4294967296", "leg_l", "iterations", json(4294967296ull),
                    iterations),
      ChainValueRow("rig.json.iterations.2.9", "leg_l", "iterations", json(2.9), iterations),
      ChainValueRow("rig.json.iterations.-1", "leg_l", "iterations", json(-1), iterations),
      ChainValueRow("rig.json.iterations.1025", "leg_l", "iterations", json(1025), iterations),
      ChainValueRow("rig.json.iterations.string", "leg_l", "iterations", json("8"), iterations),
      ChainValueRow("rig.json.iterations.null", "leg_l", "iterations", json(nullptr), iterations),
      ChainValueRow("rig.json.iterations.1024", "leg_l", "iterations", json(1024), Solved()),
      // A number beyond double's range is the parser's to refuse.
      LoadRow(
          "rig.json.iterations.1e400",
          [] {
            std::string text =
                EditedRig([](json& doc) { ChainNamed(doc, "leg_l")["iterations"] = 7; });
            return text.replace(text.find("\"iterations\":7"), 14, "\"iterations\":1e400");
          },
          Refused("number overflow parsing '1e400'")),
      EditRow(
          "rig.json.iterations.over_the_loop_budget",
          [](json& doc) {
            for (json& c : doc["chains"]) c["iterations"] = 1024;
          },
          Refused("the rig's chains iterate too long for one kernel dispatch")),
      ChainValueRow("rig.json.tolerance.1e300", "arm_l", "tolerance", json(1e300),
                    Refused("chain 'arm_l' tolerance must be finite, within float's range")),
      ChainValueRow("rig.json.tolerance.string", "arm_l", "tolerance", json("0.1"),
                    Refused("chain 'arm_l' tolerance must be a number")),
      ChainValueRow("rig.json.tolerance.negative", "arm_l", "tolerance", json(-0.1),
                    Refused("chain 'arm_l': tolerance and weight must be >= 0")),
      ChainValueRow("rig.json.pole_weight.1.5", "leg_l", "pole_weight", json(1.5),
                    Refused("chain 'leg_l': tolerance and weight")),
      ChainValueRow("rig.json.pole.zero", "leg_l", "pole", json::array({0, 0, 0}),
                    Refused("chain 'leg_l' pole must not be zero")),
      EditRow(
          "rig.json.position.string",
          [](json& doc) { JointNamed(doc, "chest")["position"] = "up"; }, chest_position),
      EditRow(
          "rig.json.position.two_numbers",
          [](json& doc) {
            JointNamed(doc, "chest")["position"] = {0, 1};
          },
          chest_position),
      EditRow(
          "rig.json.position.bool",
          [](json& doc) { JointNamed(doc, "chest")["position"][1] = true; },
          Refused("joint 'chest' position must be a number")),
      EditRow(
          "rig.json.position.1e4", [](json& doc) { JointNamed(doc, "chest")["position"][1] = 1e4; },
          Refused("joint 'chest' position must be within 1000 m")),
      EditRow(
          "rig.json.position.missing",
          [](json& doc) { JointNamed(doc, "chest").erase("position"); },
          Refused("joint 'chest' has no 'position'")),
      EditRow(
          "rig.json.name.number", [](json& doc) { JointNamed(doc, "chest")["name"] = 5; },
          Refused("a joint's name must be a string")),
      EditRow(
          "rig.json.parent.unknown",
          [](json& doc) { JointNamed(doc, "thigh_l")["parent"] = "hips"; },
          Refused("joint 'thigh_l' has parent 'hips', which is not a joint")),
      EditRow(
          "rig.json.parent.cycle",
          [](json& doc) { JointNamed(doc, "spine_01")["parent"] = "chest"; },
          Refused("joint 'spine_01' comes before its parent 'chest'")),
      EditRow(
          "rig.json.parent.second_root",
          [](json& doc) { JointNamed(doc, "neck")["parent"] = nullptr; },
          Refused("joint 'neck' has no parent; only the first joint may be the root")),
      EditRow(
          "rig.json.parent.number", [](json& doc) { JointNamed(doc, "neck")["parent"] = 3; },
          Refused("joint 'neck' parent must be a string")),
      ChainValueRow("rig.json.role.foot", "leg_l", "role", json("foot"),
                    Refused("chain 'leg_l' role must be leg, spine or arm, not 'foot'")),
      ChainValueRow("rig.json.role.number", "leg_l", "role", json(0),
                    Refused("chain 'leg_l' role must be a string")),
      ChainValueRow("rig.json.chain.joints.not_a_parent_path", "leg_r", "joints",
                    json::array({"thigh_r", "calf_r", "toe_r"}),
                    Refused("chain 'leg_r': joint 'toe_r' is not a child of 'calf_r'")),
      ChainValueRow("rig.json.chain.joints.one", "leg_l", "joints", json::array({"thigh_l"}),
                    Refused("chain 'leg_l' must list 2 to 16 joints")),
      ChainValueRow("rig.json.chain.joints.unknown", "leg_l", "joints",
                    json::array({"thigh_l", "knee_l", "foot_l"}),
                    Refused("chain 'leg_l' names joint 'knee_l', which is not a joint")),
      ChainValueRow("rig.json.chain.joints.with_the_root", "spine", "joints",
                    json::array({"pelvis", "spine_01", "spine_02", "chest"}),
                    Refused("chain 'spine' must not contain the root joint 'pelvis'")),
      EditRow(
          "rig.json.chain.joints.17",
          [](json& doc) {
            json names = json::array();
            for (int k = 0; k < 17; ++k) names.push_back("thigh_l");
            ChainNamed(doc, "leg_l")["joints"] = names;
          },
          Refused("chain 'leg_l' must list 2 to 16 joints")),
      EditRow(
          "rig.json.chain.bone.zero_length",
          [](json& doc) {
            JointNamed(doc, "lowerarm_l")["position"] = JointNamed(doc, "upperarm_l")["position"];
          },
          Refused("chain 'arm_l': the bone to joint 'lowerarm_l' has zero length")),
      ChainValueRow(
          "rig.json.chain.effector.other_chain", "arm_l", "effector", json("hand_r"),
          Refused("chain 'arm_l' effector 'hand_r' is not one of its joints after the first")),
      ChainValueRow(
          "rig.json.chain.effector.first_joint", "leg_l", "effector", json("thigh_l"),
          Refused("chain 'leg_l' effector 'thigh_l' is not one of its joints after the first")),
      EditRow(
          "rig.json.chain.joint_in_two_chains",
          [](json& doc) {
            doc["chains"].push_back({{"name", "extra"},
                                     {"role", "arm"},
                                     {"joints", {"lowerarm_l", "hand_l"}},
                                     {"effector", "hand_l"}});
          },
          Refused("chain 'extra': joint 'lowerarm_l' is already in chain 'arm_l'")),
      EditRow(
          "rig.json.chain.heel.missing", [](json& doc) { ChainNamed(doc, "leg_r").erase("heel"); },
          Refused("chain 'leg_r' has no 'heel'")),
      ChainValueRow("rig.json.chain.heel.nan_string", "leg_r", "heel", json::array({0, "NaN", 0}),
                    Refused("chain 'leg_r' heel must be a number")),
      ChainValueRow("rig.json.chain.heel.on_an_arm", "arm_l", "heel", json::array({0, -0.1, 0}),
                    Refused("chain 'arm_l' has a heel, which only a leg has: its role is 'arm'")),
      ChainValueRow("rig.json.chain.toe.on_the_spine", "spine", "toe", json::array({0, 0, 0.1}),
                    Refused("chain 'spine' has a toe, which only a leg has: its role is 'spine'")),
      EditRow(
          "rig.json.spine.effector_not_sub_base",
          [](json& doc) { ChainNamed(doc, "spine")["effector"] = "neck"; },
          Refused("spine chain 'spine' must have the sub_base joint as its effector")),
      EditRow(
          "rig.json.arm.not_below_sub_base",
          [](json& doc) { JointNamed(doc, "clavicle_r")["parent"] = "pelvis"; },
          Refused("arm chain 'arm_r' does not hang below the sub_base joint")),
      EditRow(
          "rig.json.sub_base.unknown", [](json& doc) { doc["sub_base"] = "torso"; },
          Refused("sub_base 'torso' is not a joint")),
      EditRow(
          "rig.json.sub_base.number", [](json& doc) { doc["sub_base"] = 3; },
          Refused("sub_base must be a string")),
      EditRow(
          "rig.json.limits.array",
          [](json& doc) { ChainNamed(doc, "leg_l")["limits"] = json::array(); },
          Refused("chain 'leg_l' limits must be an object of joint names")),
      EditRow(
          "rig.json.limits.joint_not_in_chain",
          [](json& doc) {
            ChainNamed(doc, "leg_l")["limits"]["hand_l"] = {
                {"cone", {{"axis", {0, 1, 0}}, {"angle", 30}}}};
          },
          Refused("chain 'leg_l' limits joint 'hand_l', which is not in the chain")),
      EditRow(
          "rig.json.limit.number",
          [](json& doc) { ChainNamed(doc, "leg_l")["limits"]["calf_l"] = 90; },
          Refused("chain 'leg_l' joint 'calf_l' limit must be an object")),
      EditRow(
          "rig.json.limit.empty",
          [](json& doc) { ChainNamed(doc, "leg_l")["limits"]["calf_l"] = json::object(); },
          Refused("chain 'leg_l' joint 'calf_l' limit must have a hinge, cone or twist")),
      EditRow(
          "rig.json.limit.hinge_and_cone",
          [](json& doc) {
            ChainNamed(doc, "leg_l")["limits"]["calf_l"]["cone"] = {{"axis", {0, 1, 0}},
                                                                    {"angle", 30}};
          },
          Refused("chain 'leg_l' joint 'calf_l' cannot have both a hinge and a cone")),
      EditRow(
          "rig.json.hinge.reference_not_perpendicular",
          [](json& doc) {
            ChainNamed(doc, "leg_l")["limits"]["calf_l"]["hinge"]["reference"] = {1, 0.2, 0};
          },
          Refused(
              "chain 'leg_l' joint 'calf_l' hinge reference must be perpendicular to its axis")),
      EditRow(
          "rig.json.hinge.axis.zero",
          [](json& doc) {
            ChainNamed(doc, "leg_l")["limits"]["calf_l"]["hinge"]["axis"] = {0, 0, 0};
          },
          Refused("chain 'leg_l' joint 'calf_l' hinge axis must not be zero")),
      EditRow(
          "rig.json.hinge.range.reversed",
          [](json& doc) {
            ChainNamed(doc, "leg_l")["limits"]["calf_l"]["hinge"]["range"] = {150, 3};
          },
          Refused("chain 'leg_l' joint 'calf_l' hinge range must have min <= max")),
      EditRow(
          "rig.json.hinge.range.one_number",
          [](json& doc) { ChainNamed(doc, "leg_l")["limits"]["calf_l"]["hinge"]["range"] = {3}; },
          Refused("chain 'leg_l' joint 'calf_l' hinge range must be [min, max]")),
      EditRow(
          "rig.json.cone.angle.181",
          [](json& doc) {
            ChainNamed(doc, "arm_l")["limits"]["upperarm_l"]["cone"]["angle"] = 181;
          },
          Refused("chain 'arm_l' joint 'upperarm_l' cone angle must be in [0, 180]")),
      EditRow(
          "rig.json.cone.angle.-1",
          [](json& doc) { ChainNamed(doc, "arm_l")["limits"]["upperarm_l"]["cone"]["angle"] = -1; },
          Refused("chain 'arm_l' joint 'upperarm_l' cone angle must be in [0, 180]")),
      EditRow(
          "rig.json.twist.min_positive",
          [](json& doc) {
            ChainNamed(doc, "leg_l")["limits"]["thigh_l"]["twist"] = {10, 30};
          },
          Refused("chain 'leg_l' joint 'thigh_l' twist must have -180 <= min <= 0 <= max <= 180")),
      EditRow(
          "rig.json.twist.number",
          [](json& doc) { ChainNamed(doc, "leg_l")["limits"]["thigh_l"]["twist"] = 30; },
          Refused("chain 'leg_l' joint 'thigh_l' twist must be [min, max]")),
      EditRow(
          "rig.json.limits.after_effector",
          [](json& doc) {
            ChainNamed(doc, "leg_l")["limits"]["toe_l"] = {{"twist", {-10, 10}}};
          },
          Refused("chain 'leg_l': the limit of joint 'toe_l' could never act: it comes after the "
                  "effector, which carries it rigidly")),
      EditRow(
          "rig.json.limits.last_joint_effector",
          [](json& doc) {
            ChainNamed(doc, "arm_l")["limits"]["hand_l"] = {
                {"cone", {{"axis", {1, 0, 0}}, {"angle", 40}}}};
          },
          Refused("chain 'arm_l': the limit of joint 'hand_l' could never act: it is the effector "
                  "and the chain's last joint")),
      EditRow(
          "rig.json.grounding.max_ankle_angle.91",
          [](json& doc) { doc["grounding"]["max_ankle_angle"] = 91; },
          Refused("grounding max_ankle_angle must be in [0, 90]")),
      EditRow(
          "rig.json.grounding.max_step.string",
          [](json& doc) { doc["grounding"]["max_step"] = "0.3"; },
          Refused("grounding max_step must be a number")),
      EditRow(
          "rig.json.grounding.soft_reach.zero",
          [](json& doc) { doc["grounding"]["soft_reach"] = 0; }, grounding),
      EditRow(
          "rig.json.grounding.tilt_fade_height.zero",
          [](json& doc) { doc["grounding"]["tilt_fade_height"] = 0; }, grounding),
      EditRow(
          "rig.json.grounding.max_offset_speed.-1",
          [](json& doc) { doc["grounding"]["max_offset_speed"] = -1; }, grounding),
      EditRow(
          "rig.json.grounding.max_tilt_speed.1e39",
          [](json& doc) { doc["grounding"]["max_tilt_speed"] = 1e39; },
          Refused("grounding max_tilt_speed must be finite, within float's range")),
  };
  return rows;
}

[[maybe_unused]] const bool kRegistered = AddRigFileRows(Rows());

}  // namespace

}  // namespace crowdik::corpus
