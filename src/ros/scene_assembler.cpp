#include "physics_mapper/ros/scene_assembler.h"

namespace physics_mapper
{
constexpr double SceneAssembler::kTimeJumpSec;

void SceneAssembler::clear()
{
  objects_.clear();
  static_objects_.clear();
  static_frame_.clear();
  last_receipt_ = ros::Time();
}

bool SceneAssembler::clearOnTimeJump(const std::vector<ObjectHypotheses>& stamped, const ros::Time& receipt)
{
  const ros::Duration jump(kTimeJumpSec);
  bool jumped = !last_receipt_.isZero() && receipt + jump < last_receipt_;
  for (const ObjectHypotheses& msg : stamped)
  {
    const auto stored = objects_.find(msg.object_id);
    const ros::Time stamp = msg.header.stamp.isZero() ? receipt : msg.header.stamp;
    if (stored != objects_.end() && stamp + jump < stored->second.header.stamp)
    {
      jumped = true;
    }
  }
  if (jumped)
  {
    clear();
    ++time_jumps_;
  }
  last_receipt_ = receipt;
  return jumped;
}

void SceneAssembler::store(const ObjectHypotheses& msg, const ros::Time& receipt)
{
  ObjectHypotheses& stored = objects_[msg.object_id];
  stored = msg;
  if (stored.header.stamp.isZero())
  {
    stored.header.stamp = receipt;
  }
}

bool SceneAssembler::addObject(const ObjectHypotheses& msg, const ros::Time& receipt)
{
  const bool jumped = clearOnTimeJump({msg}, receipt);
  store(msg, receipt);
  return jumped;
}

bool SceneAssembler::addScene(const SceneHypotheses& msg, const ros::Time& receipt)
{
  const ros::Time stamp = msg.header.stamp.isZero() ? receipt : msg.header.stamp;
  std::vector<ObjectHypotheses> filled = msg.objects;
  for (ObjectHypotheses& object : filled)
  {
    if (object.header.frame_id.empty())
    {
      object.header.frame_id = msg.header.frame_id;
    }
    if (object.header.stamp.isZero())
    {
      object.header.stamp = stamp;
    }
  }
  // One decision for the whole message, so that a jump seen at its second object does not
  // clear its first.
  const bool jumped = clearOnTimeJump(filled, receipt);
  for (const ObjectHypotheses& object : filled)
  {
    store(object, receipt);
  }
  static_objects_ = msg.static_objects;
  static_frame_ = msg.header.frame_id;
  return jumped;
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
