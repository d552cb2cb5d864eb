"""The six contact states of Fig. 2 of the paper and their indexed labels.

A contact state joins two observations of the manipulated object:

* the **OE contact** (object–environment): how the object touches the environment —
  ``face``, ``line``, ``point`` or ``none``;
* the **OR contact** (object–robot), taken over *all* contacts the primitive uses —
  ``all-off`` (no hand touches), ``all-on`` (every hand touches) or ``some-off``
  (at least one planned contact is missing).

=========  =========  ==========
state      OE contact OR contact
=========  =========  ==========
``sep``    face       all-off
``dbl-f``  face       all-on
``dbl-l``  line       all-on
``dbl-p``  point      all-on
``co``     none       all-on
``err``    any        some-off
=========  =========  ==========

Primitives list their states with indices to tell equal states apart
(``sep1`` is the ``sep`` of reaching, ``sep2`` the ``sep`` of releasing); a
:class:`StateLabel` is such an indexed state.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from enum import Enum


class OEContact(str, Enum):
    """Object–environment contact: the kind of support the environment gives."""

    FACE = "face"
    LINE = "line"
    POINT = "point"
    NONE = "none"
    ANY = "any"  # only for ``err``: the OE contact does not matter


class ORContact(str, Enum):
    """Object–robot contact over all contacts the primitive plans to use."""

    ALL_OFF = "all-off"
    ALL_ON = "all-on"
    SOME_OFF = "some-off"


class ContactState(str, Enum):
    """One of the six contact states of Fig. 2; ``value`` is the paper's abbreviation."""

    SEP = "sep"
    DBL_F = "dbl-f"
    DBL_L = "dbl-l"
    DBL_P = "dbl-p"
    CO = "co"
    ERR = "err"

    @property
    def oe_contact(self) -> OEContact:
        """The object–environment contact of this state."""
        return _CONTACTS[self][0]

    @property
    def or_contact(self) -> ORContact:
        """The object–robot contact of this state."""
        return _CONTACTS[self][1]

    @property
    def description(self) -> str:
        """The paper's long name of the state."""
        return _LONG_NAMES[self]


_CONTACTS: dict[ContactState, tuple[OEContact, ORContact]] = {
    ContactState.SEP: (OEContact.FACE, ORContact.ALL_OFF),
    ContactState.DBL_F: (OEContact.FACE, ORContact.ALL_ON),
    ContactState.DBL_L: (OEContact.LINE, ORContact.ALL_ON),
    ContactState.DBL_P: (OEContact.POINT, ORContact.ALL_ON),
    ContactState.CO: (OEContact.NONE, ORContact.ALL_ON),
    ContactState.ERR: (OEContact.ANY, ORContact.SOME_OFF),
}

_LONG_NAMES: dict[ContactState, str] = {
    ContactState.SEP: "Separate",
    ContactState.DBL_F: "Double-contact-face",
    ContactState.DBL_L: "Double-contact-line",
    ContactState.DBL_P: "Double-contact-point",
    ContactState.CO: "Coalition",
    ContactState.ERR: "Contact Error",
}

VALID_STATES: tuple[str, ...] = tuple(s.value for s in ContactState)

# Longest alternatives first is not needed: no state name is a prefix of another
# followed by a digit, and the index must be all digits.
_LABEL_RE = re.compile(r"^(sep|dbl-f|dbl-l|dbl-p|co|err)([1-9][0-9]*)?$")


@dataclass(frozen=True, order=True)
class StateLabel:
    """An indexed contact state as primitives write it: ``dbl-f1`` or unindexed ``dbl-f``."""

    state: ContactState
    index: int | None = None

    def __str__(self) -> str:
        return self.state.value if self.index is None else f"{self.state.value}{self.index}"

    @property
    def unindexed(self) -> str:
        """The label without its index (``dbl-f1`` -> ``dbl-f``)."""
        return self.state.value


def parse_state_label(text: str) -> StateLabel:
    """Parse ``"dbl-f1"`` into ``StateLabel(ContactState.DBL_F, 1)``.

    The index is optional (``"dbl-f"`` gives ``index=None``) and, when present, a
    positive integer without leading zeros. Raises ``ValueError`` naming the valid
    states for anything else.
    """
    if not isinstance(text, str):
        raise ValueError(f"contact state label must be a string, got {type(text).__name__}")
    match = _LABEL_RE.match(text)
    if match is None:
        raise ValueError(
            f"invalid contact state {text!r}; expected one of {', '.join(VALID_STATES)}, "
            "optionally followed by a positive index (e.g. 'dbl-f1')"
        )
    state = ContactState(match.group(1))
    index = int(match.group(2)) if match.group(2) else None
    return StateLabel(state=state, index=index)
