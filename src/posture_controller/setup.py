
from setuptools import find_packages, setup

package_name = 'posture_controller'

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
    description='Thesis torque generator, ankle stabilizer, lateral PD: posture_controller_node.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'posture_controller_node = posture_controller.posture_controller_node:main',
        ],
    },
)
