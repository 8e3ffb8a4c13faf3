/**
 * @file depth_conversions.h
 * @brief Depth images and camera info between ROS messages and the core (visual validation).
 *
 * Encodings follow REP 118: 32FC1 in metres (NaN, +-inf and 0 are no measurement) and 16UC1 in
 * millimetres (0 is no measurement). Bad input throws core::InputError naming the message
 * ("depth", "camera_info") and the field, so a caller can answer with a clear status.
 */
#pragma once

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/Header.h>

#include "physics_mapper/core/depth/depth_camera.h"
#include "physics_mapper/core/depth/depth_image.h"
#include "physics_mapper/core/geometry/pose.h"

namespace physics_mapper
{
/**
 * @brief The core camera of a CameraInfo: fx = K[0], fy = K[4], cx = K[2], cy = K[5], its size,
 * and `optical_in_world`, the pose of the image's frame (an optical frame) in the world frame.
 * The image is taken as rectified (the distortion D is not applied); binning and a region of
 * interest other than the full image are rejected.
 * @throws core::InputError ("camera_info", field): zero or non-finite focal length, zero size, ...
 */
core::DepthCamera cameraFromMsg(const sensor_msgs::CameraInfo& info, const core::Pose& optical_in_world);

/**
 * @brief The core depth image (metres) of a 32FC1 or 16UC1 image, either byte order.
 * @throws core::InputError ("depth", field): unknown encoding, step or data too short, ...
 */
core::DepthImage depthFromMsg(const sensor_msgs::Image& image);

/**
 * @brief Checks a depth image's frame id before tf sees it: not empty, no leading '/' (tf2 refuses
 * such ids with a message of its own), no control character (printed escaped).
 * @throws core::InputError naming "depth" and "header.frame_id"
 */
void checkDepthFrame(const std::string& frame_id);

/**
 * @brief Both, checked against each other: the image's size must be the camera info's, and the
 * image must hold at least one measurement.
 * @throws core::InputError naming "depth" or "camera_info" and the field
 */
void depthInputFromMsgs(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info,
                        const core::Pose& optical_in_world, core::DepthCamera* camera, core::DepthImage* depth);

/** @brief A 32FC1 image (metres) of a core image; pixels without a return are +inf (REP 118). */
sensor_msgs::Image toMsg(const core::DepthImage& image, const std_msgs::Header& header);

}  // namespace physics_mapper
