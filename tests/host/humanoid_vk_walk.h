// The walks of the motion tests of the humanoid kernel (humanoid_vk_motion_test.cpp,
// humanoid_vk_characters_test.cpp): a crowd walked over a terrain by both solvers, frame after
// frame, with the motion-quality figures of each measured from the inputs and the output poses
// alone (GLM, crowdik::TerrainHeight for the ground), and the criteria those figures must meet
// (humanoid_vk_walk.cpp).
#pragma once

#include <crowdik/character.h>
#include <crowdik/clip.h>
#include <crowdik/humanoid.h>
#include <crowdik/vk.h>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace crowdik::test {

// The smallest, largest and mean of a figure over a walk.
struct Range {
  double min = 1e9, max = -1e9, sum = 0.0;
  std::size_t count = 0;
  void Add(double v) {
    min = v < min ? v : min;
    max = v > max ? v : max;
    sum += v;
    ++count;
  }
  double Mean() const { return count ? sum / static_cast<double>(count) : 0.0; }
};

// The posture of the legs over a walk, of unflagged humanoids: knee flexion (degrees between
// the thigh and the shank, 0 straight) of a planted leg at mid-stance (its ankle within 5 % of
// the leg's length of the hip along forward), its peak over each swing, at each foot contact
// onto ground 5 cm or more above the take-off (climbing a step) or below it (descending); the
// hip-ankle distance over the leg's length at mid-stance.
struct Posture {
  Range mid_stance_knee, swing_peak_knee, climb_contact_knee, descent_contact_knee,
      mid_stance_extension;
  // Per walker and leg: the peak of the swing under way (-1: in stance, -2: before the first),
  // the ankle's height at its take-off.
  std::vector<double> swing_peak;
  std::vector<float> take_off_y;
};

// Motion-quality figures of one solver over a whole walk.
struct Motion {
  std::size_t planted = 0, tilt_checked = 0, frames = 0, flagged = 0, knee_checks = 0,
              knee_flips = 0;
  std::size_t pelvis_checked = 0, pelvis_limited = 0, pelvis_mismatches = 0;
  double planted_max = 0.0, planted_sum = 0.0;  // |lowest sole point - ground|, planted
  double tilt_max = 0.0, tilt_sum = 0.0;        // sole normal vs ground normal, degrees
  double below_max = 0.0;                       // deepest sole point below ground, any frame
  double knee_min = 1e9;                        // smallest knee offset along forward
  double bone_max = 0.0;                        // relative bone length error
  double move_max = 0.0, move_sum = 0.0;        // joint displacement between frames / scale
  std::size_t move_count = 0, move_joint = 0, move_walker = 0, move_frame = 0;
  double animated_move_max = 0.0;  // the same for the animated pose (AnimatedPose), the IK's input
  std::size_t moves_over_5cm = 0;
  std::size_t unflagged_moves_over_5cm = 0;  // in humanoid-frames not flagged
  double slide_max = 0.0;          // a planted ankle's drift along the ground since the plant began
  std::size_t plants = 0;          // plants begun
  double pelvis_max = 0.0;         // |pelvis offset - expected|, unlimited
  double worst_tilt_ground = 0.0;  // ground tilt at the worst sole tilt
  double worst_tilt_animated = 0.0;                    // the animation's own foot tilt there
  std::string planted_where, below_where, move_where;  // the worst cases, for the report
  std::string slide_where;
  std::size_t over_edge = 0;  // planted soles with a step edge under them
  std::string over_edge_where;
  // Per walker and leg: planted in the frame before, and where its ankle was when planted.
  std::vector<char> was_planted;
  std::vector<glm::vec2> plant_start;
  std::vector<glm::vec3> animated_previous;  // per walker and joint, the frame before's
  Posture posture;
};

// A 10 s walk at 60 fps of `count` walkers at min_speed..max_speed (m/s at scale 1; scales are
// 0.85-1.15) over `t`, solved by both solvers, with the motion measured on each and the two
// compared bit for bit.
struct Walk {
  Motion cpu, gpu;
  std::size_t flagged = 0, mismatched = 0;
  std::size_t flag_counts[8] = {};  // humanoid-frames with each CROWDIK_HUMANOID_* bit (CPU)
  float furthest = 0.0f;
  float fastest = 0.0f;  // the fastest root over the ground between two frames, m/s
};

// `solver` built for `rig` (and set to `t`). With `clip`, the walkers play it
// (AnimateClipCrowd) instead of the walk, `frames` frames.
Walk WalkOver(const Rig& rig, vk::HumanoidSolver& solver, const Terrain& t, float min_speed,
              float max_speed, std::uint32_t count = 64, const Clip* clip = nullptr,
              int frames = 600);

// On the shared solver of the default rig (SharedDefaultSolver): one kernel for every walk, 64
// walkers (test::Scaled: fewer in the sanitizer run).
Walk WalkOver(const Terrain& t, float min_speed, float max_speed);

// Rolling hills, 24 m by 4 m at 2 cm: 12 cm swells 3 m apart along x, 8 cm 2.4 m apart across.
Terrain RollingHills();

// Rough ground along x, 14 m by 4 m at 1 cm, walked from x = 0.5-1.5 m. Ramps: flat to x = 1, up
// at 40 degrees for 1.2 m (1 m high), a 1 m top, down at 40 degrees, flat. Narrow steep stairs:
// 12 treads of 10 cm with risers of 6-10 cm up from x = 1, a 1 m landing, the same stairs down.
Terrain RampsTerrain();
Terrain NarrowStairsTerrain();

// The criteria on both solvers' figures of a walk, and their outputs the same bits on lavapipe.
// A joint moves at most `max_move` times the walker's scale between frames, or, where the
// animation itself moves one further (a clip's swinging foot at its own pace), at most 5 mm (at
// scale 1) more than the animation does.
void RequireMotion(const Walk& walk, double max_move, std::size_t least = 1000);

// The test character `name` (scenes/characters) and one solver built for its rig, shared by the
// tests of host_tests (a kernel build each: 11-35 s under AddressSanitizer), set to `t`.
struct TestCharacter {
  Character character;
  vk::HumanoidSolver* solver;
};
TestCharacter ReadTestCharacter(const std::string& name, const Terrain& t);

}  // namespace crowdik::test
