"""Node wheelchair_simulator: drives the real drivers through pseudo-terminals
with the bytes a simulated C300's devices would send, on simulated time (it
publishes /clock, faster than real time when ~rate > 1), and publishes the
ground truth (`ground_truth/odom` in the `world` frame) for scoring.

With /use_sim_time false it runs on the wall clock instead (~rate must then be
1): no /clock, the route's time 0 at the wall time it starts. That is how the
chair itself runs, and what `bench/stack` measures: /clock at 100 Hz into every
node is a cost only the simulation has.

It waits until every driver has opened its port (and the topics in
~wait_for_topics have subscribers, so a recorder misses nothing), runs the
route, lets the filter settle for ~settle_s, and exits. ~faults (sim/faults.py)
unplugs devices, garbles their streams, reboots the encoder board, cold-starts
the GPS, flags the IMU over range and jumps the clock back, on the route's time;
each fault's start and end is published on `sim/fault_events`
(diagnostic_msgs/DiagnosticArray, stamped).
"""
import functools
import math
import os
import sys
import time
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass

import rosgraph
import rospy
import tf2_ros
import yaml
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock

from wheelchair_localization.bag_replay import topics_connected
from wheelchair_localization.drivers.wire_messages import odometry_layout
from wheelchair_localization.parameters import ParameterError, ParameterReader
from wheelchair_localization.sim import error_models, randomized_world
from wheelchair_localization.sim.chair_simulator import DEFAULT_GEOMETRY, ChairGeometry, ChairSimulator
from wheelchair_localization.sim.faults import FaultError, FaultTimeline, parse_faults
from wheelchair_localization.sim.pty_device import PtyDevice
from wheelchair_localization.sim.route_generator import generate_route
from wheelchair_localization.sim.routes import RouteError, load_route

# 2026-12-14 00:00 UTC: simulated stamps look like real ones (and are never zero, which ROS reads as "unset").
DEFAULT_START_TIME_S = 1797206400.0


@dataclass(frozen=True)
class SimulatorParameters:
    """The simulator node's parameters, read and validated by load_parameters."""
    route: object  # routes.Route
    seed: int
    rate: float  # simulated seconds per wall second
    step_s: float  # the simulation step
    clock_period_s: float  # how often /clock is published, simulated time
    truth_rate_hz: float
    settle_s: float  # standing still after the route's end
    start_time_s: float  # the simulated clock's start (Unix time)
    encoder_port: str
    imu_port: str
    gps_port: str
    encoder_baud: int
    imu_baud: int
    gps_baud: int
    with_gps: object  # True, False, or None: outdoors only
    geometry: object  # chair_simulator.ChairGeometry
    wheel_errors: object  # error_models.WheelErrors
    imu_errors: object  # error_models.ImuErrors
    gps_errors: object  # error_models.GpsErrors
    world_frame: str
    estimate_frame: str
    wait_for_topics: list  # topics whose subscribers the simulator waits for before it starts
    wait_timeout_s: float
    faults: list  # faults.Fault, in time order
    wall_clock: bool  # no /clock: the run paced by the wall clock


def antenna_offset_from_urdf(urdf_xml, link):
    """xyz of the fixed joint whose child is `link` (base_link -> link), or None."""
    try:
        robot = ElementTree.fromstring(urdf_xml)
    except ElementTree.ParseError as error:
        raise ParameterError('parameter robot_description: not valid URDF XML (%s)' % error)
    for joint in robot.iter('joint'):
        child = joint.find('child')
        if child is not None and child.get('link') == link:
            origin = joint.find('origin')
            if origin is None:
                return (0.0, 0.0, 0.0)
            return tuple(float(v) for v in origin.get('xyz', '0 0 0').split())
    return None


# Error-model fields that are angles either way (every other field is a magnitude, a rate or a time).
SIGNED_ERROR_FIELDS = ('compass_mount_offset_rad',)


def _error_model(name, defaults, get_param):
    overrides = get_param('~' + name, {})
    if not isinstance(overrides, dict):
        raise ParameterError('parameter ~%s must be a mapping of %s' % (name, ', '.join(defaults._fields)))
    try:
        errors = error_models.merge(defaults, overrides, 'parameter ~' + name)
    except (TypeError, ValueError) as error:
        raise ParameterError(str(error))
    for field, value in zip(errors._fields, errors):
        values = value if isinstance(value, tuple) else (value,)
        signed = field in SIGNED_ERROR_FIELDS
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and (signed or v >= 0)
                   for v in values):
            raise ParameterError('parameter ~%s/%s must be a %snumber (or a [min, max] pair), got %r'
                                 % (name, field, '' if signed else 'non-negative ', value))
    return errors


@functools.lru_cache(maxsize=None)
def _config_directory():
    """The package's config/: where rospkg finds the package on ROS_PACKAGE_PATH, else the source tree's.
    Looked up once per process: a rospkg crawl costs tens of milliseconds, and a benchmark simulates hundreds
    of runs."""
    try:
        import rospkg
        return os.path.join(rospkg.RosPack().get_path('wheelchair_localization'), 'config')
    except Exception:
        return os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'config')


def config_path(directory, name_or_path):
    """A file of config/<directory>/ by name (without .yaml), or a path."""
    if os.path.isfile(name_or_path):
        return name_or_path
    return os.path.join(_config_directory(), directory, name_or_path + '.yaml')


# ~route: generated:FAMILY draws a closed route of that family from ~seed (indoor, outdoor, outdoor_long).
GENERATED_ROUTE_PREFIX = 'generated:'


def route_path(name_or_path):
    return config_path('routes', name_or_path)


def load_faults(value, with_gps):
    """~faults: a list of faults, or the name of a file in config/faults/ (or a path) holding one."""
    if isinstance(value, str):
        if not value.strip():
            return []
        path = config_path('faults', value.strip())
        try:
            with open(path) as handle:
                value = yaml.safe_load(handle)
        except (OSError, yaml.YAMLError) as error:
            raise ParameterError('parameter ~faults: %r is neither a file of config/faults/ nor a readable '
                                 'YAML path (%s)' % (value, error))
        if isinstance(value, dict):
            value = value.get('faults')
    try:
        faults = parse_faults(value, 'parameter ~faults')
    except FaultError as error:
        raise ParameterError(str(error))
    if not with_gps and any(fault.device == 'gps' for fault in faults):
        raise ParameterError('parameter ~faults: a fault of the GPS in a run without one (~with_gps)')
    return faults


def route_for(route_name, seed):
    """The route of ~route (a file of config/routes, a path, or generated:<family> drawn from the seed), as
    the world places it before any randomizing. Raises RouteError or ValueError."""
    if route_name.startswith(GENERATED_ROUTE_PREFIX):  # drawn from the seed (sim/route_generator.py)
        return generate_route(route_name[len(GENERATED_ROUTE_PREFIX):], seed)
    return load_route(route_path(route_name))


def load_parameters(reader, get_param=rospy.get_param):
    """`get_param(name, default)`: rospy's, or a plain lookup for a run without a master (offline_run)."""
    route_name = reader.text('route', 'corridor_loop')
    seed = reader.number('seed', 1, minimum=0, maximum=2 ** 32 - 1, integer=True)
    try:
        route = route_for(route_name, seed)
    except (RouteError, ValueError) as error:
        raise ParameterError('parameter ~route: %s' % error)
    antenna = DEFAULT_GEOMETRY.gps_antenna_offset_m
    description = get_param('robot_description', '')
    if description:
        antenna = antenna_offset_from_urdf(description, reader.text('gps_frame_id', 'gps_link')) or antenna
    geometry = ChairGeometry(
        reader.number('wheel_base_m', DEFAULT_GEOMETRY.wheel_base_m, minimum=0.1, maximum=5.0),
        reader.number('encoder_wheel_diameter_m', DEFAULT_GEOMETRY.encoder_wheel_diameter_m, minimum=0.01,
                      maximum=2.0),
        reader.number('counts_per_revolution', DEFAULT_GEOMETRY.counts_per_revolution, minimum=1,
                      maximum=1 << 20, integer=True), antenna)
    wait_for_topics = get_param('~wait_for_topics', [])
    if not isinstance(wait_for_topics, list) or not all(isinstance(t, str) for t in wait_for_topics):
        raise ParameterError('parameter ~wait_for_topics must be a list of topic names')
    with_gps = reader.choice('with_gps', 'auto', ('auto', True, False))
    runs_with_gps = route.environment == 'outdoor' if with_gps == 'auto' else with_gps
    # fixed: error_models' defaults, the route's start; randomized: the seed's world (sim/randomized_world.py:
    # errors, start pose, standstill or not). ~*_errors override either, field by field.
    if reader.choice('world', 'fixed', ('fixed', 'randomized')) == 'randomized':
        world = randomized_world.draw_world(seed)
        route = randomized_world.place(route, world)
        error_defaults = (world.wheel_errors, world.imu_errors, world.gps_errors)
    else:
        error_defaults = (error_models.DEFAULT_WHEEL_ERRORS, error_models.DEFAULT_IMU_ERRORS,
                          error_models.DEFAULT_GPS_ERRORS)
    wall_clock = not get_param('/use_sim_time', False)
    rate = reader.number('rate', 1.0, minimum=0.01, maximum=100.0)
    if wall_clock and rate != 1.0:
        raise ParameterError('parameter ~rate: %g, but /use_sim_time is false: on the wall clock the route runs '
                             'in real time (~rate 1); set /use_sim_time true for another rate' % rate)
    return SimulatorParameters(
        route=route, seed=seed, rate=rate, wall_clock=wall_clock,
        step_s=reader.number('step_s', 0.005, minimum=1e-4, maximum=0.02),
        clock_period_s=reader.number('clock_period_s', 0.01, minimum=1e-4, maximum=0.1),
        truth_rate_hz=reader.number('truth_rate_hz', 50.0, minimum=1.0, maximum=1000.0),
        settle_s=reader.number('settle_s', 3.0, minimum=0.0, maximum=600.0),
        start_time_s=reader.number('start_time_s', DEFAULT_START_TIME_S, minimum=1.0, maximum=4e9),
        encoder_port=reader.text('encoder_port', '/tmp/wheelchair_sim/encoders'),
        imu_port=reader.text('imu_port', '/tmp/wheelchair_sim/orientus'),
        gps_port=reader.text('gps_port', '/tmp/wheelchair_sim/bu353'),
        encoder_baud=reader.baud('encoder_baud', 115200), imu_baud=reader.baud('imu_baud', 115200),
        gps_baud=reader.baud('gps_baud', 4800), with_gps=None if with_gps == 'auto' else with_gps,
        geometry=geometry,
        wheel_errors=_error_model('wheel_errors', get_param=get_param, defaults=error_defaults[0]),
        imu_errors=_error_model('imu_errors', get_param=get_param, defaults=error_defaults[1]),
        gps_errors=_error_model('gps_errors', get_param=get_param, defaults=error_defaults[2]),
        world_frame=reader.frame_id('world_frame', 'world'),
        estimate_frame=reader.frame_id('estimate_frame', 'odom'),
        wait_for_topics=wait_for_topics,
        wait_timeout_s=reader.number('wait_timeout_s', 60.0, minimum=0.0, maximum=3600.0),
        faults=load_faults(get_param('~faults', []), runs_with_gps))


class PacedPort(object):
    """A device's pty with the UART's line rate in simulated time: bytes queue up
    and leave at baud/10 bytes per simulated second, as on the real wire."""

    def __init__(self, device, baud):
        self.device = device
        self.bytes_per_s = baud / 10.0
        self.queue = bytearray()
        self.allowance = 0.0
        self.bytes_sent = 0

    def unplug(self):
        """The cable is pulled: what was queued is lost, and nothing is sent until plug()."""
        self.device.unplug()
        del self.queue[:]

    def plug(self):
        self.device.plug()

    def inject(self, data):
        """Bytes that do not belong to the device's stream (line noise), sent with the next bytes."""
        self.queue += data

    def send(self, data, dt_s):
        if not self.device.plugged:
            return
        queue = self.queue
        queue += data
        queued = len(queue)
        # A line idle for a while does not bank time: at most the queue (plus a little) may leave at once.
        self.allowance = min(self.allowance + self.bytes_per_s * dt_s, max(queued, 1.0) + 64)
        count = min(queued, int(self.allowance))
        if count:
            if count == queued:  # the whole queue (most steps of a fast line): no slice
                self.device.write(bytes(queue))
                queue.clear()
            else:
                self.device.write(bytes(queue[:count]))
                del queue[:count]
            self.allowance -= count
            self.bytes_sent += count


def quaternion_from_rpy(roll_rad, pitch_rad, yaw_rad):
    """(w, x, y, z) of Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr = math.cos(0.5 * roll_rad), math.sin(0.5 * roll_rad)
    cp, sp = math.cos(0.5 * pitch_rad), math.sin(0.5 * pitch_rad)
    cy, sy = math.cos(0.5 * yaw_rad), math.sin(0.5 * yaw_rad)
    return (cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy)


def world_frame_transform(parameters, stamp):
    """world -> the estimate's frame (odom or map). That frame starts where the chair does; its yaw is the
    compass', as the world's is."""
    transform = TransformStamped()
    transform.header.stamp = stamp
    transform.header.frame_id = parameters.world_frame
    transform.child_frame_id = parameters.estimate_frame
    transform.transform.translation.x = parameters.route.start.x_m
    transform.transform.translation.y = parameters.route.start.y_m
    transform.transform.rotation.w = 1.0
    return transform


_NO_COVARIANCE = (0.0,) * 36


def truth_message(truth, stamp, layout):
    """The simulator's true pose and velocity as ground_truth/odom: a WireMessage of
    wire_messages.odometry_layout(world frame, 'base_link') (its genpy form by to_message())."""
    pose = truth.pose
    w, x, y, z = quaternion_from_rpy(pose.roll_rad, pose.pitch_rad, pose.yaw_rad)
    return layout.message(stamp, (pose.x_m, pose.y_m, pose.z_m, x, y, z, w) + _NO_COVARIANCE + (
        truth.linear_velocity_mps, 0.0, 0.0, 0.0, 0.0, truth.angular_velocity_radps) + _NO_COVARIANCE)


class SimulatorNode(object):
    def __init__(self, parameters):
        self.parameters = p = parameters
        self.simulator = ChairSimulator(p.route, p.seed, p.wheel_errors, p.imu_errors, p.gps_errors, p.geometry,
                                        p.step_s, p.with_gps, p.settle_s)
        self.created_dirs = []
        for port in (p.encoder_port, p.imu_port, p.gps_port):
            directory = os.path.dirname(port) or '.'
            if not os.path.isdir(directory):
                os.makedirs(directory)
                self.created_dirs.append(directory)
        self.encoders = PacedPort(PtyDevice(p.encoder_port), p.encoder_baud)
        self.imu = PacedPort(PtyDevice(p.imu_port), p.imu_baud)
        self.gps = PacedPort(PtyDevice(p.gps_port), p.gps_baud) if self.simulator.with_gps else None
        self.clock_publisher = None if p.wall_clock else rospy.Publisher('/clock', Clock, queue_size=10)
        self.truth_publisher = rospy.Publisher('ground_truth/odom', Odometry, queue_size=50)
        self.truth_layout = odometry_layout(p.world_frame, 'base_link')
        self.fault_publisher = rospy.Publisher('sim/fault_events', DiagnosticArray, queue_size=50)
        self.static_broadcaster = tf2_ros.StaticTransformBroadcaster()
        self.faults = FaultTimeline(p.faults)
        self.ports = {'encoders': self.encoders, 'imu': self.imu, 'gps': self.gps}
        self.jumped_back_s = 0.0  # how far every stamp lies behind the route's time (clock jumps)
        self.start_time_s = p.start_time_s  # the stamp of the route's time 0 (on the wall clock: set by run())

    def close(self):
        """Unplugs every device: a name left behind would lead a driver still running to whichever
        device the kernel gives the freed pty number next (another test's, in parallel rostests)."""
        for port in (self.encoders, self.imu, self.gps):
            if port is not None:
                port.unplug()
        for directory in self.created_dirs:
            try:
                os.rmdir(directory)
            except OSError:
                pass  # not empty: someone else's files

    def stamp(self):
        return rospy.Time.from_sec(self.start_time_s + self.simulator.t_s - self.jumped_back_s)

    def apply_fault(self, phase, fault):
        simulator, port = self.simulator, self.ports.get(fault.device)
        t_s = simulator.t_s
        if fault.kind == 'unplug':
            if phase == 'start':
                port.unplug()
                if fault.device == 'imu':
                    simulator.imu.power_cycle()
            else:
                port.plug()
        elif fault.kind == 'garbage':
            port.inject(bytes(simulator.fault_rng.integers(0, 256, fault.bytes, dtype='uint8')))
        elif fault.kind == 'encoder_reboot' and phase == 'start':
            simulator.board.reboot(t_s, fault.for_s)
        elif fault.kind == 'gps_cold_start' and phase == 'start':
            simulator.gps.cold_start(t_s + fault.for_s)
        elif fault.kind == 'imu_over_range' and phase == 'start':
            simulator.imu.force_over_range(t_s + fault.for_s)
        elif fault.kind == 'clock_jump_back':
            self.jumped_back_s += fault.by_s
        rospy.logwarn('wheelchair_simulator: %.1f s: %s %s%s', t_s, fault.kind, phase,
                      ' (%s)' % fault.device if fault.device else '')
        status = DiagnosticStatus(level=DiagnosticStatus.WARN, name='wheelchair_simulator: fault',
                                  message='%s %s' % (fault.kind, phase), hardware_id=fault.device or '')
        status.values = [KeyValue('kind', fault.kind), KeyValue('phase', phase),
                         KeyValue('device', fault.device or ''), KeyValue('route time (s)', '%.3f' % t_s),
                         KeyValue('for (s)', '%g' % fault.for_s), KeyValue('by (s)', '%g' % fault.by_s),
                         KeyValue('bytes', str(fault.bytes))]
        array = DiagnosticArray(status=[status])
        array.header.stamp = self.stamp()
        self.fault_publisher.publish(array)
        if fault.kind == 'clock_jump_back':
            self.publish_clock()

    def publish_clock(self):
        if self.clock_publisher is not None:
            self.clock_publisher.publish(Clock(clock=self.stamp()))

    def wait_for_drivers(self):
        ports = [self.encoders, self.imu] + ([self.gps] if self.gps else [])
        deadline = time.monotonic() + self.parameters.wait_timeout_s
        while not rospy.is_shutdown() and time.monotonic() < deadline:
            self.publish_clock()
            if all(port.device.opened_by_driver() for port in ports) and self._topics_subscribed():
                return True
            time.sleep(0.1)
        rospy.logwarn('wheelchair_simulator: drivers or subscribers not all ready after %.0f s; starting anyway',
                      self.parameters.wait_timeout_s)
        return False

    def _topics_subscribed(self):
        """Whether /clock and every topic of ~wait_for_topics have a subscriber and every publisher of each
        is connected to every subscriber registered for it. Registration alone is not enough: a subscriber registered
        with the master connects to the publishers afterwards, and what is published before that is lost
        (on a loaded machine the filter once missed the wheels' first 15 simulated seconds that way)."""
        # /clock too: a driver not yet connected to it reads time 0 and holds its data back.
        topics = ([] if self.parameters.wall_clock else ['/clock']) + \
            [rospy.resolve_name(t) for t in self.parameters.wait_for_topics]
        try:
            return topics_connected(rosgraph.Master(rospy.get_name()), topics)
        except Exception:  # master busy, a node restarting or going: ask again next time
            return False

    def publish_world_frame(self):
        self.static_broadcaster.sendTransform(world_frame_transform(self.parameters, self.stamp()))

    def publish_truth(self):
        self.truth_publisher.publish(truth_message(self.simulator.truth, self.stamp(), self.truth_layout).to_message())

    def run(self):
        p, simulator = self.parameters, self.simulator
        self.wait_for_drivers()
        if p.wall_clock:
            self.start_time_s = time.time()
        self.publish_world_frame()
        rospy.loginfo('wheelchair_simulator: route %s, seed %d, %.1fx real time%s', p.route.name, p.seed, p.rate,
                      ' on the wall clock' if p.wall_clock else '')
        wall_start = time.monotonic()
        next_clock_s = next_truth_s = 0.0
        next_progress_s = 10.0
        while not simulator.finished and not rospy.is_shutdown():
            for phase, fault in self.faults.due(simulator.t_s):
                self.apply_fault(phase, fault)
            output = simulator.step()
            dt = p.step_s
            self.encoders.send(output.encoders, dt)
            self.imu.send(output.imu, dt)
            if self.gps is not None:
                self.gps.send(output.gps, dt)
            commands = self.imu.device.read(0.0)
            if commands:
                simulator.imu.receive(commands)
            if simulator.t_s + 1e-9 >= next_truth_s:
                self.publish_truth()
                next_truth_s += 1.0 / p.truth_rate_hz
            if simulator.t_s + 1e-9 >= next_clock_s:
                self.publish_clock()
                next_clock_s += p.clock_period_s
                ahead_s = wall_start + simulator.t_s / p.rate - time.monotonic()
                if ahead_s > 0:
                    time.sleep(ahead_s)
            if simulator.t_s >= next_progress_s:
                rospy.loginfo('wheelchair_simulator: %.0f s simulated, %.0f m driven, segment %d of %d',
                              simulator.t_s, simulator.motion.distance_travelled_m,
                              min(simulator.motion.segment_index + 1, len(p.route.segments)),
                              len(p.route.segments))
                next_progress_s += 10.0
        rospy.loginfo('wheelchair_simulator: route done after %.1f s simulated (%.1f s wall); IMU over-range '
                      'samples %d, GPS fixes %d', simulator.t_s, time.monotonic() - wall_start,
                      simulator.imu.samples_over_range, simulator.gps.fixes if simulator.gps else 0)


def main():
    rospy.init_node('wheelchair_simulator')
    try:
        parameters = load_parameters(ParameterReader(rospy.get_param))
    except ParameterError as error:
        rospy.logfatal('%s: %s', rospy.get_name(), error)
        sys.exit(2)
    node = SimulatorNode(parameters)
    try:
        node.run()
    finally:
        node.close()
