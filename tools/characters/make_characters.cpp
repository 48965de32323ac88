// crowdik_make_characters: writes the two test characters of tools/characters/, glTF 2.0 files
// made by crowdik itself (nothing downloaded), of different proportions and conventions:
//   tall.gltf    1.85 m, long legs, Blender's conventions: the skeleton under an "Armature"
//                node that turns Blender's z-up into glTF's y-up and scales centimetres to
//                metres; each joint's +y along its bone; facing +z in the file's world.
//   stocky.gltf  1.35 m, short legs, wide hips, a "root" joint on the floor above the pelvis,
//                each joint's +x along its bone (Maya's habit); facing +x.
// Each has a skinned body (a box per bone). Usage: crowdik_make_characters output-dir. The files
// are committed; ctest's characters_up_to_date checks that this program writes them unchanged.
#include <tiny_gltf.h>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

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

// The character as a glTF model: the skeleton's nodes with their local transforms, the skin,
// and a body of a box per bone bound to the bone's parent joint.
tinygltf::Model Character(const std::string& name, const std::vector<Joint>& j,
                          const Convention& c) {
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
  return w.model;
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
    tinygltf::Model model;
  } outs[] = {{"tall", Character("tall", Skeleton(tall, tall_names, false), blender)},
              {"stocky", Character("stocky", Skeleton(stocky, stocky_names, true), x_forward)}};
  for (Out& o : outs) {
    tinygltf::TinyGLTF writer;
    const std::string path = dir + "/" + o.name + ".gltf";
    if (!writer.WriteGltfSceneToFile(&o.model, path, true, true, true, false)) {
      std::fprintf(stderr, "crowdik_make_characters: cannot write %s\n", path.c_str());
      return 1;
    }
    std::printf("%s\n", path.c_str());
  }
  return 0;
}
