/**
 * @file output_publisher_watch.h
 * @brief Warns when a node other than this one publishes on one of its output topics.
 */
#pragma once

#include <ros/node_handle.h>
#include <ros/wall_timer.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

namespace physics_mapper
{
/**
 * @brief Watches the node's own output topics on the master: a second publisher on one of them
 * (typically `rosbag play` of a bag recorded while the node ran) makes every subscriber receive
 * two streams, the live one and the recorded one, with nothing to tell them apart. Each topic
 * is reported once, when another publisher is first seen on it.
 */
class OutputPublisherWatch
{
 public:
  /** Publishers per topic, as the master's getSystemState lists them: (topic, node names). */
  using Publishers = std::vector<std::pair<std::string, std::vector<std::string>>>;

  /** @brief Period of the master poll (wall time, s): replays run on simulated time. */
  static constexpr double kPollPeriodSec = 2.0;

  /**
   * @param topics resolved names of the node's outputs
   * @param own_node this process's node name (ros::this_node::getName(); a nodelet's outputs
   *        are registered under its manager's name, which is that too)
   */
  OutputPublisherWatch(std::vector<std::string> topics, std::string own_node);

  /**
   * @brief The topics in `publishers` that newly have a publisher other than `own_node`, each
   * with those publishers; a topic reported once is not reported again.
   */
  Publishers newForeignPublishers(const Publishers& publishers);

  /** @brief One warning text for a topic and its other publishers. */
  static std::string warning(const std::string& topic, const std::vector<std::string>& others);

  /** @brief Polls the master every kPollPeriodSec on `nh`'s callback queue and warns (ROS_WARN)
   *  for every new foreign publisher. */
  void start(ros::NodeHandle& nh);

 private:
  /** @brief One poll: asks the master, warns; a master that does not answer is skipped. */
  void poll();

  std::vector<std::string> topics_;
  std::string own_node_;
  std::set<std::string> reported_;
  ros::WallTimer timer_;
};

}  // namespace physics_mapper
