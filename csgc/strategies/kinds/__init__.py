"""Object-kind behaviours (stance, grasp frames, belief updates), one file per kind."""

from csgc.strategies.kinds.base import ObjectBehaviour, ObjectBelief, behaviour_for, register_behaviour
from csgc.strategies.kinds import basket, cart, door, shelf  # noqa: F401,E402  (registration)

__all__ = ["ObjectBehaviour", "ObjectBelief", "behaviour_for", "register_behaviour"]
