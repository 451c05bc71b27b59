"""What a driver process declines to import, called by the driver scripts before anything imports rospy.

genpy (under rospy) imports numpy if it can, only to accept numpy scalars as message fields; the drivers
never hand it one, and numpy costs each driver process some 15 MB of its ~50 (issue 17: at most 40 MB a
driver). Declining it makes genpy's own `except ImportError` fallback take over. A driver module that
needed numpy would fail to import at start-up, loudly (test_lean_drivers.py imports each of them so).
"""
import sys


def decline_numpy():
    """Makes `import numpy` raise ImportError in this process, unless it is already imported."""
    if 'numpy' not in sys.modules:
        sys.modules['numpy'] = None
