"""The truth contact ledger: intervals between objects, the floor and same-object parts
left out, the normal force summed over a pair's contact points."""

import mujoco
import pytest

from csgc.sim.contact_ledger import ContactLedger

XML = """
<mujoco>
  <option timestep="0.002"/>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <geom name="wall" type="box" size="0.05 1 1" pos="1.0 0 1"/>
    <body name="a" pos="0 0 0.1">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.1" mass="2"/>
      <body name="a_lid" pos="0 0 0.12"><geom type="box" size="0.1 0.1 0.02" mass="0.1"/></body>
    </body>
    <body name="b" pos="0 0 0.6">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.1" mass="3"/>
    </body>
  </worldbody>
</mujoco>
"""


def run(seconds, ledger, model, data, push=None):
    for _ in range(int(seconds / model.opt.timestep)):
        if push is not None:
            data.xfrc_applied[model.body("a").id, 0] = push
        mujoco.mj_step(model, data)
        ledger.observe(data)


def test_ledger_records_a_box_landing_on_another_and_not_the_floor():
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    ledger = ContactLedger(model, {"a": ("a", "a_lid"), "b": ("b",)})
    run(1.5, ledger, model, data)
    pairs = {iv.parts for iv in ledger.intervals}
    assert pairs == {("a/a_lid", "b/b")}, pairs  # no floor, no a/a_lid with a/a
    (iv,) = ledger.intervals
    # b falls ~0.26 m (0.23 s), then rests on the lid: weight 3 kg x 9.81 N/kg
    assert 0.15 < iv.t_start_s < 0.35
    assert iv.t_end_s == pytest.approx(1.5, abs=0.01)
    assert iv.peak_normal_n >= 3 * 9.81 * 0.95
    assert iv.impulse_ns == pytest.approx(3 * 9.81 * (1.5 - iv.t_start_s), rel=0.25)
    assert ledger.involving("b") == [iv] and ledger.involving("a", since_s=1.0) == []


def test_ledger_records_static_geometry_as_world_and_ends_the_interval():
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    data.qpos[7:10] = (-2.0, 0.0, 0.1)  # b rests on the floor, far from a and the wall
    ledger = ContactLedger(model, {"a": ("a", "a_lid"), "b": ("b",)}, ignore_bodies=("b",))
    run(1.0, ledger, model, data, push=40.0)   # a slides into the wall
    run(1.0, ledger, model, data, push=-40.0)  # and back away from it
    walls = [iv for iv in ledger.intervals if "world/wall" in iv.parts]
    assert len(walls) == 1 and walls[0].objects[1] == "world"
    assert walls[0].t_end_s < 1.6  # it ended when a left the wall
    assert len(ledger.intervals) == 1


def test_ledger_leaves_out_ignored_bodies():
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    ledger = ContactLedger(model, {"a": ("a", "a_lid")}, ignore_bodies=("b",))
    run(1.0, ledger, model, data)  # b lands on a's lid, as in the first test
    assert ledger.intervals == []
