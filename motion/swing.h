// The swing of a foot, for the walk cycle (crowd.cpp) and for clips (clip.cpp) alike: where a
// plant lands on the terrain, the ground along the foot's path, and the planned height of its
// sole from one plant to the next, clear of every step between; and the animation's floor under
// a root. Internal to crowdik::motion.
#pragma once

#include <crowdik/humanoid.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace crowdik::walk {

inline constexpr float kPi = std::numbers::pi_v<float>;

// The ground along a line on the terrain, `lateral` beside the one from `origin` along `dir`
// (a walker's path, or one of its feet's), sampled with the solvers' own TerrainHeight.
struct GroundLine {
  const Terrain& terrain;
  glm::vec2 origin, dir, lateral{0.0f};

  float Height(float along) const {
    const glm::vec2 xz = origin + dir * along + lateral;
    bool outside = false;
    return TerrainHeight(terrain, xz.x, xz.y, outside);
  }
  // The ground a level sole from `heel` to `toe` stands on, as grounding samples it.
  float Sole(float heel, float toe) const { return std::max(Height(heel), Height(toe)); }
};

// The animation's floor is the mean terrain height over this window along the walking direction
// around the root, so that the root climbs stairs as a ramp (the walk's and a clip's alike).
// The samples are one centimetre apart, not coarser: with samples 5 cm apart, the 30 cm treads
// of the course make three samples cross a riser in the same frame, a 2.6 cm jump of the mean.
inline constexpr float kFloorHalfWindow = 0.4f;
inline constexpr int kFloorSamplesPerSide = 40;

// The walk's floor (see kFloorHalfWindow) around the line's origin, a root's position.
inline float WalkFloor(const GroundLine& around) {
  float sum = 0.0f;
  for (int k = -kFloorSamplesPerSide; k <= kFloorSamplesPerSide; ++k)
    sum += around.Height(kFloorHalfWindow * static_cast<float>(k) /
                         static_cast<float>(kFloorSamplesPerSide));
  return sum / static_cast<float>(2 * kFloorSamplesPerSide + 1);
}

// How much shorter a stride is on ground of grade g (the walk floor's): 1 / (1 + 1.5 g^2), on a
// 40-degree ramp 49 %, on the course's stairs 73 %, so that both feet stay within the legs'
// reach of the pelvis and a swing covers less path than on level ground (the walk's and a
// clip's alike).
inline float StrideOnGrade(float grade) { return 1.0f / (1.0f + 1.5f * grade * grade); }

// The grade of the walk floor at `along` metres on `path`.
inline float GradeAt(const GroundLine& path, float along) {
  return (path.Height(along + kFloorHalfWindow) - path.Height(along - kFloorHalfWindow)) /
         (2.0f * kFloorHalfWindow);
}

// A walker the animation cannot play, in one frame: a humanoid with a NaN root (the solvers
// flag it INVALID), identity locals, every target at the origin with weight 0.
inline void InvalidWalkerFrame(std::size_t joints, std::size_t chains, Humanoid& humanoid,
                               glm::quat* locals, HumanoidTarget* targets) {
  humanoid = Humanoid{};
  humanoid.root_position_ws = glm::vec3(std::numeric_limits<float>::quiet_NaN());
  std::fill_n(locals, joints, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  std::fill_n(targets, chains,
              HumanoidTarget{glm::vec3(0.0f), 0.0f, glm::quat(1.0f, 0.0f, 0.0f, 0.0f), 0.0f});
}

inline float Smoothstep(float w) { return w * w * (3.0f - 2.0f * w); }

// 0..1 at a speed that ramps up over the first quarter, stays, and ramps down over the last: a
// smooth start and stop whose top speed, 4/3, is below a smoothstep's 3/2.
inline float Glide(float u) {
  constexpr float kRamp = 0.25f, kScale = 1.0f / (2.0f * kRamp * (1.0f - kRamp));
  if (u < kRamp) return u * u * kScale;
  if (u > 1.0f - kRamp) return 1.0f - (1.0f - u) * (1.0f - u) * kScale;
  return (u - 0.5f * kRamp) / (1.0f - kRamp);
}

// The ground along one foot's line with one sample per centimetre between `a` and `b` kept:
// what a swing must clear.
class PathProfile {
 public:
  PathProfile(const GroundLine& foot, float a, float b)
      : foot_(foot), first_(std::floor(std::min(a, b) / kStep) * kStep) {
    samples_.resize(static_cast<std::size_t>(std::ceil((std::max(a, b) - first_) / kStep)) + 1);
    for (std::size_t i = 0; i < samples_.size(); ++i)
      samples_[i] = foot_.Height(first_ + kStep * static_cast<float>(i));
  }

  // The highest ground over [a, b]: its ends and the samples between. It can miss what the
  // ground rises within a centimetre of a crest between two samples: millimetres on a slope,
  // which the swing's clearance covers (a riser's top is flat, and a sample lies on it).
  float Highest(float a, float b) const {
    if (b < a) std::swap(a, b);
    float highest = std::max(foot_.Height(a), foot_.Height(b));
    const float last = kStep * static_cast<float>(samples_.size() - 1);
    const auto lo = static_cast<std::size_t>(std::ceil(std::clamp(a - first_, 0.0f, last) / kStep));
    const auto hi =
        static_cast<std::size_t>(std::floor(std::clamp(b - first_, 0.0f, last) / kStep));
    for (std::size_t i = lo; i <= hi && i < samples_.size(); ++i)
      highest = std::max(highest, samples_[i]);
    return highest;
  }

 private:
  static constexpr float kStep = 0.01f;
  const GroundLine& foot_;
  float first_;  // along the path, metres, of samples_[0]
  std::vector<float> samples_;
};

// Where along a foot's line a plant meant for `along` lands: the nearest place within `window`
// (metres) where no step edge lies under its sole, from 3 cm behind the heel to 3 cm past the
// toe (no rise of more than 1 cm between ground samples 1 cm apart), so that feet land on
// treads, as people place them on stairs; where a tread is too short for that, with 2 cm or
// 1 cm to spare; where none is, at `along`. Slopes have no edges and change nothing.
float PlantOnTread(const GroundLine& foot, float along, float heel_back, float toe_ahead,
                   float window);

// A swing from one plant to the next, planned over the terrain, since the walk knows both
// (grounding cannot: it sees one frame). Along the path the foot glides (Glide), after a
// lift-off lead (it rises before it moves, as up stairs) or before a landing lag (it moves,
// then sets down, as down stairs). Its sole follows a smoothstep from the take-off ground to
// the landing ground plus a sin(pi w) arc of the step height, raised where the ground under
// it, swept between kSwingSamples samples, needs kSwingClearance more: each such sample is an
// obstacle that the sole approaches and leaves at kSwingRise (metres per swing at scale 1), so
// a riser or a platform edge makes the sole rise and fall at a bounded speed, never jump. The
// sole leaves the take-off ground and meets the landing ground at that speed at most (plus the
// arc's). Of the timings in kSwingTimings, the swing takes the one that clears the most, and of
// those the slowest at its fastest: neither lead nor lag on even ground, a lead before a riser
// up, a lag before a riser down.
constexpr int kSwingSamples = 16;
constexpr float kSwingClearance = 0.02f;  // metres at scale 1
constexpr float kSwingRise = 0.8f;        // metres per swing at scale 1
struct SwingTiming {
  float lead, lag;  // of the swing: the foot rises before it moves, sets down after it stops
};
constexpr SwingTiming kSwingTimings[] = {{0.0f, 0.0f},  {0.05f, 0.0f}, {0.1f, 0.0f},
                                         {0.15f, 0.0f}, {0.2f, 0.0f},  {0.0f, 0.05f},
                                         {0.0f, 0.1f},  {0.0f, 0.15f}, {0.0f, 0.2f}};
static_assert(std::ranges::all_of(kSwingTimings, [](SwingTiming t) {
  return t.lead >= 0.0f && t.lag >= 0.0f && t.lead + t.lag < 1.0f;
}));

inline float SwingSample(int k) {
  return static_cast<float>(k) / static_cast<float>(kSwingSamples);
}

// A rise-limited envelope over a swing's samples: at each inner sample the least height that is
// at least `need` there and approaches and leaves every other inner sample's `need` at `rise`
// (per swing); the ends at `first` and `last`.
inline void RiseEnvelope(const float (&need)[kSwingSamples + 1], float first, float last,
                         float rise, float (&envelope)[kSwingSamples + 1]) {
  envelope[0] = first;
  envelope[kSwingSamples] = last;
  for (int k = 1; k < kSwingSamples; ++k) {
    envelope[k] = need[k];
    for (int j = 1; j < kSwingSamples; ++j)
      envelope[k] =
          std::max(envelope[k], need[j] - rise * std::abs(SwingSample(k) - SwingSample(j)));
  }
}

// A table over a swing's samples, read at `w` (0..1), linearly between samples.
inline float AtSample(const float (&table)[kSwingSamples + 1], float w) {
  const float at = std::clamp(w, 0.0f, 1.0f) * static_cast<float>(kSwingSamples);
  const int k = std::min(static_cast<int>(at), kSwingSamples - 1);
  return table[k] + (table[k + 1] - table[k]) * (at - static_cast<float>(k));
}

struct SwingPlan {
  float from = 0.0f, to = 0.0f;  // plants along the path
  SwingTiming timing{0.0f, 0.0f};
  // Where a source of swings has the foot's own path (a clip's swing, PlanOwnSwing): the foot's
  // place along the line at each sample of the source's own time, which the timing's lead and
  // lag retime; otherwise the foot glides from `from` to `to` (the walk's).
  bool own_path = false;
  float path[kSwingSamples + 1] = {};
  float from_ground = 0.0f, to_ground = 0.0f;  // under the sole at the plants
  float arc = 0.0f, rise = 0.0f;
  // The walk's: the least sole height at each sample that approaches and leaves what every
  // sample needs (`clear`) at `rise`, the ends on the ground. An own swing's: how far above its
  // own lift over the plants' line the sole must rise, the ends at 0 (PlanOwnSwing).
  float envelope[kSwingSamples + 1] = {};

  float Along(float w) const {
    const float moving =
        std::clamp((w - timing.lead) / (1.0f - timing.lead - timing.lag), 0.0f, 1.0f);
    if (own_path) return AtSample(path, moving);
    return from + (to - from) * Glide(moving);
  }
  void Envelope(const float (&clear)[kSwingSamples + 1]) {
    RiseEnvelope(clear, from_ground, to_ground, rise, envelope);
  }
  float Sole(float w) const {
    const float base =
        from_ground + (to_ground - from_ground) * Smoothstep(w) + arc * std::sin(kPi * w);
    const float needed = AtSample(envelope, w);
    // Near the ends the sole leaves and meets the ground at `rise` (plus the arc's) at most;
    // where the plants lie further apart in height than that allows, on the straight line
    // between them.
    const float cap = std::max(
        std::min(from_ground + rise * w, to_ground + rise * (1.0f - w)) + arc * std::sin(kPi * w),
        from_ground + (to_ground - from_ground) * w);
    return std::min(std::max(base, needed), cap);
  }

  // The straight line from the take-off's ground to the landing's, `along` the path.
  float Line(float along) const {
    if (!(std::abs(to - from) > 0.0f)) return from_ground;
    return from_ground +
           (to_ground - from_ground) * std::clamp((along - from) / (to - from), 0.0f, 1.0f);
  }
  // An own swing's sole with the source's own lift `lift` (above the plants' line) at `w`:
  // raised by the envelope, which leaves and meets the line at `rise` at most.
  float OwnSole(float w, float lift) const {
    return Line(Along(w)) + lift + std::min(AtSample(envelope, w), rise * std::min(w, 1.0f - w));
  }
};

// The swing from the plant at `from` to the one at `to` (along the foot's path) whose sole
// clears `path` best, then moves slowest: the first of kSwingTimings that does.
SwingPlan PlanSwing(const GroundLine& foot, const PathProfile& path, float from, float to,
                    float heel_back, float toe_ahead, float step_height, float scale);

// A swing whose source has its own path and lift (a clip's): `along` its place on the line at
// each sample of the source's time, from one plant at along[0] to the next at
// along[kSwingSamples], `lift` its sole's own height above the plants' line there. The sole
// keeps that lift above the straight line from the take-off's ground to the landing's (on
// level ground and slopes, the ground itself: the source's swing as it is), clear of the ground
// right under it where that rises above the line; where the ground under the sole between two
// samples rises above that line (a step's nosing, a crest), it is raised to clear it by
// kSwingClearance, leaving and meeting the line at kSwingRise at most. Of kSwingTimings (the
// source's own pace first), the one that clears best, then moves slowest at its fastest, as
// PlanSwing chooses (a lead before a riser up: the foot rises before it moves; a lag before a
// riser down).
SwingPlan PlanOwnSwing(const GroundLine& foot, const PathProfile& path,
                       const float (&along)[kSwingSamples + 1],
                       const float (&lift)[kSwingSamples + 1], float heel_back, float toe_ahead,
                       float scale);

}  // namespace crowdik::walk
