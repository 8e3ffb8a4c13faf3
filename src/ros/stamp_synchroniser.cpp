#include "physics_mapper/ros/stamp_synchroniser.h"

#include <algorithm>

namespace physics_mapper
{
StampSynchroniser::StampSynchroniser(const std::vector<std::string>& topics, double slop_sec)
    : slop_(std::max(0.0, slop_sec))
{
  for (const std::string& topic : topics)
  {
    slots_[topic];
  }
}

bool StampSynchroniser::add(const std::string& topic, const ros::Time& stamp)
{
  const auto found = slots_.find(topic);
  if (found == slots_.end())
  {
    return false;
  }
  if (!last_cycle_.isZero() && stamp <= last_cycle_)
  {
    return false;  // late or repeated: belongs to a cycle already searched
  }
  Slot& slot = found->second;
  if (slot.fresh && stamp < slot.stamp)
  {
    return false;  // older than what this topic already gave for the coming cycle
  }
  slot.stamp = stamp;
  slot.fresh = true;

  ros::Time newest;
  for (const auto& entry : slots_)
  {
    if (!entry.second.fresh)
    {
      return false;
    }
    newest = std::max(newest, entry.second.stamp);
  }
  // Every topic has delivered: a cycle if the stamps agree within the slop, else the older
  // ones belong to a cycle that will never complete.
  bool agree = true;
  for (auto& entry : slots_)
  {
    if (newest - entry.second.stamp > slop_)
    {
      agree = false;
      entry.second.fresh = false;
      ++given_up_;
    }
  }
  if (!agree)
  {
    return false;
  }
  for (auto& entry : slots_)
  {
    entry.second.fresh = false;
  }
  last_cycle_ = newest;
  ++cycles_;
  return true;
}

void StampSynchroniser::reset()
{
  for (auto& entry : slots_)
  {
    entry.second = Slot();
  }
  last_cycle_ = ros::Time();  // the counts survive: they are diagnostics
}

std::vector<std::string> StampSynchroniser::waitingFor() const
{
  std::vector<std::string> waiting;
  for (const auto& entry : slots_)
  {
    if (!entry.second.fresh)
    {
      waiting.push_back(entry.first);
    }
  }
  return waiting;
}

}  // namespace physics_mapper
