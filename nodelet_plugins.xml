<library path="lib/libphysics_mapper_nodelet">
  <class name="physics_mapper/PhysicsMapperNodelet" type="physics_mapper::MapperNodelet" base_class_type="nodelet::Nodelet">
    <description>physics_mapper_node as a nodelet: the physically consistent map of pose hypotheses.</description>
  </class>
</library>
