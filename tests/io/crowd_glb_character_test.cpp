// WriteCrowdGlb with a character's own body (crowdik/gltf.h): the tall test character's skinned
// mesh, one instance per walker bound to that walker's joints, skins every vertex where the
// solved poses carry it; the file's materials, textures and images come through, image bytes
// unchanged, and an image outside the character's folder is refused. The hidden case
// "[.glb-poses]" writes such a crowd and its solved joint positions for
// tests/cli/three_crowd_glb.sh, which poses the file with three.js's GLTFLoader.
#include "export_test_support.h"

#include <crowdik/character.h>
#include <crowdik/gltf.h>

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

const std::string kCharacters = CROWDIK_CHARACTER_DIR;

// The tall test character, read from its glTF file and role map.
Character ReadTall() {
  Character character;
  const Error read =
      ReadGltfCharacter(kCharacters + "/tall.gltf", kCharacters + "/tall.roles.json", character);
  INFO(read.message);
  REQUIRE_FALSE(read);
  return character;
}

bool KeepImage(tinygltf::Image*, const int, std::string*, std::string*, int, int,
               const unsigned char*, int, void*) {
  return true;
}

tinygltf::Model Load(const std::string& path) {
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&KeepImage, nullptr);
  std::string err, warn;
  const bool binary = path.ends_with(".glb");
  const bool ok = binary ? loader.LoadBinaryFromFile(&m, &err, &warn, path)
                         : loader.LoadASCIIFromFile(&m, &err, &warn, path);
  INFO(err << warn);
  REQUIRE(ok);
  return m;
}

// `count` elements of `n` floats (or bytes, `byte`) of an accessor, its view's stride honoured.
std::vector<float> Floats(const tinygltf::Model& m, int accessor, std::size_t n) {
  const tinygltf::Accessor& a = m.accessors.at(static_cast<std::size_t>(accessor));
  const tinygltf::BufferView& v = m.bufferViews.at(static_cast<std::size_t>(a.bufferView));
  const unsigned char* data = m.buffers[static_cast<std::size_t>(v.buffer)].data.data();
  const std::size_t size = a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ? 4 : 1;
  const std::size_t stride = v.byteStride ? v.byteStride : n * size;
  std::vector<float> out;
  for (std::size_t i = 0; i < a.count; ++i)
    for (std::size_t k = 0; k < n; ++k) {
      const unsigned char* p = data + v.byteOffset + a.byteOffset + i * stride + k * size;
      float f = 0.0f;
      if (size == 4)
        std::memcpy(&f, p, 4);
      else
        f = static_cast<float>(*p);
      out.push_back(f);
    }
  return out;
}

glm::dmat4 Matrix(const float* m) {
  glm::dmat4 out;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out[c][r] = m[c * 4 + r];
  return out;
}

// Every node's world matrix in frame f of the file's animation (nodes not keyed at their own
// transform).
std::vector<glm::dmat4> Posed(const tinygltf::Model& m, std::size_t f) {
  std::map<std::pair<int, std::string>, int> output_of;
  for (const tinygltf::AnimationChannel& c : m.animations.at(0).channels)
    output_of[{c.target_node, c.target_path}] =
        m.animations[0].samplers[static_cast<std::size_t>(c.sampler)].output;
  std::vector<glm::dmat4> world(m.nodes.size(), glm::dmat4(1.0));
  std::vector<int> parent(m.nodes.size(), -1);
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    for (int c : m.nodes[i].children) parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
  std::vector<bool> done(m.nodes.size(), false);
  const auto visit = [&](auto&& self, std::size_t i) -> void {
    if (done[i]) return;
    const tinygltf::Node& n = m.nodes[i];
    glm::dvec3 t(0.0);
    glm::dquat q(1.0, 0.0, 0.0, 0.0);
    if (n.translation.size() == 3) t = {n.translation[0], n.translation[1], n.translation[2]};
    if (n.rotation.size() == 4)
      q = glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    const auto node = static_cast<int>(i);
    if (output_of.count({node, "translation"})) {
      const std::vector<float> k = Floats(m, output_of[{node, "translation"}], 3);
      t = {k[f * 3], k[f * 3 + 1], k[f * 3 + 2]};
    }
    if (output_of.count({node, "rotation"})) {
      const std::vector<float> k = Floats(m, output_of[{node, "rotation"}], 4);
      q = glm::dquat(k[f * 4 + 3], k[f * 4], k[f * 4 + 1], k[f * 4 + 2]);
    }
    const glm::dmat4 local = glm::translate(glm::dmat4(1.0), t) * glm::mat4_cast(q);
    if (parent[i] >= 0) {
      self(self, static_cast<std::size_t>(parent[i]));
      world[i] = world[static_cast<std::size_t>(parent[i])] * local;
    } else {
      world[i] = local;
    }
    done[i] = true;
  };
  for (std::size_t i = 0; i < m.nodes.size(); ++i) visit(visit, i);
  return world;
}

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// RFC 4648 base64, '=' padded, as a data: URI carries bytes.
std::string Base64(const std::string& bytes) {
  constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t v = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16;
    if (i + 1 < bytes.size())
      v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

// The bytes of image 0 of a .glb, as its buffer view holds them.
std::string ImageBytes(const tinygltf::Model& m) {
  const tinygltf::BufferView& view =
      m.bufferViews.at(static_cast<std::size_t>(m.images.at(0).bufferView));
  const std::vector<unsigned char>& buffer = m.buffers[static_cast<std::size_t>(view.buffer)].data;
  return {buffer.begin() + static_cast<std::ptrdiff_t>(view.byteOffset),
          buffer.begin() + static_cast<std::ptrdiff_t>(view.byteOffset + view.byteLength)};
}

}  // namespace

TEST_CASE(
    "A crowd .glb with the character's own body: a mesh and a skin per walker, bound to "
    "its joints, skin the mesh where the solved poses carry it",
    "[gltf][character_glb]") {
  const Character character = ReadTall();
  const std::filesystem::path gltf = kCharacters + "/tall.gltf";
  constexpr std::size_t kWalkers = 3;
  constexpr int kFrames = 12;
  const Recorded r = SolveCrowd(kWalkers, kFrames, character.rig);
  const std::string path = ScratchPath("character_crowd.glb");
  const Error written = WriteCrowdGlb(Record(r, &r.course), path, {gltf, &character});
  INFO(written.message);
  REQUIRE_FALSE(written);

  const tinygltf::Model src = Load(gltf.string());
  const tinygltf::Model m = Load(path);
  REQUIRE(m.skins.size() == kWalkers);
  REQUIRE(m.meshes.size() == kWalkers + 1);  // and the terrain's
  std::map<std::string, int> node_of;
  for (std::size_t i = 0; i < m.nodes.size(); ++i) node_of[m.nodes[i].name] = static_cast<int>(i);
  // The source's skinned mesh, its joints by name: the rig's joints are the file's nodes.
  const tinygltf::Node& src_body = src.nodes[static_cast<std::size_t>(
      std::find_if(src.nodes.begin(), src.nodes.end(),
                   [](const tinygltf::Node& n) { return n.skin >= 0; }) -
      src.nodes.begin())];
  const tinygltf::Skin& src_skin = src.skins[static_cast<std::size_t>(src_body.skin)];
  const tinygltf::Primitive& src_primitive =
      src.meshes[static_cast<std::size_t>(src_body.mesh)].primitives.at(0);
  const std::vector<float> vertices = Floats(src, src_primitive.attributes.at("POSITION"), 3);
  const std::vector<float> joints = Floats(src, src_primitive.attributes.at("JOINTS_0"), 4);
  const std::vector<float> weights = Floats(src, src_primitive.attributes.at("WEIGHTS_0"), 4);
  const std::vector<float> src_binds = Floats(src, src_skin.inverseBindMatrices, 16);
  // The character's rest pose in the file is its bind pose: the root joint's place there.
  const int root_node = character.nodes[0];
  const auto root_joint = static_cast<std::size_t>(
      std::find(src_skin.joints.begin(), src_skin.joints.end(), root_node) -
      src_skin.joints.begin());
  REQUIRE(character.bind_pose);
  const glm::dvec3 root_rest(glm::inverse(Matrix(&src_binds[root_joint * 16]))[3]);

  std::vector<glm::vec3> rest(character.rig.joints.size());
  for (std::size_t j = 1; j < rest.size(); ++j)
    rest[j] = rest[character.rig.joints[j].parent] + character.rig.joints[j].offset_ls;
  double worst = 0.0, worst_angle = 0.0;
  int accessor = -1;
  for (const std::size_t f : {std::size_t{0}, std::size_t{kFrames / 2}, std::size_t{kFrames - 1}}) {
    const std::vector<glm::dmat4> world = Posed(m, f);
    for (std::size_t h = 0; h < kWalkers; ++h) {
      // Built by appending: GCC 12's -Wrestrict misfires on "h" + std::to_string(h).
      std::string name = "h";
      name += std::to_string(h);
      REQUIRE(node_of.count(name + "/tall_body") == 1);
      const tinygltf::Node& body = m.nodes[static_cast<std::size_t>(node_of[name + "/tall_body"])];
      // Its own mesh and skin, the mesh's accessors the walkers share.
      CHECK(body.mesh == static_cast<int>(h) + 1);
      CHECK(body.skin == static_cast<int>(h));
      const tinygltf::Primitive& primitive =
          m.meshes[static_cast<std::size_t>(body.mesh)].primitives.at(0);
      if (accessor < 0) accessor = primitive.attributes.at("POSITION");
      CHECK(primitive.attributes.at("POSITION") == accessor);
      const tinygltf::Skin& skin = m.skins[static_cast<std::size_t>(body.skin)];
      REQUIRE(skin.joints.size() == src_skin.joints.size());
      for (std::size_t i = 0; i < skin.joints.size(); ++i)
        CHECK(m.nodes[static_cast<std::size_t>(skin.joints[i])].name ==
              name + "/" + src.nodes[static_cast<std::size_t>(src_skin.joints[i])].name);
      const std::vector<float> binds = Floats(m, skin.inverseBindMatrices, 16);
      const float scale = r.walkers[h].scale;
      // Each joint's node turned as the file has its joint: the solved turn from rest times its
      // rest rotation.
      for (std::size_t j = 0; j < character.rig.joints.size(); ++j) {
        const std::string joint = name + "/" + character.rig.joint_names[j];
        REQUIRE(node_of.count(joint) == 1);
        const glm::dmat4& w = world[static_cast<std::size_t>(node_of[joint])];
        const JointPose& pose = r.poses[f][h * character.rig.joints.size() + j];
        worst_angle =
            std::max(worst_angle, Angle(glm::quat(glm::quat_cast(glm::dmat3(w))),
                                        pose.rotation_ws * character.rig.rest_rotations[j]));
      }
      for (std::size_t v = 0; v * 3 < vertices.size(); ++v) {
        const glm::dvec3 x(vertices[v * 3], vertices[v * 3 + 1], vertices[v * 3 + 2]);
        // Where the solved poses carry the vertex: each joint moves it rigidly from its place at
        // rest (the file's bind pose moved to the rig's root, turned and scaled as the
        // character was) by the joint's solved turn from rest.
        const glm::dvec3 at_rest = static_cast<double>(scale * character.scale) *
                                   (glm::dquat(character.to_crowdik) * (x - root_rest));
        glm::dvec3 expected(0.0), skinned(0.0);
        for (std::size_t k = 0; k < 4; ++k) {
          const double w = weights[v * 4 + k];
          if (w == 0.0) continue;
          const auto i = static_cast<std::size_t>(joints[v * 4 + k]);
          const std::string joint = src.nodes[static_cast<std::size_t>(src_skin.joints[i])].name;
          const int j = character.rig.JointIndex(joint);
          REQUIRE(j >= 0);
          const JointPose& pose =
              r.poses[f][h * character.rig.joints.size() + static_cast<std::size_t>(j)];
          expected += w * (glm::dvec3(pose.position_ws) +
                           glm::dquat(pose.rotation_ws) *
                               (at_rest - static_cast<double>(scale) *
                                              glm::dvec3(rest[static_cast<std::size_t>(j)])));
          skinned += w * glm::dvec3(world[static_cast<std::size_t>(skin.joints[i])] *
                                    Matrix(&binds[i * 16]) * glm::dvec4(x, 1.0));
        }
        worst = std::max(worst, glm::length(skinned - expected));
      }
    }
  }
  std::printf(
      "character glb: %zu walkers, %d frames, %zu bytes: worst skinned vertex %.3g m, joint "
      "rotation %.3g rad\n",
      kWalkers, kFrames, static_cast<std::size_t>(std::filesystem::file_size(path)), worst,
      worst_angle);
  CHECK(worst <= 1e-5);
  CHECK(worst_angle <= 1e-5);
}

TEST_CASE(
    "A character's materials, textures and images come through, the images' bytes "
    "unchanged; an image outside its folder is refused",
    "[gltf]") {
  const Character character = ReadTall();
  const Recorded r = SolveCrowd(2, 2, character.rig);
  const CrowdRecording recording = Record(r, nullptr);
  // tall.gltf with a textured material, its image a PNG file beside it (any PNG: it is never
  // decoded), named with a percent escape.
  const std::filesystem::path dir = std::filesystem::path(ScratchPath("textured")) / "character";
  std::filesystem::create_directories(dir);
  const std::string png = ReadText(std::filesystem::path(CROWDIK_SCENE_DIR) / "hills.png");
  std::ofstream(dir / "skin tone.png", std::ios::binary) << png;
  std::ofstream(dir.parent_path() / "outside.png", std::ios::binary) << png;
  const nlohmann::json tall = nlohmann::json::parse(ReadText(kCharacters + "/tall.gltf"));
  const auto write_variant = [&](const std::string& uri) {
    nlohmann::json t = tall;
    t["materials"] = nlohmann::json::parse(
        R"([{"name": "skin", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}])");
    t["textures"] = nlohmann::json::parse(R"([{"source": 0, "sampler": 0}])");
    t["samplers"] = nlohmann::json::parse("[{}]");
    t["images"] = nlohmann::json::array({{{"uri", uri}}});
    REQUIRE(t["meshes"][0]["primitives"][0]["mode"] == 4);
    t["meshes"][0]["primitives"][0]["material"] = 0;
    const std::filesystem::path file = dir / "textured.gltf";
    std::ofstream(file, std::ios::binary) << t.dump();
    return file;
  };
  const std::string path = ScratchPath("textured.glb");
  const Error written =
      WriteCrowdGlb(recording, path, {write_variant("skin%20tone.png"), &character});
  INFO(written.message);
  REQUIRE_FALSE(written);
  const tinygltf::Model m = Load(path);
  REQUIRE(m.images.size() == 1);
  CHECK(m.images[0].mimeType == "image/png");
  CHECK(m.images[0].uri.empty());
  CHECK(ImageBytes(m) == png);
  REQUIRE(m.textures.size() == 1);
  CHECK(m.textures[0].source == 0);
  REQUIRE(m.materials.size() == 1);
  CHECK(m.materials[0].name == "skin");
  CHECK(m.materials[0].pbrMetallicRoughness.baseColorTexture.index == 0);
  REQUIRE(m.meshes.size() == 2);
  for (const tinygltf::Mesh& mesh : m.meshes) CHECK(mesh.primitives.at(0).material == 0);

  // An image the file carries as a data: URI comes through the same.
  REQUIRE_FALSE(WriteCrowdGlb(recording, path,
                              {write_variant("data:image/png;base64," + Base64(png)), &character}));
  const tinygltf::Model embedded = Load(path);
  REQUIRE(embedded.images.size() == 1);
  CHECK(embedded.images[0].mimeType == "image/png");
  CHECK(ImageBytes(embedded) == png);

  // A file beside the character's folder is not read, and nothing is written.
  std::filesystem::remove(path);
  const Error outside =
      WriteCrowdGlb(recording, path, {write_variant("../outside.png"), &character});
  CHECK(outside.code == ErrorCode::kInvalidInput);
  CHECK_THAT(outside.message, Catch::Contains("../outside.png") && Catch::Contains("outside"));
  CHECK_FALSE(std::filesystem::exists(path));
  // Nor is a character of another rig written.
  const Recorded plain = SolveCrowd(2, 1, OrientedRig());
  const Error other =
      WriteCrowdGlb(Record(plain, nullptr), path, {kCharacters + "/tall.gltf", &character});
  CHECK(other.code == ErrorCode::kInvalidInput);
  CHECK_THAT(other.message, Catch::Contains("another rig"));
  CHECK_FALSE(std::filesystem::exists(path));
}

TEST_CASE(
    "A crowd .glb with the character's own body, written with its solved joint positions as "
    "JSON",
    "[.glb-poses]") {
  // The file's path and the JSON's: {"fps": 60, "walkers": N, "joints": [name, ...], "frames":
  // [{"frame": f, "positions": [[[x, y, z] per joint] per walker]}]} at the first, a middle and
  // the last frame, the world positions the solver gave (the truth the file must pose).
  const char* glb = std::getenv("CROWDIK_GLB_FILE");
  const char* poses = std::getenv("CROWDIK_GLB_POSES");
  REQUIRE(glb != nullptr);
  REQUIRE(poses != nullptr);
  const Character character = ReadTall();
  constexpr std::size_t kWalkers = 20;
  constexpr int kFrames = 30;
  const Recorded r = SolveCrowd(kWalkers, kFrames, character.rig);
  const Error written =
      WriteCrowdGlb(Record(r, &r.course), glb, {kCharacters + "/tall.gltf", &character});
  INFO(written.message);
  REQUIRE_FALSE(written);
  const std::size_t joints = character.rig.joints.size();
  nlohmann::json out = {{"fps", 60},  // SolveCrowd's and Record's rate
                        {"walkers", kWalkers},
                        {"joints", character.rig.joint_names},
                        {"frames", nlohmann::json::array()}};
  for (const std::size_t f : {std::size_t{0}, std::size_t{kFrames / 2}, std::size_t{kFrames - 1}}) {
    nlohmann::json walkers = nlohmann::json::array();
    for (std::size_t h = 0; h < kWalkers; ++h) {
      nlohmann::json positions = nlohmann::json::array();
      for (std::size_t j = 0; j < joints; ++j) {
        const glm::vec3 p = r.poses[f][h * joints + j].position_ws;
        positions.push_back({p.x, p.y, p.z});
      }
      walkers.push_back(positions);
    }
    out["frames"].push_back({{"frame", f}, {"positions", walkers}});
  }
  std::ofstream file(poses);
  file << out.dump() << "\n";
  file.close();
  CHECK(file.good());
}
