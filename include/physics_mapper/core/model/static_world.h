/**
 * @file static_world.h
 * @brief The fixed environment: ground plane and static compounds (Sec. IV-A hole, IV-C groove).
 */
#pragma once

#include <string>
#include <vector>

#include "physics_mapper/core/geometry/primitive.h"

namespace physics_mapper
{
namespace core
{
/** @brief A fixed compound in the world (it never moves and has no mass). */
struct StaticObject
{
  std::string id;
  std::vector<Primitive> primitives;  ///< in the static object's frame
  Pose pose;                          ///< of the static object's frame in the world frame
  double friction = 0.8;

  /**
   * @brief A block with a vertical square through-hole (the report's peg in a hole, Fig. 3),
   * built from four boxes. Its frame is at the bottom centre, the hole along z.
   * @param outer_size side of the square block (m)
   * @param hole_size side of the square hole (m), < outer_size
   * @param height block height (m)
   */
  static StaticObject squareHoleBlock(const std::string& id, double outer_size, double hole_size, double height,
                                      const Pose& pose = Pose());

  /**
   * @brief A V-shaped groove (the report's sphere on a slope, Fig. 7): two slabs inclined by
   * `slope_rad` either side of a line along x through the frame origin, which is the groove's
   * minimum (the slabs' upper faces meet there).
   * @param slope_rad inclination of each face from horizontal, in (0, pi/2)
   * @param face_length length of each inclined face, across the groove (m)
   * @param width extent along the groove (x) (m)
   * @param thickness slab thickness (m)
   */
  static StaticObject vGroove(const std::string& id, double slope_rad, double face_length, double width,
                              double thickness, const Pose& pose = Pose());
};

/** @brief The static world: an optional ground plane z = ground_height and static objects. */
struct StaticWorld
{
  bool ground_plane = true;
  double ground_height = 0.0;  ///< m, in the world frame
  double ground_friction = 0.8;
  std::vector<StaticObject> objects;
};

}  // namespace core
}  // namespace physics_mapper
