// The humanoid rows' check, and the test that runs every humanoid row on the humanoid kernel.
#include "corpus_humanoids.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>

namespace crowdik::corpus {

namespace {

std::vector<HumanoidRow>& MutableHumanoidRows() {
  static std::vector<HumanoidRow> rows;
  return rows;
}

struct HumanoidResult {
  Error error;
  std::vector<JointPose> poses;
  std::vector<ChainStatus> chains;
  std::vector<HumanoidStatus> statuses;
};

using HumanoidSolve = std::function<Error(HumanoidCase&, const HumanoidOutput&)>;

// Solves a copy of the case (late_edit changes it) into outputs of untouched bytes.
HumanoidResult SolveCase(const HumanoidCase& c, const HumanoidSolve& solve) {
  HumanoidResult r{{},
                   std::vector<JointPose>(c.poses, Untouched<JointPose>()),
                   std::vector<ChainStatus>(c.chain_statuses, Untouched<ChainStatus>()),
                   std::vector<HumanoidStatus>(c.statuses, Untouched<HumanoidStatus>())};
  HumanoidCase copy = c;
  r.error = solve(copy, {r.poses, r.chains, r.statuses});
  return r;
}

// The row's outcome on one solver (`who`), the clean run solved by the same solver.
void CheckOutcome(const HumanoidRow& row, const HumanoidCase& bad, const HumanoidResult& r,
                  const HumanoidSolve& solve, const char* who, Report& report) {
  const Expected& e = row.expected;
  if (e.outcome == Outcome::kRefused) {
    CheckRefusal(e, r.error, who, report);
    if (!AllUntouched(r.poses) || !AllUntouched(r.chains) || !AllUntouched(r.statuses))
      report.Add(who, ": refused, yet wrote outputs");
    return;
  }
  if (r.error) return report.Add(who, ": refused the batch: ", r.error.message);
  const std::size_t joints = bad.joints(), chains = bad.chains();
  for (std::size_t h = 0; h < bad.humanoids.size(); ++h) {
    const bool expect_invalid = std::find(e.items.begin(), e.items.end(), h) != e.items.end();
    const HumanoidStatus& status = r.statuses[h];
    if (((status.flags & CROWDIK_HUMANOID_INVALID) != 0) != expect_invalid) {
      report.Add(who, ": humanoid ", h, " has flags ", status.flags, ", INVALID expected ",
                 expect_invalid);
      continue;
    }
    if (!expect_invalid) {
      bool finite = AllFinite(status);
      for (std::size_t j = 0; j < joints; ++j)
        finite = finite && AllFinite(r.poses[h * joints + j]);
      for (std::size_t k = 0; k < chains; ++k)
        finite = finite && AllFinite(r.chains[h * chains + k]);
      if (!finite) report.Add(who, ": humanoid ", h, ": an output is not finite");
      continue;
    }
    // docs/ALGORITHM.md, "ValidateHumanoid": zero positions, identity rotations, chains
    // INVALID, the ground state passed through.
    if (status.flags != CROWDIK_HUMANOID_INVALID || !SameBits(status.state, bad.states[h]))
      report.Add(who, ": INVALID humanoid ", h, ": flags ", status.flags,
                 ", state not the input state");
    for (std::size_t j = 0; j < joints; ++j)
      if (!SameBits(r.poses[h * joints + j],
                    JointPose{glm::vec3(0.0f), glm::quat(1.0f, 0.0f, 0.0f, 0.0f)}))
        report.Add(who, ": INVALID humanoid ", h, " joint ", j, ": not the zero pose");
    for (std::size_t k = 0; k < chains; ++k)
      if (!SameBits(r.chains[h * chains + k], ChainStatus{0, CROWDIK_STATUS_INVALID, 0.0f}))
        report.Add(who, ": INVALID humanoid ", h, " chain ", k, ": status not {0, INVALID, 0}");
  }
  if (e.outcome != Outcome::kInvalid) return;
  HumanoidCase clean = Without(bad, e.items);
  if (row.reanimate) Animate(clean);
  const HumanoidResult alone = SolveCase(clean, solve);
  if (alone.error) return report.Add(who, ": refused the clean batch: ", alone.error.message);
  for (std::size_t h = 0, kept = 0; h < bad.humanoids.size(); ++h) {
    if (std::find(e.items.begin(), e.items.end(), h) != e.items.end()) continue;
    if (std::memcmp(&r.poses[h * joints], &alone.poses[kept * joints],
                    joints * sizeof(JointPose)) != 0 ||
        std::memcmp(&r.chains[h * chains], &alone.chains[kept * chains],
                    chains * sizeof(ChainStatus)) != 0 ||
        !SameBits(r.statuses[h], alone.statuses[kept]))
      report.Add(who, ": humanoid ", h,
                 " differs from its solve in the batch without the INVALID humanoids");
    ++kept;
  }
}

}  // namespace

std::string CheckHumanoidRow(const HumanoidRow& row, HumanoidKernel* kernel) {
  HumanoidCase bad = BaseHumanoids();
  row.edit(bad);
  if (row.reanimate) Animate(bad);
  Report report;
  const HumanoidSolve on_cpu_solve = [](HumanoidCase& c, const HumanoidOutput& o) {
    return SolveOnCpu(c, o);
  };
  const HumanoidResult on_cpu = SolveCase(bad, on_cpu_solve);
  CheckOutcome(row, bad, on_cpu, on_cpu_solve, "CPU", report);
  // A rig or terrain refused is refused in the validator's own sentence.
  const std::string problem = RigOrTerrainProblem(bad);
  if (!problem.empty() && on_cpu.error.message != problem)
    report.Add("the validators say \"", problem, "\", cpu::SolveHumanoids \"", on_cpu.error.message,
               "\"");
  if (kernel == nullptr) return report.text();
  const HumanoidSolve on_kernel_solve = [kernel](HumanoidCase& c, const HumanoidOutput& o) {
    return SolveOnKernel(*kernel, c, o);
  };
  const HumanoidResult on_kernel = SolveCase(bad, on_kernel_solve);
  CheckOutcome(row, bad, on_kernel, on_kernel_solve, "kernel", report);
  if (on_kernel.error.code != on_cpu.error.code || on_kernel.error.message != on_cpu.error.message)
    report.Add("the kernel says \"", on_kernel.error.message, "\", the CPU \"",
               on_cpu.error.message, "\"");
  if (!SameBits(on_kernel.poses, on_cpu.poses) || !SameBits(on_kernel.chains, on_cpu.chains) ||
      !SameBits(on_kernel.statuses, on_cpu.statuses))
    report.Add("the kernel's outputs differ from the CPU reference's");
  if (!problem.empty()) {
    const Error created = CreateKernelFor(*kernel, bad);
    if (created.code != ErrorCode::kInvalidInput || created.message != problem)
      report.Add("vk::HumanoidSolver::Create says \"", created.message, "\", the validator \"",
                 problem, "\"");
  }
  return report.text();
}

bool AddHumanoidRows(const char* category, std::vector<HumanoidRow> rows) {
  for (HumanoidRow& row : rows) {
    RegisterRow({row.name, category, row.expected.outcome, row.fixme},
                [row] { return CheckHumanoidRow(row, nullptr); });
    MutableHumanoidRows().push_back(std::move(row));
  }
  return true;
}

const std::vector<HumanoidRow>& HumanoidRows() { return MutableHumanoidRows(); }

}  // namespace crowdik::corpus

using namespace crowdik;
using namespace crowdik::corpus;

// Every humanoid, walker, terrain and rig-API row on the humanoid kernel, built once (30-60 s on
// lavapipe), against the CPU reference bit for bit.
TEST_CASE("corpus.kernel.humanoids", "[kernel-humanoids]") {
  HumanoidKernel kernel;
  const Error error = MakeHumanoidKernel(kernel);
  INFO(error.message);
  REQUIRE_FALSE(error);
  REQUIRE(kernel.context->is_lavapipe());  // the corpus asserts bit-identical outputs
  std::size_t ran = 0;
  const std::string failures = RunGroup(
      HumanoidRows(), [&](const HumanoidRow& row) { return CheckHumanoidRow(row, &kernel); }, ran);
  std::printf("humanoid kernel: %zu humanoid, walker, terrain and rig rows\n", ran);
  INFO(failures);
  CHECK(failures.empty());
}
