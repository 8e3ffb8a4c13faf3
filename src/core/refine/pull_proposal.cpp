#include "physics_mapper/core/refine/internal/pull_proposal.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace physics_mapper
{
namespace core
{
constexpr double PullProposal::kMinPullWeight;

PullProposal::PullProposal(const std::vector<PoseDistribution>& targets, const std::vector<bool>& anchored,
                           const std::vector<double>& radius, const RefineParameters& parameters)
    : anchored_(anchored), radius_(radius), step_fraction_(parameters.step_fraction), max_step_m_(parameters.max_step_m)
{
  const std::size_t n = targets.size();
  for (const PoseDistribution& t : targets)
    means_.push_back(t.mean);
  const double rp = parameters.position_regularisation_m * parameters.position_regularisation_m;
  std::vector<Eigen::Matrix2d> covariance(n);
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i)
  {
    covariance[i] = targets[i].position_covariance.topLeftCorner<2, 2>() + rp * Eigen::Matrix2d::Identity();
    if (!anchored_[i])
      smallest = std::min(smallest, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(covariance[i]).eigenvalues()(0));
  }
  weight_.assign(n, Eigen::Matrix2d::Identity());
  for (std::size_t i = 0; i < n; ++i)
  {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(covariance[i]);
    Eigen::Vector2d w;
    for (int k = 0; k < 2; ++k)
      w(k) = std::min(1.0, std::max(kMinPullWeight, smallest / es.eigenvalues()(k)));
    weight_[i] = es.eigenvectors() * w.asDiagonal() * es.eigenvectors().transpose();
  }
}

double PullProposal::propose(const std::vector<Pose>& x, const std::vector<bool>& frozen,
                             std::vector<Pose>* proposal) const
{
  const double alpha = step_fraction_;
  *proposal = x;
  double largest = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    if (anchored_[i] || frozen[i])
      continue;
    const Eigen::Vector2d offset = (means_[i].position - x[i].position).head<2>();
    Eigen::Vector2d step = alpha * (weight_[i] * offset);
    if (step.norm() > max_step_m_)
      step *= max_step_m_ / step.norm();
    double yaw = alpha * yawOffset(x[i].orientation, means_[i].orientation);
    const double max_yaw = max_step_m_ / std::max(radius_[i], 1e-3);
    yaw = std::max(-max_yaw, std::min(max_yaw, yaw));
    (*proposal)[i].position.head<2>() += step;
    (*proposal)[i].orientation =
        (Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())) * x[i].orientation).normalized();
    largest = std::max(largest, step.norm() + std::abs(yaw) * radius_[i]);
  }
  return largest;
}

std::vector<double> PullProposal::distances(const std::vector<Pose>& poses) const
{
  std::vector<double> d(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i)
    d[i] = (means_[i].position - poses[i].position).head<2>().norm() +
           std::abs(yawOffset(poses[i].orientation, means_[i].orientation)) * radius_[i];
  return d;
}

}  // namespace core
}  // namespace physics_mapper
