/**
 * @file object_model.h
 * @brief The known structure of an object: a union of primitives with mass and friction.
 */
#pragma once

#include <array>
#include <string>
#include <vector>

#include "physics_mapper/core/geometry/primitive.h"

namespace physics_mapper
{
namespace core
{
/**
 * @brief What the robot knows about an object's geometry (Sec. I and III-C: "the robot can
 * model objects because it has access to each object's structural information").
 *
 * The object frame is the frame its pose hypotheses refer to. Mass is spread over the
 * primitives in proportion to their volume.
 */
struct ObjectModel
{
  std::string name;
  std::vector<Primitive> primitives;
  double mass = 1.0;                                     ///< kg, > 0
  double friction = 0.8;                                 ///< Coulomb coefficient, >= 0
  std::array<float, 4> color{{0.6F, 0.6F, 0.6F, 1.0F}};  ///< RGBA in [0, 1], for display only

  /** @brief A single-box model. */
  static ObjectModel box(const std::string& name, double size_x, double size_y, double size_z, double mass);
  /** @brief A cube of side `size`. */
  static ObjectModel cube(const std::string& name, double size, double mass);
  /** @brief A single-sphere model. */
  static ObjectModel sphere(const std::string& name, double radius, double mass);
  /** @brief A single-cylinder model (axis along z). */
  static ObjectModel cylinder(const std::string& name, double radius, double length, double mass);

  /** @brief Distance from the object origin to its farthest point (m). Used to turn a rotation
   *  angle into a length in the jitter (see docs/design.md). */
  double boundingRadius() const;

  /** @brief Sum of primitive volumes (m^3). */
  double volume() const;
};

}  // namespace core
}  // namespace physics_mapper
