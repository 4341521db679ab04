"""tf2_msgs/msg/TFMessage, the system's (a ROS install) or the workspace's stand-in
(src/tf2_msgs, built where the ROS 2 wheels have none): either way the type ROS 2 Jazzy
publishes /tf with, so bags and live graphs interoperate with a ROS install."""
import json
import os
from pathlib import Path

JAZZY_TF_MESSAGE_HASH = 'RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087'
"""The type hash of tf2_msgs/msg/TFMessage on ROS 2 Jazzy (what `ros2 topic info -v /tf`
shows for a Jazzy node)."""


def _installed(name):
    for prefix in os.environ['AMENT_PREFIX_PATH'].split(os.pathsep):
        path = Path(prefix) / 'share' / 'tf2_msgs' / 'msg' / name
        if path.is_file():
            return path
    raise AssertionError(f'no share/tf2_msgs/msg/{name} on AMENT_PREFIX_PATH')


def test_tf_message_has_the_type_hash_of_ros_2_jazzy():
    description = json.loads(_installed('TFMessage.json').read_text())
    hashes = {h['type_name']: h['hash_string'] for h in description['type_hashes']}
    assert hashes['tf2_msgs/msg/TFMessage'] == JAZZY_TF_MESSAGE_HASH


def test_tf_message_carries_transforms():
    from geometry_msgs.msg import TransformStamped
    from tf2_msgs.msg import TFMessage
    message = TFMessage(transforms=[TransformStamped(child_frame_id='trunk')])
    assert message.transforms[0].child_frame_id == 'trunk'
