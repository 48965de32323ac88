// crowdik/humanoid_solver.h: the full-body humanoid solve of the CPU reference.
//
// A humanoid is solved per frame in the order of docs/ALGORITHM.md, "Humanoids": animated pose
// (forward kinematics), foot grounding on a heightfield, pelvis drop, legs, spine to the
// sub-base the arms pull, arms, each chain by the chain solver of crowdik/chain_solver.h. The
// kernel shaders/humanoid_solver.comp does the same, operation for operation. The rig, the
// terrain, the batch and the session: crowdik/humanoid.h.
#pragma once

#include <crowdik/chain_solver.h>
#include <crowdik/humanoid.h>

namespace crowdik::cpu {

// Solves every humanoid of the batch on `thread_count` threads (0 = all). Returns
// ValidateHumanoidBatch's error, solving nothing, when the batch is malformed.
Error SolveHumanoids(const HumanoidBatch& batch, const HumanoidOutput& output,
                     unsigned thread_count = 1);

// The session's next frame: SolveHumanoids(session.Batch(frame), output, thread_count), then
// session.Advance(output.statuses). On an error nothing is solved and the session is as it was.
Error SolveHumanoids(HumanoidSession& session, const HumanoidFrame& frame,
                     const HumanoidOutput& output, unsigned thread_count = 1);

}  // namespace crowdik::cpu
