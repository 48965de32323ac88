// Clips played by a crowd (crowdik/clip.h): the feet's plants found in a clip, and each walker's
// frame of it. Input generation, like the walk (crowd.cpp): deterministic and plausible, not
// part of the solve.
#include <crowdik/clip.h>

#include "parallel.h"
#include "swing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>

namespace crowdik {

namespace {

using namespace walk;

constexpr glm::quat kNoRotation{1.0f, 0.0f, 0.0f, 0.0f};
// Slower than this a clip plays in place: at its recorded rate, whatever a walker's speed.
constexpr float kInPlaceSpeed = 1e-3f;
// Leg lengths: a foot of a clip recorded in place carries the root while its sole is this near
// its floor (StepsFromPlants). A quarter of kPlantHeight: a foot landing or lifting off within
// kPlantHeight still moves over the ground, and counting it makes the root slower than the
// clip's feet go (by 5 % on the test characters' runs).
constexpr float kStandHeight = 0.25f * kPlantHeight;

std::vector<std::uint32_t> LegChains(const Rig& rig) {
  std::vector<std::uint32_t> legs;
  for (std::uint32_t c = 0; c < rig.chains.size(); ++c)
    if (rig.chains[c].role == CROWDIK_ROLE_LEG) legs.push_back(c);
  return legs;
}

bool Finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The pose at sample k, root at its place, at scale 1, in the clip's frame.
void SamplePose(const Rig& rig, const Clip& clip, std::uint32_t k, std::span<JointPose> pose) {
  Humanoid h{};
  h.root_position_ws = clip.root_positions[k];
  h.scale = 1.0f;
  h.root_rotation_ws = kNoRotation;
  const std::size_t joints = rig.joints.size();
  ForwardKinematics(rig, h, std::span(clip.locals).subspan(k * joints, joints), pose);
}

// The lowest point of a foot's sole (heel or toe) below its ankle, turned by the foot's rotation
// and scaled: what GroundFeet's lift adds to the ankle's height (docs/ALGORITHM.md).
float SoleBelowAnkle(const RigChain& chain, glm::quat foot, float scale) {
  return std::min((foot * (chain.heel_ls * scale)).y, (foot * (chain.toe_ls * scale)).y);
}

// The clip's runs of planted samples of one leg, each pinned at its middle sample: sets
// plant_xz for them. `planted` and `ankle` over samples 0 .. m - 1 of a loop of m (the loop's
// end left out), `travel` one loop's root motion.
void PinPlants(const std::vector<std::uint8_t>& planted, const std::vector<glm::vec2>& ankle,
               glm::vec2 travel, std::vector<glm::vec2>& pin) {
  const std::size_t m = ankle.size();
  const auto start = std::find(planted.begin(), planted.end(), 0);
  if (start == planted.end()) {  // planted throughout: one plant, in place
    std::fill(pin.begin(), pin.end(), ankle[m / 2]);
    return;
  }
  // From the first sample after a lifted one, once round the loop: a run that wraps past the
  // loop's end continues in the next loop, one travel further on.
  const std::size_t first = static_cast<std::size_t>(start - planted.begin()) + 1;
  std::vector<std::size_t> run;  // unwrapped indices, first .. first + m - 1
  const auto close_run = [&] {
    if (run.empty()) return;
    const std::size_t mid = run[run.size() / 2];
    const glm::vec2 at = ankle[mid % m] + static_cast<float>(mid / m) * travel;
    for (const std::size_t u : run) pin[u % m] = at - static_cast<float>(u / m) * travel;
    run.clear();
  };
  for (std::size_t u = first; u < first + m; ++u) {
    if (planted[u % m])
      run.push_back(u);
    else
      close_run();
  }
  close_run();
}

// A clip's feet at each of its samples, from its forward kinematics at scale 1 in its frame:
// per leg (the rig's leg chains, in order) the ankle's x and z, the heel's and toe's x and z,
// the lowest sole point's height (heel or toe) and whether that is the toe, and the leg's
// hip-to-ankle length; the clip's floor (the lowest any sole point comes).
struct Feet {
  std::vector<std::vector<glm::vec2>> ankle, heel, toe;
  std::vector<std::vector<float>> sole;
  std::vector<std::vector<std::uint8_t>> on_toe;
  std::vector<float> leg;
  float floor_y = std::numeric_limits<float>::infinity();
};
Feet SampleFeet(const Rig& rig, const Clip& clip, const std::vector<std::uint32_t>& legs) {
  const std::uint32_t n = clip.samples;
  const auto per_leg = [&](auto value) { return std::vector(legs.size(), std::vector(n, value)); };
  Feet f{per_leg(glm::vec2(0.0f)), per_leg(glm::vec2(0.0f)),
         per_leg(glm::vec2(0.0f)), per_leg(0.0f),
         per_leg(std::uint8_t{0}), std::vector<float>(legs.size(), 0.0f)};
  for (std::size_t l = 0; l < legs.size(); ++l) {
    const RigChain& chain = rig.chains[legs[l]];
    for (std::uint32_t k = 1; k <= chain.effector; ++k)
      f.leg[l] += glm::length(rig.joints[chain.joint[k]].offset_ls);
  }
  std::vector<JointPose> pose(rig.joints.size());
  for (std::uint32_t k = 0; k < n; ++k) {
    SamplePose(rig, clip, k, pose);
    for (std::size_t l = 0; l < legs.size(); ++l) {
      const RigChain& chain = rig.chains[legs[l]];
      const JointPose& foot = pose[chain.joint[chain.effector]];
      const glm::vec3 heel = foot.rotation_ws * chain.heel_ls,
                      toe = foot.rotation_ws * chain.toe_ls;
      f.ankle[l][k] = {foot.position_ws.x, foot.position_ws.z};
      f.heel[l][k] = {foot.position_ws.x + heel.x, foot.position_ws.z + heel.z};
      f.toe[l][k] = {foot.position_ws.x + toe.x, foot.position_ws.z + toe.z};
      f.sole[l][k] = foot.position_ws.y + SoleBelowAnkle(chain, foot.rotation_ws, 1.0f);
      f.on_toe[l][k] = toe.y < heel.y;
      f.floor_y = std::min(f.floor_y, f.sole[l][k]);
    }
  }
  return f;
}

// The root's step in x and z over each interval of a clip recorded in place: minus the step of
// the sole point its feet stand on (the lower of heel and toe at the interval's start), so that
// a standing foot stays where it is. A foot stands in an interval where its sole is within
// kStandHeight of its leg's length above the floor at both ends and that point goes back (-z,
// against the clip's facing) or stays; feet standing together are averaged, each weighted by
// how close to the floor it is (a sole at the floor counts fully, one lifting off less and
// less). Intervals where no foot stands (a run's flight) take the steps of the nearest
// intervals before and after where one does, blended linearly across the gap. Empty when no
// foot ever stands.
std::vector<glm::vec2> StepsFromPlants(const Clip& clip, const Feet& f) {
  const std::uint32_t m = clip.samples - 1;
  std::vector<glm::vec2> step(m, glm::vec2(0.0f));
  std::vector<std::uint32_t> known;
  for (std::uint32_t k = 0; k < m; ++k) {
    glm::vec2 sum(0.0f);
    float weight = 0.0f;
    for (std::size_t l = 0; l < f.leg.size(); ++l) {
      const float near = kStandHeight * f.leg[l];
      const float lift = std::max(f.sole[l][k], f.sole[l][k + 1]) - f.floor_y;
      const std::vector<glm::vec2>& point = f.on_toe[l][k] ? f.toe[l] : f.heel[l];
      const glm::vec2 d = point[k + 1] - point[k];
      if (!(lift <= near) || d.y > 0.0f) continue;
      const float w = std::max(1.0f - lift / near, 1e-3f);
      sum += w * d;
      weight += w;
    }
    if (weight > 0.0f) {
      step[k] = -sum / weight;
      known.push_back(k);
    }
  }
  if (known.empty()) return {};
  for (std::size_t g = 0; g < known.size(); ++g) {  // each gap after a known interval
    const std::uint32_t from = known[g], to = known[(g + 1) % known.size()];
    const std::uint32_t gap = (to + m - from) % m;  // intervals from `from` to `to`, round the loop
    for (std::uint32_t u = 1; u < (gap == 0 ? m : gap); ++u)
      step[(from + u) % m] = glm::mix(
          step[from], step[to], static_cast<float>(u) / static_cast<float>(gap == 0 ? m : gap));
  }
  return step;
}

// A clip recorded in place (its root travels less than kInPlaceTravel of its shortest leg's
// length a loop in x and z) gets its root's motion from its plants (StepsFromPlants), added to
// its root path, and root_motion kFromPlants. Left as it is when it walks on its own, when no
// foot stands, or when the steps come to less than that travel too (a clip standing still).
// True when the root was moved.
bool MoveRootFromPlants(Clip& clip, const Feet& f) {
  const float shortest = *std::min_element(f.leg.begin(), f.leg.end());
  if (!(glm::length(clip.Travel()) < kInPlaceTravel * shortest)) return false;
  const std::vector<glm::vec2> step = StepsFromPlants(clip, f);
  glm::vec2 travel(0.0f);
  for (const glm::vec2 s : step) travel += s;
  if (step.empty() || !(glm::length(travel) >= kInPlaceTravel * shortest)) return false;
  glm::vec2 moved(0.0f);
  for (std::uint32_t k = 1; k < clip.samples; ++k) {
    moved += step[k - 1];
    clip.root_positions[k].x += moved.x;
    clip.root_positions[k].z += moved.y;
  }
  clip.root_motion = RootMotion::kFromPlants;
  return true;
}

// One leg's plants (Clip::planted and plant_xz at stride legs.size(), offset l) from its feet,
// or the refusal of a foot never planted or planted throughout while the root moves.
Error PlantLeg(const Rig& rig, const Clip& clip, const Feet& f, std::uint32_t chain_index,
               std::size_t l, std::size_t legs, std::vector<std::uint8_t>& planted,
               std::vector<glm::vec2>& plant_xz) {
  const std::uint32_t n = clip.samples, m = n - 1;  // the loop's end repeats sample 0
  const glm::vec2 travel = clip.Travel();
  const float leg = f.leg[l];
  const std::vector<glm::vec2>& ankle = f.ankle[l];
  // The ankle's speed in x and z by central differences round the loop.
  std::vector<std::uint8_t> down(m);
  for (std::uint32_t k = 0; k < m; ++k) {
    const glm::vec2 before = k == 0 ? ankle[m - 1] - travel : ankle[k - 1];
    const float speed = glm::length(ankle[k + 1] - before) * clip.rate * 0.5f;
    down[k] = f.sole[l][k] - f.floor_y <= kPlantHeight * leg && speed <= kPlantSpeed * leg;
  }
  const std::string foot = "clip '" + clip.name + "': the foot of " + rig.chain_names[chain_index];
  if (std::find(down.begin(), down.end(), 1) == down.end())
    return InvalidInput(
        foot + " is never planted (its sole never within " + std::to_string(kPlantHeight * leg) +
        " m of the clip's floor with its ankle slower than " + std::to_string(kPlantSpeed * leg) +
        " m/s): a crowd's clip must walk, a foot on the floor at a time");
  if (std::find(down.begin(), down.end(), 0) == down.end() &&
      glm::length(travel) > kPlantHeight * leg)
    return InvalidInput(foot + " is planted throughout the clip while its root moves " +
                        std::to_string(glm::length(travel)) +
                        " m a loop: pinned, it would be dragged");
  std::vector<glm::vec2> pin(m);
  PinPlants(down, std::vector<glm::vec2>(ankle.begin(), ankle.begin() + m), travel, pin);
  for (std::uint32_t k = 0; k < n; ++k) {
    planted[k * legs + l] = down[k % m];
    plant_xz[k * legs + l] = k < m ? pin[k] : pin[0] + travel;
  }
  return {};
}

// Where in the clip `loops` loops from its start are: which loop, between which samples.
struct ClipTime {
  float loop;
  std::uint32_t sample;  // between this sample and the next
  float fraction;
};
ClipTime At(const Clip& clip, double loops) {
  const double loop = std::floor(loops);
  const double x = (loops - loop) * static_cast<double>(clip.samples - 1);
  const std::uint32_t i = std::min(static_cast<std::uint32_t>(x), clip.samples - 2);
  return {static_cast<float>(loop), i, static_cast<float>(x - static_cast<double>(i))};
}

glm::vec2 RootXz(const Clip& clip, const ClipTime& t) {
  const glm::vec3 p =
      glm::mix(clip.root_positions[t.sample], clip.root_positions[t.sample + 1], t.fraction);
  return {p.x, p.z};
}

// The clip's locals `at` its time: each joint's rotation blended between the two samples.
void BlendLocals(const Clip& clip, std::size_t joints, const ClipTime& at, glm::quat* locals) {
  const std::uint32_t i = at.sample;
  for (std::size_t j = 0; j < joints; ++j) {
    const glm::quat q0 = clip.locals[i * joints + j];
    glm::quat q1 = clip.locals[(i + 1) * joints + j];
    if (glm::dot(q0, q1) < 0.0f) q1 = -q1;
    locals[j] = glm::normalize(q0 * (1.0f - at.fraction) + q1 * at.fraction);
  }
}

// The clip's travel laid along a walker's path, shortened on steep ground as the walk's stride is
// (StrideOnGrade), the clip playing at its rate: metres of the clip's scaled travel from the
// walker's start to metres along the path. Integrated from the start in steps of kStep (the
// midpoint rule, as the walk's Route), so every frame of a walker sees the same path.
class Warp {
 public:
  explicit Warp(const GroundLine& path, float scale) : path_(path), step_(kStep * scale) {}

  float At(float travel) {
    if (!(travel > 0.0f)) return travel * Factor(0.0f);
    // Beyond kMaxSteps (a walk of kilometres, off any terrain): level ground.
    const float steps = travel / step_;
    const float held = std::min(steps, static_cast<float>(kMaxSteps - 2));
    const auto k = static_cast<std::size_t>(held);
    while (along_.size() < k + 2) {
      const float d = along_.back();
      const float half = d + 0.5f * step_ * Factor(d);
      along_.push_back(d + step_ * Factor(half));
    }
    return along_[k] + (along_[k + 1] - along_[k]) * (held - static_cast<float>(k)) +
           (steps - held) * step_;
  }

 private:
  static constexpr float kStep = 0.02f;  // metres of travel at scale 1
  static constexpr std::size_t kMaxSteps = std::size_t{1} << 16;
  float Factor(float along) const { return StrideOnGrade(GradeAt(path_, along)); }

  const GroundLine& path_;
  float step_;
  std::vector<float> along_{0.0f};
};

// Clip x and z (from the loop's start) to world x and z for one walker: the clip's direction of
// travel (its +z where it travels none) along the walker's heading, through the walker's Warp,
// the clip's left of it onto the character's left, times the scale, the root at the walker's
// start at time 0 (`start`: where the walker starts in the clip), `at` the loop now. `turn`
// turns the clip's +z onto the heading, as the walker's heading turns +x.
struct Placement {
  glm::vec2 start_xz, dir, left;  // the walker's start, heading and left, world x and z
  glm::vec2 forward, side;        // the clip's direction of travel and its left, clip x and z
  glm::vec2 travel, origin;       // one loop's travel; the clip at the walker's start
  float scale, at_loop, turn;
  Warp& warp;

  glm::vec2 ToWorld(glm::vec2 clip_xz) const {
    const glm::vec2 m = (clip_xz + at_loop * travel - origin) * scale;
    return start_xz + dir * warp.At(glm::dot(m, forward)) + left * glm::dot(m, side);
  }
};
Placement Place(const Clip& clip, const Walker& walker, const ClipTime& at, const ClipTime& start,
                Warp& warp) {
  const glm::vec2 travel = clip.Travel();
  // The clip's direction of travel from its +z toward its +x, 0 for a clip in place.
  const float travels = clip.Speed() >= kInPlaceSpeed ? std::atan2(travel.x, travel.y) : 0.0f;
  const float cos_h = std::cos(walker.heading), sin_h = std::sin(walker.heading);
  const glm::vec2 forward =
      travels == 0.0f ? glm::vec2(0.0f, 1.0f) : glm::vec2(std::sin(travels), std::cos(travels));
  return {walker.start_xz,
          {cos_h, -sin_h},
          {-sin_h, -cos_h},
          forward,
          {forward.y, -forward.x},
          travel,
          RootXz(clip, start) + start.loop * travel,
          walker.scale,
          at.loop,
          walker.heading - travels,
          warp};
}

// The clip's samples counted on from the start of the walker's loop now (before it: negative,
// in the loops after: from samples - 1 on), for one leg: planted, its plant, its ankle and lift.
struct Unwrapped {
  const Clip& clip;
  std::size_t legs, leg;
  std::int64_t m;  // samples a loop: the last sample is the next loop's first

  std::size_t Sample(std::int64_t u) const { return static_cast<std::size_t>((u % m + m) % m); }
  float Loops(std::int64_t u) const {
    return static_cast<float>((u - static_cast<std::int64_t>(Sample(u))) / m);
  }
  bool Planted(std::int64_t u) const { return clip.planted[Sample(u) * legs + leg] != 0; }
  // Planted somewhere in the loop (FindPlants refuses a clip where a foot is not).
  bool Plants() const {
    for (std::int64_t u = 0; u < m; ++u)
      if (Planted(u)) return true;
    return false;
  }
  glm::vec2 Plant(std::int64_t u) const {
    return clip.plant_xz[Sample(u) * legs + leg] + Loops(u) * clip.Travel();
  }
  glm::vec2 Root(std::int64_t u) const {
    const glm::vec3 p = clip.root_positions[Sample(u)];
    return glm::vec2(p.x, p.z) + Loops(u) * clip.Travel();
  }
  // Between samples, blended linearly.
  glm::vec2 Ankle(double u) const {
    const auto k = static_cast<std::int64_t>(std::floor(u));
    const auto f = static_cast<float>(u - static_cast<double>(k));
    const auto at = [&](std::int64_t v) {
      return clip.ankle_xz[Sample(v) * legs + leg] + Loops(v) * clip.Travel();
    };
    return glm::mix(at(k), at(k + 1), f);
  }
  float Lift(double u) const {
    const auto k = static_cast<std::int64_t>(std::floor(u));
    const auto f = static_cast<float>(u - static_cast<double>(k));
    return glm::mix(clip.sole_lift[Sample(k) * legs + leg],
                    clip.sole_lift[Sample(k + 1) * legs + leg], f);
  }
};

// How far a plant may move to land on a tread: a quarter of the stride, at most 15 cm (at scale
// 1, as the walk's), so that the legs still reach the plants the clip put within their reach.
constexpr float kTreadWindow = 0.15f;

// One walker's feet this frame, as the walk's footstep planner places them (swing.h): what
// PlaceLeg reads.
struct Footing {
  const Terrain& terrain;
  const Placement& place;
  float window;  // how far a plant may move to land on a tread: a quarter of the stride
};

// Where the plant at world `xz` lands: moved along the walking direction onto a tread.
glm::vec2 OnTread(const Footing& f, glm::vec2 xz, float heel_back, float toe_ahead) {
  const GroundLine line{f.terrain, xz, f.place.dir};
  return xz + f.place.dir * PlantOnTread(line, 0.0f, heel_back, toe_ahead, f.window);
}

// Leg l's target and floor this frame (`at`; `foot`: its rotation in the animated pose): planted,
// on its plant moved onto a tread, on the walk's floor; in swing, from one moved plant to the
// next at the clip's own pace and lift over the ground, clear of the edges between
// (AnimateClipCrowd).
void PlaceLeg(const RigChain& chain, const Unwrapped& clip, const Footing& f, const ClipTime& at,
              float floor_y, glm::quat foot, HumanoidTarget& target, float& foot_floor) {
  const Placement& place = f.place;
  const float s = place.scale;
  const float heel_back = -chain.heel_ls.z * s, toe_ahead = chain.toe_ls.z * s;
  const float below = SoleBelowAnkle(chain, foot, s);
  const auto i = static_cast<std::int64_t>(at.sample);
  target.weight = 1.0f;
  foot_floor = floor_y;
  if (!clip.Plants()) return;  // where the clip has it, as animated
  if (clip.Planted(i) && clip.Planted(i + 1)) {
    const glm::vec2 xz = OnTread(f, place.ToWorld(clip.Plant(i)), heel_back, toe_ahead);
    target.position_ws = glm::vec3(xz.x, floor_y - below, xz.y);
    return;
  }
  // The swing from the last plant to the next: both within a loop of now (FindPlants: every
  // foot is planted somewhere in the loop).
  std::int64_t take_off = i, landing = i + 1;
  while (!clip.Planted(take_off)) --take_off;
  while (!clip.Planted(landing)) ++landing;
  const double span = static_cast<double>(landing - take_off);
  const double now = static_cast<double>(i) + static_cast<double>(at.fraction);
  const auto w = static_cast<float>((now - static_cast<double>(take_off)) / span);
  const glm::vec2 from = OnTread(f, place.ToWorld(clip.Plant(take_off)), heel_back, toe_ahead);
  const glm::vec2 to = OnTread(f, place.ToWorld(clip.Plant(landing)), heel_back, toe_ahead);
  const glm::vec2 dir = place.dir, left = place.left;
  const float stride = glm::dot(to - from, dir);
  // The clip's own swing along the walking direction, scaled to the moved stride (where the
  // clip's ankle hardly moves along it, a smoothstep), and its sole's lift above its floor less
  // the lift it has at the plants, at each sample of the swing.
  const auto ankle = [&](float v) {
    return place.ToWorld(clip.Ankle(static_cast<double>(take_off) + span * static_cast<double>(v)));
  };
  const auto own_lift = [&](float v) {
    const double u = static_cast<double>(take_off) + span * static_cast<double>(v);
    return std::max(clip.Lift(u) - ((1.0f - v) * clip.Lift(static_cast<double>(take_off)) +
                                    v * clip.Lift(static_cast<double>(landing))),
                    0.0f) *
           s;
  };
  const float own_from = glm::dot(ankle(0.0f), dir),
              own_span = glm::dot(ankle(1.0f), dir) - own_from;
  float along[kSwingSamples + 1], lift[kSwingSamples + 1];
  for (int k = 0; k <= kSwingSamples; ++k) {
    const float v = SwingSample(k);
    along[k] = own_span > 0.01f * s ? (glm::dot(ankle(v), dir) - own_from) / own_span * stride
                                    : Smoothstep(v) * stride;
    lift[k] = own_lift(v);
  }
  along[0] = 0.0f;
  along[kSwingSamples] = stride;
  const GroundLine line{f.terrain, from, dir};
  const PathProfile path(line, -heel_back, stride + toe_ahead);
  const SwingPlan plan = PlanOwnSwing(line, path, along, lift, heel_back, toe_ahead, s);
  const float blend = Smoothstep(w);
  // Across the walking direction: from one plant's line to the next's, with the clip's own sway.
  const auto across = [&](float v) { return glm::dot(ankle(v) - from, left); };
  const float sideways = glm::dot(to - from, left) * blend + across(w) -
                         (1.0f - blend) * across(0.0f) - blend * across(1.0f);
  const glm::vec2 xz = from + dir * plan.Along(w) + left * sideways;
  const float sole = plan.OwnSole(w, own_lift(w));
  // What grounding is to add: the plants' deficits below the walk's floor then, blended.
  const auto walk_floor = [&](std::int64_t v) {
    return WalkFloor({f.terrain, place.ToWorld(clip.Root(v)), dir});
  };
  const float deficit_from = plan.from_ground - walk_floor(take_off);
  const float deficit_to = plan.to_ground - walk_floor(landing);
  const float deficit = deficit_from + (deficit_to - deficit_from) * blend;
  const GroundLine here{f.terrain, xz, dir};
  foot_floor = here.Sole(-heel_back, toe_ahead) - deficit;
  target.position_ws = glm::vec3(xz.x, sole - deficit - below, xz.y);
}

// One walker's frame of the clip: its Humanoid, locals and targets (AnimateClipCrowd).
void PlayClip(const Rig& rig, const Clip& clip, const std::vector<std::uint32_t>& legs,
              const Terrain& terrain, const Walker& walker, float time, float dt,
              Humanoid& humanoid, glm::quat* locals, HumanoidTarget* targets) {
  const std::size_t joints = rig.joints.size();
  const float speed = clip.Speed();
  const double rate = speed >= kInPlaceSpeed ? walker.speed / speed : 1.0;
  // In double: a long run's loops keep their fraction (a float at 1e6 loops steps by 1/16).
  const double phase = walker.phase - std::floor(static_cast<double>(walker.phase));
  const double loops = phase + static_cast<double>(time) * rate / clip.Duration();
  if (!std::isfinite(loops) || loops > 1e12) {
    InvalidWalkerFrame(joints, rig.chains.size(), humanoid, locals, targets);
    return;
  }
  const ClipTime at = At(clip, loops);
  BlendLocals(clip, joints, at, locals);
  const GroundLine path{terrain, walker.start_xz,
                        glm::vec2(std::cos(walker.heading), -std::sin(walker.heading))};
  Warp warp(path, walker.scale);
  const Placement place = Place(clip, walker, at, At(clip, phase), warp);
  const glm::vec3 root =
      glm::mix(clip.root_positions[at.sample], clip.root_positions[at.sample + 1], at.fraction);
  const glm::vec2 root_xz = place.ToWorld({root.x, root.z});
  const float floor_y = WalkFloor({terrain, root_xz, place.dir});

  humanoid = Humanoid{};
  humanoid.root_position_ws =
      glm::vec3(root_xz.x, floor_y + (root.y - clip.floor_y) * place.scale, root_xz.y);
  humanoid.scale = place.scale;
  humanoid.root_rotation_ws = glm::angleAxis(0.5f * kPi + place.turn, glm::vec3(0, 1, 0));
  humanoid.ground_weight = 1.0f;
  humanoid.dt = dt;

  JointPose pose[CROWDIK_MAX_RIG_JOINTS];
  ForwardKinematics(rig, humanoid, std::span(locals, joints), std::span(pose, joints));
  for (std::uint32_t c = 0; c < rig.chains.size(); ++c) {
    const RigChain& chain = rig.chains[c];
    targets[c] = {pose[chain.joint[chain.effector]].position_ws, 0.0f, kNoRotation, 0.0f};
  }
  const Footing footing{terrain, place,
                        std::min(0.25f * glm::length(clip.Travel()), kTreadWindow) * place.scale};
  for (std::size_t l = 0; l < legs.size(); ++l) {
    const RigChain& chain = rig.chains[legs[l]];
    const Unwrapped unwrapped{clip, legs.size(), l, static_cast<std::int64_t>(clip.samples - 1)};
    PlaceLeg(chain, unwrapped, footing, at, floor_y, pose[chain.joint[chain.effector]].rotation_ws,
             targets[legs[l]], humanoid.floor_y[legs[l]]);
  }
}

bool ValidClipWalker(const Walker& w) {
  const float values[] = {w.start_xz.x, w.start_xz.y, w.heading, w.phase, w.speed, w.scale};
  for (const float v : values)
    if (!std::isfinite(v)) return false;
  return w.scale > 0.0f && w.scale <= 100.0f && w.speed >= 0.0f && w.speed <= 20.0f &&
         std::abs(w.start_xz.x) <= 1e6f && std::abs(w.start_xz.y) <= 1e6f;
}

}  // namespace

glm::vec2 Clip::Travel() const {
  if (root_positions.empty()) return glm::vec2(0.0f);
  const glm::vec3 d = root_positions.back() - root_positions.front();
  return {d.x, d.z};
}

float Clip::Speed() const {
  return samples >= 2 && rate > 0.0f ? glm::length(Travel()) / Duration() : 0.0f;
}

Error ValidateClip(const Rig& rig, const Clip& clip) {
  if (Error error = ValidateRig(rig)) return error;
  const std::string what = "clip '" + clip.name + "'";
  if (clip.samples < 2) return InvalidInput(what + " has fewer than 2 samples");
  if (!std::isfinite(clip.rate) || !(clip.rate > 0.0f))
    return InvalidInput(what + " rate must be finite and above 0");
  if (clip.locals.size() != std::size_t{clip.samples} * rig.joints.size() ||
      clip.root_positions.size() != clip.samples)
    return InvalidInput(what + " must have one local per joint and one root position per sample");
  for (const glm::quat q : clip.locals)
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(q.w) ||
        !(std::abs(glm::dot(q, q) - 1.0f) <= 1e-3f))
      return InvalidInput(what + " has a local rotation that is not of unit length");
  for (const glm::vec3 p : clip.root_positions)
    if (!Finite(p) || std::abs(p.x) > 1e6f || std::abs(p.y) > 1e6f || std::abs(p.z) > 1e6f)
      return InvalidInput(what + " has a root position not finite or beyond 1e6 m");
  return {};
}

Error FindPlants(const Rig& rig, Clip& clip) {
  if (Error error = ValidateClip(rig, clip)) return error;
  const std::vector<std::uint32_t> legs = LegChains(rig);
  if (legs.empty()) return InvalidInput("rig has no leg chain: a clip's plants are its feet's");
  Feet feet = SampleFeet(rig, clip, legs);
  Clip moved = clip;
  if (MoveRootFromPlants(moved, feet)) feet = SampleFeet(rig, moved, legs);
  std::vector<std::uint8_t> planted(std::size_t{moved.samples} * legs.size());
  std::vector<glm::vec2> plant_xz(std::size_t{moved.samples} * legs.size(), glm::vec2(0.0f));
  for (std::size_t l = 0; l < legs.size(); ++l)
    if (Error error = PlantLeg(rig, moved, feet, legs[l], l, legs.size(), planted, plant_xz))
      return error;
  moved.floor_y = feet.floor_y;
  moved.planted = std::move(planted);
  moved.plant_xz = std::move(plant_xz);
  moved.ankle_xz.resize(std::size_t{moved.samples} * legs.size());
  moved.sole_lift.resize(moved.ankle_xz.size());
  for (std::uint32_t k = 0; k < moved.samples; ++k)
    for (std::size_t l = 0; l < legs.size(); ++l) {
      moved.ankle_xz[k * legs.size() + l] = feet.ankle[l][k];
      moved.sole_lift[k * legs.size() + l] = feet.sole[l][k] - feet.floor_y;
    }
  clip = std::move(moved);
  return {};
}

void AnimateClipCrowd(const Rig& rig, const Clip& clip, const Terrain& terrain,
                      const std::vector<Walker>& walkers, float time, float dt,
                      std::vector<Humanoid>& humanoids, std::vector<glm::quat>& locals,
                      std::vector<HumanoidTarget>& targets, unsigned thread_count) {
  // A rig or terrain ValidateCrowdInputs refuses plays no walker, and is read for its sizes only.
  if (ValidateCrowdInputs(rig, terrain)) {
    const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
    humanoids.resize(walkers.size());
    locals.resize(walkers.size() * joints);
    targets.resize(walkers.size() * chains);
    for (std::size_t w = 0; w < walkers.size(); ++w)
      InvalidWalkerFrame(joints, chains, humanoids[w], locals.data() + w * joints,
                         targets.data() + w * chains);
    return;
  }
  const std::vector<std::uint32_t> legs = LegChains(rig);
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  humanoids.resize(walkers.size());
  locals.resize(walkers.size() * joints);
  targets.resize(walkers.size() * chains);
  // A clip whose arrays do not fit the rig (not one FindPlants accepted for it) plays no walker.
  const std::size_t n = clip.samples;
  const bool fits =
      n >= 2 && clip.rate > 0.0f && !legs.empty() && clip.locals.size() == n * joints &&
      clip.root_positions.size() == n && clip.planted.size() == n * legs.size() &&
      clip.plant_xz.size() == n * legs.size() && clip.ankle_xz.size() == n * legs.size() &&
      clip.sole_lift.size() == n * legs.size();
  detail::ParallelFor(walkers.size(), thread_count, [&](std::size_t first, std::size_t count) {
    for (std::size_t w = first; w < first + count; ++w) {
      if (fits && ValidClipWalker(walkers[w]))
        PlayClip(rig, clip, legs, terrain, walkers[w], time, dt, humanoids[w], &locals[w * joints],
                 &targets[w * chains]);
      else
        InvalidWalkerFrame(joints, chains, humanoids[w], &locals[w * joints], &targets[w * chains]);
    }
  });
}

}  // namespace crowdik
