"""The unexpected-contact detector: a force error that lasts (along the push or across
it) starts a contact, one that has gone for long enough ends it; the gait's rocking does
not, nor does a steady lateral force the push had from the start."""

import math

import pytest

from csgc.strategies.unexpected_contact import UnexpectedContactDetector

DT = 0.002


def _feed(det, t0, seconds, force, expected=12.0, lateral=lambda t: 0.0):
    changes, t = [], t0
    for _ in range(int(round(seconds / DT))):
        t += DT
        c = det.update(t, force(t), expected, lateral(t))
        if c:
            changes.append((round(t, 3), c))
    return t, changes


def test_the_gait_rocking_about_the_resistance_is_no_contact():
    det = UnexpectedContactDetector()
    # +-4 N along and +-6 N across at the step frequency (1.25 Hz), with its harmonic,
    # around the 12 N the cart needs and a steady 2 N sideways
    def rock(a, phase=0.0):
        return lambda t: a * (math.sin(2 * math.pi * 1.25 * t + phase)
                              + 0.3 * math.sin(2 * math.pi * 2.5 * t))
    along, across = rock(4.0), rock(6.0, 1.0)
    _, changes = _feed(det, 0.0, 20.0, lambda t: 12.0 + along(t),
                       lateral=lambda t: 2.0 + across(t))
    assert changes == []
    assert 0.0 < det.max_excess_n < 0.2 * det.bound_n(12.0)


def test_a_lasting_excess_starts_a_contact_and_its_end_ends_it():
    det = UnexpectedContactDetector()
    t, changes = _feed(det, 0.0, 5.0, lambda t: 12.0)
    assert changes == []
    t, changes = _feed(det, t, 5.0, lambda t: 20.0)  # 8 N more than expected
    assert [c for _, c in changes] == ["started"]
    t_start = changes[0][0]
    # the 1.6 s average reaches the 0.8 N bound after 0.16 s, then it must persist 0.4 s
    assert t_start == pytest.approx(5.56, abs=0.01)
    assert det.in_contact
    t, changes = _feed(det, t, 5.0, lambda t: 12.0)
    assert [c for _, c in changes] == ["ended"]
    assert not det.in_contact
    # the excursion that started the contact does not count; the ramps below the bound do
    assert det.max_excess_n <= det.bound_n(12.0)


def test_a_short_knock_is_no_contact():
    det = UnexpectedContactDetector()
    t, _ = _feed(det, 0.0, 3.0, lambda t: 12.0)
    t, changes = _feed(det, t, 0.1, lambda t: 20.0)  # 8 N more for 0.1 s: 0.5 N averaged
    t, more = _feed(det, t, 3.0, lambda t: 12.0)
    assert changes == [] and more == []
    assert 0.45 < det.max_excess_n < det.bound_n(12.0)  # the knock is the margin used


def test_a_knock_of_more_than_the_bound_times_the_window_is_a_contact():
    det = UnexpectedContactDetector()
    t, _ = _feed(det, 0.0, 3.0, lambda t: 12.0)
    # a leaf knocked open: 2.8 N s in 12 ms, twice 0.5 s apart (1.7 N averaged)
    t, changes = _feed(det, t, 1.6, lambda t: 12.0 + (233.0 if (t - 3.0) % 0.5 < 0.012
                                                        and t < 4.0 else 0.0))
    assert [c for _, c in changes] == ["started"]


def test_a_sideways_force_counts_with_a_resisted_push():
    """A door leaf brushing the cart's side pushes it across the path (the 2.4 N of the
    paper experiment) while it holds it back a little: that starts a contact, though
    the push's own excess (0.62 N) is below the bound."""
    det = UnexpectedContactDetector()
    t, changes = _feed(det, 0.0, 8.0, lambda t: 12.0, lateral=lambda t: -1.7)
    assert changes == [] and det.lateral_baseline_n == pytest.approx(-1.7)
    t, changes = _feed(det, t, 4.0, lambda t: 12.62, lateral=lambda t: 0.7)
    assert [c for _, c in changes] == ["started"]
    # less what the baseline followed while the averages rose to the bound
    assert det.lateral_excess_n() == pytest.approx(2.4, abs=0.3)
    t, changes = _feed(det, t, 4.0, lambda t: 12.0, lateral=lambda t: -1.7)
    assert [c for _, c in changes] == ["ended"]


def test_a_sideways_force_alone_is_the_push_steering():
    """The push bringing a cart back onto its path leans on it sideways, the force along
    the push barely changed (measured with --noise: 1.6 N across, 0.16 N along; here
    0.42 N, the most the calm pushes showed): no contact."""
    det = UnexpectedContactDetector()
    t, _ = _feed(det, 0.0, 8.0, lambda t: 12.0, lateral=lambda t: 0.0)
    t, changes = _feed(det, t, 15.0, lambda t: 12.42, lateral=lambda t: 2.5)
    assert changes == [] and not det.in_contact
    assert det.max_excess_n > det.bound_n(12.0)  # big enough, but nothing resisted
    assert det.excess_n(12.0) < det.bound_n(12.0)  # and the baseline has taken it up


def test_the_window_must_fill_before_anything_counts():
    det = UnexpectedContactDetector(window_s=1.6)
    _, changes = _feed(det, 0.0, 1.5, lambda t: 30.0)  # far above, but not a full window
    assert changes == [] and det.filtered_n is None and det.excess_n(12.0) == 0.0


@pytest.mark.parametrize("expected, bound", [(2.0, 0.8), (12.0, 0.8), (40.0, 2.4)])
def test_the_bound_is_the_larger_of_a_floor_and_a_fraction(expected, bound):
    assert UnexpectedContactDetector().bound_n(expected) == pytest.approx(bound)
