"""Trajectory plots (PNG) of a trial: ground truth and each sensor set's
estimate, start and end marked. ROS-free; matplotlib without a display."""
import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MultipleLocator  # noqa: E402

COLOURS = {'ground truth': '#222222', 'dead reckoning': '#d62728', 'IMU + odometry': '#1f77b4',
           'IMU + odometry + GPS': '#2ca02c', 'GPS fixes': '#ff7f0e'}


def plot_trial(path, title, trajectories, scores=None):
    """trajectories: {label: Trajectory}; scores: {label: TrajectoryScore} for the legend."""
    figure, axes = plt.subplots(figsize=(8, 7))
    for label, trajectory in trajectories.items():
        if len(trajectory.t_s) == 0:
            continue
        colour = COLOURS.get(label, None)
        legend = label
        if scores and label in scores:
            score = scores[label]
            legend += ' (closure %.2f m%s)' % (score.loop_closure_m, '' if score.ate_rms_m != score.ate_rms_m
                                               else ', ATE %.2f m' % score.ate_rms_m)
        if label == 'GPS fixes':
            axes.plot(trajectory.x_m, trajectory.y_m, '.', markersize=3, color=colour, label=legend, alpha=0.6)
            continue
        style = '--' if label == 'ground truth' else '-'
        axes.plot(trajectory.x_m, trajectory.y_m, style, color=colour, linewidth=1.4, label=legend)
        axes.plot(trajectory.x_m[0], trajectory.y_m[0], 'o', color=colour, markersize=8, markerfacecolor='none')
        axes.plot(trajectory.x_m[-1], trajectory.y_m[-1], 'x', color=colour, markersize=9, markeredgewidth=2)
    axes.set_aspect('equal', adjustable='datalim')
    # A 1 m grid (minor lines), labelled wherever matplotlib chooses.
    axes.xaxis.set_minor_locator(MultipleLocator(1.0))
    axes.yaxis.set_minor_locator(MultipleLocator(1.0))
    axes.grid(True, which='major', alpha=0.35)
    axes.grid(True, which='minor', alpha=0.12)
    axes.set_xlabel('east (m)')
    axes.set_ylabel('north (m)')
    axes.set_title(title + '\n(o start, x end)')
    axes.legend(loc='best', fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
