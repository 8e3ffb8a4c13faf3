/**
 * @file pose_test.cpp
 * @brief Pose: rpy convention (REP 103, fixed axes x-y-z), composition, inverse, angular distance,
 * yaw offset.
 */
#include "physics_mapper/core/geometry/pose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace physics_mapper
{
namespace core
{
namespace
{
constexpr double kEps = 1e-12;

Eigen::Quaterniond randomQuaternion(std::mt19937& rng)
{
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q;
}

Pose randomPose(std::mt19937& rng)
{
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  return Pose(Eigen::Vector3d(u(rng), u(rng), u(rng)), randomQuaternion(rng));
}

TEST(PoseTest, DefaultIsIdentity)
{
  const Pose pose;
  EXPECT_TRUE(pose.position.isZero());
  EXPECT_DOUBLE_EQ(pose.orientation.w(), 1.0);
  EXPECT_TRUE(pose.isometry().matrix().isIdentity());
}

TEST(PoseTest, FromXyzRpyUsesFixedAxesXYZ)
{
  // REP 103: R = Rz(yaw) * Ry(pitch) * Rx(roll).
  const double roll = 0.3, pitch = -0.7, yaw = 1.9;
  const Pose pose = Pose::fromXyzRpy(1.0, -2.0, 3.0, roll, pitch, yaw);
  const Eigen::Matrix3d expected =
      (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  EXPECT_TRUE(pose.orientation.toRotationMatrix().isApprox(expected, 1e-12));
  EXPECT_TRUE(pose.position.isApprox(Eigen::Vector3d(1.0, -2.0, 3.0)));
  EXPECT_NEAR(pose.orientation.norm(), 1.0, kEps);
}

TEST(PoseTest, YawOfQuarterTurnMapsXToY)
{
  const Pose pose = Pose::fromXyzRpy(0, 0, 0, 0, 0, M_PI / 2);
  const Eigen::Vector3d p = pose.transformPoint(Eigen::Vector3d::UnitX());
  EXPECT_NEAR(p.x(), 0.0, kEps);
  EXPECT_NEAR(p.y(), 1.0, kEps);
  EXPECT_NEAR(p.z(), 0.0, kEps);
}

TEST(PoseTest, TransformPointRotatesThenTranslates)
{
  const Pose pose = Pose::fromXyzRpy(1.0, 2.0, 3.0, M_PI / 2, 0, 0);  // roll: y -> z
  const Eigen::Vector3d p = pose.transformPoint(Eigen::Vector3d(0.0, 1.0, 0.0));
  EXPECT_NEAR(p.x(), 1.0, kEps);
  EXPECT_NEAR(p.y(), 2.0, kEps);
  EXPECT_NEAR(p.z(), 4.0, kEps);
}

TEST(PoseTest, CompositionMatchesIsometryProduct)
{
  std::mt19937 rng(42);
  for (int trial = 0; trial < 50; ++trial)
  {
    const Pose a = randomPose(rng);
    const Pose b = randomPose(rng);
    const Pose ab = a * b;
    EXPECT_TRUE(ab.isometry().matrix().isApprox((a.isometry() * b.isometry()).matrix(), 1e-12));
    const Eigen::Vector3d point(0.3, -0.2, 0.9);
    EXPECT_TRUE(ab.transformPoint(point).isApprox(a.transformPoint(b.transformPoint(point)), 1e-12));
  }
}

TEST(PoseTest, InverseUndoesThePose)
{
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial)
  {
    const Pose a = randomPose(rng);
    const Pose identity = a * a.inverse();
    EXPECT_LT(identity.position.norm(), 1e-12);
    EXPECT_LT(angularDistance(identity.orientation, Eigen::Quaterniond::Identity()), 1e-7);
    const Pose other = a.inverse() * a;
    EXPECT_LT(other.position.norm(), 1e-12);
    const Eigen::Vector3d point(1.0, 2.0, -0.5);
    EXPECT_TRUE(a.inverse().transformPoint(a.transformPoint(point)).isApprox(point, 1e-12));
  }
}

TEST(PoseTest, AngularDistanceOfKnownRotations)
{
  const Eigen::Quaterniond identity = Eigen::Quaterniond::Identity();
  for (double angle : {0.0, 0.1, 1.0, 2.5, M_PI})
  {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 2, 3).normalized()));
    EXPECT_NEAR(angularDistance(identity, q), angle, 1e-7) << angle;
    EXPECT_NEAR(angularDistance(q, identity), angle, 1e-7) << angle;
  }
}

TEST(PoseTest, AngularDistanceIgnoresQuaternionSign)
{
  // q and -q are the same rotation: distance 0, and never more than pi.
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial)
  {
    const Eigen::Quaterniond q = randomQuaternion(rng);
    const Eigen::Quaterniond minus(-q.w(), -q.x(), -q.y(), -q.z());
    EXPECT_NEAR(angularDistance(q, minus), 0.0, 1e-7);
    const Eigen::Quaterniond r = randomQuaternion(rng);
    const double d = angularDistance(q, r);
    EXPECT_GE(d, 0.0);
    EXPECT_LE(d, M_PI + 1e-12);
    EXPECT_NEAR(d, angularDistance(minus, r), 1e-9);
    EXPECT_NEAR(d, Eigen::AngleAxisd(q.inverse() * r).angle(), 1e-7);  // Eigen: angle in [0, pi]
  }
}

TEST(PoseTest, YawOffsetIsTheTurnAboutWorldZ)
{
  // A turn about world z applied on top of any orientation reads back as itself, whatever the
  // quaternions' signs, and in [-pi, pi].
  std::mt19937 rng(5);
  for (double angle : {0.0, 0.3, -1.2, 3.0, -3.0})
  {
    const Eigen::Quaterniond from = randomQuaternion(rng);
    const Eigen::Quaterniond to = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()) * from;
    const Eigen::Quaterniond minus(-to.w(), -to.x(), -to.y(), -to.z());
    EXPECT_NEAR(yawOffset(from, to), angle, 1e-9) << angle;
    EXPECT_NEAR(yawOffset(from, minus), angle, 1e-9) << angle;
    EXPECT_NEAR(yawOffset(to, from), -angle, 1e-9) << angle;
  }
  // A half turn about a horizontal axis has no twist about z.
  const Eigen::Quaterniond flip(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  EXPECT_EQ(yawOffset(Eigen::Quaterniond::Identity(), flip), 0.0);
}

TEST(PoseTest, SmallAngleIsAccurate)
{
  // acos near 1 loses precision; a 1e-6 rad rotation must still read as about 1e-6.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(1e-6, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(angularDistance(Eigen::Quaterniond::Identity(), q), 1e-6, 1e-8);
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
