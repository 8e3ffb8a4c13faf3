#include "physics_mapper/ros/input_transform_listener.h"

#include <exception>

#include "physics_mapper/ros/conversions.h"

namespace physics_mapper
{
InputTransformListener::InputTransformListener(tf2_ros::Buffer& buffer) : buffer_(buffer)
{
  buffer_.setUsingDedicatedThread(true);
  nh_.setCallbackQueue(&queue_);
  // Queue sizes as tf2_ros::TransformListener's.
  using Event = ros::MessageEvent<tf2_msgs::TFMessage const>;
  tf_sub_ = nh_.subscribe<const Event&>(
      "/tf", 100, boost::function<void(const Event&)>([this](const Event& event) { onMessage(event, false); }));
  tf_static_sub_ = nh_.subscribe<const Event&>(
      "/tf_static", 100, boost::function<void(const Event&)>([this](const Event& event) { onMessage(event, true); }));
  thread_ = std::thread(
      [this]
      {
        while (!stop_ && nh_.ok())
        {
          queue_.callAvailable(ros::WallDuration(0.01));
        }
      });
}

InputTransformListener::~InputTransformListener()
{
  stop_ = true;
  if (thread_.joinable())
  {
    thread_.join();
  }
  tf_sub_.shutdown();
  tf_static_sub_.shutdown();
}

void InputTransformListener::onMessage(const ros::MessageEvent<tf2_msgs::TFMessage const>& event, bool is_static)
{
  if (event.getPublisherName() == ros::this_node::getName())
  {
    return;  // the node's own object frames (see the class comment)
  }
  const std::string& authority = event.getPublisherName();
  for (const geometry_msgs::TransformStamped& transform : event.getMessage()->transforms)
  {
    if (!stampIsValid(transform.header.stamp))
    {
      ++dropped_;
      ROS_WARN_STREAM_THROTTLE(10.0, "physics_mapper: dropped the transform "
                                         << printable(transform.header.frame_id) << " -> "
                                         << printable(transform.child_frame_id) << " from " << authority << " stamped "
                                         << transform.header.stamp.sec << " s: tf2 cannot hold it");
      continue;
    }
    try
    {
      buffer_.setTransform(transform, authority, is_static);
    }
    catch (const std::exception& error)
    {
      ++dropped_;
      ROS_WARN_STREAM_THROTTLE(10.0,
                               "physics_mapper: tf2 refused a transform from " << authority << ": " << error.what());
    }
  }
}

}  // namespace physics_mapper
