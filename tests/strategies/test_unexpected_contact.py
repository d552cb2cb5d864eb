"""The unexpected-contact detector: an excess push force that lasts starts a contact,
one that has gone for long enough ends it; the gait's rocking does not."""

import math

import pytest

from csgc.strategies.unexpected_contact import UnexpectedContactDetector

DT = 0.002


def _feed(det, t0, seconds, force, expected=12.0):
    changes, t = [], t0
    for _ in range(int(round(seconds / DT))):
        t += DT
        c = det.update(t, force(t), expected)
        if c:
            changes.append((round(t, 3), c))
    return t, changes


def test_the_gait_rocking_about_the_resistance_is_no_contact():
    det = UnexpectedContactDetector()
    # +-4 N at the step frequency (1.25 Hz) around the 12 N the cart needs
    _, changes = _feed(det, 0.0, 20.0, lambda t: 12.0 + 4.0 * math.sin(2 * math.pi * 1.25 * t))
    assert changes == []
    assert 0.0 < det.max_excess_n < det.bound_n(12.0)


def test_a_lasting_excess_starts_a_contact_and_its_end_ends_it():
    det = UnexpectedContactDetector()
    t, changes = _feed(det, 0.0, 5.0, lambda t: 12.0)
    assert changes == []
    t, changes = _feed(det, t, 5.0, lambda t: 20.0)  # 8 N more than expected
    assert [c for _, c in changes] == ["started"]
    t_start = changes[0][0]
    # the low-pass (0.5 Hz) reaches the 3 N bound after ~0.15 s, then it must persist 0.4 s
    assert 5.4 < t_start < 6.0
    assert det.in_contact
    t, changes = _feed(det, t, 5.0, lambda t: 12.0)
    assert [c for _, c in changes] == ["ended"]
    assert not det.in_contact
    # the excursion that started the contact does not count; the ramps below the bound do
    assert det.max_excess_n <= det.bound_n(12.0)


def test_a_short_knock_is_no_contact():
    det = UnexpectedContactDetector()
    t, _ = _feed(det, 0.0, 3.0, lambda t: 12.0)
    t, changes = _feed(det, t, 0.2, lambda t: 20.0)  # 8 N more for 0.2 s
    t, more = _feed(det, t, 3.0, lambda t: 12.0)
    assert changes == [] and more == []
    assert det.max_excess_n > det.bound_n(12.0)  # the knock's excursion is the margin used


@pytest.mark.parametrize("expected, bound", [(2.0, 3.0), (12.0, 3.0), (40.0, 10.0)])
def test_the_bound_is_the_larger_of_a_floor_and_a_fraction(expected, bound):
    assert UnexpectedContactDetector().bound_n(expected) == pytest.approx(bound)
