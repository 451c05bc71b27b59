"""The line every published figure carries: the command, commit, date and machine that produced it."""
import os
import platform
import subprocess
import sys
import time

from wheelchair_localization.sim.offline_run import PACKAGE_DIR


def commit():
    """The repository's commit, '+changes' when the tree differs from it ('unknown' outside git)."""
    try:
        head = subprocess.run(['git', '-C', PACKAGE_DIR, 'rev-parse', '--short', 'HEAD'], stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL, universal_newlines=True, check=True).stdout.strip()
        dirty = subprocess.run(['git', '-C', PACKAGE_DIR, 'status', '--porcelain', '--untracked-files=no'],
                               stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, universal_newlines=True).stdout
        return head + ('+changes' if dirty.strip() else '')
    except (OSError, subprocess.CalledProcessError):
        return 'unknown'


def cpu_model():
    try:
        with open('/proc/cpuinfo') as cpuinfo:
            for line in cpuinfo:
                if line.startswith('model name'):
                    return line.split(':', 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or 'unknown CPU'


def line(command=None):
    return 'command: %s | commit: %s | date: %s | machine: %s, %s, %d cores' % (
        command or ' '.join(sys.argv), commit(), time.strftime('%Y-%m-%d %H:%M %Z'), os.uname().nodename,
        cpu_model(), os.cpu_count() or 0)
