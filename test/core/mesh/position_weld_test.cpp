/**
 * @file position_weld_test.cpp
 * @brief PositionWeld: which vertices are one point, by the stated tolerance.
 */
#include "physics_mapper/core/mesh/internal/position_weld.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace physics_mapper
{
namespace mesh
{
TEST(PositionWeldTest, JoinsWithinTheToleranceAndNotBeyondTwice)
{
  // Extent 1 m and a relative tolerance of 1e-6: t = 1 um.
  const std::vector<Eigen::Vector3d> v = {{0, 0, 0},
                                          {1, 1, 1},
                                          {0.5, 0.5, 0.5},
                                          {0.5 + 0.9e-6, 0.5 - 0.9e-6, 0.5},  // within t of 2
                                          {0.5, 0.5, 0.5 + 2.1e-6},           // beyond 2 t of 2 and 3
                                          {1, 1, 1},                          // equal to 1
                                          {NAN, 0, 0},
                                          {0.25, 0.25, 0.25}};
  const std::vector<int> same = PositionWeld::representatives(v, 1e-6);
  EXPECT_EQ(same, (std::vector<int>{0, 1, 2, 2, 4, 1, 6, 7}));
}

TEST(PositionWeldTest, EveryPairWithinTheToleranceIsJoinedWhereverTheGridCutsThem)
{
  // Pairs 0.99 t apart in every coordinate, at random places (so across cell boundaries), and
  // their far partners 3 t away: the pairs join, nothing else does.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> place(0.0, 1.0);
  std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {1, 1, 1}};
  const double t = 1e-6;
  for (int k = 0; k < 2000; ++k)
  {
    const Eigen::Vector3d p(place(rng), place(rng), place(rng));
    v.push_back(p);
    v.push_back(p + Eigen::Vector3d::Constant(0.99 * t));
    v.push_back(p + Eigen::Vector3d(3 * t, 0, 0));
  }
  const std::vector<int> same = PositionWeld::representatives(v, 1e-6);
  for (std::size_t k = 2; k < v.size(); k += 3)
  {
    EXPECT_EQ(same[k], static_cast<int>(k));
    EXPECT_EQ(same[k + 1], static_cast<int>(k));
    EXPECT_EQ(same[k + 2], static_cast<int>(k + 2));
  }
}

TEST(PositionWeldTest, DegenerateExtentsJoinOnlyEqualPositions)
{
  // All vertices equal (extent 0), and an extent that overflows (tolerance not finite).
  EXPECT_EQ(PositionWeld::representatives({{1, 2, 3}, {1, 2, 3}, {1, 2, 3}}, 1e-6), (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(PositionWeld::representatives({{-1e308, 0, 0}, {1e308, 0, 0}, {0, 0, 0}, {0, 0, 1}, {0, 0, 0}}, 1e-6),
            (std::vector<int>{0, 1, 2, 3, 2}));
  EXPECT_TRUE(PositionWeld::representatives({}, 1e-6).empty());
}

}  // namespace mesh
}  // namespace physics_mapper
