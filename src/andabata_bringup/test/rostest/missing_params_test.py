#!/usr/bin/env python3
"""A node of the stack whose section of navigation.yaml or perception.yaml lacks one parameter
stops, naming it (no code default stands in): the Python nodes exit non-zero, the C++ nodes
too, and a C++ nodelet asks its manager to shut down. Each runs under another name with a copy
of its section less that one key, so the real sections stay as loaded."""
import subprocess
import unittest

import roslib.packages
import rospy
import rostest

PYTHON = "missing parameter '~{key}'"
CPP = "{section}: parameter '/{name}/{key}' not set"
# package, executable [+ arguments], its section, the parameter left out, what it says
CASES = [('andabata_navigation', ['odometry_node.py'], 'odometry_node', 'odom_frame', PYTHON),
         ('andabata_navigation', ['odometry_node.py'], 'odometry_node', 'encoder_timeout', PYTHON),
         ('andabata_navigation', ['steering_node.py'], 'steering_node', 'watchdog_rate', PYTHON),
         ('andabata_navigation', ['reactive_navigator_node.py'], 'reactive_navigator', 'frame_id',
          PYTHON),
         ('andabata_perception', ['scan_assembler'], 'scan_assembler', 'min_scans', CPP),
         ('andabata_perception', ['feature_extractor'], 'feature_extractor', 'neighbours', CPP),
         ('nodelet', ['nodelet', 'standalone', 'andabata_perception/ScanAssembler'],
          'scan_assembler', 'tf_wait', CPP),
         ('nodelet', ['nodelet', 'standalone', 'andabata_perception/FeatureExtractor'],
          'feature_extractor', 'search_radius', CPP)]


class MissingParameters(unittest.TestCase):

    def test_each_node_names_the_missing_parameter(self):
        for package, command, section, key, says in CASES:
            name = 'missing_%s' % key
            params = rospy.get_param('/' + section)
            self.assertIn(key, params, 'the YAML has no %s/%s' % (section, key))
            del params[key]
            rospy.set_param('/' + name, params)
            node = roslib.packages.find_node(package, command[0])
            self.assertTrue(node, '%s not found (workspace not built?)' % command[0])
            proc = subprocess.run(node[:1] + command[1:] + ['__name:=' + name],
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=60)
            output = proc.stdout.decode(errors='replace')
            self.assertIn(says.format(section=section, name=name, key=key), output)
            if package != 'nodelet':
                self.assertNotEqual(proc.returncode, 0, output)


if __name__ == '__main__':
    rospy.init_node('missing_params_test')
    rostest.rosrun('andabata_bringup', 'missing_params', MissingParameters)
