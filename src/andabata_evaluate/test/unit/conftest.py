import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = os.path.dirname(os.path.dirname(HERE))
# The core without a catkin build (pytest from the source tree); the workers of a LocalCluster
# inherit the environment, so they import it too.
sys.path.insert(0, os.path.join(PACKAGE, 'src'))
os.environ['PYTHONPATH'] = os.pathsep.join(
    p for p in (os.path.join(PACKAGE, 'src'), HERE, os.environ.get('PYTHONPATH')) if p)
