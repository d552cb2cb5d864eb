"""Robot descriptions: ``robots/<name>/robot.yaml`` loaded into a validated ``RobotDescription``.

Pure Python (pydantic, pyyaml, pathlib): importing this module never loads MuJoCo or PlaCo,
so the spec/graph/compiler layers may use it to check that a task file's robot exists.

A robot folder holds one model file (a URDF without a floating joint; PlaCo adds its own
free-flyer and ``csgc.sim.robot`` adds a MuJoCo free joint) and a ``robot.yaml`` naming:

- ``frames``: the URDF frames the controller uses (trunk, feet at the sole centre with z up,
  hand grasp frames, IMU frame);
- ``joint_names``: the actuated body joints, in the order of every joint vector in csgc
  (``SensorFrame.q``, joint targets);
- ``hands``: per hand, its finger joints with their open and fully closed angles;
- ``grasp_references``: per hand, the reference finger postures ``success`` (stopped on a
  handle of ``handle_diameter_m``), ``fail1`` (closed on air, fully closed) and ``fail2``
  (stopped early, on the handle's edge with the fingertips), used to classify a grasp by
  the nearest reference posture (paper Fig. 9);
- ``sensors``: force/torque sensor mount bodies and frames, IMU body, the head camera,
  the torque-sensed joints (``joint_torque``);
- ``gains``: joint servo gains by joint group;
- ``standing``: the standing posture (knees pre-bent) and the resulting trunk height;
- ``start_footprint`` (optional): the box the standing robot fills at its start pose,
  from above, which ``csgc validate`` keeps objects out of;
- ``joint_overload`` (optional): which joints are watched for overload, the fraction of
  their effort limit and the hold time (:class:`JointOverload`); the effort limits
  themselves are the URDF's (:attr:`RobotDescription.effort_nm`);
- ``envelope`` (optional): what the robot can reach, hold and push, measured by
  ``bench/envelope.py`` and ``bench/walk_grid.py`` (:class:`Envelope`); ``csgc validate``
  checks task files against it (``csgc.spec.envelope``, ``docs/envelope.md``).

All angles in radians, lengths in metres, gains in N m/rad and N m s/rad.
"""

from __future__ import annotations

import fnmatch
import math
from pathlib import Path

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from csgc.paths import robots_dir

HAND_NAMES = ("left_hand", "right_hand")
FOOT_NAMES = ("left_foot", "right_foot")
WRENCH_SENSOR_NAMES = ("left_hand", "right_hand", "left_foot", "right_foot")
GRASP_REFERENCE_NAMES = ("success", "fail1", "fail2")


class RobotDescriptionError(ValueError):
    """A robot folder or its robot.yaml is missing or invalid; the message names the file."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Frames(_Strict):
    """URDF frame names (links) the controller and simulator use."""

    trunk: str
    left_foot: str = Field(description="sole centre of the left foot, z up")
    right_foot: str
    left_hand: str = Field(description="grasp point between the fingers (see hand_frame_axes)")
    right_hand: str
    imu: str
    hand_frame_axes: str = Field(
        default="x: approach (palm to fingertips), y: handle axis, "
        "z: closing direction toward the thumb",
        description="documentation of the hand frame convention",
    )


class WrenchSensor(_Strict):
    """A 6-axis force/torque sensor between ``body`` (the measured side) and its parent.

    ``frame`` is the URDF frame at the sensor's measuring point (same pose as ``body``'s
    origin). Readings are the wrench the environment applies on the robot beyond the sensor,
    in the sensor frame: [fx, fy, fz, tx, ty, tz] (N, N m), torque about the sensor origin.
    """

    body: str
    frame: str


class ImuSensor(_Strict):
    body: str
    frame: str


class Camera(_Strict):
    """The head camera whose visual recognition locates known objects (the paper's
    estimator of Manip. Info, Sec. IV-B: "we employ visual recognition").

    Camera frame: ``xyz`` (m) in the URDF link ``body``'s frame, axes parallel to the
    link's (x forward, y left, z up). The camera sees an object when the direction from
    the camera to the object's centre lies inside the field of regard (azimuth within
    +-``azimuth_limit_deg`` of the camera's x axis, elevation in [``elevation_min_deg``,
    ``elevation_max_deg``]: what a head on a pan-tilt neck can look at), its distance is in
    [``min_range_m``, ``max_range_m``], and no other body is on the line of sight.
    A recognition gives the object frame's pose in the camera frame at ``rate_hz``, with
    Gaussian errors: per axis ``position_std_m + position_std_per_m * distance`` (m) and
    ``yaw_std_deg`` (deg) about the object's z, independent per image.
    """

    body: str
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rate_hz: float = Field(default=10.0, gt=0.0)
    azimuth_limit_deg: float = Field(default=80.0, gt=0.0, le=180.0)
    elevation_min_deg: float = Field(default=-80.0, ge=-90.0, le=90.0)
    elevation_max_deg: float = Field(default=30.0, ge=-90.0, le=90.0)
    min_range_m: float = Field(default=0.2, ge=0.0)
    max_range_m: float = Field(default=6.0, gt=0.0)
    position_std_m: float = Field(default=0.002, ge=0.0)
    position_std_per_m: float = Field(default=0.003, ge=0.0)
    yaw_std_deg: float = Field(default=0.3, ge=0.0)


class JointTorqueSensor(_Strict):
    """Joint output torque sensing on the listed joints (fnmatch patterns over
    ``joint_names``, resolved in ``joint_names`` order by
    :attr:`RobotDescription.torque_joints`).

    Each reading is the torque (N m) the joint's servo applies about the joint axis, the
    sign of the joint's positive rotation. On HRP-2 it is estimated from the motor current
    (current x torque constant x gear ratio); in simulation it is the actuator force.
    """

    joints: list[str] = Field(min_length=1)


class Sensors(_Strict):
    wrench: dict[str, WrenchSensor]
    imu: ImuSensor
    camera: Camera | None = None
    joint_torque: JointTorqueSensor | None = None

    @model_validator(mode="after")
    def _all_wrench_sensors(self) -> Sensors:
        missing = set(WRENCH_SENSOR_NAMES) - set(self.wrench)
        if missing:
            raise ValueError(f"sensors.wrench must define {sorted(missing)}")
        return self


class Hand(_Strict):
    """Finger joints of one hand, each with its own actuator and encoder."""

    joints: list[str] = Field(min_length=2)
    open: list[float]
    closed: list[float] = Field(
        description="fully closed on air (the finger servo target when grasping)"
    )

    @model_validator(mode="after")
    def _lengths(self) -> Hand:
        if not (len(self.open) == len(self.closed) == len(self.joints)):
            raise ValueError("hands.<hand>.open/closed must have one angle per finger joint")
        return self


class HandGeometry(_Strict):
    """Jaw geometry of the two-sided hand, in the hand plane (used to compute grasp references).

    Each jaw is a capsule of ``finger_radius_m`` hinged at ``hinge_offset_m`` from the grasp
    axis; at angle 0 it points along the approach direction; positive angles close it.
    The grasp point (handle centre of a good grasp) lies ``hinge_to_grasp_m`` beyond the
    hinge line along the approach direction, and ``palm_to_grasp_m`` beyond the palm's
    face (a handle pushed into the open hand stops there: the touch searches of
    :mod:`csgc.strategies.grasp` locate a bar by it).
    """

    hinge_offset_m: float = Field(gt=0)
    hinge_to_grasp_m: float = Field(gt=0)
    finger_length_m: float = Field(gt=0)
    finger_radius_m: float = Field(gt=0)
    palm_to_grasp_m: float = Field(gt=0)


class GroupGains(_Strict):
    """Joint servo gains for the joints matching ``joints`` (fnmatch patterns)."""

    joints: list[str]
    kp: float = Field(gt=0, description="N m/rad")
    kv: float = Field(ge=0, description="N m s/rad")
    armature: float = Field(ge=0, description="kg m^2 (reflected rotor inertia)")
    damping: float = Field(default=0.0, ge=0, description="passive joint damping, N m s/rad")


class Gains(_Strict):
    groups: dict[str, GroupGains]


class Standing(_Strict):
    posture: dict[str, float] = Field(description="joint angles; joints not listed are 0")
    trunk_height_m: float = Field(
        gt=0, description="trunk frame height above the floor in this posture"
    )
    com_height_m: float = Field(
        gt=0, description="centre of mass height above the floor in this posture"
    )


class FootSize(_Strict):
    length_m: float = Field(gt=0)
    width_m: float = Field(gt=0)


class StartFootprint(_Strict):
    """The robot standing at its start pose (trunk over the world origin, facing +x, the
    standing posture), seen from above: the box that holds every solid of it (feet, legs,
    trunk, arms, open hands), in the world frame (m). Validation refuses objects inside it.
    """

    x_m: tuple[float, float] = Field(description="(min, max) along x, forward (m)")
    y_m: tuple[float, float] = Field(description="(min, max) along y, left (m)")
    height_m: float = Field(gt=0, description="top of the standing robot above the floor (m)")

    @model_validator(mode="after")
    def _ordered(self) -> "StartFootprint":
        if not (self.x_m[0] < self.x_m[1] and self.y_m[0] < self.y_m[1]):
            raise ValueError("start_footprint: min must be below max in x_m and y_m")
        return self


class EnvelopeRange(_Strict):
    """One measured range of the robot, in the unit its name says.

    ``supported``: (low, high) where the robot was measured to manage (the closed loop:
    no fall, the hand on its target); a value outside it gets a warning. ``limit``:
    (low, high) beyond which it cannot (the IK does not reach, or the closed loop falls);
    a value outside it is an error. ``limit`` contains ``supported``.
    """

    supported: tuple[float, float]
    limit: tuple[float, float]

    @model_validator(mode="after")
    def _nested(self) -> "EnvelopeRange":
        (s0, s1), (l0, l1) = self.supported, self.limit
        if not (l0 <= s0 <= s1 <= l1):
            raise ValueError("envelope range: need limit[0] <= supported[0] <= supported[1] "
                             "<= limit[1]")
        return self


class Envelope(_Strict):
    """What the robot can reach, hold and push (``robot.yaml`` ``envelope``).

    Heights are of a grasped handle's grasp point above the floor (m), with the stance
    the object kind's behaviour takes (``csgc.strategies.kinds``); spreads are the
    distance between the two hands' grasp points (m); forces are per hand (N), the
    object's resistance the hands push against while walking; the payload is a mass
    held between the two hands while walking (kg). ``reach_m`` is documentation only:
    the stance is chosen by the strategies, not by the task file.
    """

    one_hand_height_m: EnvelopeRange = Field(description="a door knob, held with one hand")
    two_hand_height_m: EnvelopeRange = Field(
        description="a cart handle or shelf grips, both hands approaching forward")
    side_grip_height_m: EnvelopeRange = Field(
        description="a basket's handles, both hands approaching from the sides")
    front_grip_spread_m: EnvelopeRange = Field(
        description="distance between the hands on a cart handle or the shelf's grips")
    side_grip_spread_m: EnvelopeRange = Field(
        description="distance between the hands on a basket's side handles")
    reach_m: EnvelopeRange = Field(
        description="one hand's grasp point ahead of the mid-feet point at the knob's "
                    "stance and height")
    payload_kg: EnvelopeRange
    push_force_per_hand_n: EnvelopeRange


class JointOverload(_Strict):
    """When a joint counts as overloaded (``robot.yaml`` ``joint_overload``; read by
    :mod:`csgc.estimators.joint_overload`).

    A joint matching ``joints`` (fnmatch patterns over ``joint_names``; each must also be
    torque-sensed, ``sensors.joint_torque``) is overloaded when the absolute value of its
    measured torque stays above ``fraction`` of its effort limit (the URDF's ``effort``,
    :attr:`RobotDescription.effort_nm`) for ``hold_s`` seconds without a break.
    """

    joints: list[str] = Field(min_length=1)
    fraction: float = Field(gt=0.0, le=1.0, description="of the joint's effort limit")
    hold_s: float = Field(gt=0.0, description="s, continuously above")


class _RobotYaml(_Strict):
    name: str
    urdf: str
    license: str
    frames: Frames
    joint_names: list[str] = Field(min_length=1)
    hands: dict[str, Hand]
    hand_geometry: HandGeometry
    handle_diameter_m: float = Field(
        gt=0, description="the handle diameter the success reference is for"
    )
    grasp_references: dict[str, dict[str, list[float]]]
    sensors: Sensors
    gains: Gains
    standing: Standing
    foot: FootSize
    start_footprint: StartFootprint | None = None
    envelope: Envelope | None = None
    joint_overload: JointOverload | None = None


class RobotDescription(_Strict):
    """A validated robot: everything in robot.yaml plus resolved paths.

    Joint vectors everywhere in csgc follow ``joint_names``. Hand finger vectors follow
    ``hands[hand].joints``.
    """

    name: str
    folder: Path
    urdf_path: Path
    license: str
    frames: Frames
    joint_names: tuple[str, ...]
    hands: dict[str, Hand]
    hand_geometry: HandGeometry
    handle_diameter_m: float
    grasp_references: dict[str, dict[str, tuple[float, ...]]]
    sensors: Sensors
    gains: Gains
    standing: Standing
    foot: FootSize
    start_footprint: StartFootprint | None = None
    envelope: Envelope | None = None
    joint_overload: JointOverload | None = None
    effort_nm: dict[str, float] = Field(default_factory=dict)
    """Effort limit (N m) of every joint of ``joint_names`` and the hands, from the URDF's
    ``<limit effort=...>``: the most torque its servo can apply (the simulator's actuator
    force range)."""

    def joints_matching(self, patterns) -> tuple[str, ...]:
        """The joints of ``joint_names`` matching any fnmatch pattern, in that order."""
        return tuple(j for j in self.joint_names
                     if any(fnmatch.fnmatchcase(j, p) for p in patterns))

    @property
    def torque_joints(self) -> tuple[str, ...]:
        """The torque-sensed joints (``SensorFrame.tau`` order); empty without the sensor."""
        jt = self.sensors.joint_torque
        return () if jt is None else self.joints_matching(jt.joints)

    @property
    def hand_joint_names(self) -> tuple[str, ...]:
        """All finger joints, hand by hand in ``HAND_NAMES`` order."""
        return tuple(j for h in HAND_NAMES for j in self.hands[h].joints)

    def gains_for(self, joint: str) -> GroupGains:
        """The gain group whose patterns match ``joint`` (first match in file order)."""
        for group in self.gains.groups.values():
            if any(fnmatch.fnmatchcase(joint, pat) for pat in group.joints):
                return group
        raise KeyError(f"robot {self.name!r}: no gain group matches joint {joint!r}")

    def standing_q(self) -> list[float]:
        """Standing joint angles in ``joint_names`` order (rad)."""
        return [float(self.standing.posture.get(j, 0.0)) for j in self.joint_names]


def jaw_contact_angle(
    geometry: HandGeometry, handle_radius_m: float, handle_depth_m: float | None = None
) -> float:
    """Jaw angle (rad) at which a jaw first touches a handle cylinder centred on the grasp axis.

    Planar model in the hand plane: hinge H at lateral ``d`` (hinge_offset), handle centre C
    on the axis at depth ``a`` beyond the hinge line (default: the grasp point). A jaw at angle
    θ is the segment from H along u = (cos θ, -sin θ) (axial, lateral). It touches the
    handle when the distance from C to the jaw line equals r + ρ (handle + finger radius):
    d cos θ - a sin θ = r + ρ, i.e. θ = acos((r+ρ)/√(a²+d²)) - atan2(a, d), provided the
    foot of the perpendicular lies on the jaw (0 ≤ a cos θ + d sin θ ≤ L).
    """
    d = geometry.hinge_offset_m
    a = geometry.hinge_to_grasp_m if handle_depth_m is None else handle_depth_m
    rho = handle_radius_m + geometry.finger_radius_m
    reach = math.hypot(a, d)
    if rho >= d:
        raise ValueError("handle too thick: it does not fit between the open jaws")
    theta = math.acos(rho / reach) - math.atan2(a, d)
    along = a * math.cos(theta) + d * math.sin(theta)
    if not 0.0 <= along <= geometry.finger_length_m:
        raise ValueError(f"contact point {along:.4f} m along the jaw is off the jaw")
    return theta


def jaw_tip_contact_angle(geometry: HandGeometry, handle_radius_m: float) -> float:
    """Jaw angle (rad) at which the fingertip rests on a handle centred on the grasp axis.

    This is the 'caught on the edge' posture (``fail2``): the handle sits beyond the grasp
    point, so only the jaw tips reach it. With the tip at distance L along the jaw and the
    handle r + ρ inward from it, the handle centre is on the axis when
    L sin θ + (r + ρ) cos θ = d, i.e. θ = asin(d / √(L² + (r+ρ)²)) - atan2(r+ρ, L).
    """
    d = geometry.hinge_offset_m
    length = geometry.finger_length_m
    rho = handle_radius_m + geometry.finger_radius_m
    return math.asin(d / math.hypot(length, rho)) - math.atan2(rho, length)


def _read_yaml(path: Path) -> dict:
    try:
        text = path.read_text()
    except OSError as exc:
        raise RobotDescriptionError(f"{path}: cannot read robot description ({exc})") from exc
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise RobotDescriptionError(f"{path}: not valid YAML: {exc}") from exc
    if not isinstance(data, dict):
        raise RobotDescriptionError(
            f"{path}: expected a mapping at the top level, got {type(data).__name__}"
        )
    return data


def _format_validation(path: Path, exc: ValidationError) -> str:
    lines = [f"{path}: invalid robot description ({exc.error_count()} error(s))"]
    for err in exc.errors():
        where = ".".join(str(p) for p in err["loc"]) or "<top>"
        lines.append(f"  {where}: {err['msg']}")
    return "\n".join(lines)


def _check_consistency(path: Path, raw: _RobotYaml) -> None:
    problems: list[str] = []
    if len(set(raw.joint_names)) != len(raw.joint_names):
        problems.append("joint_names: duplicate names")
    for hand in HAND_NAMES:
        if hand not in raw.hands:
            problems.append(f"hands: missing {hand!r}")
            continue
        refs = raw.grasp_references.get(hand)
        if refs is None:
            problems.append(f"grasp_references: missing {hand!r}")
            continue
        for ref in GRASP_REFERENCE_NAMES:
            if ref not in refs:
                problems.append(f"grasp_references.{hand}: missing {ref!r}")
            elif len(refs[ref]) != len(raw.hands[hand].joints):
                problems.append(
                    f"grasp_references.{hand}.{ref}: expected {len(raw.hands[hand].joints)} angles"
                )
        extra = set(refs) - set(GRASP_REFERENCE_NAMES)
        if extra:
            problems.append(f"grasp_references.{hand}: unknown references {sorted(extra)}")
        overlap = set(raw.hands[hand].joints) & set(raw.joint_names)
        if overlap:
            problems.append(f"hands.{hand}.joints: {sorted(overlap)} also listed in joint_names")
    unknown = set(raw.standing.posture) - set(raw.joint_names)
    if unknown:
        problems.append(f"standing.posture: unknown joints {sorted(unknown)}")
    all_joints = list(raw.joint_names) + [j for h in raw.hands.values() for j in h.joints]
    for joint in all_joints:
        if not any(
            fnmatch.fnmatchcase(joint, p) for g in raw.gains.groups.values() for p in g.joints
        ):
            problems.append(f"gains: no group matches joint {joint!r}")
    if problems:
        raise RobotDescriptionError(
            f"{path}: inconsistent robot description:\n  " + "\n  ".join(problems)
        )


def _urdf_efforts(yaml_path: Path, urdf_path: Path) -> dict[str, float]:
    """Joint name -> the URDF's ``<limit effort>`` (N m) for every joint that has one."""
    import xml.etree.ElementTree as ET

    try:
        root = ET.parse(urdf_path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise RobotDescriptionError(f"{yaml_path}: cannot read urdf {urdf_path}: {exc}") from exc
    out: dict[str, float] = {}
    for joint in root.iter("joint"):
        limit = joint.find("limit")
        if limit is not None and limit.get("effort") is not None:
            out[joint.get("name")] = abs(float(limit.get("effort")))
    return out


def _check_torque_joints(path: Path, raw: _RobotYaml, effort: dict[str, float]) -> None:
    """Torque-sensed and overload-watched joints exist, are sensed, and have an effort limit."""
    def matching(patterns) -> list[str]:
        return [j for j in raw.joint_names if any(fnmatch.fnmatchcase(j, p) for p in patterns)]

    problems: list[str] = []
    sensed: list[str] = []
    if raw.sensors.joint_torque is not None:
        sensed = matching(raw.sensors.joint_torque.joints)
        if not sensed:
            problems.append("sensors.joint_torque.joints: matches no joint of joint_names")
    if raw.joint_overload is not None:
        watched = matching(raw.joint_overload.joints)
        if not watched:
            problems.append("joint_overload.joints: matches no joint of joint_names")
        unsensed = [j for j in watched if j not in sensed]
        if unsensed:
            problems.append(f"joint_overload.joints: {unsensed} are not torque-sensed "
                            "(sensors.joint_torque)")
        no_effort = [j for j in watched if effort.get(j, 0.0) <= 0.0]
        if no_effort:
            problems.append(f"joint_overload.joints: {no_effort} have no effort limit in the URDF")
    if problems:
        raise RobotDescriptionError(
            f"{path}: inconsistent robot description:\n  " + "\n  ".join(problems))


def load_robot(name_or_path: str | Path) -> RobotDescription:
    """Load a robot by name (a folder of ``csgc.paths.robots_dir()``) or by path.

    ``name_or_path`` may be a robot name (``"hrp2box"``), a robot folder, or a robot.yaml
    file. Raises ``RobotDescriptionError`` naming the file and what was expected.
    """
    candidate = Path(name_or_path)
    if candidate.is_file():
        yaml_path = candidate
    elif candidate.is_dir():
        yaml_path = candidate / "robot.yaml"
    elif "/" not in str(name_or_path) and (robots_dir() / str(name_or_path)).is_dir():
        yaml_path = robots_dir() / str(name_or_path) / "robot.yaml"
    else:
        known = ", ".join(list_robots()) or "none"
        raise RobotDescriptionError(
            f"{name_or_path}: no such robot (expected a folder of {robots_dir()} "
            f"with a robot.yaml, or a path to one; known robots: {known})"
        )
    yaml_path = yaml_path.resolve()
    data = _read_yaml(yaml_path)
    try:
        raw = _RobotYaml.model_validate(data)
    except ValidationError as exc:
        raise RobotDescriptionError(_format_validation(yaml_path, exc)) from None
    _check_consistency(yaml_path, raw)
    urdf_path = (yaml_path.parent / raw.urdf).resolve()
    if not urdf_path.is_file():
        raise RobotDescriptionError(f"{yaml_path}: urdf {raw.urdf!r} not found at {urdf_path}")
    fields = raw.model_dump(exclude={"urdf", "joint_names", "grasp_references"})
    effort = _urdf_efforts(yaml_path, urdf_path)
    _check_torque_joints(yaml_path, raw, effort)
    return RobotDescription(
        effort_nm=effort,
        **{k: getattr(raw, k) for k in fields},
        folder=yaml_path.parent,
        urdf_path=urdf_path,
        joint_names=tuple(raw.joint_names),
        grasp_references={
            h: {k: tuple(v) for k, v in refs.items()} for h, refs in raw.grasp_references.items()
        },
    )


def list_robots() -> list[str]:
    """Names of the robot folders (those holding a robot.yaml) in ``robots_dir()``, sorted."""
    root = robots_dir()
    if not root.is_dir():
        return []
    return sorted(p.name for p in root.iterdir() if (p / "robot.yaml").is_file())
