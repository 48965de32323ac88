// WriteCrowdGlb (crowdik/gltf.h): the .glb read back with tinygltf poses every recorded frame's
// world poses again, through the file's node hierarchy and animation keys; bad recordings and
// unwritable paths are refused with a sentence, leaving no file.
#include "export_test_support.h"

#include <crowdik/gltf.h>
#include <crowdik/terrains.h>

#include <tiny_gltf.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

// Element `i` of a float accessor of `n` components, tightly packed.
const float* Element(const tinygltf::Model& m, int accessor, std::size_t i, std::size_t n) {
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(accessor)];
  REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
  REQUIRE(i < a.count);
  const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const unsigned char* data = m.buffers[static_cast<std::size_t>(v.buffer)].data.data();
  return reinterpret_cast<const float*>(data + v.byteOffset + a.byteOffset + i * n * sizeof(float));
}

// The node name WriteCrowdGlb gives joint `joint` of humanoid h (built by appending: GCC 12's
// -Wrestrict misfires on "h" + std::to_string(h) + ...).
std::string JointNode(std::size_t h, const std::string& joint) {
  std::string name = "h";
  name += std::to_string(h);
  name += '/';
  name += joint;
  return name;
}

}  // namespace

TEST_CASE("A written .glb, read back with tinygltf, poses every recorded frame again", "[gltf]") {
  constexpr std::size_t kHumanoids = 6;
  constexpr int kFrames = 40;
  // The default rig, and the same with rest rotations: its joints' own frames in the file.
  const bool oriented = GENERATE(false, true);
  INFO((oriented ? "with" : "without") << " rest rotations");
  const Recorded r =
      SolveCrowd(kHumanoids, kFrames, oriented ? OrientedRig() : DefaultHumanoidRig());
  if (oriented) {
    // The solvers never read rest rotations: the same walk, bit for bit.
    const Recorded plain = SolveCrowd(kHumanoids, kFrames);
    for (int f = 0; f < kFrames; ++f)
      REQUIRE(std::memcmp(r.poses[static_cast<std::size_t>(f)].data(),
                          plain.poses[static_cast<std::size_t>(f)].data(),
                          plain.poses[0].size() * sizeof(JointPose)) == 0);
  }
  const CrowdRecording recording = Record(r, &r.course);
  const std::string path = ScratchPath("crowd.glb");
  const Error written = WriteCrowdGlb(recording, path);
  INFO(written.message);
  REQUIRE_FALSE(written);
  CHECK_FALSE(std::filesystem::exists(path + ".part"));

  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  REQUIRE(loader.LoadBinaryFromFile(&m, &err, &warn, path));
  INFO(err << warn);
  REQUIRE(m.animations.size() == 1);
  REQUIRE(m.skins.size() == kHumanoids);
  const std::size_t joints = r.rig.joints.size();
  // Nodes by name, parents from the children lists, channels by node and path.
  std::map<std::string, int> node_of;
  for (std::size_t i = 0; i < m.nodes.size(); ++i) node_of[m.nodes[i].name] = static_cast<int>(i);
  std::vector<int> parent_of(m.nodes.size(), -1);
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    for (int c : m.nodes[i].children) parent_of[static_cast<std::size_t>(c)] = static_cast<int>(i);
  std::map<std::pair<int, std::string>, int> output_of;
  std::set<int> inputs;
  std::size_t translations = 0;
  for (const tinygltf::AnimationChannel& c : m.animations[0].channels) {
    const tinygltf::AnimationSampler& s =
        m.animations[0].samplers[static_cast<std::size_t>(c.sampler)];
    output_of[{c.target_node, c.target_path}] = s.output;
    inputs.insert(s.input);
    translations += c.target_path == "translation";
  }
  // One time accessor for the whole crowd; the roots' translations keyed, and no other joint's
  // (the solvers keep every bone's length, so every other translation stays at its rest offset).
  REQUIRE(inputs.size() == 1);
  const int input = *inputs.begin();
  CHECK(translations == kHumanoids);
  for (std::size_t h = 0; h < kHumanoids; ++h)
    CHECK(output_of.count({node_of[JointNode(h, r.rig.joint_names[0])], "translation"}) == 1);
  REQUIRE(m.accessors[static_cast<std::size_t>(input)].count == kFrames);

  // The rest pose at scale 1, for the skin: each joint's position.
  std::vector<glm::vec3> rest(joints);
  for (std::size_t j = 1; j < joints; ++j)
    rest[j] = rest[r.rig.joints[j].parent] + r.rig.joints[j].offset_ls;
  double worst_position = 0.0, worst_angle = 0.0, worst_skin = 0.0;
  for (int f = 0; f < kFrames; ++f) {
    CHECK(*Element(m, input, static_cast<std::size_t>(f), 1) == static_cast<float>(f) / 60.0f);
    for (std::size_t h = 0; h < kHumanoids; ++h) {
      std::vector<glm::quat> q(joints);
      std::vector<glm::vec3> p(joints);
      for (std::size_t j = 0; j < joints; ++j) {
        const std::string name = JointNode(h, r.rig.joint_names[j]);
        REQUIRE(node_of.count(name) == 1);
        const int node = node_of[name];
        // A channel's key, or the node's own value where the channel is not keyed.
        const tinygltf::Node& n = m.nodes[static_cast<std::size_t>(node)];
        glm::quat local(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]),
                        static_cast<float>(n.rotation[1]), static_cast<float>(n.rotation[2]));
        glm::vec3 offset(static_cast<float>(n.translation[0]), static_cast<float>(n.translation[1]),
                         static_cast<float>(n.translation[2]));
        if (output_of.count({node, "rotation"})) {
          const float* rq =
              Element(m, output_of[{node, "rotation"}], static_cast<std::size_t>(f), 4);
          local = glm::quat(rq[3], rq[0], rq[1], rq[2]);
        }
        if (output_of.count({node, "translation"})) {
          const float* rt =
              Element(m, output_of[{node, "translation"}], static_cast<std::size_t>(f), 3);
          offset = glm::vec3(rt[0], rt[1], rt[2]);
        }
        const std::uint32_t parent = r.rig.joints[j].parent;
        if (parent == CROWDIK_NO_PARENT) {
          // Under the humanoid's own root node "h<h>", which does not move.
          const int walker = parent_of[static_cast<std::size_t>(node)];
          REQUIRE(walker >= 0);
          std::string walker_name = "h";
          walker_name += std::to_string(h);
          CHECK(m.nodes[static_cast<std::size_t>(walker)].name == walker_name);
          CHECK(parent_of[static_cast<std::size_t>(walker)] == -1);
          CHECK(m.nodes[static_cast<std::size_t>(walker)].translation.empty());
          q[j] = local;
          p[j] = offset;
        } else {
          CHECK(parent_of[static_cast<std::size_t>(node)] ==
                node_of[JointNode(h, r.rig.joint_names[parent])]);
          q[j] = q[parent] * local;
          p[j] = p[parent] + q[parent] * offset;
        }
        const JointPose& solved = r.poses[static_cast<std::size_t>(f)][h * joints + j];
        // The node's frame: the solved turn from rest times the joint's rest rotation.
        const glm::quat frame =
            oriented ? solved.rotation_ws * r.rig.rest_rotations[j] : solved.rotation_ws;
        worst_position =
            std::max(worst_position, static_cast<double>(glm::length(p[j] - solved.position_ws)));
        worst_angle = std::max(worst_angle, Angle(q[j], frame));
      }
      // The skin: a body vertex at a joint's rest position, bound to its parent, lands on the
      // solved joint through the parent node and its inverse bind matrix.
      const tinygltf::Skin& skin = m.skins[h];
      for (std::size_t j = 1; j < joints; ++j) {
        const std::uint32_t parent = r.rig.joints[j].parent;
        const float* ib = Element(m, skin.inverseBindMatrices, parent, 16);
        const glm::mat4 inverse_bind(ib[0], ib[1], ib[2], ib[3], ib[4], ib[5], ib[6], ib[7], ib[8],
                                     ib[9], ib[10], ib[11], ib[12], ib[13], ib[14], ib[15]);
        const glm::vec4 bound = inverse_bind * glm::vec4(rest[j], 1.0f);
        const glm::vec3 skinned = p[parent] + q[parent] * glm::vec3(bound);
        const JointPose& solved = r.poses[static_cast<std::size_t>(f)][h * joints + j];
        worst_skin =
            std::max(worst_skin, static_cast<double>(glm::length(skinned - solved.position_ws)));
      }
    }
  }
  CHECK(worst_skin <= 1e-4);
  std::printf(
      "glb round trip: %zu humanoids, %d frames, %zu bytes: worst position %.3g m, "
      "rotation %.3g rad, skin %.3g m\n",
      kHumanoids, kFrames, static_cast<std::size_t>(std::filesystem::file_size(path)),
      worst_position, worst_angle, worst_skin);
  CHECK(worst_position <= 1e-5);
  CHECK(worst_angle <= 1e-5);
}

TEST_CASE("Recordings that cannot be written are refused with a sentence, and no file is left",
          "[gltf]") {
  const Recorded r = SolveCrowd(2, 1);
  CrowdRecording empty(r.rig, &r.course, {1.0f, 1.0f}, 60.0f);
  const std::string path = ScratchPath("refused.glb");
  std::filesystem::remove(path);
  Error e = WriteCrowdGlb(empty, path);
  CHECK(e.code == ErrorCode::kInvalidInput);
  CHECK_THAT(e.message, Catch::Contains("no frame"));
  CHECK_FALSE(std::filesystem::exists(path));

  CrowdRecording recording(r.rig, nullptr, {1.0f, 1.0f}, 60.0f);
  std::vector<JointPose> short_frame(r.poses[0].begin(), r.poses[0].begin() + 5);
  e = recording.AddFrame(short_frame);
  CHECK(e.code == ErrorCode::kInvalidInput);
  CHECK_THAT(e.message, Catch::Contains("fewer than the 44"));
  std::vector<JointPose> bad = r.poses[0];
  bad[30].position_ws.y = std::numeric_limits<float>::quiet_NaN();
  e = recording.AddFrame(bad);
  CHECK(e.code == ErrorCode::kInvalidInput);
  CHECK_THAT(e.message, Catch::Contains("pose 30 is not finite"));
  CHECK(recording.frames() == 0);

  REQUIRE_FALSE(recording.AddFrame(r.poses[0]));
  const std::string nowhere = "/nonexistent/crowdik/crowd.glb";
  e = WriteCrowdGlb(recording, nowhere);
  CHECK(e.code == ErrorCode::kIo);
  CHECK_THAT(e.message, Catch::Contains(nowhere));
  // Without a terrain the file holds the crowd alone: a mesh of each humanoid's own, on the
  // same accessors.
  REQUIRE_FALSE(WriteCrowdGlb(recording, path));
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  REQUIRE(loader.LoadBinaryFromFile(&m, &err, &warn, path));
  REQUIRE(m.meshes.size() == 2);
  CHECK(m.meshes[0].primitives[0].attributes == m.meshes[1].primitives[0].attributes);
}

TEST_CASE("The terrain mesh spans the whole terrain and keeps its risers one cell wide", "[gltf]") {
  const Recorded r = SolveCrowd(1, 1);
  // Stairs too fine for a 257-vertex side (the mesh keeps every 4th sample), on sides that 4
  // does not divide: 1,003 and 403 samples.
  const Terrain stairs = StairsTerrain(10.02f, 4.02f, 0.01f, 2.0f, 6, 0.15f, 0.3f);
  REQUIRE(stairs.samples_x == 1003);
  REQUIRE(stairs.samples_z == 403);
  const std::string path = ScratchPath("stairs.glb");
  REQUIRE_FALSE(WriteCrowdGlb(Record(r, &stairs), path));
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  REQUIRE(loader.LoadBinaryFromFile(&m, &err, &warn, path));
  const auto terrain =
      std::find_if(m.meshes.begin(), m.meshes.end(),
                   [](const tinygltf::Mesh& mesh) { return mesh.name == "terrain"; });
  REQUIRE(terrain != m.meshes.end());
  const int positions = terrain->primitives.at(0).attributes.at("POSITION");
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(positions)];
  const glm::vec3 lo = stairs.origin_ws;
  const glm::vec3 hi = stairs.origin_ws + glm::vec3(static_cast<float>(stairs.samples_x - 1), 0.0f,
                                                    static_cast<float>(stairs.samples_z - 1)) *
                                              stairs.cell;
  CHECK(a.minValues[0] == Approx(lo.x).margin(1e-6));
  CHECK(a.minValues[2] == Approx(lo.z).margin(1e-6));
  CHECK(a.maxValues[0] == Approx(hi.x).margin(1e-6));
  CHECK(a.maxValues[2] == Approx(hi.z).margin(1e-6));
  CHECK(a.maxValues[1] == Approx(0.9).margin(1e-6));
  CHECK(a.count < 300u * 300u);
  // Along the first row (z at the origin), every vertex on the terrain's height at its sample,
  // and no two neighbours of different heights more than a cell apart: each riser is the
  // terrain's own, not a ramp k cells wide.
  std::vector<glm::vec3> row;
  for (std::size_t i = 0; i < a.count; ++i) {
    const float* p = Element(m, positions, i, 3);
    if (p[2] == lo.z) row.emplace_back(p[0], p[1], p[2]);
  }
  REQUIRE(row.size() > 250);
  std::size_t risers = 0;
  for (std::size_t i = 0; i < row.size(); ++i) {
    const auto sample = static_cast<std::size_t>(std::lround((row[i].x - lo.x) / stairs.cell));
    CHECK(row[i].y == stairs.heights[sample]);
    if (i == 0 || std::abs(row[i].y - row[i - 1].y) < 1e-3f) continue;
    ++risers;
    CHECK(row[i].x - row[i - 1].x <= stairs.cell * 1.001f);
  }
  CHECK(risers == 6);
}
