// The swing planner of the walk cycle and of clips (swing.h).
#include "swing.h"

namespace crowdik::walk {

float PlantOnTread(const GroundLine& foot, float along, float heel_back, float toe_ahead,
                   float window) {
  auto clear = [&](float at, float spare) {
    float previous = 0.0f;
    const int samples = static_cast<int>((heel_back + toe_ahead + 2.0f * spare) / 0.01f) + 1;
    for (int k = 0; k < samples; ++k) {
      const float h = foot.Height(at - heel_back - spare + 0.01f * static_cast<float>(k));
      if (k > 0 && !(std::abs(h - previous) <= 0.01f)) return false;
      previous = h;
    }
    return true;
  };
  const int steps = static_cast<int>(std::round(window / 0.01f));
  for (const float spare : {0.03f, 0.02f, 0.01f})
    for (int k = 0; k <= steps; ++k)
      for (const float at :
           {along + 0.01f * static_cast<float>(k), along - 0.01f * static_cast<float>(k)})
        if (clear(at, spare)) return at;
  return along;
}

SwingPlan PlanSwing(const GroundLine& foot, const PathProfile& path, float from, float to,
                    float heel_back, float toe_ahead, float step_height, float scale) {
  SwingPlan plants;
  plants.from = from;
  plants.to = to;
  plants.from_ground = foot.Sole(from - heel_back, from + toe_ahead);
  plants.to_ground = foot.Sole(to - heel_back, to + toe_ahead);
  plants.arc = step_height;
  plants.rise = kSwingRise * scale;
  SwingPlan best;
  float best_speed = 0.0f, best_short = 0.0f;  // the largest move between samples, clearance missed
  for (const SwingTiming& timing : kSwingTimings) {
    SwingPlan plan = plants;
    plan.timing = timing;
    float clear[kSwingSamples + 1] = {};  // the sole height samples 1 .. kSwingSamples-1 need
    for (int k = 1; k < kSwingSamples; ++k) {
      const float before = plan.Along(SwingSample(k - 1)), after = plan.Along(SwingSample(k + 1));
      clear[k] = path.Highest(before - heel_back, after + toe_ahead) + kSwingClearance * scale;
    }
    plan.Envelope(clear);
    float speed = 0.0f, short_by = 0.0f;
    for (int k = 1; k <= kSwingSamples; ++k) {
      const float w = SwingSample(k), v = SwingSample(k - 1);
      speed =
          std::max(speed, std::hypot(plan.Along(w) - plan.Along(v), plan.Sole(w) - plan.Sole(v)));
      if (k < kSwingSamples) short_by = std::max(short_by, clear[k] - plan.Sole(w));
    }
    if (&timing == &kSwingTimings[0] || short_by < best_short - 1e-3f * scale ||
        (short_by <= best_short + 1e-3f * scale && speed < best_speed)) {
      best = plan;
      best_speed = speed;
      best_short = short_by;
    }
  }
  return best;
}

SwingPlan PlanOwnSwing(const GroundLine& foot, const PathProfile& path,
                       const float (&along)[kSwingSamples + 1],
                       const float (&lift)[kSwingSamples + 1], float heel_back, float toe_ahead,
                       float scale) {
  SwingPlan plants;
  plants.own_path = true;
  std::copy(std::begin(along), std::end(along), plants.path);
  plants.from = along[0];
  plants.to = along[kSwingSamples];
  plants.from_ground = foot.Sole(plants.from - heel_back, plants.from + toe_ahead);
  plants.to_ground = foot.Sole(plants.to - heel_back, plants.to + toe_ahead);
  plants.rise = kSwingRise * scale;
  SwingPlan best;
  float best_speed = 0.0f, best_short = 0.0f;
  for (const SwingTiming& timing : kSwingTimings) {
    SwingPlan plan = plants;
    plan.timing = timing;
    // How far above its own lift each inner sample's sole must rise to clear the ground swept
    // between the samples around it, where that ground rises above the plants' line.
    float extra[kSwingSamples + 1] = {};
    for (int k = 1; k < kSwingSamples; ++k) {
      const float before = plan.Along(SwingSample(k - 1)), after = plan.Along(SwingSample(k + 1));
      const float lo = std::min(before, after) - heel_back,
                  hi = std::max(before, after) + toe_ahead;
      const float at = plan.Along(SwingSample(k)), line = plan.Line(at);
      // Never below the ground under the sole itself (a foot leaving the upper tread of a
      // stair down, whose line to the lower one passes under the nosing)...
      const float under = path.Highest(at - heel_back, at + toe_ahead);
      float need = under > line + 1e-3f * scale ? under + kSwingClearance * scale - line : 0.0f;
      // ... and clear of what the ground between the samples around raises above the line.
      const float highest = path.Highest(lo, hi);
      if (highest > std::max(plan.Line(lo), plan.Line(hi)) + 1e-3f * scale)
        need = std::max(need, highest + kSwingClearance * scale - line);
      extra[k] = std::max(need - lift[k], 0.0f);
    }
    RiseEnvelope(extra, 0.0f, 0.0f, plan.rise, plan.envelope);
    float speed = 0.0f, short_by = 0.0f;
    for (int k = 1; k <= kSwingSamples; ++k) {
      const float w = SwingSample(k), v = SwingSample(k - 1);
      speed = std::max(speed, std::hypot(plan.Along(w) - plan.Along(v),
                                         plan.OwnSole(w, lift[k]) - plan.OwnSole(v, lift[k - 1])));
      if (k < kSwingSamples)
        short_by = std::max(
            short_by, extra[k] - std::min(plan.envelope[k], plan.rise * std::min(w, 1.0f - w)));
    }
    if (&timing == &kSwingTimings[0] || short_by < best_short - 1e-3f * scale ||
        (short_by <= best_short + 1e-3f * scale && speed < best_speed)) {
      best = plan;
      best_speed = speed;
      best_short = short_by;
    }
  }
  return best;
}

}  // namespace crowdik::walk
