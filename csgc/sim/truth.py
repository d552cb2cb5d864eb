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
``env_force_world_n``     force of the static environment on the object (N, world) shelf
``env_moment_z_nm``       its moment about world z through the object origin (N m) shelf
``grip_velocity_world_mps``  velocity of the grip sites' midpoint (m/s, world)    shelf
``yaw_rate_rad_s``        angular velocity about world z (rad/s)                  shelf
========================  ======================================================  =====
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from csgc import object_kinds
from csgc.sim.objects.registry import object_kind

if TYPE_CHECKING:
    from csgc.sim.world import World

def truth_keys(kind: str) -> frozenset[str]:
    """The keys kind ``kind`` reports: its bundle's ``truth_keys`` (csgc.object_kinds;
    the tests check them against the docs above and against ``truth()``)."""
    return object_kinds.get(kind).truth_keys


def object_truth(world: World, name: str) -> dict:
    """Ground truth of one object now (keys in the module docstring)."""
    built = world.objects[name]
    return object_kind(built.kind).truth(world.model, world.data, built)


def world_truth(world: World) -> dict[str, dict]:
    """Ground truth of every object now, by object name."""
    return {name: object_truth(world, name) for name in world.objects}


def robot_frame_truth(world: World, name: str, truth: dict | None = None) -> dict:
    """Truth of object ``name`` expressed in the robot's root-link (trunk) frame now.

    ``com_root_m``: the object's centre of mass in the true root-link frame (m), for kinds
    that report ``com_world_m`` (the paper's Table I gives the basket's COM so). Empty
    without a robot or without a COM. ``truth``: the object's truth if already read.
    """
    if world.robot is None:
        return {}
    truth = object_truth(world, name) if truth is None else truth
    if "com_world_m" not in truth:
        return {}
    import numpy as np

    bid = world.robot.root_body_id
    R = world.data.xmat[bid].reshape(3, 3)
    com = R.T @ (np.asarray(truth["com_world_m"], dtype=float) - world.data.xpos[bid])
    return {"com_root_m": [float(v) for v in com]}
