// What the two parts of the crowd .glb writer share (crowd_glb.cpp, crowd_glb_character.cpp):
// the model under construction, its one buffer growing view by view, and the character's body
// copied from its glTF file into it, one skinned instance per walker.
#pragma once

#include <crowdik/character.h>

#include <tiny_gltf.h>

#include <cstddef>
#include <filesystem>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace crowdik::crowd_glb {

constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

// The model under construction, its one buffer growing view by view.
struct Builder {
  tinygltf::Model model;

  // A buffer view of `bytes` (padded to 4 bytes), `target` 0 for animation and skin data.
  int View(const void* data, std::size_t bytes, int target) {
    std::vector<unsigned char>& buffer = model.buffers[0].data;
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buffer.size();
    view.byteLength = bytes;
    view.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    buffer.insert(buffer.end(), p, p + bytes);
    buffer.resize((buffer.size() + 3) / 4 * 4, 0);
    model.bufferViews.push_back(view);
    return static_cast<int>(model.bufferViews.size() - 1);
  }
  int Accessor(int view, std::size_t byte_offset, int component, std::size_t count, int type) {
    tinygltf::Accessor a;
    a.bufferView = view;
    a.byteOffset = byte_offset;
    a.componentType = component;
    a.count = count;
    a.type = type;
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size() - 1);
  }
  int Material(const char* name, double r, double g, double b) {
    tinygltf::Material m;
    m.name = name;
    m.pbrMetallicRoughness.baseColorFactor = {r, g, b, 1.0};
    m.pbrMetallicRoughness.metallicFactor = 0.0;
    m.pbrMetallicRoughness.roughnessFactor = 0.9;
    model.materials.push_back(m);
    return static_cast<int>(model.materials.size() - 1);
  }
};

// A joint's frame at rest in the rig's space at scale 1: its position and its own rotation.
struct RestFrame {
  glm::dvec3 position{0.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
};

// The character's body, its file's skinned meshes with their materials, textures and images
// copied into the model (CopyCharacterBody), to be instanced per walker (AddCharacterInstance).
struct CharacterBody {
  // One per node of the file that has a skinned mesh: the mesh (accessors and materials those
  // of the model), the node's name, and which of `skins` it is bound to.
  struct Part {
    tinygltf::Mesh mesh;
    std::string name;
    std::size_t skin = 0;
  };
  // One per skin of the file that a part uses: its joints as nodes of the file, in the skin's
  // order (the meshes' JOINTS_0 index them), and per joint the map from the mesh's coordinates
  // to the rig's space at scale 1 at rest, composed with the joint's inverse bind matrix.
  struct Skin {
    std::vector<int> joints;
    std::vector<glm::dmat4> mesh_to_rig;
  };
  // Skin joints the rig lacks, parents first: nodes of their own per walker, fixed to the
  // nearest joint above them that has one (`parent`, a node of the file).
  struct Extra {
    int node = -1, parent = -1;
    std::string name;
  };
  std::vector<Part> parts;
  std::vector<Skin> skins;
  std::vector<Extra> extras;
  std::map<int, int> rig_joint;   // node of the file -> rig joint, for the rig's joints
  std::map<int, RestFrame> rest;  // per node of the file a walker has (rig and extras)
  std::size_t bind_count = 0;     // the skins' joints, all together
};

// Copies what the walkers' bodies need of `character`'s glTF file `gltf` into `b`: every
// material, texture, sampler and image in the file's order (so that their indices stay those of
// the file: call it before any other material is added), images as their bytes, never decoded
// (a file an image names is read only inside the folder of `gltf`, file_rules), and the
// accessors of each skinned mesh. Throws json_reader::ReadError with a sentence naming the file
// and what it cannot copy.
void CopyCharacterBody(Builder& b, const std::filesystem::path& gltf, const Character& character,
                       CharacterBody& body);

// The inverse bind matrices of every walker's skins, walker by skin by joint, column-major:
// from the mesh's coordinates, through the rig's space at the walker's scale, into each joint's
// frame at rest.
std::vector<float> CharacterBinds(const CharacterBody& body, std::span<const float> scales);

// Walker h's body (named `name`, "h<index in the crowd>"): a node per extra joint (children of
// its joint nodes; the rig's joint j is node first_joint + j), a skin per skin of the body bound
// to those nodes, whose inverse bind matrices are CharacterBinds' in `bind_view` (walker h's
// after the h before it), and per part a mesh of its own (the part's accessors shared) on a root
// node of `scene` named "<name>/<part's node name>".
void AddCharacterInstance(Builder& b, const CharacterBody& body, std::size_t h,
                          const std::string& name, float scale, int first_joint, int bind_view,
                          tinygltf::Scene& scene);

}  // namespace crowdik::crowd_glb
