/**
 * @file pose.h
 * @brief A rigid 6-DOF pose (position + unit quaternion), the report's hypothesis h (Sec. III-A).
 */
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace physics_mapper
{
namespace core
{
/** @brief Position (m) and orientation (unit quaternion) of a frame in a parent frame. */
struct Pose
{
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  Pose() = default;
  Pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) : position(p), orientation(q) {}

  /** @brief Pose from position and roll/pitch/yaw (rad, fixed axes x-y-z as in REP 103). */
  static Pose fromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw);

  /** @brief this * other: `other` expressed in this pose's parent frame. */
  Pose operator*(const Pose& other) const;

  /** @brief The inverse transform. */
  Pose inverse() const;

  /** @brief Maps a point from this pose's frame into its parent frame. */
  Eigen::Vector3d transformPoint(const Eigen::Vector3d& point) const;

  /** @brief The 4x4 rigid transform. */
  Eigen::Isometry3d isometry() const;
};

/** @brief Rotation angle (rad, in [0, pi]) between two orientations. */
double angularDistance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

/** @brief Rotation angle (rad, in [-pi, pi]) about world z taking `from` towards `to`: the twist
 *  about z of to * from^-1; 0 when that rotation has no twist part (a half turn about a
 *  horizontal axis). */
double yawOffset(const Eigen::Quaterniond& from, const Eigen::Quaterniond& to);

}  // namespace core
}  // namespace physics_mapper
