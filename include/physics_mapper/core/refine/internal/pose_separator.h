/**
 * @file pose_separator.h
 * @brief Step 2 of PoseRefiner (docs/design.md, "Refined poses", *Separate and lower*): a start
 * with its deep overlaps removed and its hovering objects lowered, before it is settled.
 */
#pragma once

#include <vector>

#include "physics_mapper/core/geometry/pose.h"

namespace physics_mapper
{
namespace core
{
class OdeWorld;

/**
 * @brief A projection onto the separated set that moves every object as little as it can:
 *   1. each object out of the static world, upwards or aside (outOfStaticWorld());
 *   2. pairwise relaxation: every pair overlapping by more than kSeparatedDepth is cleared along
 *      the shortest of +-x, +-y (both objects move half the way: two cubes side by side part
 *      symmetrically, a row of them spreads by a few mm) or up (only the upper object moves:
 *      gravity brings it back), sweeping until no pair overlaps or kSeparateSweeps
 *      (relaxPairs());
 *   3. each object, lowest first, lowered onto whatever is below it (lowerOntoSupports()).
 * Deep overlaps are not left to the contact solver, which may eject an object sideways. Objects
 * in `fixed` never move. The constants are in pose_separator.cpp.
 */
class PoseSeparator
{
 public:
  /**
   * @param world the refiner's world, whose object poses separate() leaves at its result
   * @param radius each object's bounding radius
   * @param poses one pose per object of `world`
   * @param fixed the objects that never move (as many as `poses`)
   */
  PoseSeparator(OdeWorld& world, const std::vector<double>& radius, const std::vector<Pose>& poses,
                const std::vector<bool>& fixed);
  PoseSeparator(const PoseSeparator&) = delete;
  PoseSeparator& operator=(const PoseSeparator&) = delete;

  /** @brief Steps 1-3 on the poses given (once per separator); returns the separated and lowered
   *  poses. */
  std::vector<Pose> separate();

 private:
  /** Step 1: every free object out of the static world; every object placed in the world. */
  void outOfStaticWorld();
  /** Step 2: sweeps of clearPair() over every pair until none overlaps, or kSeparateSweeps. */
  void relaxPairs();
  /** @brief Clears objects `a` and `b` by the shortest shift when they overlap by more than
   *  kSeparatedDepth; returns whether they did. */
  bool clearPair(int a, int b);
  /** Step 3: each object, lowest first, lowered onto what is below it. */
  void lowerOntoSupports();
  /** @brief Object `i` out of the statics, then down until it touches the statics or an object
   *  of `placed` more deeply than it already does (a side contact does not stop the descent). */
  void lower(int i, const std::vector<int>& placed);
  /** @brief Object `i` out of the static world by the shorter of a lift (+z, liftReachOf()) and
   *  a sideways shift along the axes and the diagonals (within reachOf()). */
  void outOfStatics(int i);
  /** @brief How far object `i` is shifted at most by a pair's or a sideways shift: 4 radii. */
  double reachOf(int i) const;
  /** @brief How far object `i` is lifted at most out of the static world: as far as it takes
   *  (scenes have no ceilings), at most max(reachOf(i), kStaticLiftReach). */
  double liftReachOf(int i) const;
  /** @brief Object `i`'s depth in the static world at `pose` (it is left placed there). */
  double staticDepth(int i, const Pose& pose);

  OdeWorld& world_;
  const std::vector<double> radius_;
  const std::vector<bool> fixed_;
  const int n_;
  std::vector<Pose> out_;
};

}  // namespace core
}  // namespace physics_mapper
