from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['wheelchair_localization', 'wheelchair_localization.protocols',
              'wheelchair_localization.kinematics', 'wheelchair_localization.drivers',
              'wheelchair_localization.imu', 'wheelchair_localization.gps', 'wheelchair_localization.sim',
              'wheelchair_localization.visualization', 'wheelchair_localization.evaluation',
              'wheelchair_localization.calibration', 'wheelchair_localization.bringup'],
    package_dir={'': 'src'},
))
