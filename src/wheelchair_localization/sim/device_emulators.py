"""The three devices as the simulator emulates them: each turns the chair's
true motion (plus its error model) into the bytes the real device sends. The
drivers read these bytes from pseudo-terminals exactly as from the hardware.
ROS-free; every emulator is driven by `output(t_s, ...)` -> bytes.
"""
import math

import numpy as np

from wheelchair_localization.kinematics.angles import wrap_angle_rad
from wheelchair_localization.protocols import anpp, anpp_device, galileo
from wheelchair_localization.protocols.anpp import RawSensors, SystemState
from wheelchair_localization.sim import terrain
from wheelchair_localization.sim.error_models import EventProcess, MagneticDisturbance

GRAVITY_MPS2 = 9.80665


class EncoderBoardEmulator(object):
    """The Galileo board: x4 counts of both skate wheels, framed every period."""

    def __init__(self, counts_per_revolution=128, period_s=0.02):
        self.counts_per_revolution = counts_per_revolution
        self.period_s = period_s
        self.counts = [0.0, 0.0]  # real-valued: the board reports whole counts (quantisation)
        self.sequence = 0
        self.next_frame_s = 0.0
        self.booted = False
        self.boot_time_s = 0.0  # board time counts from here
        self.silent_until_s = -1.0
        self.reboots = 0

    def reboot(self, t_s, silent_s):
        """A reset: nothing for silent_s (what the wheels do meanwhile is lost), then a boot frame and
        counts, sequence and board time from zero."""
        self.silent_until_s = t_s + silent_s
        self.counts = [0.0, 0.0]
        self.sequence = 0
        self.booted = False
        self.boot_time_s = self.next_frame_s = t_s + silent_s
        self.reboots += 1

    def add_counts(self, increments):
        self.counts[0] += increments[0]
        self.counts[1] += increments[1]

    def output(self, t_s):
        if t_s + 1e-9 < self.silent_until_s:
            self.counts = [0.0, 0.0]  # the board is resetting: these counts are never seen
            return b''
        data = b''
        if not self.booted:
            data += galileo.encode_boot(self.counts_per_revolution, int(round(self.period_s * 1e6)))
            self.booted = True
        while t_s + 1e-9 >= self.next_frame_s:
            left, right = (int(math.floor(c)) for c in self.counts)
            data += galileo.encode_counts(self.sequence, int((self.next_frame_s - self.boot_time_s) * 1e6),
                                          left, right)
            self.sequence += 1
            self.next_frame_s += self.period_s
        return data


class OrientusEmulator(object):
    """An Orientus AHRS: answers the host's configuration packets, and sends the
    packets it was asked for at the periods it was asked for. Until configured,
    the factory setting: system state at 50 Hz."""

    FILTER_STATUS = anpp.FILTER_STATUS_ORIENTATION_INITIALISED | anpp.FILTER_STATUS_HEADING_INITIALISED | \
        anpp.FILTER_STATUS_MAGNETIC_HEADING_ACTIVE
    EARTH_FIELD_NED_MGAUSS = (280.0, 45.0, -480.0)  # southern hemisphere: field points up
    ACCELEROMETER_RANGE_MPS2 = 16 * GRAVITY_MPS2
    SENT_IDS = (anpp.ID_SYSTEM_STATE, anpp.ID_STATUS, anpp.ID_EULER, anpp.ID_EULER_STD_DEV, anpp.ID_RAW_SENSORS)
    NORMALS_PER_SAMPLE = 10  # what update() draws: the bias walk's three, the heading's, the accelerometer's and gyro's

    def __init__(self, errors, rng, indoor=True, unix_time_start_s=1797235200):
        self.errors = errors
        self.rng = rng
        self.power_cycle()
        gyro_bias_frd = rng.normal(0.0, errors.gyro_bias_std_radps, 3)
        if errors.gyro_turn_on_bias_radps > 0.0:  # drawn only when set: the default stream stays as it was
            gyro_bias_frd += errors.gyro_turn_on_bias_radps * rng.choice((-1.0, 1.0), 3)
        self._gyro_bias_frd = gyro_bias_frd.tolist()  # plain floats: it walks at every step
        amplitude = errors.indoor_disturbance_amplitude_rad if indoor else errors.outdoor_disturbance_amplitude_rad
        self.disturbance = MagneticDisturbance(amplitude, errors.disturbance_wavelength_m, rng)
        self.heading_error_rad = None
        self.ahrs_heading_rad = None  # the device's own heading (ahrs_gyro_coupling)
        self.dropout = EventProcess(errors.dropout_duration_s, rng)
        # Drawn after the others, and only when used: the default world's stream stays as it was.
        self.field_disturbance = [MagneticDisturbance(amplitude, errors.disturbance_wavelength_m, rng)
                                  for _ in range(3)] if errors.field_disturbance_vector else None
        self.unix_time_start_s = unix_time_start_s
        self.samples_over_range = 0
        self.t_s = 0.0
        self.over_range_until_s = -1.0
        self._sample = None
        self.magnetic_calibration = anpp.MagneticCalibrationValues(0, (0.0, 0.0, 0.0),
                                                                   ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)))

    def power_cycle(self):
        """Power-up state (its USB cable powers it): the factory output, system state at 50 Hz, until the
        host configures it again."""
        self.decoder = anpp.AnppDecoder()
        self.timer_period_s = 1e-3
        self.periods = {anpp.ID_SYSTEM_STATE: 20}
        self._scheduled_periods, self._scheduled = None, []
        self.next_send_tick = {}
        self.pending = b''

    def force_over_range(self, until_s):
        """Flags accelerometer and gyroscope over range until route time until_s (a kerb, a jolt)."""
        self.over_range_until_s = max(self.over_range_until_s, until_s)

    def receive(self, data):
        """Bytes the host wrote: configuration is applied and acknowledged."""
        for packet in self.decoder.feed(data):
            command = anpp_device.decode_command(packet)
            if command is None:
                continue
            crc = anpp.crc16_ccitt_false(packet.data)
            if isinstance(command, anpp_device.PacketTimerPeriod):
                self.timer_period_s = command.period_us * 1e-6
            elif isinstance(command, anpp.MagneticCalibrationValues):
                self.magnetic_calibration = command
            elif isinstance(command, anpp_device.PacketPeriods):
                if command.clear_existing:
                    self.periods = {}
                self.periods.update({i: p for i, p in command.periods.items() if p > 0})
                self.next_send_tick = {}
            else:  # a request: send each listed packet once
                self.pending += b''.join(self._encode(i) for i in command if self._can_send(i))
                continue
            self.pending += anpp_device.encode_acknowledge(packet.packet_id, crc, 0)

    def _can_send(self, packet_id):
        always = (anpp.ID_DEVICE_INFORMATION, anpp.ID_MAGNETIC_CALIBRATION_VALUES)
        return packet_id in self.SENT_IDS + always and (self._sample is not None or packet_id in always)

    def update(self, dt_s, pose, linear_velocity_mps, angular_velocity_radps, linear_acceleration_mps2, surface,
               body_rates_flu=None):
        """The true motion of the last step -> the device's current sample. body_rates_flu: the body's
        angular velocity on a slope (roll and pitch rates included); None on the flat (yaw rate only).
        Three-vectors are plain floats: at every step of every run, numpy's per-call cost on three elements
        was most of this method's (the same IEEE operations, the same draws in the same order)."""
        errors, rng = self.errors, self.rng
        rates = body_rates_flu if body_rates_flu is not None else (0.0, 0.0, angular_velocity_radps)
        true_gyro_frd = (rates[0], -rates[1], -rates[2])
        roll, pitch = getattr(pose, 'roll_rad', 0.0), getattr(pose, 'pitch_rad', 0.0)  # a flat pose has neither
        tilted = roll != 0.0 or pitch != 0.0
        self.t_s += dt_s
        brick = surface == 'brick'
        # The step's normal draws (bias walk 3, heading 1, accelerometer 3, gyro 3) in one call where nothing
        # else draws between them, that is off the brick (there the dropout process draws after the walk):
        # the same stream, and values, as a call per draw.
        normals = rng.standard_normal(3 if brick else self.NORMALS_PER_SAMPLE).tolist()
        walk_std = errors.gyro_bias_walk_radps_per_sqrt_s * math.sqrt(dt_s)
        bias = self._gyro_bias_frd
        self._gyro_bias_frd = [bias[0] + walk_std * normals[0], bias[1] + walk_std * normals[1],
                               bias[2] + walk_std * normals[2]]
        over_range = self.dropout.step(dt_s, errors.dropout_rate_per_s if brick else 0.0) is not None
        if brick:
            normals += rng.standard_normal(self.NORMALS_PER_SAMPLE - 3).tolist()
        draws = iter(normals[3:])  # taken in the order the model uses them
        over_range = over_range or self.t_s < self.over_range_until_s
        true_heading = 0.5 * math.pi - pose.yaw_rad
        if self.field_disturbance is not None:
            field_ned = self.disturbed_field_ned(pose.x_m, pose.y_m)
            earth = self.EARTH_FIELD_NED_MGAUSS
            target = wrap_angle_rad(math.atan2(field_ned[1], field_ned[0]) - math.atan2(earth[1], earth[0]))
        else:
            field_ned = None
            target = self.disturbance.heading_error_rad(pose.x_m, pose.y_m)
        pull = min(1.0, dt_s / errors.ahrs_time_constant_s)
        if errors.ahrs_gyro_coupling:
            # Draws in this order only here: the uncoupled model's random stream stays as it was.
            gyro_frd = self._gyro_frd(true_gyro_frd, draws)
            magnetic_heading = true_heading + target
            if self.ahrs_heading_rad is None:
                self.ahrs_heading_rad = magnetic_heading
            # The device's heading moves with the true heading plus its gyro's error (FRD z is down: the
            # heading's rate, clockwise from north, is the negative yaw rate).
            predicted = self.ahrs_heading_rad + (gyro_frd[2] - true_gyro_frd[2] - angular_velocity_radps) * dt_s
            self.ahrs_heading_rad = wrap_angle_rad(predicted + pull * wrap_angle_rad(magnetic_heading - predicted))
            self.heading_error_rad = wrap_angle_rad(self.ahrs_heading_rad - true_heading)
            heading = wrap_angle_rad(self.ahrs_heading_rad + errors.heading_noise_std_rad * next(draws))
            field_heading = magnetic_heading  # the magnetometer sees the disturbed field now, not the AHRS' view
        else:
            if self.heading_error_rad is None:
                self.heading_error_rad = target
            self.heading_error_rad += (target - self.heading_error_rad) * pull
            noise_rad = errors.heading_noise_std_rad * next(draws)
            heading = wrap_angle_rad(true_heading + self.heading_error_rad + noise_rad)
            field_heading = heading
        mount = errors.compass_mount_offset_rad
        if mount:
            heading = wrap_angle_rad(heading + mount)
        accel_noise = errors.accel_noise_std_mps2 + (errors.vibration_std_mps2 if brick else 0.0)
        # Specific force in FRD: forward acceleration, centripetal (to the left, FRD -y), and -g along down.
        if tilted:  # gravity's reaction turned into the tilted body
            gravity = terrain.gravity_in_body(roll, pitch, GRAVITY_MPS2)
            true_accel = (linear_acceleration_mps2 + gravity[0],
                          -linear_velocity_mps * angular_velocity_radps - gravity[1], -gravity[2])
        else:
            true_accel = (linear_acceleration_mps2, -linear_velocity_mps * angular_velocity_radps, -GRAVITY_MPS2)
        accel_frd = (true_accel[0] + accel_noise * next(draws), true_accel[1] + accel_noise * next(draws),
                     true_accel[2] + accel_noise * next(draws))
        if not errors.ahrs_gyro_coupling:
            gyro_frd = self._gyro_frd(true_gyro_frd, draws)
        system_status = 0
        if over_range:
            system_status |= anpp.SYSTEM_STATUS_ACCELEROMETER_OVER_RANGE | anpp.SYSTEM_STATUS_GYROSCOPE_OVER_RANGE
            limit = self.ACCELEROMETER_RANGE_MPS2
            accel_frd = tuple(min(max(a * 25.0, -limit), limit) for a in accel_frd)
            self.samples_over_range += 1
        # The magnetometer sees the Earth's field turned by the disturbance, in the body frame.
        if field_ned is not None:  # the disturbed field itself, seen at the true heading
            field_heading, field = true_heading, field_ned
        else:  # the Earth's field turned by the heading error
            field = self.EARTH_FIELD_NED_MGAUSS
        if mount:
            field_heading += mount
        c, s = math.cos(field_heading), math.sin(field_heading)
        mag_frd = (c * field[0] + s * field[1], -s * field[0] + c * field[1], field[2])
        # FRD: roll as in FLU, pitch of the opposite sign (about the right axis, nose up positive).
        roll_frd, pitch_frd = roll + 0.0, 0.0 - pitch
        if tilted:
            # From the heading-aligned level frame into the tilted body: (Ry(pitch) Rx(roll))^T, the same
            # matrix in FRD as in FLU with FRD's angles.
            mag_frd = tuple(terrain.body_to_world(roll_frd, pitch_frd, 0.0).T.dot(mag_frd).tolist())
        self._sample = (system_status, heading, accel_frd, gyro_frd, mag_frd, roll_frd, pitch_frd)

    @property
    def gyro_bias_frd(self):
        """The gyro's bias now, rad/s (FRD)."""
        return np.array(self._gyro_bias_frd)

    def disturbed_field_ned(self, x_m, y_m):
        """The Earth's field plus the field steel adds at (x, y) (field_disturbance_vector), NED, mGauss."""
        earth = self.EARTH_FIELD_NED_MGAUSS
        horizontal = math.hypot(earth[0], earth[1])
        return tuple(e + horizontal * f.heading_error_rad(x_m, y_m) for e, f in zip(earth, self.field_disturbance))

    def _gyro_frd(self, true_rates_frd, draws):
        """The gyro's sample: the true rates (FRD: about down, so a left turn is negative), bias and noise
        (from three standard normal `draws`)."""
        bias, std = self._gyro_bias_frd, self.errors.gyro_noise_std_radps
        return (true_rates_frd[0] + bias[0] + std * next(draws), true_rates_frd[1] + bias[1] + std * next(draws),
                true_rates_frd[2] + bias[2] + std * next(draws))

    def output(self, t_s):
        data, self.pending = self.pending, b''
        if self._sample is None:
            return data
        now_tick = int(t_s / self.timer_period_s + 1e-9)
        for packet_id, period in self._schedule():
            due = self.next_send_tick.get(packet_id, now_tick)
            if now_tick >= due:
                data += self._encode(packet_id, t_s)
                self.next_send_tick[packet_id] = due + period * max(1, (now_tick - due) // period + 1)
        return data

    def _schedule(self):
        """(id, period) of the packets it sends, in id order: kept until the host configures other periods."""
        key = tuple(self.periods.items())
        if key != self._scheduled_periods:
            self._scheduled_periods = key
            self._scheduled = [(i, p) for i, p in sorted(self.periods.items()) if i in self.SENT_IDS]
        return self._scheduled

    def _encode(self, packet_id, t_s=0.0):
        if packet_id == anpp.ID_DEVICE_INFORMATION:
            return anpp_device.encode_device_information(7, 7, 1, b'SIMULATED\0\0\0')
        if packet_id == anpp.ID_MAGNETIC_CALIBRATION_VALUES:
            stored = self.magnetic_calibration
            return anpp.encode_magnetic_calibration_values(stored.hard_iron_mgauss, stored.soft_iron, stored.permanent)
        system_status, heading, accel, gyro, mag, roll, pitch = self._sample
        # The packets of every sample first: three of them at every step of a run.
        if packet_id == anpp.ID_RAW_SENSORS:
            return anpp_device.encode_raw_sensors(RawSensors(accel, gyro, mag, 31.0, 101325.0, 31.0))
        if packet_id == anpp.ID_STATUS:
            return anpp_device.encode_status(system_status, self.FILTER_STATUS)
        if packet_id == anpp.ID_EULER:
            return anpp_device.encode_euler(roll, pitch, heading)
        if packet_id == anpp.ID_EULER_STD_DEV:
            return anpp_device.encode_euler_std_dev(math.radians(0.4), math.radians(0.4), math.radians(0.9))
        whole_s = int(t_s)
        return anpp_device.encode_system_state(SystemState(
            system_status, self.FILTER_STATUS, self.unix_time_start_s + whole_s, int((t_s - whole_s) * 1e6),
            0.0, 0.0, 0.0, (0.0, 0.0, 0.0), tuple(accel), 1.0, roll, pitch, heading, tuple(gyro), (0.0, 0.0, 0.0)))
