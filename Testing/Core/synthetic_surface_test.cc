// The generated animation of `dynapack synth`: a closed surface, the
// velocity the derivative of the positions, smooth motion, the same
// frames every time.
#include "synthetic_surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace dynapack::tools {
namespace {

TEST(SyntheticSurface, HasAboutTheVerticesAskedForOnAClosedOrientedSurface) {
  for (uint64_t target : {9ull, 1000ull, 12345ull}) {
    Result<SyntheticSurface> made = SyntheticSurface::Create(target);
    ASSERT_TRUE(made.ok()) << made.status().message();
    const SyntheticSurface& surface = made.value();
    EXPECT_NEAR(double(surface.num_vertices()), double(target), 0.05 * double(target) + 3);
    const std::vector<uint32_t> triangles = surface.Triangles();
    ASSERT_EQ(triangles.size(), 3ull * surface.num_triangles());
    // Closed and oriented: every directed edge once, and its reverse once.
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (size_t t = 0; t < triangles.size(); t += 3)
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = triangles[t + k], b = triangles[t + (k + 1) % 3];
        ASSERT_LT(a, surface.num_vertices());
        ASSERT_NE(a, b);
        ++edges[{a, b}];
      }
    for (const auto& [edge, count] : edges) {
      EXPECT_EQ(count, 1);
      EXPECT_EQ(edges.count({edge.second, edge.first}), 1u);
    }
    // A torus: V - E + F = 0.
    EXPECT_EQ(int64_t(surface.num_vertices()) - int64_t(edges.size() / 2) + int64_t(surface.num_triangles()), 0);
  }
  EXPECT_FALSE(SyntheticSurface::Create(8).ok());
}

TEST(SyntheticSurface, VelocityIsTheDerivativeOfThePositions) {
  SyntheticSurface surface = SyntheticSurface::Create(3000).take();
  const size_t n = surface.num_vertices();
  std::vector<float> before(3 * n), after(3 * n), xyz(3 * n), velocity(3 * n), temperature(n);
  surface.Frame(9, before.data(), nullptr, nullptr);
  surface.Frame(11, after.data(), nullptr, nullptr);
  surface.Frame(10, xyz.data(), temperature.data(), velocity.data());
  const double dt = SyntheticSurface::Time(11) - SyntheticSurface::Time(9);
  double largest_speed = 0, worst = 0;
  for (size_t i = 0; i < 3 * n; ++i) {
    const double difference = (double(after[i]) - double(before[i])) / dt;
    worst = std::max(worst, std::fabs(difference - velocity[i]));
    largest_speed = std::max(largest_speed, std::fabs(double(velocity[i])));
  }
  EXPECT_GT(largest_speed, 0.05);  // it moves
  // A central difference over 1/15 s: off by the third derivative's term.
  EXPECT_LT(worst, 0.02 * largest_speed + 1e-3);
  // Smooth in time: a frame moves each vertex by a small part of the size.
  for (size_t i = 0; i < 3 * n; ++i) ASSERT_LT(std::fabs(after[i] - xyz[i]), 0.05);
  for (float t : temperature) {
    ASSERT_GT(t, 230.f);
    ASSERT_LT(t, 370.f);
  }
  const auto [coolest, warmest] = std::minmax_element(temperature.begin(), temperature.end());
  EXPECT_GT(*warmest - *coolest, 40.f);  // a field that varies, not a constant
}

TEST(SyntheticSurface, GivesTheSameFramesEveryTime) {
  SyntheticSurface one = SyntheticSurface::Create(2000).take();
  SyntheticSurface two = SyntheticSurface::Create(2000).take();
  const size_t n = one.num_vertices();
  std::vector<float> a(3 * n), b(3 * n), ta(n), tb(n), va(3 * n), vb(3 * n);
  one.Frame(5, a.data(), ta.data(), va.data());
  one.Frame(6, b.data(), nullptr, nullptr);  // a frame between changes nothing
  two.Frame(5, b.data(), tb.data(), vb.data());
  EXPECT_EQ(a, b);
  EXPECT_EQ(ta, tb);
  EXPECT_EQ(va, vb);
}

}  // namespace
}  // namespace dynapack::tools
