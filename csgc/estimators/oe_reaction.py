"""OE (object-environment) reaction force and rising / landing detection (Nozawa et al. 2011).

During a lift ("dbl-f -> co"), the hands' upward force on the object ``L`` (the lifting
force, N) grows while the hands rise, since the environment still supports the object;
the environment's reaction is ``R_oe = W - L`` with ``W`` the object's weight. At lift-off
``R_oe`` reaches 0 and ``L`` saturates at ``W``: it stops growing although the hands keep
rising. The detector therefore watches the *slope* ``k = dL/dh`` of the filtered lifting
force against the hands' height ``h`` (independent of the lifting speed): while loading,
``k`` is the grasp/impedance stiffness (its peak ``k_peak`` is recorded); rising is
detected when ``k < max(saturation_ratio * k_peak, saturation_slope_floor_n_m)`` with
``L`` above ``min_lifting_force_n`` and the hands still rising, persistently for
``min_duration_s`` (a running candidate is cancelled only if ``k`` climbs back above
``max(release_ratio * k_peak, 2 * saturation_slope_floor_n_m)``: hysteresis). The floor
covers a grasp that already carries the weight before the hands rise (a stiff grasp
on an object resting lightly): then the force is saturated from the start.

The weight is unknown before the object is lifted: ``weight_n`` becomes the mean lifting
force from the rising onset to ``weight_window_s`` after it (or ``weight_hint_n``, e.g.
from the mass estimator, via :meth:`set_weight_hint`). ``oe_reaction_force_n = W - L`` is
reported once ``W`` is known (None before).

Landing ("co -> dbl-f", putting down): after rising, landing is detected when the OE
reaction exceeds ``max(landing_ratio * W, landing_min_force_n)`` persistently for
``min_duration_s`` while the hands are not rising (hysteresis: a candidate is cancelled
when the reaction falls below half of that threshold).

Inputs: hand positions from the controller's kinematics and the hands' forces on the
object (world frame, tared). Detection times are reported: ``rising_onset_s`` (start of
the persistent candidate) and ``rising_time_s`` (confirmation), likewise for landing.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .base import Estimator, EstimatorInputError, as_hand_array, finite_or_none, unit
from .detection import PersistentThreshold
from .filtering import LowPass, SlidingWindow
from .registry import register


@register("oe_reaction")
class OEReactionEstimator(Estimator):
    """OE reaction force (N) with rising and landing detection.

    Args:
        filter_tau_s: low-pass time constant of the lifting force, s.
        slope_window_m: hand travel over which the force/height slope is fitted, m.
        slope_horizon_s: the slope window never reaches further back than this, s.
        min_lifting_force_n: rising needs at least this lifting force, N.
        saturation_slope_floor_n_m: slopes below this always count as saturated, N/m
            (must exceed the slope noise: about 30 N/m for 0.7 N force noise and the
            default window).
        saturation_ratio: saturation when slope < ratio * peak loading slope.
        release_ratio: a saturation candidate is cancelled above ratio * peak slope.
        min_rise_speed_m_s: hands count as rising above this vertical speed, m/s.
        min_duration_s: persistence of a rising / landing candidate, s.
        weight_window_s: averaging time of the weight after the rising onset, s.
        landing_ratio: landing threshold as a fraction of the weight.
        landing_min_force_n: landing threshold floor, N.
        weight_hint_n: known weight, N (None: measured at rising).
        up: world vertical.
    """

    provides = ("oe_reaction_force_n", "rising_time_s", "landing_time_s")

    def __init__(
        self,
        filter_tau_s: float = 0.03,
        slope_window_m: float = 0.008,
        slope_horizon_s: float = 2.0,
        min_lifting_force_n: float = 5.0,
        saturation_slope_floor_n_m: float = 100.0,
        saturation_ratio: float = 0.15,
        release_ratio: float = 0.35,
        min_rise_speed_m_s: float = 0.003,
        min_duration_s: float = 0.2,
        weight_window_s: float = 0.5,
        landing_ratio: float = 0.1,
        landing_min_force_n: float = 3.0,
        weight_hint_n: float | None = None,
        up=(0.0, 0.0, 1.0),
    ) -> None:
        super().__init__()
        self.filter_tau_s = float(filter_tau_s)
        self.slope_window_m = float(slope_window_m)
        self.slope_horizon_s = float(slope_horizon_s)
        self.min_lifting_force_n = float(min_lifting_force_n)
        self.saturation_slope_floor_n_m = float(saturation_slope_floor_n_m)
        self.saturation_ratio = float(saturation_ratio)
        self.release_ratio = float(release_ratio)
        self.min_rise_speed_m_s = float(min_rise_speed_m_s)
        self.min_duration_s = float(min_duration_s)
        self.weight_window_s = float(weight_window_s)
        self.landing_ratio = float(landing_ratio)
        self.landing_min_force_n = float(landing_min_force_n)
        self._weight_hint_n = None if weight_hint_n is None else float(weight_hint_n)
        self.up = unit(up, "up")
        self.reset()

    def reset(self) -> None:
        super().reset()
        self._lp = LowPass(self.filter_tau_s)
        self._buf = SlidingWindow(2)  # columns: hands' height h, filtered lifting force L
        self.lifting_force_n = math.nan
        self.slope_n_m = math.nan
        self.rise_speed_m_s = math.nan
        self.peak_slope_n_m = 0.0
        self._rising = PersistentThreshold(0.0, 0.0, self.min_duration_s, above=False)  # thresholds set per tick
        self._landing: PersistentThreshold | None = None
        self._weight_sum = 0.0
        self._weight_count = 0
        self._cand_sum = 0.0  # lifting force summed over the running rising candidate
        self._cand_count = 0
        self._measured_weight_n = math.nan

    def set_weight_hint(self, weight_n: float | None) -> None:
        """Use a known weight (N), e.g. mass estimate * g, for the OE reaction."""
        self._weight_hint_n = None if weight_n is None else float(weight_n)

    @property
    def weight_n(self) -> float:
        """Weight used for the OE reaction, N (NaN while unknown)."""
        if self._weight_hint_n is not None:
            return self._weight_hint_n
        return self._measured_weight_n

    @property
    def rising(self) -> bool:
        return self._rising.active

    @property
    def landed(self) -> bool:
        return self._landing is not None and self._landing.active

    def _fit_slope(self) -> tuple[float, float]:
        """(dL/dh N/m, dh/dt m/s) over the buffer; NaN slope if the hands barely moved."""
        ts, hs, Ls = self._buf.t, self._buf.x[:, 0], self._buf.x[:, 1]
        if len(ts) < 3 or ts[-1] - ts[0] <= 0:
            return math.nan, math.nan
        tc, hc = ts - ts.mean(), hs - hs.mean()
        rise_speed = float(tc @ hc / (tc @ tc))
        var_h = float(hc @ hc)
        if np.ptp(hs) < 0.5 * self.slope_window_m or var_h <= 0:
            return math.nan, rise_speed
        slope = float(hc @ (Ls - Ls.mean()) / var_h)
        return slope, rise_speed

    def update(self, t: float, p_world_hands, f_world_on_object) -> None:
        """One tick.

        Args:
            t: time, s.
            p_world_hands: (k, 3) hand positions, m, world (controller kinematics).
            f_world_on_object: (k, 3) forces the hands apply to the object, N, world (tared).
        """
        dt = self._advance_time(t)
        p = as_hand_array(p_world_hands, (3,), "p_world_hands")
        f = as_hand_array(f_world_on_object, (3,), "f_world_on_object")
        if p.shape != f.shape:
            raise EstimatorInputError("p_world_hands and f_world_on_object disagree in shape")
        h = float(p.mean(axis=0) @ self.up)
        L = float(self._lp.update(float(f.sum(axis=0) @ self.up), dt))
        self.lifting_force_n = L
        self._buf.append(float(t), (h, L))
        # keep the shortest tail of the buffer that spans slope_window_m of height, within the horizon
        ts, hs = self._buf.t, self._buf.x[:, 0]
        far = np.flatnonzero(np.abs(h - hs) >= self.slope_window_m)
        start = int(far[-1]) if far.size else 0
        start = max(start, int(np.searchsorted(ts, float(t) - self.slope_horizon_s, side="left")))
        start = min(start, max(len(ts) - 3, 0))
        if start:
            self._buf.pop_front(start)
        slope, rise_speed = self._fit_slope()
        self.slope_n_m, self.rise_speed_m_s = slope, rise_speed

        if not self._rising.active:
            hands_rising = math.isfinite(rise_speed) and rise_speed > self.min_rise_speed_m_s
            if math.isfinite(slope) and hands_rising and L > 0:
                self.peak_slope_n_m = max(self.peak_slope_n_m, slope)
            floor = self.saturation_slope_floor_n_m
            self._rising.on_threshold = max(self.saturation_ratio * self.peak_slope_n_m, floor)
            self._rising.off_threshold = max(self.release_ratio * self.peak_slope_n_m, 2.0 * floor)
            enabled = hands_rising and math.isfinite(slope) and L >= self.min_lifting_force_n
            if self._rising.update(float(t), slope if math.isfinite(slope) else math.inf, enabled):
                self._landing = None
                # the candidate's samples (from the onset) start the weight average
                self._weight_sum, self._weight_count = self._cand_sum + L, self._cand_count + 1
                self._measured_weight_n = self._weight_sum / self._weight_count
            elif self._rising.candidate_t is not None:
                self._cand_sum += L
                self._cand_count += 1
            else:
                self._cand_sum, self._cand_count = 0.0, 0
            return

        # lifted: measure the weight shortly after the onset, then watch for landing
        if float(t) - self._rising.onset_t <= self.weight_window_s:
            self._weight_sum += L
            self._weight_count += 1
            self._measured_weight_n = self._weight_sum / self._weight_count
            return
        W = self.weight_n
        if not math.isfinite(W):
            return
        if self._landing is None:
            thr = max(self.landing_ratio * W, self.landing_min_force_n)
            self._landing = PersistentThreshold(thr, 0.5 * thr, self.min_duration_s, above=True)
        not_rising = not (math.isfinite(rise_speed) and rise_speed > self.min_rise_speed_m_s)
        self._landing.update(float(t), W - L, enabled=not_rising)

    @property
    def ready(self) -> bool:
        """True once the weight is known (after rising or with a hint)."""
        return math.isfinite(self.weight_n)

    def estimate(self) -> dict[str, Any]:
        """Keys: ``oe_reaction_force_n`` (None until the weight is known), ``lifting_force_n``,
        ``weight_n``, ``rising``, ``rising_onset_s``, ``rising_time_s``, ``landed``,
        ``landing_onset_s``, ``landing_time_s``, ``force_height_slope_n_m``."""
        W = self.weight_n
        oe = W - self.lifting_force_n if math.isfinite(W) else math.nan
        land = self._landing
        return {
            "oe_reaction_force_n": finite_or_none(oe),
            "lifting_force_n": finite_or_none(self.lifting_force_n),
            "weight_n": finite_or_none(W),
            "rising": self.rising,
            "rising_onset_s": self._rising.onset_t,
            "rising_time_s": self._rising.fired_t,
            "landed": self.landed,
            "landing_onset_s": land.onset_t if land else None,
            "landing_time_s": land.fired_t if land else None,
            "force_height_slope_n_m": finite_or_none(self.slope_n_m),
        }
