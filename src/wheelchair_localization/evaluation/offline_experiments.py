"""Many simulated runs, each written by sim/offline_run.py and filtered by
ekf_offline with each configuration: accuracy (ATE after rigid alignment) and
consistency (position and heading NEES against the truth in the filter's own
frame, no alignment) per run, and their Monte-Carlo judgement per route family
(evaluation/monte_carlo_consistency.py). ROS-free apart from rosbag and the
ekf_offline executable.
"""
import os
import shutil
import tempfile
from collections import OrderedDict, namedtuple

import numpy as np

from wheelchair_localization.bag_replay import replay_bag_offline
from wheelchair_localization.evaluation import metrics, trajectory
from wheelchair_localization.kinematics.angles import wrap_angles_rad
from wheelchair_localization.evaluation.monte_carlo_consistency import judge
from wheelchair_localization.sim.offline_run import ENCODER_CALIBRATION, PACKAGE_DIR, simulate_to_bag
from wheelchair_localization.sim.simulator_node import route_for

CONFIG_DIR = os.path.join(PACKAGE_DIR, 'config')
TRUTH = '/ground_truth/odom'
WHEELS = '/wheel/odom'
FILTERED = '/odometry/filtered'
# The encoder calibration the launch files load (config/umbmark_calibration.yaml), indoors and out.
CALIBRATION = ENCODER_CALIBRATION

# Each route family: the route (a file of config/routes, or generated:<family>, drawn per seed with arcs,
# doorways and 1:12 ramps: sim/route_generator.py).
FAMILIES = OrderedDict([
    ('indoor corridor', 'generated:indoor'),
    ('doorways', 'corridor_doorways'),
    ('outdoor quad', 'outdoor_quad'),
    ('outdoor curves', 'outdoor_curves'),
    ('outdoor generated', 'generated:outdoor'),
    ('long outdoor', 'generated:outdoor_long'),
])


def filter_configurations(environment):
    """label -> the YAML files of each odom filter, as the launch files load them."""
    chair = [os.path.join(CONFIG_DIR, 'ekf_odom_chair.yaml')]
    if environment == 'indoor':
        chair.append(os.path.join(CONFIG_DIR, 'ekf_odom_chair_indoor.yaml'))
    return OrderedDict([('baseline', [os.path.join(CONFIG_DIR, 'ekf_odom.yaml')]), ('chair', chair)])


MAP_CONFIGURATIONS = {'baseline': os.path.join(CONFIG_DIR, 'ekf_map.yaml'),
                      'chair': os.path.join(CONFIG_DIR, 'ekf_map_chair.yaml')}
DRIVER_TOPICS = {'wheel/odom': '/wheel/odom', 'imu/data': '/imu/data'}


def pipeline(environment, with_gps, chair_params=None, chair_map_params=None):
    """The nodes of launch/include/bench_filters.launch for both configurations (each in its namespace,
    reading the drivers' global topics), as ekf_offline's pipeline document; and label -> output topic.
    chair_params: parameters set on the wheelchair configuration's filters after their files;
    chair_map_params: on its map filter only (after chair_params)."""
    nodes, estimates = [], OrderedDict()

    def params(label, map_only=None):
        values = {'publish_tf': False}
        if label == 'chair':  # later ones win: the map filter's own over the configuration's
            values.update(chair_params or {})
            values.update(map_only or {})
        return values
    for label, configs in filter_configurations(environment).items():
        namespace = '/' + label
        nodes.append({'name': 'ekf_odom', 'type': 'ekf', 'namespace': namespace, 'config': configs,
                      'params': params(label), 'remap': dict(DRIVER_TOPICS)})
        estimates[label] = namespace + '/odometry/filtered'
    if with_gps:
        for label in list(estimates):
            namespace = '/' + label
            remap = dict(DRIVER_TOPICS, **{'odometry/filtered': 'odometry/filtered_map', 'gps/vel': '/vel'})
            nodes.append({'name': 'ekf_map', 'type': 'ekf', 'namespace': namespace,
                          'config': [MAP_CONFIGURATIONS[label]], 'params': params(label, chair_map_params),
                          'remap': remap})
            nodes.append({'name': 'navsat_transform', 'type': 'navsat', 'namespace': namespace,
                          'config': [os.path.join(CONFIG_DIR, 'navsat_transform.yaml')],
                          'remap': {'gps/fix': '/fix', 'imu/data': '/imu/data',
                                    'odometry/filtered': 'odometry/filtered_map'}})
            estimates[label + ' + GPS'] = namespace + '/odometry/filtered_map'
    return {'nodes': nodes}, estimates


# Per filter and run: ATE, loop closure, and the NEES at the family's common times (NaN past the run's end).
# compass_flags: the disturbances the wheelchair model flagged (None for a filter without it).
# nis: sensor name -> (summed NIS, summed degrees of freedom) of the measurements fused or gated.
# unaligned_rms_m: the position error in the estimate's own frame, without alignment (position_error_rms_m).
FilterRun = namedtuple('FilterRun', 'ate_m closure_m position_nees heading_nees cpu_s compass_flags nis '
                                    'unaligned_rms_m')
RunResult = namedtuple('RunResult', 'family seed distance_m simulated_s dead_reckoning_ate_m filters')


def read_states(bag_path, topic=FILTERED):
    """Rows of (t, x, y, yaw, var x, cov xy, var y, var yaw) of an Odometry topic."""
    import rosbag
    rows = []
    with rosbag.Bag(bag_path) as bag:
        for _, message, _ in bag.read_messages(topics=[topic]):
            c = message.pose.covariance
            pose = message.pose.pose
            rows.append((message.header.stamp.to_sec(), pose.position.x, pose.position.y,
                         trajectory.yaw_of(pose.orientation), c[0], c[1], c[7], c[35]))
    return np.array(rows) if rows else np.zeros((0, 8))


def _true_position_in_estimate_frame(times_s, truth, start_xy_m):
    """The true x, y at the times, in the estimate's frame: the truth's, moved to the start (its yaw is the
    world's, see the simulator)."""
    return (np.interp(times_s, truth.t_s, truth.x_m) - start_xy_m[0],
            np.interp(times_s, truth.t_s, truth.y_m) - start_xy_m[1])


def position_error_rms_m(states, truth, start_xy_m):
    """The RMS position error of the estimates within the truth's span, in the estimate's own frame: the
    error a user of the estimate meets at each moment. ATE forgives whatever one rigid motion of the whole
    path removes (a heading off by a constant, say), and so a filter that corrects such an error as it goes
    scores worse than one that never does; this does not. NaN without an estimate in the span."""
    rows = states[(states[:, 0] >= truth.t_s[0]) & (states[:, 0] <= truth.t_s[-1])]
    if len(rows) == 0:
        return float('nan')
    true_x, true_y = _true_position_in_estimate_frame(rows[:, 0], truth, start_xy_m)
    return float(np.sqrt(np.mean((rows[:, 1] - true_x) ** 2 + (rows[:, 2] - true_y) ** 2)))


def nees_at(states, truth, start_xy_m, times_s):
    """Position (2 dof) and heading (1 dof) NEES at absolute times, against the truth in the estimate's frame
    (_true_position_in_estimate_frame); NaN outside the estimate's span."""
    position = np.full(len(times_s), np.nan)
    heading = np.full(len(times_s), np.nan)
    if len(states) < 2:
        return position, heading
    inside = (times_s >= states[0, 0]) & (times_s <= states[-1, 0]) & (times_s <= truth.t_s[-1])
    times = times_s[inside]
    index = np.searchsorted(states[:, 0], times).clip(0, len(states) - 1)
    rows = states[index]
    # The estimate at the state's own stamp, the truth there too: the nearest later state is at most a cycle on.
    true_x, true_y = _true_position_in_estimate_frame(rows[:, 0], truth, start_xy_m)
    true_yaw = np.interp(rows[:, 0], truth.t_s, np.unwrap(truth.yaw_rad))
    ex, ey = rows[:, 1] - true_x, rows[:, 2] - true_y
    determinant = rows[:, 4] * rows[:, 6] - rows[:, 5] ** 2
    position[inside] = (rows[:, 6] * ex * ex - 2.0 * rows[:, 5] * ex * ey + rows[:, 4] * ey * ey) / determinant
    heading_error = wrap_angles_rad(rows[:, 3] - true_yaw)
    heading[inside] = heading_error ** 2 / rows[:, 7]
    return position, heading


def reads_magnetic_field(document):
    """Whether a node of the pipeline document subscribes the magnetometer (chair_magnetic_field_topic)."""
    import yaml
    for node in document['nodes']:
        values = {}
        for path in node.get('config', ()):
            with open(path) as config_file:
                values.update(yaml.safe_load(config_file) or {})
        values.update(node.get('params', {}))
        if values.get('chair_magnetic_field_topic'):
            return True
    return False


def run_one(family, route, seed, times_after_start_s, workdir, world='randomized', chair_params=None,
            chair_map_params=None, simulator_overrides=None):
    """One simulated run of `route` (seed, randomized world; with GPS outdoors) through both configurations'
    filters, all in one ekf_offline pipeline. simulator_overrides: the simulator's parameters (its error
    models' mappings, e.g. {'imu_errors': {...}}) over the world's."""
    import yaml
    name = '%s_%d' % (family.replace(' ', '_'), seed)
    bag = os.path.join(workdir, name + '.bag')
    environment = route_for(route, seed).environment
    document, estimates = pipeline(environment, environment == 'outdoor', chair_params, chair_map_params)
    run = simulate_to_bag(bag, route, seed, world, calibration_file=CALIBRATION,
                          magnetic_field=reads_magnetic_field(document), simulator_overrides=simulator_overrides)
    pipeline_path = os.path.join(workdir, name + '.pipeline.yaml')
    with open(pipeline_path, 'w') as pipeline_file:
        yaml.safe_dump(document, pipeline_file)
    output = bag + '.filtered.bag'
    result = replay_bag_offline(bag, None, output, pipeline_path=pipeline_path)
    recorded = trajectory.read_bag(bag, [TRUTH, WHEELS])
    truth = recorded[TRUTH]
    times = truth.t_s[0] + np.asarray(times_after_start_s, dtype=float)
    estimated = trajectory.read_bag(output, list(estimates.values()))
    flags = {(f['namespace'], f['name']): f['chair']['compass_disturbances']
             for f in result.summary['filters'] if 'chair' in f}
    nis = {(f['namespace'], f['name']): {name: (s.get('nis_sum', 0.0), s.get('nis_rows', 0))
                                         for name, s in f['sensors'].items()}
           for f in result.summary['filters']}
    filters = OrderedDict()
    for label, topic in estimates.items():
        score = metrics.score(estimated[topic], truth)
        states = read_states(output, topic)
        position, heading = nees_at(states, truth, run.start_xy_m, times)
        node = (topic.rsplit('/odometry/', 1)[0], 'ekf_map' if topic.endswith('_map') else 'ekf_odom')
        filters[label] = FilterRun(score.ate_rms_m, score.loop_closure_m, position, heading, result.cpu_s,
                                   flags.get(node), nis.get(node, {}),
                                   position_error_rms_m(states, truth, run.start_xy_m))
    dead_reckoning = metrics.score(recorded[WHEELS], truth).ate_rms_m
    for path in (bag, output, pipeline_path):
        os.remove(path)
    return RunResult(family, seed, run.distance_m, run.simulated_s, dead_reckoning, filters)


def run_family(family, seeds, spacing_s=5.0, skip_s=10.0, horizon_s=3600.0, progress=None, chair_params=None,
               chair_map_params=None, simulator_overrides=None):
    """Every seed's run of a family; NEES every spacing_s from skip_s on (up to horizon_s)."""
    route = FAMILIES[family]
    times = np.arange(skip_s, horizon_s, spacing_s)
    workdir = tempfile.mkdtemp(prefix='offline_experiments_')
    results = []
    try:
        for seed in seeds:
            results.append(run_one(family, route, seed, times, workdir, chair_params=chair_params,
                                   chair_map_params=chair_map_params, simulator_overrides=simulator_overrides))
            if progress:
                progress(results[-1])
    finally:
        shutil.rmtree(workdir, ignore_errors=True)
    return results


FamilySummary = namedtuple('FamilySummary', 'family filter runs median_ate_m p90_ate_m position heading')


def pooled_nis(runs):
    """Sensor name -> summed NIS over summed degrees of freedom across the FilterRuns (1 when consistent)."""
    sums = OrderedDict()
    for run in runs:
        for name, (nis_sum, rows) in run.nis.items():
            total, dof = sums.get(name, (0.0, 0))
            sums[name] = (total + nis_sum, dof + rows)
    return OrderedDict((name, total / dof) for name, (total, dof) in sums.items() if dof > 0)


def summarize(results):
    """Per filter: median and 90th percentile ATE, and the Monte-Carlo judgement of its NEES."""
    summaries = []
    for label in results[0].filters:
        ates = np.array([r.filters[label].ate_m for r in results])
        position = np.array([r.filters[label].position_nees for r in results])
        heading = np.array([r.filters[label].heading_nees for r in results])
        summaries.append(FamilySummary(results[0].family, label, len(results), float(np.median(ates)),
                                       float(np.percentile(ates, 90)), judge(position, 2), judge(heading, 1)))
    return summaries
