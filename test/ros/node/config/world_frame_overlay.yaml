# An overlay that sets its own world frame (world_frame_overlay.test): physics_mapper.launch
# must keep it when its world_frame argument is not given.
world_frame: odom
