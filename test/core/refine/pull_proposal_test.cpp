/**
 * @file pull_proposal_test.cpp
 * @brief PullProposal: a step is step_fraction of the offset to the target, capped at max_step_m
 * (the yaw by its angle times the radius); anchored and frozen objects stay; the object whose
 * target is less certain gives way; distances add the yaw times the radius.
 */
#include "physics_mapper/core/refine/internal/pull_proposal.h"

#include <gtest/gtest.h>

#include <cmath>

namespace physics_mapper
{
namespace core
{
namespace
{
constexpr double kRadius = 0.1;

PoseDistribution target(double x, double y, double yaw, const Eigen::Matrix3d& covariance = Eigen::Matrix3d::Zero())
{
  PoseDistribution d;
  d.mean = Pose(Eigen::Vector3d(x, y, 0.1), Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())));
  d.position_covariance = covariance;
  return d;
}

std::vector<Pose> atOrigin(std::size_t n)
{
  return std::vector<Pose>(n, Pose(Eigen::Vector3d(0, 0, 0.1), Eigen::Quaterniond::Identity()));
}

TEST(PullProposalTest, AStepIsAFractionOfTheOffsetCappedAtTheMaximum)
{
  RefineParameters parameters;
  const std::vector<PoseDistribution> targets = {target(0.004, 0, 0), target(0.1, 0, 0), target(0, 0, 0.03)};
  const std::vector<bool> none(3, false);
  const PullProposal pull(targets, none, std::vector<double>(3, kRadius), parameters);
  std::vector<Pose> proposal;
  const double largest = pull.propose(atOrigin(3), none, &proposal);
  // Half of 4 mm; half of 10 cm capped at 1 cm; half of 0.03 rad (1.5 mm at the radius) whole,
  // the heights kept.
  EXPECT_NEAR(proposal[0].position.x(), 0.5 * 0.004, 1e-12);
  EXPECT_NEAR(proposal[1].position.x(), parameters.max_step_m, 1e-12);
  EXPECT_NEAR(yawOffset(Eigen::Quaterniond::Identity(), proposal[2].orientation), 0.015, 1e-12);
  for (const Pose& p : proposal)
    EXPECT_EQ(p.position.z(), 0.1);
  EXPECT_NEAR(largest, parameters.max_step_m, 1e-12);
  // A yaw whose arc at the radius exceeds max_step_m is capped there.
  const std::vector<PoseDistribution> turn = {target(0, 0, 1.0)};
  const PullProposal turning(turn, {false}, {kRadius}, parameters);
  EXPECT_NEAR(turning.propose(atOrigin(1), {false}, &proposal), parameters.max_step_m, 1e-12);
  EXPECT_NEAR(yawOffset(Eigen::Quaterniond::Identity(), proposal[0].orientation), parameters.max_step_m / kRadius,
              1e-12);
}

TEST(PullProposalTest, AnchoredAndFrozenObjectsStay)
{
  const std::vector<PoseDistribution> targets = {target(0.004, 0, 0.1), target(0.004, 0, 0.1), target(0.004, 0, 0.1)};
  const PullProposal pull(targets, {true, false, false}, std::vector<double>(3, kRadius), RefineParameters());
  std::vector<Pose> proposal;
  const std::vector<Pose> start = atOrigin(3);
  EXPECT_GT(pull.propose(start, {false, true, false}, &proposal), 0.0);
  EXPECT_EQ(proposal[0].position, start[0].position);
  EXPECT_EQ(proposal[0].orientation.coeffs(), start[0].orientation.coeffs());
  EXPECT_EQ(proposal[1].position, start[1].position);
  EXPECT_EQ(proposal[1].orientation.coeffs(), start[1].orientation.coeffs());
  EXPECT_NE(proposal[2].position, start[2].position);
  EXPECT_EQ(pull.propose(start, {false, true, true}, &proposal), 0.0);
}

TEST(PullProposalTest, TheObjectWhoseTargetIsLessCertainGivesWay)
{
  // Object 1's target is uncertain in x (sigma 2 cm against the 5 mm regularisation): its pull
  // along x is weighted down to kMinPullWeight; along y it is as certain as object 0's.
  RefineParameters parameters;
  Eigen::Matrix3d spread_in_x = Eigen::Matrix3d::Zero();
  spread_in_x(0, 0) = 0.02 * 0.02;
  const std::vector<PoseDistribution> targets = {target(0.004, 0.004, 0), target(0.004, 0.004, 0, spread_in_x)};
  const std::vector<bool> none(2, false);
  const PullProposal pull(targets, none, std::vector<double>(2, kRadius), parameters);
  std::vector<Pose> proposal;
  pull.propose(atOrigin(2), none, &proposal);
  const double alpha = parameters.step_fraction;
  EXPECT_NEAR(proposal[0].position.x(), alpha * 0.004, 1e-12);
  EXPECT_NEAR(proposal[1].position.x(), alpha * PullProposal::kMinPullWeight * 0.004, 1e-12);
  EXPECT_NEAR(proposal[1].position.y(), alpha * 0.004, 1e-12);
  // Once object 1 is anchored, the most certain direction is its own y, and x is weighed
  // against that alone: the same weights.
  const PullProposal alone(targets, {true, false}, std::vector<double>(2, kRadius), parameters);
  alone.propose(atOrigin(2), none, &proposal);
  EXPECT_NEAR(proposal[1].position.x(), alpha * PullProposal::kMinPullWeight * 0.004, 1e-12);
}

TEST(PullProposalTest, DistancesAreHorizontalPlusYawTimesRadius)
{
  const std::vector<PoseDistribution> targets = {target(0.03, 0.04, 0.2)};
  const PullProposal pull(targets, {false}, {kRadius}, RefineParameters());
  std::vector<Pose> poses = atOrigin(1);
  poses[0].position.z() = 5.0;  // height is not what the pull moves
  const std::vector<double> d = pull.distances(poses);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NEAR(d[0], 0.05 + 0.2 * kRadius, 1e-12);
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
