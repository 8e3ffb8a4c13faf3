#include "physics_mapper/ros/output_publisher_watch.h"

#include <ros/console.h>
#include <ros/master.h>

#include <algorithm>
#include <sstream>

namespace physics_mapper
{
constexpr double OutputPublisherWatch::kPollPeriodSec;

namespace
{
/** @brief The publishers part of a getSystemState payload ([[topic, [node, ...]], ...]). */
OutputPublisherWatch::Publishers publishersOf(XmlRpc::XmlRpcValue& payload)
{
  OutputPublisherWatch::Publishers publishers;
  if (payload.getType() != XmlRpc::XmlRpcValue::TypeArray || payload.size() < 1 ||
      payload[0].getType() != XmlRpc::XmlRpcValue::TypeArray)
    return publishers;
  XmlRpc::XmlRpcValue& topics = payload[0];
  for (int t = 0; t < topics.size(); ++t)
  {
    XmlRpc::XmlRpcValue& entry = topics[t];
    if (entry.getType() != XmlRpc::XmlRpcValue::TypeArray || entry.size() != 2 ||
        entry[0].getType() != XmlRpc::XmlRpcValue::TypeString || entry[1].getType() != XmlRpc::XmlRpcValue::TypeArray)
      continue;
    std::vector<std::string> nodes;
    for (int n = 0; n < entry[1].size(); ++n)
    {
      if (entry[1][n].getType() == XmlRpc::XmlRpcValue::TypeString)
        nodes.push_back(static_cast<std::string>(entry[1][n]));
    }
    publishers.emplace_back(static_cast<std::string>(entry[0]), nodes);
  }
  return publishers;
}
}  // namespace

OutputPublisherWatch::OutputPublisherWatch(std::vector<std::string> topics, std::string own_node)
    : topics_(std::move(topics)), own_node_(std::move(own_node))
{
}

OutputPublisherWatch::Publishers OutputPublisherWatch::newForeignPublishers(const Publishers& publishers)
{
  Publishers found;
  for (const auto& entry : publishers)
  {
    if (std::find(topics_.begin(), topics_.end(), entry.first) == topics_.end() || reported_.count(entry.first))
      continue;
    std::vector<std::string> others;
    std::copy_if(entry.second.begin(), entry.second.end(), std::back_inserter(others),
                 [this](const std::string& node) { return node != own_node_; });
    if (others.empty())
      continue;
    reported_.insert(entry.first);
    found.emplace_back(entry.first, others);
  }
  return found;
}

std::string OutputPublisherWatch::warning(const std::string& topic, const std::vector<std::string>& others)
{
  std::ostringstream text;
  text << "output topic " << topic << " has another publisher:";
  for (const std::string& node : others)
    text << " " << node;
  text << "; its subscribers receive both streams (a bag holding this node's recorded outputs? play only the "
          "inputs: replay.launch remaps the recorded outputs to /recorded/...)";
  return text.str();
}

void OutputPublisherWatch::start(ros::NodeHandle& nh)
{
  timer_ = nh.createWallTimer(ros::WallDuration(kPollPeriodSec), [this](const ros::WallTimerEvent&) { poll(); });
}

void OutputPublisherWatch::poll()
{
  XmlRpc::XmlRpcValue request;
  XmlRpc::XmlRpcValue response;
  XmlRpc::XmlRpcValue payload;
  request[0] = own_node_;
  if (!ros::master::execute("getSystemState", request, response, payload, false))
    return;
  for (const auto& entry : newForeignPublishers(publishersOf(payload)))
    ROS_WARN_STREAM("physics_mapper: " << warning(entry.first, entry.second));
}

}  // namespace physics_mapper
