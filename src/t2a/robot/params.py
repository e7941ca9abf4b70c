"""Published parameters of Universal Robots arms, one table per model.

Kinematics are UR's DH parameters (the values in UR's ROS description,
``config/<model>/default_kinematics.yaml``): ``d1, a2, a3, d4, d5, d6`` in
metres with ``alpha = (π/2, 0, 0, π/2, -π/2, 0)``. Limits are radians and
rad/s. UR publishes no acceleration or jerk limits: the values here are chosen
conservatively (about a third of what the controllers allow by default for
``movej``) and are parameters, not facts.

Collision geometry is a set of cylinders per link frame of the generated URDF
(see `t2a.robot.urdf`); for the UR20 they are fitted to UR's collision meshes,
for the others they are scaled from the kinematics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from t2a.errors import FeasibilityError

__all__ = ["UR_MODELS", "Cylinder", "URParams", "ur_params"]

_DEG = math.pi / 180.0
_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class Cylinder:
    """A collision cylinder in a link frame.

    Args:
        link: link name in the generated URDF (``shoulder_link``...).
        axis: ``"x"``, ``"y"`` or ``"z"``: the link-frame axis the cylinder runs along.
        start: coordinate along ``axis`` where it starts (m).
        end: coordinate along ``axis`` where it ends (m).
        radius: radius (m).
        offset: centre of the cylinder's axis in the link frame (x, y, z in m); the
            component along ``axis`` is ignored.
    """

    link: str
    axis: str
    start: float
    end: float
    radius: float
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class URParams:
    """Everything the URDF generator and the checks need about one UR model.

    Lengths in metres, angles in radians, speeds in rad/s, masses in kg.
    """

    name: str
    d1: float
    a2: float
    a3: float
    d4: float
    d5: float
    d6: float
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    velocity: tuple[float, ...]
    effort: tuple[float, ...]
    masses: tuple[float, ...]  # base, shoulder, upper arm, forearm, wrist 1, 2, 3
    payload: float
    reach: float
    shoulder_offset: float  # upper-arm tube height along the shoulder-lift axis
    elbow_offset: float  # forearm tube height along the elbow axis
    #: chosen, not published: rad/s² and rad/s³ per joint
    acceleration: tuple[float, ...] = (2.0, 2.0, 2.5, 3.0, 3.0, 3.0)
    jerk: tuple[float, ...] = (15.0, 15.0, 15.0, 20.0, 20.0, 20.0)
    cylinders: tuple[Cylinder, ...] = field(default=())

    def collision_cylinders(self) -> tuple[Cylinder, ...]:
        """The model's collision cylinders: fitted ones if given, else scaled ones."""
        return self.cylinders or _scaled_cylinders(self)


def _scaled_cylinders(p: URParams) -> tuple[Cylinder, ...]:
    """Cylinders scaled from the kinematics for models without fitted geometry."""
    r_big = 0.55 * p.d1 if p.d1 < 0.12 else 0.5 * p.d1
    r_arm = 0.6 * r_big
    r_wrist = 0.45 * p.d5
    return (
        Cylinder("base_link_inertia", "z", 0.0, 0.5 * p.d1, r_big),
        Cylinder("shoulder_link", "z", -0.6 * p.d1, 0.0, 0.8 * r_big),
        Cylinder("upper_arm_link", "x", p.a2, 0.0, r_arm, (0.0, 0.0, p.shoulder_offset)),
        Cylinder("forearm_link", "x", p.a3, 0.0, 0.8 * r_arm, (0.0, 0.0, p.elbow_offset)),
        Cylinder("wrist_1_link", "z", -0.5 * p.d5, 0.35 * p.d5, r_wrist),
        Cylinder("wrist_2_link", "z", -0.5 * p.d6, 0.35 * p.d6, r_wrist),
        Cylinder("wrist_3_link", "z", -0.45 * p.d6, 0.0, r_wrist),
    )


_UR20_CYLINDERS = (
    Cylinder("base_link_inertia", "z", 0.0, 0.109, 0.1225),
    Cylinder("shoulder_link", "y", -0.134, 0.09, 0.09),
    Cylinder("shoulder_link", "z", -0.128, 0.0, 0.09),
    Cylinder("upper_arm_link", "x", -0.862, 0.0, 0.084, (0.0, 0.0, 0.26)),
    Cylinder("upper_arm_link", "z", 0.129, 0.348, 0.09),
    Cylinder("upper_arm_link", "z", 0.129, 0.348, 0.09, (-0.862, 0.0, 0.0)),
    Cylinder("forearm_link", "x", -0.7287, 0.0, 0.065, (0.0, 0.0, 0.043)),
    Cylinder("forearm_link", "z", -0.032, 0.148, 0.075),
    Cylinder("wrist_1_link", "z", -0.078, 0.052, 0.05),
    Cylinder("wrist_2_link", "z", -0.075, 0.05, 0.05),
    Cylinder("wrist_3_link", "z", -0.07, 0.0, 0.05),
)

_LIM6 = (-_TWO_PI, -_TWO_PI, -math.pi, -_TWO_PI, -_TWO_PI, -_TWO_PI)
_UP6 = tuple(-x for x in _LIM6)

#: Model name -> published parameters.
UR_MODELS: dict[str, URParams] = {
    "ur3": URParams(
        name="ur3",
        d1=0.1519,
        a2=-0.24365,
        a3=-0.21325,
        d4=0.11235,
        d5=0.08535,
        d6=0.0819,
        lower=_LIM6,
        upper=_UP6,
        velocity=(180 * _DEG,) * 3 + (360 * _DEG,) * 3,
        effort=(56.0, 56.0, 28.0, 12.0, 12.0, 12.0),
        masses=(2.0, 2.0, 3.42, 1.26, 0.8, 0.8, 0.35),
        payload=3.0,
        reach=0.5,
        shoulder_offset=0.12,
        elbow_offset=0.0,
    ),
    "ur5": URParams(
        name="ur5",
        d1=0.089159,
        a2=-0.425,
        a3=-0.39225,
        d4=0.10915,
        d5=0.09465,
        d6=0.0823,
        lower=_LIM6,
        upper=_UP6,
        velocity=(180 * _DEG,) * 6,
        effort=(150.0, 150.0, 150.0, 28.0, 28.0, 28.0),
        masses=(4.0, 3.7, 8.393, 2.275, 1.219, 1.219, 0.1879),
        payload=5.0,
        reach=0.85,
        shoulder_offset=0.13585,
        elbow_offset=0.016,
    ),
    "ur10": URParams(
        name="ur10",
        d1=0.1273,
        a2=-0.612,
        a3=-0.5723,
        d4=0.163941,
        d5=0.1157,
        d6=0.0922,
        lower=_LIM6,
        upper=_UP6,
        velocity=(120 * _DEG,) * 2 + (180 * _DEG,) * 4,
        effort=(330.0, 330.0, 150.0, 54.0, 54.0, 54.0),
        masses=(4.0, 7.778, 12.93, 3.87, 1.96, 1.96, 0.202),
        payload=10.0,
        reach=1.3,
        shoulder_offset=0.220941,
        elbow_offset=0.049,
    ),
    "ur20": URParams(
        name="ur20",
        d1=0.2363,
        a2=-0.862,
        a3=-0.7287,
        d4=0.201,
        d5=0.1593,
        d6=0.1543,
        lower=_LIM6,
        upper=_UP6,
        velocity=(120 * _DEG, 120 * _DEG, 150 * _DEG, 210 * _DEG, 210 * _DEG, 210 * _DEG),
        effort=(738.0, 738.0, 433.0, 107.0, 107.0, 107.0),
        masses=(4.0, 16.343, 29.632, 7.879, 3.054, 3.126, 0.926),
        payload=20.0,
        reach=1.75,
        shoulder_offset=0.26,
        elbow_offset=0.043,
        acceleration=(1.5, 1.5, 2.0, 3.0, 3.0, 3.0),
        jerk=(10.0, 10.0, 12.0, 20.0, 20.0, 20.0),
        cylinders=_UR20_CYLINDERS,
    ),
}


def ur_params(model: str) -> URParams:
    """The parameter table of a UR model by name (``"ur20"``, ``"ur5"``...).

    Raises:
        FeasibilityError: the model is unknown; the message lists the known ones.
    """
    key = model.lower().replace("-", "").replace("_", "")
    if key not in UR_MODELS:
        raise FeasibilityError(
            f"unknown robot model {model!r}; known models: {', '.join(sorted(UR_MODELS))}. "
            f"Add a URParams table for it in t2a.robot.params."
        )
    return UR_MODELS[key]
