"""A simulated run in one process, without a master: the simulator's device bytes
go, at each UART's line rate, through the drivers' own converters (the code the
driver nodes publish from) and are written to a bag with the ground truth and the
chair's fixed frames, stamped in simulated time as the drivers would stamp them.
`ekf_offline` then filters the bag (bag_replay.replay_bag_offline), so a run
costs seconds instead of minutes of real time: what Monte-Carlo consistency and
the accuracy benchmark need.

What it leaves out is the transport: a live driver stamps bytes when it reads
them (at the next /clock tick of 10 ms and after its scheduling delay), this
run stamps them when the simulated line delivers them.
"""
import os
import xml.etree.ElementTree as ElementTree
from collections import namedtuple

import rospy

from wheelchair_localization.bag_writer import BagWriter
from wheelchair_localization.drivers import encoder_odometry_node, nmea_gps_node, orientus_node
from wheelchair_localization.drivers.encoder_odometry_converter import EncoderOdometryConverter
from wheelchair_localization.drivers.nmea_gps_converter import GpsMessages, NmeaGpsConverter
from wheelchair_localization.drivers.orientus_converter import OrientusConverter
from wheelchair_localization.drivers.wire_messages import odometry_layout
from wheelchair_localization.parameters import ParameterReader
from wheelchair_localization.sim import simulator_node
from wheelchair_localization.sim.chair_simulator import ChairSimulator

PACKAGE_DIR = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..', '..'))
URDF_PATH = os.path.join(PACKAGE_DIR, 'urdf', 'c300.urdf')
ENCODER_CALIBRATION = os.path.join(PACKAGE_DIR, 'config', 'umbmark_calibration.yaml')

# start_xy_m: where the estimate's frame (odom) lies in the world frame of the truth.
OfflineRun = namedtuple('OfflineRun', ['bag', 'route', 'seed', 'simulated_s', 'distance_m', 'with_gps', 'messages',
                                       'start_xy_m', 'environment'])


def dictionary_get_param(values):
    """A get_param(name, default) over a dict of private ('~name') and global names."""
    return lambda name, default=None: values.get(name, default)


def fixed_joints(urdf_xml):
    """(parent, child, xyz, rpy) of every fixed joint of a URDF."""
    joints = []
    for joint in ElementTree.fromstring(urdf_xml).iter('joint'):
        if joint.get('type') != 'fixed':
            continue
        origin = joint.find('origin')
        xyz = tuple(float(v) for v in (origin.get('xyz', '0 0 0') if origin is not None else '0 0 0').split())
        rpy = tuple(float(v) for v in (origin.get('rpy', '0 0 0') if origin is not None else '0 0 0').split())
        joints.append((joint.find('parent').get('link'), joint.find('child').get('link'), xyz, rpy))
    return joints


def static_transforms(urdf_xml, stamp):
    from geometry_msgs.msg import TransformStamped
    from tf2_msgs.msg import TFMessage
    message = TFMessage()
    for parent, child, xyz, rpy in fixed_joints(urdf_xml):
        transform = TransformStamped()
        transform.header.stamp = stamp
        transform.header.frame_id, transform.child_frame_id = parent, child
        transform.transform.translation.x, transform.transform.translation.y, transform.transform.translation.z = xyz
        q = transform.transform.rotation
        q.w, q.x, q.y, q.z = simulator_node.quaternion_from_rpy(*rpy)
        message.transforms.append(transform)
    return message


class _Line(object):
    """A PacedPort's device: collects what the simulated line delivers."""
    plugged = True

    def __init__(self):
        self.delivered = bytearray()

    def write(self, data):
        self.delivered += data
        return True

    def take(self):
        data = bytes(self.delivered)
        del self.delivered[:]
        return data


NO_GPS_MESSAGES = GpsMessages((), (), ())

# The live stack's /clock tick: its drivers stamp what they read at the next tick, so an offline run that
# stamps on its steps stamps as they do with this step. It also resolves the fastest device, the Orientus at
# its 100 Hz (a step never exceeds its sample period).
LIVE_CLOCK_TICK_S = 0.01


def simulate_to_bag(bag_path, route='corridor_loop', seed=1, world='fixed', with_gps='auto', step_s=None,
                    calibration_file=None, settle_s=3.0, simulator_overrides=None, magnetic_field=True):
    """Runs the route to its end and writes /wheel/odom, /imu/data, /imu/mag, /fix, /vel, /ground_truth/odom
    and /tf_static to `bag_path`. calibration_file: the encoder driver's (None: uncalibrated). step_s: the
    simulation step (None: the live clock's tick, or the IMU's sample period where that is shorter).
    magnetic_field False: no /imu/mag, as the live driver makes none while nobody subscribes (a third of
    the messages)."""
    with open(URDF_PATH) as urdf_file:
        urdf_xml = urdf_file.read()
    orientus_parameters = orientus_node.load_parameters(ParameterReader(dictionary_get_param({})))
    if step_s is None:
        step_s = min(LIVE_CLOCK_TICK_S, 1.0 / orientus_parameters.rate_hz)
    simulator_values = {'~route': route, '~seed': seed, '~world': world, '~with_gps': with_gps, '~step_s': step_s,
                        '~settle_s': settle_s, 'robot_description': urdf_xml, '/use_sim_time': True}
    simulator_values.update(('~' + k, v) for k, v in (simulator_overrides or {}).items())
    get = dictionary_get_param(simulator_values)
    p = simulator_node.load_parameters(ParameterReader(get), get)
    simulator = ChairSimulator(p.route, p.seed, p.wheel_errors, p.imu_errors, p.gps_errors, p.geometry, p.step_s,
                               p.with_gps, p.settle_s)
    encoder_get = dictionary_get_param({'~calibration_file': calibration_file or ''})
    encoders = EncoderOdometryConverter(encoder_odometry_node.load_parameters(ParameterReader(encoder_get)))
    orientus = OrientusConverter(orientus_parameters)
    gps = NmeaGpsConverter(nmea_gps_node.load_parameters(ParameterReader(dictionary_get_param(
        {'~velocity_std_dev_mps': 0.1})))) if simulator.with_gps else None  # as devices.launch sets it
    if orientus_parameters.configure_device:  # what the driver writes on connecting
        for packet in orientus_node.configuration_packets(orientus_parameters.rate_hz,
                                                          orientus_parameters.packet_timer_period_us):
            simulator.imu.receive(packet)
    lines = {name: _Line() for name in ('encoders', 'imu', 'gps')}
    ports = {'encoders': simulator_node.PacedPort(lines['encoders'], p.encoder_baud),
             'imu': simulator_node.PacedPort(lines['imu'], p.imu_baud),
             'gps': simulator_node.PacedPort(lines['gps'], p.gps_baud)}

    def stamp_of(t_s):
        return rospy.Time.from_sec(p.start_time_s + t_s)

    messages = 0
    with BagWriter(bag_path) as bag:
        start = stamp_of(0.0)
        frames = static_transforms(urdf_xml, start)
        frames.transforms.append(simulator_node.world_frame_transform(p, start))
        bag.write('/tf_static', frames, start.secs, start.nsecs)
        next_truth_s = 0.0
        truth_layout = odometry_layout(p.world_frame, 'base_link')
        step_s, write_raw = p.step_s, bag.write_raw
        (encoder_port, encoder_line), (imu_port, imu_line), (gps_port, gps_line) = (
            (ports[name], lines[name]) for name in ('encoders', 'imu', 'gps'))
        while not simulator.finished:
            output = simulator.step()
            stamp = stamp_of(simulator.t_s)
            encoder_port.send(output.encoders, step_s)
            imu_port.send(output.imu, step_s)
            encoder_bytes, imu_bytes = encoder_line.take(), imu_line.take()
            for message in encoders.feed(encoder_bytes, stamp) if encoder_bytes else ():
                write_raw('/wheel/odom', message.raw(), stamp.secs, stamp.nsecs)
                messages += 1
            if imu_bytes:
                imu_messages, magnetic_messages = orientus.feed(imu_bytes, stamp, magnetic_field)
                for message in imu_messages:
                    write_raw('/imu/data', message.raw(), stamp.secs, stamp.nsecs)
                for message in magnetic_messages:
                    write_raw('/imu/mag', message.raw(), stamp.secs, stamp.nsecs)
                messages += len(imu_messages) + len(magnetic_messages)
            if gps is not None:
                gps_port.send(output.gps, step_s)
                gps_bytes = gps_line.take()
                gps_messages = gps.feed(gps_bytes, stamp) if gps_bytes else NO_GPS_MESSAGES
                for message in gps_messages.fixes:
                    bag.write('/fix', message, stamp.secs, stamp.nsecs)
                for message in gps_messages.velocities:
                    bag.write('/vel', message, stamp.secs, stamp.nsecs)
                messages += len(gps_messages.fixes) + len(gps_messages.velocities)
            if simulator.t_s + 1e-9 >= next_truth_s:
                bag.write_raw('/ground_truth/odom', simulator_node.truth_message(simulator.truth, stamp, truth_layout)
                              .raw(), stamp.secs, stamp.nsecs)
                next_truth_s += 1.0 / p.truth_rate_hz
    return OfflineRun(bag_path, p.route.name, p.seed, simulator.t_s, simulator.motion.distance_travelled_m,
                      simulator.with_gps, messages, (p.route.start.x_m, p.route.start.y_m), p.route.environment)


def _main():
    import argparse
    import time
    parser = argparse.ArgumentParser(description='Write a simulated run to a bag, without a master.')
    parser.add_argument('bag')
    parser.add_argument('--route', default='corridor_loop')
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--world', choices=('fixed', 'randomized'), default='fixed')
    parser.add_argument('--step', type=float, help='simulation step, s (default: the live clock tick, 0.01)')
    parser.add_argument('--no-magnetic-field', action='store_true', help='leave /imu/mag out')
    args = parser.parse_args()
    started = time.process_time()
    run = simulate_to_bag(args.bag, args.route, args.seed, args.world, step_s=args.step,
                          magnetic_field=not args.no_magnetic_field)
    print('%s seed %d: %.0f s simulated, %.0f m, %d messages, %.2f CPU s' % (
        run.route, run.seed, run.simulated_s, run.distance_m, run.messages, time.process_time() - started))


if __name__ == '__main__':
    _main()
