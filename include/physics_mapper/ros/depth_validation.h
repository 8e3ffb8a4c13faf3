/**
 * @file depth_validation.h
 * @brief The depth term of a search from ROS messages: the depth fit built from
 * an image and its camera info, hooked into the search, and its figures put
 * into the result message.
 */
#pragma once

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <memory>
#include <string>

#include "physics_mapper/ConfigurationResult.h"
#include "physics_mapper/core/depth/depth_fit.h"
#include "physics_mapper/core/model/scene.h"
#include "physics_mapper/core/result/search_result.h"
#include "physics_mapper/core/search/search_hooks.h"
#include "physics_mapper/ros/scene_converter.h"

namespace physics_mapper {
/**
 * @brief Builds the depth fit of `scene` (world frame) against `depth` and sets
 * `hooks->configuration_scorer` to it. The camera's pose is that of
 * `depth.header.frame_id` in `world_frame` at `depth.header.stamp`, looked up
 * with `lookup`.
 * @return null (and `hooks` untouched) when `depth.data` is empty: no depth
 * term
 * @throws core::InputError naming "depth" / "camera_info" and the field;
 * TransformError
 */
std::unique_ptr<core::DepthFit>
depthFitFromMsgs(const core::Scene &scene, const sensor_msgs::Image &depth,
                 const sensor_msgs::CameraInfo &info,
                 const std::string &world_frame, const TransformLookup &lookup,
                 const core::DepthFitParameters &parameters,
                 core::SearchHooks *hooks);

/** @brief Fills `depth_fit`, `object_depth_fit` and appends the fit to
 * `message`. */
void fillDepthFit(const core::DepthFit &fit, const core::SearchResult &found,
                  ConfigurationResult *msg);

} // namespace physics_mapper
