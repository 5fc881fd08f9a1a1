#!/usr/bin/env python3
"""Starts the classifier node with a model path that does not exist: it must exit non-zero
with a message naming the file and the command that rebuilds it; and without parameters:
it must exit naming the first one missing."""
import subprocess
import unittest

import roslib.packages
import rospy
import rostest


class NoModel(unittest.TestCase):

    def test_refuses_to_start(self):
        missing = '/nonexistent/andabata/forest.pkl.gz'
        node = roslib.packages.find_node('andabata_perception', 'traversability_classifier_node.py')
        self.assertTrue(node, 'traversability_classifier_node.py not found (workspace not built?)')
        proc = subprocess.run([node[0], '__name:=classifier_no_model', '_model:=' + missing,
                               '_training_data:=data/training_data.npz'],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=50)
        output = proc.stdout.decode(errors='replace')
        self.assertNotEqual(proc.returncode, 0, output)
        self.assertIn(missing, output)
        self.assertIn('train_model.py fit', output)

    def test_refuses_to_start_without_its_parameters(self):
        # no code default stands in for perception.yaml's model path
        node = roslib.packages.find_node('andabata_perception', 'traversability_classifier_node.py')
        proc = subprocess.run([node[0], '__name:=classifier_no_params'],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=50)
        output = proc.stdout.decode(errors='replace')
        self.assertNotEqual(proc.returncode, 0, output)
        self.assertIn("parameter '~model' not set", output)


if __name__ == '__main__':
    rospy.init_node('no_model_check')
    rostest.rosrun('andabata_perception', 'no_model_check', NoModel)
