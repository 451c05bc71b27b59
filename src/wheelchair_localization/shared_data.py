"""Where the real captures for tests live (../shared/data next to the repository).

They are not part of the repository: tests that need them skip, saying why,
when they are absent. WHEELCHAIR_SHARED_DATA overrides the location.
"""
import os

_PACKAGE_DIR = os.path.dirname(os.path.realpath(__file__))
REPOSITORY_ROOT = os.path.dirname(os.path.dirname(_PACKAGE_DIR))


def shared_data_dir():
    return os.environ.get('WHEELCHAIR_SHARED_DATA',
                          os.path.join(os.path.dirname(REPOSITORY_ROOT), 'shared', 'data'))


def shared_data_file(*parts):
    """Returns (path, None) if the file exists, else (None, reason to skip)."""
    path = os.path.join(shared_data_dir(), *parts)
    if os.path.isfile(path):
        return path, None
    return None, ('real capture %s is absent (the repository does not carry ../shared/data; '
                  'set WHEELCHAIR_SHARED_DATA to its location)' % path)
