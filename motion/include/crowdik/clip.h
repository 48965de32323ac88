// crowdik/clip.h: animation clips played by a crowd (crowdik::motion): a looping clip of a rig's
// local rotations and its root's path (root motion), the feet's plants found in it from foot
// speed and height, and every walker's frame of it over any terrain, the animated input of the
// humanoid solvers as crowdik/crowd.h's walk makes it. A glTF animation becomes a Clip with
// crowdik/character.h's LoadGltfClip.
#pragma once

#include <crowdik/crowd.h>
#include <crowdik/error.h>

#include <cstdint>
#include <string>
#include <vector>

namespace crowdik {

// How a clip's root moves in x and z (Clip::root_motion).
enum class RootMotion : std::uint8_t {
  kOwn,         // as recorded: the clip's own root motion, or in place
  kFromPlants,  // recorded in place, made by FindPlants from the feet's plants
};

// One loop of a clip in the rig's own terms, sampled at a fixed rate. The clip's frame is the
// rig's model space where it walks: metres at scale 1, y up, the character facing +z at rest,
// its floor at `floor_y`.
struct Clip {
  std::string name;
  float rate = 60.0f;  // samples per second, > 0
  // Sample k is at k / rate seconds, 0 <= k < samples, samples >= 2. The last one ends the
  // loop: the pose of the first, its root one loop further on (Travel).
  std::uint32_t samples = 0;
  std::vector<glm::quat> locals;          // samples * joints, as HumanoidBatch::locals: relative
                                          // to the rest pose, the root's in the clip's frame
  std::vector<glm::vec3> root_positions;  // samples: the root joint in the clip's frame

  // Found by FindPlants:
  float floor_y = 0.0f;               // the floor the clip walks on: its feet's lowest sole point
  std::vector<std::uint8_t> planted;  // samples * legs (the rig's leg chains, in order): 1 where
                                      // that foot is planted
  std::vector<glm::vec2> plant_xz;    // samples * legs: where a planted foot's ankle stays
                                      // (x, z in the clip's frame, in that sample's loop)
  std::vector<glm::vec2> ankle_xz;    // samples * legs: each ankle's x, z in the clip's frame
  std::vector<float> sole_lift;       // samples * legs: each foot's lowest sole point above
                                      // floor_y (metres at scale 1)
  RootMotion root_motion = RootMotion::kOwn;  // kFromPlants where FindPlants made root_positions'
                                              // x and z; FindPlants leaves kFromPlants as it is

  // Set by LoadGltfClip: the largest turn by which a joint's last sample missed its first, spread
  // over the clip to close the loop (degrees), and that joint's name (empty when none missed).
  float loop_gap_degrees = 0.0f;
  std::string loop_gap_joint;

  float Duration() const { return static_cast<float>(samples - 1) / rate; }
  // How far the root goes in x and z over one loop, and how fast (m/s at scale 1; 0 for a clip
  // of fewer than 2 samples).
  glm::vec2 Travel() const;
  float Speed() const;
};

// No error when the clip fits the rig: samples >= 2, rate finite and > 0, one local per joint
// and sample, one root position per sample, every value finite, positions within 1e6 m, every
// rotation of unit length (within 1e-3). Else kInvalidInput naming the first problem.
Error ValidateClip(const Rig& rig, const Clip& clip);

// The plants of each foot (Clip::floor_y, planted, plant_xz, ankle_xz and sole_lift), from the
// clip's own forward kinematics at scale 1: a foot is planted at a sample where its lowest sole
// point (heel or toe, RigChain::heel_ls and toe_ls) is within kPlantHeight of the leg's length
// above the clip's floor (the lowest any sole point comes) and its ankle moves slower than
// kPlantSpeed leg lengths per second in x and z. Each run of planted samples pins its ankle where
// it is at the run's middle sample: a foot that slides in the clip stands still in the crowd. A
// clip recorded in place (its root travels less than kInPlaceTravel of the shortest leg's length a
// loop in x and z: an engine moves such a character) first gets its root's motion from its feet,
// and root_motion kFromPlants: over each sample interval the root steps by minus the step of the
// sole point (the lower of heel and toe) of each foot standing on the floor (its sole within a
// quarter of kPlantHeight of its leg above the floor at both ends of the interval, the point going
// back along -z or staying), feet standing together averaged, weighted by how near the floor each
// is; intervals where no foot stands (a run's flight) blend linearly between the steps around them.
// The standing foot then stands still, the plants are found as above on the moved clip, and the
// clip's speed is its feet's. A clip in place whose feet make less travel than that (a clip
// standing still) stays as it is. kInvalidInput, `clip` left as it was, when ValidateClip refuses
// the clip, the rig has no leg, or a foot is never planted (a clip that does not walk) or planted
// throughout while the root moves (it would be dragged), naming the leg.
inline constexpr float kPlantHeight = 0.04f;
inline constexpr float kPlantSpeed = 0.3f;
inline constexpr float kInPlaceTravel = 0.05f;
Error FindPlants(const Rig& rig, Clip& clip);

// One frame of the walkers playing `clip` at `time` seconds, as AnimateCrowd makes the walk's:
// per walker its Humanoid (dt as given), rig.joints.size() local rotations and rig.chains.size()
// targets. A walker starts at its start_xz at time 0 the clip's `phase` in (the fraction of a
// loop: 0.25 and 1.25 alike), walks its heading (0: along +x) in the direction the clip's root
// travels (a clip that travels along its +x turns by 90 degrees to walk the heading; one in place
// faces its +z), plays the clip `speed / clip.Speed()` times as fast as recorded (Walker::speed:
// m/s at scale 1; a clip slower than 1 mm/s plays in place at its recorded rate) at its scale,
// and moves with the clip's root. The clip's floor is laid on the walk's floor, the mean ground
// around the root (as the walk's root climbs stairs as a ramp). Legs, with the walk's footstep
// planner (the same code): each plant lands where the clip puts it, moved along the walking
// direction by at most a quarter of the clip's stride to the nearest place where the whole sole
// lies on one tread, away from step edges; a planted foot's ankle target stays there, on the
// walk's floor (no lift), and grounding puts it onto the ground; a swing goes from one moved
// plant to the next, along the walking direction at the clip's own pace scaled to the moved
// stride (stride warping), its sole at the clip's own lift above the ground blended from the
// take-off's to the landing's, raised where an edge between needs it to clear it by 2 cm at a
// bounded rise; its floor is the ground under it less the offset grounding is to add, blended
// from the take-off's to the landing's, so that grounding adds that and no more. Arms and the
// spine: where the clip puts their effectors, weight 0. A walker the clip cannot play (a field
// not finite, scale not in (0, 100], speed not in [0, 20] m/s, a start beyond 1e6 m, more than
// 1e12 loops in), and every walker of a clip whose arrays do not fit the rig (not one
// FindPlants accepted for it), gets a humanoid with a NaN root, which the solvers flag INVALID.
// Walker::stride and step_height play no part. Runs on `thread_count` threads (0: all hardware
// threads); the result does not depend on how many. A rig or terrain ValidateCrowdInputs
// (crowdik/crowd.h) refuses, checked first on every call, is read for its sizes only and plays
// no walker: every one gets that NaN root; ValidateCrowdInputs says why.
void AnimateClipCrowd(const Rig& rig, const Clip& clip, const Terrain& terrain,
                      const std::vector<Walker>& walkers, float time, float dt,
                      std::vector<Humanoid>& humanoids, std::vector<glm::quat>& locals,
                      std::vector<HumanoidTarget>& targets, unsigned thread_count = 0);

}  // namespace crowdik
