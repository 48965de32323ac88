// crowdik/chain_solver.h: the CPU reference FABRIK chain solver.
//
// FABRIK: A. Aristidou, J. Lasenby, "FABRIK: A fast, iterative solver for the Inverse
// Kinematics problem", Graphical Models 73(5), 2011. docs/ALGORITHM.md is the step-by-step
// specification that this solver and shaders/chain_solver.comp both implement.
//
// The batch it takes, its check and the limit builders: crowdik/chain.h.
#pragma once

#include <crowdik/chain.h>

#include <cstddef>

namespace crowdik {

// Returns true when chain `index` of the batch is solvable (docs/ALGORITHM.md, "Validate").
// A chain that is not is flagged CROWDIK_STATUS_INVALID and its input pose copied to the output.
// Requires ValidateBatch to have accepted the batch (the chain's joints must exist).
bool ValidateChain(const ChainBatch& batch, std::uint32_t index);

namespace cpu {

// Solves chains [first, first + count) of the batch. Requires ValidateBatch(batch, output) to
// accept the batch (asserted in debug builds).
void SolveChains(const ChainBatch& batch, const ChainOutput& output, std::size_t first,
                 std::size_t count);

// Solves the whole batch on `thread_count` threads (0 = all hardware threads). Returns
// ValidateBatch's error and solves nothing when the batch is malformed.
Error Solve(const ChainBatch& batch, const ChainOutput& output, unsigned thread_count = 1);

}  // namespace cpu

}  // namespace crowdik
