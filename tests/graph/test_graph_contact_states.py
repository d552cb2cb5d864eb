"""Contact states of Fig. 2 and indexed state labels."""

from __future__ import annotations

import pytest

from csgc.graph.contact_states import (
    ContactState,
    OEContact,
    ORContact,
    StateLabel,
    parse_state_label,
)

FIG2 = {
    "sep": ("face", "all-off"),
    "dbl-f": ("face", "all-on"),
    "dbl-l": ("line", "all-on"),
    "dbl-p": ("point", "all-on"),
    "co": ("none", "all-on"),
    "err": ("any", "some-off"),
}


def test_six_states_with_the_contacts_of_fig2():
    assert {s.value for s in ContactState} == set(FIG2)
    for state in ContactState:
        assert (state.oe_contact.value, state.or_contact.value) == FIG2[state.value]


def test_states_are_distinguished_by_their_contacts():
    pairs = [(s.oe_contact, s.or_contact) for s in ContactState]
    assert len(set(pairs)) == len(pairs)
    assert ContactState.ERR.oe_contact is OEContact.ANY
    assert ContactState.SEP.or_contact is ORContact.ALL_OFF


@pytest.mark.parametrize(
    "text, state, index",
    [("dbl-f1", ContactState.DBL_F, 1), ("dbl-f", ContactState.DBL_F, None),
     ("sep2", ContactState.SEP, 2), ("co", ContactState.CO, None),
     ("dbl-p12", ContactState.DBL_P, 12), ("err", ContactState.ERR, None)],
)
def test_parse_state_label(text, state, index):
    label = parse_state_label(text)
    assert label == StateLabel(state=state, index=index)
    assert str(label) == text
    assert label.unindexed == state.value


@pytest.mark.parametrize("bad", ["dbl", "dbl-x1", "sep0", "sep01", "Sep1", " sep1", "dbl-f-1", "", "co 1"])
def test_bad_label_lists_the_valid_states(bad):
    with pytest.raises(ValueError) as info:
        parse_state_label(bad)
    message = str(info.value)
    assert repr(bad) in message
    for state in FIG2:
        assert state in message


def test_non_string_label_is_refused():
    with pytest.raises(ValueError, match="must be a string"):
        parse_state_label(3)  # type: ignore[arg-type]
