// Tests of clips played by a crowd (crowdik/clip.h): AnimateClipCrowd on flat ground gives the
// clip's own poses, turned to the walker's heading and scaled, its root from the walker's
// start, at the walker's rate; planted feet stay pinned on the floor with no lift; walkers the
// clip cannot play are flagged; ValidateClip and FindPlants refuse what they promise to; a clip
// recorded in place walks at its speed with its feet still, solved by the CPU reference. Clips:
// the test characters' own (scenes/characters), and edited as they come from elsewhere.
#include "io/clip_test_support.h"

#include <crowdik/crowd.h>
#include <crowdik/humanoid_solver.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

using namespace crowdik;
using namespace crowdik::test;

namespace {

struct Frame {
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
};

Frame Play(const Rig& rig, const Clip& clip, const Terrain& t, const Walker& w, float time) {
  Frame f;
  AnimateClipCrowd(rig, clip, t, {w}, time, 1.0f / 60.0f, f.humanoids, f.locals, f.targets);
  return f;
}

std::vector<JointPose> Pose(const Rig& rig, const Frame& f) {
  std::vector<JointPose> pose(rig.joints.size());
  ForwardKinematics(rig, f.humanoids[0], f.locals, pose);
  return pose;
}

}  // namespace

TEST_CASE("A walker playing a clip on flat ground poses the clip, turned, scaled and moved",
          "[clip]") {
  const std::string motion = GENERATE("walk", "run");
  INFO(motion);
  const Character c = ReadCharacter("stocky");
  const Rig& rig = c.rig;
  const Clip clip = ReadClip(c, "stocky", motion);
  const Terrain plane = PlaneTerrain(30.0f, 6.0f, 0.05f, 0.25f);
  Walker w;
  w.start_xz = {2.0f, 0.3f};
  w.heading = 0.2f;
  const std::uint32_t first = 15;  // the walker starts at this sample
  const std::uint32_t loop = clip.samples - 1;
  w.phase = static_cast<float>(first) / static_cast<float>(loop);
  w.speed = clip.Speed();
  w.scale = 1.1f;
  // The clip's frame to the world's: +z along the heading, turned about y by 90 degrees + it.
  const glm::quat heading =
      glm::angleAxis(0.5f * std::numbers::pi_v<float> + w.heading, glm::vec3(0.0f, 1.0f, 0.0f));
  float worst = 0.0f;
  for (std::uint32_t k = 0; k <= 2 * loop; ++k) {
    const float time = static_cast<float>(k) / clip.rate;
    const Frame f = Play(rig, clip, plane, w, time);
    const Humanoid& h = f.humanoids[0];
    // The root from the walker's start: the clip's own path from sample `first` on (and a
    // loop's travel for each loop passed), turned and scaled.
    const std::uint32_t passed = (first + k) / loop;
    const glm::vec3 path =
        clip.root_positions[(first + k) % loop] - clip.root_positions[first] +
        static_cast<float>(passed) * glm::vec3(clip.Travel().x, 0.0f, clip.Travel().y);
    const glm::vec3 root = heading * (path * w.scale);
    CHECK(h.root_position_ws.x == Approx(w.start_xz.x + root.x).margin(1e-4));
    CHECK(h.root_position_ws.z == Approx(w.start_xz.y + root.z).margin(1e-4));
    CHECK(h.floor_y[0] == Approx(0.25f).margin(1e-6));
    CHECK(h.scale == w.scale);
    const std::uint32_t sample = (first + k) % loop;
    CHECK(h.root_position_ws.y ==
          Approx(0.25f + (clip.root_positions[sample].y - clip.floor_y) * w.scale).margin(1e-4));
    const std::vector<JointPose> pose = Pose(rig, f), expected = ClipPose(rig, clip, sample);
    for (std::size_t j = 0; j < rig.joints.size(); ++j) {
      const glm::vec3 want =
          heading * ((expected[j].position_ws - expected[0].position_ws) * w.scale);
      worst = std::max(worst, glm::length(pose[j].position_ws - pose[0].position_ws - want));
    }
  }
  CHECK(worst < 1e-4f);
}

TEST_CASE(
    "A clip recorded walking along +x plays along each walker's heading, as the same clip along "
    "+z does",
    "[clip]") {
  const Character c = ReadCharacter("tall");
  const Rig& rig = c.rig;
  const Clip along_z = ReadClip(c, "tall", "walk");
  // The same walk turned by 90 degrees about y in the clip's frame: its root travels along +x.
  const glm::quat turn = glm::angleAxis(0.5f * std::numbers::pi_v<float>, glm::vec3(0, 1, 0));
  Clip along_x = along_z;
  for (glm::vec3& p : along_x.root_positions) p = turn * p;
  for (std::uint32_t k = 0; k < along_x.samples; ++k)
    along_x.locals[k * rig.joints.size()] = turn * along_x.locals[k * rig.joints.size()];
  REQUIRE_FALSE(FindPlants(rig, along_x));
  REQUIRE(std::abs(along_x.Travel().y) < 1e-3f * along_x.Travel().x);
  const Terrain plane = PlaneTerrain(30.0f, 30.0f, 0.05f);
  const float heading = GENERATE(-2.5f, -0.7f, 0.0f, 0.4f, 2.0f);
  INFO("heading " << heading);
  Walker w;
  w.start_xz = {15.0f, 15.0f};
  w.heading = heading;
  w.phase = 0.1f;
  w.speed = along_z.Speed();
  w.scale = 1.05f;
  float worst = 0.0f;
  for (int k = 0; k <= 120; k += 4) {
    const float time = static_cast<float>(k) / 60.0f;
    const Frame x = Play(rig, along_x, plane, w, time), z = Play(rig, along_z, plane, w, time);
    const std::vector<JointPose> px = Pose(rig, x), pz = Pose(rig, z);
    for (std::size_t j = 0; j < rig.joints.size(); ++j)
      worst = std::max(worst, glm::length(px[j].position_ws - pz[j].position_ws));
    for (std::size_t l = 0; l < 2; ++l)
      worst = std::max(worst, glm::length(x.targets[l].position_ws - z.targets[l].position_ws));
  }
  CHECK(worst < 1e-3f);
  // Both walk the heading: +x turned by it about y.
  const Frame end = Play(rig, along_x, plane, w, 2.0f);
  const glm::vec2 went(end.humanoids[0].root_position_ws.x - w.start_xz.x,
                       end.humanoids[0].root_position_ws.z - w.start_xz.y);
  CHECK(glm::dot(glm::normalize(went), glm::vec2(std::cos(heading), -std::sin(heading))) > 0.999f);
}

TEST_CASE("A walker's planted feet stay pinned on the floor with no lift", "[clip]") {
  const Character c = ReadCharacter("tall");
  const Rig& rig = c.rig;
  const Clip clip = ReadClip(c, "tall", "walk");
  const Terrain plane = PlaneTerrain(30.0f, 6.0f, 0.05f);
  Walker w;
  w.start_xz = {2.0f, 0.0f};
  w.phase = 0.37f;
  w.speed = 0.8f * clip.Speed();  // slower than recorded: the plants stay pinned all the same
  w.scale = 0.9f;
  std::size_t pinned = 0;
  glm::vec3 previous[2]{};
  bool was_planted[2] = {false, false};
  for (int k = 0; k < 200; ++k) {
    const Frame f = Play(rig, clip, plane, w, static_cast<float>(k) / 60.0f);
    const std::vector<JointPose> pose = Pose(rig, f);
    for (std::uint32_t l = 0; l < 2; ++l) {
      const RigChain& chain = rig.chains[l];
      const HumanoidTarget& t = f.targets[l];
      CHECK(t.weight == 1.0f);
      const glm::quat foot = pose[chain.joint[chain.effector]].rotation_ws;
      // GroundFeet's lift (docs/ALGORITHM.md) of this target.
      const float lift =
          (t.position_ws.y - f.humanoids[0].floor_y[l]) +
          std::min((foot * (chain.heel_ls * w.scale)).y, (foot * (chain.toe_ls * w.scale)).y);
      // Pinned: on the floor to float rounding (a foot the clip lifts by less than grounding's
      // 1 mm at scale 1 is grounded as planted too, where the clip has it).
      const bool planted = std::abs(lift) < 1e-5f;
      CHECK((planted || lift > 0.0f));
      if (planted && was_planted[l]) {
        ++pinned;
        CHECK(glm::length(t.position_ws - previous[l]) < 1e-4f);
        // Where the clip's ankle is: on flat ground the pin is the clip's own foot (a still
        // one), not a mirrored or shifted place.
        const glm::vec3 ankle = pose[chain.joint[chain.effector]].position_ws;
        CHECK(glm::length(glm::vec2(t.position_ws.x - ankle.x, t.position_ws.z - ankle.z)) <
              2e-3f * w.scale);
      }
      was_planted[l] = planted;
      previous[l] = t.position_ws;
    }
    for (std::uint32_t c2 = 2; c2 < rig.chains.size(); ++c2) CHECK(f.targets[c2].weight == 0.0f);
  }
  CHECK(pinned > 150);  // about half of 400 foot-frames
}

TEST_CASE("A walker plays the clip at its speed: whole loops cover the clip's travel", "[clip]") {
  const Character c = ReadCharacter("tall");
  const Clip clip = ReadClip(c, "tall", "run");
  const Terrain plane = PlaneTerrain(60.0f, 6.0f, 0.05f);
  Walker w;
  w.start_xz = {2.0f, 0.0f};
  w.phase = 0.0f;
  w.speed = 1.5f * clip.Speed();
  w.scale = 1.2f;
  // 3 loops at 1.5 times the recorded rate.
  const float time = 3.0f * clip.Duration() / 1.5f;
  const Frame f = Play(c.rig, clip, plane, w, time);
  CHECK(f.humanoids[0].root_position_ws.x - w.start_xz.x ==
        Approx(3.0f * glm::length(clip.Travel()) * w.scale).epsilon(1e-4));
  CHECK(f.humanoids[0].root_position_ws.z == Approx(0.0f).margin(1e-3));
}

TEST_CASE("Walkers a clip cannot play get humanoids the solvers flag INVALID", "[clip]") {
  const Character c = ReadCharacter("tall");
  const Clip clip = ReadClip(c, "tall", "walk");
  Walker w;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<Walker> bad = {[&] {
                                     Walker b = w;
                                     b.speed = nan;
                                     return b;
                                   }(),
                                   [&] {
                                     Walker b = w;
                                     b.scale = 0.0f;
                                     return b;
                                   }(),
                                   [&] {
                                     Walker b = w;
                                     b.speed = 21.0f;
                                     return b;
                                   }(),
                                   [&] {
                                     Walker b = w;
                                     b.start_xz.x = 2e6f;
                                     return b;
                                   }(),
                                   [&] {
                                     Walker b = w;
                                     b.phase = std::numeric_limits<float>::infinity();
                                     return b;
                                   }()};
  Frame f;
  AnimateClipCrowd(c.rig, clip, PlaneTerrain(20.0f, 4.0f, 0.05f), bad, 0.5f, 0.0f, f.humanoids,
                   f.locals, f.targets);
  for (const Humanoid& h : f.humanoids) CHECK(std::isnan(h.root_position_ws.x));
}

TEST_CASE("ValidateClip and FindPlants refuse clips that do not fit or do not walk", "[clip]") {
  const Character c = ReadCharacter("tall");
  const Clip good = ReadClip(c, "tall", "walk");
  const auto refused = [&](Clip clip, const std::string& message) {
    const Error error = FindPlants(c.rig, clip);
    INFO(error.message);
    CHECK(error.code == ErrorCode::kInvalidInput);
    CHECK(error.message.find(message) != std::string::npos);
  };
  Clip one = good;
  one.samples = 1;
  refused(one, "has fewer than 2 samples");
  Clip short_locals = good;
  short_locals.locals.pop_back();
  refused(short_locals, "must have one local per joint and one root position per sample");
  Clip zero_rate = good;
  zero_rate.rate = 0.0f;
  refused(zero_rate, "rate must be finite and above 0");
  Clip stretched = good;
  stretched.locals[3] *= 2.0f;
  refused(stretched, "has a local rotation that is not of unit length");
  Clip far = good;
  far.root_positions[2].x = 2e6f;
  refused(far, "has a root position not finite or beyond 1e6 m");
  // The whole body glides forward 6 m/s faster than the clip walks: no foot is ever still.
  Clip gliding = good;
  for (std::uint32_t k = 0; k < gliding.samples; ++k)
    gliding.root_positions[k].z += 0.1f * static_cast<float>(k);
  refused(gliding, "is never planted");
  Clip again = good;
  CHECK_FALSE(FindPlants(c.rig, again));
  CHECK(again.planted == good.planted);
}

TEST_CASE(
    "Walkers playing a clip recorded in place go at the clip's speed, their planted feet still "
    "and on the ground (CPU reference)",
    "[clip]") {
  const std::string motion = GENERATE("walk", "run");
  INFO(motion);
  const Character c = ReadCharacter("tall");
  const Rig& rig = c.rig;
  const Clip recorded = ReadClip(c, "tall", motion);
  tinygltf::Model m = CharacterModel("tall");
  MakeInPlace(m, motion, rig.joint_names[0]);
  const Clip clip = LoadClip(Glb(m), c, motion);
  REQUIRE(clip.root_motion == RootMotion::kFromPlants);
  const float ground = 0.1f;
  const Terrain plane = PlaneTerrain(40.0f, 8.0f, 0.05f, ground);
  std::vector<Walker> walkers;
  for (int i = 0; i < 4; ++i) {
    Walker w;
    w.start_xz = {2.0f, -1.5f + static_cast<float>(i)};
    w.heading = 0.05f * static_cast<float>(i - 2);
    w.phase = 0.29f * static_cast<float>(i);
    w.speed = (0.9f + 0.07f * static_cast<float>(i)) * clip.Speed();  // the crowd's rates
    w.scale = 0.9f + 0.06f * static_cast<float>(i);
    walkers.push_back(w);
  }
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  std::vector<GroundState> states(walkers.size());
  std::vector<JointPose> poses(walkers.size() * joints);
  std::vector<ChainStatus> chain_statuses(walkers.size() * chains);
  std::vector<HumanoidStatus> statuses(walkers.size());
  std::vector<glm::vec3> first_root(walkers.size());
  std::vector<glm::vec2> plant_start(walkers.size() * 2);
  std::vector<char> was_planted(walkers.size() * 2, 0);
  float worst_slide = 0.0f, worst_ground = 0.0f;
  std::size_t planted_frames = 0, flagged = 0;
  const int frames = 240;
  Frame f;
  for (int frame = 0; frame <= frames; ++frame) {
    const float time = static_cast<float>(frame) / 60.0f;
    AnimateClipCrowd(rig, clip, plane, walkers, time, frame == 0 ? 0.0f : 1.0f / 60.0f, f.humanoids,
                     f.locals, f.targets);
    const HumanoidBatch batch{&rig, &plane, f.humanoids, f.locals, f.targets, states};
    REQUIRE_FALSE(cpu::SolveHumanoids(batch, {poses, chain_statuses, statuses}, 1));
    for (std::size_t w = 0; w < walkers.size(); ++w) {
      const Humanoid& h = f.humanoids[w];
      flagged += statuses[w].flags != 0;
      states[w] = statuses[w].state;
      if (frame == 0) first_root[w] = h.root_position_ws;
      std::vector<JointPose> animated(joints);
      ForwardKinematics(rig, h, std::span(f.locals).subspan(w * joints, joints), animated);
      for (std::uint32_t l = 0; l < 2; ++l) {
        const RigChain& chain = rig.chains[l];
        const glm::vec3 target = f.targets[w * chains + l].position_ws;
        const glm::quat foot = animated[chain.joint[chain.effector]].rotation_ws;
        const float lift =
            (target.y - h.floor_y[l]) +
            std::min((foot * (chain.heel_ls * h.scale)).y, (foot * (chain.toe_ls * h.scale)).y);
        const bool planted = std::abs(lift) < 1e-5f;  // pinned: no lift
        const JointPose& solved = poses[w * joints + chain.joint[chain.effector]];
        const glm::vec2 ankle(solved.position_ws.x, solved.position_ws.z);
        const std::size_t i = w * 2 + l;
        if (planted) {
          ++planted_frames;
          if (!was_planted[i]) plant_start[i] = ankle;
          worst_slide = std::max(worst_slide, glm::length(ankle - plant_start[i]));
          const float sole =
              solved.position_ws.y + std::min((solved.rotation_ws * (chain.heel_ls * h.scale)).y,
                                              (solved.rotation_ws * (chain.toe_ls * h.scale)).y);
          worst_ground = std::max(worst_ground, std::abs(sole - ground));
        }
        was_planted[i] = planted;
      }
    }
  }
  INFO(planted_frames << " planted foot-frames: slide at most " << worst_slide
                      << " m a plant, sole at most " << worst_ground << " m off the ground");
  CHECK(flagged == 0);
  CHECK(planted_frames > 2 * walkers.size() * frames / (motion == "walk" ? 3 : 6));
  CHECK(worst_slide <= 0.01f);
  CHECK(worst_ground <= 1e-3f);
  // Each walker goes at its speed, at its scale, as it would on the recorded clip: 4 s at the
  // recorded clip's speed, within 3 %.
  for (std::size_t w = 0; w < walkers.size(); ++w) {
    const glm::vec3 d = f.humanoids[w].root_position_ws - first_root[w];
    const float went = glm::length(glm::vec2(d.x, d.z)) / (static_cast<float>(frames) / 60.0f);
    const float expected = walkers[w].speed / clip.Speed() * recorded.Speed() * walkers[w].scale;
    CHECK(went == Approx(expected).epsilon(0.03));
  }
}
