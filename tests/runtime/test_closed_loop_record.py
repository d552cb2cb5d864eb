"""The closed loop's record: the truth-based evaluation, computed for the whole run at its end
(ClosedLoop._flush), equals the per-tick computation it replaced, to the last bit."""

from __future__ import annotations

import math

import numpy as np
import pytest

from csgc.control.inputs import ControllerInputs, WalkCommand
from csgc.control.zmp import convex_hull_ccw, support_polygon_margin
from csgc.robots import load_robot
from csgc.runtime.closed_loop import _MIN_ZMP_FORCE_N, FOOT_KEYS, ClosedLoop

pytestmark = pytest.mark.physics


@pytest.fixture(scope="module")
def desc():
    return load_robot("hrp2box")


def _reference_zmp(loop: ClosedLoop, frame):
    """The per-tick evaluation as the loop computed it before (Python floats)."""
    d = loop.data
    wrenches = [frame.wrench[k] for k in FOOT_KEYS]
    fz_tot = mx = my = 0.0
    for w, (r00, r01, r02, r10, r11, r12, r20, r21, r22), (px, py, pz) in zip(
            wrenches, d.site_xmat[loop._foot_sites].tolist(), d.site_xpos[loop._foot_sites].tolist()):
        wfx, wfy, wfz, wtx, wty, wtz = w.tolist()
        fx = r00 * wfx + r01 * wfy + r02 * wfz
        fy = r10 * wfx + r11 * wfy + r12 * wfz
        fz = r20 * wfx + r21 * wfy + r22 * wfz
        tx = r00 * wtx + r01 * wty + r02 * wtz
        ty = r10 * wtx + r11 * wty + r12 * wtz
        fz_tot += fz
        mx += py * fz - pz * fy + tx
        my += pz * fx - px * fz + ty
    if fz_tot < _MIN_ZMP_FORCE_N:
        return None, float("nan")
    zx, zy = -my / fz_tot, mx / fz_tot
    zmp = np.array([zx, zy])
    in_contact = [i for i, w in enumerate(wrenches) if w[2] > loop.contact_threshold_n]
    if not in_contact:
        return zmp, float("nan")
    corners = []
    for (r00, r01, _, r10, r11, _, _, _, _), (px, py, _) in zip(
            d.xmat[loop._foot_bodies[in_contact]].tolist(), d.xpos[loop._foot_bodies[in_contact]].tolist()):
        corners.append([(r00 * cx + r01 * cy + px, r10 * cx + r11 * cy + py)
                        for cx, cy in loop._sole_corners])
    poly = corners[0] if len(corners) == 1 else convex_hull_ccw(np.array(corners[0] + corners[1]))
    return zmp, support_polygon_margin(zmp, poly)


class _ReferenceLoop(ClosedLoop):
    """Also records, per tick, what the loop recorded before the evaluation was deferred."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.ref = {k: [] for k in ("zmp", "zmp_margin", "base_xyz", "base_yaw", "feet_mid",
                                    "est_trunk_xyz", "trunk_xyz")}

    def _evaluate_zmp(self, frame):
        super()._evaluate_zmp(frame)
        d, r = self.data, self.ref
        zmp, margin = _reference_zmp(self, frame)
        r["zmp"].append(zmp if zmp is not None else np.full(2, np.nan))
        if math.isfinite(margin):
            r["zmp_margin"].append(margin)
        a = self.handles.free_qpos_adr
        bx, by, bz, q0, q1, q2, q3 = d.qpos[a : a + 7].tolist()
        r["base_xyz"].append(np.array((bx, by, bz)))
        r["base_yaw"].append(math.atan2(2 * (q0 * q3 + q1 * q2), 1 - 2 * (q2 ** 2 + q3 ** 2)))
        (lx, ly, _), (rx, ry, _) = d.xpos[self._foot_bodies].tolist()
        r["feet_mid"].append(np.array((0.5 * (lx + rx), 0.5 * (ly + ry))))
        est = getattr(self.controller, "estimated", None)
        if est is not None:
            r["est_trunk_xyz"].append(est.T_world_trunk[:3, 3].copy())
            r["trunk_xyz"].append(d.xpos[self._trunk_body].copy())


def _same(a, b, tol: float = 0.0) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if tol == 0.0:
        return np.array_equal(a, b, equal_nan=True)
    return np.allclose(a, b, rtol=0.0, atol=tol, equal_nan=True)


# the margin and the yaw are computed vectorised at the end (another summation order)
_TOLERANCE = {"zmp": 1e-12, "zmp_margin": 1e-12, "base_yaw": 1e-12}


def _assert_record_matches(loop: _ReferenceLoop) -> None:
    rec = loop.record
    assert len(rec.t) == len(rec.zmp) == len(rec.base_xyz) == len(rec.feet_mid) == len(rec.tick_wall_s)
    for key, ref in loop.ref.items():
        got = getattr(rec, key)
        assert len(got) == len(ref), key
        assert _same(got, ref, _TOLERANCE.get(key, 0.0)), key
        if key != "base_yaw" and key != "zmp_margin":
            assert all(type(x) is np.ndarray and x.dtype == float for x in got), key
        else:
            assert all(type(x) is float for x in got), key


def test_deferred_evaluation_equals_the_per_tick_one_over_a_walk(desc):
    loop = _ReferenceLoop(desc)
    loop.controller.set_inputs(ControllerInputs(walk=WalkCommand(target_pose=(0.3, 0.0, 0.0))))
    loop.run(1.0)  # double support, then the first steps
    loop.contact_threshold_n = 150.0  # read per tick: fewer soles count as in contact
    rec = loop.run(1.5)  # a second run appends to the same record
    assert not rec.fell
    margins = np.array(rec.zmp_margin)
    assert margins.size > 0.9 * len(rec.t)
    _assert_record_matches(loop)


def test_a_fall_stops_the_run_at_the_same_tick_and_keeps_its_record(desc):
    loop = _ReferenceLoop(desc)

    def shove(lp, t):  # a hard sideways shove of the trunk for 0.3 s
        lp.data.xfrc_applied[lp._trunk_body, 1] = 900.0 if 0.2 < t - 0.3 < 0.5 else 0.0

    rec = loop.run(4.0, shove)
    assert rec.fell
    # the run stopped after the tick whose physics step fell
    assert rec.fall_time == pytest.approx(rec.t[-1] + 0.002, abs=1e-9)
    assert len(rec.t) < 2000
    _assert_record_matches(loop)


def test_a_controller_failure_keeps_the_record_of_the_ticks_before(desc):
    loop = _ReferenceLoop(desc)
    step, calls = loop.controller.step, []

    def failing_step(frame):
        calls.append(frame.t)
        if len(calls) > 40:
            raise RuntimeError("boom")
        return step(frame)

    loop.controller.step = failing_step
    with pytest.raises(RuntimeError):
        loop.run(1.0)
    assert loop.record.error == "RuntimeError: boom"
    assert len(loop.record.t) == 40
    _assert_record_matches(loop)


def _hard_cases(n: int, seed: int = 3):
    """Inputs of _zmp_and_margin: soles side by side with aligned edges (collinear hull
    points), touching or apart, turned or not, the same sole twice (repeated corners);
    ZMPs inside, outside, on a corner, on an edge; infinite moments; both, one or no sole
    in contact; too little force for a ZMP."""
    rng = np.random.default_rng(seed)
    hx, hy = 0.12, 0.07
    corners = ((hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy))
    yaw = np.where(rng.random((n, 2)) < 0.5, 0.0, rng.normal(0.0, 0.3, (n, 2)))
    c, s = np.cos(yaw), np.sin(yaw)
    sole_xmat = np.zeros((n, 2, 9))
    sole_xmat[:, :, 0], sole_xmat[:, :, 1], sole_xmat[:, :, 3], sole_xmat[:, :, 4] = c, -s, s, c
    sole_xmat[:, :, 8] = 1.0
    sole_xpos = np.zeros((n, 2, 3))
    sole_xpos[:, 0, 1] = 0.1
    sole_xpos[:, 1, 1] = np.where(rng.random(n) < 0.3, 0.1 - 2 * hy, -0.1)  # touching
    sole_xpos[:, 1, 0] = np.where(rng.random(n) < 0.5, 0.0, rng.normal(0.0, 0.15, n))
    sole_xpos[:10, 1], sole_xmat[:10, 1] = sole_xpos[:10, 0], sole_xmat[:10, 0]  # repeated
    zmp_xy = rng.normal(0.0, 0.2, (n, 2))
    zmp_xy[20:40] = sole_xpos[20:40, 0, :2] + np.array(corners[0])  # a corner (yaw 0 or not)
    zmp_xy[40:60] = (0.0, 0.1 + hy)  # on an edge
    # level sensors at the world origin: the moments put the ZMP at zmp_xy
    site_xmat = np.tile(np.eye(3).ravel(), (n, 2, 1))
    site_xpos = np.zeros((n, 2, 3))
    wrench = np.zeros((n, 2, 6))
    fz = np.where(rng.random((n, 2)) < 0.3, rng.uniform(0.0, 15.0, (n, 2)), rng.uniform(15.0, 400.0, (n, 2)))
    wrench[:, :, 2] = fz
    wrench[:, :, 3] = zmp_xy[:, None, 1] * fz
    wrench[:, :, 4] = -zmp_xy[:, None, 0] * fz
    wrench[10:15, :, 3] = np.inf
    return wrench, site_xmat, site_xpos, sole_xmat, sole_xpos, np.full(n, 10.0), corners


def test_vectorised_margin_equals_the_hull_margin_on_hard_cases():
    from csgc.runtime.closed_loop import _zmp_and_margin

    n = 3000
    wrench, site_xmat, site_xpos, sole_xmat, sole_xpos, threshold, corners = _hard_cases(n)
    zmp, margin = _zmp_and_margin(wrench, site_xmat, site_xpos, sole_xmat, sole_xpos,
                                  threshold, corners)
    assert len(margin) == n and zmp.shape == (n, 2)
    seen = {"inside": 0, "outside": 0, "double": 0, "single": 0, "none": 0}
    for i in range(n):
        contact = [bool(wrench[i, j, 2] > threshold[i]) for j in range(2)]
        if (wrench[i, 0, 2] + wrench[i, 1, 2] < _MIN_ZMP_FORCE_N or not any(contact)
                or not np.isfinite(zmp[i]).all()):
            assert math.isnan(margin[i])
            seen["none"] += 1
            continue
        pts = []
        for j in (0, 1) if all(contact) else (contact.index(True),):
            (r00, r01, _, r10, r11), (px, py, _) = sole_xmat[i, j, :5].tolist(), sole_xpos[i, j].tolist()
            pts += [(r00 * cx + r01 * cy + px, r10 * cx + r11 * cy + py) for cx, cy in corners]
        poly = convex_hull_ccw(np.array(pts))
        ref = support_polygon_margin(zmp[i], poly)
        assert abs(margin[i] - ref) < 1e-9, (i, margin[i], ref)
        seen["double" if all(contact) else "single"] += 1
        seen["inside" if ref >= 0 else "outside"] += 1
    assert min(seen.values()) > 100, seen


def test_non_finite_soles_raise_as_the_per_tick_evaluation_did():
    from csgc.runtime.closed_loop import _zmp_and_margin

    wrench, site_xmat, site_xpos, sole_xmat, sole_xpos, threshold, corners = _hard_cases(50)
    wrench[:, :, 2] = 200.0  # both soles in contact
    sole_xpos[30, 1, 0] = np.nan
    with pytest.raises(ValueError, match="NaN"):  # a diverged simulation is not evaluated
        _zmp_and_margin(wrench, site_xmat, site_xpos, sole_xmat, sole_xpos, threshold, corners)
