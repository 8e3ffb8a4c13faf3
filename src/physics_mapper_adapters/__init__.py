"""Adapters from common perception outputs to physics_mapper's inputs (docs/connect_your_detector.md).

ROS-free (numpy, scipy), tested without a ROS graph:

- :mod:`.score_rule`: detection scores to hypothesis probabilities.
- :mod:`.gated_assignment`, :mod:`.identity_tracker`: stable object ids for detections.
- :mod:`.sigma_points`: M hypotheses of a pose and its covariance.
- :mod:`.input_checks`, :mod:`.problems`: the node's checks of a pose and a covariance, and the
  adapters' bad-input counts.
- :mod:`.detection_reader`, :mod:`.detection_adapter`: what the ``detection_adapter`` node does
  with a ``vision_msgs/Detection3DArray``.
- :mod:`.pose_adapter`: what the ``pose_adapter`` node does with a
  ``geometry_msgs/PoseWithCovarianceStamped``.

With ROS: :mod:`.message_classes` (vision_msgs classes without vision_msgs; genmsg, genpy) and
:mod:`.ros_messages` (the results as physics_mapper messages). The nodes are
``scripts/detection_adapter`` and ``scripts/pose_adapter``.
"""
