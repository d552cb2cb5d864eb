"""csgc.graph: contact states, phases, the primitive library and CSG generation.

See docs/concepts.md and Sec. III of the paper.
Modules: :mod:`~csgc.graph.contact_states` (Fig. 2), :mod:`~csgc.graph.phases`,
:mod:`~csgc.graph.outcomes`, :mod:`~csgc.graph.primitives` (``primitives/*.yaml``),
:mod:`~csgc.graph.generate` (Fig. 3 heuristics), :mod:`~csgc.graph.export`
(DOT, JSON, Mermaid, rendering).
"""

from csgc.graph.contact_states import ContactState, StateLabel, parse_state_label
from csgc.graph.generate import GraphBuildError, PrimitiveRequest, build_csg, phase_of
from csgc.graph.phases import Phase
from csgc.graph.primitives import (
    PrimitiveDef,
    PrimitiveFileError,
    PrimitiveLibrary,
    UnknownPrimitiveError,
)

__all__ = [
    "ContactState",
    "GraphBuildError",
    "Phase",
    "PrimitiveDef",
    "PrimitiveFileError",
    "PrimitiveLibrary",
    "PrimitiveRequest",
    "StateLabel",
    "UnknownPrimitiveError",
    "build_csg",
    "parse_state_label",
    "phase_of",
]
