/**
 * @file mapper_nodelet.h
 * @brief physics_mapper/PhysicsMapperNodelet: the node's MapperNode in a nodelet manager.
 */
#pragma once

#include <nodelet/nodelet.h>

#include <memory>

#include "physics_mapper/ros/mapper_node.h"

namespace physics_mapper
{
/**
 * @brief The same MapperNode as physics_mapper_node, owned by a nodelet: topics, service,
 * parameters and tf under the nodelet's name. Input messages from other nodelets of the same
 * manager arrive without serialisation. Callbacks run on the nodelet's single-threaded queue;
 * searches on MapperNode's own threads, as in the node.
 *
 * A bad parameter logs a FATAL message naming the full key (as the node does) and leaves the
 * nodelet without a MapperNode; the manager and its other nodelets keep running.
 */
class MapperNodelet : public nodelet::Nodelet
{
 public:
  MapperNodelet() = default;
  ~MapperNodelet() override = default;

 private:
  void onInit() override;

  std::unique_ptr<MapperNode> node_;
};

}  // namespace physics_mapper
