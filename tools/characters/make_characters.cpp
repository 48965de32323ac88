// crowdik_make_characters: writes the two test characters of scenes/characters/, glTF 2.0 files
// made by crowdik itself (nothing downloaded), of different proportions and conventions:
//   tall.gltf    1.85 m, long legs, Blender's conventions: the skeleton under an "Armature"
//                node that turns Blender's z-up into glTF's y-up and scales centimetres to
//                metres; each joint's +y along its bone; facing +z in the file's world.
//   stocky.gltf  1.35 m, short legs, wide hips, a "root" joint on the floor above the pelvis,
//                each joint's +x along its bone (Maya's habit); facing +x.
// Each has a skinned body (a box per bone) and two looping clips with root motion, "walk" and
// "run": crowdik's own motion solved by its CPU reference on flat ground (the built-in walk at
// the character's size; a run made here, with a flight phase), turned into the file's joint
// frames. Usage: crowdik_make_characters output-dir (the role maps are read from the source
// tree's scenes/characters). The files are committed; ctest's characters_up_to_date checks that
// this program writes them unchanged.
#include <crowdik/character.h>
#include <crowdik/crowd.h>
#include <crowdik/humanoid_solver.h>
#include <crowdik/write_file.h>

#include <tiny_gltf.h>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

namespace {

using crowdik::Humanoid;
using crowdik::HumanoidTarget;

constexpr double kPi = 3.14159265358979323846;

// One joint of the skeleton in crowdik's frame (metres, y up, facing +z, x the left), at rest.
struct Joint {
  std::string name;
  int parent;  // index in the list, -1 for the first
  glm::dvec3 position;
};

// The proportions of a character, metres: the pelvis stands 3 cm above the hips, on the legs.
struct Body {
  double spine, chest, neck, head;      // segment lengths above the pelvis
  double hip, thigh, calf, ankle, toe;  // half the hip width, leg bones, ankle height, toe
  double shoulder, clavicle, upper_arm, forearm;
};

// The humanoid's joints from its proportions, with names of the character's own.
std::vector<Joint> Skeleton(const Body& b, const std::vector<std::string>& names, bool floor_root) {
  std::vector<Joint> j;
  const auto add = [&](int parent, glm::dvec3 p) {
    j.push_back({names[j.size()], parent, p});
    return static_cast<int>(j.size() - 1);
  };
  const double calf_y = b.ankle + b.calf, thigh_y = calf_y + b.thigh, pelvis_y = thigh_y + 0.03;
  const int base = floor_root ? add(-1, {0.0, 0.0, 0.0}) : -1;
  const int pelvis = add(base, {0.0, pelvis_y, 0.0});
  const int spine1 = add(pelvis, {0.0, pelvis_y + b.spine, 0.0});
  const int spine2 = add(spine1, {0.0, pelvis_y + 2 * b.spine, 0.0});
  const double chest_y = pelvis_y + 2 * b.spine + b.chest;
  const int chest = add(spine2, {0.0, chest_y, 0.0});
  const int neck = add(chest, {0.0, chest_y + b.neck, 0.0});
  add(neck, {0.0, chest_y + b.neck + b.head, 0.02});
  const double arm_y = chest_y + 0.75 * b.neck;
  for (const double side : {1.0, -1.0}) {
    const int clav = add(chest, {side * b.shoulder, arm_y, 0.0});
    const int upper = add(clav, {side * (b.shoulder + b.clavicle), arm_y, 0.0});
    const int lower = add(upper, {side * (b.shoulder + b.clavicle + b.upper_arm), arm_y, 0.0});
    add(lower, {side * (b.shoulder + b.clavicle + b.upper_arm + b.forearm), arm_y, 0.0});
  }
  for (const double side : {1.0, -1.0}) {
    const int thigh = add(pelvis, {side * b.hip, thigh_y, 0.0});
    const int calf = add(thigh, {side * b.hip, calf_y, 0.0});
    const int foot = add(calf, {side * b.hip, b.ankle, 0.0});
    add(foot, {side * b.hip, 0.25 * b.ankle, b.toe});
  }
  return j;
}

// How a file lays the character out: its frame (from crowdik's), the axis of each joint's own
// frame that runs along its bone, and an optional parent node above the skeleton.
struct Convention {
  glm::dquat file_from_crowdik;  // the character's facing in the file
  int bone_axis;                 // 0: +x along the bone, 1: +y
  bool armature;                 // Blender's "Armature": z-up to y-up, centimetres
};

// A joint's own frame at rest, in the file's world: bone_axis along its bone (to its first
// child; a leaf along its parent's bone), another axis toward the character's front (or up,
// for a bone that runs forward).
glm::dquat JointFrame(const std::vector<Joint>& j, std::size_t k, const Convention& c) {
  glm::dvec3 along(0.0);
  for (std::size_t child = k + 1; child < j.size(); ++child)
    if (j[child].parent == static_cast<int>(k)) {
      along = j[child].position - j[k].position;
      break;
    }
  if (glm::length(along) < 1e-9 && j[k].parent >= 0)
    along = j[k].position - j[static_cast<std::size_t>(j[k].parent)].position;
  if (glm::length(along) < 1e-9) along = glm::dvec3(0.0, 1.0, 0.0);
  const glm::dvec3 a = glm::normalize(along);
  glm::dvec3 ref = std::abs(a.z) < 0.9 ? glm::dvec3(0.0, 0.0, 1.0) : glm::dvec3(0.0, 1.0, 0.0);
  ref = glm::normalize(ref - glm::dot(ref, a) * a);
  glm::dmat3 m;
  if (c.bone_axis == 1) {  // y along the bone, z to the front, x = y cross z
    m[1] = a, m[2] = ref, m[0] = glm::cross(a, ref);
  } else {  // x along the bone, y to the front, z = x cross y
    m[0] = a, m[1] = ref, m[2] = glm::cross(a, ref);
  }
  return c.file_from_crowdik * glm::quat_cast(m);
}

struct Writer {
  tinygltf::Model model;
  std::vector<unsigned char>& data() { return model.buffers[0].data; }

  int View(const void* bytes, std::size_t size, int target) {
    while (data().size() % 4) data().push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = data().size();
    v.byteLength = size;
    v.target = target;
    const auto* p = static_cast<const unsigned char*>(bytes);
    data().insert(data().end(), p, p + size);
    model.bufferViews.push_back(v);
    return static_cast<int>(model.bufferViews.size() - 1);
  }
  int Accessor(int view, int component, std::size_t count, int type) {
    tinygltf::Accessor a;
    a.bufferView = view;
    a.componentType = component;
    a.count = count;
    a.type = type;
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size() - 1);
  }
};

std::vector<double> Doubles(glm::dvec3 v) { return {v.x, v.y, v.z}; }
std::vector<double> Doubles(glm::dquat q) { return {q.x, q.y, q.z, q.w}; }

// A character's file: its model, and each node's world matrix at rest and parent (-1: none).
struct File {
  tinygltf::Model model;
  std::vector<glm::dmat4> world;
  std::vector<int> parent;
};

// The character as a glTF model: the skeleton's nodes with their local transforms, the skin,
// and a body of a box per bone bound to the bone's parent joint.
File Character(const std::string& name, const std::vector<Joint>& j, const Convention& c) {
  File file;
  Writer w;
  w.model.asset.version = "2.0";
  w.model.asset.generator = "crowdik_make_characters";
  w.model.buffers.resize(1);
  tinygltf::Scene scene;
  scene.name = name;
  // The armature's transform: glTF y-up from Blender z-up (a turn of -90 degrees about x) and
  // centimetres to metres.
  const glm::dquat armature_rotation = glm::angleAxis(-kPi / 2.0, glm::dvec3(1.0, 0.0, 0.0));
  const double armature_scale = 0.01;
  int first = 0;
  if (c.armature) {
    tinygltf::Node armature;
    armature.name = "Armature";
    armature.rotation = Doubles(armature_rotation);
    armature.scale = {armature_scale, armature_scale, armature_scale};
    w.model.nodes.push_back(armature);
    file.world.push_back(glm::mat4_cast(armature_rotation) *
                         glm::scale(glm::dmat4(1.0), glm::dvec3(armature_scale)));
    file.parent.push_back(-1);
    scene.nodes.push_back(0);
    first = 1;
  }
  std::vector<glm::dquat> frame(j.size());
  std::vector<glm::dvec3> position(j.size());
  for (std::size_t k = 0; k < j.size(); ++k) {
    frame[k] = JointFrame(j, k, c);
    position[k] = c.file_from_crowdik * j[k].position;
  }
  tinygltf::Skin skin;
  skin.name = name;
  std::vector<float> inverse_bind;
  for (std::size_t k = 0; k < j.size(); ++k) {
    tinygltf::Node node;
    node.name = j[k].name;
    // The parent's world frame and scale: a joint's, or the armature's for the top joint.
    glm::dquat parent_frame(1.0, 0.0, 0.0, 0.0);
    glm::dvec3 parent_position(0.0);
    double parent_scale = 1.0;
    if (j[k].parent >= 0) {
      parent_frame = frame[static_cast<std::size_t>(j[k].parent)];
      parent_position = position[static_cast<std::size_t>(j[k].parent)];
      parent_scale = c.armature ? armature_scale : 1.0;
    } else if (c.armature) {
      parent_frame = armature_rotation;
      parent_scale = armature_scale;
    }
    const glm::dquat to_parent = glm::conjugate(parent_frame);
    node.rotation = Doubles(glm::normalize(to_parent * frame[k]));
    node.translation = Doubles(to_parent * (position[k] - parent_position) / parent_scale);
    w.model.nodes.push_back(node);
    file.parent.push_back(j[k].parent >= 0 ? first + j[k].parent : (c.armature ? 0 : -1));
    const int self = first + static_cast<int>(k);
    if (j[k].parent >= 0)
      w.model.nodes[static_cast<std::size_t>(first + j[k].parent)].children.push_back(self);
    else if (c.armature)
      w.model.nodes[0].children.push_back(self);
    else
      scene.nodes.push_back(self);
    skin.joints.push_back(self);
    // The inverse of the joint's world matrix at rest (its scale included), column-major.
    const double s = c.armature ? armature_scale : 1.0;
    const glm::dmat4 world = glm::translate(glm::dmat4(1.0), position[k]) *
                             glm::mat4_cast(frame[k]) * glm::scale(glm::dmat4(1.0), glm::dvec3(s));
    file.world.push_back(world);
    const glm::dmat4 inverse = glm::inverse(world);
    for (int col = 0; col < 4; ++col)
      for (int row = 0; row < 4; ++row)
        inverse_bind.push_back(static_cast<float>(inverse[col][row]));
  }
  skin.skeleton = c.armature ? 0 : first;
  skin.inverseBindMatrices =
      w.Accessor(w.View(inverse_bind.data(), inverse_bind.size() * sizeof(float), 0),
                 TINYGLTF_COMPONENT_TYPE_FLOAT, j.size(), TINYGLTF_TYPE_MAT4);
  w.model.skins.push_back(skin);

  // The body: a box along each bone, in the file's world at rest, bound to the bone's parent.
  std::vector<glm::vec3> positions;
  std::vector<std::uint16_t> joints;
  std::vector<glm::vec4> weights;
  std::vector<std::uint16_t> indices;
  for (std::size_t k = 0; k < j.size(); ++k) {
    if (j[k].parent < 0) continue;
    const auto p = static_cast<std::size_t>(j[k].parent);
    const glm::dvec3 a = position[p], bone = position[k] - a;
    const double length = glm::length(bone);
    if (length < 1e-6) continue;
    const glm::dvec3 d = bone / length;
    const glm::dvec3 side = std::abs(d.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
    const double half = 0.5 * glm::clamp(0.25 * length, 0.02, 0.06);
    const glm::dvec3 u = glm::normalize(glm::cross(d, side)) * half;
    const glm::dvec3 v = glm::normalize(glm::cross(d, u)) * half;
    const auto first_vertex = static_cast<std::uint16_t>(positions.size());
    for (const glm::dvec3 end : {a, a + bone})
      for (const glm::dvec3 corner : {-u - v, u - v, u + v, -u + v}) {
        positions.push_back(glm::vec3(end + corner));
        joints.insert(joints.end(), {static_cast<std::uint16_t>(p), 0, 0, 0});
        weights.push_back(glm::vec4(1.0f, 0.0f, 0.0f, 0.0f));
      }
    const std::uint16_t faces[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                     1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
    for (const std::uint16_t f : faces)
      indices.push_back(static_cast<std::uint16_t>(first_vertex + f));
  }
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  const int position_accessor = w.Accessor(
      w.View(positions.data(), positions.size() * sizeof(glm::vec3), TINYGLTF_TARGET_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_FLOAT, positions.size(), TINYGLTF_TYPE_VEC3);
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3 p : positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  w.model.accessors[static_cast<std::size_t>(position_accessor)].minValues = {lo.x, lo.y, lo.z};
  w.model.accessors[static_cast<std::size_t>(position_accessor)].maxValues = {hi.x, hi.y, hi.z};
  primitive.attributes["POSITION"] = position_accessor;
  primitive.attributes["JOINTS_0"] = w.Accessor(
      w.View(joints.data(), joints.size() * sizeof(std::uint16_t), TINYGLTF_TARGET_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, positions.size(), TINYGLTF_TYPE_VEC4);
  primitive.attributes["WEIGHTS_0"] = w.Accessor(
      w.View(weights.data(), weights.size() * sizeof(glm::vec4), TINYGLTF_TARGET_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_FLOAT, positions.size(), TINYGLTF_TYPE_VEC4);
  primitive.indices =
      w.Accessor(w.View(indices.data(), indices.size() * sizeof(std::uint16_t),
                        TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                 TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, indices.size(), TINYGLTF_TYPE_SCALAR);
  tinygltf::Mesh mesh;
  mesh.name = name + "_body";
  mesh.primitives.push_back(primitive);
  w.model.meshes.push_back(mesh);
  tinygltf::Node body;
  body.name = name + "_body";
  body.mesh = 0;
  body.skin = 0;
  w.model.nodes.push_back(body);
  scene.nodes.push_back(static_cast<int>(w.model.nodes.size() - 1));
  w.model.scenes.push_back(scene);
  w.model.defaultScene = 0;
  file.model = std::move(w.model);
  return file;
}

// ---- Clips ----

constexpr float kFps = 60.0f;

// One frame of a clip's input: what the solver takes for the one humanoid.
struct ClipInput {
  Humanoid humanoid{};
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
};
using MakeInput = std::function<void(float time, float dt, ClipInput& in)>;

// The leg chains' hip-to-ankle length, metres.
float LegLength(const crowdik::Rig& rig) {
  const crowdik::RigChain& leg = rig.chains[0];
  float length = 0.0f;
  for (std::uint32_t k = 1; k <= leg.effector; ++k)
    length += glm::length(rig.joints[leg.joint[k]].offset_ls);
  return length;
}

std::vector<glm::vec3> RestPositions(const crowdik::Rig& rig) {
  std::vector<glm::vec3> rest(rig.joints.size(), glm::vec3(0.0f));
  for (std::size_t j = 1; j < rig.joints.size(); ++j)
    rest[j] = rest[rig.joints[j].parent] + rig.joints[j].offset_ls;
  return rest;
}

// The built-in walk of one walker on flat ground, along +x from (2, 0), sized to the legs.
MakeInput Walk(const crowdik::Rig& rig, const crowdik::Terrain& plane, float& seconds) {
  const float k = LegLength(rig) / 0.9f;
  crowdik::Walker w;
  w.start_xz = glm::vec2(2.0f, 0.0f);
  w.speed = 1.1f * k;
  w.stride = w.speed * 1.25f;
  w.step_height = 0.12f * k;
  seconds = w.stride / w.speed;
  return [&rig, &plane, w](float time, float dt, ClipInput& in) {
    std::vector<Humanoid> h;
    crowdik::AnimateCrowd(rig, plane, {w}, time, dt, h, in.locals, in.targets);
    in.humanoid = h[0];
  };
}

// A run: a cycle of kRunCycle seconds in which each foot is planted for kRunStance of it and
// swings for the rest, both feet off the ground between (flight); the pelvis lowest at
// mid-stance, leaning forward; arms bent and swinging against the legs. Along +z from the
// origin, the root facing +z. The legs' targets are solved by the CPU reference.
MakeInput Run(const crowdik::Rig& rig, float& seconds) {
  constexpr float kRunCycle = 0.65f, kRunStance = 0.3f;
  constexpr float kDegree = static_cast<float>(kPi / 180.0);
  const float leg = LegLength(rig), k = leg / 0.9f;
  const float speed = 3.0f * k, stride = speed * kRunCycle;
  const std::vector<glm::vec3> rest = RestPositions(rig);
  const float ankle_height = -rig.chains[0].heel_ls.y;
  const float root_above_hip = -rest[rig.chains[0].joint[0]].y;
  // At touch-down the foot is half a contact ahead of the hip, within 96.5 % of the leg.
  const float ahead = 0.5f * speed * kRunCycle * kRunStance;
  const float reach = 0.965f * leg, bob = 0.02f * k;
  const float hip_touch = 0.985f * std::sqrt(reach * reach - ahead * ahead);
  const float hip_mean = hip_touch + bob * std::cos(2.0f * static_cast<float>(kPi) * kRunStance);
  seconds = kRunCycle;
  return [&rig, rest, speed, stride, ankle_height, root_above_hip, hip_mean, bob, k](
             float time, float dt, ClipInput& in) {
    const float two_pi = 2.0f * static_cast<float>(kPi);
    const float u = time / kRunCycle;
    in.locals.assign(rig.joints.size(), glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
    in.targets.assign(rig.chains.size(), {});
    const float hip = hip_mean - bob * std::cos(2.0f * two_pi * (u - 0.5f * kRunStance));
    Humanoid& h = in.humanoid;
    h = Humanoid{};
    h.root_position_ws = glm::vec3(0.0f, ankle_height + hip + root_above_hip, speed * time);
    h.scale = 1.0f;
    h.root_rotation_ws = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
    h.ground_weight = 1.0f;
    h.dt = dt;
    const float sway = std::cos(two_pi * u);
    const glm::quat pelvis = glm::angleAxis(7.0f * kDegree, glm::vec3(1, 0, 0)) *
                             glm::angleAxis(-6.0f * kDegree * sway, glm::vec3(0, 1, 0));
    in.locals[0] = pelvis;
    for (std::uint32_t c = 0; c < rig.chains.size(); ++c) {
      const crowdik::RigChain& chain = rig.chains[c];
      if (chain.role == CROWDIK_ROLE_LEG) {
        const float side = rest[chain.joint[0]].x >= 0.0f ? 1.0f : -1.0f;  // left first
        const float offset = side > 0.0f ? 0.0f : 0.5f;
        const float phase = u + offset, cycle = std::floor(phase), f = phase - cycle;
        // Planted where the root is at mid-stance; the swing to the next plant, a stride on.
        const float plant = stride * (cycle - offset + 0.5f * kRunStance);
        float z = plant, lift = 0.0f, knee = 35.0f * kDegree;
        if (f >= kRunStance) {
          const float w = (f - kRunStance) / (1.0f - kRunStance);
          z = plant + stride * w * w * (3.0f - 2.0f * w);
          lift = 0.22f * k * std::sin(static_cast<float>(kPi) * w);
          knee = (35.0f + 75.0f * std::sin(static_cast<float>(kPi) * w)) * kDegree;
        }
        in.targets[c] = {glm::vec3(0.8f * rest[chain.joint[0]].x, ankle_height + lift, z), 1.0f,
                         glm::quat(1.0f, 0.0f, 0.0f, 0.0f), 0.0f};
        const float pitch = std::atan2(z - h.root_position_ws.z, hip - lift);
        const glm::quat thigh = glm::angleAxis(-(pitch + 0.5f * knee), glm::vec3(1, 0, 0));
        const glm::quat shin = glm::angleAxis(knee, glm::vec3(1, 0, 0));
        in.locals[chain.joint[0]] = thigh;
        in.locals[chain.joint[1]] = shin;
        in.locals[chain.joint[chain.effector]] = glm::conjugate(pelvis * thigh * shin);
      } else if (chain.role == CROWDIK_ROLE_ARM) {
        const float side = rest[chain.joint[0]].x >= 0.0f ? 1.0f : -1.0f;
        const float forward = -side * 30.0f * kDegree * sway;
        in.locals[chain.joint[0]] = glm::angleAxis(-forward, glm::vec3(1, 0, 0)) *
                                    glm::angleAxis(-side * 70.0f * kDegree, glm::vec3(0, 0, 1));
        in.locals[chain.joint[1]] = glm::angleAxis(
            -side * (80.0f + 15.0f * forward / (30.0f * kDegree)) * kDegree, glm::vec3(0, 1, 0));
      }
    }
    // Arms and the spine stand as animated: their targets where the pose puts them, weight 0.
    std::vector<crowdik::JointPose> pose(rig.joints.size());
    crowdik::ForwardKinematics(rig, h, in.locals, pose);
    for (std::uint32_t c = 0; c < rig.chains.size(); ++c) {
      const crowdik::RigChain& chain = rig.chains[c];
      if (chain.role != CROWDIK_ROLE_LEG)
        in.targets[c] = {pose[chain.joint[chain.effector]].position_ws, 0.0f,
                         glm::quat(1.0f, 0.0f, 0.0f, 0.0f), 0.0f};
    }
  };
}

// One loop of `input` (seconds long, a whole number of frames at kFps) solved by the CPU
// reference, as the file's animation `name`: a rotation channel per joint and the root's
// translation, in the file's joint frames. The poses are brought back to the clip's own frame
// (the first frame's root at the origin in x and z, facing +z) and then to the file's.
void AddClip(tinygltf::Model& model, const crowdik::Character& character,
             const std::vector<glm::dmat4>& rest_world, const std::vector<int>& parent_node,
             const std::string& name, const crowdik::Terrain& plane, const MakeInput& input,
             float seconds) {
  const crowdik::Rig& rig = character.rig;
  const std::size_t joints = rig.joints.size();
  const auto frames = static_cast<std::uint32_t>(std::lround(seconds * kFps)) + 1;
  crowdik::HumanoidSession session(rig, plane, 1);
  std::vector<float> times(frames);
  std::vector<std::vector<float>> rotations(joints);
  std::vector<float> translations;
  glm::vec3 origin(0.0f);
  glm::quat heading(1.0f, 0.0f, 0.0f, 0.0f);
  const glm::quat to_file = glm::conjugate(character.to_crowdik);
  // The root's node's parent, at rest: the root's translation and rotation are local to it.
  const int root_parent = parent_node[static_cast<std::size_t>(character.nodes[0])];
  const glm::dmat4 parent_world =
      root_parent < 0 ? glm::dmat4(1.0) : rest_world[static_cast<std::size_t>(root_parent)];
  const glm::dmat4 to_parent = glm::inverse(parent_world);
  const glm::dmat3 parent_turn(parent_world);  // its rotation times its even scale
  const glm::dquat parent_rotation =
      glm::normalize(glm::quat_cast(parent_turn / glm::length(parent_turn[0])));
  for (std::uint32_t f = 0; f < frames; ++f) {
    const float time = static_cast<float>(f) / kFps;
    ClipInput in;
    input(time, f == 0 ? 0.0f : 1.0f / kFps, in);
    std::vector<crowdik::JointPose> poses(joints);
    std::vector<crowdik::ChainStatus> chains(rig.chains.size());
    std::vector<crowdik::HumanoidStatus> status(1);
    const crowdik::HumanoidFrame frame{{&in.humanoid, 1}, in.locals, in.targets};
    if (crowdik::Error e = crowdik::cpu::SolveHumanoids(session, frame, {poses, chains, status}))
      throw std::runtime_error(e.message);
    if (status[0].flags != 0)
      throw std::runtime_error(name + " frame " + std::to_string(f) + " flagged " +
                               std::to_string(status[0].flags));
    if (f == 0) {
      origin = glm::vec3(in.humanoid.root_position_ws.x, 0.0f, in.humanoid.root_position_ws.z);
      heading = glm::conjugate(in.humanoid.root_rotation_ws);
    }
    for (crowdik::JointPose& p : poses) {
      p.position_ws = heading * (p.position_ws - origin);
      p.rotation_ws = heading * p.rotation_ws;
    }
    std::vector<glm::quat> local(joints);
    std::vector<glm::vec3> translation(joints);
    crowdik::WorldToLocal(rig, poses, local, translation);
    times[f] = time;
    // The root: its frame and place in the file's world, relative to its node's parent.
    const glm::dquat root_frame = glm::dquat(to_file * local[0]);
    local[0] = glm::quat(glm::normalize(glm::conjugate(parent_rotation) * root_frame));
    const glm::dvec3 root =
        glm::dvec3(to_parent * glm::dvec4(glm::dvec3(to_file * translation[0]), 1.0));
    for (int a = 0; a < 3; ++a) translations.push_back(static_cast<float>(root[a]));
    for (std::size_t j = 0; j < joints; ++j)
      for (const float v : {local[j].x, local[j].y, local[j].z, local[j].w})
        rotations[j].push_back(v);
  }

  Writer w{std::move(model)};
  tinygltf::Animation animation;
  animation.name = name;
  const int time_accessor =
      w.Accessor(w.View(times.data(), times.size() * sizeof(float), 0),
                 TINYGLTF_COMPONENT_TYPE_FLOAT, times.size(), TINYGLTF_TYPE_SCALAR);
  w.model.accessors[static_cast<std::size_t>(time_accessor)].minValues = {times.front()};
  w.model.accessors[static_cast<std::size_t>(time_accessor)].maxValues = {times.back()};
  const auto channel = [&](int node, const char* path, const std::vector<float>& values, int type) {
    tinygltf::AnimationSampler sampler;
    sampler.input = time_accessor;
    sampler.interpolation = "LINEAR";
    sampler.output = w.Accessor(w.View(values.data(), values.size() * sizeof(float), 0),
                                TINYGLTF_COMPONENT_TYPE_FLOAT, frames, type);
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel ch;
    ch.sampler = static_cast<int>(animation.samplers.size() - 1);
    ch.target_node = node;
    ch.target_path = path;
    animation.channels.push_back(ch);
  };
  channel(character.nodes[0], "translation", translations, TINYGLTF_TYPE_VEC3);
  for (std::size_t j = 0; j < joints; ++j)
    channel(character.nodes[j], "rotation", rotations[j], TINYGLTF_TYPE_VEC4);
  w.model.animations.push_back(animation);
  model = std::move(w.model);
}

// The character's two clips, added to its model (written to `path`, read back through its
// role map for the rig).
void AddClips(File& file, const std::string& path, const std::string& roles) {
  crowdik::Character character;
  if (crowdik::Error e = crowdik::ReadGltfCharacter(path, roles, character))
    throw std::runtime_error(e.message);
  // Flat ground along +x for the walk, along +z (x from -2 m) for the run.
  const crowdik::Terrain along_x = crowdik::PlaneTerrain(40.0f, 4.0f, 0.05f);
  crowdik::Terrain along_z = crowdik::PlaneTerrain(4.0f, 40.0f, 0.05f);
  along_z.origin_ws.x = -2.0f;
  float seconds = 0.0f;
  const MakeInput walk = Walk(character.rig, along_x, seconds);
  AddClip(file.model, character, file.world, file.parent, "walk", along_x, walk, seconds);
  const MakeInput run = Run(character.rig, seconds);
  AddClip(file.model, character, file.world, file.parent, "run", along_z, run, seconds);
}

crowdik::Error Write(tinygltf::Model& model, const std::string& path) {
  tinygltf::TinyGLTF writer;
  errno = 0;
  if (writer.WriteGltfSceneToFile(&model, path, true, true, true, false)) return {};
  return crowdik::IoError("write", path);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: crowdik_make_characters output-dir\n");
    return 2;
  }
  const std::string dir = argv[1];
  const Body tall{0.11, 0.14, 0.21, 0.13, 0.11, 0.48, 0.46, 0.085, 0.16, 0.045, 0.15, 0.30, 0.28};
  const Body stocky{0.08, 0.10, 0.15, 0.11, 0.13, 0.32, 0.31, 0.07, 0.12, 0.04, 0.12, 0.21, 0.19};
  const std::vector<std::string> tall_names = {
      "Hips",         "Spine",     "Spine1",      "Spine2",      "Neck",          "Head",
      "LeftShoulder", "LeftArm",   "LeftForeArm", "LeftHand",    "RightShoulder", "RightArm",
      "RightForeArm", "RightHand", "LeftUpLeg",   "LeftLeg",     "LeftFoot",      "LeftToeBase",
      "RightUpLeg",   "RightLeg",  "RightFoot",   "RightToeBase"};
  const std::vector<std::string> stocky_names = {
      "root",    "pelvis",  "spine_a", "spine_b", "chest",   "neck",    "head",    "clav_l",
      "upper_l", "elbow_l", "wrist_l", "clav_r",  "upper_r", "elbow_r", "wrist_r", "hip_l",
      "knee_l",  "ankle_l", "ball_l",  "hip_r",   "knee_r",  "ankle_r", "ball_r"};
  const Convention blender{glm::dquat(1.0, 0.0, 0.0, 0.0), 1, true};
  const Convention x_forward{glm::angleAxis(kPi / 2.0, glm::dvec3(0.0, 1.0, 0.0)), 0, false};
  struct Out {
    const char* name;
    File file;
  } outs[] = {{"tall", Character("tall", Skeleton(tall, tall_names, false), blender)},
              {"stocky", Character("stocky", Skeleton(stocky, stocky_names, true), x_forward)}};
  for (Out& o : outs) {
    const std::string path = dir + "/" + o.name + ".gltf";
    const std::string roles = std::string(CROWDIK_ROLES_DIR "/") + o.name + ".roles.json";
    try {
      if (const crowdik::Error e = Write(o.file.model, path)) throw std::runtime_error(e.message);
      AddClips(o.file, path, roles);
      if (const crowdik::Error e = Write(o.file.model, path)) throw std::runtime_error(e.message);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "crowdik_make_characters: %s: %s\n", o.name, e.what());
      return 1;
    }
    std::printf("%s\n", path.c_str());
  }
  return 0;
}
