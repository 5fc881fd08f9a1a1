# Installs the Python converters beside the generated messages (catkin_python_setup); never call it directly.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=['andabata_msgs'], package_dir={'': 'src'}))
