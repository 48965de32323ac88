// The swing planner of the walk cycle (swing.h).
#include "swing.h"

namespace crowdik::walk {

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

// One leg's foot in one frame of the walk: its target in the animation's frame (on the walk's

}  // namespace crowdik::walk
