"""What the simulator tests share: a simulated run's encoder bytes dead-reckoned with the drivers' own
decoder, count tracker and differential-drive odometry."""
from wheelchair_localization.kinematics.diff_drive import DiffDriveGeometry, DiffDriveOdometry
from wheelchair_localization.protocols.encoder_counts import EncoderCountTracker
from wheelchair_localization.protocols.galileo import GalileoDecoder


def decode_dead_reckoning(simulator):
    decoder, tracker = GalileoDecoder(), EncoderCountTracker(1e5, 1.0)
    odometry = DiffDriveOdometry(DiffDriveGeometry(128, 0.12446, 0.56))
    while not simulator.finished:
        for frame in decoder.feed(simulator.step().encoders):
            delta = tracker.update(frame)
            if delta is not None:
                odometry.update(delta.left_counts, delta.right_counts, delta.dt_s)
    return odometry
