// The test characters "as they come": one trait each of the rigged humanoids found in the wild
// (Mixamo exports, glTF sample characters), written by the generator beside their T-pose,
// metre twin so that a failure names its cause. Each carries an in-place walk (feet planted
// for 60 % of the cycle, the planted foot sliding backward at the walk's speed since the root
// stays) and an in-place run, solved by the CPU reference on the T-pose twin's rig and
// written in the file's joint frames; each a binary glTF (.glb) with a skinned body:
//   tpose_metres.glb   the twin: 22 joints named as Mixamo's without its prefix (Hips,
//                      LeftUpLeg, ...), T-pose, metres, facing +z, each joint's +y along its
//                      bone.
//   mixamo.glb         Mixamo's names (mixamorig:Hips, ...) with 3 bones per finger, twist
//                      bones (mixamorig:LeftUpLegTwist, mixamorig:LeftForeArmTwist) and the
//                      head's end: 57 joints.
//   centimetres.glb    the twin's skeleton under an "Armature" node that turns z-up to y-up
//                      and scales by 0.01, its translations in centimetres: human-sized.
//   crouch_rest.glb    the twin whose nodes' rest pose (TRS) is a crouch while its inverse
//                      bind matrices (and its clips) are the T-pose's.
//   unnamed.glb        the twin with no node names and no animation names.
//   arm_loop.glb       the twin whose run's left upper arm ends 20 degrees from where it
//                      started; the feet and pelvis loop.
//   draco.glb          the twin whose mesh primitive declares KHR_draco_mesh_compression
//                      (extensionsUsed and extensionsRequired), its attributes' accessors
//                      without buffer views as a compressed file's are; the skeleton and clips
//                      are plain.
// Beside each, NAME.truth.json (what the generator knows of it: wild_traits.cpp) and
// NAME.roles.json (the role map its clips were solved with; unnamed.roles.json names the
// joints "node N", as crowdik calls a node without a name).
#include "wild.h"

#include <cstdio>
#include <fstream>
#include <functional>
#include <stdexcept>

namespace characters {

namespace {

using nlohmann::json;

// A person of 1.62 m from the toes' joints to the head's (1.73 m with Mixamo's head end),
// other than the committed characters.
constexpr Body kWildBody{0.10, 0.13, 0.20, 0.12, 0.10, 0.45, 0.43,
                         0.08, 0.15, 0.04, 0.14, 0.28, 0.26};

const std::vector<std::string> kPlainNames = {
    "Hips",         "Spine",     "Spine1",      "Spine2",      "Neck",          "Head",
    "LeftShoulder", "LeftArm",   "LeftForeArm", "LeftHand",    "RightShoulder", "RightArm",
    "RightForeArm", "RightHand", "LeftUpLeg",   "LeftLeg",     "LeftFoot",      "LeftToeBase",
    "RightUpLeg",   "RightLeg",  "RightFoot",   "RightToeBase"};
constexpr const char* kMixamo = "mixamorig:";

int IndexOf(const std::vector<Joint>& j, const std::string& name) {
  for (std::size_t k = 0; k < j.size(); ++k)
    if (j[k].name == name) return static_cast<int>(k);
  throw std::runtime_error("the skeleton has no joint '" + name + "'");
}

int AddJoint(std::vector<Joint>& j, const std::string& name, int parent, glm::dvec3 p) {
  j.push_back({name, parent, p});
  return static_cast<int>(j.size() - 1);
}

// Five fingers of three bones on the hand of `side` (+1 left), the middle finger first so
// that the hand's frame runs along it; and the forearm's twist bone, halfway along it.
void AddHand(std::vector<Joint>& j, const std::string& side_name, double side) {
  const int hand = IndexOf(j, std::string(kMixamo) + side_name + "Hand");
  const int forearm = IndexOf(j, std::string(kMixamo) + side_name + "ForeArm");
  const glm::dvec3 wrist = j[static_cast<std::size_t>(hand)].position;
  struct Finger {
    const char* name;
    double forward, base, bone;  // metres: toward the front, out from the wrist, first bone
  };
  const Finger fingers[] = {{"Middle", 0.005, 0.09, 0.045},
                            {"Thumb", 0.035, 0.03, 0.035},
                            {"Index", 0.025, 0.085, 0.04},
                            {"Ring", -0.015, 0.085, 0.04},
                            {"Pinky", -0.035, 0.075, 0.03}};
  for (const Finger& f : fingers) {
    const bool thumb = std::string(f.name) == "Thumb";
    const glm::dvec3 along =
        thumb ? glm::normalize(glm::dvec3(side, -0.3, 1.0)) : glm::dvec3(side, 0.0, 0.0);
    glm::dvec3 p = wrist + glm::dvec3(side * f.base, thumb ? -0.015 : 0.0, f.forward);
    int parent = hand;
    double bone = f.bone;
    for (int k = 1; k <= 3; ++k) {
      parent = AddJoint(j, std::string(kMixamo) + side_name + "Hand" + f.name + std::to_string(k),
                        parent, p);
      p += along * bone;
      bone *= 0.7;
    }
  }
  const glm::dvec3 elbow = j[static_cast<std::size_t>(forearm)].position;
  AddJoint(j, std::string(kMixamo) + side_name + "ForeArmTwist", forearm, 0.5 * (elbow + wrist));
}

// Mixamo's skeleton: the twin's 22 joints with the prefix, the head's end, the hands' fingers
// and twist bones in the forearms and thighs.
std::vector<Joint> MixamoSkeleton() {
  std::vector<std::string> names;
  for (const std::string& n : kPlainNames) names.push_back(kMixamo + n);
  std::vector<Joint> j = Skeleton(kWildBody, names, false);
  const int head = IndexOf(j, std::string(kMixamo) + "Head");
  AddJoint(j, std::string(kMixamo) + "HeadTop_End", head,
           j[static_cast<std::size_t>(head)].position + glm::dvec3(0.0, 0.11, 0.0));
  AddHand(j, "Left", 1.0);
  AddHand(j, "Right", -1.0);
  for (const char* side : {"Left", "Right"}) {
    const int thigh = IndexOf(j, std::string(kMixamo) + side + "UpLeg");
    const int knee = IndexOf(j, std::string(kMixamo) + side + "Leg");
    AddJoint(j, std::string(kMixamo) + side + "UpLegTwist", thigh,
             0.5 * (j[static_cast<std::size_t>(thigh)].position +
                    j[static_cast<std::size_t>(knee)].position));
  }
  return j;
}

// A leg chain of the role map; `n` puts the skeleton's prefix before a joint's name.
template <class Name>
json LegChain(const std::string& side, const Name& n) {
  const double ankle = kWildBody.ankle;
  return {{"name", side == "Left" ? "leg_l" : "leg_r"},
          {"role", "leg"},
          {"joints", {n(side + "UpLeg"), n(side + "Leg"), n(side + "Foot"), n(side + "ToeBase")}},
          {"effector", n(side + "Foot")},
          {"pole", {0, 0, 1}},
          {"pole_weight", 1},
          {"iterations", 32},
          {"tolerance", 0.0002},
          {"heel", {0.0, -ankle, -0.05}},
          {"toe", {0.0, -ankle, kWildBody.toe + 0.03}},
          {"limits",
           {{n(side + "UpLeg"),
             {{"cone", {{"axis", {0, -1, 0}}, {"angle", 100}}}, {"twist", {-30, 30}}}},
            {n(side + "Leg"),
             {{"hinge", {{"axis", {1, 0, 0}}, {"reference", {0, -1, 0}}, {"range", {3, 150}}}}}}}}};
}

template <class Name>
json ArmChain(const std::string& side, const Name& n) {
  const double x = side == "Left" ? 1.0 : -1.0;
  return {{"name", side == "Left" ? "arm_l" : "arm_r"},
          {"role", "arm"},
          {"joints", {n(side + "Arm"), n(side + "ForeArm"), n(side + "Hand")}},
          {"effector", n(side + "Hand")},
          {"pole", {0, 0, -1}},
          {"pole_weight", 1},
          {"weight", 0.5},
          {"iterations", 12},
          {"tolerance", 0.001},
          {"limits",
           {{n(side + "Arm"), {{"cone", {{"axis", {x, 0, 0}}, {"angle", 110}}}}},
            {n(side + "ForeArm"),
             {{"hinge", {{"axis", {0, -x, 0}}, {"reference", {x, 0, 0}}, {"range", {3, 145}}}}}}}}};
}

// The role map of the wild skeleton, in crowdik's frame (as the committed tall.roles.json,
// sized to this body); `n` names a joint in the file from its name without Mixamo's prefix.
json RoleMap(const std::string& name, const std::function<std::string(const std::string&)>& n) {
  json chains = {LegChain("Left", n), LegChain("Right", n)};
  chains.push_back({{"name", "spine"},
                    {"role", "spine"},
                    {"joints", {n("Spine"), n("Spine1"), n("Spine2"), n("Neck"), n("Head")}},
                    {"effector", n("Spine2")},
                    {"iterations", 8},
                    {"tolerance", 0.001},
                    {"limits",
                     {{n("Spine1"), {{"cone", {{"axis", {0, 1, 0}}, {"angle", 30}}}}},
                      {n("Spine2"), {{"cone", {{"axis", {0, 1, 0}}, {"angle", 30}}}}}}}});
  chains.push_back(ArmChain("Left", n));
  chains.push_back(ArmChain("Right", n));
  return {{"comment", "The role map crowdik_make_characters solved " + name +
                          "'s clips with (crowdik's frame: metres, y up, facing +z)."},
          {"name", name},
          {"forward", "+z"},
          {"root", n("Hips")},
          {"sub_base", n("Spine2")},
          {"grounding",
           {{"max_ankle_angle", 45},
            {"max_step", 0.5},
            {"max_pelvis_drop", 0.45},
            {"max_offset_speed", 1.5},
            {"tilt_fade_height", 0.15},
            {"max_tilt_speed", 6},
            {"soft_reach", 0.97}}},
          {"chains", chains}};
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out.flush()) throw std::runtime_error("cannot write " + path);
}

// The in-place walk and run of the file at `path`, read through its role map `roles`, added to
// its model; `drifting` makes the run's left arm miss its loop. Returns their speeds.
std::vector<float> AddInPlaceClips(File& file, const std::string& path, const std::string& roles,
                                   bool drifting) {
  crowdik::Character character;
  if (crowdik::Error e = crowdik::ReadGltfCharacter(path, roles, character))
    throw std::runtime_error(e.message);
  crowdik::Terrain along_z = crowdik::PlaneTerrain(4.0f, 40.0f, 0.05f);
  along_z.origin_ws.x = -2.0f;
  std::vector<float> speeds;
  for (const Gait gait : {Gait::kWalk, drifting ? Gait::kDriftingArmRun : Gait::kRun}) {
    float seconds = 0.0f;
    const MakeInput input = GaitInput(character.rig, gait, seconds);
    AddClip(file, character, gait == Gait::kWalk ? "walk" : "run", along_z, input, seconds,
            Travel::kInPlace);
    speeds.push_back(GaitSpeed(character.rig, gait));
  }
  return speeds;
}

}  // namespace

void WriteWildCharacters(const std::string& dir) {
  const Convention plain{glm::dquat(1.0, 0.0, 0.0, 0.0), 1, false};
  const Convention blender{glm::dquat(1.0, 0.0, 0.0, 0.0), 1, true};
  const std::vector<Joint> twin = Skeleton(kWildBody, kPlainNames, false);
  const std::vector<WildFile> files = {{"tpose_metres", twin, plain, Trait::kNone},
                                       {"mixamo", MixamoSkeleton(), plain, Trait::kNone},
                                       {"centimetres", twin, blender, Trait::kNone},
                                       {"crouch_rest", twin, plain, Trait::kCrouchRest},
                                       {"unnamed", twin, plain, Trait::kUnnamed},
                                       {"arm_loop", twin, plain, Trait::kArmLoop},
                                       {"draco", twin, plain, Trait::kDraco}};
  for (const WildFile& w : files) {
    const std::string base = dir + "/" + w.name;
    const std::string prefix = w.name == "mixamo" ? kMixamo : "";
    WriteText(base + ".roles.json",
              RoleMap(w.name, [&](const std::string& j) { return prefix + j; }).dump(1) + "\n");
    File file = Character(w.name, w.joints, w.convention);
    if (const crowdik::Error e = Write(file.model, base + ".glb"))
      throw std::runtime_error(e.message);
    std::vector<float> speeds;
    try {
      speeds =
          AddInPlaceClips(file, base + ".glb", base + ".roles.json", w.trait == Trait::kArmLoop);
    } catch (const std::exception& e) {
      std::remove((base + ".glb").c_str());  // no file without its clips
      throw std::runtime_error(w.name + ": " + e.what());
    }
    ApplyTrait(w, file);
    if (w.trait == Trait::kUnnamed) {  // its joints as crowdik names nodes without a name
      const auto node = [&](const std::string& j) {
        return "node " + std::to_string(IndexOf(w.joints, j));
      };
      WriteText(base + ".roles.json", RoleMap(w.name, node).dump(1) + "\n");
    }
    if (const crowdik::Error e = Write(file.model, base + ".glb"))
      throw std::runtime_error(e.message);
    WriteText(base + ".truth.json", Truth(w, file, speeds).dump(1) + "\n");
    std::printf("%s.glb\n", base.c_str());
  }
}

}  // namespace characters
