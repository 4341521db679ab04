
from setuptools import find_packages, setup

package_name = 'gait_tools'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    description='Walking harness, parameter search, recorder, report and inspection tools.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'gait_eval = gait_tools.gait_eval:main',
            'gait_report = gait_tools.gait_report:main',
            'gait_search = gait_tools.gait_search:main',
            'recorder_node = gait_tools.recorder_node:main',
            'topic_echo = gait_tools.topic_echo:main',
            'cmd_vel_pub = gait_tools.cmd_vel_pub:main',
            'bag_info = gait_tools.bag_info:main',
            'composed_graph = gait_tools.composed_graph:main',
            'thesis_report = gait_tools.thesis_report:main',
        ],
    },
)
