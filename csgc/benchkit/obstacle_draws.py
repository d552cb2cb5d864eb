"""The hidden values of a cart-obstacle variant, drawn per seed: shared by
``bench/cart_obstacle.py`` and ``tests/scenarios/test_cart_obstacle.py`` so both run the
same variants.

World frame, metres, newtons; the cart of ``tasks/cart-obstacle.yaml`` (0.8 m long, its
centre at x = 1.0 m, facing +x).
"""

from __future__ import annotations

import numpy as np

CART_FRONT_X = 1.4
"""The cart's front face at the start (m, world x)."""


def draw_obstacle_variant(seed: int) -> dict:
    """One variant: the obstacle's box (``sx``, ``sy``: 0.2-0.3 m sides) at ``ox``, ``oy``,
    a gap of 0.15-0.35 m ahead of the cart's front face and -0.2..0.2 m sideways (its box
    overlaps the front face); the cart's resistance ``force`` (6-10 N); the goal ``move``,
    2.0 m plus the gap ahead, so the robot behind the cart can pass the obstacle."""
    rng = np.random.default_rng(seed)
    sx, sy = rng.uniform(0.2, 0.3), rng.uniform(0.2, 0.3)
    gap = rng.uniform(0.15, 0.35)
    oy = rng.uniform(-0.2, 0.2)
    return {"ox": round(CART_FRONT_X + gap + sx / 2, 3), "oy": round(oy, 3),
            "sx": round(sx, 3), "sy": round(sy, 3), "force": round(rng.uniform(6.0, 10.0), 2),
            "move": round(2.0 + gap, 2)}
