"""Physical grasping on the simulator side: fingers that stop on contact, and a firm grasp.

The model
---------
* Fingers are real bodies driven by MuJoCo *position* actuators with a limited force
  (``forcerange``). Commanding "closed" drives them towards their closed limit; when a
  finger meets a handle the contact stops it and the actuator presses with at most its
  force limit. So the finger encoders read where the fingers stopped: at the handle's
  diameter on a good grasp, fully closed on air (a missed grasp).
* A *firm grasp* is a MuJoCo weld equality between the hand body and the object's
  grasp body, one per hand x graspable object, created **disabled** at build time
  (:func:`add_grasp_welds`). Finger friction alone lets heavy objects slip in MuJoCo,
  so the weld carries the load once the hand physically holds the handle.
* :class:`GraspSupervisor` switches a weld on only when the hand is commanded closed
  **and** two of its fingers press on that object's handle geoms from opposing sides,
  read from ``data.contact``: in the hand's grasp frame (x approach, z closing), one
  finger pushes the handle along +z and another along -z (each push direction within
  60 deg of the closing axis, with at least ``min_force_n`` normal force), and neither
  pushes it out of the hand (x component of the push direction at most 0.5). It freezes the current hand-object pose into the
  weld, so switching on moves nothing. The weld stays on only while the hand stays
  closed and in physical contact with the handle: it is switched off when the hand is
  commanded open, or when no finger has touched the handle for more than
  ``grace_steps`` physics steps. A hand that closes on air, or pushes a handle with
  closed fingers from one side, meets no opposing contacts and holds nothing.

The controller never sees this module: it commands finger targets through
``World.step(hand_targets=...)`` and reads the finger encoders from the sensors.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np

from csgc.sim.objects.base import BuiltObject

#: Commanded closure (0 open .. 1 closed) at or above which a hand counts as closing.
CLOSING_THRESHOLD = 0.5
#: A finger's unit push direction (grasp frame) must have |z| >= this: within 60 deg of
#: the closing axis.
MIN_CLOSING_ALIGNMENT = 0.5
#: ... and x <= this: a finger pushing the handle away from the palm does not hold it.
MAX_OUTWARD_PUSH = 0.5


@dataclass(frozen=True)
class FingerDescriptor:
    """One finger: its contact geoms and the position actuator that drives it.

    ``open_ctrl`` and ``closed_ctrl`` are the actuator targets (joint units: rad or m)
    of the fully open and fully closed finger.
    """

    name: str
    geoms: tuple[str, ...]
    actuator: str
    open_ctrl: float
    closed_ctrl: float


@dataclass(frozen=True)
class HandDescriptor:
    """A hand the supervisor manages: the body a firm grasp welds, and its fingers.

    ``grasp_frame_body`` is a body whose frame is the hand's grasp frame (x approach,
    palm to fingertips; z the closing direction), used to tell an enclosing grasp from
    a push; empty means ``body``.
    """

    name: str
    body: str
    fingers: tuple[FingerDescriptor, ...]
    grasp_frame_body: str = ""


def weld_name(hand: str, obj: str) -> str:
    """Name of the firm-grasp weld between ``hand`` and object ``obj``."""
    return f"grasp/{hand}/{obj}"


def add_grasp_welds(spec: mujoco.MjSpec, hands: Sequence[HandDescriptor],
                    objects: Mapping[str, BuiltObject], *, timeconst_s: float = 0.01) -> None:
    """Create one disabled weld per hand x object with handles (call before compiling)."""
    for hand in hands:
        for obj in objects.values():
            if not obj.handles:
                continue
            eq = spec.add_equality(name=weld_name(hand.name, obj.name),
                                   type=mujoco.mjtEq.mjEQ_WELD,
                                   objtype=mujoco.mjtObj.mjOBJ_BODY,
                                   name1=hand.body, name2=obj.grasp_body, active=False)
            data = [0.0] * len(eq.data)
            data[6], data[10] = 1.0, 1.0  # identity relative rotation, torquescale 1
            eq.data = data
            eq.solref = [timeconst_s, 1.0]


@dataclass
class _HandState:
    desc: HandDescriptor
    body_id: int
    frame_id: int
    actuator_ids: np.ndarray
    open_ctrl: np.ndarray
    closed_ctrl: np.ndarray
    commanded_closure: float = 0.0
    override: float | None = None
    override_saw_close: bool = False
    held: str | None = None
    missing_steps: int = 0

    def __post_init__(self) -> None:
        span = self.closed_ctrl - self.open_ctrl
        self.span_or_one = np.where(span == 0, 1.0, span)  # per finger: travel, 1 if none


@dataclass
class GraspEvent:
    """A change of firm-grasp state, for the run log."""

    time_s: float
    hand: str
    object: str
    kind: str  # "weld-on" or "weld-off"
    reason: str

    def as_dict(self) -> dict:
        return {"t": self.time_s, "hand": self.hand, "object": self.object,
                "event": self.kind, "reason": self.reason}


@dataclass
class GraspSupervisor:
    """Drives the fingers from closure commands and gates the firm-grasp welds on contact."""

    model: mujoco.MjModel
    hands: Sequence[HandDescriptor]
    objects: Mapping[str, BuiltObject]
    min_force_n: float = 1.0
    grace_steps: int = 10
    events: list[GraspEvent] = field(default_factory=list)

    def __post_init__(self) -> None:
        m = self.model
        self._hands: dict[str, _HandState] = {}
        # geom id -> index into self._fingers / self._objects, or -1
        self._finger_of_geom = np.full(m.ngeom, -1, dtype=int)
        self._handle_of_geom = np.full(m.ngeom, -1, dtype=int)
        self._fingers: list[tuple[str, int]] = []
        self._objects: list[str] = []
        for hand in self.hands:
            self._hands[hand.name] = _HandState(
                desc=hand, body_id=m.body(hand.body).id,
                frame_id=m.body(hand.grasp_frame_body or hand.body).id,
                actuator_ids=np.array([m.actuator(f.actuator).id for f in hand.fingers]),
                open_ctrl=np.array([f.open_ctrl for f in hand.fingers], dtype=float),
                closed_ctrl=np.array([f.closed_ctrl for f in hand.fingers], dtype=float),
            )
            for k, finger in enumerate(hand.fingers):
                self._fingers.append((hand.name, k))
                for g in finger.geoms:
                    self._finger_of_geom[m.geom(g).id] = len(self._fingers) - 1
        self._weld: dict[tuple[str, str], int] = {}
        self._grasp_body: dict[str, int] = {}
        for obj in self.objects.values():
            if not obj.handles:
                continue
            self._objects.append(obj.name)
            self._grasp_body[obj.name] = m.body(obj.grasp_body).id
            for handle in obj.handles.values():
                for g in handle.geoms:
                    self._handle_of_geom[m.geom(g).id] = len(self._objects) - 1
            for hand in self.hands:
                self._weld[(hand.name, obj.name)] = m.equality(weld_name(hand.name, obj.name)).id
        # the same tables as lists (per-element reads are cheaper on lists), the cone type
        self._finger_of_geom_list = self._finger_of_geom.tolist()
        self._handle_of_geom_list = self._handle_of_geom.tolist()
        self._elliptic = m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC

    # --- commands ------------------------------------------------------------------

    def hand_names(self) -> list[str]:
        return list(self._hands)

    def command(self, data: mujoco.MjData, hand: str, target: float | Sequence[float]) -> None:
        """Command a hand: a closure in [0, 1] (0 open, 1 closed) or one target per finger.

        Per-finger targets are actuator units (the finger joint's rad or m). While an
        override (:meth:`force_closure`) is active it replaces the command.
        """
        st = self._hands[hand]
        if np.ndim(target) == 0:
            closure = min(max(float(target), 0.0), 1.0)
            ctrl = st.open_ctrl + closure * (st.closed_ctrl - st.open_ctrl)
        else:
            ctrl = np.asarray(target, dtype=float)
            if ctrl.shape != st.open_ctrl.shape:
                raise ValueError(f"hand {hand!r} has {st.open_ctrl.size} fingers, "
                                 f"got {ctrl.size} targets")
            # the mean closure of the fingers (a finger without travel counts as its ratio to 1)
            ratios = ((ctrl - st.open_ctrl) / st.span_or_one).tolist()
            closure = sum(ratios) / len(ratios)
        if st.override is not None:
            if closure >= CLOSING_THRESHOLD:
                st.override_saw_close = True
            elif st.override_saw_close:  # the controller released after closing: clear
                st.override, st.override_saw_close = None, False
        st.commanded_closure = closure
        if st.override is not None:
            closure = st.override
            ctrl = st.open_ctrl + closure * (st.closed_ctrl - st.open_ctrl)
        data.ctrl[st.actuator_ids] = ctrl

    def force_closure(self, data: mujoco.MjData, hand: str, closure: float) -> None:
        """Override a hand's closure now (fault injection), until the controller releases.

        The override holds until the controller, having commanded the hand closed at
        least once, commands it open again (a release).
        """
        st = self._hands[hand]
        st.override, st.override_saw_close = float(closure), False
        data.ctrl[st.actuator_ids] = st.open_ctrl + closure * (st.closed_ctrl - st.open_ctrl)

    def effective_closure(self, hand: str) -> float:
        """The closure the fingers are driven to now (command or override)."""
        st = self._hands[hand]
        return st.override if st.override is not None else st.commanded_closure

    # --- contact gating ---------------------------------------------------------------

    def finger_contacts(self, data: mujoco.MjData) -> dict[tuple[str, str], tuple[int, bool]]:
        """For each (hand, object) in touch: (fingers pressing its handles, enclosing?).

        A finger presses when one of its geoms touches a handle geom with at least
        ``min_force_n`` normal force. The grasp *encloses* the handle when, in the grasp
        frame, one finger pushes it along +z and another along -z (|z| of the unit push
        direction >= ``MIN_CLOSING_ALIGNMENT``), neither pushing it out of the hand
        (x <= ``MAX_OUTWARD_PUSH``).
        """
        pushes: dict[tuple[str, str], dict[int, list[np.ndarray]]] = {}
        ncon = data.ncon
        if ncon == 0:
            return {}
        contact = data.contact  # (each access of data.contact builds a new view)
        geoms = contact.geom[:ncon]
        finger1 = self._finger_of_geom[geoms[:, 0]]
        finger2 = self._finger_of_geom[geoms[:, 1]]
        handle1 = self._handle_of_geom[geoms[:, 0]]
        handle2 = self._handle_of_geom[geoms[:, 1]]
        hits = np.flatnonzero(((finger1 >= 0) & (handle2 >= 0)) | ((finger2 >= 0) & (handle1 >= 0)))
        if hits.size == 0:
            return {}
        hits = hits[self._normal_forces(data, contact, hits) >= self.min_force_n]
        first = finger1[hits] >= 0  # the finger is geom1 (else geom2)
        fingers = np.where(first, finger1[hits], finger2[hits]).tolist()
        handles_ = np.where(first, handle2[hits], handle1[hits]).tolist()
        # The contact frame's first row points from geom1 to geom2: oriented as the
        # direction in which the finger pushes the handle.
        directions = np.where(first[:, None], 1.0, -1.0) * contact.frame[hits, :3]
        for f, o, direction in zip(fingers, handles_, directions):
            finger, obj = self._fingers[f], self._objects[o]
            pushes.setdefault((finger[0], obj), {}).setdefault(finger[1], []).append(direction)
        result = {}
        for key, by_finger in pushes.items():
            rot = data.xmat[self._hands[key[0]].frame_id].reshape(3, 3)  # world <- grasp
            dirs = [rot.T @ (sum(v) / len(v)) for v in by_finger.values()]  # mean push per finger
            dirs = [d / max(np.linalg.norm(d), 1e-12) for d in dirs]
            holding = [d for d in dirs if d[0] <= MAX_OUTWARD_PUSH]
            enclosing = (any(d[2] >= MIN_CLOSING_ALIGNMENT for d in holding)
                         and any(d[2] <= -MIN_CLOSING_ALIGNMENT for d in holding))
            result[key] = (len(dirs), enclosing)
        return result

    def _pressing(self, data: mujoco.MjData) -> set[tuple[str, str]]:
        """The (hand, object) pairs in which a finger presses one of the object's handles
        with at least ``min_force_n`` (:meth:`finger_contacts` without the enclosing
        test, for the steps in which every closed hand already holds its object). On
        Python lists: a few dozen contacts, where numpy's per-call cost dominates."""
        ncon = data.ncon
        if ncon == 0:
            return set()
        contact = data.contact
        finger_of, handle_of = self._finger_of_geom_list, self._handle_of_geom_list
        hits, pairs = [], []
        for i, (g1, g2) in enumerate(contact.geom[:ncon].tolist()):
            f1, h2 = finger_of[g1], handle_of[g2]
            if f1 >= 0 and h2 >= 0:
                hits.append(i)
                pairs.append((f1, h2))
                continue
            f2, h1 = finger_of[g2], handle_of[g1]
            if f2 >= 0 and h1 >= 0:
                hits.append(i)
                pairs.append((f2, h1))
        if not hits:
            return set()
        forces = self._normal_forces(data, contact, np.array(hits)).tolist()
        return {(self._fingers[f][0], self._objects[o])
                for (f, o), force in zip(pairs, forces) if force >= self.min_force_n}

    def _normal_forces(self, data: mujoco.MjData, contact, ids: np.ndarray) -> np.ndarray:
        """Normal force (N) of the contacts ``ids``: with elliptic cones the first of each
        contact's constraint forces (what ``mj_contactForce`` copies; 0 for a contact
        without constraint rows), else ``mj_contactForce`` one by one."""
        if self._elliptic:
            efc = data.efc_force
            return np.array([float(efc[a]) if a >= 0 else 0.0
                             for a in contact.efc_address[ids].tolist()])
        force, out = np.zeros(6), np.empty(len(ids))
        for k, i in enumerate(ids.tolist()):
            mujoco.mj_contactForce(self.model, data, i, force)
            out[k] = force[0]
        return out

    def update(self, data: mujoco.MjData) -> list[GraspEvent]:
        """Switch welds on/off from the commands and the contacts now; return the changes.

        On: the hand is commanded closed and its fingers enclose a handle. Off: the hand
        is commanded open, or no finger has pressed on the held object's handles for
        more than ``grace_steps`` steps (the hand slipped off or was pulled away).
        """
        changes: list[GraspEvent] = []
        closing_of = {name: self.effective_closure(name) >= CLOSING_THRESHOLD
                      for name in self._hands}
        if not any(st.held is not None or closing_of[name] for name, st in self._hands.items()):
            return changes  # every hand open and empty: nothing to switch
        if any(st.held is None and closing_of[name] for name, st in self._hands.items()):
            contacts = self.finger_contacts(data)  # a hand may attach: the full test
        else:  # only the held objects' contacts are asked about: which fingers press
            contacts = {key: (1, False) for key in self._pressing(data)}
        for name, st in self._hands.items():
            closing = closing_of[name]
            if st.held is not None:
                touching = contacts.get((name, st.held), (0, False))[0] > 0
                st.missing_steps = 0 if touching else st.missing_steps + 1
                if not closing:
                    changes.append(self._release(data, st, "hand opened"))
                elif st.missing_steps > self.grace_steps:
                    changes.append(self._release(data, st, "finger contact lost"))
            if st.held is None and closing:
                candidates = [obj for (hand, obj), (_, enclosing) in contacts.items()
                              if hand == name and enclosing]
                if candidates:
                    changes.append(self._attach(data, st, candidates[0]))
        self.events.extend(changes)
        return changes

    def held_object(self, hand: str) -> str | None:
        """The object a hand holds firmly (simulator-side truth; for logs and tests)."""
        return self._hands[hand].held

    def _attach(self, data: mujoco.MjData, st: _HandState, obj: str) -> GraspEvent:
        eq = self._weld[(st.desc.name, obj)]
        b1, b2 = st.body_id, self._grasp_body[obj]
        rot1 = data.xmat[b1].reshape(3, 3)
        q1_inv, rel_quat = np.zeros(4), np.zeros(4)
        mujoco.mju_negQuat(q1_inv, data.xquat[b1])
        mujoco.mju_mulQuat(rel_quat, q1_inv, data.xquat[b2])
        self.model.eq_data[eq, 0:3] = 0.0                      # anchor: body2's origin
        self.model.eq_data[eq, 3:6] = rot1.T @ (data.xpos[b2] - data.xpos[b1])
        self.model.eq_data[eq, 6:10] = rel_quat
        data.eq_active[eq] = 1
        st.held, st.missing_steps = obj, 0
        return GraspEvent(float(data.time), st.desc.name, obj, "weld-on", "fingers enclose handle")

    def _release(self, data: mujoco.MjData, st: _HandState, reason: str) -> GraspEvent:
        obj = st.held
        data.eq_active[self._weld[(st.desc.name, obj)]] = 0
        st.held, st.missing_steps = None, 0
        return GraspEvent(float(data.time), st.desc.name, obj, "weld-off", reason)
