/**
 * @file marker_builder.h
 * @brief rviz markers of the selected map and of every hypothesis, built in one batch per
 * search (as rviz_visual_tools does) with a stable (ns, id) per thing shown.
 */
#pragma once

#include <ros/time.h>
#include <std_msgs/ColorRGBA.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "physics_mapper/core/model/scene.h"
#include "physics_mapper/core/result/search_result.h"

namespace physics_mapper
{
/**
 * @brief Builds the two MarkerArrays the node publishes. Each array starts with a DELETEALL
 * marker (rviz clears the display, then adds), so objects that left the scene disappear.
 *
 * Keys: the map uses ns "<object_id>" (solid shapes, id = primitive part), "<object_id>/label"
 * (id 0), "<object_id>/settled" (ghost at the settled pose), "<object_id>/convex_hulls"
 * (outlines of the simulated convex parts of mesh models, which rviz can hide by namespace) and
 * "static/<id>" (and "static/<id>/convex_hulls") for static objects; the hypotheses use ns "<object_id>/hypotheses"
 * with id = hypothesis index as sent times kIdsPerHypothesis plus the primitive part.
 */
class MarkerBuilder
{
 public:
  /** A capsule is drawn as a cylinder and two spheres: up to 3 markers per primitive. */
  static constexpr int kPartsPerPrimitive = 3;
  static constexpr int kIdsPerHypothesis = 256 * kPartsPerPrimitive;
  /** The settled ghost is shown when the settled pose is farther than this (m, or rad). */
  static constexpr double kGhostMinDistance = 0.002;
  /** Faint, so that the solid map stays readable through the M hypotheses of every object. */
  static constexpr float kHypothesisAlpha = 0.12F;
  static constexpr float kGhostAlpha = 0.35F;
  /** The label floats this far above the object's bounding sphere (m). */
  static constexpr double kLabelClearance = 0.03;
  /** Height of the label's capital letters (m; a TEXT marker's scale.z). */
  static constexpr double kLabelTextHeight = 0.035;
  /** Estimated width of one character of a label, as a fraction of kLabelTextHeight (rviz's
   *  default font); used to keep labels apart. */
  static constexpr double kLabelCharWidth = 0.6;
  /** Vertical distance between labels pushed apart, as a multiple of kLabelTextHeight. */
  static constexpr double kLabelLineSpacing = 1.3;
  /** Extra height between two labels pushed apart per metre of their horizontal distance: seen
   *  from above (the shipped rviz views look down 0.5 rad), a label farther away appears higher
   *  on the screen; 0.25 covers neighbours in line with the view up to about 15 degrees and
   *  keeps the label stack of the report's pyramid within the shipped view. */
  static constexpr double kLabelDepthSlope = 0.25;
  /** The label says how far the object settles when that is more than this (m); the ghost
   *  shows smaller moves (kGhostMinDistance). */
  static constexpr double kLabelSettleMinDistance = 0.01;
  /** Width of the convex hull outlines (m). */
  static constexpr double kHullLineWidth = 0.002;

  /** @brief Outcome of a hypothesis in the last search (see hypothesisOutcomes()). */
  enum class HypothesisOutcome
  {
    kUntested,
    kCollision,
    kUnstable,
    kValid,
    kSelected
  };

  explicit MarkerBuilder(const std::string& world_frame) : world_frame_(world_frame) {}

  /**
   * @brief The selected configuration: each object's primitives in its model colour at the
   * selected pose, a text label with its id (and "settled" offset when it moved), and a
   * translucent ghost at the settled pose where it differs; plus the static objects in grey.
   * A fallback (`!result.valid`) is drawn in a warning colour with "FALLBACK" labels and a
   * status text, unless `result.refined_valid`: then `result.poses` are taken to be the refined
   * poses, which pass both tests (shownResult puts them there), and are drawn as a valid map,
   * in model colours, labelled "refined", with a status text saying so.
   */
  visualization_msgs::MarkerArray mapMarkers(const core::Scene& scene, const core::SearchResult& result,
                                             const std::vector<std::string>& object_ids, const ros::Time& stamp) const;

  /** @brief Every hypothesis, translucent, coloured by its outcome in the last search. */
  visualization_msgs::MarkerArray hypothesisMarkers(const core::Scene& scene, const core::SearchResult& result,
                                                    const ros::Time& stamp) const;

  /**
   * @brief Per object and hypothesis (index as sent): kSelected for the selection, else the best
   * outcome among the tested configurations containing it (valid > unstable > collision; one
   * stopped at the jitter bound counts as unstable: collision-free, no verdict), else kUntested.
   */
  static std::vector<std::vector<HypothesisOutcome>> hypothesisOutcomes(const core::Scene& scene,
                                                                        const core::SearchResult& result);

  /**
   * @brief Places the map's labels so that they do not overlap: each label starts above the
   * highest bounding sphere of the objects around its object (those whose bounding spheres
   * overlap it horizontally: a stack, a can on a box), then, taken from the lowest, a label that
   * would overlap one already placed (horizontal distance d of their anchors below the sum of
   * their estimated half widths, and less than kLabelLineSpacing lines + kLabelDepthSlope * d
   * apart in height) moves up above it by that much. The x and y of a label stay those of its object.
   * @param anchors each object's selected position; @param radii its bounding radius;
   * @param text_lengths its label's length in characters; all of the same size
   * @return the height of each label's anchor (m)
   */
  static std::vector<double> labelHeights(const std::vector<Eigen::Vector3d>& anchors, const std::vector<double>& radii,
                                          const std::vector<std::size_t>& text_lengths);

  /** @brief Colour of an outcome: selected green, valid cyan, unstable orange, collision red,
   *  untested grey; alpha kHypothesisAlpha. */
  static std_msgs::ColorRGBA outcomeColor(HypothesisOutcome outcome);

 private:
  /** @brief Markers of the primitives of an object at `pose`, ids from `first_id`. */
  void addShapes(const std::vector<core::Primitive>& primitives, const core::Pose& pose, const std::string& ns,
                 int first_id, const std_msgs::ColorRGBA& color, const ros::Time& stamp,
                 visualization_msgs::MarkerArray* array) const;
  visualization_msgs::Marker base(const std::string& ns, int id, const ros::Time& stamp) const;
  /** @brief Moves the labels of `array` (ns "<object_id>/label", in object order) to
   *  labelHeights(). */
  static void spreadLabels(const core::Scene& scene, const core::SearchResult& result,
                           visualization_msgs::MarkerArray* array);
  /** @brief A mesh part: a resource mesh once (MESH_RESOURCE, by its first part), an inline
   *  mesh's triangles (TRIANGLE_LIST). */
  void addMeshPart(const core::Primitive& primitive, const core::Pose& placed, const std::string& ns, int id,
                   const std_msgs::ColorRGBA& color, const ros::Time& stamp,
                   visualization_msgs::MarkerArray* array) const;
  /** @brief Outlines (LINE_LIST) of the convex hulls actually simulated, id = primitive index. */
  void addConvexHulls(const std::vector<core::Primitive>& primitives, const core::Pose& pose, const std::string& ns,
                      const ros::Time& stamp, visualization_msgs::MarkerArray* array) const;

  std::string world_frame_;
};

}  // namespace physics_mapper
