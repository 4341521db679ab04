from glob import glob

from setuptools import find_packages, setup

package_name = 'biped_sim'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/models', glob('models/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    description='MuJoCo model of the thesis biped and biped_sim_node.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'biped_sim_node = biped_sim.biped_sim_node:main',
            'urdf = biped_sim.urdf:main',
        ],
    },
)
