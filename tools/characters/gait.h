// The gaits of the test characters' clips (clips.cpp): a cycle in which each foot is planted
// for kStance of it and swings for the rest, the pelvis rising and falling twice a cycle,
// leaning forward and turning against the legs, the arms swinging against them. Each style's
// constants are compile-time values: the compiler folds the expressions they enter (a cosine
// of the stance among them) to the floats it folds for literals, which keeps the committed
// characters byte for byte what characters_up_to_date expects; a runtime value could round a
// library cosine differently. Angles in degrees, lengths and speeds in metres (a second) for a
// leg of 0.9 m, scaled to the rig's legs.
#pragma once

namespace characters {

// The committed characters' run: both feet off the ground between the plants (flight), the
// pelvis lowest at mid-stance.
struct RunStyle {
  static constexpr float kCycle = 0.65f, kStance = 0.3f, kSpeed = 3.0f;
  static constexpr float kBob = 0.02f;  // positive: lowest at mid-stance
  static constexpr float kLift = 0.22f;
  static constexpr float kKneeStance = 35.0f, kKneeSwing = 75.0f;
  static constexpr float kLean = 7.0f, kPelvisYaw = 6.0f;
  static constexpr float kArmDown = 70.0f, kArmSwing = 30.0f;
  static constexpr float kElbow = 80.0f, kElbowSwing = 15.0f;
  static constexpr float kArmDrift = 0.0f;  // the left upper arm's turn over the loop
};

// The same run whose left arm swings forward by 20 degrees over the loop: it ends that far
// from where it started (as the stock Mixamo run does), while the feet and pelvis loop.
struct DriftingArmRunStyle : RunStyle {
  static constexpr float kArmDrift = 20.0f;
};

// A walk: each foot planted for 60 % of the cycle, both planted twice a cycle for a tenth of
// it (double support), the pelvis highest at mid-stance.
struct WalkStyle {
  static constexpr float kCycle = 1.0f, kStance = 0.6f, kSpeed = 1.0f;
  static constexpr float kBob = -0.03f;  // negative: highest at mid-stance
  static constexpr float kLift = 0.1f;
  static constexpr float kKneeStance = 8.0f, kKneeSwing = 55.0f;
  static constexpr float kLean = 3.0f, kPelvisYaw = 4.0f;
  static constexpr float kArmDown = 75.0f, kArmSwing = 20.0f;
  static constexpr float kElbow = 20.0f, kElbowSwing = 7.5f;
  static constexpr float kArmDrift = 0.0f;
};

}  // namespace characters
