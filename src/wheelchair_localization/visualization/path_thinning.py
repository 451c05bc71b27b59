"""How a path for rviz stays bounded over a run of any length: when it reaches its cap, every
second pose of its older half goes. The newest half keeps full resolution, older stretches get
sparser the older they are (each thinning halves them again), the first pose (where a loop
starts) is always kept, and an append costs O(1) amortised (a thinning of n poses happens once
every n/4 appends)."""


def thin_older_half(poses):
    """Drops every second pose of the older half of `poses` in place, keeping the first."""
    # Odd indices below the half go: index 0 (the start of the run) stays, the newer half is untouched.
    del poses[1:len(poses) // 2:2]


def append_bounded(poses, pose, max_poses):
    """Appends `pose`, thinning the older half when the list would exceed `max_poses`."""
    poses.append(pose)
    if len(poses) > max_poses:
        thin_older_half(poses)
