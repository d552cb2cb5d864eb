"""Structure of generated graphs: each heuristic of Fig. 3, naming, keys, errors."""

from __future__ import annotations

import pytest

from csgc.graph.generate import GraphBuildError, PrimitiveRequest, build_csg, phase_of
from csgc.graph.primitives import PrimitiveDef, PrimitiveLibrary, UnknownPrimitiveError


@pytest.fixture(scope="module")
def library() -> PrimitiveLibrary:
    return PrimitiveLibrary.load()


def arcs(g) -> set[tuple[str, str, str]]:
    return {(u, d["outcome"], v) for u, v, d in g.edges(data=True)}


PUSH_PULL_CHAIN = {
    ("start", "begin", "sep1-manip"),
    ("sep1-manip", "done", "sep1->dbl-f"),
    ("sep1->dbl-f", "contact", "dbl-f-manip"),
    ("dbl-f-manip", "done", "dbl-f->sep2"),
    ("dbl-f->sep2", "released", "sep2-manip"),
    ("sep2-manip", "done", "final"),
}
PUSH_PULL_RECOVERY = {
    ("sep1->dbl-f", "grasp-failed", "dbl-f->sep2"),
    ("dbl-f-manip", "contact-lost", "dbl-f->sep2"),
    ("sep2-manip", "retry", "sep1-manip"),
}


def test_fig3_1_dual_push_pull_is_the_phase_chain(library):
    g = build_csg("t", [PrimitiveRequest("push-pull", "dual")], library, recovery=False)
    assert list(g.nodes) == ["start", "sep1-manip", "sep1->dbl-f", "dbl-f-manip",
                             "dbl-f->sep2", "sep2-manip", "final"]
    assert arcs(g) == PUSH_PULL_CHAIN
    assert g.graph["task"] == "t"


def test_fig3_2_recovery_arcs_of_single_push_pull(library):
    g = build_csg("door", [PrimitiveRequest("push-pull", "single", hand="right")], library)
    assert arcs(g) == PUSH_PULL_CHAIN | PUSH_PULL_RECOVERY
    assert g.nodes["sep1->dbl-f"]["hand"] == "right"
    assert g.edges["sep1->dbl-f", "dbl-f->sep2", "grasp-failed"]["heuristic"] == "recovery"


def test_tumbling_is_wired_only_when_there_is_a_primitive_to_switch_to(library):
    alone = build_csg("t", [PrimitiveRequest("push-pull", "dual")], library)
    assert not any(o == "tumbling" for _, o, _ in arcs(alone))
    shelf = build_csg("shelf", [PrimitiveRequest("push-pull", "dual", priority=1),
                                PrimitiveRequest("pivot", "dual", priority=2)], library)
    assert ("dual-push-pull/dbl-f-manip", "tumbling", "dual-push-pull/dbl-f->sep2") in arcs(shelf)
    assert ("dual-push-pull/sep2-manip", "switch", "dual-pivot/sep1-manip") in arcs(shelf)
    assert not any(o == "tumbling" for u, o, _ in arcs(shelf) if u.startswith("dual-pivot/"))


def test_fig3_3_switch_by_priority_with_prefixed_names(library):
    # listed dual first, but single has the higher priority (lower number): tried first
    g = build_csg("t", [PrimitiveRequest("push-pull", "dual", priority=2),
                        PrimitiveRequest("push-pull", "single", priority=1)], library)
    assert ("start", "begin", "single-push-pull/sep1-manip") in arcs(g)
    assert ("single-push-pull/sep2-manip", "switch", "dual-push-pull/sep1-manip") in arcs(g)
    assert ("single-push-pull/sep2-manip", "done", "final") in arcs(g)
    assert ("dual-push-pull/sep2-manip", "done", "final") in arcs(g)
    assert not any(o == "switch" for u, o, _ in arcs(g) if u.startswith("dual-push-pull/"))
    assert g.nodes["single-push-pull/sep1-manip"]["primitive_index"] == 0
    assert g.nodes["dual-push-pull/sep1-manip"]["primitive_index"] == 1


def test_equal_priorities_keep_list_order_and_repeats_get_numbered(library):
    g = build_csg("t", [PrimitiveRequest("push-pull", "dual", priority=1),
                        PrimitiveRequest("push-pull", "single", hand="left", priority=1),
                        PrimitiveRequest("push-pull", "dual", priority=1)], library)
    assert ("start", "begin", "dual-push-pull/sep1-manip") in arcs(g)
    assert ("dual-push-pull/sep2-manip", "switch", "single-push-pull/sep1-manip") in arcs(g)
    assert ("single-push-pull/sep2-manip", "switch", "dual-push-pull#2/sep1-manip") in arcs(g)
    assert ("dual-push-pull#2/sep2-manip", "retry", "dual-push-pull#2/sep1-manip") in arcs(g)


def test_pivot_loop_returns_to_the_first_tilt(library):
    g = build_csg("t", [PrimitiveRequest("pivot", "dual")], library)
    assert ("dbl-f2-manip", "not-converged", "dbl-f1->dbl-p1") in arcs(g)
    assert ("dbl-f2-manip", "done", "dbl-f2->sep2") in arcs(g)
    assert g.edges["dbl-f2-manip", "dbl-f1->dbl-p1", "not-converged"]["heuristic"] == "loop"
    line = build_csg("t", [PrimitiveRequest("pivot-line", "single")], library)
    assert ("dbl-f2-manip", "not-converged", "dbl-f1->dbl-l1") in arcs(line)
    assert ("dbl-l1->dbl-l2", "done", "dbl-l2-manip") in arcs(line)


def test_lift_up_chain_outcomes_and_recovery(library):
    g = build_csg("basket", [PrimitiveRequest("lift-up", "dual")], library)
    expected_chain = {
        ("start", "begin", "sep1-manip"),
        ("sep1-manip", "done", "sep1->dbl-f1"),
        ("sep1->dbl-f1", "contact", "dbl-f1-manip"),
        ("dbl-f1-manip", "done", "dbl-f1->co"),
        ("dbl-f1->co", "rising", "co-manip"),
        ("co-manip", "done", "co->dbl-f2"),
        ("co->dbl-f2", "landing", "dbl-f2-manip"),
        ("dbl-f2-manip", "done", "dbl-f2->sep2"),
        ("dbl-f2->sep2", "released", "sep2-manip"),
        ("sep2-manip", "done", "final"),
    }
    expected_recovery = {
        ("sep1->dbl-f1", "grasp-failed", "dbl-f2->sep2"),
        ("dbl-f1-manip", "contact-lost", "dbl-f2->sep2"),
        ("dbl-f1->co", "contact-lost", "dbl-f2->sep2"),
        ("co-manip", "contact-lost", "dbl-f2->sep2"),
        ("co->dbl-f2", "contact-lost", "dbl-f2->sep2"),
        ("dbl-f2-manip", "contact-lost", "dbl-f2->sep2"),
        ("sep2-manip", "retry", "sep1-manip"),
    }
    assert arcs(g) == expected_chain | expected_recovery


@pytest.mark.parametrize("name", ["push-pull", "lift-up", "tumble", "pivot", "pivot-line"])
def test_every_phase_holding_the_object_can_recover(library, name):
    """``contact-lost`` exactly on the phases whose planned OR contact is all-on
    throughout: the steady dbl-*/co phases and the transitions between two of them."""
    g = build_csg("t", [PrimitiveRequest(name, "dual")], library)
    release = library.get(name).release_phase
    for node, attrs in g.nodes(data=True):
        outs = {d["outcome"]: v for _, v, d in g.out_edges(node, data=True)}
        holding = bool(attrs["states"]) and not any(s.startswith("sep") for s in attrs["states"])
        if holding:
            assert outs["contact-lost"] == release, node
        else:
            assert "contact-lost" not in outs, node
    assert {v for _, v, d in g.out_edges("sep2-manip", data=True)} == {"final", "sep1-manip"}


@pytest.mark.parametrize("name, keys", [
    ("push-pull", ["start", "sep-manip", "sep->dbl-f", "dbl-f-manip", "dbl-f->sep",
                   "sep-manip", "final"]),
    ("lift-up", ["start", "sep-manip", "sep->dbl-f", "dbl-f-manip", "dbl-f->co", "co-manip",
                 "co->dbl-f", "dbl-f-manip", "dbl-f->sep", "sep-manip", "final"]),
    ("pivot", ["start", "sep-manip", "sep->dbl-f", "dbl-f-manip", "dbl-f->dbl-p",
               "dbl-p-manip", "dbl-p->dbl-f", "dbl-f-manip", "dbl-f->sep", "sep-manip",
               "final"]),
    ("tumble", ["start", "sep-manip", "sep->dbl-f", "dbl-f-manip", "dbl-f->dbl-l",
                "dbl-l-manip", "dbl-l->dbl-f", "dbl-f-manip", "dbl-f->sep", "sep-manip",
                "final"]),
])
def test_phase_keys_drop_the_indices(library, name, keys):
    g = build_csg("t", [PrimitiveRequest(name, "single")], library)
    assert [g.nodes[n]["key"] for n in g.nodes] == keys


def test_phase_records(library):
    g = build_csg("t", [PrimitiveRequest("push-pull", "dual", priority=1),
                        PrimitiveRequest("pivot", "dual", priority=2)], library)
    reach = phase_of(g, "dual-pivot/sep1-manip")
    assert (reach.kind, reach.states, reach.key, reach.role) == ("steady", ("sep1",), "sep-manip", "reach")
    assert (reach.primitive, reach.primitive_index, reach.arms, reach.hand) == ("pivot", 1, "dual", None)
    tilt = phase_of(g, "dual-pivot/dbl-f1->dbl-p1")
    assert (tilt.kind, tilt.states, tilt.key, tilt.role) == (
        "transition", ("dbl-f1", "dbl-p1"), "dbl-f->dbl-p", None)
    assert phase_of(g, "dual-pivot/sep2-manip").role == "release"
    start, final = phase_of(g, "start"), phase_of(g, "final")
    assert (start.kind, start.key, start.primitive, final.kind) == ("start", "start", None, "final")


def test_request_validation():
    with pytest.raises(ValueError, match="hand 'left' given for a dual-arm"):
        PrimitiveRequest("push-pull", "dual", hand="left")
    with pytest.raises(ValueError, match="arms must be one of single, dual"):
        PrimitiveRequest("push-pull", "triple")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="hand must be one of left, right"):
        PrimitiveRequest("push-pull", "single", hand="middle")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="priority must be an integer"):
        PrimitiveRequest("push-pull", "single", priority=True)


def test_build_errors(library):
    with pytest.raises(GraphBuildError, match="lists no primitive"):
        build_csg("t", [], library)
    with pytest.raises(UnknownPrimitiveError, match="did you mean 'pivot'"):
        build_csg("t", [PrimitiveRequest("pivto", "dual")], library)
    one_arm = PrimitiveLibrary([PrimitiveDef(name="poke", description="d",
                                             states=("sep1", "dbl-f", "sep2"),
                                             arms=frozenset({"single"}))])
    with pytest.raises(GraphBuildError, match="'poke' cannot be used dual-arm; it supports: single"):
        build_csg("t", [PrimitiveRequest("poke", "dual")], one_arm)


def test_retry_detector_from_a_primitive_file_is_wired_by_recovery():
    slip = PrimitiveDef.model_validate({
        "name": "slide", "description": "d", "states": ["sep1", "dbl-f", "sep2"],
        "detectors": [{"phase": "dbl-f-manip", "outcome": "slipping", "recovery": "retry"}],
    })
    library = PrimitiveLibrary([slip])
    g = build_csg("t", [PrimitiveRequest("slide", "single")], library)
    assert ("dbl-f-manip", "slipping", "dbl-f->sep2") in arcs(g)
    assert "slipping" not in {o for _, o, _ in arcs(
        build_csg("t", [PrimitiveRequest("slide", "single")], library, recovery=False))}
