#include "physics_mapper/ros/scene_assembler.h"

namespace physics_mapper
{
void SceneAssembler::addObject(const ObjectHypotheses& msg, const ros::Time& receipt)
{
  ObjectHypotheses& stored = objects_[msg.object_id];
  stored = msg;
  if (stored.header.stamp.isZero())
  {
    stored.header.stamp = receipt;
  }
}

void SceneAssembler::addScene(const SceneHypotheses& msg, const ros::Time& receipt)
{
  const ros::Time stamp = msg.header.stamp.isZero() ? receipt : msg.header.stamp;
  for (const ObjectHypotheses& object : msg.objects)
  {
    ObjectHypotheses filled = object;
    if (filled.header.frame_id.empty())
    {
      filled.header.frame_id = msg.header.frame_id;
    }
    if (filled.header.stamp.isZero())
    {
      filled.header.stamp = stamp;
    }
    addObject(filled, receipt);
  }
  static_objects_ = msg.static_objects;
  static_frame_ = msg.header.frame_id;
}

SceneHypotheses SceneAssembler::assemble(std::vector<std::string>* dropped)
{
  ros::Time newest;
  for (const auto& entry : objects_)
  {
    newest = std::max(newest, entry.second.header.stamp);
  }
  if (max_age_sec_ > 0.0 && newest.toSec() > max_age_sec_)
  {
    const ros::Time oldest_kept = newest - ros::Duration(max_age_sec_);
    for (auto it = objects_.begin(); it != objects_.end();)
    {
      if (it->second.header.stamp < oldest_kept)
      {
        if (dropped != nullptr)
        {
          dropped->push_back(it->first);
        }
        it = objects_.erase(it);
      }
      else
      {
        ++it;
      }
    }
  }
  SceneHypotheses scene;
  scene.header.stamp = newest;
  scene.header.frame_id = static_frame_;
  scene.static_objects = static_objects_;
  scene.objects.reserve(objects_.size());
  for (const auto& entry : objects_)
  {
    scene.objects.push_back(entry.second);
  }
  return scene;
}

}  // namespace physics_mapper
