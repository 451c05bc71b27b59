"""The bounded rviz path (visualization/path_thinning.py)."""
from wheelchair_localization.visualization.path_thinning import append_bounded, thin_older_half


def test_thinning_halves_the_older_half_and_keeps_the_first_and_the_newer_half():
    poses = list(range(10))
    thin_older_half(poses)
    assert poses == [0, 2, 4, 5, 6, 7, 8, 9]


def test_a_long_run_stays_within_the_cap_with_its_start_and_recent_poses():
    max_poses = 100
    poses = []
    for index in range(100000):
        append_bounded(poses, index, max_poses)
        assert len(poses) <= max_poses
    assert poses[0] == 0
    assert poses == sorted(poses)
    # The newest stretch is at full resolution: the last quarter of the cap holds consecutive poses.
    recent = poses[-max_poses // 4:]
    assert recent == list(range(100000 - len(recent), 100000))
    # Older stretches get sparser the older they are.
    gaps = [b - a for a, b in zip(poses, poses[1:])]
    assert gaps[0] >= gaps[len(gaps) // 2] >= gaps[-1] == 1


def test_below_the_cap_nothing_is_dropped():
    poses = []
    for index in range(50):
        append_bounded(poses, index, 50)
    assert poses == list(range(50))
