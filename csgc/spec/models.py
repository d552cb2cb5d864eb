"""Pydantic models of the csgc task file (format version 1), as the user writes it.

Conventions used by every field:

* SI units, spelled in the field name: ``_m`` metres, ``_kg``, ``_n`` newtons, ``_nm``
  newton-metres, ``_s`` seconds, ``_mps`` m/s, ``_dps`` degrees/s, ``_deg`` degrees.
* The world frame: z up, the floor at z = 0, the robot starts at the origin facing +x.
* An object's pose is the pose of its *object frame* in the world: ``xyz`` is the origin
  (the centre of the object's footprint on the floor unless the kind says otherwise),
  ``yaw_deg`` the rotation about world z. The object frame's +x is its "front" axis, the
  direction the robot pushes it when it stands behind it facing it.
* Everything outside ``sim:`` is what the robot is allowed to know (shape, kinematics,
  where the handles are). ``sim:`` holds ground truth the simulator uses and the
  controller side must never read (masses, friction, resistances); get the robot-visible
  part with :meth:`ObjectBase.known_model`.

Models are frozen and forbid unknown keys. Validation uses strict types (``"1.5"`` is not a
number, ``yes`` is not a number); lists of three numbers become tuples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Any, ClassVar, Literal, Union

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, model_validator
from pydantic_core import PydanticCustomError

FORMAT_VERSION = 1
"""The task-file format version this module reads (the ``csgc:`` key)."""

OBJECT_KINDS = ("cart", "basket", "shelf", "door", "box")
FAULT_KINDS = ("early-grasp", "obstacle", "mass-change", "sensor-noise", "sensor-dropout")
OBJECTIVE_KINDS = ("pose", "move_by", "velocity", "hinge_deg", "place_on")


def _list_to_tuple(value: Any) -> Any:
    return tuple(value) if isinstance(value, list) else value


Vec3 = Annotated[
    tuple[float, float, float],
    BeforeValidator(_list_to_tuple),
    Field(description="Three numbers [x, y, z]."),
]
Vec2 = Annotated[
    tuple[float, float],
    BeforeValidator(_list_to_tuple),
    Field(description="Two numbers [x, y]."),
]
PositiveFloat = Annotated[float, Field(gt=0)]
NonNegativeFloat = Annotated[float, Field(ge=0)]
Name = Annotated[
    str,
    Field(min_length=1, max_length=128, pattern=r"^[A-Za-z0-9][A-Za-z0-9_\-]*$",
          description="A name: letters, digits, '-', '_'; starts with a letter or digit."),
]


class SpecModel(BaseModel):
    """Base of every task-file model: frozen, unknown keys rejected, strict types."""

    model_config = ConfigDict(
        extra="forbid", frozen=True, strict=True, allow_inf_nan=False,
        validate_default=False, use_attribute_docstrings=True,
    )


# --------------------------------------------------------------------------- poses
class Pose(SpecModel):
    """A planar pose in the world frame: position of the frame origin and yaw about z."""

    xyz: Vec3
    """Origin [x, y, z] in metres, world frame."""
    yaw_deg: float = 0.0
    """Rotation about world z in degrees (counter-clockwise seen from above)."""


# --------------------------------------------------------------------------- objects
@dataclass(frozen=True)
class KindRange:
    """A range of one field of an object kind that runs have shown to work.

    ``path``: the field under the object (``("sim", "mass_kg")``, ``("size_m", 1)``);
    ``low``/``high`` in the field's unit; ``evidence``: the runs that showed it (named in
    the warning a value outside it gets, ``csgc.spec.envelope``; listed in
    docs/envelope.md).
    """

    path: tuple[str | int, ...]
    low: float
    high: float
    evidence: str


_SWEEP_40 = "the +-40 % sweep of tasks/paper-experiment.yaml, seeds 0-9 (docs/benchmarks.md)"
_BUNDLED = "the bundled tasks only (not swept yet)"
_OVERLOAD = (" and tests/scenarios/test_cart_overload.py (58-70 N, 1-2.5 N m: one arm"
             " overloads, two push it)")
_NOT_RUN = "issue 12's ranges; no run yet (the tumble is out of reach, bench/tumble_reach.py)"


class ObjectSimBase(SpecModel):
    """Ground truth of an object, used by the simulator only."""


class ObjectBase(SpecModel):
    """Fields every object kind has."""

    pose: Pose
    """Initial pose of the object frame in the world."""
    sim: ObjectSimBase
    """Ground truth for the simulator; never visible to the controller."""

    envelope: ClassVar[tuple[KindRange, ...]] = ()
    """The ranges of this kind's fields that runs have shown to work, for an object a
    task manipulates (``csgc.spec.envelope`` warns outside them); none by default."""

    def known_model(self) -> dict[str, Any]:
        """Everything the robot may know about the object: all fields except ``sim``.

        Returns a plain dict (JSON-compatible; tuples become lists).
        """
        return self.model_dump(mode="json", exclude={"sim"})


class CartSim(ObjectSimBase):
    """Cart ground truth: the force and moment needed to move it (rolling resistance)."""

    mass_kg: PositiveFloat = 12.0
    """Mass of the empty cart."""
    resistance_force_n: NonNegativeFloat = 7.5
    """Resistance force opposing translation while rolling (N)."""
    resistance_moment_nm: NonNegativeFloat = 0.8
    """Resistance moment opposing rotation about z (N m)."""
    resistance_scales_with_load: bool = False
    """When true, ``resistance_force_n`` and ``resistance_moment_nm`` are the empty
    cart's and both grow in proportion to the weight on the wheels (rolling friction):
    ``F = resistance_force_n * (mass_kg g + N_deck) / (mass_kg g)``, ``N_deck`` the
    normal load of what rests on the deck (N). A 7.7 kg basket on a 12 kg cart makes
    7.5 N into 12.3 N."""


class Cart(ObjectBase):
    """A wheeled cart pushed by its handle. Frame: footprint centre, +x = push direction."""

    kind: Literal["cart"]
    size_m: Vec3 = (0.8, 0.5, 0.75)
    """Bounding box [length x, width y, height z] of the cart body (m)."""
    handle_height_m: PositiveFloat = 0.9
    """Height of the push handle above the floor (m); the handle is at the cart's -x end."""
    handle_width_m: PositiveFloat = 0.5
    """Length of the handle bar along the cart's y axis (m)."""
    deck_height_m: PositiveFloat = 0.75
    """Height of the load surface above the floor (m); objects are placed on it."""
    sim: CartSim = Field(default_factory=CartSim)

    envelope: ClassVar[tuple[KindRange, ...]] = (
        KindRange(("handle_width_m",), 0.5, 0.5, _BUNDLED),
        KindRange(("sim", "mass_kg"), 12.0, 30.0, _BUNDLED),
        KindRange(("sim", "resistance_force_n"), 4.5, 70.0, _SWEEP_40 + _OVERLOAD),
        KindRange(("sim", "resistance_moment_nm"), 0.48, 2.5, _SWEEP_40 + _OVERLOAD),
    )
    """Ranges runs have shown to work, for a cart a task manipulates (``csgc.spec.envelope``)."""


class BasketSim(ObjectSimBase):
    """Basket ground truth: mass and centre of mass."""

    mass_kg: PositiveFloat = 7.7
    """Mass of the basket with its load."""
    com_m: Vec3 = (0.0, 0.0, 0.1)
    """Centre of mass in the basket frame (m)."""


class BasketHandles(SpecModel):
    """Two handles on the basket's +y and -y sides."""

    spacing_m: PositiveFloat = 0.45
    """Distance between the two handles along the basket's y axis (m)."""
    height_m: PositiveFloat = 0.25
    """Height of the handles above the basket's bottom (m)."""


class Basket(ObjectBase):
    """A basket lifted by two side handles. Frame: bottom centre, +x = its front."""

    kind: Literal["basket"]
    size_m: Vec3 = (0.4, 0.4, 0.25)
    """Bounding box [x, y, z] (m)."""
    handles: BasketHandles = Field(default_factory=BasketHandles)
    sim: BasketSim = Field(default_factory=BasketSim)

    envelope: ClassVar[tuple[KindRange, ...]] = (
        KindRange(("size_m", 0), 0.3, 0.3, _BUNDLED),
        KindRange(("sim", "mass_kg"), 4.62, 10.78, _SWEEP_40),
    )
    """Ranges runs have shown to work, for a basket a task manipulates."""


class ShelfSim(ObjectSimBase):
    """Shelf ground truth: mass, floor friction, centre of mass."""

    mass_kg: PositiveFloat = 15.0
    friction: NonNegativeFloat = 0.6
    """Coulomb friction coefficient between shelf and floor."""
    com_m: Vec3 = (0.0, 0.0, 0.9)
    """Centre of mass in the shelf frame (m); a high COM makes it tumble when pushed."""


class Shelf(ObjectBase):
    """A free-standing shelf, pushed or pivoted. Frame: footprint centre, +x = its back."""

    kind: Literal["shelf"]
    size_m: Vec3 = (0.4, 0.8, 1.6)
    """Bounding box [depth x, width y, height z] (m)."""
    grasp_height_m: PositiveFloat = 1.0
    """Height of the side edges the robot holds (m)."""
    sim: ShelfSim = Field(default_factory=ShelfSim)

    envelope: ClassVar[tuple[KindRange, ...]] = (
        KindRange(("size_m", 1), 0.8, 0.8, _BUNDLED),
        KindRange(("size_m", 2), 1.6, 1.6, _BUNDLED),
        KindRange(("sim", "mass_kg"), 9.0, 21.0, _SWEEP_40),
        KindRange(("sim", "friction"), 0.6, 0.6, _BUNDLED),
    )
    """Ranges runs have shown to work, for a shelf a task manipulates."""


class DoorSim(ObjectSimBase):
    """Door ground truth: hinge dynamics and the leaf's mass."""

    mass_kg: PositiveFloat = 10.0
    hinge_damping: NonNegativeFloat = 2.0
    """Viscous damping of the hinge (N m s / rad)."""
    hinge_friction_nm: NonNegativeFloat = 1.0
    """Dry friction torque of the hinge (N m)."""
    hinge_stiffness_nm_per_rad: NonNegativeFloat = 0.0
    """Spring torque per radian pulling the door closed (door closer); 0 = none."""


class Door(ObjectBase):
    """A hinged door opened by its knob.

    Frame: origin on the floor under the centre of the closed leaf; +x points through the
    doorway (the robot approaches facing +x); the leaf lies in the frame's y-z plane.
    ``hinge_side`` is seen from the robot facing +x (left = +y side).
    """

    kind: Literal["door"]
    width_m: PositiveFloat = 0.8
    height_m: PositiveFloat = 2.0
    thickness_m: PositiveFloat = 0.04
    hinge_side: Literal["left", "right"] = "left"
    """Side of the hinge axis, seen from the robot facing +x."""
    opens: Literal["push", "pull"] = "push"
    """push: the leaf swings away from the robot (+x); pull: towards it."""
    knob_height_m: PositiveFloat = 0.9
    """Height of the knob above the floor (m)."""
    knob_offset_m: PositiveFloat = 0.07
    """Distance of the knob from the leaf's free edge (m)."""
    max_open_deg: Annotated[float, Field(gt=0, le=180)] = 100.0
    """Mechanical limit of the opening angle (deg)."""
    sim: DoorSim = Field(default_factory=DoorSim)

    envelope: ClassVar[tuple[KindRange, ...]] = (
        KindRange(("width_m",), 0.9, 0.9, _BUNDLED),
        KindRange(("knob_offset_m",), 0.07, 0.07, _BUNDLED),
        KindRange(("sim", "hinge_damping"), 2.0, 2.0, _BUNDLED),
        KindRange(("sim", "hinge_friction_nm"), 1.0, 1.0, _BUNDLED),
    )
    """Ranges runs have shown to work, for a door a task manipulates."""


class BoxSim(ObjectSimBase):
    """Box ground truth: mass, centre of mass, floor friction."""

    mass_kg: PositiveFloat = 20.0
    com_m: Vec3 = (0.0, 0.0, 0.3)
    """Centre of mass in the box frame (m); the edge-tilt estimator takes it to lie in the
    middle of the footprint (``csgc.estimators.edge_tilt``)."""
    friction: NonNegativeFloat = 0.6
    """Coulomb friction coefficient between box and floor."""


class Box(ObjectBase):
    """A rigid box standing on the floor, to be tumbled over one bottom edge onto its side.

    Frame: footprint centre on the floor, +x = away from its bar (the robot stands at -x
    and tips it about its +x bottom edge), z up. A horizontal bar across the -x face,
    ``bar_height_m`` above the floor, is where the hands hold it (grips 0.15 m either side
    of the centre line, the bar's axis 0.05 m in front of the face)."""

    kind: Literal["box"]
    size_m: Vec3 = (0.4, 0.4, 0.6)
    """Bounding box [depth x, width y, height z] (m)."""
    bar_height_m: PositiveFloat = 0.55
    """Height of the bar's axis above the floor (m)."""
    sim: BoxSim = Field(default_factory=BoxSim)

    envelope: ClassVar[tuple[KindRange, ...]] = (
        KindRange(("size_m", 2), 0.6, 0.6, _NOT_RUN),
        KindRange(("sim", "mass_kg"), 15.0, 30.0, _NOT_RUN),
        KindRange(("sim", "com_m", 2), 0.2, 0.4, _NOT_RUN),
        KindRange(("sim", "friction"), 0.6, 0.6, _NOT_RUN),
    )
    """The ranges issue 12 sets for the box; no task has run on them: the tumble is
    outside hrp2box's reach (``bench/tumble_reach.py``, docs/known-limits.md)."""

    @model_validator(mode="after")
    def _bar_on_the_face(self) -> Box:
        if not 0.0 < self.bar_height_m < self.size_m[2]:
            raise PydanticCustomError(
                "bar_height", "the bar ({bar} m) must be on the box's face, below its "
                "top ({top} m)", {"bar": self.bar_height_m, "top": self.size_m[2]})
        return self


TaskObject = Annotated[Union[Cart, Basket, Shelf, Door, Box], Field(discriminator="kind")]


# --------------------------------------------------------------------------- tasks
class Primitive(SpecModel):
    """One manipulation primitive allowed for a task (e.g. dual-arm push-pull)."""

    type: Name
    """Primitive name from the primitive library (primitives/*.yaml): push-pull, ..."""
    arms: Literal["single", "dual"]
    """Number of arms in contact with the object."""
    hand: Literal["left", "right"] | None = None
    """Which hand a single-arm primitive uses (required for single, forbidden for dual)."""
    priority: Annotated[int, Field(ge=1)] | None = None
    """1 = tried first. Either all primitives of a task give one or none (list order)."""


class MoveBy(SpecModel):
    """Relative motion of the object."""

    xyz: Vec3 = (0.0, 0.0, 0.0)
    """Displacement [x, y, z] (m)."""
    yaw_deg: float = 0.0
    """Rotation about z (deg)."""
    frame: Literal["world", "object"] = "world"
    """Frame of ``xyz``: the world, or the object frame at the start of the task."""


class Velocity(SpecModel):
    """Commanded object velocity (the paper's joystick) with a stop condition."""

    vx_mps: float = 0.0
    vy_mps: float = 0.0
    wz_dps: float = 0.0
    """Yaw rate (deg/s)."""
    frame: Literal["world", "object"] = "world"
    """Frame of (vx, vy): the world, or the moving object frame."""
    after_s: PositiveFloat | None = None
    """Stop after this many seconds in the manipulation phase."""
    distance_m: PositiveFloat | None = None
    """Stop after the object travelled this far (m)."""

    @model_validator(mode="after")
    def _one_stop_condition(self) -> Velocity:
        given = [n for n in ("after_s", "distance_m") if getattr(self, n) is not None]
        if len(given) != 1:
            raise PydanticCustomError(
                "stop_condition",
                "a velocity objective needs exactly one stop condition (after_s or "
                "distance_m), got {given}",
                {"given": ", ".join(given) or "none"},
            )
        if self.vx_mps == 0 and self.vy_mps == 0 and self.wz_dps == 0:
            raise PydanticCustomError("zero_velocity",
                                      "a velocity objective needs a non-zero velocity")
        return self


class PlaceOn(SpecModel):
    """Put the object on top of another object."""

    object: Name
    """Name of the supporting object (e.g. the cart)."""
    offset_xyz: Vec3 = (0.0, 0.0, 0.0)
    """Offset of the placed object's frame from the top centre of the support, in the
    support's frame (m)."""
    yaw_deg: float = 0.0
    """Yaw of the placed object relative to the support (deg)."""


class Objective(SpecModel):
    """The Objective Motion of a task: exactly one of the motion kinds, plus limits."""

    pose: Pose | None = None
    """Target pose of the object frame in the world."""
    move_by: MoveBy | None = None
    velocity: Velocity | None = None
    hinge_deg: Annotated[float, Field(ge=-180, le=180)] | None = None
    """Target opening angle of a door (deg, positive = opening)."""
    place_on: PlaceOn | None = None
    speed_mps: PositiveFloat | None = None
    """Speed limit of the object motion (m/s)."""
    tolerance_m: PositiveFloat = 0.03
    """Position tolerance for convergence (m)."""
    tolerance_deg: PositiveFloat = 3.0
    """Angle tolerance for convergence (deg)."""
    time_limit_s: PositiveFloat | None = None
    """Give up the task after this long (s)."""

    @model_validator(mode="after")
    def _exactly_one_kind(self) -> Objective:
        given = self.kinds_given()
        if len(given) != 1:
            raise PydanticCustomError(
                "objective_kind",
                "an objective needs exactly one of pose, move_by, velocity, hinge_deg, "
                "place_on; got {given}",
                {"given": ", ".join(given) or "none"},
            )
        return self

    def kinds_given(self) -> list[str]:
        return [k for k in OBJECTIVE_KINDS if getattr(self, k) is not None]

    @property
    def kind(self) -> str:
        """Which motion kind this objective is (one of :data:`OBJECTIVE_KINDS`)."""
        return self.kinds_given()[0]


class Task(SpecModel):
    """One task: manipulate one object with the listed primitives to reach the objective."""

    name: Name
    object: Name
    """Name of the object (a key of ``objects``)."""
    primitives: Annotated[list[Primitive], Field(min_length=1, max_length=16)]
    objective: Objective

    def ordered_primitives(self) -> list[Primitive]:
        """Primitives in the order they are tried (priority 1 first; else list order)."""
        indexed = list(enumerate(self.primitives))
        indexed.sort(key=lambda ip: (ip[1].priority if ip[1].priority is not None else ip[0] + 1,
                                     ip[0]))
        return [p for _, p in indexed]


# --------------------------------------------------------------------------- faults
class FaultBase(SpecModel):
    """A simulator-only fault, injected while ``task`` is in ``phase``."""

    task: Name
    phase: Annotated[str, Field(min_length=1, max_length=128)]
    """Phase name of the task's graph, e.g. ``sep1->dbl-f``."""
    at_s: NonNegativeFloat = 0.0
    """Delay after entering the phase (s)."""


class EarlyGraspFault(FaultBase):
    """Close the hand before it reaches the grasp pose (the paper's failed door grasp)."""

    kind: Literal["early-grasp"]
    lead_m: PositiveFloat = 0.05
    """How far short of the grasp pose the hand closes (m)."""
    count: Annotated[int, Field(ge=1, le=100)] = 1
    """How many grasp attempts are affected."""


class GraspSlipFault(FaultBase):
    """The handle slips out of a hand: its fingers are forced open and the firm grasp lets
    go, until the controller commands that hand open too (then it obeys again)."""

    kind: Literal["grasp-slip"]
    hand: Literal["left", "right"] | None = None
    """Which hand; default: the first hand of the task's primitive (left for dual-arm)."""


class ObstacleFault(FaultBase):
    """Put a static box in the way."""

    kind: Literal["obstacle"]
    pose: Pose
    size_m: Vec3 = (0.3, 0.3, 0.5)


class MassChangeFault(FaultBase):
    """Change an object's true mass (e.g. something is put into the basket)."""

    kind: Literal["mass-change"]
    object: Name | None = None
    """Object whose mass changes; default: the task's object."""
    delta_kg: float
    """Added mass (kg; negative removes)."""


class SensorNoiseFault(FaultBase):
    """Add zero-mean Gaussian noise to a sensor."""

    kind: Literal["sensor-noise"]
    sensor: Name
    """Sensor name as the robot's robot.yaml names it (e.g. a wrist F/T sensor)."""
    std: PositiveFloat
    """Standard deviation in the sensor's units."""
    duration_s: PositiveFloat | None = None
    """How long (s); None = until the end of the task."""


class SensorDropoutFault(FaultBase):
    """A sensor stops updating (holds its last value)."""

    kind: Literal["sensor-dropout"]
    sensor: Name
    duration_s: PositiveFloat = 0.5


Fault = Annotated[
    Union[EarlyGraspFault, GraspSlipFault, ObstacleFault, MassChangeFault, SensorNoiseFault, SensorDropoutFault],
    Field(discriminator="kind"),
]


# --------------------------------------------------------------------------- run / room
class RunSettings(SpecModel):
    """Simulation and control settings of ``csgc run``."""

    control_hz: Annotated[float, Field(gt=0, le=10_000)] = 500.0
    """Controller rate (Hz)."""
    physics_dt_s: Annotated[float, Field(gt=0, le=0.1)] = 0.002
    """Physics time step (s); the control period must be a whole number of steps."""
    seed: Annotated[int, Field(ge=0)] = 0
    """Seed of every random draw (sensor noise, ...)."""
    max_sim_time_s: PositiveFloat | None = None
    """Stop the whole run after this much simulated time (s)."""

    @model_validator(mode="after")
    def _control_period_fits(self) -> RunSettings:
        product = self.control_hz * self.physics_dt_s  # may underflow to 0 (1e-320 Hz)
        steps = 1.0 / product if product > 0 else math.inf
        if not math.isfinite(steps) or steps < 1 - 1e-9 or abs(steps - round(steps)) > 1e-6:
            raise PydanticCustomError(
                "control_period",
                "the control period 1/control_hz = {period} s must be a whole multiple of "
                "physics_dt_s = {dt} s",
                {"period": f"{1.0 / self.control_hz:g}", "dt": f"{self.physics_dt_s:g}"},
            )
        return self


class Room(SpecModel):
    """The floor area and walls around the scene (world frame)."""

    min_xy_m: Vec2 = (-1.0, -3.0)
    """Corner of the floor with the smallest x and y (m)."""
    max_xy_m: Vec2 = (7.0, 3.0)
    """Corner of the floor with the largest x and y (m)."""
    wall_height_m: NonNegativeFloat = 2.5
    """Height of the walls around the floor (m); 0 = no walls."""

    @model_validator(mode="after")
    def _corners_ordered(self) -> Room:
        if not (self.min_xy_m[0] < self.max_xy_m[0] and self.min_xy_m[1] < self.max_xy_m[1]):
            raise PydanticCustomError("room_corners",
                                      "min_xy_m must be smaller than max_xy_m in x and y")
        return self


# --------------------------------------------------------------------------- the file
class TaskFile(SpecModel):
    """A csgc task file: the robot, the objects, and the ordered list of tasks."""

    model_config = ConfigDict(title="csgc task file")

    csgc: Literal[1]
    """Format version of the task file."""
    robot: Name
    """Robot name: a folder under robots/ (e.g. hrp2box)."""
    room: Room | None = None
    """Floor and walls; omitted = an open floor without walls."""
    objects: Annotated[dict[Name, TaskObject], Field(min_length=1)]
    """Objects by name; each has a ``kind`` (cart, basket, shelf, door)."""
    tasks: Annotated[list[Task], Field(min_length=1)]
    """Tasks, executed in order."""
    faults: list[Fault] = Field(default_factory=list)
    """Simulator-only fault injection, used by tests and demos."""
    run: RunSettings = Field(default_factory=RunSettings)

    def task(self, name: str) -> Task:
        """The task called ``name`` (KeyError if there is none)."""
        for task in self.tasks:
            if task.name == name:
                return task
        raise KeyError(name)

    def known_objects(self) -> dict[str, dict[str, Any]]:
        """Robot-visible models of all objects (``sim`` removed), by name."""
        return {name: obj.known_model() for name, obj in self.objects.items()}
