#include "physics_mapper/core/refine/internal/pose_separator.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "physics_mapper/core/physics/internal/ode_world.h"

namespace physics_mapper
{
namespace core
{
namespace
{
/** Overlap below which a start is left to ODE's own contact correction (m). */
constexpr double kSeparatedDepth = 0.001;
/** Largest upward shift out of the static world (m). */
constexpr double kStaticLiftReach = 1.0;
/** At most this many sweeps of the pairwise relaxation. */
constexpr int kSeparateSweeps = 30;
/** Depth at which a lowered object counts as resting on what is below it (m): about how far a
 *  resting box sinks into its support in ODE. */
constexpr double kTouchingDepth = 0.0005;

/**
 * The shortest shift of `pose` along one of `candidates` after which `depth` is at most
 * kSeparatedDepth: grown until clear (doubling, the reach itself last: doubling may step past
 * a clear shift below the reach), then bisected to within 0.1 mm. Only shifts shorter than
 * `bound` are looked for. Sets `direction` to the candidate found, zero when none is (then
 * returns 0), as when `pose` is already clear.
 */
double shortestShift(const Pose& pose, double reach, const std::function<double(const Pose&)>& depth,
                     const std::vector<Eigen::Vector3d>& candidates, Eigen::Vector3d* direction,
                     double bound = std::numeric_limits<double>::infinity())
{
  const double d0 = depth(pose);
  double best = bound;
  *direction = Eigen::Vector3d::Zero();
  if (d0 <= kSeparatedDepth)
    return 0.0;
  for (const Eigen::Vector3d& u : candidates)
  {
    // Shifts up to the reach and below the shortest found so far (or the bound).
    const double limit = std::min(reach, best);
    double lo = 0.0;
    double hi = d0;
    while (hi <= limit && depth(Pose(pose.position + hi * u, pose.orientation)) > kSeparatedDepth)
    {
      lo = hi;
      hi *= 2.0;
    }
    if (hi > limit)
    {
      if (!(lo < limit) || depth(Pose(pose.position + limit * u, pose.orientation)) > kSeparatedDepth)
        continue;
      hi = limit;
    }
    while (hi - lo > 1e-4)
    {
      const double mid = 0.5 * (lo + hi);
      (depth(Pose(pose.position + mid * u, pose.orientation)) > kSeparatedDepth ? lo : hi) = mid;
    }
    if (!(hi < best))
      continue;
    best = hi;
    *direction = u;
  }
  return direction->squaredNorm() > 0.0 ? best : 0.0;
}
}  // namespace

PoseSeparator::PoseSeparator(OdeWorld& world, const std::vector<double>& radius, const std::vector<Pose>& poses,
                             const std::vector<bool>& fixed)
    : world_(world), radius_(radius), fixed_(fixed), n_(static_cast<int>(poses.size())), out_(poses)
{
}

std::vector<Pose> PoseSeparator::separate()
{
  outOfStaticWorld();
  relaxPairs();
  lowerOntoSupports();
  return out_;
}

double PoseSeparator::reachOf(int i) const
{
  return 4.0 * std::max(radius_[i], 1e-3);
}

double PoseSeparator::liftReachOf(int i) const
{
  return std::max(reachOf(i), kStaticLiftReach);
}

double PoseSeparator::staticDepth(int i, const Pose& pose)
{
  world_.placeObject(i, pose);
  return world_.staticDepth(i, nullptr);
}

void PoseSeparator::outOfStatics(int i)
{
  const auto depth = [&](const Pose& p) { return staticDepth(i, p); };
  Eigen::Vector3d up;
  Eigen::Vector3d side;
  const double lift = shortestShift(out_[i], liftReachOf(i), depth, {Eigen::Vector3d::UnitZ()}, &up);
  const bool lifts = up.squaredNorm() > 0.0;
  // The axes and the diagonals: a peg in a corner of its hole is in two walls at once.
  std::vector<Eigen::Vector3d> horizontal;
  for (int k = 0; k < 8; ++k)
    horizontal.emplace_back(std::cos(k * M_PI / 4.0), std::sin(k * M_PI / 4.0), 0.0);
  // Only a shift shorter than the lift is looked for.
  const double aside = shortestShift(out_[i], reachOf(i), depth, horizontal, &side,
                                     lifts ? lift : std::numeric_limits<double>::infinity());
  const bool moves_aside = side.squaredNorm() > 0.0;
  if (moves_aside && (!lifts || aside < lift))
    out_[i].position += aside * side;
  else if (lifts)
    out_[i].position += lift * up;
}

void PoseSeparator::outOfStaticWorld()
{
  for (int i = 0; i < n_; ++i)
  {
    if (!fixed_[i])
      outOfStatics(i);
    world_.placeObject(i, out_[i]);
  }
}

void PoseSeparator::relaxPairs()
{
  for (int sweep = 0; sweep < kSeparateSweeps; ++sweep)
  {
    bool overlapping = false;
    for (int a = 0; a < n_; ++a)
      for (int b = a + 1; b < n_; ++b)
        overlapping = clearPair(a, b) || overlapping;
    if (!overlapping)
      break;
  }
}

bool PoseSeparator::clearPair(int a, int b)
{
  if (fixed_[a] && fixed_[b])
    return false;
  if ((out_[a].position - out_[b].position).norm() > radius_[a] + radius_[b])
    return false;
  world_.placeObject(a, out_[a]);
  world_.placeObject(b, out_[b]);
  if (world_.objectDepth(a, b) <= kSeparatedDepth)
    return false;
  const int upper = out_[a].position.z() >= out_[b].position.z() ? a : b;
  const int lower = upper == a ? b : a;
  // The shift of the upper object relative to the lower one that clears the pair alone: up or
  // along +-x, +-y; a fixed upper object is not lifted.
  const std::vector<Eigen::Vector3d> directions = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                                   -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                                   -Eigen::Vector3d::UnitY()};
  const auto pair_depth = [&](const Pose& p)
  {
    world_.placeObject(upper, p);
    return world_.objectDepth(upper, lower);
  };
  Eigen::Vector3d u;
  const double s = shortestShift(
      out_[upper], reachOf(upper), pair_depth,
      fixed_[upper] ? std::vector<Eigen::Vector3d>(directions.begin() + 1, directions.end()) : directions, &u);
  world_.placeObject(upper, out_[upper]);
  if (s <= 0.0)
    return true;
  double share_upper = u.z() > 0.5 ? 1.0 : 0.5;  // up: only the upper one moves
  if (fixed_[upper])
    share_upper = 0.0;
  else if (fixed_[lower])
    share_upper = 1.0;
  // A small margin beyond the bisection's bound, so that the sweep converges.
  const double shift = s + 1e-4;
  out_[upper].position += share_upper * shift * u;
  out_[lower].position -= (1.0 - share_upper) * shift * u;
  world_.placeObject(upper, out_[upper]);
  world_.placeObject(lower, out_[lower]);
  return true;
}

void PoseSeparator::lowerOntoSupports()
{
  // Lowest first, so that nothing falls from a height onto supports that are falling too; the
  // shifts of step 2 may also have pushed one into a wall (lower() takes it out again).
  std::vector<int> order(n_);
  for (int i = 0; i < n_; ++i)
    order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [this](int a, int b) { return out_[a].position.z() < out_[b].position.z(); });
  std::vector<int> placed;
  for (int i : order)
  {
    if (fixed_[i])
      world_.placeObject(i, out_[i]);
    else
      lower(i, placed);
    placed.push_back(i);
  }
}

void PoseSeparator::lower(int i, const std::vector<int>& placed)
{
  // Only objects within reach can touch it on its way down.
  std::vector<int> near;
  for (int j : placed)
    if ((out_[i].position - out_[j].position).norm() <= radius_[i] + radius_[j] + reachOf(i))
      near.push_back(j);
  const auto depth = [&](const Pose& p)
  {
    double d = staticDepth(i, p);
    for (int j : near)
      d = std::max(d, world_.objectDepth(i, j));
    return d;
  };
  outOfStatics(i);
  // A side contact already there does not stop the descent: only a deeper one does.
  const double resting_depth = depth(out_[i]);
  const double reach = reachOf(i);
  const double stop = std::max(kTouchingDepth, resting_depth + kTouchingDepth);
  const auto touching = [&](double h)
  { return depth(Pose(out_[i].position - h * Eigen::Vector3d::UnitZ(), out_[i].orientation)) > stop; };
  double lo = 0.0;
  double hi = 1e-3;
  while (hi <= reach && !touching(hi))
  {
    lo = hi;
    hi *= 2.0;
  }
  if (hi <= reach)
  {
    while (hi - lo > 1e-4)
    {
      const double mid = 0.5 * (lo + hi);
      (touching(mid) ? hi : lo) = mid;
    }
    out_[i].position.z() -= lo;
  }
  world_.placeObject(i, out_[i]);
}

}  // namespace core
}  // namespace physics_mapper
