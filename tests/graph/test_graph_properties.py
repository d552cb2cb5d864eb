"""Property tests: any 1-4 primitive requests give a well-formed, traceable graph."""

from __future__ import annotations

import json

import networkx as nx
from hypothesis import given, settings
from hypothesis import strategies as st

from csgc.graph import export, outcomes
from csgc.graph.generate import PrimitiveRequest, build_csg, phase_of
from csgc.graph.primitives import PrimitiveLibrary

LIBRARY = PrimitiveLibrary.load()


@st.composite
def request_lists(draw) -> list[PrimitiveRequest]:
    count = draw(st.integers(min_value=1, max_value=4))
    priorities = draw(st.lists(st.integers(min_value=-5, max_value=20), min_size=count,
                               max_size=count, unique=True))
    requests = []
    for priority in priorities:
        arms = draw(st.sampled_from(["single", "dual"]))
        hand = draw(st.sampled_from([None, "left", "right"])) if arms == "single" else None
        primitive = draw(st.sampled_from(LIBRARY.names()))
        requests.append(PrimitiveRequest(primitive, arms, hand=hand, priority=priority))
    return requests


SETTINGS = settings(max_examples=300, deadline=None, derandomize=True)


@SETTINGS
@given(requests=request_lists(), recovery=st.booleans())
def test_graph_is_well_formed(requests, recovery):
    g = build_csg("task", requests, LIBRARY, recovery=recovery)

    # unique phase names: no phase overwrote another
    expected_phases = 2 + sum(len(LIBRARY.get(r.type).chain()) for r in requests)
    assert g.number_of_nodes() == expected_phases
    kinds = [attrs["kind"] for _, attrs in g.nodes(data=True)]
    assert kinds.count("start") == 1 and kinds.count("final") == 1
    assert g.nodes["start"]["kind"] == "start" and g.nodes["final"]["kind"] == "final"

    # no dead ends; final has no out-arc, start no in-arc
    for node in g.nodes:
        if node != "final":
            assert g.out_degree(node) > 0, f"dead end at {node}"
    assert g.out_degree("final") == 0 and g.in_degree("start") == 0

    # every phase reachable from start; final reachable from every phase
    assert nx.descendants(g, "start") | {"start"} == set(g.nodes)
    assert nx.ancestors(g, "final") | {"final"} == set(g.nodes)

    # at most one arc per (phase, outcome), and every outcome is a defined label
    seen = set()
    for u, _, data in g.edges(data=True):
        assert (u, data["outcome"]) not in seen
        seen.add((u, data["outcome"]))
        assert data["outcome"] in outcomes.OUTCOMES

    # priority order: begin goes to the highest-priority primitive
    first = min(enumerate(requests), key=lambda ir: (ir[1].priority, ir[0]))[1]
    (entry,) = list(g.successors("start"))
    assert (g.nodes[entry]["primitive"], g.nodes[entry]["arms"]) == (first.type, first.arms)
    assert g.nodes[entry]["primitive_index"] == 0

    # names carry their group prefix when several primitives share the graph
    for node in g.nodes:
        phase = phase_of(g, node)
        if phase.primitive is not None:
            assert ("/" in node) == (len(requests) > 1)
            assert node.endswith(phase.states[0] + "-manip" if phase.kind == "steady"
                                 else f"{phase.states[0]}->{phase.states[1]}")


@SETTINGS
@given(requests=request_lists())
def test_json_round_trip_is_lossless(requests):
    g = build_csg("task", requests, LIBRARY)
    text = json.dumps(export.to_json(g))
    back = export.from_json(json.loads(text))
    assert list(back.nodes(data=True)) == list(g.nodes(data=True))
    assert sorted(back.edges(keys=True, data=True)) == sorted(g.edges(keys=True, data=True))
    assert back.graph == g.graph
    assert export.to_dot(back) == export.to_dot(g)
    assert json.dumps(export.to_json(back)) == text
