// The hosts' error paths: batches, buffers, settings and devices they refuse, with their
// messages, and the humanoid host's chainless rigs.
#include "chain_solver_vk_support.h"

#include <crowdik/crowd.h>
#include <crowdik/humanoid_solver.h>

#include <cstring>
#include <string>
#include <utility>
#include <vector>

TEST_CASE("The humanoid host refuses a humanoid larger than a buffer, and solves chainless rigs",
          "[errors]") {
  // 30 joints in a line, no chains: the rig's buffers fit 700 bytes, one humanoid's output
  // record (layout.h CROWDIK_HUMANOID_RECORD_WORDS: 30 poses of 7 words and a status of 14,
  // 224 words) does not.
  std::string json = R"({"joints": [{"name": "j0", "parent": null, "position": [0, 0, 0]})";
  for (int j = 1; j < 30; ++j)
    json += ", {\"name\": \"j" + std::to_string(j) + "\", \"parent\": \"j" + std::to_string(j - 1) +
            "\", \"position\": [0, " + std::to_string(0.1 * j) + ", 0]}";
  json += R"(], "chains": []})";
  Rig rig;
  REQUIRE_FALSE(LoadRig(json, rig));
  const Terrain terrain;  // one cell
  const std::vector<Humanoid> humanoids(
      3, Humanoid{{0.0f, 1.0f, 0.0f}, 1.0f, glm::quat(1, 0, 0, 0), {0.0f}, 1.0f, 0.0f});
  const std::vector<glm::quat> locals(3 * rig.joints.size(), glm::quat(1, 0, 0, 0));
  const std::vector<GroundState> states(3, GroundState{});
  std::vector<JointPose> poses(3 * rig.joints.size());
  std::vector<HumanoidStatus> statuses(3);
  const HumanoidBatch batch{&rig, &terrain, humanoids, locals, {}, states};
  const HumanoidOutput output{poses, {}, statuses};
  auto context = MakeContext();
  vk::HumanoidSolverDesc small;
  small.max_buffer_bytes = 700;
  std::unique_ptr<vk::HumanoidSolver> solver;
  Error error = vk::HumanoidSolver::Create(*context, rig, terrain, small, solver);
  REQUIRE(solver);
  error = solver->Solve(batch, output);
  REQUIRE(error);
  CHECK(error.code == ErrorCode::kUnsupported);
  CHECK_THAT(error.message, Catch::Contains("one humanoid needs 896 bytes"));
  // With room, the chainless rig is just forward kinematics, the same on both solvers.
  REQUIRE_FALSE(vk::HumanoidSolver::Create(*context, rig, terrain, {}, solver));
  REQUIRE(solver);
  error = solver->Solve(batch, output);
  INFO(error.message);
  REQUIRE_FALSE(error);
  std::vector<JointPose> cpu_poses(poses.size());
  std::vector<HumanoidStatus> cpu_statuses(3);
  REQUIRE_FALSE(cpu::SolveHumanoids(batch, {cpu_poses, {}, cpu_statuses}));
  CHECK(std::memcmp(cpu_poses.data(), poses.data(), poses.size() * sizeof(JointPose)) == 0);
  CHECK(poses[29].position_ws.y == Approx(3.9f));
}

namespace {

// The chains the refusals below start from: 10 chains of 64 joints or more, without features
// or degenerate cases.
RandomChainsDesc LongChainsDesc() {
  RandomChainsDesc desc;
  desc.count = 10;
  desc.min_joints = 64;
  desc.features = false;
  desc.degenerate = false;
  return desc;
}

}  // namespace

TEST_CASE("The host refuses bad batches with a message", "[errors]") {
  auto context = MakeContext();
  const RandomChainsDesc desc = LongChainsDesc();
  ChainSet set = RandomChains(desc);

  SECTION("output sized wrongly") {
    auto solver = MakeSolver(*context);
    Outputs out(set);
    out.poses.pop_back();
    const Error error = solver->Solve(set.Batch(), out.View());
    REQUIRE(error);
    CHECK(error.code == ErrorCode::kInvalidInput);
    CHECK_THAT(error.message, Catch::Contains("output.poses"));
  }
  SECTION("overlapping chains") {
    auto solver = MakeSolver(*context);
    set.chains[3].joint_offset = set.chains[2].joint_offset + 1;
    Outputs out(set);
    const Error error = solver->Solve(set.Batch(), out.View());
    REQUIRE(error);
    CHECK_THAT(error.message, Catch::Contains("chain 3"));
  }
  SECTION("a chain longer than any chain may be refuses the batch, as on the CPU") {
    auto solver = MakeSolver(*context);
    RandomChainsDesc long_desc = desc;
    long_desc.count = 3;
    long_desc.min_joints = long_desc.max_joints = 4;
    ChainSet three = RandomChains(long_desc);
    // Make chain 1 claim 200 joints (more than CROWDIK_MAX_JOINTS).
    const std::uint32_t extra = 200 - three.chains[1].joint_count;
    three.joints.insert(three.joints.begin() + three.chains[2].joint_offset, extra,
                        three.joints[three.chains[1].joint_offset]);
    three.chains[1].joint_count = 200;
    three.chains[2].joint_offset += extra;
    Outputs gpu(three), cpu_out(three);
    const Error error = solver->Solve(three.Batch(), gpu.View());
    REQUIRE(error);
    CHECK_THAT(error.message, Catch::Contains("chain 1 has 200 joints"));
    CHECK(cpu::Solve(three.Batch(), cpu_out.View()).message == error.message);
  }
}

TEST_CASE("The host refuses chains and spans of joint limits larger than a buffer", "[errors]") {
  auto context = MakeContext();
  ChainSet set = RandomChains(LongChainsDesc());

  SECTION("a chain larger than a buffer") {
    vk::ChainSolverDesc solver_desc;
    solver_desc.max_buffer_bytes = 1024;
    auto solver = MakeSolver(*context, solver_desc);
    Outputs out(set);
    const Error error = solver->Solve(set.Batch(), out.View());
    REQUIRE(error);
    CHECK(error.code == ErrorCode::kUnsupported);
    CHECK_THAT(error.message, Catch::Contains("chain 0 has 64 joints"));
  }
  SECTION("a chain whose limits lie further apart than a buffer: named in the message") {
    vk::ChainSolverDesc solver_desc;
    solver_desc.max_buffer_bytes = 4096;  // the chains fit, 100 limits of 68 bytes do not
    auto solver = MakeSolver(*context, solver_desc);
    set.limits.assign(100, JointLimit{});
    Outputs out(set);
    // No joint indexes them: the chunks upload none of the limit array.
    REQUIRE_FALSE(solver->Solve(set.Batch(), out.View()));
    set.joints[set.chains[0].joint_offset].limit = 0;
    set.joints[set.chains[0].joint_offset + 1].limit = 99;
    const Error error = solver->Solve(set.Batch(), out.View());
    REQUIRE(error);
    CHECK(error.code == ErrorCode::kUnsupported);
    CHECK_THAT(error.message, Catch::Contains("chain 0's joints index joint limits further apart "
                                              "than one storage buffer of 4096 bytes"));
  }
}

TEST_CASE("The host refuses settings and devices with a message", "[errors]") {
  auto context = MakeContext();

  SECTION("chain shapes outside what a shaped kernel is built for") {
    for (const auto& [shape, words] :
         {std::pair{vk::ChainShape{1, 0},
                    "shapes[1]: joint_count 1 is outside 2 .. 16 (CROWDIK_MAX_SHAPE_JOINTS)"},
          std::pair{vk::ChainShape{17, 16},
                    "shapes[1]: joint_count 17 is outside 2 .. 16 (CROWDIK_MAX_SHAPE_JOINTS)"},
          std::pair{vk::ChainShape{4, 0},
                    "shapes[1]: effector 0 is outside 1 .. joint_count - 1 (3)"},
          std::pair{vk::ChainShape{4, 4},
                    "shapes[1]: effector 4 is outside 1 .. joint_count - 1 (3)"},
          std::pair{vk::ChainShape{4, 3}, "shapes[1] repeats shapes[0]"}}) {
      vk::ChainSolverDesc solver_desc;
      solver_desc.shapes = {{4, 3}, shape};
      std::unique_ptr<vk::ChainSolver> solver;
      const Error error = vk::ChainSolver::Create(*context, solver_desc, solver);
      REQUIRE_FALSE(solver);
      CHECK(error.code == ErrorCode::kInvalidInput);
      CHECK(error.message == words);
    }
  }
  SECTION("unsupported workgroup size") {
    vk::ChainSolverDesc solver_desc;
    solver_desc.local_size = 0;
    std::unique_ptr<vk::ChainSolver> solver;
    const Error error = vk::ChainSolver::Create(*context, solver_desc, solver);
    REQUIRE_FALSE(solver);
    CHECK(error.code == ErrorCode::kUnsupported);
    CHECK_THAT(error.message, Catch::Contains("local_size 0"));
  }
  SECTION("no such device") {
    vk::ContextDesc context_desc;
    context_desc.device_name = "no-such-device";
    std::unique_ptr<vk::Context> none;
    const Error error = vk::Context::Create(context_desc, none);
    REQUIRE_FALSE(none);
    CHECK(error.code == ErrorCode::kNoDevice);
    CHECK_THAT(error.message, Catch::Contains("no-such-device"));
    CHECK_THAT(error.message, Catch::Contains(context->device().name));
  }
}
