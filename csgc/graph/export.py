"""Export a Contact States Graph as Graphviz DOT, JSON or a Mermaid flowchart.

All exports are deterministic: nodes in graph order (``start``, each primitive's chain
in priority order, ``final``), arcs sorted by (source position, target position,
outcome). They accept both graphs from :func:`csgc.graph.generate.build_csg` and graphs
rebuilt from a compiled plan (which may carry extra node attributes and no
``heuristic`` on arcs; the heuristic is then inferred from the outcome).

Drawing conventions (DOT and Mermaid): steady phases are ellipses, transition phases
boxes, ``start`` a filled circle, ``final`` a double circle; one cluster per primitive;
arcs are labelled with their outcome; recovery arcs are dashed red, multi-primitive arcs
dashed blue, loops dotted green.
"""

from __future__ import annotations

import shutil
import subprocess
from typing import Any

import networkx as nx

from csgc.graph import outcomes
from csgc.graph.phases import GROUP_SEPARATOR

JSON_FORMAT = "csgc-csg"
JSON_VERSION = 1

_HEURISTIC_OF_OUTCOME = {
    outcomes.GRASP_FAILED: "recovery",
    outcomes.CONTACT_LOST: "recovery",
    outcomes.RETRY: "recovery",
    outcomes.TUMBLING: "multi-primitive",
    outcomes.JOINT_OVERLOAD: "multi-primitive",
    outcomes.SWITCH: "multi-primitive",
    outcomes.NOT_CONVERGED: "loop",
}

_DOT_EDGE_STYLE = {
    "primitive": "",
    "recovery": ', style=dashed, color="red3", fontcolor="red3"',
    "multi-primitive": ', style=dashed, color="blue3", fontcolor="blue3"',
    "loop": ', style=dotted, color="darkgreen", fontcolor="darkgreen"',
}

_DOT_NODE_STYLE = {
    "start": 'shape=circle, style=filled, fillcolor="black", fontcolor="white", width=0.6',
    "final": "shape=doublecircle, width=0.6",
    "steady": "shape=ellipse",
    "transition": "shape=box",
}


class GraphvizNotFoundError(RuntimeError):
    """The Graphviz ``dot`` program is not on PATH."""


class GraphvizRenderError(RuntimeError):
    """``dot`` ran but refused the input; ``stderr`` holds its message."""

    def __init__(self, message: str, stderr: str) -> None:
        self.stderr = stderr
        super().__init__(message)


def arc_heuristic(data: dict[str, Any]) -> str:
    """The heuristic that made an arc: its ``heuristic`` attribute, else from its outcome."""
    return data.get("heuristic") or _HEURISTIC_OF_OUTCOME.get(data["outcome"], "primitive")


def _sorted_arcs(g: nx.MultiDiGraph) -> list[tuple[str, str, dict[str, Any]]]:
    position = {n: i for i, n in enumerate(g.nodes)}
    arcs = [(u, v, d) for u, v, d in g.edges(data=True)]
    arcs.sort(key=lambda a: (position[a[0]], position[a[1]], a[2]["outcome"]))
    return arcs


def _clusters(g: nx.MultiDiGraph) -> list[tuple[str, list[str]]]:
    """(label, node names) of each primitive, in priority order."""
    by_index: dict[int, list[str]] = {}
    for name, attrs in g.nodes(data=True):
        index = attrs.get("primitive_index")
        if index is not None:
            by_index.setdefault(index, []).append(name)
    return [(_cluster_label(g, names[0]), names) for _, names in sorted(by_index.items())]


def _cluster_label(g: nx.MultiDiGraph, name: str) -> str:
    attrs = g.nodes[name]
    if GROUP_SEPARATOR in name:
        label = name.split(GROUP_SEPARATOR, 1)[0]
    else:
        label = f"{attrs.get('arms')}-{attrs.get('primitive')}"
    if attrs.get("hand"):
        label += f" ({attrs['hand']} hand)"
    return label


def _local_label(name: str) -> str:
    return name.split(GROUP_SEPARATOR, 1)[1] if GROUP_SEPARATOR in name else name


def _dot_quote(text: str) -> str:
    escaped = str(text).replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
    return f'"{escaped}"'


def to_dot(g: nx.MultiDiGraph, *, visited: Any = None,
           taken: dict[tuple[str, str, str], list[int]] | None = None) -> str:
    """Graphviz DOT text of the graph (render with ``dot -Tsvg``).

    ``visited`` (optional): phase names drawn as the paper's red ellipses (red outline,
    light fill); ``taken``: ``{(source, target, outcome): [step numbers]}`` arcs drawn
    bold red with their step numbers in run order prefixed to the outcome label, the
    other arcs grey (their dash style kept).
    """
    visited = set(visited or ())
    taken = taken or {}
    task = g.graph.get("task", "")
    lines = [
        f"digraph {_dot_quote('csg ' + str(task))} {{",
        f'  graph [label={_dot_quote("task: " + str(task))}, labelloc=t, fontname="Helvetica"];',
        '  node [fontname="Helvetica", fontsize=11];',
        '  edge [fontname="Helvetica", fontsize=9];',
    ]

    def node_line(name: str, indent: str) -> str:
        kind = g.nodes[name].get("kind", "steady")
        style = _DOT_NODE_STYLE.get(kind, "shape=ellipse")
        if name in visited and kind in ("steady", "transition"):
            style += ', style=filled, fillcolor="mistyrose", color="red", penwidth=2.5'
        elif name in visited:
            style += ', color="red", penwidth=2.5'
        return f"{indent}{_dot_quote(name)} [label={_dot_quote(_local_label(name))}, {style}];"

    clustered = set()
    outside = [n for n in g.nodes if g.nodes[n].get("primitive_index") is None]
    for name in outside:
        if g.nodes[name].get("kind") == "start":
            lines.append(node_line(name, "  "))
    for index, (label, names) in enumerate(_clusters(g)):
        lines.append(f"  subgraph {_dot_quote(f'cluster_{index}')} {{")
        lines.append(f'    label={_dot_quote(label)}; style=rounded; color="gray50";')
        lines.extend(node_line(n, "    ") for n in names)
        lines.append("  }")
        clustered.update(names)
    for name in outside:
        if g.nodes[name].get("kind") != "start":
            lines.append(node_line(name, "  "))
    for u, v, data in _sorted_arcs(g):
        style = _DOT_EDGE_STYLE.get(arc_heuristic(data), "")
        label = data["outcome"]
        steps = taken.get((u, v, data["outcome"]))
        if steps:
            label = f"[{','.join(str(k) for k in steps)}] {label}"
            style += ', color="red", fontcolor="red", penwidth=2.5'
        elif taken:  # a path is drawn: the arcs not taken step back
            style += ', color="gray65", fontcolor="gray45"'
        lines.append(f"  {_dot_quote(u)} -> {_dot_quote(v)} [label={_dot_quote(label)}{style}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _json_value(value: Any) -> Any:
    if isinstance(value, (tuple, list)):
        return [_json_value(v) for v in value]
    if isinstance(value, (set, frozenset)):
        return sorted(_json_value(v) for v in value)
    if isinstance(value, dict):
        return {str(k): _json_value(v) for k, v in value.items()}
    return value


def _from_json_value(value: Any) -> Any:
    if isinstance(value, list):
        return tuple(_from_json_value(v) for v in value)
    if isinstance(value, dict):
        return {k: _from_json_value(v) for k, v in value.items()}
    return value


def to_json(g: nx.MultiDiGraph) -> dict[str, Any]:
    """A JSON-ready dict: ``{"format", "version", "task", "nodes": [...], "edges": [...]}``.

    Each node is ``{"name": ..., <node attributes>}`` (attribute keys sorted); each edge
    ``{"source", "target", "outcome", <other arc attributes>}``. Sequences are written
    as lists and read back as tuples by :func:`from_json`.
    """
    nodes = []
    for name, attrs in g.nodes(data=True):
        node = {"name": name}
        node.update({k: _json_value(attrs[k]) for k in sorted(attrs)})
        nodes.append(node)
    edges = []
    for u, v, data in _sorted_arcs(g):
        edge = {"source": u, "target": v, "outcome": data["outcome"]}
        edge.update({k: _json_value(data[k]) for k in sorted(data) if k != "outcome"})
        edges.append(edge)
    return {
        "format": JSON_FORMAT,
        "version": JSON_VERSION,
        "task": g.graph.get("task"),
        "nodes": nodes,
        "edges": edges,
    }


def from_json(data: dict[str, Any]) -> nx.MultiDiGraph:
    """Rebuild the graph written by :func:`to_json` (``ValueError`` on another format)."""
    if not isinstance(data, dict) or data.get("format") != JSON_FORMAT:
        raise ValueError(f"not a {JSON_FORMAT} document (missing or wrong 'format')")
    if data.get("version") != JSON_VERSION:
        raise ValueError(f"unsupported {JSON_FORMAT} version {data.get('version')!r}")
    g = nx.MultiDiGraph(task=data.get("task"))
    for node in data["nodes"]:
        attrs = {k: _from_json_value(v) for k, v in node.items() if k != "name"}
        g.add_node(node["name"], **attrs)
    for edge in data["edges"]:
        for end in ("source", "target"):
            if edge[end] not in g:
                raise ValueError(f"edge {end} {edge[end]!r} is not a node")
        attrs = {k: _from_json_value(v) for k, v in edge.items() if k not in ("source", "target")}
        g.add_edge(edge["source"], edge["target"], key=edge["outcome"], **attrs)
    return g


def _mermaid_text(text: str) -> str:
    """Quoted Mermaid label; ``#`` and ``"`` become entity codes."""
    escaped = str(text).replace("#", "#35;").replace('"', "#quot;")
    return f'"{escaped}"'


_MERMAID_SHAPE = {
    "start": ("((", "))"),
    "final": ("(((", ")))"),
    "steady": ("(", ")"),
    "transition": ("[", "]"),
}

_MERMAID_ARROW = {"primitive": "-->", "recovery": "-.->", "multi-primitive": "-.->", "loop": "-.->"}

_MERMAID_LINK_STYLE = {
    "recovery": "stroke:#c00,stroke-dasharray:5 5",
    "multi-primitive": "stroke:#00c,stroke-dasharray:5 5",
    "loop": "stroke:#080,stroke-dasharray:2 4",
}


def to_mermaid(g: nx.MultiDiGraph) -> str:
    """A Mermaid ``flowchart`` of the graph; node ids are ``n0, n1, ...`` in graph order."""
    ids = {name: f"n{i}" for i, name in enumerate(g.nodes)}

    def node_line(name: str, indent: str) -> str:
        left, right = _MERMAID_SHAPE.get(g.nodes[name].get("kind", "steady"), ("(", ")"))
        return f"{indent}{ids[name]}{left}{_mermaid_text(_local_label(name))}{right}"

    lines = ["flowchart TB"]
    outside = [n for n in g.nodes if g.nodes[n].get("primitive_index") is None]
    lines.extend(node_line(n, "  ") for n in outside if g.nodes[n].get("kind") == "start")
    for index, (label, names) in enumerate(_clusters(g)):
        lines.append(f"  subgraph p{index}[{_mermaid_text(label)}]")
        lines.extend(node_line(n, "    ") for n in names)
        lines.append("  end")
    lines.extend(node_line(n, "  ") for n in outside if g.nodes[n].get("kind") != "start")
    styles = []
    for i, (u, v, data) in enumerate(_sorted_arcs(g)):
        heuristic = arc_heuristic(data)
        arrow = _MERMAID_ARROW.get(heuristic, "-->")
        lines.append(f"  {ids[u]} {arrow}|{_mermaid_text(data['outcome'])}| {ids[v]}")
        if heuristic in _MERMAID_LINK_STYLE:
            styles.append(f"  linkStyle {i} {_MERMAID_LINK_STYLE[heuristic]}")
    lines.extend(styles)
    return "\n".join(lines) + "\n"


def render(dot_text: str, fmt: str = "svg", *, timeout_s: float = 30.0) -> bytes:
    """Render DOT text with the Graphviz ``dot`` binary; returns the SVG or PNG bytes.

    Raises :class:`GraphvizNotFoundError` (with an install hint) if ``dot`` is missing,
    :class:`GraphvizRenderError` if it rejects the input, ``ValueError`` for another
    ``fmt``.
    """
    if fmt not in ("svg", "png"):
        raise ValueError(f"render format must be 'svg' or 'png', got {fmt!r}")
    dot = shutil.which("dot")
    if dot is None:
        raise GraphvizNotFoundError(
            "Graphviz 'dot' was not found on PATH; install Graphviz "
            "(apt-get install graphviz, brew install graphviz, or conda install graphviz) "
            "or export DOT text with --format dot instead"
        )
    try:
        result = subprocess.run(
            [dot, f"-T{fmt}"], input=dot_text.encode("utf-8"), capture_output=True,
            timeout=timeout_s, check=False,
        )
    except subprocess.TimeoutExpired:
        raise GraphvizRenderError(f"dot did not finish within {timeout_s} s", "") from None
    if result.returncode != 0:
        stderr = result.stderr.decode("utf-8", "replace").strip()
        raise GraphvizRenderError(f"dot -T{fmt} failed (exit {result.returncode}): {stderr}", stderr)
    return result.stdout
