"""The manipulation primitive library, loaded from ``primitives/*.yaml``.

A primitive (Sec. III-C) is symbolic: a type with its time series of contact states,
usable with a number of OR contacts (single- or dual-arm). It is data, so adding a
primitive means adding a YAML file::

    name: push-pull
    description: ...
    states: [sep1, dbl-f, sep2]
    arms: [single, dual]
    detectors:                      # optional: extra error outcomes of a phase
      - {phase: dbl-f-manip, outcome: tumbling, recovery: switch}
    loops:                          # optional: arcs back along the chain
      - {from: dbl-f2-manip, to: dbl-f1->dbl-p1, outcome: not-converged}

Rules a primitive file must satisfy (checked on load, errors name the file):

* ``name`` equals the file name without ``.yaml``;
* ``states`` starts with ``sep1`` (reaching) and ends with ``sep2`` (releasing); every
  state in between has OR contact all-on (no ``sep``, never ``err``, which is detected
  rather than planned); labels are unique;
* consecutive states change the OR contact or the OE contact, never both at once
  (``sep -> dbl-f`` changes OR, ``dbl-f -> co`` changes OE; ``sep -> co`` is refused);
* a detector sits on a phase between ``sep1->...`` and the release phase, exclusive
  of the release phase; ``recovery: retry`` sends the robot through release back to
  ``sep1-manip``, ``recovery: switch`` (the default) is wired only when a
  lower-priority primitive exists to switch to;
* a loop goes from a phase back to an earlier phase of the same chain;
* detector and loop outcomes are lowercase labels not reserved by the generator
  (see :mod:`csgc.graph.outcomes`), at most one per (phase, outcome).
"""

from __future__ import annotations

import difflib
from pathlib import Path
from typing import Iterable, Iterator, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from csgc.graph import outcomes
from csgc.graph.contact_states import ContactState, ORContact, parse_state_label
from csgc.graph.phases import ChainPhase, chain_phases

Arms = Literal["single", "dual"]
ARMS: tuple[str, ...] = ("single", "dual")

_MAX_FILE_BYTES = 1_000_000


class PrimitiveFileError(ValueError):
    """A primitive file (or the library folder) is unreadable or invalid."""

    def __init__(self, path: Path | str, message: str) -> None:
        self.path = Path(path)
        self.detail = message
        super().__init__(f"{self.path}: error: {message}")


class UnknownPrimitiveError(KeyError):
    """Lookup of a primitive the library does not hold; the message lists known names."""

    def __init__(self, name: str, known: Iterable[str]) -> None:
        self.name = name
        self.known = tuple(sorted(known))
        close = difflib.get_close_matches(name, self.known, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        self.message = f"unknown primitive {name!r}{hint} known: {', '.join(self.known)}"
        super().__init__(self.message)

    def __str__(self) -> str:  # KeyError would print the repr of the message
        return self.message


class LoopDef(BaseModel):
    """An arc from ``source`` back to an earlier ``target`` phase, taken on ``outcome``."""

    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)

    source: str = Field(alias="from", description="local phase name the loop leaves")
    target: str = Field(alias="to", description="earlier local phase name it returns to")
    outcome: str
    description: str = ""


class DetectorDef(BaseModel):
    """An extra error outcome a phase's Transition Condition can return."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    phase: str = Field(description="local phase name, e.g. dbl-f-manip")
    outcome: str
    recovery: Literal["retry", "switch"] = "switch"
    description: str = ""


class PrimitiveDef(BaseModel):
    """One manipulation primitive: its indexed contact states and usable arm counts."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str
    description: str
    states: tuple[str, ...]
    arms: frozenset[Arms] = frozenset(ARMS)
    loops: tuple[LoopDef, ...] = ()
    detectors: tuple[DetectorDef, ...] = ()

    @field_validator("name")
    @classmethod
    def _name_is_label(cls, value: str) -> str:
        if not outcomes.is_valid_label(value):
            raise ValueError(f"name {value!r} must be lowercase words joined by '-'")
        return value

    @field_validator("arms")
    @classmethod
    def _arms_not_empty(cls, value: frozenset[str]) -> frozenset[str]:
        if not value:
            raise ValueError("must list at least one of: single, dual")
        return value

    @field_validator("states")
    @classmethod
    def _states_are_a_primitive(cls, value: tuple[str, ...]) -> tuple[str, ...]:
        labels = [parse_state_label(s) for s in value]
        if len(labels) < 3:
            raise ValueError("needs at least sep1, one contact state, and sep2")
        if value[0] != "sep1" or value[-1] != "sep2":
            raise ValueError(
                f"must start with 'sep1' (reaching) and end with 'sep2' (releasing), "
                f"got {value[0]!r} ... {value[-1]!r}"
            )
        duplicates = sorted({s for s in value if value.count(s) > 1})
        if duplicates:
            raise ValueError(f"labels must be unique, repeated: {', '.join(duplicates)}")
        for label in labels[1:-1]:
            if label.state.or_contact is not ORContact.ALL_ON:
                raise ValueError(
                    f"state {label} between sep1 and sep2 must have OR contact all-on "
                    f"(one of dbl-f, dbl-l, dbl-p, co); 'err' is detected, never planned"
                )
        for a, b in zip(labels, labels[1:]):
            if a.state.or_contact != b.state.or_contact and a.state.oe_contact != b.state.oe_contact:
                raise ValueError(
                    f"transition {a}->{b} changes both the OR contact "
                    f"({a.state.or_contact.value}->{b.state.or_contact.value}) and the OE contact "
                    f"({a.state.oe_contact.value}->{b.state.oe_contact.value}); "
                    "insert an intermediate state"
                )
        return value

    @model_validator(mode="after")
    def _detectors_and_loops_fit_the_chain(self) -> "PrimitiveDef":
        chain = self.chain()
        position = {phase.name: i for i, phase in enumerate(chain)}
        names = ", ".join(p.name for p in chain)
        first_detecting, release = 1, len(chain) - 2  # sep1->..., last transition into sep2
        seen: set[tuple[str, str]] = set()
        for i, detector in enumerate(self.detectors):
            where = f"detectors.{i}"
            if detector.phase not in position:
                raise ValueError(f"{where}.phase: {detector.phase!r} is not a phase of {names}")
            if not first_detecting <= position[detector.phase] < release:
                raise ValueError(
                    f"{where}.phase: detectors sit on phases from {chain[first_detecting].name!r} "
                    f"up to, not including, the release phase {chain[release].name!r}; "
                    f"got {detector.phase!r}"
                )
            _check_own_outcome(detector.outcome, f"{where}.outcome")
            if (detector.phase, detector.outcome) in seen:
                raise ValueError(
                    f"{where}.outcome: {detector.outcome!r} declared twice on {detector.phase!r}"
                )
            seen.add((detector.phase, detector.outcome))
        for i, loop in enumerate(self.loops):
            where = f"loops.{i}"
            for field, end in (("from", loop.source), ("to", loop.target)):
                if end not in position:
                    raise ValueError(f"{where}.{field}: {end!r} is not a phase of {names}")
            if position[loop.target] >= position[loop.source]:
                raise ValueError(
                    f"{where}: a loop returns to an earlier phase; {loop.target!r} does not "
                    f"come before {loop.source!r}"
                )
            _check_own_outcome(loop.outcome, f"{where}.outcome")
            if (loop.source, loop.outcome) in seen:
                raise ValueError(f"{where}.outcome: {loop.outcome!r} declared twice on {loop.source!r}")
            seen.add((loop.source, loop.outcome))
        return self

    def chain(self) -> list[ChainPhase]:
        """The local phase chain ``sep1-manip, sep1->..., ..., sep2-manip``."""
        return chain_phases(self.states)

    @property
    def release_phase(self) -> str:
        """Local name of the release phase: the last transition, into ``sep2``."""
        return self.chain()[-2].name

    def uses_state(self, state: ContactState) -> bool:
        """True if the primitive passes through ``state``."""
        return any(parse_state_label(s).state is state for s in self.states)


def _check_own_outcome(label: str, where: str) -> None:
    if not outcomes.is_valid_label(label):
        raise ValueError(f"{where}: {label!r} must be lowercase words joined by '-'")
    if label in outcomes.RESERVED:
        raise ValueError(
            f"{where}: {label!r} is reserved by the graph generator "
            f"(reserved: {', '.join(sorted(outcomes.RESERVED))})"
        )


class _UniqueKeySafeLoader(yaml.SafeLoader):
    """Safe YAML loader that refuses duplicate mapping keys."""


def _construct_unique_mapping(loader: yaml.SafeLoader, node: yaml.MappingNode, deep: bool = False):
    keys: set = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in keys:
            mark = key_node.start_mark
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", mark
            )
        keys.add(key)
    return loader.construct_mapping(node, deep=deep)


_UniqueKeySafeLoader.add_constructor(
    yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_unique_mapping
)


def _format_validation_error(error: ValidationError) -> str:
    parts = []
    for item in error.errors():
        where = ".".join(str(p) for p in item["loc"])
        message = item["msg"].removeprefix("Value error, ")
        if item["type"] == "extra_forbidden":
            message = f"unknown field {item['loc'][-1]!r}; known: {', '.join(_known_fields(item['loc']))}"
        parts.append(f"{where}: {message}" if where else message)
    return "; ".join(parts)


def _known_fields(loc: tuple) -> list[str]:
    model: type[BaseModel] = PrimitiveDef
    if len(loc) >= 3 and loc[0] in ("loops", "detectors"):
        model = LoopDef if loc[0] == "loops" else DetectorDef
    return [f.alias or name for name, f in model.model_fields.items()]


def load_primitive_file(path: Path | str) -> PrimitiveDef:
    """Read and validate one primitive file; ``PrimitiveFileError`` names the file."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise PrimitiveFileError(path, f"cannot read file: {exc.strerror or exc}") from None
    if len(raw) > _MAX_FILE_BYTES:
        raise PrimitiveFileError(path, f"file is larger than {_MAX_FILE_BYTES} bytes")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise PrimitiveFileError(path, f"not UTF-8 text (byte {exc.start})") from None
    try:
        data = yaml.load(text, Loader=_UniqueKeySafeLoader)  # noqa: S506 - safe loader subclass
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise PrimitiveFileError(path, f"{where}invalid YAML: {problem}") from None
    if data is None:
        raise PrimitiveFileError(path, "the file is empty; expected name, description, states")
    if not isinstance(data, dict):
        raise PrimitiveFileError(
            path, f"expected a mapping with name, description, states; got {type(data).__name__}"
        )
    try:
        primitive = PrimitiveDef.model_validate(data)
    except ValidationError as exc:
        raise PrimitiveFileError(path, _format_validation_error(exc)) from None
    if primitive.name != path.stem:
        raise PrimitiveFileError(
            path, f"name {primitive.name!r} must match the file name {path.stem!r}"
        )
    return primitive


class PrimitiveLibrary:
    """The primitives a task may use, by name."""

    def __init__(self, primitives: Iterable[PrimitiveDef]) -> None:
        self._by_name: dict[str, PrimitiveDef] = {}
        for primitive in primitives:
            if primitive.name in self._by_name:
                raise ValueError(f"primitive {primitive.name!r} defined twice")
            self._by_name[primitive.name] = primitive

    @classmethod
    def load(cls, directory: Path | str | None = None) -> "PrimitiveLibrary":
        """Load every ``*.yaml`` file of ``directory`` (default ``csgc.paths.primitives_dir()``)."""
        if directory is None:
            from csgc.paths import primitives_dir

            directory = primitives_dir()
        directory = Path(directory)
        if not directory.is_dir():
            raise PrimitiveFileError(directory, "primitive library folder does not exist")
        files = sorted(directory.glob("*.yaml"))
        if not files:
            raise PrimitiveFileError(directory, "no primitive files (*.yaml) in this folder")
        return cls(load_primitive_file(f) for f in files)

    def get(self, name: str) -> PrimitiveDef:
        """The primitive called ``name``; ``UnknownPrimitiveError`` lists the known ones."""
        try:
            return self._by_name[name]
        except (KeyError, TypeError):
            raise UnknownPrimitiveError(str(name), self._by_name) from None

    def names(self) -> list[str]:
        """Primitive names, sorted."""
        return sorted(self._by_name)

    def allowed_arms(self) -> dict[str, set[str]]:
        """For each primitive, the arm counts it supports (``{"push-pull": {"single", "dual"}}``)."""
        return {name: set(self._by_name[name].arms) for name in self.names()}

    def __contains__(self, name: object) -> bool:
        return name in self._by_name

    def __iter__(self) -> Iterator[PrimitiveDef]:
        return iter(self._by_name[n] for n in self.names())

    def __len__(self) -> int:
        return len(self._by_name)
