// The chain rows' batch and check, and the test that runs every chain row on the chain kernel.
#include "corpus_chains.h"

#include <crowdik/vk.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/gtc/quaternion.hpp>
#include <memory>
#include <numbers>

namespace crowdik::corpus {

namespace {

constexpr float kDegree = std::numbers::pi_v<float> / 180.0f;

// The three shapes of the clean batch, chain k having shape k % 3; the shaped kernel is built
// for them.
constexpr std::uint32_t kShapes[3][2] = {{4, 3}, {6, 4}, {5, 4}};

std::vector<ChainRow>& MutableChainRows() {
  static std::vector<ChainRow> rows;
  return rows;
}

struct ChainResult {
  Error error;
  std::vector<JointPose> poses;
  std::vector<ChainStatus> statuses;
};

ChainResult SolveCase(const ChainCase& c, const ChainSolve& solve) {
  ChainResult r{{},
                std::vector<JointPose>(c.poses, Untouched<JointPose>()),
                std::vector<ChainStatus>(c.statuses, Untouched<ChainStatus>())};
  r.error = solve(c.set.Batch(), {r.poses, r.statuses});
  return r;
}

// The batch without chains `items` (their joints left out, the others' offsets packed again).
ChainCase Without(const ChainCase& c, const std::vector<std::size_t>& items) {
  ChainCase clean;
  clean.set.limits = c.set.limits;
  for (std::size_t k = 0; k < c.set.chains.size(); ++k) {
    if (std::find(items.begin(), items.end(), k) != items.end()) continue;
    Chain chain = c.set.chains[k];
    const auto first = c.set.joints.begin() + chain.joint_offset;
    chain.joint_offset = static_cast<std::uint32_t>(clean.set.joints.size());
    clean.set.joints.insert(clean.set.joints.end(), first, first + chain.joint_count);
    clean.set.chains.push_back(chain);
  }
  clean.poses = clean.set.joints.size();
  clean.statuses = clean.set.chains.size();
  return clean;
}

// The row's outcome on one solver (`who`), the clean run solved by the same solver.
void CheckOutcome(const Expected& e, const ChainCase& bad, const ChainResult& r,
                  const ChainSolve& solve, const char* who, Report& report) {
  if (e.outcome == Outcome::kRefused) {
    CheckRefusal(e, r.error, who, report);
    if (!AllUntouched(r.poses) || !AllUntouched(r.statuses))
      report.Add(who, ": refused, yet wrote outputs");
    return;
  }
  if (r.error) return report.Add(who, ": refused the batch: ", r.error.message);
  std::vector<bool> referenced(bad.set.joints.size(), false);
  for (std::size_t k = 0; k < bad.set.chains.size(); ++k) {
    const Chain& chain = bad.set.chains[k];
    const ChainStatus& status = r.statuses[k];
    const bool expect_invalid = std::find(e.items.begin(), e.items.end(), k) != e.items.end();
    if (((status.flags & CROWDIK_STATUS_INVALID) != 0) != expect_invalid)
      report.Add(who, ": chain ", k, " has flags ", status.flags, ", INVALID expected ",
                 expect_invalid);
    for (std::uint32_t i = 0; i < chain.joint_count; ++i) {
      const std::size_t j = chain.joint_offset + i;
      referenced[j] = true;
      const Joint& in = bad.set.joints[j];
      const JointPose& out = r.poses[j];
      if (expect_invalid &&
          !(SameBits(out.position_ws, in.position_ws) && SameBits(out.rotation_ws, in.rotation_ws)))
        report.Add(who, ": INVALID chain ", k, " joint ", i, ": output is not the input pose");
      if (!expect_invalid && !AllFinite(out))
        report.Add(who, ": chain ", k, " joint ", i, ": output not finite");
    }
    if (expect_invalid && !SameBits(status, ChainStatus{0, CROWDIK_STATUS_INVALID, 0.0f}))
      report.Add(who, ": INVALID chain ", k, " has status {", status.iterations, ", ", status.flags,
                 ", ", status.distance, "}, not {0, INVALID, 0}");
    if (!expect_invalid && !AllFinite(status))
      report.Add(who, ": chain ", k, ": status not finite");
  }
  for (std::size_t j = 0; j < referenced.size(); ++j)
    if (!referenced[j] && !SameBits(r.poses[j], Untouched<JointPose>()))
      report.Add(who, ": joint ", j, " belongs to no chain, yet its output was written");
  if (e.outcome != Outcome::kInvalid) return;
  const ChainCase clean = Without(bad, e.items);
  const ChainResult alone = SolveCase(clean, solve);
  if (alone.error) return report.Add(who, ": refused the clean batch: ", alone.error.message);
  for (std::size_t k = 0, kept = 0; k < bad.set.chains.size(); ++k) {
    if (std::find(e.items.begin(), e.items.end(), k) != e.items.end()) continue;
    const Chain& with = bad.set.chains[k];
    const Chain& without = clean.set.chains[kept];
    if (!SameBits(r.statuses[k], alone.statuses[kept]) ||
        std::memcmp(&r.poses[with.joint_offset], &alone.poses[without.joint_offset],
                    with.joint_count * sizeof(JointPose)) != 0)
      report.Add(who, ": chain ", k,
                 " differs from its solve in the batch without the INVALID chains");
    ++kept;
  }
}

}  // namespace

ChainCase BaseChains() {
  ChainCase c;
  ChainSet& set = c.set;
  for (std::uint32_t k = 0; k < kChainCount; ++k) {
    const std::uint32_t n = kShapes[k % 3][0];
    Chain chain;  // the defaults of layout.h: a valid chain
    chain.joint_offset = static_cast<std::uint32_t>(set.joints.size());
    chain.joint_count = n;
    chain.effector = kShapes[k % 3][1];
    chain.max_iterations = 32;
    const float fk = static_cast<float>(k);
    const glm::vec3 root(0.7f * fk - 5.0f, 0.1f * fk, 0.3f);
    const std::uint32_t cone = static_cast<std::uint32_t>(set.limits.size());
    set.limits.push_back(
        TwistLimit(ConeLimit({0, 1, 0}, 80.0f * kDegree), -40.0f * kDegree, 40.0f * kDegree));
    set.limits.push_back(HingeLimit({1, 0, 0}, {0, 1, 0}, -20.0f * kDegree, 130.0f * kDegree));
    glm::vec3 p = root;
    float reach = 0.0f;
    for (std::uint32_t i = 0; i < n; ++i) {
      const float fi = static_cast<float>(i);
      const std::uint32_t limit = i < 2 ? cone + i : CROWDIK_NO_LIMIT;
      set.joints.push_back(
          {p, glm::angleAxis(0.2f * fi + 0.05f * fk, glm::vec3(0, 1, 0)), 0.5f, limit});
      const float a = 0.4f * fi + 0.3f * fk;
      const glm::vec3 bone(0.12f * std::cos(a), 0.25f + 0.03f * fi, 0.1f * std::sin(a));
      if (i < chain.effector) reach += glm::length(bone);
      p += bone;
    }
    // Most targets within reach, every fifth far beyond it.
    chain.target_position_ws =
        root + (k % 5 == 4 ? glm::vec3(3.0f * reach, 0.0f, 0.0f)
                           : reach * glm::normalize(glm::vec3(0.4f, 0.6f, 0.3f)) * 0.7f);
    chain.target_rotation_ws = glm::angleAxis(0.3f, glm::vec3(0, 1, 0));
    chain.orientation_weight = k % 4 == 3 ? 0.5f : 0.0f;
    chain.pole_direction_ws = glm::vec3(0.0f, 0.0f, 1.0f);
    chain.pole_weight = k % 2 == 1 ? 0.8f : 0.0f;
    chain.root_parent_rotation_ws = glm::angleAxis(0.1f, glm::vec3(0, 0, 1));
    chain.ik_weight = k % 5 == 2 ? 0.5f : 1.0f;
    set.chains.push_back(chain);
  }
  c.poses = set.joints.size();
  c.statuses = set.chains.size();
  return c;
}

Chain& Subject(ChainCase& c) { return c.set.chains[kSubject]; }
Joint& SubjectJoint(ChainCase& c, std::uint32_t i) {
  return c.set.joints[Subject(c).joint_offset + i];
}
JointLimit& SubjectCone(ChainCase& c) { return c.set.limits[2 * kSubject]; }
JointLimit& SubjectHinge(ChainCase& c) { return c.set.limits[2 * kSubject + 1]; }

void ResizeSubject(ChainCase& c, std::uint32_t joint_count) {
  Chain& s = Subject(c);
  const glm::vec3 root = SubjectJoint(c, 0).position_ws;
  std::vector<Joint> joints;
  for (std::uint32_t i = 0; i < joint_count; ++i) {
    const float a = 0.3f * static_cast<float>(i);
    joints.push_back({root + glm::vec3(0.005f * std::cos(a), 0.02f * static_cast<float>(i),
                                       0.005f * std::sin(a)),
                      glm::quat(1.0f, 0.0f, 0.0f, 0.0f), 0.5f, CROWDIK_NO_LIMIT});
  }
  const auto first = c.set.joints.begin() + s.joint_offset;
  c.set.joints.erase(first, first + s.joint_count);
  c.set.joints.insert(c.set.joints.begin() + s.joint_offset, joints.begin(), joints.end());
  const std::int64_t shift = std::int64_t{joint_count} - s.joint_count;
  for (std::uint32_t k = kSubject + 1; k < c.set.chains.size(); ++k)
    c.set.chains[k].joint_offset = static_cast<std::uint32_t>(c.set.chains[k].joint_offset + shift);
  s.joint_count = joint_count;
  s.effector = joint_count - 1;
  c.poses = c.set.joints.size();
}

std::string CheckChainRow(const ChainRow& row, const ChainSolve* kernel) {
  ChainCase bad = BaseChains();
  row.edit(bad);
  Report report;
  const ChainSolve cpu = [](const ChainBatch& b, const ChainOutput& o) { return cpu::Solve(b, o); };
  const ChainResult on_cpu = SolveCase(bad, cpu);
  CheckOutcome(row.expected, bad, on_cpu, cpu, "CPU", report);
  if (row.expected.outcome == Outcome::kRefused) {
    std::vector<JointPose> poses(bad.poses);
    std::vector<ChainStatus> statuses(bad.statuses);
    const Error validated = ValidateBatch(bad.set.Batch(), {poses, statuses});
    if (validated.message != on_cpu.error.message)
      report.Add("ValidateBatch says \"", validated.message, "\", cpu::Solve \"",
                 on_cpu.error.message, "\"");
  }
  if (kernel == nullptr) return report.text();
  const ChainResult on_kernel = SolveCase(bad, *kernel);
  CheckOutcome(row.expected, bad, on_kernel, *kernel, "kernel", report);
  if (on_kernel.error.code != on_cpu.error.code || on_kernel.error.message != on_cpu.error.message)
    report.Add("the kernel says \"", on_kernel.error.message, "\", the CPU \"",
               on_cpu.error.message, "\"");
  if (!SameBits(on_kernel.poses, on_cpu.poses) || !SameBits(on_kernel.statuses, on_cpu.statuses))
    report.Add("the kernel's outputs differ from the CPU reference's");
  return report.text();
}

bool AddChainRows(const char* category, std::vector<ChainRow> rows) {
  for (ChainRow& row : rows) {
    RegisterRow({row.name, category, row.expected.outcome, row.fixme},
                [row] { return CheckChainRow(row, nullptr); });
    MutableChainRows().push_back(std::move(row));
  }
  return true;
}

const std::vector<ChainRow>& ChainRows() { return MutableChainRows(); }

}  // namespace crowdik::corpus

using namespace crowdik;
using namespace crowdik::corpus;

// Every chain and limit row on the kernel (built once): the generic kernel, and the kernel built
// for the clean batch's three shapes (unrolled loops, its own reads of the inputs), each against
// the CPU reference bit for bit on lavapipe.
TEST_CASE("corpus.kernel.chains", "[kernel-chains]") {
  std::unique_ptr<vk::Context> context;
  Error error = vk::Context::Create({}, context);
  INFO(error.message);
  REQUIRE(context);
  REQUIRE(context->is_lavapipe());  // the corpus asserts bit-identical outputs
  vk::ChainSolverDesc shaped;
  for (const auto& shape : kShapes) shaped.shapes.push_back({shape[0], shape[1]});
  shaped.poison_outputs = true;  // an output the kernel forgot reads NaN, not a stale value
  vk::ChainSolverDesc generic;
  generic.poison_outputs = true;
  for (const auto& [name, desc] :
       {std::pair{"generic kernel", generic}, std::pair{"shaped kernel", shaped}}) {
    std::unique_ptr<vk::ChainSolver> solver;
    error = vk::ChainSolver::Create(*context, desc, solver);
    INFO(error.message);
    REQUIRE(solver);
    const ChainSolve kernel = [&solver](const ChainBatch& b, const ChainOutput& o) {
      return solver->Solve(b, o);
    };
    std::size_t ran = 0;
    const std::string failures = RunGroup(
        ChainRows(), [&](const ChainRow& row) { return CheckChainRow(row, &kernel); }, ran);
    std::printf("%s: %zu chain and limit rows\n", name, ran);
    INFO(name << ":\n" << failures);
    CHECK(failures.empty());
  }
}
