// WriteHumanoidBvh (crowdik/bvh.h): the BVH file, read back by a reader of this test's own
// (hierarchy, offsets, channels in the order given, R = Rz * Rx * Ry in degrees, positions
// absolute as Blender reads them), poses each recorded frame of the humanoid again.
#include "export_test_support.h"

#include <crowdik/bvh.h>

#include <cstdio>
#include <fstream>
#include <glm/gtc/constants.hpp>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

// A BVH joint as read: its name, parent (-1 for the root) and channel names.
struct BvhJoint {
  std::string name;
  int parent = -1;
  glm::vec3 offset{0.0f};
  std::vector<std::string> channels;
};

struct Bvh {
  std::vector<BvhJoint> joints;  // in file order
  std::size_t frames = 0;
  double frame_time = 0.0;
  std::vector<double> values;  // frames * channels
};

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Bvh ReadBvh(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  Bvh b;
  std::string word;
  std::vector<int> stack;  // open joints; -2 for an End Site
  in >> word;
  REQUIRE(word == "HIERARCHY");
  while (in >> word && word != "MOTION") {
    if (word == "ROOT" || word == "JOINT") {
      BvhJoint j;
      in >> j.name;
      for (auto it = stack.rbegin(); it != stack.rend(); ++it)
        if (*it >= 0) {
          j.parent = *it;
          break;
        }
      b.joints.push_back(j);
      stack.push_back(static_cast<int>(b.joints.size() - 1));
    } else if (word == "End") {
      in >> word;  // Site
      stack.push_back(-2);
    } else if (word == "OFFSET") {
      glm::vec3 o;
      in >> o.x >> o.y >> o.z;
      if (stack.back() >= 0) b.joints[static_cast<std::size_t>(stack.back())].offset = o;
    } else if (word == "CHANNELS") {
      int n = 0;
      in >> n;
      for (int k = 0; k < n; ++k) {
        in >> word;
        b.joints[static_cast<std::size_t>(stack.back())].channels.push_back(word);
      }
    } else if (word == "}") {
      stack.pop_back();
    } else {
      REQUIRE((word == "{"));
    }
  }
  REQUIRE(stack.empty());
  in >> word >> b.frames;              // Frames:
  in >> word >> word >> b.frame_time;  // Frame Time:
  double v;
  while (in >> v) b.values.push_back(v);
  return b;
}

}  // namespace

TEST_CASE("A written BVH file, read back, poses every recorded frame of the humanoid again",
          "[bvh]") {
  constexpr int kFrames = 40;
  const Recorded r = SolveCrowd(3, kFrames);
  const CrowdRecording recording = Record(r, nullptr);
  const std::size_t humanoid = 2, joints = r.rig.joints.size();
  const std::string path = ScratchPath("walker.bvh");
  const Error written = WriteHumanoidBvh(recording, humanoid, path);
  INFO(written.message);
  REQUIRE_FALSE(written);
  CHECK_FALSE(std::filesystem::exists(path + ".part"));

  const Bvh b = ReadBvh(path);
  REQUIRE(b.joints.size() == joints);
  REQUIRE(b.frames == kFrames);
  CHECK(b.frame_time == Approx(1.0 / 60.0));
  std::size_t channels = 0;
  std::map<std::string, std::size_t> rig_index;
  for (std::size_t j = 0; j < joints; ++j) rig_index[r.rig.joint_names[j]] = j;
  for (const BvhJoint& j : b.joints) {
    REQUIRE(rig_index.count(j.name) == 1);
    const RigJoint& rj = r.rig.joints[rig_index[j.name]];
    // The same parent as in the rig, and the rest offset at the walker's scale.
    if (j.parent < 0) {
      CHECK(rj.parent == CROWDIK_NO_PARENT);
    } else {
      CHECK(rig_index[b.joints[static_cast<std::size_t>(j.parent)].name] == rj.parent);
      const glm::vec3 rest = rj.offset_ls * r.walkers[humanoid].scale;
      CHECK(glm::length(j.offset - rest) <= 1e-6f);
    }
    channels += j.channels.size();
  }
  REQUIRE(b.values.size() == kFrames * channels);

  double worst_position = 0.0, worst_angle = 0.0;
  const double radians = glm::pi<double>() / 180.0;
  for (std::size_t f = 0; f < kFrames; ++f) {
    const double* v = &b.values[f * channels];
    std::vector<glm::dquat> q(b.joints.size());
    std::vector<glm::dvec3> p(b.joints.size());
    for (std::size_t k = 0; k < b.joints.size(); ++k) {
      const BvhJoint& j = b.joints[k];
      glm::dvec3 t(j.offset);
      glm::dquat local(1.0, 0.0, 0.0, 0.0);
      for (const std::string& c : j.channels) {
        const double value = *v++;
        if (c == "Xposition") t.x = value;
        if (c == "Yposition") t.y = value;
        if (c == "Zposition") t.z = value;
        if (c == "Xrotation") local = local * glm::angleAxis(value * radians, glm::dvec3(1, 0, 0));
        if (c == "Yrotation") local = local * glm::angleAxis(value * radians, glm::dvec3(0, 1, 0));
        if (c == "Zrotation") local = local * glm::angleAxis(value * radians, glm::dvec3(0, 0, 1));
      }
      if (j.parent < 0) {
        q[k] = local;
        p[k] = t;
      } else {
        const auto parent = static_cast<std::size_t>(j.parent);
        q[k] = q[parent] * local;
        p[k] = p[parent] + q[parent] * t;
      }
      const JointPose& solved = recording.Poses(f, humanoid)[rig_index[j.name]];
      worst_position = std::max(worst_position, glm::length(p[k] - glm::dvec3(solved.position_ws)));
      worst_angle = std::max(worst_angle, Angle(glm::quat(q[k]), solved.rotation_ws));
    }
  }
  std::printf("bvh round trip: %zu joints, %d frames: worst position %.3g m, rotation %.3g rad\n",
              joints, kFrames, worst_position, worst_angle);
  CHECK(worst_position <= 1e-5);
  CHECK(worst_angle <= 1e-5);

  // A rig with rest rotations writes the same file: BVH's joints rest in the world's frame.
  Recorded with_rest = r;
  with_rest.rig = OrientedRig();
  const std::string oriented_path = ScratchPath("walker_oriented.bvh");
  REQUIRE_FALSE(WriteHumanoidBvh(Record(with_rest, nullptr), humanoid, oriented_path));
  CHECK(ReadText(oriented_path) == ReadText(path));

  CHECK(WriteHumanoidBvh(recording, 3, path).code == ErrorCode::kInvalidInput);
  CHECK(WriteHumanoidBvh(recording, 0, "/nonexistent/crowdik/walker.bvh").code == ErrorCode::kIo);
}
