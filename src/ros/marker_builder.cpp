#include "physics_mapper/ros/marker_builder.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "physics_mapper/core/hypothesis_order.h"
#include "physics_mapper/ros/conversions.h"

namespace physics_mapper
{
constexpr int MarkerBuilder::kPartsPerPrimitive;
constexpr int MarkerBuilder::kIdsPerHypothesis;
constexpr double MarkerBuilder::kGhostMinDistance;
constexpr float MarkerBuilder::kHypothesisAlpha;
constexpr float MarkerBuilder::kGhostAlpha;
constexpr double MarkerBuilder::kLabelClearance;
constexpr double MarkerBuilder::kLabelTextHeight;
constexpr double MarkerBuilder::kHullLineWidth;

namespace
{
std_msgs::ColorRGBA rgba(float r, float g, float b, float a)
{
  std_msgs::ColorRGBA color;
  color.r = r;
  color.g = g;
  color.b = b;
  color.a = a;
  return color;
}

std_msgs::ColorRGBA modelColor(const core::ObjectModel& model, float alpha_scale)
{
  return rgba(model.color[0], model.color[1], model.color[2], model.color[3] * alpha_scale);
}

bool isFinite(const core::Pose& pose)
{
  return pose.position.allFinite() && pose.orientation.coeffs().allFinite() && pose.orientation.norm() > 0.5;
}

/** @brief Rank of an outcome for "best outcome" merging. */
int strength(MarkerBuilder::HypothesisOutcome outcome)
{
  return static_cast<int>(outcome);
}
}  // namespace

visualization_msgs::Marker MarkerBuilder::base(const std::string& ns, int id, const ros::Time& stamp) const
{
  visualization_msgs::Marker marker;
  marker.header.frame_id = world_frame_;
  marker.header.stamp = stamp;
  marker.ns = ns;
  marker.id = id;
  marker.action = visualization_msgs::Marker::ADD;
  marker.pose.orientation.w = 1.0;
  return marker;
}

void MarkerBuilder::addShapes(const std::vector<core::Primitive>& primitives, const core::Pose& pose,
                              const std::string& ns, int first_id, const std_msgs::ColorRGBA& color,
                              const ros::Time& stamp, visualization_msgs::MarkerArray* array) const
{
  for (std::size_t k = 0; k < primitives.size(); ++k)
  {
    const core::Primitive& primitive = primitives[k];
    const core::Pose placed = pose * primitive.pose;
    const int id = first_id + static_cast<int>(k) * kPartsPerPrimitive;
    if (primitive.type == core::Primitive::Type::kConvex)
    {
      addMeshPart(primitive, placed, ns, id, color, stamp, array);
      continue;
    }
    visualization_msgs::Marker marker = base(ns, id, stamp);
    marker.pose = toMsg(placed);
    marker.color = color;
    const Eigen::Vector3d& d = primitive.dimensions;
    switch (primitive.type)
    {
      case core::Primitive::Type::kBox:
        marker.type = visualization_msgs::Marker::CUBE;
        marker.scale.x = d.x();
        marker.scale.y = d.y();
        marker.scale.z = d.z();
        break;
      case core::Primitive::Type::kSphere:
        marker.type = visualization_msgs::Marker::SPHERE;
        marker.scale.x = marker.scale.y = marker.scale.z = 2.0 * d.x();
        break;
      case core::Primitive::Type::kCylinder:
      case core::Primitive::Type::kCapsule:
        marker.type = visualization_msgs::Marker::CYLINDER;
        marker.scale.x = marker.scale.y = 2.0 * d.x();
        marker.scale.z = d.y();
        break;
      case core::Primitive::Type::kConvex:
        break;  // drawn by addMeshPart() above
    }
    array->markers.push_back(marker);
    if (primitive.type == core::Primitive::Type::kCapsule)
    {
      // The caps: spheres at both ends of the cylinder's axis (local z).
      for (int end = 0; end < 2; ++end)
      {
        const double z = (end == 0 ? 0.5 : -0.5) * d.y();
        visualization_msgs::Marker cap = base(ns, id + 1 + end, stamp);
        cap.type = visualization_msgs::Marker::SPHERE;
        cap.scale.x = cap.scale.y = cap.scale.z = 2.0 * d.x();
        cap.pose = toMsg(placed * core::Pose(Eigen::Vector3d(0, 0, z), Eigen::Quaterniond::Identity()));
        cap.color = color;
        array->markers.push_back(cap);
      }
    }
  }
}

void MarkerBuilder::addMeshPart(const core::Primitive& primitive, const core::Pose& placed, const std::string& ns,
                                int id, const std_msgs::ColorRGBA& color, const ros::Time& stamp,
                                visualization_msgs::MarkerArray* array) const
{
  if (!primitive.hull)
  {
    return;
  }
  visualization_msgs::Marker marker = base(ns, id, stamp);
  marker.pose = toMsg(placed);
  marker.color = color;
  if (!primitive.mesh_resource.empty())
  {
    if (primitive.mesh_part != 0)
    {
      return;  // the first part draws the whole file; rviz loads package:// and file:// itself
    }
    marker.type = visualization_msgs::Marker::MESH_RESOURCE;
    marker.mesh_resource = primitive.mesh_resource;
    marker.mesh_use_embedded_materials = false;
    marker.scale.x = primitive.mesh_scale.x();
    marker.scale.y = primitive.mesh_scale.y();
    marker.scale.z = primitive.mesh_scale.z();
    array->markers.push_back(marker);
    return;
  }
  // Inline meshes: their own triangles (or the hull's faces when none were kept).
  marker.type = visualization_msgs::Marker::TRIANGLE_LIST;
  marker.scale.x = marker.scale.y = marker.scale.z = 1.0;
  const core::ConvexHull& hull = *primitive.hull;
  std::vector<Eigen::Vector3d> triangles = hull.surface;
  if (triangles.empty())
  {
    for (const std::vector<int>& face : hull.faces)
    {
      for (std::size_t k = 1; k + 1 < face.size(); ++k)
      {
        triangles.insert(triangles.end(), { hull.vertices[face[0]], hull.vertices[face[k]], hull.vertices[face[k + 1]] });
      }
    }
  }
  for (const Eigen::Vector3d& v : triangles)
  {
    geometry_msgs::Point point;
    point.x = v.x();
    point.y = v.y();
    point.z = v.z();
    marker.points.push_back(point);
  }
  array->markers.push_back(marker);
}

void MarkerBuilder::addConvexHulls(const std::vector<core::Primitive>& primitives, const core::Pose& pose,
                                   const std::string& ns, const ros::Time& stamp,
                                   visualization_msgs::MarkerArray* array) const
{
  for (std::size_t k = 0; k < primitives.size(); ++k)
  {
    const core::Primitive& primitive = primitives[k];
    if (primitive.type != core::Primitive::Type::kConvex || !primitive.hull)
    {
      continue;
    }
    visualization_msgs::Marker marker = base(ns, static_cast<int>(k), stamp);
    marker.type = visualization_msgs::Marker::LINE_LIST;
    marker.pose = toMsg(pose * primitive.pose);
    marker.scale.x = kHullLineWidth;
    marker.color = rgba(1.0F, 1.0F, 0.2F, 0.8F);
    for (const core::ConvexHull::Edge& edge : primitive.hull->edges)
    {
      for (int v : { edge.a, edge.b })
      {
        geometry_msgs::Point point;
        point.x = primitive.hull->vertices[v].x();
        point.y = primitive.hull->vertices[v].y();
        point.z = primitive.hull->vertices[v].z();
        marker.points.push_back(point);
      }
    }
    array->markers.push_back(marker);
  }
}

visualization_msgs::MarkerArray MarkerBuilder::mapMarkers(const core::Scene& scene, const core::SearchResult& result,
                                                          const std::vector<std::string>& object_ids,
                                                          const ros::Time& stamp) const
{
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear = base("", 0, stamp);
  clear.action = visualization_msgs::Marker::DELETEALL;
  array.markers.push_back(clear);

  for (const core::StaticObject& object : scene.static_world.objects)
  {
    addShapes(object.primitives, object.pose, "static/" + object.id, 0, rgba(0.75F, 0.75F, 0.75F, 1.0F), stamp, &array);
    addConvexHulls(object.primitives, object.pose, "static/" + object.id + "/convex_hulls", stamp, &array);
  }
  const std::size_t count = std::min(scene.objects.size(), result.poses.size());
  for (std::size_t i = 0; i < count; ++i)
  {
    const core::SceneObject& object = scene.objects[i];
    const std::string& id = i < object_ids.size() ? object_ids[i] : object.id;
    const core::Pose& pose = result.poses[i];
    addShapes(object.model.primitives, pose, id, 0, modelColor(object.model, 1.0F), stamp, &array);
    addConvexHulls(object.model.primitives, pose, id + "/convex_hulls", stamp, &array);

    bool moved = false;
    double distance = 0.0;
    // A diverged simulation can leave non-finite settled poses, which rviz rejects: no ghost.
    if (i < result.settled_poses.size() && isFinite(result.settled_poses[i]))
    {
      const core::Pose& settled = result.settled_poses[i];
      distance = (settled.position - pose.position).norm();
      moved = distance > kGhostMinDistance ||
              core::angularDistance(settled.orientation, pose.orientation) > kGhostMinDistance;
      if (moved)
      {
        addShapes(object.model.primitives, settled, id + "/settled", 0, modelColor(object.model, kGhostAlpha), stamp,
                  &array);
      }
    }

    visualization_msgs::Marker label = base(id + "/label", 0, stamp);
    label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    label.pose.position.x = pose.position.x();
    label.pose.position.y = pose.position.y();
    label.pose.position.z = pose.position.z() + object.model.boundingRadius() + kLabelClearance;
    label.scale.z = kLabelTextHeight;
    label.color = rgba(1.0F, 1.0F, 1.0F, 1.0F);
    std::ostringstream text;
    text << id;
    if (i < result.selected.size())
    {
      text << " h" << result.selected[i];
    }
    if (moved)
    {
      text << std::fixed << std::setprecision(3) << " (settles " << distance << " m away)";
    }
    label.text = text.str();
    array.markers.push_back(label);
  }
  return array;
}

std::vector<std::vector<MarkerBuilder::HypothesisOutcome>> MarkerBuilder::hypothesisOutcomes(
    const core::Scene& scene, const core::SearchResult& result)
{
  std::vector<std::vector<HypothesisOutcome>> outcomes(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
  {
    outcomes[i].assign(scene.objects[i].hypotheses.size(), HypothesisOutcome::kUntested);
  }
  // Ranks in the trace refer to the order of decreasing probability (Algorithm 1, first line);
  // normalising does not change the order.
  const core::HypothesisOrder order(scene, false);
  for (const core::TraceEntry& entry : result.trace)
  {
    if (entry.ranks.size() != scene.objects.size())
    {
      continue;
    }
    HypothesisOutcome outcome = HypothesisOutcome::kCollision;
    if (entry.outcome == core::Outcome::kValid)
    {
      outcome = HypothesisOutcome::kValid;
    }
    else if (entry.outcome == core::Outcome::kUnstable)
    {
      outcome = HypothesisOutcome::kUnstable;
    }
    for (std::size_t i = 0; i < entry.ranks.size(); ++i)
    {
      const int rank = entry.ranks[i];
      if (rank < 0 || rank >= order.hypothesisCount(static_cast<int>(i)))
      {
        continue;
      }
      HypothesisOutcome& stored = outcomes[i][order.index(static_cast<int>(i), rank)];
      if (strength(outcome) > strength(stored))
      {
        stored = outcome;
      }
    }
  }
  for (std::size_t i = 0; i < result.selected.size() && i < outcomes.size(); ++i)
  {
    const int h = result.selected[i];
    if (h >= 0 && static_cast<std::size_t>(h) < outcomes[i].size())
    {
      outcomes[i][h] = HypothesisOutcome::kSelected;
    }
  }
  return outcomes;
}

std_msgs::ColorRGBA MarkerBuilder::outcomeColor(HypothesisOutcome outcome)
{
  switch (outcome)
  {
    case HypothesisOutcome::kSelected:
      return rgba(0.1F, 0.9F, 0.1F, kHypothesisAlpha);
    case HypothesisOutcome::kValid:
      return rgba(0.1F, 0.8F, 0.8F, kHypothesisAlpha);
    case HypothesisOutcome::kUnstable:
      return rgba(1.0F, 0.6F, 0.0F, kHypothesisAlpha);
    case HypothesisOutcome::kCollision:
      return rgba(0.9F, 0.1F, 0.1F, kHypothesisAlpha);
    case HypothesisOutcome::kUntested:
    default:
      return rgba(0.6F, 0.6F, 0.6F, kHypothesisAlpha);
  }
}

visualization_msgs::MarkerArray MarkerBuilder::hypothesisMarkers(const core::Scene& scene,
                                                                 const core::SearchResult& result,
                                                                 const ros::Time& stamp) const
{
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear = base("", 0, stamp);
  clear.action = visualization_msgs::Marker::DELETEALL;
  array.markers.push_back(clear);
  const std::vector<std::vector<HypothesisOutcome>> outcomes = hypothesisOutcomes(scene, result);
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
  {
    const core::SceneObject& object = scene.objects[i];
    for (std::size_t h = 0; h < object.hypotheses.size(); ++h)
    {
      addShapes(object.model.primitives, object.hypotheses[h].pose, object.id + "/hypotheses",
                static_cast<int>(h) * kIdsPerHypothesis, outcomeColor(outcomes[i][h]), stamp, &array);
    }
  }
  return array;
}

}  // namespace physics_mapper
