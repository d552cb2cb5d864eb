"""Behaviour of the ``cart``: stance and grasp geometry (see :mod:`csgc.strategies.kinds.base`)."""

from __future__ import annotations

from csgc.strategies.kinds.base import ObjectBehaviour, register_behaviour


@register_behaviour
class CartBehaviour(ObjectBehaviour):
    kind = "cart"
