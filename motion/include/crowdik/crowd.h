// crowdik/crowd.h: a procedural walk cycle and a crowd generator: the animated input the
// humanoid solvers ground and solve (crowdik/humanoid.h), on a terrain such as the built-in
// ones (crowdik/terrains.h, included). Input generation runs on the CPU only; both solvers
// then get the same frames.
#pragma once

#include <crowdik/error.h>
#include <crowdik/humanoid.h>
#include <crowdik/terrains.h>

#include <cstdint>
#include <vector>

namespace crowdik {

// One walker: where it starts, which way it goes, how it steps.
struct Walker {
  glm::vec2 start_xz{0.0f};
  float heading = 0.0f;       // radians about +y; 0 walks along +x
  float phase = 0.0f;         // 0..1, where in its cycle it is at time 0
  float stride = 1.3f;        // metres covered per cycle (two steps) at scale 1
  float step_height = 0.12f;  // swing foot lift at scale 1 (at least: higher where steps ask)
  float speed = 1.0f;         // m/s at scale 1 on level ground: the cadence is speed / stride,
                              // and strides shorten on steep ground (AnimateCrowd)
  float scale = 1.0f;         // rig scale
};

// A person's width across the shoulders, the default room between walkers (metres between roots,
// at scale 1): adults' shoulder breadth is about 0.36-0.41 m (anthropometric surveys such as
// ANSUR II), and crowd-planning guides allow 0.45 m a person with clothing and arm swing.
inline constexpr float kShoulderWidth = 0.45f;

struct CrowdDesc {
  std::uint32_t count = 10000;
  std::uint64_t seed = 1;
  glm::vec2 area_min{0.5f, -1.5f};  // where walkers start (xz)
  glm::vec2 area_max{2.0f, 1.5f};
  float min_scale = 0.85f, max_scale = 1.15f;
  float min_speed = 0.6f, max_speed = 1.0f;  // at scale 1
  float max_heading = 0.15f;                 // radians either side of +x
  // The least distance between two walkers' roots in x and z, metres (kShoulderWidth: a
  // person's). 0: walkers start anywhere in the area, each on its own heading and speed, and may
  // stand inside each other (the solvers' test batches); > 0: the crowd walks in lanes
  // (MakeCrowd).
  float spacing = 0.0f;
};

// Seeded walkers within the description. Spacing 0: each walker draws its start, heading,
// phase, size and speed alone (a crowd of n is the first n of a crowd of n + 1). Spacing > 0:
// the crowd walks in lanes: one heading for all, drawn within max_heading; lanes along it at
// least `spacing` apart across, as far apart as the count lets them spread over the area; the
// walkers of a lane at least `spacing` apart along it (starts jittered within the slack, inside
// the area, in an order drawn from the seed) and at one ground speed (speed times scale, drawn
// per lane; each walker's scale drawn where its speed stays within the range). Walkers whose
// roots keep to their line at their speed (the built-in walk on level ground; a clip whose root
// goes straight at its mean speed) then keep the spacing for all time; the built-in walk's
// shorter strides on steep ground, or a clip's root sway, can close it. There is no steering:
// walkers never turn or wait for one another. Returns no walkers when ValidateCrowd refuses the
// description.
std::vector<Walker> MakeCrowd(const CrowdDesc& desc);

// No error when MakeCrowd can place the description's walkers: at spacing 0 always; at a
// spacing > 0 when it is finite, the area finite with area_min <= area_max, and the lanes hold
// the count. Else kInvalidInput: the bad field, or one sentence naming the count, the area
// (metres by metres), the spacing and how many walkers the area holds, and what to do.
Error ValidateCrowd(const CrowdDesc& desc);

// Sets desc.area_min and area_max to where walkers start so that the crowd stays on `terrain`
// for `seconds`: far enough from its +x end and its sides for the longest walk the description
// allows (its biggest walker at full speed, drifting sideways at the largest heading), from
// 0.6 m past its -x edge. A walk too long for the terrain leaves the area at that edge and
// some walkers walk off the end (their statuses say OFF_TERRAIN). An area too small for the
// count at the spacing is ValidateCrowd's to refuse.
void FitCrowdArea(const Terrain& terrain, float seconds, CrowdDesc& desc);

// No error when the crowd animators (AnimateCrowd, AnimateClipCrowd) can animate walkers on this
// rig and terrain: ValidateRig and Terrain::Validate accept them and the rig has a leg chain
// (the walk plants feet). Else kInvalidInput: the rig's problem prefixed "rig: " (as the solvers
// say it), the terrain's, or that the rig has no chain or no leg. The animators return nothing:
// call it once for the sentence of a crowd whose every walker came back with a NaN root.
Error ValidateCrowdInputs(const Rig& rig, const Terrain& terrain);

// One frame of input for the walkers at `time` seconds: per walker its Humanoid (dt as given),
// rig.joints.size() local rotations and rig.chains.size() targets (arms and spine: weight 0,
// the animation stands). The vectors are resized to fit. The walk's floor follows the terrain
// smoothly, as a ramp over stairs. Legs: in stance the ankle target lies on that floor, on a
// tread, and grounding puts it onto the ground; in swing it follows a path planned over the
// terrain from this plant to the next, and the foot's floor (Humanoid::floor_y) says so. On
// ground whose grade (rise over run of the walk's floor) is g, strides are 1 / (1 + 1.5 g^2) of
// the walker's: a walker slows down on steep ramps and stairs, at its cadence.
// Runs on `thread_count` threads (0: all hardware threads); the result does not depend on how
// many. A walker the walk
// cannot animate (a field not finite, stride not in (0, 10] m, scale not in (0, 100], speed
// not in [0, 20] m/s, step height not in [0, 2] m, a start beyond 1e6 m) gets a humanoid with
// a NaN root, which the solvers flag INVALID. The rig and the terrain are checked first, on
// every call (a Rig's fields are public): when ValidateCrowdInputs refuses them, nothing of
// them but their sizes is read and every walker gets that NaN root, as a void call's refusal;
// ValidateCrowdInputs says why, and both solvers refuse a rig ValidateRig or a terrain Validate
// refuses in the same sentence.
void AnimateCrowd(const Rig& rig, const Terrain& terrain, const std::vector<Walker>& walkers,
                  float time, float dt, std::vector<Humanoid>& humanoids,
                  std::vector<glm::quat>& locals, std::vector<HumanoidTarget>& targets,
                  unsigned thread_count = 0);

}  // namespace crowdik
