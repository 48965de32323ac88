// A test character's glTF model: its nodes, skin and skinned body (characters.h).
#include "characters.h"

#include <crowdik/write_file.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cerrno>
#include <cmath>
#include <cstdint>

namespace characters {

namespace {

// The armature's transform: glTF y-up from Blender z-up (a turn of -90 degrees about x) and
// centimetres to metres.
const glm::dquat kArmatureRotation = glm::angleAxis(-kPi / 2.0, glm::dvec3(1.0, 0.0, 0.0));
constexpr double kArmatureScale = 0.01;

// The skeleton in the file's world at rest: each joint's frame and position.
struct Rest {
  std::vector<glm::dquat> frame;
  std::vector<glm::dvec3> position;
};

Rest RestInFile(const std::vector<Joint>& j, const Convention& c) {
  Rest r{std::vector<glm::dquat>(j.size()), std::vector<glm::dvec3>(j.size())};
  for (std::size_t k = 0; k < j.size(); ++k) {
    r.frame[k] = JointFrame(j, k, c);
    r.position[k] = c.file_from_crowdik * j[k].position;
  }
  return r;
}

// The "Armature" node, the scene's first.
void AddArmature(Writer& w, File& file, tinygltf::Scene& scene) {
  tinygltf::Node armature;
  armature.name = "Armature";
  armature.rotation = Doubles(kArmatureRotation);
  armature.scale = {kArmatureScale, kArmatureScale, kArmatureScale};
  w.model.nodes.push_back(armature);
  file.world.push_back(glm::mat4_cast(kArmatureRotation) *
                       glm::scale(glm::dmat4(1.0), glm::dvec3(kArmatureScale)));
  file.parent.push_back(-1);
  scene.nodes.push_back(0);
}

// Joint k's node: its rotation and translation local to its parent (a joint's, or the
// armature's for the top joint).
tinygltf::Node JointNode(const std::vector<Joint>& j, std::size_t k, const Convention& c,
                         const Rest& rest) {
  tinygltf::Node node;
  node.name = j[k].name;
  glm::dquat parent_frame(1.0, 0.0, 0.0, 0.0);
  glm::dvec3 parent_position(0.0);
  double parent_scale = 1.0;
  if (j[k].parent >= 0) {
    parent_frame = rest.frame[static_cast<std::size_t>(j[k].parent)];
    parent_position = rest.position[static_cast<std::size_t>(j[k].parent)];
    parent_scale = c.armature ? kArmatureScale : 1.0;
  } else if (c.armature) {
    parent_frame = kArmatureRotation;
    parent_scale = kArmatureScale;
  }
  const glm::dquat to_parent = glm::conjugate(parent_frame);
  node.rotation = Doubles(glm::normalize(to_parent * rest.frame[k]));
  node.translation = Doubles(to_parent * (rest.position[k] - parent_position) / parent_scale);
  return node;
}

// The joints' nodes below the armature (or the scene), and the skin with its inverse bind
// matrices; `first` is the first joint's node.
void AddSkin(Writer& w, File& file, tinygltf::Scene& scene, const std::string& name,
             const std::vector<Joint>& j, const Convention& c, const Rest& rest, int first) {
  tinygltf::Skin skin;
  skin.name = name;
  std::vector<float> inverse_bind;
  for (std::size_t k = 0; k < j.size(); ++k) {
    w.model.nodes.push_back(JointNode(j, k, c, rest));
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
    const double s = c.armature ? kArmatureScale : 1.0;
    const glm::dmat4 world = glm::translate(glm::dmat4(1.0), rest.position[k]) *
                             glm::mat4_cast(rest.frame[k]) *
                             glm::scale(glm::dmat4(1.0), glm::dvec3(s));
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
}

// The body's vertices, each bound to one joint with weight 1, and its triangles.
struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<std::uint16_t> joints;
  std::vector<glm::vec4> weights;
  std::vector<std::uint16_t> indices;
};

// A box along each bone, in the file's world at rest, bound to the bone's parent.
Mesh Boxes(const std::vector<Joint>& j, const Rest& rest) {
  Mesh m;
  for (std::size_t k = 0; k < j.size(); ++k) {
    if (j[k].parent < 0) continue;
    const auto p = static_cast<std::size_t>(j[k].parent);
    const glm::dvec3 a = rest.position[p], bone = rest.position[k] - a;
    const double length = glm::length(bone);
    if (length < 1e-6) continue;
    const glm::dvec3 d = bone / length;
    const glm::dvec3 side = std::abs(d.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
    const double half = 0.5 * glm::clamp(0.25 * length, 0.02, 0.06);
    const glm::dvec3 u = glm::normalize(glm::cross(d, side)) * half;
    const glm::dvec3 v = glm::normalize(glm::cross(d, u)) * half;
    const auto first_vertex = static_cast<std::uint16_t>(m.positions.size());
    for (const glm::dvec3 end : {a, a + bone})
      for (const glm::dvec3 corner : {-u - v, u - v, u + v, -u + v}) {
        m.positions.push_back(glm::vec3(end + corner));
        m.joints.insert(m.joints.end(), {static_cast<std::uint16_t>(p), 0, 0, 0});
        m.weights.push_back(glm::vec4(1.0f, 0.0f, 0.0f, 0.0f));
      }
    const std::uint16_t faces[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                     1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
    for (const std::uint16_t f : faces)
      m.indices.push_back(static_cast<std::uint16_t>(first_vertex + f));
  }
  return m;
}

// The body's mesh and its node (skinned by skin 0), the scene's last.
void AddBody(Writer& w, tinygltf::Scene& scene, const std::string& name, const Mesh& m) {
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  const int position_accessor =
      w.Accessor(w.View(m.positions.data(), m.positions.size() * sizeof(glm::vec3),
                        TINYGLTF_TARGET_ARRAY_BUFFER),
                 TINYGLTF_COMPONENT_TYPE_FLOAT, m.positions.size(), TINYGLTF_TYPE_VEC3);
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3 p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  w.model.accessors[static_cast<std::size_t>(position_accessor)].minValues = {lo.x, lo.y, lo.z};
  w.model.accessors[static_cast<std::size_t>(position_accessor)].maxValues = {hi.x, hi.y, hi.z};
  primitive.attributes["POSITION"] = position_accessor;
  primitive.attributes["JOINTS_0"] =
      w.Accessor(w.View(m.joints.data(), m.joints.size() * sizeof(std::uint16_t),
                        TINYGLTF_TARGET_ARRAY_BUFFER),
                 TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, m.positions.size(), TINYGLTF_TYPE_VEC4);
  primitive.attributes["WEIGHTS_0"] = w.Accessor(
      w.View(m.weights.data(), m.weights.size() * sizeof(glm::vec4), TINYGLTF_TARGET_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_FLOAT, m.positions.size(), TINYGLTF_TYPE_VEC4);
  primitive.indices =
      w.Accessor(w.View(m.indices.data(), m.indices.size() * sizeof(std::uint16_t),
                        TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                 TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, m.indices.size(), TINYGLTF_TYPE_SCALAR);
  // A material of its own, a blue apart from the orange of crowdik's box bodies (crowd_glb.cpp),
  // so that a crowd's .glb shows which body it carries.
  tinygltf::Material cloth;
  cloth.name = name + "_cloth";
  cloth.pbrMetallicRoughness.baseColorFactor = {0.15, 0.35, 0.85, 1.0};
  cloth.pbrMetallicRoughness.metallicFactor = 0.0;
  cloth.pbrMetallicRoughness.roughnessFactor = 0.8;
  w.model.materials.push_back(cloth);
  primitive.material = static_cast<int>(w.model.materials.size() - 1);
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
}

}  // namespace

int Writer::View(const void* bytes, std::size_t size, int target) {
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

int Writer::Accessor(int view, int component, std::size_t count, int type) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = component;
  a.count = count;
  a.type = type;
  model.accessors.push_back(a);
  return static_cast<int>(model.accessors.size() - 1);
}

std::vector<double> Doubles(glm::dvec3 v) { return {v.x, v.y, v.z}; }
std::vector<double> Doubles(glm::dquat q) { return {q.x, q.y, q.z, q.w}; }

File Character(const std::string& name, const std::vector<Joint>& j, const Convention& c) {
  File file;
  Writer w;
  w.model.asset.version = "2.0";
  w.model.asset.generator = "crowdik_make_characters";
  w.model.buffers.resize(1);
  tinygltf::Scene scene;
  scene.name = name;
  if (c.armature) AddArmature(w, file, scene);
  const Rest rest = RestInFile(j, c);
  AddSkin(w, file, scene, name, j, c, rest, c.armature ? 1 : 0);
  AddBody(w, scene, name, Boxes(j, rest));
  w.model.scenes.push_back(scene);
  w.model.defaultScene = 0;
  file.model = std::move(w.model);
  return file;
}

crowdik::Error Write(tinygltf::Model& model, const std::string& path) {
  const bool glb = path.size() > 4 && path.compare(path.size() - 4, 4, ".glb") == 0;
  tinygltf::TinyGLTF writer;
  errno = 0;
  if (writer.WriteGltfSceneToFile(&model, path, true, true, !glb, glb)) return {};
  return crowdik::IoError("write", path);
}

}  // namespace characters
