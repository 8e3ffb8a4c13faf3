/**
 * @file input_transform_listener.h
 * @brief A tf listener for the frames of the node's inputs: skips the node's own broadcasts
 * and stamps tf2 cannot hold.
 */
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/buffer.h>

#include <atomic>
#include <cstdint>
#include <thread>

namespace physics_mapper
{
/**
 * @brief Fills a tf2 buffer from /tf and /tf_static, as tf2_ros::TransformListener does (own
 * callback queue and thread), with two differences.
 *
 * - Transforms published by this node itself (its object frames, world_frame -> object_id) are
 *   not stored. The node looks up only the frames its inputs are given in, never its outputs,
 *   and tf2 keeps every frame id it ever stored for the life of the buffer: storing its own
 *   broadcasts would make each new object id cost memory for ever.
 * - A transform stamped beyond kMaxStampSec is dropped and counted: tf2 adds its cache length
 *   to stamps while pruning and throws past 2^32 s, in this listener thread, which would abort
 *   the node (another node on the graph may publish such a stamp).
 */
class InputTransformListener
{
 public:
  /** @param buffer filled by this listener's thread (which it tells the buffer, so that lookups
   *  may wait for a transform) */
  explicit InputTransformListener(tf2_ros::Buffer& buffer);
  ~InputTransformListener();

  InputTransformListener(const InputTransformListener&) = delete;
  InputTransformListener& operator=(const InputTransformListener&) = delete;

  /** @brief Transforms dropped for a stamp tf2 cannot hold, or because tf2 refused them. */
  std::uint64_t dropped() const
  {
    return dropped_;
  }

 private:
  void onMessage(const ros::MessageEvent<tf2_msgs::TFMessage const>& event, bool is_static);

  tf2_ros::Buffer& buffer_;
  ros::CallbackQueue queue_;
  ros::NodeHandle nh_;
  ros::Subscriber tf_sub_;
  ros::Subscriber tf_static_sub_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> dropped_{0};
  std::thread thread_;
};

}  // namespace physics_mapper
