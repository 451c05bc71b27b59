#!/usr/bin/env python3
"""An invalid parameter stops ekf_node with a message naming it; an unsupported
or unknown one is reported by name at start-up, never silently ignored."""
import subprocess
import time
import unittest

import rospy

import junit_runner

VALID = {
    'odom0': 'wheel/odom',
    'odom0_config': [False] * 6 + [True, True, False, False, False, True] + [False] * 3,
}


def run_ekf_node(name, parameters, run_for_s=None):
    rospy.delete_param('/' + name) if rospy.has_param('/' + name) else None
    for key, value in parameters.items():
        rospy.set_param('/%s/%s' % (name, key), value)
    process = subprocess.Popen(['rosrun', 'wheelchair_localization', 'ekf_node', '__name:=' + name],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    if run_for_s is not None:
        time.sleep(run_for_s)
        process.terminate()
    output, _ = process.communicate(timeout=30)
    return process.returncode, output


class EkfNodeBadParameters(unittest.TestCase):
    def check_rejected(self, name, override, parameter, phrase):
        parameters = dict(VALID)
        parameters.update(override)
        code, output = run_ekf_node(name, parameters)
        self.assertEqual(code, 2, output)
        self.assertIn("parameter '%s'" % parameter, output)
        self.assertIn(phrase, output)

    def test_config_of_wrong_length(self):
        self.check_rejected('bad_config', {'odom0_config': [True] * 14}, 'odom0_config', 'must have 15 booleans')

    def test_negative_process_variance(self):
        diagonal = [0.05] * 15
        diagonal[5] = -0.1
        self.check_rejected('bad_noise', {'process_noise_covariance': diagonal}, 'process_noise_covariance',
                            'negative variance')

    def test_unknown_frame_relation(self):
        self.check_rejected('bad_world', {'world_frame': 'earth'}, 'world_frame', 'must equal map_frame')

    def test_frequency_out_of_range(self):
        self.check_rejected('bad_frequency', {'frequency': -5.0}, 'frequency', 'must be a finite number in')

    def test_unknown_event_loop(self):
        self.check_rejected('bad_loop', {'event_loop': 'timer'}, 'event_loop', "must be 'network_thread' or 'roscpp'")

    def test_non_number_in_matrix(self):
        self.check_rejected('bad_matrix', {'initial_estimate_covariance': ['a'] * 15},
                            'initial_estimate_covariance[0]', 'must be a number')

    def test_wheelchair_options_name_their_sensor_and_conflicts(self):
        self.check_rejected('bad_gps_sensor', {'gps_bias_estimation': True, 'chair_gps_sensor': 'odom7'},
                            'chair_gps_sensor', 'not a configured sensor')
        self.check_rejected('bad_gate', {'gps_bias_estimation': True, 'chair_gps_sensor': 'odom0',
                                         'gps_innovation_gate': 0.1},
                            'gps_innovation_gate', 'must be a finite number in')
        self.check_rejected('bad_smoothing', {'diff_drive_constraint': True, 'smooth_lagged_data': True},
                            'smooth_lagged_data', 'cannot be combined')

    def test_unsupported_and_unknown_parameters_are_named(self):
        parameters = dict(VALID)
        parameters.update({'use_control': True, 'odom0_nodlay': True, 'twist3': 'x', 'frequencyy': 3,
                           'transform_timeout': 0.2})
        code, output = run_ekf_node('reports_ignored', parameters, run_for_s=3.0)
        self.assertIn('use_control: a robot_localization parameter ekf_node does not support yet', output)
        self.assertIn('odom0_nodlay: not a parameter of ekf_node', output)
        self.assertIn('twist3: sensor numbering must be contiguous', output)
        self.assertIn('frequencyy: not a parameter of ekf_node', output)
        # transform_timeout is honoured (a measurement waits that long for its transform): not reported.
        self.assertNotIn('transform_timeout', output)


if __name__ == '__main__':
    rospy.init_node('ekf_node_bad_parameters')
    junit_runner.run(EkfNodeBadParameters, 'ekf_node_bad_parameters')
