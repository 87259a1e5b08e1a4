"""Python packaging for catkin: installs the pure core `bite` and its ROS adapters."""
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['bite', 'bite.ros'],
    package_dir={'': 'src'},
))
