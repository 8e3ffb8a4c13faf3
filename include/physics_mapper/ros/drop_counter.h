/**
 * @file drop_counter.h
 * @brief Counts topic messages lost before the node read them, from header.seq gaps.
 */
#pragma once

#include <ros/node_handle.h>

#include <cstdint>
#include <functional>
#include <map>
#include <string>

namespace physics_mapper
{
/**
 * @brief Messages lost between a publisher and the node's callback (a full subscriber queue
 * drops the oldest without a trace; so does a full publisher queue), counted per source from
 * header.seq.
 *
 * rospy numbers every message of a topic per publishing process in header.seq (1, 2, 3, ...);
 * roscpp publishes what the sender put there, and rosbag replays the recorded numbers. So a
 * source (publisher node and topic) whose seq jumps from s to s + k with k > 1 lost k - 1
 * messages. A seq that does not increase (left at 0 by a C++ sender, a restarted publisher, a
 * bag looping) counts nothing and restarts that source's count; a jump of more than kMaxGap is
 * taken as a new sequence too, not as losses. This is also how roscpp's topic statistics count
 * dropped messages.
 */
class DropCounter
{
 public:
  /** @brief A jump of seq larger than this is a new sequence, not losses. */
  static constexpr std::uint32_t kMaxGap = 1000000;
  /** @brief Sources remembered at most (then forgotten all at once, losing no count). */
  static constexpr std::size_t kMaxSources = 1000;

  /**
   * @brief A message of `source` with header.seq `seq` was read.
   * @return the messages of that source lost just before it
   */
  std::uint64_t onMessage(const std::string& source, std::uint32_t seq);

  /** @brief Messages lost in total. */
  std::uint64_t dropped() const
  {
    return dropped_;
  }

 private:
  std::map<std::string, std::uint32_t> last_seq_;
  std::uint64_t dropped_ = 0;
};

/**
 * @brief Subscribes `callback` to `topic` and counts in `drops` the messages lost before it
 * (source: publisher node and topic of the connection header; header.seq of the message).
 * `drops` must outlive the subscriber and be used from the callback's thread only.
 */
template <class Message>
ros::Subscriber subscribeCountingDrops(ros::NodeHandle& nh, const std::string& topic, uint32_t queue_size,
                                       const std::function<void(const boost::shared_ptr<Message const>&)>& callback,
                                       DropCounter* drops)
{
  using Event = ros::MessageEvent<Message const>;
  const boost::function<void(const Event&)> counting = [callback, drops](const Event& event)
  {
    const ros::M_string& header = event.getConnectionHeader();
    const auto topic_name = header.find("topic");
    drops->onMessage(event.getPublisherName() + " " + (topic_name == header.end() ? "" : topic_name->second),
                     event.getMessage()->header.seq);
    callback(event.getMessage());
  };
  return nh.subscribe<const Event&>(topic, queue_size, counting);
}

}  // namespace physics_mapper
