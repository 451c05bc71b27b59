"""One simulated run: the chair's true motion along a route and the three
devices' byte streams, advanced in fixed steps of simulated time. The ROS node
(simulator_node) only moves these bytes to pseudo-terminals and publishes the
clock and the ground truth. ROS-free.
"""
import math
from collections import namedtuple

import numpy as np

from wheelchair_localization.sim import terrain
from wheelchair_localization.sim.chair_motion import ChairMotion, TruePose
from wheelchair_localization.sim.device_emulators import EncoderBoardEmulator, OrientusEmulator
from wheelchair_localization.sim.error_models import WheelTravelModel
from wheelchair_localization.sim.gps_emulator import Bu353Emulator

ChairGeometry = namedtuple('ChairGeometry', 'wheel_base_m encoder_wheel_diameter_m counts_per_revolution '
                                            'gps_antenna_offset_m')
DEFAULT_GEOMETRY = ChairGeometry(0.56, 0.12446, 128, (-0.25, 0.0, 1.1))
DeviceOutput = namedtuple('DeviceOutput', 'encoders imu gps')
GroundTruth = namedtuple('GroundTruth', 't_s pose linear_velocity_mps angular_velocity_radps segment_index')


class ChairSimulator(object):
    def __init__(self, route, seed, wheel_errors, imu_errors, gps_errors, geometry=DEFAULT_GEOMETRY,
                 step_s=0.005, with_gps=None, settle_s=3.0):
        self.route = route
        self.step_s = step_s
        self.settle_s = settle_s
        self.geometry = geometry
        # One generator per error source: adding a draw to one model leaves the others' streams unchanged.
        # (SeedSequence children depend on their index only: a fourth stream leaves the first three as they were.)
        streams = np.random.SeedSequence(seed).spawn(4)
        self.motion = ChairMotion(route, start=TruePose(*route.start))
        self.wheels = WheelTravelModel(wheel_errors, geometry.wheel_base_m, geometry.encoder_wheel_diameter_m,
                                       geometry.counts_per_revolution, np.random.default_rng(streams[0]))
        self.board = EncoderBoardEmulator(geometry.counts_per_revolution)
        self.imu = OrientusEmulator(imu_errors, np.random.default_rng(streams[1]), route.environment == 'indoor')
        self.with_gps = route.environment == 'outdoor' if with_gps is None else with_gps
        self.gps = Bu353Emulator(gps_errors, np.random.default_rng(streams[2]), route.origin) if self.with_gps \
            else None
        self.fault_rng = np.random.default_rng(streams[3])  # garbage bytes of injected faults
        self.t_s = 0.0
        self._finished_at_s = None
        self.truth = GroundTruth(0.0, self.motion.pose, 0.0, 0.0, 0)

    @property
    def finished(self):
        return self._finished_at_s is not None and self.t_s >= self._finished_at_s + self.settle_s

    def antenna_enu_m(self, pose):
        dx, dy, dz = self.geometry.gps_antenna_offset_m
        if pose.roll_rad != 0.0 or pose.pitch_rad != 0.0:  # the mast leans with the chair on a slope
            offset = terrain.body_to_world(pose.roll_rad, pose.pitch_rad, pose.yaw_rad).dot((dx, dy, dz))
            return np.array([pose.x_m, pose.y_m, pose.z_m]) + offset
        c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
        return np.array([pose.x_m + c * dx - s * dy, pose.y_m + s * dx + c * dy, pose.z_m + dz])

    def step(self):
        """Advance one step; returns the DeviceOutput bytes the step produced."""
        dt = self.step_s
        index = self.motion.segment_index
        sample = self.motion.step(dt)
        self.t_s += dt
        if self.motion.finished and self._finished_at_s is None:
            self._finished_at_s = self.t_s
        segment = sample.segment
        surface = segment.surface if segment is not None else 'smooth'
        obstructed = segment is not None and segment.gps_view == 'obstructed'
        self.board.add_counts(self.wheels.counts(sample.distance_m, sample.heading_change_rad, segment))
        self.imu.update(dt, sample.pose, sample.linear_velocity_mps, sample.angular_velocity_radps,
                        sample.linear_acceleration_mps2, surface, sample.body_rates_radps)
        self.truth = GroundTruth(self.t_s, sample.pose, sample.linear_velocity_mps, sample.angular_velocity_radps,
                                 index)
        gps_bytes = b''
        if self.gps is not None:
            self.gps.update(dt, obstructed)
        if self.gps is not None and self.gps.epoch_due(self.t_s):  # once a second: the antenna only then
            yaw = sample.pose.yaw_rad
            velocity = (sample.linear_velocity_mps * math.cos(yaw), sample.linear_velocity_mps * math.sin(yaw))
            gps_bytes = self.gps.output(self.t_s, self.antenna_enu_m(sample.pose), velocity, obstructed)
        return DeviceOutput(self.board.output(self.t_s), self.imu.output(self.t_s), gps_bytes)
