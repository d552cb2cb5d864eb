"""The placement check's solids (csgc/spec/placement.py) against what the simulator
builds: every object kind, the walls, and the robot's start footprint in robot.yaml.

MuJoCo kinematics only (models are compiled and posed, never stepped).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from csgc.robots import load_robot
from csgc.sim.objects.registry import object_kind
from csgc.sim.objects.room import Room
from csgc.sim.robot import build_robot_only_model, set_initial_posture
from csgc.spec import load_task_file, load_task_text
from csgc.spec.placement import WALL_THICKNESS_M, object_solid

ROOT = Path(__file__).resolve().parents[2]
TASKS = sorted((ROOT / "tasks").glob("*.yaml"))
TOL_M = 0.003

VARIANTS = """csgc: 1
robot: hrp2box
objects:
  cart: {kind: cart, pose: {xyz: [0, 0, 0]}, size_m: [0.6, 0.4, 0.7], deck_height_m: 0.7,
         handle_height_m: 1.0, handle_width_m: 0.6}
  basket: {kind: basket, pose: {xyz: [0, 0, 0]}, handles: {spacing_m: 0.5, height_m: 0.2}}
  shelf: {kind: shelf, pose: {xyz: [0, 0, 0]}, size_m: [0.3, 1.0, 1.2], grasp_height_m: 0.8}
  door: {kind: door, pose: {xyz: [0, 0, 0]}, width_m: 1.0, hinge_side: right,
         knob_height_m: 1.0, knob_offset_m: 0.1, thickness_m: 0.05}
tasks:
  - {name: t, object: cart, primitives: [{type: push-pull, arms: dual}],
     objective: {move_by: {xyz: [0.1, 0, 0]}}}
"""


def _geom_boxes(model: mujoco.MjModel, data: mujoco.MjData):
    """World AABBs (lo, hi) of the solid (colliding) geoms not on the world body."""
    out = []
    for g in range(model.ngeom):
        if model.geom_bodyid[g] == 0 or not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue
        rot = data.geom_xmat[g].reshape(3, 3)
        kind, size = int(model.geom_type[g]), model.geom_size[g]
        if kind == int(mujoco.mjtGeom.mjGEOM_BOX):
            half = np.abs(rot) @ size
        elif kind in (int(mujoco.mjtGeom.mjGEOM_CYLINDER), int(mujoco.mjtGeom.mjGEOM_CAPSULE)):
            length = size[1] + (size[0] if kind == int(mujoco.mjtGeom.mjGEOM_CAPSULE) else 0)
            half = np.abs(rot[:, 2]) * length + size[0] * np.sqrt(
                np.maximum(0.0, 1 - rot[:, 2] ** 2))
        elif kind == int(mujoco.mjtGeom.mjGEOM_SPHERE):
            half = np.full(3, size[0])
        else:  # pragma: no cover - the builders use boxes, cylinders, capsules, spheres
            raise AssertionError(f"geom type {kind}")
        p = data.geom_xpos[g]
        out.append((p - half, p + half))
    return out


def _bbox(boxes):
    return np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0)


def _solid_bbox(solid):
    boxes = []
    for part in solid.parts:
        r = part.rect
        assert abs(r.yaw) < 1e-12
        boxes.append((np.array([r.cx - r.hx, r.cy - r.hy, part.z0]),
                      np.array([r.cx + r.hx, r.cy + r.hy, part.z1])))
    return _bbox(boxes)


def _objects():
    seen = []
    for f in TASKS:
        for name, obj in load_task_file(f).model.objects.items():
            seen.append((f"{f.stem}:{name}", obj))
    for name, obj in load_task_text(VARIANTS, "variants.yaml").model.objects.items():
        seen.append((f"variant:{name}", obj))
    return seen


@pytest.mark.parametrize("label, obj", _objects(), ids=lambda v: v if isinstance(v, str) else "")
def test_solid_holds_what_the_simulator_builds(label, obj):
    """At the origin, yaw 0: the solid's boxes span the built geoms within 3 mm."""
    pose = obj.pose.model_copy(update={"xyz": (0.0, 0.0, 0.0), "yaw_deg": 0.0})
    obj = obj.model_copy(update={"pose": pose})
    spec = mujoco.MjSpec()
    kind = object_kind(obj.kind)
    kind.build(spec, "o", kind.params_from_spec("o", obj))
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    geoms = _geom_boxes(model, data)
    lo, hi = _bbox(geoms)
    s_lo, s_hi = _solid_bbox(object_solid("o", obj))
    if obj.kind == "cart":  # the body hangs clearance_m above the floor: the solid does not
        lo[2] = 0.0
    assert np.allclose(lo, s_lo, atol=TOL_M), (label, lo, s_lo)
    assert np.allclose(hi, s_hi, atol=TOL_M), (label, hi, s_hi)
    # and every geom lies inside some part of the solid (not only the overall box)
    for g_lo, g_hi in geoms:
        inside = False
        for part in object_solid("o", obj).parts:
            r = part.rect
            p_lo = np.array([r.cx - r.hx, r.cy - r.hy, part.z0 - (0.11 if obj.kind == "cart"
                                                                   else 0.0)])
            p_hi = np.array([r.cx + r.hx, r.cy + r.hy, part.z1])
            if np.all(g_lo >= p_lo - TOL_M) and np.all(g_hi <= p_hi + TOL_M):
                inside = True
                break
        assert inside, (label, g_lo, g_hi)


def test_wall_thickness_is_the_simulators():
    assert Room().thickness_m == WALL_THICKNESS_M


def test_start_footprint_in_robot_yaml_is_the_standing_urdf():
    desc = load_robot("hrp2box")
    model, handles = build_robot_only_model(desc)
    data = mujoco.MjData(model)
    set_initial_posture(model, data, handles)
    mujoco.mj_kinematics(model, data)
    boxes = []
    for g in range(model.ngeom):  # every geom of the robot, visual ones too
        if model.geom_bodyid[g] == 0:
            continue
        model.geom_contype[g] = model.geom_contype[g] or 2  # counted by _geom_boxes
    boxes = _geom_boxes(model, data)
    lo, hi = _bbox(boxes)
    fp = desc.start_footprint
    assert fp is not None
    assert lo[0] == pytest.approx(fp.x_m[0], abs=0.002) and hi[0] == pytest.approx(
        fp.x_m[1], abs=0.002)
    assert lo[1] == pytest.approx(fp.y_m[0], abs=0.002) and hi[1] == pytest.approx(
        fp.y_m[1], abs=0.002)
    assert hi[2] == pytest.approx(fp.height_m, abs=0.002)
    # the numbers hold the robot: none of it outside (a mm of rounding allowed)
    assert lo[0] >= fp.x_m[0] - 1e-3 and hi[0] <= fp.x_m[1] + 1e-3
    assert lo[1] >= fp.y_m[0] - 1e-3 and hi[1] <= fp.y_m[1] + 1e-3
