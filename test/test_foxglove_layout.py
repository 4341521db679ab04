"""docs/foxglove_layout.json, the layout the README tells Foxglove users to import: valid JSON,
its 3D panel draws the robot from /robot_description and follows a frame of the URDF, and every
plotted path names a topic of the bag and a field its message type has (an index into a joint
list names the joint its label says)."""
import json
import re
from pathlib import Path

from biped_sim.model import JOINT_NAMES
from biped_sim.urdf import kinematic_tree
from cpg_generator.params import CPG_JOINT_NAMES
from gait_tools.bag import GRAPH_TOPICS, make_typestore

LAYOUT = Path(__file__).resolve().parents[1] / 'docs' / 'foxglove_layout.json'
PATH = re.compile(r'^(/[\w/]+)\.([\w.]+?)(?:\[(\d+)\])?$')


def _field_type(store, msgtype, field_path):
    """The rosbags field definition at a dotted path of a message type, or None."""
    for name in field_path.split('.'):
        fields = dict(store.fielddefs[msgtype][1])
        if name not in fields:
            return None
        kind = fields[name]
        while kind[0] in (3, 4):      # a sequence or array: its element type
            kind = kind[1][0]
        msgtype = kind[1] if kind[0] == 2 else None
        if msgtype is None:
            return kind
    return kind


def test_the_layout_draws_the_robot_and_plots_fields_that_exist():
    layout = json.loads(LAYOUT.read_text())
    panels = layout['configById']
    three_d = [c for k, c in panels.items() if k.startswith('3D!')]
    assert len(three_d) == 1
    urdf = [layer for layer in three_d[0]['layers'].values()
            if layer['layerId'] == 'foxglove.Urdf']
    assert [(u['sourceType'], u['topic']) for u in urdf] == [('topic', '/robot_description')]
    assert three_d[0]['followTf'] in {link.name for link in kinematic_tree().links}
    store = make_typestore()
    plotted = []
    for key, config in panels.items():
        if not key.startswith('Plot!'):
            continue
        for entry in config['paths']:
            match = PATH.match(entry['value'])
            assert match, entry['value']
            topic, field, index = match.groups()
            assert topic in GRAPH_TOPICS, topic
            assert _field_type(store, GRAPH_TOPICS[topic], field) is not None, entry['value']
            if topic in ('/joint_states', '/cpg/joint_targets') and field == 'position':
                names = JOINT_NAMES if topic == '/joint_states' else CPG_JOINT_NAMES
                assert names[int(index)] in entry['label'], entry
            plotted.append(topic)
    # the hip against its CPG target, the four CPG outputs, the forward speed
    assert {'/joint_states', '/cpg/joint_targets', '/cpg/state', '/gait/status'} <= set(plotted)
    # every panel the layout places exists, and every panel is placed
    placed = re.findall(r'"((?:3D|Plot)![^"]+)"', json.dumps(layout['layout']))
    assert sorted(placed) == sorted(panels)
