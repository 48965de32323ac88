// WriteHumanoidBvh (crowdik/bvh.h): the BVH file, read back by a reader of this test's own
// (hierarchy, offsets, channels in the order given, R = Rz * Rx * Ry in degrees, positions
// absolute as Blender reads them), poses each recorded frame of the humanoid again. The hidden
// case "[.bvh-file]" poses a file a run wrote for tests/cli/bvh_readers.sh, which compares it
// with three.js's and assimp's readings.
#include "export_test_support.h"

#include <crowdik/bvh.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <glm/gtc/constants.hpp>
#include <map>
#include <set>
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

// The world poses of frame `frame` of the file, one per joint in file order: each joint's
// OFFSET, replaced by its position channels where it has them (as Blender and assimp read them),
// turned by its rotation channels in their order, under its parent.
void PoseBvh(const Bvh& b, std::size_t frame, std::vector<glm::dvec3>& positions,
             std::vector<glm::dquat>& rotations) {
  std::size_t channels = 0;
  for (const BvhJoint& j : b.joints) channels += j.channels.size();
  REQUIRE(frame < b.frames);
  REQUIRE(b.values.size() == b.frames * channels);
  const double* v = &b.values[frame * channels];
  const double radians = glm::pi<double>() / 180.0;
  positions.resize(b.joints.size());
  rotations.resize(b.joints.size());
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
      rotations[k] = local;
      positions[k] = t;
    } else {
      const auto parent = static_cast<std::size_t>(j.parent);
      rotations[k] = rotations[parent] * local;
      positions[k] = positions[parent] + rotations[parent] * t;
    }
  }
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
  std::map<std::string, std::size_t> rig_index;
  for (std::size_t j = 0; j < joints; ++j) rig_index[r.rig.joint_names[j]] = j;
  const std::vector<std::string> rotation_channels = {"Zrotation", "Xrotation", "Yrotation"};
  const std::vector<std::string> root_channels = {"Xposition", "Yposition", "Zposition",
                                                  "Zrotation", "Xrotation", "Yrotation"};
  for (const BvhJoint& j : b.joints) {
    REQUIRE(rig_index.count(j.name) == 1);
    const RigJoint& rj = r.rig.joints[rig_index[j.name]];
    // The same parent as in the rig, and the rest offset at the walker's scale; positions on
    // the root only.
    if (j.parent < 0) {
      CHECK(rj.parent == CROWDIK_NO_PARENT);
      CHECK(j.offset == glm::vec3(0.0f));
      CHECK(j.channels == root_channels);
    } else {
      CHECK(rig_index[b.joints[static_cast<std::size_t>(j.parent)].name] == rj.parent);
      const glm::vec3 rest = rj.offset_ls * r.walkers[humanoid].scale;
      CHECK(glm::length(j.offset - rest) <= 1e-6f);
      CHECK(j.channels == rotation_channels);
    }
  }

  double worst_position = 0.0, worst_angle = 0.0;
  std::vector<glm::dvec3> p;
  std::vector<glm::dquat> q;
  for (std::size_t f = 0; f < kFrames; ++f) {
    PoseBvh(b, f, p, q);
    for (std::size_t k = 0; k < b.joints.size(); ++k) {
      const JointPose& solved = recording.Poses(f, humanoid)[rig_index[b.joints[k].name]];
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

// Run alone by tests/cli/bvh_readers.sh: the world position of every joint of the BVH file
// CROWDIK_BVH_FILE at every frame, as this test's reader poses it, written to the JSON file
// CROWDIK_BVH_POSES: {"joints": [name, ...], "frames": [[[x, y, z] per joint] per frame]}.
TEST_CASE("A BVH file posed by this test's reader, written out as JSON", "[.bvh-file]") {
  const char* in = std::getenv("CROWDIK_BVH_FILE");
  const char* out = std::getenv("CROWDIK_BVH_POSES");
  REQUIRE(in != nullptr);
  REQUIRE(out != nullptr);
  const Bvh b = ReadBvh(in);
  std::FILE* f = std::fopen(out, "w");
  REQUIRE(f != nullptr);
  std::fprintf(f, "{\"joints\": [");
  for (std::size_t k = 0; k < b.joints.size(); ++k) {
    std::fprintf(f, "%s\"", k ? ", " : "");
    for (const char c : b.joints[k].name) {
      if (c == '"' || c == '\\') std::fputc('\\', f);
      std::fputc(c, f);
    }
    std::fprintf(f, "\"");
  }
  std::fprintf(f, "],\n\"frames\": [");
  std::vector<glm::dvec3> p;
  std::vector<glm::dquat> q;
  for (std::size_t frame = 0; frame < b.frames; ++frame) {
    PoseBvh(b, frame, p, q);
    for (std::size_t k = 0; k < p.size(); ++k)
      std::fprintf(f, "%s[%.17g, %.17g, %.17g]%s",
                   k       ? ", "
                   : frame ? ",\n["
                           : "[",
                   p[k].x, p[k].y, p[k].z, k + 1 < p.size() ? "" : "]");
  }
  std::fprintf(f, "]}\n");
  CHECK(std::fclose(f) == 0);
}

namespace {

// The code points of UTF-8 text (a byte that starts no valid sequence: U+FFFD), for the
// tokenizers below.
std::vector<char32_t> CodePoints(const std::string& text) {
  std::vector<char32_t> out;
  for (std::size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    std::size_t n = b < 0x80           ? 1
                    : (b >> 5) == 0x6  ? 2
                    : (b >> 4) == 0xE  ? 3
                    : (b >> 3) == 0x1E ? 4
                                       : 0;
    if (n == 0 || i + n > text.size()) {
      out.push_back(0xFFFD), ++i;
      continue;
    }
    char32_t c = n == 1 ? b : b & (0xFF >> (n + 1));
    bool ok = true;
    for (std::size_t k = 1; k < n; ++k) {
      const auto cb = static_cast<unsigned char>(text[i + k]);
      ok = ok && (cb & 0xC0) == 0x80;
      c = (c << 6) | (cb & 0x3F);
    }
    out.push_back(ok ? c : 0xFFFD);
    i += ok ? n : 1;
  }
  return out;
}

// White space as the BVH readers split at it: JavaScript's \s (three.js's BVHLoader splits each
// line with /[\s]+/) and Python's str.split() (Blender's importer), listed from their specs.
bool JsOrPythonSpace(char32_t c) {
  static const std::vector<char32_t> kSpaces = {
      0x09,   0x0A,   0x0B,   0x0C,   0x0D,   0x1C,   0x1D,   0x1E,   0x1F,   0x20,
      0x85,   0xA0,   0x1680, 0x2000, 0x2001, 0x2002, 0x2003, 0x2004, 0x2005, 0x2006,
      0x2007, 0x2008, 0x2009, 0x200A, 0x2028, 0x2029, 0x202F, 0x205F, 0x3000, 0xFEFF};
  return std::find(kSpaces.begin(), kSpaces.end(), c) != kSpaces.end();
}

// three.js-style: lines split at \r and \n, each split into tokens at white space.
std::vector<std::vector<std::u32string>> Tokenize(const std::string& text) {
  std::vector<std::vector<std::u32string>> lines(1);
  std::u32string token;
  const auto end_token = [&] {
    if (!token.empty()) lines.back().push_back(token);
    token.clear();
  };
  for (const char32_t c : CodePoints(text)) {
    if (c == '\n' || c == '\r') {
      end_token();
      if (!lines.back().empty()) lines.emplace_back();
    } else if (JsOrPythonSpace(c)) {
      end_token();
    } else {
      token += c;
    }
  }
  end_token();
  return lines;
}

}  // namespace

TEST_CASE("BVH joint names from a file: one word each, unique, the file parses back whole",
          "[bvh][bvh-names]") {
  constexpr int kFrames = 3;
  Recorded r = SolveCrowd(1, kFrames);
  const std::size_t joints = r.rig.joints.size();
  const std::string plain_path = ScratchPath("plain_names.bvh");
  REQUIRE_FALSE(WriteHumanoidBvh(Record(r, nullptr), 0, plain_path));
  const Bvh plain = ReadBvh(plain_path);

  // Names as strangers' files give them.
  const std::vector<std::string> hostile = {
      "Left Arm",
      "Left_Arm",
      "node 1",
      "node 1",
      "",
      "hand\nMOTION\nFrames: 1\nFrame Time: 1\n0 0 0 0 0 0",
      "tab\tname",
      "cr\rname",
      "}",
      "{",
      "End Site",
      "x\x7fy\x1b[2J",
      "nbsp\xc2\xa0x",
      "line\xe2\x80\xa8sep",
      "bom\xef\xbb\xbfx",
      "\xff\xfe",
      "\xe6\x97\xa5\xe6\x9c\xac",  // kept: UTF-8 that is no space
      "joint_4",                   // the name made for the unnamed joint 4
      "CHANNELS 6",
      std::string("nul\0byte", 8),
      "nel\xc2\x85x",
      "em\xe2\x80\x83space"};
  REQUIRE(hostile.size() == joints);
  r.rig.joint_names = hostile;
  const std::vector<std::string> names = BvhJointNames(r.rig);
  REQUIRE(names.size() == joints);
  CHECK(names[0] == "Left_Arm");
  CHECK(names[1] == "Left_Arm_2");
  CHECK(names[2] == "node_1");
  CHECK(names[3] == "node_1_2");
  CHECK(names[4] == "joint_4");
  CHECK(names[5] == "hand_MOTION_Frames:_1_Frame_Time:_1_0_0_0_0_0_0");
  CHECK(names[15] == "__");
  CHECK(names[16] == hostile[16]);
  CHECK(names[17] == "joint_4_2");
  CHECK(names[19] == "nul_byte");
  CHECK(std::set<std::string>(names.begin(), names.end()).size() == joints);

  const std::string path = ScratchPath("hostile_names.bvh");
  const Error written = WriteHumanoidBvh(Record(r, nullptr), 0, path);
  INFO(written.message);
  REQUIRE_FALSE(written);
  const std::string text = ReadText(path);

  // The test's own reader: the same hierarchy, channels and values as with plain names.
  const Bvh b = ReadBvh(path);
  REQUIRE(b.joints.size() == joints);
  std::size_t channels = 0;
  for (std::size_t k = 0; k < joints; ++k) {
    CHECK(std::find(names.begin(), names.end(), b.joints[k].name) != names.end());
    CHECK(b.joints[k].parent == plain.joints[k].parent);
    CHECK(b.joints[k].channels == plain.joints[k].channels);
    channels += b.joints[k].channels.size();
  }
  CHECK(channels == 3 * joints + 3);
  CHECK(b.frames == kFrames);
  CHECK(b.values == plain.values);

  // three.js-style tokens: one MOTION line, each ROOT or JOINT line two tokens, the name one
  // of BvhJointNames.
  std::size_t motion = 0, named = 0;
  for (const auto& line : Tokenize(text)) {
    if (line.empty()) continue;
    motion += line[0] == U"MOTION";
    if (line[0] != U"ROOT" && line[0] != U"JOINT") continue;
    REQUIRE(line.size() == 2);
    const std::vector<char32_t> token(line[1].begin(), line[1].end());
    CHECK(std::any_of(names.begin(), names.end(),
                      [&](const std::string& n) { return CodePoints(n) == token; }));
    ++named;
  }
  CHECK(motion == 1);
  CHECK(named == joints);
  // No control character but the line breaks the writer puts.
  CHECK(std::count_if(text.begin(), text.end(), [](char c) {
          return (static_cast<unsigned char>(c) < 0x20 && c != '\n') || c == '\x7f';
        }) == 0);
}
