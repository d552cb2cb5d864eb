"""The object-kind registry: one bundle per kind, registered once.

An object kind is what a task file's ``kind:`` names (cart, basket, shelf, door). Every
layer needs a part of it, and each part lives in the layer that may hold it:

==================  =====================================  ===============================
part                a dotted path to                       read by
==================  =====================================  ===============================
``spec_model``      the pydantic model (``csgc.spec``)     the spec layer, the compiler
``solid``           ``solid(name, obj) -> Solid``          ``csgc.spec.placement``
``sim_builder``     an ``ObjectKind`` class (``csgc.sim``)  the simulator
``behaviour``       an ``ObjectBehaviour`` class           the strategies
``objective_check`` ``check(objective, start, end, all)``  the runtime's evaluation
``envelope_check``  ``check(o: ObjectEnvelope) -> None``   ``csgc.spec.envelope``
==================  =====================================  ===============================

plus plain data: ``truth_keys`` (what the simulator's ``truth()`` reports),
``objectives`` (the objective motions the kind accepts), ``supports_objects`` (whether
something can be placed on it), ``stands_in_wall`` (it is built into a room wall, which
gets an opening).

The parts are given as ``"module:attribute"`` strings and imported only when a layer
asks for its part (:meth:`ObjectKindBundle.behaviour`, ...): so this module imports
nothing of csgc, every layer may import it (the layering of docs/architecture.md holds),
and ``csgc validate`` never imports MuJoCo. A part may also be given as the object
itself (a class or a function), for kinds defined in a test or a plug-in.

Plug-ins register bundles through the entry point group ``csgc.object_kinds`` (an entry
point's value is a bundle or a callable returning one), loaded by
:func:`load_plugin_kinds` (``csgc run --plugins``).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from typing import Any, Callable

ENTRY_POINT_GROUP = "csgc.object_kinds"

ALL_OBJECTIVES = frozenset({"pose", "move_by", "velocity", "hinge_deg", "place_on"})
"""Every objective motion of the task file (``csgc.spec.models.OBJECTIVE_KINDS``)."""
MOVING_OBJECTIVES = ALL_OBJECTIVES - {"hinge_deg"}
"""The objectives of an object that moves as a whole."""


class UnknownObjectKind(KeyError):
    """No object kind is registered under the requested name."""

    def __init__(self, name: str, known: list[str]):
        self.name, self.known = name, known
        super().__init__(f"unknown object kind {name!r}; known: {', '.join(known) or '(none)'}")


def _resolve(ref: Any) -> Any:
    """The object a ``"module:attribute"`` reference names (non-strings pass through)."""
    if not isinstance(ref, str):
        return ref
    module, _, attr = ref.partition(":")
    obj = importlib.import_module(module)
    for part in attr.split("."):
        obj = getattr(obj, part)
    return obj


@dataclass(frozen=True, eq=False)
class ObjectKindBundle:
    """Everything csgc knows of one object kind (see the module docstring).

    Attributes:
        name: the task file's ``kind:`` value.
        spec_model: the task-file model (a ``csgc.spec.models.ObjectBase`` subclass).
        solid: ``solid(name, obj) -> csgc.spec.placement.Solid``, the boxes the object
            occupies (world frame, m) for the placement checks; None: the object is not
            checked for overlaps.
        sim_builder: the simulator's ``csgc.sim.objects.base.ObjectKind`` subclass.
        behaviour: the strategies' ``csgc.strategies.kinds.base.ObjectBehaviour``
            subclass.
        truth_keys: the keys ``sim_builder().truth()`` reports (``csgc.sim.truth``).
        objectives: the objective motions a task on this kind may have.
        supports_objects: whether a ``place_on`` objective may put an object on it.
        stands_in_wall: the object is built into a room wall (a door): the wall gets an
            opening and its frame does not count as overlapping the wall.
        truth_marker: a key of a task's truths in ``summary.json`` that tells this kind
            from the kinds registered after it (:func:`kind_from_truth`).
        objective_check: replaces ``csgc.runtime.evaluation.objective_check`` for this
            kind (same signature); None: the generic check.
        primitives: the primitive types a task on this kind may use (``csgc validate``
            refuses others, with ``primitives_hint`` as the hint); None: any.
        envelope_check: ``check(o: csgc.spec.envelope.ObjectEnvelope) -> None``, which
            of the object's values meet which of the robot's ranges (robot.yaml
            ``envelope``), reported through ``o.robot_range``; called for each object a
            task manipulates. None: none of them (the kind's own ranges, its model's
            ``envelope``, are checked either way).
    """

    name: str
    spec_model: Any = None
    sim_builder: Any = None
    behaviour: Any = None
    truth_keys: frozenset[str] = frozenset()
    solid: Any = None
    objectives: frozenset[str] = MOVING_OBJECTIVES
    supports_objects: bool = True
    stands_in_wall: bool = False
    objective_check: Any = None
    truth_marker: str = ""
    primitives: frozenset[str] | None = None
    primitives_hint: str = ""
    envelope_check: Any = None
    _cache: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    def _instance(self, part: str) -> Any:
        if part not in self._cache:
            ref = getattr(self, part)
            if ref is None:
                raise LookupError(f"object kind {self.name!r} has no {part}")
            self._cache[part] = _resolve(ref)()
        return self._cache[part]

    def _function(self, part: str) -> Callable[..., Any] | None:
        ref = getattr(self, part)
        if ref is None:
            return None
        if part not in self._cache:
            self._cache[part] = _resolve(ref)
        return self._cache[part]

    def spec_class(self) -> type:
        """The task-file model class."""
        return _resolve(self.spec_model)

    def sim(self) -> Any:
        """The simulator's builder (one shared instance)."""
        return self._instance("sim_builder")

    def behaviour_instance(self) -> Any:
        """The strategies' behaviour (one shared instance)."""
        return self._instance("behaviour")

    def solid_function(self) -> Callable[..., Any] | None:
        """The placement solid function, or None."""
        return self._function("solid")

    def objective_check_function(self) -> Callable[..., Any] | None:
        """The kind's own objective check, or None for the generic one."""
        return self._function("objective_check")

    def envelope_check_function(self) -> Callable[..., Any] | None:
        """The kind's robot-envelope check, or None."""
        return self._function("envelope_check")


_KINDS: dict[str, ObjectKindBundle] = {}


def register(bundle: ObjectKindBundle) -> ObjectKindBundle:
    """Register ``bundle`` under its name; a name already taken is refused (ValueError)."""
    if not isinstance(bundle, ObjectKindBundle):
        raise TypeError(f"expected an ObjectKindBundle, got {type(bundle).__name__}")
    if not bundle.name:
        raise ValueError("an object kind needs a non-empty name")
    if bundle.name in _KINDS:
        raise ValueError(f"object kind {bundle.name!r} is already registered")
    unknown = set(bundle.objectives) - ALL_OBJECTIVES
    if unknown:
        raise ValueError(f"object kind {bundle.name!r}: unknown objectives {sorted(unknown)}")
    _KINDS[bundle.name] = bundle
    return bundle


def unregister(name: str) -> None:
    """Remove the kind ``name`` (for tests that register a kind of their own)."""
    _KINDS.pop(name, None)


def get(name: str) -> ObjectKindBundle:
    """The bundle of kind ``name``; :class:`UnknownObjectKind` names the known kinds."""
    try:
        return _KINDS[name]
    except KeyError:
        raise UnknownObjectKind(name, known()) from None


def known() -> list[str]:
    """Names of the registered kinds, sorted."""
    return sorted(_KINDS)


def bundles() -> list[ObjectKindBundle]:
    """The registered bundles, sorted by name."""
    return [_KINDS[n] for n in known()]


def kind_from_truth(truth: dict[str, Any]) -> str | None:
    """The kind whose ``truth_marker`` is a key of ``truth`` (a task's truths in
    ``summary.json``), or None: what a run directory without its plan tells of an
    object's kind. When several markers are there (a box reports a tilt as a shelf
    does), the kind sharing the most keys with ``truth`` wins, then the first
    registered."""
    found = [b for b in _KINDS.values() if b.truth_marker and b.truth_marker in truth]
    if not found:
        return None
    return max(found, key=lambda b: len(set(b.truth_keys) & set(truth))).name


def load_plugin_kinds() -> list[str]:
    """Register the bundles of the entry point group ``csgc.object_kinds``; returns
    their names. A plug-in whose name is already registered is refused (ValueError)."""
    from importlib.metadata import entry_points

    names = []
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        if ep.name in _KINDS:
            continue
        obj = ep.load()
        bundle = obj if isinstance(obj, ObjectKindBundle) else obj()
        register(bundle)
        names.append(bundle.name)
    return names


# --------------------------------------------------------------------------- built-ins
_M = "csgc.spec.models:"
_P = "csgc.spec.placement:"
_E = "csgc.spec.kind_envelopes:"
# in this order: a run without its plan is told by the first kind whose truth marker
# its truths have (a shelf's truths have a resistance too, a door's a mass, a box's
# a tilt)
register(ObjectKindBundle(
    name="door", truth_marker="hinge_deg", spec_model=_M + "Door", solid=_P + "door_solid",
    sim_builder="csgc.sim.objects.door:DoorKind",
    behaviour="csgc.strategies.kinds.door:DoorBehaviour",
    truth_keys=frozenset({"hinge_deg", "hinge_damping", "hinge_friction_nm",
                          "hinge_stiffness_nm_per_rad", "hinge_resistance_nm",
                          "leaf_inertia_kgm2", "mass_kg", "pose_xyz_yaw"}),
    objectives=frozenset({"hinge_deg"}), supports_objects=False, stands_in_wall=True,
    envelope_check=_E + "door_envelope",
))
register(ObjectKindBundle(
    name="box", truth_marker="com_height_m", spec_model=_M + "Box", solid=_P + "box_solid",
    sim_builder="csgc.sim.objects.box:BoxKind",
    behaviour="csgc.strategies.kinds.box:BoxBehaviour",
    truth_keys=frozenset({"mass_kg", "com_m", "com_height_m", "friction", "pose_xyz_yaw",
                          "tilt_deg"}),
    objectives=frozenset({"pose"}), supports_objects=False,
    envelope_check=_E + "box_envelope",
    # no strategies tumble a box: hrp2box cannot hold its bar through a tumble
    primitives=frozenset(),
    primitives_hint="no primitive runs on a box yet: hrp2box cannot hold its bar through a "
                    "tumble (bench/tumble_reach.py, docs/known-limits.md); a box can stand "
                    "as scenery",
))
register(ObjectKindBundle(
    name="shelf", truth_marker="tilt_deg", spec_model=_M + "Shelf", solid=_P + "shelf_solid",
    sim_builder="csgc.sim.objects.shelf:ShelfKind",
    behaviour="csgc.strategies.kinds.shelf:ShelfBehaviour",
    envelope_check=_E + "shelf_envelope",
    truth_keys=frozenset({"mass_kg", "com_m", "friction", "pose_xyz_yaw", "tilt_deg",
                          "env_force_world_n", "env_moment_z_nm",
                          "grip_velocity_world_mps", "yaw_rate_rad_s"}),
))
register(ObjectKindBundle(
    name="basket", truth_marker="com_world_m", spec_model=_M + "Basket", solid=_P + "basket_solid",
    sim_builder="csgc.sim.objects.basket:BasketKind",
    behaviour="csgc.strategies.kinds.basket:BasketBehaviour",
    envelope_check=_E + "basket_envelope",
    truth_keys=frozenset({"mass_kg", "com_m", "com_world_m", "pose_xyz_yaw"}),
))
register(ObjectKindBundle(
    name="cart", truth_marker="resistance_force_n", spec_model=_M + "Cart", solid=_P + "cart_solid",
    sim_builder="csgc.sim.objects.cart:CartKind",
    behaviour="csgc.strategies.kinds.cart:CartBehaviour",
    envelope_check=_E + "cart_envelope",
    truth_keys=frozenset({"mass_kg", "resistance_force_n", "resistance_moment_nm",
                          "pose_xyz_yaw"}),
))
