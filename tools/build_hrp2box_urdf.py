"""Generate ``robots/hrp2box/hrp2box.urdf`` from a compact description of primitive shapes.

The robot *hrp2box* is an HRP-2-like humanoid of our own made of boxes, cylinders and
spheres (no meshes). This script is the source of truth for its geometry: it computes
every link's mass properties from its shape (solid, uniform density) and writes the
resulting numbers into the URDF, which is then read as-is by both PlaCo (pinocchio) and
MuJoCo (``csgc.sim.robot``). Re-run it after editing the tables below::

    python tools/build_hrp2box_urdf.py            # rewrites robots/hrp2box/hrp2box.urdf

Conventions (zero configuration): x forward, y left, z up; legs straight, arms hanging
down. Units: metres, kilograms, radians, newton-metres.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

OUTPUT = Path(__file__).resolve().parent.parent / "robots" / "hrp2box" / "hrp2box.urdf"

# ---------------------------------------------------------------------------------------
# Hand geometry (shared with robot.yaml's ``hand_geometry`` block; see README).
# In the hand link frame (origin = wrist F/T sensor, zero pose = world axes): the palm
# hangs below the sensor, the two jaws are hinged at x = +/-FINGER_HINGE_X, z = HINGE_Z and
# point along -z; the thumb is on +x, the two-finger side on -x. A jaw closes by rotating
# its tip toward x = 0 (positive joint angle closes).
# ---------------------------------------------------------------------------------------
PALM_HALF = (0.045, 0.040, 0.0325)  # palm box half sizes (x = closing dir, y = handle axis, z)
PALM_CENTER_Z = -0.0325
FINGER_HINGE_X = 0.050
HINGE_Z = -0.068
FINGER_LENGTH = 0.090  # hinge to fingertip centre
FINGER_RADIUS = 0.009
FINGER_PAIR_Y = 0.022  # the two fingers of the finger side sit at y = +/-FINGER_PAIR_Y
GRASP_DEPTH = 0.045  # grasp point (handle centre) below the hinge line
FOOT_SIZE = (0.24, 0.14, 0.03)
SOLE_FROM_ANKLE_FT = (0.02, 0.0, -0.045)  # sole centre in the foot link (ankle F/T) frame


@dataclass
class Shape:
    """A solid primitive. ``kind`` in {box, cylinder, sphere}; cylinder axis = local z."""

    kind: str
    size: tuple[float, ...]  # box: full extents (x, y, z); cylinder: (radius, length); sphere: (r,)
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    collision: bool = False
    color: str = "grey"

    def local_inertia(self, mass: float) -> np.ndarray:
        """Inertia tensor about the shape centre, in the shape frame (kg m^2)."""
        if self.kind == "box":
            x, y, z = self.size
            return mass / 12.0 * np.diag([y * y + z * z, x * x + z * z, x * x + y * y])
        if self.kind == "cylinder":
            r, h = self.size
            ixx = mass * (3 * r * r + h * h) / 12.0
            return np.diag([ixx, ixx, mass * r * r / 2.0])
        if self.kind == "sphere":
            (r,) = self.size
            return np.eye(3) * 0.4 * mass * r * r
        raise ValueError(self.kind)

    def volume(self) -> float:
        if self.kind == "box":
            return float(np.prod(self.size))
        if self.kind == "cylinder":
            r, h = self.size
            return math.pi * r * r * h
        return 4.0 / 3.0 * math.pi * self.size[0] ** 3


@dataclass
class Link:
    name: str
    mass: float = 0.0  # 0 => massless frame link
    shapes: list[Shape] = field(default_factory=list)


@dataclass
class Joint:
    name: str
    kind: str  # revolute | fixed
    parent: str
    child: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    lower: float = 0.0
    upper: float = 0.0
    effort: float = 0.0
    velocity: float = 0.0


def rpy_matrix(rpy: tuple[float, float, float]) -> np.ndarray:
    """URDF fixed-axis roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = (
        math.cos(r),
        math.sin(r),
        math.cos(p),
        math.sin(p),
        math.cos(y),
        math.sin(y),
    )
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def composite_inertia(link: Link) -> tuple[np.ndarray, np.ndarray]:
    """Split the link mass over its shapes by volume; return (COM, inertia about COM)."""
    vols = np.array([s.volume() for s in link.shapes])
    masses = link.mass * vols / vols.sum()
    com = sum(m * np.array(s.xyz) for m, s in zip(masses, link.shapes)) / link.mass
    inertia = np.zeros((3, 3))
    for m, s in zip(masses, link.shapes):
        rot = rpy_matrix(s.rpy)
        d = np.array(s.xyz) - com
        inertia += rot @ s.local_inertia(m) @ rot.T + m * (d @ d * np.eye(3) - np.outer(d, d))
    return com, inertia


ROT_X90 = (math.pi / 2, 0.0, 0.0)  # turns a z-axis cylinder into a y-axis one
ROT_Y90 = (0.0, math.pi / 2, 0.0)  # turns a z-axis cylinder into an x-axis one


def leg(side: str, sign: float) -> tuple[list[Link], list[Joint]]:
    """6-dof leg: hip yaw/roll/pitch, knee, ankle pitch/roll, then the ankle F/T and foot."""
    p = f"{side}_"
    links = [
        Link(p + "hip_yaw_link", 0.7, [Shape("cylinder", (0.05, 0.06), (0, 0, -0.03))]),
        Link(p + "hip_roll_link", 0.9, [Shape("box", (0.08, 0.08, 0.08), (0, 0, 0))]),
        Link(p + "thigh_link", 4.5, [Shape("box", (0.11, 0.10, 0.28), (0, 0, -0.15))]),
        Link(p + "shin_link", 2.6, [Shape("box", (0.10, 0.09, 0.27), (0, 0, -0.15))]),
        Link(p + "ankle_pitch_link", 0.4, [Shape("cylinder", (0.03, 0.07), (0, 0, 0), ROT_X90)]),
        Link(p + "ankle_roll_link", 0.3, [Shape("box", (0.06, 0.06, 0.04), (0, 0, -0.03))]),
        Link(
            p + "foot_link",
            1.2,
            [
                Shape(
                    "box",
                    FOOT_SIZE,
                    (SOLE_FROM_ANKLE_FT[0], 0, SOLE_FROM_ANKLE_FT[2] + FOOT_SIZE[2] / 2),
                    collision=True,
                    color="dark",
                )
            ],
        ),
        Link(p + "foot"),
        Link(p + "ankle_ft"),
    ]
    # hip roll limits: outward positive for the left leg, mirrored for the right.
    roll_lo, roll_hi = (-0.35, 0.6) if sign > 0 else (-0.6, 0.35)
    yaw_lo, yaw_hi = (-0.5, 0.8) if sign > 0 else (-0.8, 0.5)
    joints = [
        Joint(
            p + "hip_yaw",
            "revolute",
            "trunk",
            p + "hip_yaw_link",
            (0, sign * 0.09, -0.08),
            axis=(0, 0, 1),
            lower=yaw_lo,
            upper=yaw_hi,
            effort=150,
            velocity=6,
        ),
        Joint(
            p + "hip_roll",
            "revolute",
            p + "hip_yaw_link",
            p + "hip_roll_link",
            (0, 0, -0.06),
            axis=(1, 0, 0),
            lower=roll_lo,
            upper=roll_hi,
            effort=250,
            velocity=6,
        ),
        Joint(
            p + "hip_pitch",
            "revolute",
            p + "hip_roll_link",
            p + "thigh_link",
            (0, 0, 0),
            axis=(0, 1, 0),
            lower=-2.0,
            upper=0.7,
            effort=250,
            velocity=6,
        ),
        Joint(
            p + "knee",
            "revolute",
            p + "thigh_link",
            p + "shin_link",
            (0, 0, -0.30),
            axis=(0, 1, 0),
            lower=0.0,
            upper=2.4,
            effort=350,
            velocity=6,
        ),
        Joint(
            p + "ankle_pitch",
            "revolute",
            p + "shin_link",
            p + "ankle_pitch_link",
            (0, 0, -0.30),
            axis=(0, 1, 0),
            lower=-1.3,
            upper=0.8,
            effort=200,
            velocity=6,
        ),
        Joint(
            p + "ankle_roll",
            "revolute",
            p + "ankle_pitch_link",
            p + "ankle_roll_link",
            (0, 0, 0),
            axis=(1, 0, 0),
            lower=-0.5,
            upper=0.5,
            effort=150,
            velocity=6,
        ),
        Joint(p + "ankle_ft_mount", "fixed", p + "ankle_roll_link", p + "foot_link", (0, 0, -0.06)),
        Joint(p + "sole_frame", "fixed", p + "foot_link", p + "foot", SOLE_FROM_ANKLE_FT),
        Joint(p + "ankle_ft_frame", "fixed", p + "foot_link", p + "ankle_ft", (0, 0, 0)),
    ]
    return links, joints


def arm(side: str, sign: float) -> tuple[list[Link], list[Joint]]:
    """7-dof arm: shoulder pitch/roll/yaw, elbow, wrist yaw/pitch/roll, wrist F/T, 2-jaw hand."""
    p = f"{side}_"
    palm = Shape(
        "box", tuple(2 * h for h in PALM_HALF), (0, 0, PALM_CENTER_Z), collision=True, color="dark"
    )
    jaw = (0, 0, -FINGER_LENGTH / 2)
    links = [
        Link(
            p + "shoulder_pitch_link", 0.7, [Shape("cylinder", (0.045, 0.08), (0, 0, 0), ROT_X90)]
        ),
        Link(p + "shoulder_roll_link", 0.6, [Shape("cylinder", (0.04, 0.07), (0, 0, 0), ROT_Y90)]),
        Link(p + "upper_arm_link", 1.9, [Shape("box", (0.08, 0.08, 0.21), (0, 0, -0.125))]),
        Link(
            p + "forearm_link",
            1.3,
            [Shape("box", (0.07, 0.07, 0.19), (0, 0, -0.11), collision=True)],
        ),
        Link(p + "wrist_yaw_link", 0.25, [Shape("cylinder", (0.03, 0.03), (0, 0, -0.015))]),
        Link(p + "wrist_pitch_link", 0.25, [Shape("cylinder", (0.028, 0.05), (0, 0, 0), ROT_X90)]),
        Link(p + "wrist_roll_link", 0.2, [Shape("cylinder", (0.03, 0.03), (0, 0, -0.015))]),
        Link(p + "hand_link", 0.45, [palm]),
        Link(
            p + "thumb_link",
            0.08,
            [Shape("cylinder", (FINGER_RADIUS, FINGER_LENGTH), jaw, collision=True, color="dark")],
        ),
        Link(
            p + "fingers_link",
            0.14,
            [
                Shape(
                    "cylinder",
                    (FINGER_RADIUS, FINGER_LENGTH),
                    (0, FINGER_PAIR_Y, jaw[2]),
                    collision=True,
                    color="dark",
                ),
                Shape(
                    "cylinder",
                    (FINGER_RADIUS, FINGER_LENGTH),
                    (0, -FINGER_PAIR_Y, jaw[2]),
                    collision=True,
                    color="dark",
                ),
            ],
        ),
        Link(p + "hand"),
        Link(p + "wrist_ft"),
    ]
    roll_lo, roll_hi = (-0.3, 1.8) if sign > 0 else (-1.8, 0.3)
    joints = [
        Joint(
            p + "shoulder_pitch",
            "revolute",
            "chest_link",
            p + "shoulder_pitch_link",
            (0, sign * 0.20, 0.27),
            axis=(0, 1, 0),
            lower=-3.1,
            upper=1.0,
            effort=80,
            velocity=5,
        ),
        Joint(
            p + "shoulder_roll",
            "revolute",
            p + "shoulder_pitch_link",
            p + "shoulder_roll_link",
            (0, 0, 0),
            axis=(1, 0, 0),
            lower=roll_lo,
            upper=roll_hi,
            effort=80,
            velocity=5,
        ),
        Joint(
            p + "shoulder_yaw",
            "revolute",
            p + "shoulder_roll_link",
            p + "upper_arm_link",
            (0, 0, 0),
            axis=(0, 0, 1),
            lower=-1.7,
            upper=1.7,
            effort=60,
            velocity=5,
        ),
        Joint(
            p + "elbow",
            "revolute",
            p + "upper_arm_link",
            p + "forearm_link",
            (0, 0, -0.25),
            axis=(0, 1, 0),
            lower=-2.4,
            upper=0.05,
            effort=60,
            velocity=5,
        ),
        Joint(
            p + "wrist_yaw",
            "revolute",
            p + "forearm_link",
            p + "wrist_yaw_link",
            (0, 0, -0.22),
            axis=(0, 0, 1),
            lower=-1.7,
            upper=1.7,
            effort=25,
            velocity=5,
        ),
        Joint(
            p + "wrist_pitch",
            "revolute",
            p + "wrist_yaw_link",
            p + "wrist_pitch_link",
            (0, 0, -0.03),
            axis=(0, 1, 0),
            lower=-1.3,
            upper=1.3,
            effort=25,
            velocity=5,
        ),
        Joint(
            p + "wrist_roll",
            "revolute",
            p + "wrist_pitch_link",
            p + "wrist_roll_link",
            (0, 0, 0),
            axis=(1, 0, 0),
            lower=-1.3,
            upper=1.3,
            effort=25,
            velocity=5,
        ),
        Joint(p + "wrist_ft_mount", "fixed", p + "wrist_roll_link", p + "hand_link", (0, 0, -0.03)),
        Joint(
            p + "thumb",
            "revolute",
            p + "hand_link",
            p + "thumb_link",
            (FINGER_HINGE_X, 0, HINGE_Z),
            axis=(0, 1, 0),
            lower=-0.3,
            upper=1.3,
            effort=1.5,
            velocity=4,
        ),
        Joint(
            p + "fingers",
            "revolute",
            p + "hand_link",
            p + "fingers_link",
            (-FINGER_HINGE_X, 0, HINGE_Z),
            axis=(0, -1, 0),
            lower=-0.3,
            upper=1.3,
            effort=1.5,
            velocity=4,
        ),
        # grasp frame: x = approach (palm -> fingertips), y = handle axis, z = toward the thumb
        Joint(
            p + "grasp_frame",
            "fixed",
            p + "hand_link",
            p + "hand",
            (0, 0, HINGE_Z - GRASP_DEPTH),
            rpy=(0.0, math.pi / 2, 0.0),
        ),
        Joint(p + "wrist_ft_frame", "fixed", p + "hand_link", p + "wrist_ft", (0, 0, 0)),
    ]
    return links, joints


def body() -> tuple[list[Link], list[Joint]]:
    links = [
        Link("trunk", 8.5, [Shape("box", (0.20, 0.24, 0.14))]),
        Link("chest_yaw_link", 1.0, [Shape("cylinder", (0.06, 0.06), (0, 0, 0.03))]),
        Link("chest_link", 12.0, [Shape("box", (0.22, 0.30, 0.30), (0, 0, 0.17))]),
        Link(
            "head_link",
            3.2,
            [
                Shape("cylinder", (0.03, 0.04), (0, 0, 0.02)),
                Shape("box", (0.16, 0.14, 0.16), (0, 0, 0.12)),
            ],
        ),
        Link("imu"),
    ]
    joints = [
        Joint(
            "chest_yaw",
            "revolute",
            "trunk",
            "chest_yaw_link",
            (0, 0, 0.07),
            axis=(0, 0, 1),
            lower=-0.8,
            upper=0.8,
            effort=150,
            velocity=4,
        ),
        Joint(
            "chest_pitch",
            "revolute",
            "chest_yaw_link",
            "chest_link",
            (0, 0, 0.08),
            axis=(0, 1, 0),
            lower=-0.2,
            upper=0.8,
            effort=200,
            velocity=4,
        ),
        Joint("head_mount", "fixed", "chest_link", "head_link", (0, 0, 0.32)),
        Joint("imu_mount", "fixed", "trunk", "imu", (0, 0, 0)),
    ]
    return links, joints


COLORS = {"grey": "0.7 0.7 0.75 1", "dark": "0.25 0.25 0.3 1"}


def fmt(v) -> str:
    return " ".join(f"{x:.6g}" for x in v)


def geometry_xml(s: Shape) -> str:
    if s.kind == "box":
        return f'<box size="{fmt(s.size)}"/>'
    if s.kind == "cylinder":
        return f'<cylinder radius="{s.size[0]:.6g}" length="{s.size[1]:.6g}"/>'
    return f'<sphere radius="{s.size[0]:.6g}"/>'


def link_xml(link: Link) -> str:
    out = [f"  <link name={quoteattr(link.name)}>"]
    if link.mass > 0:
        com, inertia = composite_inertia(link)
        i = inertia
        out += [
            "    <inertial>",
            f'      <origin xyz="{fmt(com)}" rpy="0 0 0"/>',
            f'      <mass value="{link.mass:.6g}"/>',
            (
                f'      <inertia ixx="{i[0, 0]:.6g}" ixy="{i[0, 1]:.6g}" ixz="{i[0, 2]:.6g}" '
                f'iyy="{i[1, 1]:.6g}" iyz="{i[1, 2]:.6g}" izz="{i[2, 2]:.6g}"/>'
            ),
            "    </inertial>",
        ]
    for s in link.shapes:
        origin = f'<origin xyz="{fmt(s.xyz)}" rpy="{fmt(s.rpy)}"/>'
        out += [
            "    <visual>",
            f"      {origin}",
            f"      <geometry>{geometry_xml(s)}</geometry>",
            f'      <material name="{s.color}"><color rgba="{COLORS[s.color]}"/></material>',
            "    </visual>",
        ]
        if s.collision:
            out += [
                "    <collision>",
                f"      {origin}",
                f"      <geometry>{geometry_xml(s)}</geometry>",
                "    </collision>",
            ]
    out.append("  </link>")
    return "\n".join(out)


def joint_xml(j: Joint) -> str:
    out = [
        f'  <joint name={quoteattr(j.name)} type="{j.kind}">',
        f'    <parent link="{j.parent}"/>',
        f'    <child link="{j.child}"/>',
        f'    <origin xyz="{fmt(j.xyz)}" rpy="{fmt(j.rpy)}"/>',
    ]
    if j.kind == "revolute":
        out += [
            f'    <axis xyz="{fmt(j.axis)}"/>',
            (
                f'    <limit lower="{j.lower:.6g}" upper="{j.upper:.6g}" effort="{j.effort:.6g}" '
                f'velocity="{j.velocity:.6g}"/>'
            ),
        ]
    out.append("  </joint>")
    return "\n".join(out)


def build() -> str:
    links, joints = body()
    for side, sign in (("left", 1.0), ("right", -1.0)):
        for part in (leg(side, sign), arm(side, sign)):
            links += part[0]
            joints += part[1]
    total = sum(link.mass for link in links)
    header = [
        '<?xml version="1.0"?>',
        "<!-- hrp2box: an HRP-2-like humanoid of primitive shapes. Copyright the csgc authors,",
        "     Apache-2.0. GENERATED by tools/build_hrp2box_urdf.py: edit that file, not this one.",
        f"     Total mass {total:.3f} kg. Inertias computed from the solid shapes. -->",
        '<robot name="hrp2box">',
        "  <!-- read by MuJoCo only (pinocchio/PlaCo ignore it): keep fixed frames and visuals -->",
        "  <mujoco>",
        '    <compiler fusestatic="false" discardvisual="false" balanceinertia="false"',
        '              angle="radian"/>',
        "  </mujoco>",
    ]
    body_xml = [link_xml(link) for link in links] + [joint_xml(j) for j in joints]
    return "\n".join(header + body_xml + ["</robot>", ""])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=OUTPUT)
    args = parser.parse_args()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(build())
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
