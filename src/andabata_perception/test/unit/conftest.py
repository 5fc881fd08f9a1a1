import os
import sys

# The tests import helpers from each other (test_point_classification uses the synthetic data
# of test_traversability_forest).
sys.path.insert(0, os.path.dirname(__file__))
