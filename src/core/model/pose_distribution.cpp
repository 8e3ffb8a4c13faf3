#include "physics_mapper/core/model/pose_distribution.h"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace physics_mapper
{
namespace core
{
Eigen::Vector3d rotationVector(const Eigen::Quaterniond& from, const Eigen::Quaterniond& to)
{
  Eigen::Quaterniond q = from.conjugate() * to;
  if (q.w() < 0.0)
    q.coeffs() = -q.coeffs();  // the shorter way round: angle in [0, pi]
  const double n = q.vec().norm();
  if (n < 1e-12)
    return 2.0 * q.vec();
  return (2.0 * std::atan2(n, q.w()) / n) * q.vec();
}

bool PoseDistribution::of(const std::vector<Hypothesis>& hypotheses, const std::vector<double>& weights,
                          PoseDistribution* out)
{
  if (hypotheses.empty() || hypotheses.size() != weights.size())
    return false;
  double sum = 0.0;
  std::size_t heaviest = 0;
  for (std::size_t k = 0; k < weights.size(); ++k)
  {
    if (!(weights[k] >= 0.0) || !std::isfinite(weights[k]))
      return false;
    sum += weights[k];
    if (weights[k] > weights[heaviest])
      heaviest = k;
  }
  if (!(sum > 0.0))
    return false;

  PoseDistribution d;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  for (std::size_t k = 0; k < hypotheses.size(); ++k)
  {
    const double w = weights[k] / sum;
    d.mean.position += w * hypotheses[k].pose.position;
    const Eigen::Vector4d q = hypotheses[k].pose.orientation.normalized().coeffs();
    m += w * q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(m);
  Eigen::Vector4d q = solver.eigenvectors().col(3);  // eigenvalues ascending
  // q and -q are the same rotation: take the sign of the heaviest hypothesis.
  if (q.dot(hypotheses[heaviest].pose.orientation.coeffs()) < 0.0)
    q = -q;
  d.mean.orientation = Eigen::Quaterniond(q(3), q(0), q(1), q(2)).normalized();

  for (std::size_t k = 0; k < hypotheses.size(); ++k)
  {
    const double w = weights[k] / sum;
    const Eigen::Vector3d dp = hypotheses[k].pose.position - d.mean.position;
    const Eigen::Vector3d dr = rotationVector(d.mean.orientation, hypotheses[k].pose.orientation);
    d.position_covariance += w * dp * dp.transpose();
    d.rotation_covariance += w * dr * dr.transpose();
  }
  *out = d;
  return true;
}

}  // namespace core
}  // namespace physics_mapper
