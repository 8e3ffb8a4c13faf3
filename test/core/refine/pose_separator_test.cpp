/**
 * @file pose_separator_test.cpp
 * @brief PoseSeparator: two overlapping cubes side by side part symmetrically and no further than
 * needed, a fixed one never moves, a hovering cube is lowered onto its support and a cube in the
 * ground is lifted out of it.
 */
#include "physics_mapper/core/refine/internal/pose_separator.h"

#include <gtest/gtest.h>

#include "physics_mapper/core/model/input_check.h"
#include "physics_mapper/core/physics/internal/ode_world.h"
#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using test::at;

/** How deep a lowered box rests in its support (m): kTouchingDepth plus the bisection's 0.1 mm
 *  when it touched nothing before it was lowered. */
constexpr double kRestingDepth = 0.0007;
/** The same when it already touched something by up to kSeparatedDepth (1 mm: a side contact
 *  left by the separation, or the ground left by a lift), which does not stop the descent. */
constexpr double kDeepestDepth = 0.0016;

/** A box of half height 0.1 m resting on the ground as the separation leaves it. */
void expectOnTheGround(const Pose& p, double deepest)
{
  EXPECT_LE(p.position.z(), 0.1);
  EXPECT_GE(p.position.z(), 0.1 - deepest);
}

struct Separated
{
  std::vector<Pose> poses;
  double pair_depth = 0.0;  ///< between objects 0 and 1 at the result
};

Separated separate(const std::vector<Pose>& poses, const std::vector<bool>& fixed)
{
  const Scene scene = InputCheck::sanitise(test::cubesScene(poses));
  OdeWorld world(scene, PhysicsParameters());
  std::vector<double> radius;
  for (const SceneObject& o : scene.objects)
    radius.push_back(o.model.boundingRadius());
  Separated out;
  out.poses = PoseSeparator(world, radius, poses, fixed).separate();
  if (poses.size() > 1)
    out.pair_depth = world.objectDepth(0, 1);
  return out;
}

TEST(PoseSeparatorTest, OverlappingCubesSideBySidePartSymmetricallyAndNoFurther)
{
  // 20 cm cubes overlapping by 1 cm: each moves half the way along x, to within 1 mm of
  // touching, and both are lowered onto the ground.
  const Separated s = separate({at(-0.095, 0, 0.1), at(0.095, 0, 0.1)}, {false, false});
  EXPECT_LE(s.pair_depth, 0.001);
  EXPECT_NEAR(s.poses[0].position.x(), -s.poses[1].position.x(), 1e-12);
  EXPECT_NEAR(s.poses[1].position.x() - s.poses[0].position.x(), test::kCube, 0.001);
  for (const Pose& p : s.poses)
  {
    EXPECT_NEAR(p.position.y(), 0.0, 1e-12);
    expectOnTheGround(p, kDeepestDepth);
  }
}

TEST(PoseSeparatorTest, AFixedCubeNeverMovesAndTheOtherGivesWayAlone)
{
  const std::vector<Pose> start = {at(-0.095, 0, 0.1), at(0.095, 0, 0.1)};
  const Separated s = separate(start, {true, false});
  EXPECT_EQ(s.poses[0].position, start[0].position);
  EXPECT_EQ(s.poses[0].orientation.coeffs(), start[0].orientation.coeffs());
  EXPECT_LE(s.pair_depth, 0.001);
  EXPECT_NEAR(s.poses[1].position.x(), start[0].position.x() + test::kCube, 0.001);
}

TEST(PoseSeparatorTest, AHoveringCubeIsLoweredOntoTheCubeBelowIt)
{
  // A column whose upper cube hovers 5 cm above the lower one, itself 2 cm above the ground.
  const Separated s = separate({at(0, 0, 0.12), at(0, 0, 0.37)}, {false, false});
  expectOnTheGround(s.poses[0], kRestingDepth);
  EXPECT_LE(s.poses[1].position.z(), s.poses[0].position.z() + test::kCube);
  EXPECT_GE(s.poses[1].position.z(), s.poses[0].position.z() + test::kCube - kRestingDepth);
  EXPECT_LE(s.pair_depth, kRestingDepth);
  EXPECT_NEAR(s.poses[1].position.head<2>().norm(), 0.0, 1e-12);
}

TEST(PoseSeparatorTest, ACubeInTheGroundIsLiftedOutOfIt)
{
  // 5 cm deep: lifted (no sideways shift clears the ground), then lowered onto it.
  const Separated s = separate({at(0.3, 0.2, 0.05)}, {false});
  expectOnTheGround(s.poses[0], kDeepestDepth);
  EXPECT_NEAR(s.poses[0].position.x(), 0.3, 1e-12);
  EXPECT_NEAR(s.poses[0].position.y(), 0.2, 1e-12);
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
