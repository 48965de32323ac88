// Chain batches for the corpus: a clean batch of 16 chains, the rows that damage one of them
// (or the batch's structure), and the check of a row on the CPU reference and on the chain
// kernel (vk::ChainSolver).
#pragma once

#include "corpus.h"

#include <crowdik/chain_solver.h>
#include <crowdik/scenarios.h>

#include <functional>
#include <string>
#include <vector>

namespace crowdik::corpus {

// A batch and the sizes of the output spans it is solved into (the batch's own unless a row
// makes them wrong).
struct ChainCase {
  ChainSet set;
  std::size_t poses = 0, statuses = 0;
};

// The clean batch: 16 chains of three shapes (4 joints with the tip as effector, 6 joints with
// effector 4 and a tail, 5 joints), every one with a cone-and-twist limit on its root joint and a
// hinge on the next, poles, orientation targets and partial IK weights mixed in, some targets
// out of reach. Chain kSubject, in the first SIMD group of 8, has all of them; rows damage it.
// Joint rotations turn about y and root frames about z, so that their x is 0 and a row can put
// any value there. Solved clean, no chain is INVALID.
inline constexpr std::uint32_t kChainCount = 16;
inline constexpr std::uint32_t kSubject = 7;
ChainCase BaseChains();

// The subject's chain, its joint i, its two limits (records of its own).
Chain& Subject(ChainCase& c);
Joint& SubjectJoint(ChainCase& c, std::uint32_t i);
JointLimit& SubjectCone(ChainCase& c);   // on joint 0: cone and twist
JointLimit& SubjectHinge(ChainCase& c);  // on joint 1
// Replaces the subject by a chain of `joint_count` joints (bones of 2 cm, no limits, the tip
// as effector), the chains after it moved along the joint array.
void ResizeSubject(ChainCase& c, std::uint32_t joint_count);

struct ChainRow {
  std::string name;
  std::function<void(ChainCase&)> edit;  // applied to BaseChains()
  Expected expected;                     // items are chain indices
  const char* fixme = nullptr;           // RowInfo::fixme
};

// A solver of chain batches: cpu::Solve or a vk::ChainSolver.
using ChainSolve = std::function<Error(const ChainBatch&, const ChainOutput&)>;

// Checks the row on the CPU reference and, with a kernel, on the kernel too, with the CPU's and
// the kernel's outputs compared bit for bit. Returns the report's text (empty: as expected).
std::string CheckChainRow(const ChainRow& row, const ChainSolve* kernel);

// Adds a table's rows (category "chains" or "limits"): each a test case that checks it on the
// CPU reference; the test corpus.kernel.chains runs them all on the kernels.
bool AddChainRows(const char* category, std::vector<ChainRow> rows);
const std::vector<ChainRow>& ChainRows();

}  // namespace crowdik::corpus
