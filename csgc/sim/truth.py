"""Ground truth of the simulated world: the only place it is read (logging, evaluation).

The controller side never imports this module. Each object kind reads its truth from the
compiled model and the running data (``ObjectKind.truth``), so what is reported is what
the physics does, including run-time changes made by fault injection.

Keys, shared with the estimators (``summary.json`` puts ``estimates`` and ``truth``
side by side under the same names):

========================  ======================================================  =====
key                       meaning                                                 kinds
========================  ======================================================  =====
``mass_kg``               mass of the moving body (kg)                            all
``com_m``                 centre of mass in the object frame (m)                  basket, shelf
``com_world_m``           centre of mass in the world frame now (m)               basket
``resistance_force_n``    Coulomb resistance to translation, per axis (N)         cart
``resistance_moment_nm``  Coulomb resistance to turning about z (N m)             cart
``friction``              shelf-floor friction coefficient                        shelf
``hinge_damping``         hinge viscous damping (N m s/rad)                       door
``hinge_friction_nm``     hinge Coulomb friction (N m)                            door
``hinge_stiffness_nm_per_rad``  door-closer spring (N m/rad)                      door
``pose_xyz_yaw``          object frame now: [x, y, z (m), yaw (deg)], world       all
``hinge_deg``             door opening angle now (deg)                            door
``hinge_resistance_nm``   mean hinge resistance while the leaf opened (N m)       door
``leaf_inertia_kgm2``     the leaf's inertia about its hinge axis (kg m^2)        door
``tilt_deg``              angle of the object's z axis from vertical now (deg)    shelf
========================  ======================================================  =====
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from csgc.sim.objects.registry import object_kind

if TYPE_CHECKING:
    from csgc.sim.world import World

#: The keys each built-in kind reports (checked by the tests against the docs above).
TRUTH_KEYS: dict[str, frozenset[str]] = {
    "cart": frozenset({"mass_kg", "resistance_force_n", "resistance_moment_nm", "pose_xyz_yaw"}),
    "basket": frozenset({"mass_kg", "com_m", "com_world_m", "pose_xyz_yaw"}),
    "shelf": frozenset({"mass_kg", "com_m", "friction", "pose_xyz_yaw", "tilt_deg"}),
    "door": frozenset({"hinge_deg", "hinge_damping", "hinge_friction_nm",
                       "hinge_stiffness_nm_per_rad", "hinge_resistance_nm",
                       "leaf_inertia_kgm2", "mass_kg", "pose_xyz_yaw"}),
}


def object_truth(world: World, name: str) -> dict:
    """Ground truth of one object now (keys in the module docstring)."""
    built = world.objects[name]
    return object_kind(built.kind).truth(world.model, world.data, built)


def world_truth(world: World) -> dict[str, dict]:
    """Ground truth of every object now, by object name."""
    return {name: object_truth(world, name) for name in world.objects}
