/**
 * @file physics_validator_test.cpp
 * @brief PhysicsValidator on the report's examples (Sec. IV): peg in a hole, hovering and
 * embedded cubes (Fig. 1), a stacked column and a pyramid (Fig. 4, 5), a sphere on a slope
 * (Fig. 7); pair depths, the jitter length and determinism.
 */
#include "physics_mapper/core/physics/physics_validator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "physics_mapper/core/common/input_error.h"
#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using test::at;
using test::firstHypotheses;
using test::kCube;
using test::kHalf;
using test::kHover;
using test::kOverlap;

/** @brief Settle tolerance: larger than ODE's 1 mm contact surface layer, far below any
 *  threshold under test. */
constexpr double kRestTolerance = 0.003;

void expectSamePose(const Pose& a, const Pose& b)
{
  EXPECT_EQ(a.position.x(), b.position.x());
  EXPECT_EQ(a.position.y(), b.position.y());
  EXPECT_EQ(a.position.z(), b.position.z());
  EXPECT_EQ(a.orientation.w(), b.orientation.w());
  EXPECT_EQ(a.orientation.x(), b.orientation.x());
  EXPECT_EQ(a.orientation.y(), b.orientation.y());
  EXPECT_EQ(a.orientation.z(), b.orientation.z());
}

void expectSameReport(const StabilityReport& a, const StabilityReport& b)
{
  EXPECT_EQ(a.stable, b.stable);
  EXPECT_EQ(a.total_jitter, b.total_jitter);
  ASSERT_EQ(a.settled_poses.size(), b.settled_poses.size());
  for (std::size_t i = 0; i < a.settled_poses.size(); ++i)
  {
    EXPECT_EQ(a.jitter[i], b.jitter[i]) << "object " << i;
    expectSamePose(a.settled_poses[i], b.settled_poses[i]);
  }
}

bool hasPair(const CollisionReport& report, int first, int second)
{
  for (const auto& p : report.colliding)
  {
    if (p.first == first && p.second == second)
    {
      return true;
    }
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// Resting, hovering, embedded (Fig. 1) and stacked cubes (Fig. 4, 5)
// ---------------------------------------------------------------------------------------------

TEST(PhysicsValidatorTest, CubeRestingOnTheGroundIsValid)
{
  PhysicsValidator validator(test::cubesScene({at(0.3, -0.2, kHalf)}), PhysicsParameters());
  const CollisionReport collision = validator.checkVolumeSeparation({0});
  EXPECT_TRUE(collision.separated);
  EXPECT_TRUE(collision.colliding.empty());
  EXPECT_LE(collision.max_depth, validator.parameters().penetration_threshold_m);
  const StabilityReport stability = validator.checkStability({0});
  EXPECT_TRUE(stability.stable);
  EXPECT_FALSE(stability.diverged);
  ASSERT_EQ(stability.jitter.size(), 1u);
  EXPECT_LT(stability.jitter[0], kRestTolerance);
  EXPECT_NEAR(stability.settled_poses[0].position.z(), kHalf, kRestTolerance);
  EXPECT_GT(stability.steps, 0);
}

TEST(PhysicsValidatorTest, HoveringCubeIsUnstableAndFallsToTheGround)
{
  PhysicsValidator validator(test::cubesScene({at(0, 0, kHalf + kHover)}), PhysicsParameters());
  const CollisionReport collision = validator.checkVolumeSeparation({0});
  EXPECT_TRUE(collision.separated) << "hovering is not a collision";
  const StabilityReport stability = validator.checkStability({0});
  EXPECT_FALSE(stability.stable);
  EXPECT_EQ(stability.worst_object, 0);
  EXPECT_GT(stability.jitter[0], validator.parameters().jitter_threshold);
  EXPECT_NEAR(stability.settled_poses[0].position.z(), kHalf, kRestTolerance) << "it lands on the ground";
  EXPECT_NEAR(stability.jitter[0], kHover, kRestTolerance) << "the jitter is the distance it fell";
}

TEST(PhysicsValidatorTest, EmbeddedCubesCollideAndThePairIsNamed)
{
  // Two resting cubes overlapping by 3 cm along x.
  PhysicsValidator validator(test::cubesScene({at(0, 0, kHalf), at(kCube - kOverlap, 0, kHalf)}), PhysicsParameters());
  const CollisionReport report = validator.checkVolumeSeparation({0, 0});
  EXPECT_FALSE(report.separated);
  ASSERT_EQ(report.colliding.size(), 1u) << "only the cube pair collides, not the ground";
  EXPECT_EQ(report.colliding[0].first, 0);
  EXPECT_EQ(report.colliding[0].second, 1);
  EXPECT_NEAR(report.colliding[0].depth, kOverlap, 0.002);
  EXPECT_NEAR(report.max_depth, kOverlap, 0.002);
  EXPECT_NEAR(validator.pairDepth(0, 0, 1, 0), kOverlap, 0.002);
}

TEST(PhysicsValidatorTest, OnlyTheCollidingPairIsReportedAmongThree)
{
  // cube_0 stands apart; cube_1 and cube_2 overlap (Fig. 1b).
  PhysicsValidator validator(test::cubesScene({at(-1.0, 0, kHalf), at(0, 0, kHalf), at(0, kCube - kOverlap, kHalf)}),
                             PhysicsParameters());
  const CollisionReport report = validator.checkVolumeSeparation({0, 0, 0});
  EXPECT_FALSE(report.separated);
  ASSERT_EQ(report.colliding.size(), 1u);
  EXPECT_EQ(report.colliding[0].first, 1);
  EXPECT_EQ(report.colliding[0].second, 2);
  EXPECT_LT(validator.pairDepth(0, 0, 1, 0), validator.parameters().penetration_threshold_m);
  EXPECT_LT(validator.pairDepth(0, 0, 2, 0), validator.parameters().penetration_threshold_m);
}

TEST(PhysicsValidatorTest, CubeSunkIntoTheGroundCollidesWithTheGround)
{
  PhysicsValidator validator(test::cubesScene({at(0, 0, kHalf - kOverlap)}), PhysicsParameters());
  const CollisionReport report = validator.checkVolumeSeparation({0});
  EXPECT_FALSE(report.separated);
  ASSERT_EQ(report.colliding.size(), 1u);
  EXPECT_EQ(report.colliding[0].first, 0);
  EXPECT_EQ(report.colliding[0].second, -1);
  EXPECT_EQ(report.colliding[0].static_id, "ground");
  EXPECT_NEAR(report.colliding[0].depth, kOverlap, 0.002);
  std::string id;
  EXPECT_NEAR(validator.staticDepth(0, 0, &id), kOverlap, 0.002);
  EXPECT_EQ(id, "ground");
}

TEST(PhysicsValidatorTest, CollidingPairsComeInCanonicalOrder)
{
  // cube_0/cube_2 overlap; cube_1 is sunk into the ground. Canonical order: for i ascending,
  // i against the static world, then i against every j > i.
  PhysicsValidator validator(
      test::cubesScene({at(0, 0, kHalf), at(2.0, 0, kHalf - kOverlap), at(kCube - kOverlap, 0, kHalf)}),
      PhysicsParameters());
  const CollisionReport all = validator.checkVolumeSeparation({0, 0, 0}, false);
  ASSERT_EQ(all.colliding.size(), 2u);
  EXPECT_EQ(all.colliding[0].first, 0);
  EXPECT_EQ(all.colliding[0].second, 2);
  EXPECT_EQ(all.colliding[1].first, 1);
  EXPECT_EQ(all.colliding[1].second, -1);
  EXPECT_EQ(all.colliding[1].static_id, "ground");
  const CollisionReport first = validator.checkVolumeSeparation({0, 0, 0}, true);
  EXPECT_FALSE(first.separated);
  ASSERT_EQ(first.colliding.size(), 1u);
  EXPECT_EQ(first.colliding[0].first, 0);
  EXPECT_EQ(first.colliding[0].second, 2);
  EXPECT_LE(first.pair_tests, all.pair_tests);
}

TEST(PhysicsValidatorTest, TouchingIsNotColliding)
{
  // Face-to-face contact (depth about 0) is below any sensible threshold.
  PhysicsValidator validator(test::cubesScene({at(0, 0, kHalf), at(kCube, 0, kHalf)}), PhysicsParameters());
  const CollisionReport report = validator.checkVolumeSeparation({0, 0});
  EXPECT_TRUE(report.separated);
  EXPECT_LT(report.max_depth, 0.001);
}

TEST(PhysicsValidatorTest, PenetrationThresholdDecides)
{
  // A 3 mm overlap passes the default 5 mm threshold and fails a 2 mm one.
  const Scene scene = test::cubesScene({at(0, 0, kHalf), at(kCube - 0.003, 0, kHalf)});
  PhysicsValidator lenient(scene, PhysicsParameters());
  EXPECT_TRUE(lenient.checkVolumeSeparation({0, 0}).separated);
  PhysicsParameters strict;
  strict.penetration_threshold_m = 0.002;
  PhysicsValidator validator(scene, strict);
  const CollisionReport report = validator.checkVolumeSeparation({0, 0});
  EXPECT_FALSE(report.separated);
  ASSERT_EQ(report.colliding.size(), 1u);
  EXPECT_TRUE(hasPair(report, 0, 1));
}

TEST(PhysicsValidatorTest, WellStackedColumnIsValid)
{
  PhysicsValidator validator(test::columnScene(), PhysicsParameters());
  const CollisionReport collision = validator.checkVolumeSeparation({0, 0, 0});
  EXPECT_TRUE(collision.separated);
  const StabilityReport stability = validator.checkStability({0, 0, 0});
  EXPECT_TRUE(stability.stable);
  ASSERT_EQ(stability.jitter.size(), 3u);
  ASSERT_EQ(stability.settled_poses.size(), 3u);
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_LT(stability.jitter[i], kRestTolerance) << "cube " << i;
    EXPECT_NEAR(stability.settled_poses[i].position.z(), kHalf + i * kCube, kRestTolerance);
  }
  EXPECT_NEAR(stability.total_jitter, stability.jitter[0] + stability.jitter[1] + stability.jitter[2], 1e-12);
}

TEST(PhysicsValidatorTest, PyramidOfThreeCubesIsValid)
{
  PhysicsValidator validator(test::pyramidScene(), PhysicsParameters());
  EXPECT_TRUE(validator.checkVolumeSeparation({0, 0, 0}).separated);
  const StabilityReport stability = validator.checkStability({0, 0, 0});
  EXPECT_TRUE(stability.stable);
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_LT(stability.jitter[i], kRestTolerance) << "cube " << i;
  }
}

TEST(PhysicsValidatorTest, OverhangingTopCubeIsUnstable)
{
  // The top cube's centre is 2 cm beyond its support's edge: it tips over (precariously balanced).
  PhysicsValidator validator(test::cubesScene({at(0, 0, kHalf), at(kHalf + 0.02, 0, kHalf + kCube)}),
                             PhysicsParameters());
  EXPECT_TRUE(validator.checkVolumeSeparation({0, 0}).separated);
  const StabilityReport stability = validator.checkStability({0, 0});
  EXPECT_FALSE(stability.stable);
  EXPECT_EQ(stability.worst_object, 1);
  EXPECT_GT(stability.jitter[1], validator.parameters().jitter_threshold);
  EXPECT_LT(stability.settled_poses[1].position.z(), kHalf + kCube - 0.02) << "it fell";
}

TEST(PhysicsValidatorTest, PyramidWithoutOneSupportIsUnstable)
{
  // Fig. 5a-like: the top cube straddles a gap where its second support is missing.
  PhysicsValidator validator(test::cubesScene({at(-0.101 - 0.02, 0, kHalf), at(0, 0, 0.3)}), PhysicsParameters());
  const StabilityReport stability = validator.checkStability({0, 0});
  EXPECT_FALSE(stability.stable);
  EXPECT_EQ(stability.worst_object, 1);
}

TEST(PhysicsValidatorTest, SimulatingASubsetLeavesTheOthersOut)
{
  // Only the top cube of the column takes part: without its supports it falls; the others keep
  // their hypothesised poses and zero jitter.
  PhysicsValidator validator(test::columnScene(), PhysicsParameters());
  const StabilityReport report = validator.checkStability({0, 0, 0}, {2});
  EXPECT_FALSE(report.stable);
  EXPECT_EQ(report.worst_object, 2);
  ASSERT_EQ(report.jitter.size(), 3u);
  ASSERT_EQ(report.settled_poses.size(), 3u);
  EXPECT_EQ(report.jitter[0], 0.0);
  EXPECT_EQ(report.jitter[1], 0.0);
  expectSamePose(report.settled_poses[0], validator.scene().objects[0].hypotheses[0].pose);
  expectSamePose(report.settled_poses[1], validator.scene().objects[1].hypotheses[0].pose);
  EXPECT_LT(report.settled_poses[2].position.z(), 0.5 - 0.1) << "fell through where its supports were";
  // And all of them together are stable again: the subset run left nothing behind.
  EXPECT_TRUE(validator.checkStability({0, 0, 0}).stable);
}

TEST(PhysicsValidatorTest, GroundHeightAndNoGround)
{
  Scene raised = test::cubesScene({at(0, 0, 0.5 + kHalf)});
  raised.static_world.ground_height = 0.5;
  PhysicsValidator on_raised(raised, PhysicsParameters());
  EXPECT_TRUE(on_raised.checkVolumeSeparation({0}).separated);
  EXPECT_TRUE(on_raised.checkStability({0}).stable);

  Scene below = test::cubesScene({at(0, 0, kHalf)});
  below.static_world.ground_height = 0.5;
  PhysicsValidator under(below, PhysicsParameters());
  EXPECT_FALSE(under.checkVolumeSeparation({0}).separated) << "the cube is under a raised ground";

  Scene none = test::cubesScene({at(0, 0, kHalf)});
  none.static_world.ground_plane = false;
  PhysicsValidator free_fall(none, PhysicsParameters());
  EXPECT_TRUE(free_fall.checkVolumeSeparation({0}).separated);
  const StabilityReport report = free_fall.checkStability({0});
  EXPECT_FALSE(report.stable) << "nothing holds it";
  EXPECT_LT(report.settled_poses[0].position.z(), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Compound objects and other primitives
// ---------------------------------------------------------------------------------------------

/** @brief A table: a 40 x 40 x 2 cm top on legs 2 x 2 x 20 cm at the given (x, y) corners;
 *  its frame is on the floor under the centre of the top. */
ObjectModel tableModel(const std::vector<Eigen::Vector2d>& legs)
{
  ObjectModel table;
  table.name = "table";
  table.mass = 3.0;
  table.primitives.push_back(Primitive::box(0.4, 0.4, 0.02, at(0, 0, 0.21)));
  for (const auto& leg : legs)
  {
    table.primitives.push_back(Primitive::box(0.02, 0.02, 0.2, at(leg.x(), leg.y(), 0.1)));
  }
  return table;
}

TEST(PhysicsValidatorTest, ObjectWhoseFrameIsOffItsVolumeRestsInPlace)
{
  // The object's frame is 0.3 m from its only box (the centre of mass is not the frame origin).
  ObjectModel offset;
  offset.name = "offset";
  offset.primitives.push_back(Primitive::box(0.2, 0.2, 0.2, at(0.3, 0, 0)));
  Scene scene = test::singleHypothesisScene({{offset, test::atYaw(0, 0, kHalf, M_PI / 2)}});
  // A cube where the yawed box really is, (0, 0.3), overlapping it by 3 cm.
  scene.objects.push_back(test::cubeObject("cube", {Hypothesis(at(0, 0.3 + kCube - kOverlap, kHalf), 1.0)}));
  PhysicsValidator validator(scene, PhysicsParameters());
  const CollisionReport report = validator.checkVolumeSeparation({0, 0});
  ASSERT_EQ(report.colliding.size(), 1u);
  EXPECT_EQ(report.colliding[0].first, 0);
  EXPECT_EQ(report.colliding[0].second, 1);
  EXPECT_NEAR(report.colliding[0].depth, kOverlap, 0.002);
  // Alone, it rests on the ground: its frame stays where it was.
  PhysicsValidator alone(test::singleHypothesisScene({{offset, test::atYaw(0, 0, kHalf, M_PI / 2)}}),
                         PhysicsParameters());
  EXPECT_TRUE(alone.checkVolumeSeparation({0}).separated);
  const StabilityReport stability = alone.checkStability({0});
  EXPECT_TRUE(stability.stable);
  EXPECT_LT(stability.jitter[0], kRestTolerance);
  EXPECT_LT((stability.settled_poses[0].position - Eigen::Vector3d(0, 0, kHalf)).norm(), kRestTolerance);
}

TEST(PhysicsValidatorTest, TableOnFourLegsStandsOnTwoLegsFalls)
{
  const double c = 0.19;
  PhysicsValidator four(test::singleHypothesisScene({{tableModel({{c, c}, {-c, c}, {c, -c}, {-c, -c}}), at(0, 0, 0)}}),
                        PhysicsParameters());
  EXPECT_TRUE(four.checkVolumeSeparation({0}).separated);
  EXPECT_TRUE(four.checkStability({0}).stable);
  // Both legs under one edge: the top's weight is beyond them.
  PhysicsValidator two(test::singleHypothesisScene({{tableModel({{c, c}, {c, -c}}), at(0, 0, 0)}}),
                       PhysicsParameters());
  EXPECT_TRUE(two.checkVolumeSeparation({0}).separated);
  EXPECT_FALSE(two.checkStability({0}).stable);
}

TEST(PhysicsValidatorTest, SphereCylinderAndCapsuleRestOnFlatGround)
{
  const ObjectModel can = ObjectModel::cylinder("can", 0.035, 0.12, 0.35);
  ObjectModel capsule;
  capsule.name = "capsule";
  capsule.primitives.push_back(Primitive::capsule(0.03, 0.1));
  const Scene scene =
      test::singleHypothesisScene({{ObjectModel::sphere("ball", 0.05, 0.5), at(0, 0, 0.05)},
                                   {can, at(1, 0, 0.06)},                                      // standing
                                   {can, Pose::fromXyzRpy(2, 0, 0.035, M_PI / 2, 0, 0)},       // lying on its side
                                   {capsule, Pose::fromXyzRpy(3, 0, 0.03, 0, M_PI / 2, 0)}});  // lying
  PhysicsValidator validator(scene, PhysicsParameters());
  const CollisionReport collision = validator.checkVolumeSeparation({0, 0, 0, 0});
  EXPECT_TRUE(collision.separated) << "max depth " << collision.max_depth;
  const StabilityReport stability = validator.checkStability({0, 0, 0, 0});
  EXPECT_TRUE(stability.stable);
  for (int i = 0; i < 4; ++i)
  {
    EXPECT_LT(stability.jitter[i], kRestTolerance) << validator.scene().objects[i].id;
  }
}

TEST(PhysicsValidatorTest, CylinderSunkIntoTheGroundCollides)
{
  const Scene scene =
      test::singleHypothesisScene({{ObjectModel::cylinder("can", 0.035, 0.12, 0.35), at(0, 0, 0.06 - kOverlap)}});
  PhysicsValidator validator(scene, PhysicsParameters());
  const CollisionReport report = validator.checkVolumeSeparation({0});
  EXPECT_FALSE(report.separated);
  EXPECT_NEAR(validator.staticDepth(0, 0), kOverlap, 0.003);
}

// ---------------------------------------------------------------------------------------------
// Peg in a hole (Sec. IV-A, Fig. 3 and 9)
// ---------------------------------------------------------------------------------------------

TEST(PhysicsValidatorTest, PegOverlappingTheWallsOfTheHoleIsRejected)
{
  // Standing on the ground, 3 cm off the hole's axis: 2.5 cm inside the wall.
  PhysicsValidator validator(test::pegScene(at(0.03, 0, 0.075)), PhysicsParameters());
  const CollisionReport report = validator.checkVolumeSeparation({0});
  EXPECT_FALSE(report.separated);
  ASSERT_FALSE(report.colliding.empty());
  EXPECT_EQ(report.colliding[0].first, 0);
  EXPECT_EQ(report.colliding[0].second, -1);
  EXPECT_EQ(report.colliding[0].static_id, "hole_block");
  EXPECT_GT(report.colliding[0].depth, 0.015);
}

TEST(PhysicsValidatorTest, TiltedPegThroughTheWallsIsRejected)
{
  // Fig. 3: a peg tilted by 0.5 rad in the hole pokes through the walls.
  PhysicsValidator validator(test::pegScene(Pose::fromXyzRpy(0, 0, 0.09, 0.5, 0, 0)), PhysicsParameters());
  const CollisionReport report = validator.checkVolumeSeparation({0});
  EXPECT_FALSE(report.separated);
  ASSERT_FALSE(report.colliding.empty());
  EXPECT_EQ(report.colliding.front().static_id, "hole_block");
}

TEST(PhysicsValidatorTest, PegStandingInTheHoleIsValid)
{
  PhysicsValidator validator(test::pegScene(at(0, 0, 0.075)), PhysicsParameters());
  EXPECT_TRUE(validator.checkVolumeSeparation({0}).separated);
  const StabilityReport stability = validator.checkStability({0});
  EXPECT_TRUE(stability.stable);
}

TEST(PhysicsValidatorTest, PegReleasedAboveTheHoleFallsIntoIt)
{
  // Fig. 9: released 2 cm above the block, the peg drops straight into the hole.
  const double released = test::kHoleHeight + 0.075 + 0.02;
  PhysicsValidator validator(test::pegScene(at(0.002, -0.001, released)), PhysicsParameters());
  EXPECT_TRUE(validator.checkVolumeSeparation({0}).separated);
  const StabilityReport stability = validator.checkStability({0});
  EXPECT_FALSE(stability.stable) << "it moved: the released pose was not a rest pose";
  const Pose& settled = stability.settled_poses[0];
  EXPECT_LT(std::abs(settled.position.x()), test::kHoleSide / 2) << "inside the hole";
  EXPECT_LT(std::abs(settled.position.y()), test::kHoleSide / 2) << "inside the hole";
  EXPECT_LT(settled.position.z(), released - 0.05);
  EXPECT_LT(settled.position.z() - 0.075, test::kHoleHeight) << "its bottom is below the block's top";
  EXPECT_LT(angularDistance(settled.orientation, Eigen::Quaterniond::Identity()), 0.2) << "still upright";
  // Where it comes to rest: on the ground, inside the hole.
  const StabilityReport rest = validator.settleToRest({0});
  EXPECT_NEAR(rest.settled_poses[0].position.z(), 0.075, kRestTolerance);
  EXPECT_LT(std::abs(rest.settled_poses[0].position.x()), test::kHoleSide / 2);
  EXPECT_LT(std::abs(rest.settled_poses[0].position.y()), test::kHoleSide / 2);
}

// ---------------------------------------------------------------------------------------------
// Sphere on a slope (Sec. IV-C, Fig. 7)
// ---------------------------------------------------------------------------------------------

TEST(PhysicsValidatorTest, SphereOnTheSlopeOfAGrooveIsUnstableAndRollsToTheMinimum)
{
  const Eigen::Vector3d origin(0.0, 0.0, 0.1);
  const Eigen::Vector3d start = test::sphereOnGrooveFace(origin, 0.1, test::kSphereRadius);
  PhysicsValidator validator(test::grooveScene(origin, start), PhysicsParameters());
  const CollisionReport collision = validator.checkVolumeSeparation({0});
  EXPECT_TRUE(collision.separated) << "resting on the face, not in it: depth " << collision.max_depth;
  const StabilityReport stability = validator.checkStability({0});
  EXPECT_FALSE(stability.stable);
  EXPECT_GT(stability.jitter[0], validator.parameters().jitter_threshold);
  const StabilityReport rest = validator.settleToRest({0});
  const Eigen::Vector3d settled = rest.settled_poses[0].position;
  EXPECT_NEAR(settled.y(), origin.y(), 0.01) << "at the groove's minimum";
  EXPECT_NEAR(settled.x(), start.x(), 0.01) << "no reason to roll along the groove";
  // Touching both faces: the centre is r / cos(slope) above the minimum line.
  EXPECT_NEAR(settled.z(), origin.z() + test::kSphereRadius / std::cos(test::kGrooveSlope), kRestTolerance);
}

TEST(PhysicsValidatorTest, SphereAtTheGroovesMinimumIsValid)
{
  const Eigen::Vector3d origin(0.2, -0.4, 0.1);
  const Eigen::Vector3d centre = origin + Eigen::Vector3d(0, 0, test::kSphereRadius / std::cos(test::kGrooveSlope));
  PhysicsValidator validator(test::grooveScene(origin, centre), PhysicsParameters());
  EXPECT_TRUE(validator.checkVolumeSeparation({0}).separated);
  EXPECT_TRUE(validator.checkStability({0}).stable);
}

TEST(PhysicsValidatorTest, SphereOnTheOtherSlopeOfAMovedGrooveRollsToItsMinimum)
{
  // Groove moved away from the world origin, sphere on its -y face.
  const Eigen::Vector3d origin(0.5, 0.3, 0.2);
  Eigen::Vector3d start = test::sphereOnGrooveFace(Eigen::Vector3d::Zero(), 0.12, test::kSphereRadius);
  start.y() = -start.y();
  start += origin;
  PhysicsValidator validator(test::grooveScene(origin, start), PhysicsParameters());
  EXPECT_TRUE(validator.checkVolumeSeparation({0}).separated);
  EXPECT_FALSE(validator.checkStability({0}).stable);
  const StabilityReport rest = validator.settleToRest({0});
  EXPECT_NEAR(rest.settled_poses[0].position.y(), origin.y(), 0.01);
}

TEST(PhysicsValidatorTest, SphereInsideTheGrooveCollidesWithIt)
{
  const Eigen::Vector3d origin(0.0, 0.0, 0.1);
  Eigen::Vector3d centre = test::sphereOnGrooveFace(origin, 0.1, test::kSphereRadius);
  centre.z() -= 0.04;
  PhysicsValidator validator(test::grooveScene(origin, centre), PhysicsParameters());
  const CollisionReport report = validator.checkVolumeSeparation({0});
  EXPECT_FALSE(report.separated);
  ASSERT_FALSE(report.colliding.empty());
  EXPECT_EQ(report.colliding[0].static_id, "groove");
}

// ---------------------------------------------------------------------------------------------
// Jitter, configuration checks, determinism
// ---------------------------------------------------------------------------------------------

TEST(PhysicsValidatorTest, JitterIsTranslationPlusAngleTimesBoundingRadius)
{
  PhysicsValidator validator(test::cubesScene({at(0, 0, kHalf)}), PhysicsParameters());
  const double radius = std::sqrt(3.0) * kHalf;
  const Pose from = at(0, 0, kHalf);
  EXPECT_EQ(validator.jitter(0, from, from), 0.0);
  EXPECT_NEAR(validator.jitter(0, from, at(0.03, 0.04, kHalf)), 0.05, 1e-12);
  EXPECT_NEAR(validator.jitter(0, from, test::atYaw(0, 0, kHalf, 0.1)), 0.1 * radius, 1e-9);
  EXPECT_NEAR(validator.jitter(0, from, test::atYaw(0.03, 0.04, kHalf, -0.2)), 0.05 + 0.2 * radius, 1e-9);
  EXPECT_NEAR(validator.jitter(0, test::atYaw(0.03, 0.04, kHalf, -0.2), from), 0.05 + 0.2 * radius, 1e-9)
      << "symmetric";
}

TEST(PhysicsValidatorTest, BadConfigurationsAreInputErrors)
{
  PhysicsValidator validator(test::columnScene(), PhysicsParameters());
  EXPECT_THROW(validator.checkVolumeSeparation({0, 0}), InputError);
  EXPECT_THROW(validator.checkStability({0, 0, 0, 0}), InputError);
  try
  {
    validator.checkVolumeSeparation({0, 1, 0});
    ADD_FAILURE() << "hypothesis 1 of cube_1 does not exist";
  }
  catch (const InputError& e)
  {
    EXPECT_EQ(e.object(), "cube_1");
  }
  EXPECT_THROW(validator.checkStability({0, 0, -1}), InputError);
  EXPECT_THROW(validator.checkStability({0, 0, 0}, {3}), InputError);
  EXPECT_THROW(PhysicsValidator(test::columnScene(),
                                []
                                {
                                  PhysicsParameters p;
                                  p.time_step_sec = 0.0;
                                  return p;
                                }()),
               InputError);
}

/** @brief A scene whose hypotheses make rich dynamics: a tipping top cube, a falling one, a
 *  pyramid. Hypotheses: 0 tips, 1 rests, 2 hovers. */
Scene dynamicScene()
{
  Scene scene;
  scene.objects.push_back(
      test::cubeObject("base", {Hypothesis(at(0, 0, kHalf), 1.0), Hypothesis(at(0.01, 0, kHalf), 0.5),
                                Hypothesis(at(0, 0, kHalf + 0.03), 0.2)}));
  scene.objects.push_back(test::cubeObject(
      "top", {Hypothesis(test::atYaw(kHalf + 0.03, 0.01, kHalf + kCube, 0.2), 1.0),
              Hypothesis(at(0.02, 0, kHalf + kCube), 0.5), Hypothesis(at(0, 0, kHalf + kCube + 0.04), 0.2)}));
  return scene;
}

TEST(PhysicsValidatorTest, SameConfigurationGivesBitIdenticalResults)
{
  PhysicsValidator validator(dynamicScene(), PhysicsParameters());
  const StabilityReport first = validator.checkStability({0, 0});
  ASSERT_FALSE(first.stable) << "the scene must move for this test to mean anything";
  const StabilityReport again = validator.checkStability({0, 0});
  expectSameReport(first, again);
}

TEST(PhysicsValidatorTest, ResultsDoNotDependOnWhatWasEvaluatedBefore)
{
  PhysicsValidator validator(dynamicScene(), PhysicsParameters());
  const StabilityReport reference = validator.checkStability({0, 0});
  const StabilityReport reference_rest = validator.checkStability({1, 1});
  // Other configurations, collision tests and a subset run in between.
  for (const auto& c : std::vector<std::vector<int>>{{2, 2}, {1, 0}, {0, 2}, {2, 1}})
  {
    validator.checkVolumeSeparation(c);
    validator.checkStability(c);
  }
  validator.pairDepth(0, 2, 1, 1);
  validator.staticDepth(1, 2);
  validator.checkStability({0, 0}, {1});
  validator.settleToRest({2, 2});
  expectSameReport(reference, validator.checkStability({0, 0}));
  expectSameReport(reference_rest, validator.checkStability({1, 1}));
}

TEST(PhysicsValidatorTest, FreshValidatorGivesBitIdenticalResults)
{
  PhysicsValidator used(dynamicScene(), PhysicsParameters());
  for (const auto& c : std::vector<std::vector<int>>{{2, 1}, {1, 2}, {0, 1}})
  {
    used.checkStability(c);
  }
  const StabilityReport from_used = used.checkStability({0, 0});
  PhysicsValidator fresh(dynamicScene(), PhysicsParameters());
  expectSameReport(from_used, fresh.checkStability({0, 0}));
  // Validators alive at the same time do not disturb each other either.
  PhysicsValidator other(test::pyramidScene(), PhysicsParameters());
  other.checkStability({0, 0, 0});
  expectSameReport(from_used, fresh.checkStability({0, 0}));
  expectSameReport(from_used, used.checkStability({0, 0}));
}

TEST(PhysicsValidatorTest, PyramidSettlesIdenticallyEveryTime)
{
  // The pyramid has the most contacts (QuickStep shuffles them with ODE's random generator).
  PhysicsValidator validator(test::pyramidScene(), PhysicsParameters());
  const StabilityReport first = validator.checkStability({0, 0, 0});
  validator.checkStability({0, 0, 0}, {0, 2});
  const StabilityReport second = validator.checkStability({0, 0, 0});
  expectSameReport(first, second);
  PhysicsValidator fresh(test::pyramidScene(), PhysicsParameters());
  expectSameReport(first, fresh.checkStability({0, 0, 0}));
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
