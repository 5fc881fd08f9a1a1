#!/usr/bin/env python3
"""A node whose navigation.yaml section lacks one parameter exits non-zero naming it (no code
default stands in). The node runs under another name with a copy of its section less that one
key, so the real section and the other nodes' stay as loaded."""
import subprocess
import unittest

import roslib.packages
import rospy
import rostest

# node file, its section in navigation.yaml, the parameter left out
CASES = [('odometry_node.py', 'odometry_node', 'odom_frame'),
         ('odometry_node.py', 'odometry_node', 'encoder_timeout'),
         ('steering_node.py', 'steering_node', 'watchdog_rate'),
         ('reactive_navigator.py', 'reactive_navigator', 'frame_id')]


class MissingParameters(unittest.TestCase):

    def test_each_node_names_the_missing_parameter(self):
        for node_file, section, key in CASES:
            name = 'missing_%s' % key
            params = rospy.get_param('/' + section)
            self.assertIn(key, params, 'navigation.yaml has no %s/%s' % (section, key))
            del params[key]
            rospy.set_param('/' + name, params)
            node = roslib.packages.find_node('andabata_navigation', node_file)
            self.assertTrue(node, '%s not found (workspace not built?)' % node_file)
            proc = subprocess.run([node[0], '__name:=' + name], stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, timeout=60)
            output = proc.stdout.decode(errors='replace')
            self.assertNotEqual(proc.returncode, 0, output)
            self.assertIn('missing parameter', output)
            self.assertIn("'~%s'" % key, output)


if __name__ == '__main__':
    rospy.init_node('missing_params_test')
    rostest.rosrun('andabata_navigation', 'missing_params', MissingParameters)
