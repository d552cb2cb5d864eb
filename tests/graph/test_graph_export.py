"""DOT, JSON and Mermaid export; rendering with Graphviz."""

from __future__ import annotations

import re
import shutil

import networkx as nx
import pytest

from csgc.graph import export
from csgc.graph.generate import PrimitiveRequest, build_csg
from csgc.graph.primitives import PrimitiveLibrary

needs_dot = pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz dot not installed")


@pytest.fixture(scope="module")
def shelf() -> nx.MultiDiGraph:
    return build_csg("move-shelf", [PrimitiveRequest("push-pull", "dual", priority=1),
                                    PrimitiveRequest("pivot", "dual", priority=2)],
                     PrimitiveLibrary.load())


def dot_node_attrs(dot: str, name: str) -> str:
    match = re.search(rf'^\s*"{re.escape(name)}" \[(.*)\];$', dot, re.MULTILINE)
    assert match, name
    return match.group(1)


def dot_edge_attrs(dot: str, u: str, v: str, outcome: str) -> str:
    match = re.search(rf'^\s*"{re.escape(u)}" -> "{re.escape(v)}" \[label="{outcome}"(.*)\];$',
                      dot, re.MULTILINE)
    assert match, (u, v, outcome)
    return match.group(1)


def test_dot_shapes_clusters_and_arc_styles(shelf):
    dot = export.to_dot(shelf)
    assert "shape=ellipse" in dot_node_attrs(dot, "dual-pivot/dbl-p1-manip")
    assert "shape=box" in dot_node_attrs(dot, "dual-pivot/dbl-f1->dbl-p1")
    assert "shape=circle" in dot_node_attrs(dot, "start")
    assert "shape=doublecircle" in dot_node_attrs(dot, "final")
    assert 'label="dbl-p1-manip"' in dot_node_attrs(dot, "dual-pivot/dbl-p1-manip")
    assert re.findall(r'subgraph "(cluster_\d)"', dot) == ["cluster_0", "cluster_1"]
    assert 'label="dual-push-pull"' in dot and 'label="dual-pivot"' in dot
    assert dot_edge_attrs(dot, "start", "dual-push-pull/sep1-manip", "begin") == ""
    assert "dashed" in dot_edge_attrs(dot, "dual-push-pull/sep2-manip",
                                      "dual-push-pull/sep1-manip", "retry")
    assert "red3" in dot_edge_attrs(dot, "dual-push-pull/sep1->dbl-f",
                                    "dual-push-pull/dbl-f->sep2", "grasp-failed")
    assert "blue3" in dot_edge_attrs(dot, "dual-push-pull/sep2-manip",
                                     "dual-pivot/sep1-manip", "switch")
    assert "dotted" in dot_edge_attrs(dot, "dual-pivot/dbl-f2-manip",
                                      "dual-pivot/dbl-f1->dbl-p1", "not-converged")
    assert dot.count(" -> ") == shelf.number_of_edges()


def test_dot_is_deterministic_whatever_the_insertion_order(shelf):
    shuffled = nx.MultiDiGraph(**shelf.graph)
    shuffled.add_nodes_from(shelf.nodes(data=True))
    shuffled.add_edges_from(sorted(shelf.edges(keys=True, data=True), reverse=True))
    assert export.to_dot(shuffled) == export.to_dot(shelf)
    assert export.to_json(shuffled) == export.to_json(shelf)


def test_plan_style_graph_without_heuristic_attributes_draws_the_same(shelf):
    bare = nx.MultiDiGraph(**shelf.graph)
    bare.add_nodes_from((n, {**a, "strategy": "x"}) for n, a in shelf.nodes(data=True))
    bare.add_edges_from((u, v, k, {"outcome": d["outcome"]})
                        for u, v, k, d in shelf.edges(keys=True, data=True))
    assert export.to_dot(bare) == export.to_dot(shelf)
    assert export.to_mermaid(bare) == export.to_mermaid(shelf)


def test_dot_quotes_hostile_task_names():
    g = build_csg('a "quoted" \\ name', [PrimitiveRequest("push-pull", "dual")],
                  PrimitiveLibrary.load())
    dot = export.to_dot(g)
    assert dot.startswith('digraph "csg a \\"quoted\\" \\\\ name" {')


@needs_dot
def test_render_svg_and_png(shelf):
    svg = export.render(export.to_dot(shelf), "svg")
    assert b"<svg" in svg
    png = export.render(export.to_dot(shelf), "png")
    assert png.startswith(b"\x89PNG\r\n\x1a\n")


@needs_dot
def test_render_reports_graphviz_errors():
    with pytest.raises(export.GraphvizRenderError, match="dot -Tsvg failed") as info:
        export.render("digraph { a -> }", "svg")
    assert "syntax error" in info.value.stderr


def test_render_without_graphviz_explains_how_to_install(monkeypatch, shelf):
    monkeypatch.setattr(export.shutil, "which", lambda name: None)
    with pytest.raises(export.GraphvizNotFoundError, match="install Graphviz"):
        export.render(export.to_dot(shelf))


def test_render_refuses_other_formats(shelf):
    with pytest.raises(ValueError, match="'svg' or 'png'"):
        export.render(export.to_dot(shelf), "pdf")


def test_json_document(shelf):
    doc = export.to_json(shelf)
    assert (doc["format"], doc["version"], doc["task"]) == ("csgc-csg", 1, "move-shelf")
    assert [n["name"] for n in doc["nodes"]] == list(shelf.nodes)
    assert doc["nodes"][1] == {
        "name": "dual-push-pull/sep1-manip", "arms": "dual", "hand": None, "key": "sep-manip",
        "kind": "steady", "primitive": "push-pull", "primitive_index": 0, "role": "reach",
        "states": ["sep1"],
    }
    assert {"source": "dual-pivot/dbl-f2-manip", "target": "dual-pivot/dbl-f1->dbl-p1",
            "outcome": "not-converged", "heuristic": "loop"} in doc["edges"]
    assert len(doc["edges"]) == shelf.number_of_edges()


@pytest.mark.parametrize("doc, message", [
    ({"format": "other"}, "not a csgc-csg document"),
    ({"format": "csgc-csg", "version": 9}, "unsupported csgc-csg version 9"),
    ({"format": "csgc-csg", "version": 1, "task": "t", "nodes": [{"name": "a"}],
      "edges": [{"source": "a", "target": "b", "outcome": "done"}]}, "edge target 'b' is not a node"),
])
def test_from_json_refuses_bad_documents(doc, message):
    with pytest.raises(ValueError, match=message):
        export.from_json(doc)


def test_mermaid_flowchart(shelf):
    text = export.to_mermaid(shelf)
    lines = text.splitlines()
    assert lines[0] == "flowchart TB"
    assert 'n0(("start"))' in lines[1]
    assert '    n2["sep1->dbl-f"]' in lines  # transition: box, quoted because of "->"
    assert '    n3("dbl-f-manip")' in lines  # steady: rounded
    assert lines.count("  end") == 2
    assert '  subgraph p1["dual-pivot"]' in lines
    assert '  n5 -.->|"switch"| n6' in lines
    assert '  n0 -->|"begin"| n1' in lines
    # every label containing "->" is quoted
    for label in re.findall(r"[\[(]+([^\]\)]*->[^\]\)]*)[\])]+", text):
        assert label.startswith('"') and label.endswith('"'), label
    arc_lines = [line for line in lines if "-->" in line or "-.->" in line]
    assert len(arc_lines) == shelf.number_of_edges()
    styled = [int(line.split()[1]) for line in lines if line.startswith("  linkStyle")]
    assert all("-.->" in arc_lines[i] for i in styled)


def test_mermaid_escapes_hash_of_repeated_groups():
    g = build_csg("t", [PrimitiveRequest("push-pull", "dual"), PrimitiveRequest("push-pull", "dual")],
                  PrimitiveLibrary.load())
    assert '  subgraph p1["dual-push-pull#35;2"]' in export.to_mermaid(g).splitlines()
