/**
 * @file mesh_conversions.h
 * @brief Meshes into convex parts for the ROS layer: `package://` and `file://` resources, and
 * inline shape_msgs/Mesh geometry.
 */
#pragma once

#include <geometry_msgs/Pose.h>
#include <shape_msgs/Mesh.h>

#include <string>
#include <vector>

#include "physics_mapper/core/geometry/primitive.h"
#include "physics_mapper/core/mesh/mesh_loader.h"

namespace physics_mapper
{
/**
 * @brief Reads a mesh resource: `package://pkg/path` (resolved with resource_retriever, i.e.
 * the package's path on ROS_PACKAGE_PATH) or `file:///abs/path`.
 * @throws mesh::MeshError("resource") if it cannot be resolved or read
 */
std::vector<mesh::MeshPart> loadMeshResource(const std::string& uri);

/**
 * @brief Convex parts of inline meshes (ObjectHypotheses / StaticObject `meshes` with
 * `mesh_poses`, object frame): each mesh's connected components are its parts.
 * @throws core::InputError naming `object` and the field ("meshes[k]...", "mesh_poses")
 */
std::vector<core::Primitive> meshPrimitivesFromMsg(const std::vector<shape_msgs::Mesh>& meshes,
                                                   const std::vector<geometry_msgs::Pose>& mesh_poses,
                                                   const std::string& object);

}  // namespace physics_mapper
