"""NED world / FRD body (the Orientus' conventions) to ENU world / FLU body
(REP-103, REP-145).

Vectors in the body frame flip y and z (FRD -> FLU). Orientation: with
R_ned_frd the device's attitude, R_enu_flu = R_enu_ned * R_ned_frd * R_frd_flu,
which in Euler angles is roll -> roll, pitch -> -pitch, yaw = pi/2 - heading
(heading 0 = north = ENU yaw pi/2). Quaternions are (w, x, y, z).
"""
import math

# R_enu_ned swaps x and y and negates z: as a quaternion, a half turn about (1, 1, 0)/sqrt(2).
_Q_ENU_NED = (0.0, math.sqrt(0.5), math.sqrt(0.5), 0.0)
# R_frd_flu: a half turn about x.
_Q_FRD_FLU = (0.0, 1.0, 0.0, 0.0)


def frd_to_flu(vector):
    x, y, z = vector
    return (x, -y, -z)


def quaternion_multiply(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def quaternion_from_euler(roll_rad, pitch_rad, yaw_rad):
    """Z-Y-X (yaw, then pitch, then roll) Euler angles to a unit quaternion."""
    cr, sr = math.cos(0.5 * roll_rad), math.sin(0.5 * roll_rad)
    cp, sp = math.cos(0.5 * pitch_rad), math.sin(0.5 * pitch_rad)
    cy, sy = math.cos(0.5 * yaw_rad), math.sin(0.5 * yaw_rad)
    return (cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy)


def ned_frd_to_enu_flu_quaternion(q_ned_frd):
    """Attitude quaternion (w, x, y, z) of FRD in NED -> of FLU in ENU, w >= 0."""
    q = quaternion_multiply(quaternion_multiply(_Q_ENU_NED, q_ned_frd), _Q_FRD_FLU)
    return q if q[0] >= 0 else tuple(-c for c in q)


def ned_frd_euler_to_enu_flu_quaternion(roll_rad, pitch_rad, heading_rad):
    """Roll, pitch, heading (NED/FRD, heading from north, clockwise) -> ENU/FLU quaternion."""
    q = quaternion_from_euler(roll_rad, -pitch_rad, 0.5 * math.pi - heading_rad)
    return q if q[0] >= 0 else tuple(-c for c in q)
