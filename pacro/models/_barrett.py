"""Barrett's WAM inertial specification, and where its link frames sit in pacro's chain.

Barrett's "WAM inertial specifications" (AC-02, Sept 2008; libbarrett ``config/wam4.conf``)
give each link's mass, centre of mass and COM inertia tensor in that link's frame of Barrett's
standard Denavit-Hartenberg table: frame ``i`` = frame ``i-1`` * Rz(theta_i) Tz(d_i) Tx(a_i)
Rx(alpha_i), frame 0 at the shoulder with z along J1 (up on the standard mount), and

    link   alpha    a [m]    d [m]
    1      -pi/2    0        0
    2      +pi/2    0        0
    3      -pi/2    0.045    0.55
    4      +pi/2   -0.045    0

with theta = (-q1, q2, q3, q4) in pacro's joint coordinates (pacro's J1 axis points down).
pacro's link frames (the report's chain) are not those frames. Frame by frame, spec frame i
seen from pacro's link i is a constant transform (the derivation is checked against the DH
chain at random configurations by ``tests/test_inertials.py``):

- L1 ``shoulder_yaw_link``: identical.
- L2 ``shoulder_pitch_link``: rotated +pi/2 about x (spec y is pacro's z, spec z is pacro's -y).
- L3 ``upper_arm_link``: spec frame 3 sits at the elbow, (0.045, -0.55, 0) in pacro's frame,
  which sits at the shoulder; same axes. The spec's COM, 0.2075 m from the elbow towards the
  shoulder, is 0.3425 m from the shoulder.
- L4 ``forearm_link``: spec frame 4 sits on the forearm tube's axis, (-0.045, 0, 0) from
  pacro's frame at the elbow joint; same axes. The COM is 0.011 m off the tube's axis.

Writing the spec's values unchanged into pacro's frames (as the report's files did) puts the
upper arm's COM 0.21 m behind the shoulder and the forearm's 0.056 m off its tube.
"""

from __future__ import annotations

import numpy as np

LINKS: tuple[str, ...] = ("shoulder_yaw_link", "shoulder_pitch_link", "upper_arm_link",
                          "forearm_link")  # fmt: skip

DH_TABLE: tuple[tuple[float, float, float], ...] = (
    (-np.pi / 2, 0.0, 0.0),
    (np.pi / 2, 0.0, 0.0),
    (-np.pi / 2, 0.045, 0.55),
    (np.pi / 2, -0.045, 0.0),
)
"""Barrett's standard DH table of the 4-DOF WAM: (alpha [rad], a [m], d [m]) per link."""

DH_JOINT_SIGNS: tuple[int, ...] = (-1, 1, 1, 1)
"""theta_i = sign_i * q_i: pacro's J1 axis is Barrett's z0 reversed."""

# Barrett inertial specification in the spec's own frames: mass [kg], COM [m],
# (ixx iyy izz ixy ixz iyz) about the COM [kg m^2]. Masses and COMs with the report's digits.
SPEC: tuple[tuple[float, tuple[float, float, float], tuple[float, ...]], ...] = (
    (10.76768767, (-0.00443422, 0.12189039, -0.00066489),
     (134880.33e-6, 113283.69e-6, 90463.30e-6, -2130.41e-6, -124.85e-6, 685.55e-6)),
    (3.87493756, (-0.00236983, 0.03105614, 0.01542114),
     (21409.58e-6, 13778.75e-6, 15589.06e-6, 271.72e-6, 24.61e-6, -1819.20e-6)),
    (1.80228141, (-0.03825858, 0.20750770, 0.00003309),
     (59110.77e-6, 3245.50e-6, 59270.43e-6, -2496.12e-6, 7.38e-6, -17.67e-6)),
    (1.06513649, (0.01095471, -0.00002567, 0.14053900),
     (18485.77e-6, 18916.58e-6, 1975.17e-6, 2.19e-6, -1608.68e-6, 5.15e-6)),
)  # fmt: skip

_RX_HALF_PI = ((1.0, 0.0, 0.0), (0.0, 0.0, -1.0), (0.0, 1.0, 0.0))
_IDENTITY = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))

SPEC_TO_LINK: tuple[tuple[tuple[tuple[float, ...], ...], tuple[float, float, float]], ...] = (
    (_IDENTITY, (0.0, 0.0, 0.0)),
    (_RX_HALF_PI, (0.0, 0.0, 0.0)),
    (_IDENTITY, (0.045, -0.55, 0.0)),
    (_IDENTITY, (-0.045, 0.0, 0.0)),
)
"""Per link: (rotation, offset) of spec frame i in pacro's link frame i: p_link = R p_spec + t."""


def _matrix(six: tuple[float, ...]) -> np.ndarray:
    ixx, iyy, izz, ixy, ixz, iyz = six
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])


def link_inertials() -> tuple[tuple[float, tuple[float, float, float], tuple[float, ...]], ...]:
    """(mass, COM, COM tensor) of each link in pacro's link frames: the spec, transformed."""
    out = []
    for (mass, com, six), (rot, offset) in zip(SPEC, SPEC_TO_LINK, strict=True):
        r = np.asarray(rot)
        c = r @ np.asarray(com) + np.asarray(offset)
        m = r @ _matrix(six) @ r.T
        six_link = tuple(float(m[i, j]) for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2),
                                                       (1, 2)))  # fmt: skip
        # Rounded to 1e-10 m: the sums are exact to the specification's 8 decimals.
        out.append((mass, tuple(round(float(v), 10) for v in c), six_link))
    return tuple(out)


def dh_frames(q: np.ndarray, base: np.ndarray) -> list[np.ndarray]:
    """World poses (4x4) of spec frames 1-4 at pacro's joint angles ``q`` from frame 0 ``base``."""
    out, pose = [], np.asarray(base, dtype=float).copy()
    for (alpha, a, d), sign, qi in zip(DH_TABLE, DH_JOINT_SIGNS, q, strict=True):
        theta = sign * qi
        ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
        step = np.array([[ct, -st * ca, st * sa, a * ct],
                         [st, ct * ca, -ct * sa, a * st],
                         [0.0, sa, ca, d],
                         [0.0, 0.0, 0.0, 1.0]])  # fmt: skip
        pose = pose @ step
        out.append(pose.copy())
    return out
