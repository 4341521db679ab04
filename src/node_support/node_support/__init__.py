"""What the nodes of the CPG biped share (rclpy-side helpers, no control math).

- :mod:`node_support.parameters`: ROS 2 parameters declared from a spec table and validated
  by the core's own validator.
- :mod:`node_support.sync`: pairing the inputs of one control tick by their stamps.
- :mod:`node_support.joints`: the joint-name contract (pure Python, imported by the cores).
- :mod:`node_support.spec`: the one parameter schema (ParameterSpec) and its validator.
- :mod:`node_support.messages`: the input checks the loop nodes share.
- :mod:`node_support.stance`: the one stance rule (pure Python, used by the cores and the
  simulator's gait monitor).
"""
