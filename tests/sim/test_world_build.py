"""Building the world from task files: truth keys, sim values, geometry, the kind registry."""

import re

import numpy as np
import pytest

import csgc.sim.truth as truth_module
from csgc.paths import tasks_dir
from csgc.sim.objects.base import ObjectKind
from csgc import object_kinds
from csgc.sim.objects.registry import UnknownObjectKind, known_object_kinds, object_kind
from csgc.sim.truth import truth_keys
from csgc.sim.world import build_world
from csgc.spec.loader import load_task_file

PAPER = tasks_dir() / "paper-experiment.yaml"


def _world(*overrides):
    return build_world(load_task_file(PAPER, list(overrides)).model, None)


def test_truth_keys_are_the_documented_ones():
    world = _world()
    truth = world.truth()
    documented = set(re.findall(r"^``(\w+)``", truth_module.__doc__, flags=re.MULTILINE))
    for name, built in world.objects.items():
        assert set(truth[name]) == truth_keys(built.kind)
        assert set(truth[name]) <= documented
    # the estimators' names are among them
    assert {"mass_kg", "com_m", "resistance_force_n", "resistance_moment_nm"} <= documented


@pytest.mark.parametrize("override, check", [
    ("objects.basket.sim.mass_kg=5.3",
     lambda w: w.model.body_mass[w.model.body("basket").id] == pytest.approx(5.3)),
    ("objects.basket.sim.com_m=[0.0, 0.05, 0.12]",
     lambda w: w.model.body_ipos[w.model.body("basket").id] == pytest.approx([0, 0.05, 0.12])),
    ("objects.cart.sim.resistance_force_n=11.5",
     lambda w: w.model.dof_frictionloss[w.model.joint("cart/forward").dofadr[0]] == 11.5),
    ("objects.cart.sim.resistance_moment_nm=8.9",
     lambda w: w.model.dof_frictionloss[w.model.joint("cart/yaw").dofadr[0]] == 8.9),
    ("objects.shelf.sim.friction=0.35",
     lambda w: w.model.geom_friction[w.model.geom("shelf/base").id, 0] == 0.35),
    ("objects.door.sim.hinge_damping=4.5",
     lambda w: w.model.dof_damping[w.model.joint("door/hinge").dofadr[0]] == 4.5),
])
def test_changing_a_sim_value_changes_the_built_world(override, check):
    assert not check(_world())
    assert check(_world(override))


def test_truth_follows_the_task_file_and_geometry_follows_the_object_model():
    loaded = load_task_file(PAPER)
    world = build_world(loaded.model, None)
    truth = world.truth()
    for name, obj in loaded.model.objects.items():
        for key, value in obj.sim.model_dump().items():
            if key in truth[name]:
                assert truth[name][key] == pytest.approx(value), (name, key)
        assert truth[name]["pose_xyz_yaw"][:2] == pytest.approx(obj.pose.xyz[:2], abs=1e-3)
    m, d = world.model, world.data
    cart = loaded.model.objects["cart"]
    grip = d.site_xpos[m.site("cart/grip_left").id]
    assert grip[2] == pytest.approx(cart.handle_height_m)
    assert grip[0] < cart.pose.xyz[0] - cart.size_m[0] / 2  # the handle is at the -x end
    deck = m.geom("cart/deck").id
    assert d.geom_xpos[deck][2] + m.geom_size[deck][2] == pytest.approx(cart.deck_height_m)
    shelf = loaded.model.objects["shelf"]
    assert d.site_xpos[m.site("shelf/grip_right").id][2] == pytest.approx(shelf.grasp_height_m)
    door = loaded.model.objects["door"]
    knob = d.site_xpos[m.site("door/knob_front").id]
    assert knob[2] == pytest.approx(door.knob_height_m)
    free_edge = door.pose.xyz[1] - door.width_m / 2  # hinge on the left (+y)
    assert knob[1] - free_edge == pytest.approx(door.knob_offset_m)
    basket = loaded.model.objects["basket"]
    left = d.site_xpos[m.site("basket/handle_left").id]
    right = d.site_xpos[m.site("basket/handle_right").id]
    assert np.linalg.norm(left - right) == pytest.approx(basket.handles.spacing_m)
    assert left[2] == pytest.approx(basket.pose.xyz[2] + basket.handles.height_m, abs=1e-3)


def test_every_bundled_task_file_builds():
    for path in sorted(tasks_dir().glob("*.yaml")):
        world = build_world(load_task_file(path).model, None)
        world.step(n_substeps=50)
        assert set(world.truth()) == set(world.objects)


def test_kind_registry_refuses_duplicates_and_names_the_known_kinds():
    assert {"cart", "basket", "shelf", "door"} <= set(known_object_kinds())

    class AnotherCart(ObjectKind):
        kind = "cart"

        def params_from_spec(self, name, obj): ...

        def build(self, spec, name, params): ...

        def truth(self, model, data, built): ...

    with pytest.raises(ValueError, match="already registered"):
        object_kinds.register(object_kinds.ObjectKindBundle(name="cart", sim_builder=AnotherCart))
    assert type(object_kind("cart")).__name__ == "CartKind"
    with pytest.raises(UnknownObjectKind, match="known: basket, box, cart"):
        object_kind("crate")
