"""A URDF for any UR arm, generated from its published parameters.

The frames follow Universal Robots' ROS 2 description (``urdf/ur_macro.xacro``):
``base_link`` → (rpy 0 0 π) → ``base_link_inertia`` → six revolute joints →
``wrist_3_link``; fixed frames ``base`` (the controller's Base frame, which
URScript poses use; it coincides with the DH base frame) and ``flange`` /
``tool0`` (``tool0`` coincides with ``wrist_3_link``). Joint origins come from
the DH parameters exactly as UR's calibration converts them, so the forward
kinematics base → tool0 equals the DH product.

Collision and visual geometry are the cylinders of
`t2a.robot.params.URParams.collision_cylinders`; no meshes are needed.
"""

from __future__ import annotations

import math
from xml.sax.saxutils import quoteattr

from t2a.robot.params import Cylinder, URParams, ur_params

__all__ = ["JOINT_NAMES", "LINK_NAMES", "ur_urdf"]

#: The six joints, base to wrist.
JOINT_NAMES: tuple[str, ...] = (
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "elbow_joint",
    "wrist_1_joint",
    "wrist_2_joint",
    "wrist_3_joint",
)

#: The moving links, in chain order (the child link of each joint).
LINK_NAMES: tuple[str, ...] = (
    "shoulder_link",
    "upper_arm_link",
    "forearm_link",
    "wrist_1_link",
    "wrist_2_link",
    "wrist_3_link",
)

_PI = math.pi


def _f(x: float) -> str:
    return repr(float(x)) if x != 0 else "0"


def _origin(xyz: tuple[float, float, float], rpy: tuple[float, float, float]) -> str:
    return f'<origin xyz="{" ".join(map(_f, xyz))}" rpy="{" ".join(map(_f, rpy))}"/>'


def _cylinder_xml(c: Cylinder, tag: str) -> str:
    centre = list(c.offset)
    index = "xyz".index(c.axis)
    centre[index] = 0.5 * (c.start + c.end)
    rpy = {"x": (0.0, _PI / 2, 0.0), "y": (_PI / 2, 0.0, 0.0), "z": (0.0, 0.0, 0.0)}[c.axis]
    length = abs(c.end - c.start)
    return (
        f"<{tag}>{_origin(tuple(centre), rpy)}"  # type: ignore[arg-type]
        f'<geometry><cylinder radius="{_f(c.radius)}" length="{_f(length)}"/></geometry>'
        f"</{tag}>"
    )


def _inertial(mass: float, radius: float, length: float) -> str:
    m = max(mass, 1e-3)
    ixx = m * (3 * radius**2 + length**2) / 12.0
    izz = m * radius**2 / 2.0
    return (
        f'<inertial><mass value="{_f(m)}"/><origin xyz="0 0 0" rpy="0 0 0"/>'
        f'<inertia ixx="{_f(ixx)}" ixy="0" ixz="0" iyy="{_f(ixx)}" iyz="0" izz="{_f(izz)}"/>'
        f"</inertial>"
    )


def _joint_origins(p: URParams) -> list[tuple[tuple[float, float, float], tuple[float, ...]]]:
    """Joint origins from DH (UR's conversion): xyz, rpy per joint."""
    return [
        ((0.0, 0.0, p.d1), (0.0, 0.0, 0.0)),
        ((0.0, 0.0, 0.0), (_PI / 2, 0.0, 0.0)),
        ((p.a2, 0.0, 0.0), (0.0, 0.0, 0.0)),
        ((p.a3, 0.0, p.d4), (0.0, 0.0, 0.0)),
        ((0.0, -p.d5, 0.0), (_PI / 2, 0.0, 0.0)),
        ((0.0, p.d6, 0.0), (_PI / 2, _PI, _PI)),
    ]


def ur_urdf(model: str | URParams = "ur20", *, name: str | None = None) -> str:
    """The URDF text of a UR arm.

    Args:
        model: a model name known to `t2a.robot.params.ur_params` or a parameter table.
        name: the robot name in the URDF (default: the model name).

    Returns:
        URDF XML; links ``base_link``, ``base_link_inertia``, the six arm links,
        ``flange``, ``tool0`` and ``base``. Cylinders for collision and visual geometry.
    """
    p = model if isinstance(model, URParams) else ur_params(model)
    cyl_by_link: dict[str, list[Cylinder]] = {}
    for c in p.collision_cylinders():
        cyl_by_link.setdefault(c.link, []).append(c)

    def link(name_: str, mass: float | None) -> str:
        cyls = cyl_by_link.get(name_, [])
        parts = [f"<link name={quoteattr(name_)}>"]
        for c in cyls:
            parts.append(_cylinder_xml(c, "visual"))
            parts.append(_cylinder_xml(c, "collision"))
        if mass is not None:
            r = max((c.radius for c in cyls), default=0.05)
            length = max((abs(c.end - c.start) for c in cyls), default=0.1)
            parts.append(_inertial(mass, r, length))
        parts.append("</link>")
        return "".join(parts)

    def fixed(name_: str, parent: str, child: str, rpy: tuple[float, float, float]) -> str:
        return (
            f'<joint name={quoteattr(name_)} type="fixed"><parent link="{parent}"/>'
            f'<child link="{child}"/>{_origin((0.0, 0.0, 0.0), rpy)}</joint>'
        )

    out = [f'<?xml version="1.0"?>\n<robot name={quoteattr(name or p.name)}>']
    out.append(link("base_link", None))
    out.append(link("base_link_inertia", p.masses[0]))
    out.append(fixed("base_link-base_link_inertia", "base_link", "base_link_inertia", (0, 0, _PI)))
    parent = "base_link_inertia"
    for i, ((xyz, rpy), jname, lname) in enumerate(zip(_joint_origins(p), JOINT_NAMES, LINK_NAMES)):
        out.append(link(lname, p.masses[i + 1]))
        out.append(
            f'<joint name="{jname}" type="revolute"><parent link="{parent}"/>'
            f'<child link="{lname}"/>{_origin(xyz, rpy)}'  # type: ignore[arg-type]
            f'<axis xyz="0 0 1"/><limit lower="{_f(p.lower[i])}" upper="{_f(p.upper[i])}" '
            f'effort="{_f(p.effort[i])}" velocity="{_f(p.velocity[i])}"/></joint>'
        )
        parent = lname
    out.append(link("flange", None))
    out.append(fixed("wrist_3-flange", "wrist_3_link", "flange", (0.0, -_PI / 2, -_PI / 2)))
    out.append(link("tool0", None))
    out.append(fixed("flange-tool0", "flange", "tool0", (_PI / 2, 0.0, _PI / 2)))
    out.append(link("base", None))
    out.append(fixed("base_link-base_fixed_joint", "base_link", "base", (0.0, 0.0, _PI)))
    out.append("</robot>\n")
    return "\n".join(out)
