#include "physics_mapper/core/refine/pose_refiner.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>

#include "physics_mapper/core/common/input_error.h"
#include "physics_mapper/core/model/input_check.h"
#include "physics_mapper/core/physics/internal/ode_world.h"
#include "physics_mapper/core/physics/physics_validator.h"
#include "physics_mapper/core/refine/internal/pose_separator.h"
#include "physics_mapper/core/refine/internal/pull_proposal.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using Clock = std::chrono::steady_clock;

/** The rest criterion of PhysicsValidator::settleToRest: at most 1 mm per 0.1 s. */
constexpr double kRestWindowSec = 0.1;
constexpr double kRestTolerance = 0.001;
/** The scene with one hypothesis per object, at `poses`. */
Scene sceneAt(const Scene& scene, const std::vector<Pose>& poses)
{
  Scene out;
  out.static_world = scene.static_world;
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
  {
    SceneObject o;
    o.id = scene.objects[i].id;
    o.model = scene.objects[i].model;
    o.hypotheses.emplace_back(poses[i], 1.0);
    out.objects.push_back(o);
  }
  return out;
}

/** A pulled object whose height drops, or whose farthest point tips, by more than this in one
 *  short settle (m) is leaving its support. */
constexpr double kSlipDrop = 0.001;
/** How many iterations back the pull returns to when an object slips. */
constexpr std::size_t kSlipHistory = 5;

bool finitePose(const Pose& p)
{
  return p.position.allFinite() && p.orientation.coeffs().allFinite() && p.orientation.norm() > 0.5;
}
}  // namespace

PoseRefiner::PoseRefiner(const Scene& scene, const PhysicsParameters& physics, const RefineParameters& parameters)
    : scene_(scene), physics_(physics), parameters_(parameters)
{
  std::string problem = parameters_.validate();
  if (!problem.empty())
    throw InputError("", -1, "refine parameters", problem);
  problem = physics_.validate();
  if (!problem.empty())
    throw InputError("", -1, "physics parameters", problem);
  for (const SceneObject& o : scene_.objects)
    radius_.push_back(o.model.boundingRadius());
  world_.reset(new OdeWorld(scene_, physics_));
}

PoseRefiner::~PoseRefiner() = default;

double PoseRefiner::objective(const std::vector<Pose>& poses, const std::vector<PoseDistribution>& targets) const
{
  return objective(poses, targets, false);
}

double PoseRefiner::objective(const std::vector<Pose>& poses, const std::vector<PoseDistribution>& targets,
                              bool with_height) const
{
  // The coordinates the prior decides: horizontal position and yaw (about world z). Height and
  // tilt of an object at rest are its support's (the stability test), so they are not compared.
  const double rp = parameters_.position_regularisation_m * parameters_.position_regularisation_m;
  const double rr = parameters_.rotation_regularisation_rad * parameters_.rotation_regularisation_rad;
  double sum = 0.0;
  for (std::size_t i = 0; i < poses.size() && i < targets.size(); ++i)
  {
    const Eigen::Matrix2d sp = targets[i].position_covariance.topLeftCorner<2, 2>() + rp * Eigen::Matrix2d::Identity();
    const Eigen::Matrix3d world = targets[i].mean.orientation.toRotationMatrix();
    const double yaw_variance = (world * targets[i].rotation_covariance * world.transpose())(2, 2) + rr;
    const Eigen::Vector2d dp = (poses[i].position - targets[i].mean.position).head<2>();
    const double dyaw = yawOffset(targets[i].mean.orientation, poses[i].orientation);
    const double dz = poses[i].position.z() - targets[i].mean.position.z();
    const double z_variance = targets[i].position_covariance(2, 2) + rp;
    sum += dp.dot(sp.ldlt().solve(dp)) + dyaw * dyaw / yaw_variance + (with_height ? dz * dz / z_variance : 0.0);
  }
  return sum;
}

bool PoseRefiner::passesBothTests(const std::vector<Pose>& poses, std::vector<double>* jitter,
                                  std::vector<bool>* colliding, const std::function<bool()>& stop) const
{
  return passesBothTests(poses, jitter, colliding, stop, false);
}

bool PoseRefiner::passesBothTests(const std::vector<Pose>& poses, std::vector<double>* jitter,
                                  std::vector<bool>* colliding, const std::function<bool()>& stop,
                                  bool early_verdicts) const
{
  if (stop && stop())
  {
    // Out of time before it starts: no verdict (building the validator of a 1000-object scene
    // alone took longer than the refinement's limit).
    if (jitter)
      jitter->assign(poses.size(), std::numeric_limits<double>::infinity());
    if (colliding)
      colliding->assign(poses.size(), true);
    return false;
  }
  // The same validator, the same two tests as the search (Sec. III-B), full settle.
  PhysicsValidator validator(sceneAt(scene_, poses), physics_);
  const std::vector<int> configuration(poses.size(), 0);
  const CollisionReport separation = validator.checkVolumeSeparation(configuration, false);
  if (colliding)
  {
    colliding->assign(poses.size(), false);
    for (const PairDepth& p : separation.colliding)
    {
      (*colliding)[p.first] = true;
      if (p.second >= 0)
        (*colliding)[p.second] = true;
    }
  }
  if (!separation.separated && !jitter)
    return false;
  SettleLimits limits;
  limits.stop = stop;
  StabilityReport stability = validator.checkStability(configuration, {}, early_verdicts, limits);
  test_steps_ += static_cast<std::size_t>(std::max(0, stability.steps));
  if (jitter && early_verdicts && stability.early_stop && !stability.stable && !stability.cut)
  {
    // Rejected early: the settle stopped at the first object beyond the threshold, so the
    // others' peaks are lower bounds. They are exact enough only when no object could be
    // anchored anyway (each collides or has already moved more than kAnchorTolerance);
    // otherwise the full settle decides.
    bool anchorable = false;
    for (std::size_t i = 0; i < poses.size(); ++i)
      anchorable = anchorable || (!(colliding && (*colliding)[i]) && stability.peak_jitter[i] <= kAnchorTolerance);
    if (anchorable)
    {
      stability = validator.checkStability(configuration, {}, false, limits);
      test_steps_ += static_cast<std::size_t>(std::max(0, stability.steps));
    }
  }
  if (jitter)
    *jitter = stability.peak_jitter;
  return separation.separated && stability.stable && !stability.cut;
}

PoseRefiner::Report PoseRefiner::refine(const std::vector<Pose>& start, const std::vector<PoseDistribution>& targets,
                                        double time_limit_sec, const Known& known)
{
  const Clock::time_point began = Clock::now();
  const auto elapsed = [&began] { return std::chrono::duration<double>(Clock::now() - began).count(); };
  // The verdicts' full settles may run past the time limit by as much again (the pull stops at
  // it), never further: a settle cut there has no verdict, so its candidate fails. Whole
  // refinement: at most twice time_limit_sec.
  const std::function<bool()> out_of_time = [&elapsed, time_limit_sec] { return elapsed() > 2.0 * time_limit_sec; };
  const int n = static_cast<int>(scene_.objects.size());
  if (static_cast<int>(start.size()) != n || static_cast<int>(targets.size()) != n)
    throw InputError("", -1, "refine", "needs one start pose and one target per object");
  for (int i = 0; i < n; ++i)
    if (!finitePose(start[i]) || !finitePose(targets[i].mean) || !targets[i].position_covariance.allFinite() ||
        !targets[i].rotation_covariance.allFinite())
      throw InputError(scene_.objects[i].id, -1, "refine", "start pose or target is not finite");
  bool rest_known = static_cast<int>(known.rest.size()) == n;
  for (int i = 0; rest_known && i < n; ++i)
    rest_known = finitePose(known.rest[i]);
  bool verdict_known = known.valid && static_cast<int>(known.peak_jitter.size()) == n;
  for (int i = 0; verdict_known && i < n; ++i)
    verdict_known = std::isfinite(known.peak_jitter[i]) && known.peak_jitter[i] >= 0.0;

  Report report;
  report.objective_start = objective(start, targets);
  test_steps_ = 0;

  // 1. Which objects already rest where they are: they are never moved.
  // The search's verdict on a valid selection is the same test: separated (nothing collides)
  // and each object's peak jitter over the settle.
  std::vector<double> start_jitter = known.peak_jitter;
  std::vector<bool> start_colliding(n, false);
  const bool start_valid = verdict_known || passesBothTests(start, &start_jitter, &start_colliding, out_of_time, true);
  const double settle_steps = std::ceil(physics_.settle_time_sec / physics_.time_step_sec);
  // Cost of one step of this scene, measured on the first settle run (bounds the rests by the
  // time left).
  double sec_per_step = verdict_known ? 0.0 : elapsed() / std::max(1.0, settle_steps);
  report.anchored.assign(n, false);
  bool all_anchored = true;
  for (int i = 0; i < n; ++i)
  {
    report.anchored[i] = !start_colliding[i] && start_jitter[i] <= kAnchorTolerance;
    all_anchored = all_anchored && report.anchored[i];
  }
  const auto finish = [&](const std::vector<Pose>& poses, bool valid, const std::string& outcome)
  {
    report.poses = poses;
    report.valid = valid;
    report.outcome = outcome;
    report.objective = objective(poses, targets);
    report.elapsed_sec = elapsed();
    report.simulated_steps += test_steps_;
    return report;
  };
  if (start_valid && all_anchored)
    return finish(start, true, "start kept (already at rest)");

  const auto anchor = [&](std::vector<Pose>* poses)
  {
    for (int i = 0; i < n; ++i)
      if (report.anchored[i])
        (*poses)[i] = start[i];
  };
  const double dt = physics_.time_step_sec;
  const int window = std::max(1, static_cast<int>(std::lround(kRestWindowSec / dt)));
  // Settle to rest, with as many steps as the time left allows (at least one window), never
  // past the refinement's hard bound (a window of a 1000-cube scene took 0.25 s: the refinement
  // ran 0.7 s with a 0.125 s limit).
  const auto rest = [&](const std::vector<Pose>& from, std::vector<Pose>* to)
  {
    if (out_of_time())
    {
      *to = from;
      anchor(to);
      return false;
    }
    int steps = static_cast<int>(std::ceil(physics_.rest_time_sec / dt - 1e-9));
    const double left = time_limit_sec - elapsed();
    if (sec_per_step > 0.0)
      steps = std::min(steps, static_cast<int>(std::max(0.0, left) / sec_per_step));
    steps = std::max(steps, window);
    bool diverged = false;
    const double began_rest = elapsed();
    const int run = world_->settleToRest(from, steps, window, kRestTolerance, radius_, to, &diverged, out_of_time);
    report.simulated_steps += static_cast<std::size_t>(std::max(0, run));
    if (!(sec_per_step > 0.0) && run > 0)
      sec_per_step = (elapsed() - began_rest) / run;
    anchor(to);
    return !diverged;
  };

  // The pull's move of each object towards its target (PullProposal).
  const PullProposal proposer(targets, report.anchored, radius_, parameters_);

  // Each object within the rest criterion's tolerance (1 mm) of its pose in `b`: position, plus
  // an angle times the bounding radius. With `whole_rotation` the angle is the whole rotation
  // (the measure of OdeWorld::settleToRest: the same start for the rest criterion); without it
  // only the yaw, what the pull and the objective see (the same start for the pull: a sphere
  // that rolled to a groove's minimum from either side is there with another tilt).
  const auto within = [&](const std::vector<Pose>& a, const std::vector<Pose>& b, bool whole_rotation)
  {
    for (int i = 0; i < n; ++i)
    {
      const double angle = whole_rotation ? angularDistance(a[i].orientation, b[i].orientation)
                                          : std::abs(yawOffset(a[i].orientation, b[i].orientation));
      if ((a[i].position - b[i].position).norm() + angle * radius_[i] > kRestTolerance)
        return false;
    }
    return true;
  };
  const auto sameRest = [&](const std::vector<Pose>& a, const std::vector<Pose>& b) { return within(a, b, true); };
  const auto samePullStart = [&](const std::vector<Pose>& a, const std::vector<Pose>& b)
  { return within(a, b, false); };
  const auto identical = [&](const std::vector<Pose>& a, const std::vector<Pose>& b)
  {
    for (int i = 0; i < n; ++i)
      if (a[i].position != b[i].position || a[i].orientation.coeffs() != b[i].orientation.coeffs())
        return false;
    return true;
  };

  // 2. At rest from one start: overlaps removed, hovering objects lowered, then settled.
  // `known_rest`, when not empty, is where `from` itself comes to rest: it stands for the rest
  // of the separated start when the separation moved nothing by more than the rest tolerance
  // (both are the same start for the rest criterion).
  const auto restFrom =
      [&](const std::vector<Pose>& from, const std::vector<Pose>& known_rest, std::vector<Pose>* rested)
  {
    std::vector<Pose> separated = PoseSeparator(*world_, radius_, from, report.anchored).separate();
    anchor(&separated);
    if (!known_rest.empty() && sameRest(separated, from))
    {
      *rested = known_rest;
      anchor(rested);
    }
    else if (!rest(separated, rested))
      *rested = from;
  };

  // 3-4 from a rest configuration: pulled and settled, at rest again.
  const auto pull = [&](const std::vector<Pose>* rested, std::vector<Pose>* refined)
  {
    std::vector<Pose> x = *rested;
    // 3. Pull and settle.
    const int short_steps = std::max(1, static_cast<int>(std::lround(parameters_.settle_time_sec / dt)));
    std::size_t steps_run = 0;
    const double pull_began = elapsed();
    std::vector<bool> frozen(n, false);
    std::vector<std::vector<Pose>> history{x};
    std::vector<std::vector<double>> progress{proposer.distances(x)};  // after each iteration kept
    std::size_t iterations = 0;
    bool converged = false;  // the last short settle moved nothing: the pulls are balanced at rest
    while (iterations < parameters_.max_iterations)
    {
      if (elapsed() > time_limit_sec)
      {
        report.time_limit_reached = true;
        break;
      }
      std::vector<Pose> proposal;
      if (proposer.propose(x, frozen, &proposal) < parameters_.convergence_m)
        break;
      std::vector<Pose> settled;
      bool diverged = false;
      report.simulated_steps += static_cast<std::size_t>(
          std::max(0, world_->settle(proposal, std::vector<bool>(n, true), short_steps, &settled, &diverged)));
      if (diverged)
        break;
      anchor(&settled);
      // An object that starts to sink or tip has been pulled off its support: go back a few
      // iterations (tipping is slow to show) and pull it no more.
      bool slipping = false;
      for (int i = 0; i < n; ++i)
      {
        const double drop = x[i].position.z() - settled[i].position.z();
        const double tilt =
            angularDistance(settled[i].orientation,
                            Eigen::Quaterniond(Eigen::AngleAxisd(yawOffset(x[i].orientation, settled[i].orientation),
                                                                 Eigen::Vector3d::UnitZ())) *
                                x[i].orientation);
        if (!report.anchored[i] && !frozen[i] && (drop > kSlipDrop || tilt * radius_[i] > kSlipDrop))
        {
          frozen[i] = true;
          slipping = true;
        }
      }
      if (slipping)
      {
        x = history.front();
        history.assign(1, x);
        progress.assign(1, proposer.distances(x));
        ++iterations;
        continue;
      }
      history.push_back(settled);
      if (history.size() > kSlipHistory)
        history.erase(history.begin());
      // Converged when the configuration no longer moves: the pulls are balanced by contacts
      // (or have reached the targets).
      double moved = 0.0;
      for (int i = 0; i < n; ++i)
        moved = std::max(moved, (settled[i].position - x[i].position).norm() +
                                    angularDistance(settled[i].orientation, x[i].orientation) * radius_[i]);
      x = settled;
      ++iterations;
      steps_run += static_cast<std::size_t>(short_steps);
      if (moved < parameters_.convergence_m)
      {
        converged = true;
        break;
      }
      // No progress: over the last kStallIterations no object came nearer its target by more
      // than convergence_m per iteration. The contacts undo each pull while the configuration
      // still moves: a sphere pulled up a groove's side rolls back after every pull, and crept
      // 1.5 mm in 40 iterations.
      progress.push_back(proposer.distances(x));
      if (progress.size() > kStallIterations)
      {
        const std::vector<double>& then = progress[progress.size() - 1 - kStallIterations];
        double approach = 0.0;
        for (int i = 0; i < n; ++i)
          approach = std::max(approach, then[i] - progress.back()[i]);
        if (approach <= static_cast<double>(kStallIterations) * parameters_.convergence_m)
          break;
      }
    }
    if (steps_run > 0)
      sec_per_step = (elapsed() - pull_began) / static_cast<double>(steps_run);

    report.iterations += iterations;
    // 4. Where the pulled configuration comes to rest. Already there when the pull ended on a
    // short settle that moved nothing (the pulls balanced by contacts), or when it went back to
    // the rest it started from (the first pull slipped): settling it again would only repeat
    // the rest test.
    if (converged || identical(x, *rested) || !rest(x, refined))
      *refined = x;
  };

  // From the selection, and from the targets' means (whose overlaps the separation removes):
  // a start that falls apart on its way to rest (an object sliding off a support that settles
  // under it) need not spoil the result.
  const auto fell = [&](const std::vector<Pose>& poses)
  {
    for (int i = 0; i < n; ++i)
    {
      const double sigma_z = std::sqrt(targets[i].position_covariance(2, 2)) + parameters_.position_regularisation_m;
      if (poses[i].position.z() < targets[i].mean.position.z() - std::max(3.0 * sigma_z, 0.5 * radius_[i]))
        return true;
    }
    return false;
  };

  // Both rests first. The targets' run ends at its rest when that rest is the selection's
  // (each object's position and yaw within 1 mm), whose pull it would repeat. When its pull has
  // nothing to do (every object's first move under convergence_m: the rest is at the targets)
  // and that rest passes both tests without having fallen, no pull from the selection can come
  // nearer in what the prior decides: the selection's pull is skipped (a peg pulled along its
  // hole's clearance for 5-16 iterations, then lost to the targets' rest in the hole).
  std::vector<Pose> rested;
  std::vector<Pose> refined;
  restFrom(start, rest_known ? known.rest : std::vector<Pose>(), &rested);
  std::vector<Pose> means(n);
  for (int i = 0; i < n; ++i)
    means[i] = targets[i].mean;
  anchor(&means);
  std::vector<Pose> rested_means;
  std::vector<Pose> refined_means;
  bool means_run = false;       // the targets' run is done (refined_means final, or empty)
  bool means_verified = false;  // refined_means passed both tests and did not fall
  if (elapsed() < time_limit_sec)
  {
    restFrom(means, std::vector<Pose>(), &rested_means);
    std::vector<Pose> proposal;
    if (samePullStart(rested_means, rested))
      means_run = true;
    else if (proposer.propose(rested_means, std::vector<bool>(n, false), &proposal) < parameters_.convergence_m)
    {
      refined_means = rested_means;
      means_run = true;
      means_verified = !fell(refined_means) && passesBothTests(refined_means, nullptr, nullptr, out_of_time, true);
    }
  }
  if (means_verified)
    refined = rested;
  else
    pull(&rested, &refined);
  if (!means_run && !rested_means.empty() && elapsed() < time_limit_sec)
    pull(&rested_means, &refined_means);

  // The verdict of the two tests, and among the valid candidates the one of least distance.
  // Between two rest configurations the height counts too; against the start, which is not at
  // rest, only what the prior decides. A candidate in which an object ended far below its
  // target (it fell off its support on the way) is not an estimate of the scene.
  // The candidates in order of distance; only until the first valid one that did not fall is
  // found is each tested (the one chosen is the same as when testing all: the nearest valid).
  // The verdicts are the search's own early verdicts: each candidate is already at rest.
  std::vector<const std::vector<Pose>*> order{&refined};
  if (!refined_means.empty())
    order.push_back(&refined_means);
  std::stable_sort(order.begin(), order.end(),
                   [&](const std::vector<Pose>* a, const std::vector<Pose>* b)
                   { return objective(*a, targets, true) < objective(*b, targets, true); });
  const std::vector<Pose>* best = nullptr;
  for (const std::vector<Pose>* c : order)
    if ((c == &refined_means && means_verified) ||
        (!fell(*c) && passesBothTests(*c, nullptr, nullptr, out_of_time, true)))
    {
      best = c;
      break;
    }
  if (best && (!start_valid || objective(*best, targets) <= report.objective_start))
    return finish(*best, true, "refined");
  if (start_valid)
    return finish(start, true, "start kept (closer)");
  if (!fell(rested) && passesBothTests(rested, nullptr, nullptr, out_of_time, true))
    return finish(rested, true, "rest of start");
  // Nothing passes (a configuration in which an object fell off its support passes the tests
  // but is no estimate of the scene): the rest configuration nearest the targets, not valid.
  const std::vector<Pose>* nearest = &rested;
  for (const std::vector<Pose>* c : order)
    if (objective(*c, targets, true) < objective(*nearest, targets, true))
      nearest = c;
  return finish(*nearest, false, "not valid");
}

}  // namespace core
}  // namespace physics_mapper
