/**
 * @file stamp_synchroniser.h
 * @brief `sync: stamp`: one search per perception cycle of the per-object topics.
 */
#pragma once

#include <ros/duration.h>
#include <ros/time.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace physics_mapper
{
/**
 * @brief Says when every topic of a set has delivered a message of the same perception cycle:
 * their latest stamps lie within `slop` of each other and each arrived after the last complete
 * cycle (the rule of message_filters' ApproximateTime with one message kept per topic).
 *
 * A cycle is complete when the last of its topics delivers; then every topic has to deliver
 * again. A message no newer than the last complete cycle (a late or repeated one) does not
 * count. When every topic has delivered but the stamps spread wider than `slop` (a topic
 * skipped a cycle, or the cycle's messages interleave with the next one's), the older ones are
 * given up (counted) and their topics waited for again, so the newest cycle completes once its
 * late topics deliver. A topic that stops publishing stops the cycles: waitingFor() names it.
 */
class StampSynchroniser
{
 public:
  /** @param topics the topics of one cycle (duplicates are taken once); @param slop_sec >= 0 */
  StampSynchroniser(const std::vector<std::string>& topics, double slop_sec);

  /**
   * @brief A message of `topic` stamped `stamp` arrived (ignored for a topic not in the set).
   * @return true when it completes a cycle: search now
   */
  bool add(const std::string& topic, const ros::Time& stamp);

  /** @brief Forgets every stamp (after the clock jumped back). */
  void reset();

  /** @brief Topics that have not delivered since the last complete cycle. */
  std::vector<std::string> waitingFor() const;
  /** @brief Complete cycles so far. */
  std::uint64_t cycles() const
  {
    return cycles_;
  }
  /** @brief Messages given up because a newer cycle overtook theirs before it completed. */
  std::uint64_t givenUp() const
  {
    return given_up_;
  }
  /** @brief Newest stamp of the last complete cycle (zero before the first). */
  const ros::Time& lastCycle() const
  {
    return last_cycle_;
  }

 private:
  struct Slot
  {
    ros::Time stamp;
    bool fresh = false;  ///< delivered since the last complete cycle
  };
  std::map<std::string, Slot> slots_;
  ros::Duration slop_;
  ros::Time last_cycle_;
  std::uint64_t cycles_ = 0;
  std::uint64_t given_up_ = 0;
};

}  // namespace physics_mapper
