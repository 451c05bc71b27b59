"""`make bench-accuracy`: the wheelchair model against the robot_localization-configured baseline over
randomized worlds (outdoors with GPS: the map filters too), held-out seeds unless --development, every run
written in-process (sim/offline_run.py) and filtered by ekf_offline, both configurations on the same runs.
Prints per route family the median and 90th-percentile ATE and loop closure, the median error without
alignment (offline_experiments.position_error_rms_m), the compass flags, GPS against no GPS, the position
(2 dof) and heading (1 dof) NEES averaged over the runs at each common time against the two-sided 95%
chi-square bounds of that average, and the targets (evaluation/accuracy_targets.py); exits non-zero when one
is missed."""
import argparse
import sys
import time

import numpy as np

from wheelchair_localization.evaluation import accuracy_targets, offline_experiments, provenance
from wheelchair_localization.evaluation.monte_carlo_consistency import consistent
from wheelchair_localization.sim.randomized_world import development_seeds, held_out_seeds


LONG_FAMILIES = ('long outdoor',)


def format_judgement(result):
    return 'mean %6.2f, %3.0f%% of %3d times in [%.2f, %.2f]' % (
        result.mean, 100.0 * result.share_within, result.times, result.low, result.high)


def _assignments(parser, option, assignments):
    """NAME=VALUE strings -> {NAME: the value as YAML reads it}."""
    import yaml
    values = {}
    for assignment in assignments:
        name, equals, value = assignment.partition('=')
        if not equals or not name:
            parser.error('%s takes NAME=VALUE, got %r' % (option, assignment))
        values[name] = yaml.safe_load(value)
    return values


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--runs', type=int, default=50, help='runs per route family (default 50)')
    parser.add_argument('--family', action='append', choices=list(offline_experiments.FAMILIES),
                        help='route families (default: all)')
    parser.add_argument('--development', action='store_true', help='development seeds instead of held-out ones')
    parser.add_argument('--chair-param', action='append', default=[], metavar='NAME=VALUE',
                        help='set a parameter of the wheelchair configuration\'s filters (tuning: development seeds)')
    parser.add_argument('--chair-map-param', action='append', default=[], metavar='NAME=VALUE',
                        help='the same for the wheelchair configuration\'s map filter only')
    parser.add_argument('--world-error', action='append', default=[], metavar='MODEL.FIELD=VALUE',
                        help='an error-model field over every world\'s draw, e.g. '
                             'imu_errors.compass_mount_offset_rad=0.0175 (one value in place of each world\'s draw)')
    args = parser.parse_args(argv)
    chair_params = _assignments(parser, '--chair-param', args.chair_param)
    chair_map_params = _assignments(parser, '--chair-map-param', args.chair_map_param)
    simulator_overrides = {}
    for name, value in _assignments(parser, '--world-error', args.world_error).items():
        model, dot, field = name.partition('.')
        if not dot or model not in ('wheel_errors', 'imu_errors', 'gps_errors') or not field:
            parser.error('--world-error takes {wheel,imu,gps}_errors.FIELD=VALUE, got %r' % name)
        simulator_overrides.setdefault(model, {})[field] = value
    if args.runs < 2:
        parser.error('--runs must be at least 2 (a Monte-Carlo average needs runs)')
    seeds = development_seeds(args.runs) if args.development else held_out_seeds(args.runs)
    print(provenance.line('make bench-accuracy ARGS="%s"' % ' '.join(argv if argv is not None else sys.argv[1:])))
    print('%d %s seeds per family (%d..%d)' % (args.runs, 'development' if args.development else 'held-out',
                                               seeds[0], seeds[-1]))
    missed = []
    for family in args.family or list(offline_experiments.FAMILIES):
        started = time.time()
        results = offline_experiments.run_family(family, seeds, chair_params=chair_params,
                                                 chair_map_params=chair_map_params,
                                                 simulator_overrides=simulator_overrides)
        print('\n%s (%s): %d runs, %.0f-%.0f m, %.0f s' % (
            family, offline_experiments.FAMILIES[family], len(results), min(r.distance_m for r in results),
            max(r.distance_m for r in results), time.time() - started))
        print('  dead reckoning: median ATE %.3f m' % np.median([r.dead_reckoning_ate_m for r in results]))
        summaries = offline_experiments.summarize(results)
        for summary in summaries:
            closures = [r.filters[summary.filter].closure_m for r in results]
            unaligned = [r.filters[summary.filter].unaligned_rms_m for r in results]
            print('  %-14s ATE median %.3f m, p90 %.3f m, loop closure median %.3f m, unaligned error median %.3f m '
                  '| position NEES %s | heading NEES %s' % (
                      summary.filter, summary.median_ate_m, summary.p90_ate_m, float(np.median(closures)),
                      float(np.nanmedian(unaligned)), format_judgement(summary.position),
                      format_judgement(summary.heading)))
            nis = offline_experiments.pooled_nis([r.filters[summary.filter] for r in results])
            if nis:
                print('  %-14s NIS per degree of freedom (1 when consistent): %s' % (
                    summary.filter, ', '.join('%s %.2f' % item for item in nis.items())))
            flags = [r.filters[summary.filter].compass_flags for r in results]
            if flags[0] is not None:
                print('  %-14s compass disturbances flagged: %d in %d of %d runs' % (
                    summary.filter, sum(flags), sum(1 for f in flags if f), len(flags)))
            if summary.filter.startswith('chair'):
                for name, judgement in (('position', summary.position), ('heading', summary.heading)):
                    if not consistent(judgement):
                        missed.append('%s: %s %s NEES' % (family, summary.filter, name))
        for chair, baseline in (('chair', 'baseline'), ('chair + GPS', 'baseline + GPS')):
            if chair in results[0].filters:
                ratios = [r.filters[chair].ate_m / r.filters[baseline].ate_m for r in results]
                print('  %s / %s ATE: median of the ratios %.2f, worst %.2f' % (
                    chair, baseline, np.median(ratios), max(ratios)))
        runs = [{label: run.filters[label].ate_m for label in run.filters} for run in results]
        checks = accuracy_targets.chair_against_baseline(family, runs)
        if 'chair + GPS' in results[0].filters:
            # Per run with its seed, so that a world where GPS or the model hurts can be named and rerun.
            print('  per run (seed: chair + GPS / chair without, chair + GPS / baseline + GPS): ' + ' '.join(
                '%d: %.2f %.2f' % (result.seed, run['chair + GPS'] / run['chair'],
                                   run['chair + GPS'] / run['baseline + GPS'])
                for result, run in zip(results, runs)))
            # Not a target: the same comparison on the error a user meets at each moment (no alignment).
            unaligned_runs = [{label: run.filters[label].unaligned_rms_m for label in run.filters} for run in results]
            print('  unaligned error (the position as it was estimated at each moment, no alignment): chair + GPS '
                  '<= %.2f x chair on %.0f%% of the runs' % (
                      accuracy_targets.GPS_RUN_RATIO_LIMIT,
                      100.0 * accuracy_targets.share_within_gps_limit(unaligned_runs)))
            checks += accuracy_targets.chair_against_baseline(family, runs, 'chair + GPS', 'baseline + GPS')
            checks += accuracy_targets.gps_against_no_gps(family, runs, family in LONG_FAMILIES)
        for check in checks:
            print(accuracy_targets.format_check(check))
            if not check.met:
                missed.append('%s: %s' % (family, check.text))
    if missed:
        print('\nNOT MET: ' + '; '.join(missed))
        return 1
    print('\nall targets met')
    return 0


if __name__ == '__main__':
    sys.exit(main())
