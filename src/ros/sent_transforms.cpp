#include "physics_mapper/ros/sent_transforms.h"

#include <algorithm>

namespace physics_mapper
{
constexpr int32_t SentTransforms::kRepeatedStampStepNsec;

namespace
{
bool samePose(const geometry_msgs::Pose& a, const geometry_msgs::Pose& b)
{
  return a.position.x == b.position.x && a.position.y == b.position.y && a.position.z == b.position.z &&
         a.orientation.x == b.orientation.x && a.orientation.y == b.orientation.y &&
         a.orientation.z == b.orientation.z && a.orientation.w == b.orientation.w;
}
}  // namespace

bool SentTransforms::next(const std::string& frame, const ros::Time& stamp, const geometry_msgs::Pose& pose,
                          const ros::Time& now, ros::Time* send_stamp)
{
  Sent& last = frames_[frame];
  last.seen = now;
  ros::Time out = stamp;
  // A stamp already sent (a second search of the same input stamp, e.g. the assembled scene
  // when only an older object changed) would be dropped by tf2 as TF_REPEATED_DATA, leaving
  // the frame at the old pose: the same pose needs nothing, a new one goes out a step later.
  if (!last.sent_stamp.isZero() && stamp >= last.input_stamp && stamp <= last.sent_stamp)
  {
    if (samePose(pose, last.pose))
    {
      return false;
    }
    out = last.sent_stamp + ros::Duration(0, kRepeatedStampStepNsec);
  }
  else
  {
    last.input_stamp = stamp;
  }
  last.sent_stamp = out;
  last.pose = pose;
  *send_stamp = out;
  return true;
}

std::size_t SentTransforms::forget(const ros::Time& now, double max_idle_sec)
{
  if (now.toSec() <= max_idle_sec)
  {
    return 0;
  }
  const ros::Time oldest_kept = now - ros::Duration(max_idle_sec);
  std::size_t forgotten = 0;
  for (auto it = frames_.begin(); it != frames_.end();)
  {
    if (it->second.seen < oldest_kept)
    {
      it = frames_.erase(it);
      ++forgotten;
    }
    else
    {
      ++it;
    }
  }
  return forgotten;
}

bool SentTransforms::resendAfterRepublished(const std::string& frame, const ros::Time& stamp, const ros::Time& now,
                                            ros::Time* resend_stamp)
{
  const auto found = frames_.find(frame);
  if (found == frames_.end() || found->second.republished_stamp.isZero() || found->second.republished_stamp < stamp)
  {
    return false;
  }
  Sent& last = found->second;
  last.republished_stamp = std::max(now, last.republished_stamp + ros::Duration(0, kRepeatedStampStepNsec));
  *resend_stamp = last.republished_stamp;
  return true;
}

bool SentTransforms::republish(const std::string& frame, const ros::Time& now, geometry_msgs::Pose* pose,
                               ros::Time* stamp)
{
  const auto found = frames_.find(frame);
  if (found == frames_.end() || found->second.sent_stamp.isZero())
  {
    return false;
  }
  Sent& last = found->second;
  last.republished_stamp =
      std::max(now, std::max(last.sent_stamp, last.republished_stamp) + ros::Duration(0, kRepeatedStampStepNsec));
  last.seen = now;
  *pose = last.pose;
  *stamp = last.republished_stamp;
  return true;
}

}  // namespace physics_mapper
