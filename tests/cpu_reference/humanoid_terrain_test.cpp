// Tests of terrain sampling (TerrainHeight, TerrainNormal, Terrain::Validate) against a
// double-precision bilinear reference.
#include "humanoid_test_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>

namespace {

// Independent bilinear height of a terrain, in double: (x, z) clamped to the grid.
double ReferenceHeight(const Terrain& t, double x, double z) {
  const double max_x = t.samples_x - 1.0, max_z = t.samples_z - 1.0;
  const double gx = std::clamp((x - t.origin_ws.x) / t.cell, 0.0, max_x);
  const double gz = std::clamp((z - t.origin_ws.z) / t.cell, 0.0, max_z);
  const double ix = std::min(std::floor(gx), max_x - 1.0),
               iz = std::min(std::floor(gz), max_z - 1.0);
  const double fx = gx - ix, fz = gz - iz;
  const auto h = [&](double sx, double sz) {
    return static_cast<double>(
        t.heights[static_cast<std::size_t>(sz) * t.samples_x + static_cast<std::size_t>(sx)]);
  };
  const double h0 = h(ix, iz) * (1 - fx) + h(ix + 1, iz) * fx;
  const double h1 = h(ix, iz + 1) * (1 - fx) + h(ix + 1, iz + 1) * fx;
  return t.origin_ws.y + h0 * (1 - fz) + h1 * fz;
}

}  // namespace

// ---- Terrain ----------------------------------------------------------------------------------

TEST_CASE("TerrainHeight is bilinear in the grid", "[humanoid][terrain]") {
  std::mt19937 rng(20260101);
  std::uniform_real_distribution<float> height(-0.7f, 1.3f);
  Terrain t;
  t.origin_ws = glm::vec3(1.25f, 0.5f, -0.75f);
  t.cell = 0.37f;
  t.samples_x = 7;
  t.samples_z = 5;
  t.heights.resize(35);
  for (float& h : t.heights) h = height(rng);
  REQUIRE_FALSE(t.Validate());
  std::uniform_real_distribution<float> x(t.origin_ws.x, t.origin_ws.x + 6 * t.cell);
  std::uniform_real_distribution<float> z(t.origin_ws.z, t.origin_ws.z + 4 * t.cell);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const float px = x(rng), pz = z(rng);
    bool outside = true;
    const float got = TerrainHeight(t, px, pz, outside);
    CHECK_FALSE(outside);
    worst = std::max(worst, std::abs(got - ReferenceHeight(t, px, pz)));
  }
  // At the samples themselves: the sample plus origin.y.
  for (std::uint32_t iz = 0; iz < t.samples_z; ++iz)
    for (std::uint32_t ix = 0; ix < t.samples_x; ++ix) {
      bool outside = true;
      const float got = TerrainHeight(t, t.origin_ws.x + static_cast<float>(ix) * t.cell,
                                      t.origin_ws.z + static_cast<float>(iz) * t.cell, outside);
      CHECK(got == Approx(t.origin_ws.y + t.heights[iz * 7u + ix]).margin(1e-5));
    }
  std::printf(
      "terrain bilinear: largest difference from a double bilinear %.3g m over 2000 points\n",
      worst);
  CHECK(worst <= 1e-5);
}

TEST_CASE("A plane tilted along x samples as the analytic plane, with its normal",
          "[humanoid][terrain]") {
  const float angle = GENERATE(5.0f, 12.0f, 30.0f, 44.0f);
  const double a = angle * std::numbers::pi / 180.0;
  // A slope from x = 0 with a 10 cm cell: heights stay small enough for float differences.
  const Terrain t = SlopeTerrain(4.0f, 2.0f, 0.1f, 0.0f, angle);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> x(0.0f, 4.0f), z(-1.0f, 1.0f);
  double worst_height = 0.0, worst_normal = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const float px = x(rng), pz = z(rng);
    bool outside = true;
    const float h = TerrainHeight(t, px, pz, outside);
    CHECK_FALSE(outside);
    worst_height = std::max(worst_height, std::abs(h - px * std::tan(a)));
    const glm::vec3 n = TerrainNormal(t, px, pz);
    worst_normal = std::max({worst_normal, std::abs(n.x + std::sin(a)), std::abs(n.y - std::cos(a)),
                             std::abs(static_cast<double>(n.z))});
  }
  std::printf("slope %.0f deg: largest height error %.3g m, normal component error %.3g\n",
              static_cast<double>(angle), worst_height, worst_normal);
  CHECK(worst_height <= 1e-5);
  CHECK(worst_normal <= 1e-5);
}

TEST_CASE("Points outside the grid are flagged and take the edge height", "[humanoid][terrain]") {
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> height(0.0f, 1.0f);
  Terrain t;
  t.origin_ws = glm::vec3(-1.0f, 0.25f, 2.0f);
  t.cell = 0.5f;
  t.samples_x = 4;
  t.samples_z = 3;
  t.heights.resize(12);
  for (float& h : t.heights) h = height(rng);
  const float x0 = -1.0f, x1 = 0.5f, z0 = 2.0f, z1 = 3.0f;  // the grid's extent
  std::uniform_real_distribution<float> inside_x(x0, x1), inside_z(z0, z1);
  std::uniform_real_distribution<float> far(0.01f, 50.0f);
  for (int k = 0; k < 400; ++k) {
    float px = inside_x(rng), pz = inside_z(rng);
    switch (k % 4) {
      case 0:
        px = x0 - far(rng);
        break;
      case 1:
        px = x1 + far(rng);
        break;
      case 2:
        pz = z0 - far(rng);
        break;
      default:
        pz = z1 + far(rng);
        break;
    }
    if (k % 8 >= 4) pz = (k % 2) ? z0 - far(rng) : z1 + far(rng);  // corners too
    bool outside = false;
    const float h = TerrainHeight(t, px, pz, outside);
    CHECK(outside);
    const double edge = ReferenceHeight(t, std::clamp(px, x0, x1), std::clamp(pz, z0, z1));
    CHECK(h == Approx(edge).margin(1e-5));
    CHECK(Finite(TerrainNormal(t, px, pz)));
  }
  bool outside = true;
  TerrainHeight(t, x1, z1, outside);  // the far corner is still inside
  CHECK_FALSE(outside);
}

TEST_CASE("A terrain of one cell (2 x 2 samples) is bilinear", "[humanoid][terrain]") {
  Terrain t;
  t.origin_ws = glm::vec3(0.0f, -0.5f, 0.0f);
  t.cell = 2.0f;
  t.heights = {0.0f, 1.0f, 2.0f, 4.0f};
  REQUIRE_FALSE(t.Validate());
  bool outside = true;
  CHECK(TerrainHeight(t, 1.0f, 1.0f, outside) == Approx(-0.5 + 7.0 / 4.0).margin(1e-6));
  CHECK_FALSE(outside);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 2.0f);
  for (int k = 0; k < 200; ++k) {
    const float x = u(rng), z = u(rng);
    CHECK(TerrainHeight(t, x, z, outside) == Approx(ReferenceHeight(t, x, z)).margin(1e-5));
    // d/dx of the bilinear (h10 - h00)(1 - fz) + (h11 - h01) fz over the cell.
    const double fz = z / 2.0, fx = x / 2.0;
    const double dhdx = ((1.0 - 0.0) * (1 - fz) + (4.0 - 2.0) * fz) / 2.0;
    const double dhdz = ((2.0 - 0.0) * (1 - fx) + (4.0 - 1.0) * fx) / 2.0;
    const double l = std::sqrt(dhdx * dhdx + 1 + dhdz * dhdz);
    const glm::vec3 n = TerrainNormal(t, x, z);
    CHECK(n.x == Approx(-dhdx / l).margin(1e-5));
    CHECK(n.y == Approx(1 / l).margin(1e-5));
    CHECK(n.z == Approx(-dhdz / l).margin(1e-5));
  }
}

TEST_CASE("Terrain::Validate rejects wrong sizes, non-finite values and coordinates out of range",
          "[humanoid][terrain]") {
  Terrain good = PlaneTerrain(1.0f, 1.0f, 0.25f);
  REQUIRE_FALSE(good.Validate());
  SECTION("one sample along x") {
    Terrain t = good;
    t.samples_x = 1;
    t.heights.resize(t.samples_z);
    CHECK(t.Validate().code == ErrorCode::kInvalidInput);
  }
  SECTION("heights of the wrong size") {
    Terrain t = good;
    t.heights.pop_back();
    CHECK_THAT(t.Validate().message, Catch::Contains(std::to_string(t.heights.size())));
  }
  SECTION("a NaN height") {
    Terrain t = good;
    t.heights[7] = kNaN;
    CHECK_THAT(t.Validate().message, Catch::Contains("7"));
  }
  SECTION("an infinite height") {
    Terrain t = good;
    t.heights[3] = std::numeric_limits<float>::infinity();
    CHECK(t.Validate().code == ErrorCode::kInvalidInput);
  }
  SECTION("a zero or NaN cell, a NaN origin") {
    Terrain t = good;
    t.cell = 0.0f;
    CHECK(t.Validate().code == ErrorCode::kInvalidInput);
    t.cell = kNaN;
    CHECK(t.Validate().code == ErrorCode::kInvalidInput);
    t = good;
    t.origin_ws.y = kNaN;
    CHECK(t.Validate().code == ErrorCode::kInvalidInput);
  }
  SECTION("an origin or a far corner beyond 1e9 m") {
    Terrain t = good;
    t.origin_ws.y = -1e30f;
    CHECK_THAT(t.Validate().message, Catch::Contains("origin"));
    t = good;
    t.origin_ws.x = 1e9f;  // on the range, the grid's far edge 1 m past it
    CHECK_THAT(t.Validate().message, Catch::Contains("extent"));
  }
  SECTION("SolveHumanoids refuses a batch on a bad terrain, solving nothing") {
    Terrain t = good;
    const Rig rig = DefaultHumanoidRig();
    Frame f = Animate(rig, t, {StandingWalker({0.5f, 0.0f})}, 0.0f, 0.0f);
    t.heights[0] = kNaN;
    std::vector<JointPose> poses(rig.joints.size(),
                                 JointPose{glm::vec3(7.0f), glm::quat(1, 0, 0, 0)});
    std::vector<ChainStatus> chains(rig.chains.size());
    std::vector<HumanoidStatus> statuses(1);
    const HumanoidBatch batch{&rig, &t, f.humanoids, f.locals, f.targets, f.states};
    CHECK(cpu::SolveHumanoids(batch, {poses, chains, statuses}).code == ErrorCode::kInvalidInput);
    CHECK(poses[3].position_ws == glm::vec3(7.0f));
  }
}
