"""The golden Contact States Graphs: the figures of the paper they reproduce.

Shared by ``test_graph_golden.py`` (byte comparison) and ``regen_golden.py``
(rewrites ``golden/``). Fig. 3 shows each heuristic on its own, so its (1) and (3)
cases build without the recovery heuristic; the Fig. 7 cases are what the compiler
builds for the paper's experiment (all heuristics on).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import networkx as nx

from csgc.graph import export
from csgc.graph.generate import PrimitiveRequest, build_csg
from csgc.graph.primitives import PrimitiveLibrary

GOLDEN_DIR = Path(__file__).resolve().parent / "golden"
EXTENSIONS = ("dot", "json", "mmd")


@dataclass(frozen=True)
class GoldenCase:
    """One golden graph: file stem, figure, task name, requests, recovery on/off."""

    stem: str
    figure: str
    task: str
    requests: tuple[PrimitiveRequest, ...]
    recovery: bool = True

    def build(self, library: PrimitiveLibrary) -> nx.MultiDiGraph:
        return build_csg(self.task, self.requests, library, recovery=self.recovery)


CASES: tuple[GoldenCase, ...] = (
    GoldenCase("fig3-1-dual-push-pull", "Fig. 3 (1)", "dual-arm-push-pull",
               (PrimitiveRequest("push-pull", "dual"),), recovery=False),
    GoldenCase("fig3-2-single-push-pull-recovery", "Fig. 3 (2)", "single-arm-push-pull",
               (PrimitiveRequest("push-pull", "single"),)),
    GoldenCase("fig3-3-single-then-dual-push-pull", "Fig. 3 (3)", "push-pull-by-priority",
               (PrimitiveRequest("push-pull", "single", priority=1),
                PrimitiveRequest("push-pull", "dual", priority=2)), recovery=False),
    GoldenCase("fig7-a-cart", "Fig. 7 (A)", "push-empty-cart",
               (PrimitiveRequest("push-pull", "dual"),)),
    GoldenCase("fig7-b-basket", "Fig. 7 (B)", "carry-basket",
               (PrimitiveRequest("lift-up", "dual"),)),
    GoldenCase("fig7-c-shelf", "Fig. 7 (C)", "move-shelf",
               (PrimitiveRequest("push-pull", "dual", priority=1),
                PrimitiveRequest("pivot", "dual", priority=2))),
    GoldenCase("fig7-d-door", "Fig. 7 (D)", "open-door",
               (PrimitiveRequest("push-pull", "single", hand="right"),)),
)


def render_case(case: GoldenCase, library: PrimitiveLibrary) -> dict[str, str]:
    """The golden texts of a case, by file extension."""
    g = case.build(library)
    return {
        "dot": export.to_dot(g),
        "json": json.dumps(export.to_json(g), indent=2) + "\n",
        "mmd": export.to_mermaid(g),
    }


def golden_path(case: GoldenCase, extension: str) -> Path:
    return GOLDEN_DIR / f"{case.stem}.{extension}"
