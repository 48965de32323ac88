// The character's own body in the crowd .glb (crowd_glb_builder.h): the skinned meshes of the
// glTF file the character came from, their materials, textures and images copied through, and
// one instance per walker whose skin is bound to that walker's joint nodes.
//
// A vertex v of a mesh lies, at the character's rest pose, at P_i * IBM_i * v in the file's
// world for each joint i that moves it (P_i the joint's world matrix at that pose, as
// gltf::ReadRestPose gives it to the character reader: in the bind pose the inverse of IBM_i
// read in the space of the inverse bind matrices, the file's world or an armature's; in the node
// pose its node's). The rig's space at scale 1 is that world moved so that the root joint lies
// at the origin, turned by Character::to_crowdik and scaled by Character::scale (C). A walker at
// scale s has joint i at rest at frame F_i (position s * p_i, rotation r_i), so its inverse bind
// matrix is F_i^-1 * S(s) * C * P_i * IBM_i.
#include "crowd_glb_builder.h"
#include "file_rules.h"
#include "gltf_checks.h"
#include "gltf_model.h"
#include "json_reader.h"
#include "role_map_internal.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cstring>
#include <set>

namespace crowdik::crowd_glb {

using json_reader::ReadError;

namespace {

// The bytes of a base64 text (RFC 4648, '=' padding), as a data: URI carries them.
std::string Base64(std::string_view text, const std::string& what) {
  std::string out;
  std::uint32_t bits = 0;
  int count = 0;
  for (const char c : text) {
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    if (c >= '0' && c <= '9') v = c - '0' + 52;
    if (c == '+') v = 62;
    if (c == '/') v = 63;
    if (c == '=') break;
    if (v < 0) throw ReadError(what + " is not base64");
    bits = (bits << 6) | static_cast<std::uint32_t>(v);
    if ((count += 6) >= 8) {
      count -= 8;
      out += static_cast<char>((bits >> count) & 0xffu);
    }
  }
  return out;
}

// Views and accessors of the file copied into the model once each, their indices remembered.
struct Copier {
  const tinygltf::Model& src;
  Builder& b;
  const std::string& file;
  std::map<int, int> views, accessors;

  // The bytes of view `v` of the file, checked to lie within its buffer.
  std::span<const unsigned char> Bytes(int v) const {
    const std::string what = file + ": buffer view " + std::to_string(v);
    if (v < 0 || static_cast<std::size_t>(v) >= src.bufferViews.size())
      throw ReadError(what + " does not exist");
    const tinygltf::BufferView& view = src.bufferViews[static_cast<std::size_t>(v)];
    if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= src.buffers.size())
      throw ReadError(what + " has no buffer");
    const std::vector<unsigned char>& data =
        src.buffers[static_cast<std::size_t>(view.buffer)].data;
    if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
      throw ReadError(what + " lies past the end of its buffer");
    return {data.data() + view.byteOffset, view.byteLength};
  }
  int View(int v) {
    if (const auto it = views.find(v); it != views.end()) return it->second;
    const std::span<const unsigned char> bytes = Bytes(v);
    const tinygltf::BufferView& from = src.bufferViews[static_cast<std::size_t>(v)];
    const int view = b.View(bytes.data(), bytes.size(), from.target);
    b.model.bufferViews[static_cast<std::size_t>(view)].byteStride = from.byteStride;
    return views[v] = view;
  }
  int Accessor(int a) {
    if (const auto it = accessors.find(a); it != accessors.end()) return it->second;
    if (a < 0 || static_cast<std::size_t>(a) >= src.accessors.size())
      throw ReadError(file + ": accessor " + std::to_string(a) + " does not exist");
    tinygltf::Accessor copy = src.accessors[static_cast<std::size_t>(a)];
    if (copy.bufferView >= 0) copy.bufferView = View(copy.bufferView);
    if (copy.sparse.isSparse) {
      copy.sparse.indices.bufferView = View(copy.sparse.indices.bufferView);
      copy.sparse.values.bufferView = View(copy.sparse.values.bufferView);
    }
    b.model.accessors.push_back(copy);
    return accessors[a] = static_cast<int>(b.model.accessors.size() - 1);
  }
};

void Collect(const tinygltf::ExtensionMap& extensions, std::set<std::string>& used) {
  for (const auto& [name, value] : extensions) used.insert(name);
}

void CollectTexture(const tinygltf::TextureInfo& t, std::set<std::string>& used) {
  Collect(t.extensions, used);
}

// Each image of the file as its bytes in a view of the model, with its media type.
void CopyImages(const tinygltf::Model& src, std::span<const std::uint8_t> file_bytes,
                const std::filesystem::path& gltf, Copier& copier) {
  if (src.images.empty()) return;
  const std::string file = gltf.string();
  const json_reader::json doc =
      json_reader::json::parse(gltf::GltfJson(file_bytes), nullptr, false);
  for (std::size_t i = 0; i < src.images.size(); ++i) {
    const tinygltf::Image& from = src.images[i];
    const std::string what = file + ": image " + std::to_string(i);
    tinygltf::Image image;
    image.name = from.name;
    image.extensions = from.extensions;
    image.mimeType = from.mimeType;
    std::string bytes;
    if (from.bufferView >= 0) {
      const std::span<const unsigned char> view = copier.Bytes(from.bufferView);
      bytes.assign(view.begin(), view.end());
    } else {
      // tinygltf keeps a file's URI but not a data: URI's: both are read from the JSON.
      const json_reader::json* uri = nullptr;
      if (doc.is_object() && doc.contains("images") && doc["images"].is_array() &&
          i < doc["images"].size() && doc["images"][i].is_object() &&
          doc["images"][i].contains("uri") && doc["images"][i]["uri"].is_string())
        uri = &doc["images"][i]["uri"];
      if (!uri) throw ReadError(what + " has neither a buffer view nor a URI");
      const std::string text = uri->get<std::string>();
      if (text.rfind("data:", 0) == 0) {
        const std::size_t comma = text.find(',');
        const std::size_t semicolon = text.find(';');
        if (comma == std::string::npos || semicolon == std::string::npos || semicolon > comma ||
            text.compare(semicolon, comma - semicolon, ";base64") != 0)
          throw ReadError(what + " is a data: URI that is not base64");
        image.mimeType = text.substr(5, semicolon - 5);
        bytes = Base64(std::string_view(text).substr(comma + 1), what);
      } else {
        const std::filesystem::path path = gltf::ImageFile(text, gltf.parent_path(), what);
        if (const Error error = file_rules::ReadRegularFile(path, kMaxGltfBytes, bytes))
          throw ReadError(error);
        if (image.mimeType.empty()) {
          std::string ext = path.extension().string();
          std::transform(ext.begin(), ext.end(), ext.begin(),
                         [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
          image.mimeType = ext == ".png"                     ? "image/png"
                           : ext == ".jpg" || ext == ".jpeg" ? "image/jpeg"
                                                             : "";
        }
      }
    }
    if (image.mimeType.empty())
      throw ReadError(what + " has no media type (a .png or .jpg file, or a mimeType)");
    image.bufferView = copier.b.View(bytes.data(), bytes.size(), 0);
    copier.b.model.images.push_back(image);
  }
}

// Skin `s`'s inverse bind matrices, one per joint (the identity where the skin has none).
std::vector<glm::dmat4> InverseBinds(const tinygltf::Model& src, std::size_t s,
                                     const std::string& file) {
  const tinygltf::Skin& skin = src.skins[s];
  std::vector<glm::dmat4> out(skin.joints.size(), glm::dmat4(1.0));
  if (skin.inverseBindMatrices < 0) return out;
  const std::string what = file + ": skin " + std::to_string(s) + "'s inverse bind matrices";
  const auto accessor = static_cast<std::size_t>(skin.inverseBindMatrices);
  if (accessor >= src.accessors.size() ||
      src.accessors[accessor].componentType != TINYGLTF_COMPONENT_TYPE_FLOAT ||
      src.accessors[accessor].type != TINYGLTF_TYPE_MAT4 ||
      src.accessors[accessor].count < skin.joints.size())
    throw ReadError(what + " are not one float MAT4 per joint");
  const gltf::Span span = gltf::AccessorSpan(src, skin.inverseBindMatrices, 64, what);
  for (std::size_t i = 0; i < skin.joints.size(); ++i) {
    float m[16];
    std::memcpy(m, span.data + i * span.stride, sizeof m);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) out[i][c][r] = m[c * 4 + r];
  }
  return out;
}

// The skin the character was read from: the first that has every rig joint (else the root).
std::size_t CharacterSkin(const tinygltf::Model& src, const Character& character) {
  const auto has = [&](const tinygltf::Skin& skin, int node) {
    return std::find(skin.joints.begin(), skin.joints.end(), node) != skin.joints.end();
  };
  for (std::size_t s = 0; s < src.skins.size(); ++s)
    if (std::all_of(character.nodes.begin(), character.nodes.end(),
                    [&](int node) { return has(src.skins[s], node); }))
      return s;
  for (std::size_t s = 0; s < src.skins.size(); ++s)
    if (has(src.skins[s], character.nodes[0])) return s;
  return 0;
}

}  // namespace

void CopyCharacterBody(Builder& b, const std::filesystem::path& gltf, const Character& character,
                       CharacterBody& body) {
  const std::string file = "character glTF file '" + gltf.string() + "'";
  const Rig& rig = character.rig;
  if (character.nodes.size() != rig.joints.size())
    throw ReadError(file + ": the character has " + std::to_string(character.nodes.size()) +
                    " joint nodes for the rig's " + std::to_string(rig.joints.size()) +
                    " joints (a Character read from the file gives one per joint)");
  std::string bytes;
  if (const Error error = file_rules::ReadRegularFile(gltf, kMaxGltfBytes, bytes))
    throw ReadError(error);
  const std::span<const std::uint8_t> file_bytes(
      reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  // A Draco file parses without its compressed indices, and is then refused by name.
  std::string storage;
  tinygltf::Model src;
  try {
    src = gltf::ReadModel(gltf::WithoutDracoIndices(file_bytes, storage), gltf.parent_path());
  } catch (const ReadError& e) {
    throw ReadError(file + ": " + e.error.message);
  }
  for (const std::string& e : src.extensionsRequired)
    if (e == "KHR_draco_mesh_compression" || e == "EXT_meshopt_compression")
      throw ReadError(file + " requires " + e + ": compressed meshes are not copied");
  for (const int node : character.nodes)
    if (node < 0 || static_cast<std::size_t>(node) >= src.nodes.size())
      throw ReadError(file + " has no node " + std::to_string(node) + " for the character");

  // Materials, textures, samplers and images keep the file's indices.
  b.model.materials = src.materials;
  b.model.textures = src.textures;
  b.model.samplers = src.samplers;
  Copier copier{src, b, file, {}, {}};
  CopyImages(src, file_bytes, gltf, copier);
  std::set<std::string> used;
  for (const tinygltf::Material& m : src.materials) {
    Collect(m.extensions, used);
    CollectTexture(m.pbrMetallicRoughness.baseColorTexture, used);
    CollectTexture(m.pbrMetallicRoughness.metallicRoughnessTexture, used);
    CollectTexture(m.emissiveTexture, used);
    Collect(m.normalTexture.extensions, used);
    Collect(m.occlusionTexture.extensions, used);
  }
  for (const tinygltf::Texture& t : src.textures) Collect(t.extensions, used);
  for (const tinygltf::Image& i : src.images) Collect(i.extensions, used);
  for (const tinygltf::Sampler& s : src.samplers) Collect(s.extensions, used);

  std::map<int, std::size_t> skin_of;  // skin of the file -> body.skins
  for (std::size_t n = 0; n < src.nodes.size(); ++n) {
    const tinygltf::Node& node = src.nodes[n];
    if (node.mesh < 0 || node.skin < 0) continue;
    if (static_cast<std::size_t>(node.mesh) >= src.meshes.size() ||
        static_cast<std::size_t>(node.skin) >= src.skins.size())
      throw ReadError(file + ": " + gltf::NodeName(src, n) + " names a mesh or skin it lacks");
    CharacterBody::Part part;
    part.name = gltf::NodeName(src, n);
    part.mesh = src.meshes[static_cast<std::size_t>(node.mesh)];
    Collect(part.mesh.extensions, used);
    for (tinygltf::Primitive& p : part.mesh.primitives) {
      if (p.extensions.count("KHR_draco_mesh_compression"))
        throw ReadError(file + ": mesh of " + part.name + " is compressed (Draco): not copied");
      Collect(p.extensions, used);
      for (auto& [name, accessor] : p.attributes) accessor = copier.Accessor(accessor);
      if (p.indices >= 0) p.indices = copier.Accessor(p.indices);
      for (auto& target : p.targets)
        for (auto& [name, accessor] : target) accessor = copier.Accessor(accessor);
    }
    const auto [it, added] = skin_of.emplace(node.skin, body.skins.size());
    if (added) body.skins.push_back({src.skins[static_cast<std::size_t>(node.skin)].joints, {}});
    part.skin = it->second;
    body.parts.push_back(std::move(part));
  }
  if (body.parts.empty()) throw ReadError(file + " has no skinned mesh to give the walkers");
  for (const std::string& e : src.extensionsUsed)
    if (used.count(e)) b.model.extensionsUsed.push_back(e);
  for (const std::string& e : src.extensionsRequired)
    if (used.count(e)) b.model.extensionsRequired.push_back(e);

  // The rest pose as the character took it (gltf::ReadRestPose: the bind pose, in the space of
  // the skin's inverse bind matrices, or the node pose), and C: that world into the rig's space
  // at scale 1.
  const bool node_pose = !character.bind_pose;
  const std::size_t main_skin = CharacterSkin(src, character);
  const gltf::RestPose rest_pose = gltf::ReadRestPose(src, main_skin, node_pose);
  const std::vector<int>& file_parent = rest_pose.parent;
  const glm::dvec3 root(rest_pose.world[static_cast<std::size_t>(character.nodes[0])][3]);
  const glm::dmat4 to_rig =
      glm::scale(glm::dmat4(1.0), glm::dvec3(static_cast<double>(character.scale))) *
      glm::mat4_cast(glm::dquat(character.to_crowdik)) * glm::translate(glm::dmat4(1.0), -root);
  // Each skin joint's world at rest, from the first skin that has it.
  std::map<int, glm::dmat4> joint_world;
  for (const auto& [file_skin, s] : skin_of) {
    const auto index = static_cast<std::size_t>(file_skin);
    const gltf::RestPose pose =
        index == main_skin ? rest_pose : gltf::ReadRestPose(src, index, node_pose);
    const std::vector<glm::dmat4> inverse_binds = InverseBinds(src, index, file);
    CharacterBody::Skin& skin = body.skins[s];
    for (std::size_t i = 0; i < skin.joints.size(); ++i) {
      const glm::dmat4& world = pose.world[static_cast<std::size_t>(skin.joints[i])];
      joint_world.emplace(skin.joints[i], world);
      skin.mesh_to_rig.push_back(to_rig * world * inverse_binds[i]);
    }
    body.bind_count += skin.joints.size();
  }

  std::vector<glm::dvec3> rest(rig.joints.size(), glm::dvec3(0.0));
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    const std::uint32_t parent = rig.joints[j].parent;
    if (parent != CROWDIK_NO_PARENT) rest[j] = rest[parent] + glm::dvec3(rig.joints[j].offset_ls);
    body.rig_joint[character.nodes[j]] = static_cast<int>(j);
    body.rest[character.nodes[j]] = {rest[j], rig.rest_rotations.empty()
                                                  ? glm::dquat(1.0, 0.0, 0.0, 0.0)
                                                  : glm::dquat(rig.rest_rotations[j])};
  }
  // The skins' other joints, parents first, each fixed to the nearest joint above it that the
  // walker has (the root's node where none is).
  const auto depth = [&](int n) {
    int d = 0;
    while ((n = file_parent[static_cast<std::size_t>(n)]) >= 0) ++d;
    return d;
  };
  std::vector<int> others;
  for (const CharacterBody::Skin& skin : body.skins)
    for (const int joint : skin.joints)
      if (!body.rig_joint.count(joint) &&
          std::find(others.begin(), others.end(), joint) == others.end())
        others.push_back(joint);
  std::stable_sort(others.begin(), others.end(), [&](int a, int c) { return depth(a) < depth(c); });
  for (const int joint : others) {
    CharacterBody::Extra extra{joint, character.nodes[0],
                               gltf::NodeName(src, static_cast<std::size_t>(joint))};
    for (int up = file_parent[static_cast<std::size_t>(joint)]; up >= 0;
         up = file_parent[static_cast<std::size_t>(up)])
      if (body.rest.count(up)) {
        extra.parent = up;
        break;
      }
    const glm::dmat4 m = to_rig * joint_world.at(joint);
    body.rest[joint] = {glm::dvec3(m[3]), gltf::JointFrame(m, extra.name, "at rest")};
    body.extras.push_back(extra);
  }
}

std::vector<float> CharacterBinds(const CharacterBody& body, std::span<const float> scales) {
  std::vector<float> out;
  out.reserve(scales.size() * body.bind_count * 16);
  for (const float scale : scales) {
    const double s = scale;
    for (const CharacterBody::Skin& skin : body.skins)
      for (std::size_t i = 0; i < skin.joints.size(); ++i) {
        const RestFrame& f = body.rest.at(skin.joints[i]);
        glm::dmat4 m = glm::mat4_cast(glm::conjugate(f.rotation)) *
                       glm::translate(glm::dmat4(1.0), -s * f.position) *
                       glm::scale(glm::dmat4(1.0), glm::dvec3(s)) * skin.mesh_to_rig[i];
        // An affine matrix's last row exactly, as glTF asks of inverse bind matrices.
        m[0][3] = m[1][3] = m[2][3] = 0.0;
        m[3][3] = 1.0;
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 4; ++r) out.push_back(static_cast<float>(m[c][r]));
      }
  }
  return out;
}

void AddCharacterInstance(Builder& b, const CharacterBody& body, std::size_t h,
                          const std::string& name, float scale, int first_joint, int bind_view,
                          tinygltf::Scene& scene) {
  const std::string prefix = name + "/";
  std::map<int, int> instance;
  for (const auto& [node, joint] : body.rig_joint) instance[node] = first_joint + joint;
  for (const CharacterBody::Extra& e : body.extras) {
    const RestFrame& p = body.rest.at(e.parent);
    const RestFrame& c = body.rest.at(e.node);
    const glm::dquat r = glm::conjugate(p.rotation) * c.rotation;
    const glm::dvec3 t =
        glm::conjugate(p.rotation) * ((c.position - p.position) * static_cast<double>(scale));
    tinygltf::Node node;
    node.name = prefix + e.name;
    node.rotation = {r.x, r.y, r.z, r.w};
    node.translation = {t.x, t.y, t.z};
    b.model.nodes.push_back(node);
    const int self = static_cast<int>(b.model.nodes.size() - 1);
    b.model.nodes[static_cast<std::size_t>(instance.at(e.parent))].children.push_back(self);
    instance[e.node] = self;
  }
  std::vector<int> skins;
  std::size_t offset = h * body.bind_count;
  for (const CharacterBody::Skin& s : body.skins) {
    tinygltf::Skin skin;
    skin.name = name;
    for (const int joint : s.joints) skin.joints.push_back(instance.at(joint));
    skin.skeleton = first_joint;
    skin.inverseBindMatrices = b.Accessor(bind_view, offset * 16 * sizeof(float), kFloat,
                                          s.joints.size(), TINYGLTF_TYPE_MAT4);
    offset += s.joints.size();
    b.model.skins.push_back(skin);
    skins.push_back(static_cast<int>(b.model.skins.size() - 1));
  }
  for (const CharacterBody::Part& part : body.parts) {
    tinygltf::Mesh mesh = part.mesh;
    mesh.name = prefix + part.name;
    b.model.meshes.push_back(mesh);
    tinygltf::Node node;
    node.name = prefix + part.name;
    node.mesh = static_cast<int>(b.model.meshes.size() - 1);
    node.skin = skins[part.skin];
    b.model.nodes.push_back(node);
    scene.nodes.push_back(static_cast<int>(b.model.nodes.size() - 1));
  }
}

}  // namespace crowdik::crowd_glb
