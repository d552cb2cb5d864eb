"""Golden Contact States Graphs (Fig. 3 and Fig. 7): byte-exact DOT, JSON and Mermaid.

Regenerate after an intended change with ``python tests/graph/regen_golden.py``.
"""

from __future__ import annotations

import json
import shutil
from xml.etree import ElementTree

import pytest
from graph_golden_cases import CASES, EXTENSIONS, golden_path, render_case

from csgc.graph import export
from csgc.graph.primitives import PrimitiveLibrary

SVG = "{http://www.w3.org/2000/svg}"


@pytest.fixture(scope="module")
def library() -> PrimitiveLibrary:
    return PrimitiveLibrary.load()


@pytest.mark.parametrize("case", CASES, ids=[c.stem for c in CASES])
@pytest.mark.parametrize("extension", EXTENSIONS)
def test_matches_golden_file(case, extension, library):
    expected = golden_path(case, extension).read_bytes()
    actual = render_case(case, library)[extension].encode("utf-8")
    assert actual == expected, (
        f"{case.figure} ({case.stem}.{extension}) differs from the golden file; if the change "
        "is intended run `python tests/graph/regen_golden.py` and review the diff"
    )


@pytest.mark.parametrize("case", CASES, ids=[c.stem for c in CASES])
def test_golden_json_reads_back_to_the_built_graph(case, library):
    g = case.build(library)
    back = export.from_json(json.loads(golden_path(case, "json").read_text()))
    assert list(back.nodes(data=True)) == list(g.nodes(data=True))
    assert sorted(back.edges(keys=True, data=True)) == sorted(g.edges(keys=True, data=True))
    assert back.graph == g.graph


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz dot not installed")
@pytest.mark.parametrize("case", CASES, ids=[c.stem for c in CASES])
def test_golden_dot_renders_with_graphviz(case):
    svg = export.render(golden_path(case, "dot").read_text(), "svg")
    root = ElementTree.fromstring(svg)
    assert root.tag == f"{SVG}svg"
    texts = [t.text for t in root.iter(f"{SVG}text")]
    # every phase and every arc label is drawn (node labels are the local phase names)
    data = json.loads(golden_path(case, "json").read_text())
    for node in data["nodes"]:
        assert node["name"].split("/", 1)[-1] in texts
    assert sorted(t for t in texts if t in {e["outcome"] for e in data["edges"]}) == sorted(
        e["outcome"] for e in data["edges"]
    )


def test_cases_cover_the_paper_figures():
    figures = {c.figure for c in CASES}
    assert figures == {"Fig. 3 (1)", "Fig. 3 (2)", "Fig. 3 (3)",
                       "Fig. 7 (A)", "Fig. 7 (B)", "Fig. 7 (C)", "Fig. 7 (D)"}
