"""Python packaging for catkin: installs the pure core `bite` and its ROS adapters."""
from setuptools import find_packages, setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    # every subpackage (bite.engine was missing from the install space when listed by hand)
    packages=find_packages('src', include=['bite', 'bite.*']),
    package_dir={'': 'src'},
))
