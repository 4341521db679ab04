from glob import glob

from setuptools import find_packages, setup

package_name = 'cpg_generator'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    description='Matsuoka and Van der Pol CPGs, oscillator_lab and cpg_node.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'cpg_node = cpg_generator.cpg_node:main',
            'oscillator_lab = cpg_generator.oscillator_lab:main',
        ],
    },
)
