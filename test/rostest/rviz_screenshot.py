#!/usr/bin/env python3
"""rviz with config/trajectory.rviz, under Xvfb, on a short simulated run: the
screenshot shows the ground-truth, wheel-odometry and filtered paths (pixels in
their colours, away from the background). The screenshot is kept with the test
results (and copied to $WCL_SCREENSHOT when set, for the README)."""
import os
import shutil
import subprocess
import tempfile
import time
import unittest

import numpy as np
import rospy
from nav_msgs.msg import Odometry, Path
from PIL import Image

import junit_runner
from driver_test_support import TopicCollector, wait_for

# Path colours of trajectory.rviz (RGB) and how many pixels of each a visible path makes at least.
PATH_COLOURS = {'ground truth': (255, 255, 255), 'wheel odometry': (255, 60, 60), 'filtered': (0, 170, 255)}
MIN_PIXELS = 100
COLOUR_TOLERANCE = 40


def free_display():
    for number in range(90, 200):
        if not os.path.exists('/tmp/.X%d-lock' % number) and not os.path.exists('/tmp/.X11-unix/X%d' % number):
            return number
    raise RuntimeError('no free X display number')


BACKGROUND = (40, 40, 48)


def matches(pixels, colour, tolerance=COLOUR_TOLERANCE):
    return np.all(np.abs(pixels.astype(int) - np.array(colour)) <= tolerance, axis=-1)


def scene(pixels):
    """The 3D view only (the bounding box of the background colour): rviz's own
    panels are white and grey and must not count as a white path."""
    background = matches(pixels, BACKGROUND, 6)
    columns = np.nonzero(background.mean(axis=0) > 0.5)[0]
    rows = np.nonzero(background[:, columns].mean(axis=1) > 0.5)[0] if len(columns) else columns
    if not len(columns) or not len(rows):
        return pixels[:0, :0]
    return pixels[rows.min():rows.max() + 1, columns.min():columns.max() + 1]


class RvizScreenshot(unittest.TestCase):
    def setUp(self):
        self.processes = []
        self.workdir = tempfile.mkdtemp(prefix='wcl_rviz_')

    def tearDown(self):
        for process in reversed(self.processes):
            process.terminate()
            try:
                process.wait(10)
            except subprocess.TimeoutExpired:
                process.kill()
        shutil.rmtree(self.workdir, ignore_errors=True)

    def start(self, command, environment):
        process = subprocess.Popen(command, env=environment, stdout=open(os.path.join(self.workdir, 'log'), 'ab'),
                                   stderr=subprocess.STDOUT)
        self.processes.append(process)
        return process

    def test_paths_render(self):
        display = ':%d' % free_display()
        environment = dict(os.environ, DISPLAY=display, LIBGL_ALWAYS_SOFTWARE='1')
        self.start(['Xvfb', display, '-screen', '0', '1000x720x24', '-nolisten', 'tcp'], environment)
        self.assertTrue(wait_for(lambda: os.path.exists('/tmp/.X11-unix/X%s' % display[1:]), 10.0), 'Xvfb')
        rviz = self.start(['rviz', '-d', rospy.get_param('~config'), '-f', 'odom'], environment)
        truth = TopicCollector('/ground_truth/odom', Odometry)
        filtered_path = TopicCollector('/paths/odometry/filtered', Path)
        self.assertTrue(truth.wait_for_count(1, 60.0), 'the simulator never started')
        # Two sides and a turn of the square: ~25 s simulated.
        self.assertTrue(wait_for(lambda: truth.last() and truth.last().header.stamp.to_sec() -
                                 truth.messages[0].header.stamp.to_sec() > 25.0, 90.0))
        self.assertTrue(filtered_path.wait_for_count(1, 10.0))
        time.sleep(2.0)  # a few rviz frames at 10 Hz
        self.assertIsNone(rviz.poll(), 'rviz exited: %s' % open(os.path.join(self.workdir, 'log')).read()[-2000:])
        screenshot = os.path.join(self.workdir, 'trajectory.png')
        subprocess.check_call(['import', '-display', display, '-window', 'root', screenshot], env=environment)
        results = os.path.join(os.environ.get('ROS_HOME', os.path.expanduser('~/.ros')), 'test_results',
                               'wheelchair_localization')
        os.makedirs(results, exist_ok=True)
        shutil.copy(screenshot, os.path.join(results, 'rviz_trajectory.png'))
        if os.environ.get('WCL_SCREENSHOT'):
            shutil.copy(screenshot, os.environ['WCL_SCREENSHOT'])
        view = scene(np.asarray(Image.open(screenshot).convert('RGB')))
        counts = {name: int(matches(view, colour).sum()) for name, colour in PATH_COLOURS.items()}
        rospy.loginfo('path pixels: %s', counts)
        for name, count in counts.items():
            self.assertGreaterEqual(count, MIN_PIXELS, '%s path: %d pixels in its colour' % (name, count))
        self.assertGreater(view.shape[0] * view.shape[1], 200 * 200, 'no 3D view found')
        self.assertGreater(matches(view, BACKGROUND, 6).mean(), 0.5)  # a scene, not a blank or error screen


if __name__ == '__main__':
    rospy.init_node('rviz_screenshot_test')
    junit_runner.run(RvizScreenshot, 'rviz_screenshot')
