"""The driver processes stay lean (issue 17): each driver module imports, and its node starts far enough to
read its parameters, with numpy declined (drivers/lean_imports.py), and none of them pulls in tf2_ros or
numpy behind the driver's back."""
import os
import subprocess
import sys

import pytest

DRIVER_MODULES = ('encoder_odometry_node', 'orientus_node', 'nmea_gps_node')
SCRIPTS_DIR = os.path.join(os.path.dirname(__file__), '..', '..', 'scripts')

PROBE = '''
import sys
from wheelchair_localization.drivers.lean_imports import decline_numpy
decline_numpy()
from wheelchair_localization.drivers import {module} as node
from wheelchair_localization.parameters import ParameterReader
node.load_parameters(ParameterReader(lambda name, default=None: default))
print(sorted(m for m in ('numpy', 'tf2_ros') if sys.modules.get(m) is not None))
# VmRSS, not ru_maxrss: the latter carries the forking parent's peak across exec.
print([int(l.split()[1]) / 1024.0 for l in open('/proc/self/status') if l.startswith('VmRSS:')][0])
'''


@pytest.mark.parametrize('module', DRIVER_MODULES)
def test_driver_imports_and_reads_parameters_without_numpy(module):
    result = subprocess.run([sys.executable, '-c', PROBE.format(module=module)], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0, result.stderr
    loaded, rss_mb = result.stdout.split('\n')[:2]
    assert loaded == '[]'
    # Python, rospy and the messages come to about 32 MB here; the target for a running driver is 40.
    assert float(rss_mb) < 38.0, 'the %s import chain grew to %s MB' % (module, rss_mb)


@pytest.mark.parametrize('script', ('encoder_odometry', 'orientus_driver', 'nmea_gps_driver'))
def test_driver_script_declines_numpy_before_importing_its_node(script):
    with open(os.path.join(SCRIPTS_DIR, script)) as handle:
        text = handle.read()
    assert text.index('decline_numpy()') < text.index('_node import main')


def test_decline_numpy_leaves_an_imported_numpy_alone():
    probe = 'import numpy\nfrom wheelchair_localization.drivers.lean_imports import decline_numpy\n' \
            'decline_numpy()\nimport numpy.linalg\nprint(numpy.linalg.norm([3.0, 4.0]))'
    result = subprocess.run([sys.executable, '-c', probe], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0 and result.stdout.strip() == '5.0', result.stderr
