"""Pictures of machines: a networkx graph, Graphviz DOT and Mermaid text, a PNG.

Edges carry the guard that takes them; a state timeout is an edge labelled
"time_in_state >= T (timeout)". Sub-machines appear nested (DOT clusters, Mermaid
composite states); the PNG draws the top level only.
"""
from __future__ import annotations

import textwrap
from pathlib import Path

import networkx as nx
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .compiler import timeout_label
from .model import Machine, State

FORMATS = ("dot", "mermaid", "png")


def state_graph(machine: Machine) -> nx.MultiDiGraph:
    """States as nodes; transitions (and state timeouts) as edges labelled with their guard."""
    graph = nx.MultiDiGraph(name=machine.name)
    for state in machine.states.values():
        graph.add_node(state.name, final=state.final, success=state.success,
                       sub_machine=state.machine is not None)
    for state in machine.states.values():
        for transition in state.transitions:
            if transition.to in machine.states:
                graph.add_edge(state.name, transition.to, label=transition.guard, kind="guard")
        if state.timeout is not None and state.on_timeout in machine.states:
            graph.add_edge(state.name, state.on_timeout, label=timeout_label(state.timeout),
                           kind="timeout")
    return graph


# ----------------------------------------------------------------------------- DOT

def to_dot(machine: Machine) -> str:
    lines = [f"digraph {_quote(machine.name)} {{", "  rankdir=LR;",
             '  node [shape=box, style=rounded, fontname="Helvetica"];',
             '  edge [fontname="Helvetica", fontsize=10];']
    lines += _dot_body(machine, prefix="", indent="  ")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _dot_body(machine: Machine, prefix: str, indent: str) -> list[str]:
    start = _quote(prefix + "__start")
    lines = [f"{indent}{start} [shape=point, label=\"\"];",
             f"{indent}{start} -> {_quote(prefix + machine.initial)};"]
    for state in machine.states.values():
        lines.append(f"{indent}{_quote(prefix + state.name)} [{_dot_node_style(state)}];")
    for source, target, data in state_graph(machine).edges(data=True):
        style = ", style=dashed" if data["kind"] == "timeout" else ""
        lines.append(f"{indent}{_quote(prefix + source)} -> {_quote(prefix + target)} "
                     f"[label={_quote(data['label'])}{style}];")
    for state in machine.states.values():
        if state.machine is None:
            continue
        inner = f"{prefix}{state.name}/"
        lines.append(f"{indent}subgraph {_quote('cluster_' + inner)} {{")
        lines.append(f"{indent}  label={_quote(state.name + ': ' + state.machine.name)};")
        lines += _dot_body(state.machine, inner, indent + "  ")
        lines.append(f"{indent}}}")
        lines.append(f"{indent}{_quote(prefix + state.name)} -> {_quote(inner + '__start')} "
                     f"[style=dotted, arrowhead=none, label=\"runs\"];")
    return lines


def _dot_node_style(state: State) -> str:
    label = _quote(state.name + (" [machine]" if state.machine is not None else ""))
    if state.final:
        colour = "darkgreen" if state.success else "firebrick"
        return f"label={label}, shape=doublecircle, color={colour}"
    return f"label={label}"


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


# ----------------------------------------------------------------------------- Mermaid

def to_mermaid(machine: Machine) -> str:
    lines = ["stateDiagram-v2"]
    classes: list[str] = []  # class statements go at the top level, after every state
    lines += _mermaid_body(machine, prefix="", indent="    ", classes=classes)
    lines += ["    classDef success fill:#c8f7c5,stroke:#2e7d32",
              "    classDef failure fill:#f7c5c5,stroke:#c62828", *classes]
    return "\n".join(lines) + "\n"


def _mermaid_body(machine: Machine, prefix: str, indent: str, classes: list[str]) -> list[str]:
    # Mermaid ids are global, so inner states carry their parents' names.
    ident = {name: prefix + name for name in machine.states}
    lines = []
    for state in machine.states.values():
        if prefix:
            lines.append(f'{indent}state "{state.name}" as {ident[state.name]}')
        if state.machine is not None:
            lines.append(f"{indent}state {ident[state.name]} {{")
            lines += _mermaid_body(state.machine, ident[state.name] + "__", indent + "    ",
                                   classes)
            lines.append(f"{indent}}}")
    lines.append(f"{indent}[*] --> {ident.get(machine.initial, machine.initial)}")
    for source, target, data in state_graph(machine).edges(data=True):
        label = _mermaid_text(data["label"])
        lines.append(f"{indent}{ident[source]} --> {ident[target]} : {label}")
    for state in machine.states.values():
        if state.final:
            lines.append(f"{indent}{ident[state.name]} --> [*]")
            classes.append(f"    class {ident[state.name]} "
                           f"{'success' if state.success else 'failure'}")
    return lines


def _mermaid_text(text: str) -> str:
    """Mermaid entity codes for characters its parser would take as syntax ('#' first)."""
    for char, code in (("#", "#35;"), (";", "#59;"), ("<", "#lt;"), (">", "#gt;"),
                       ("{", "#123;"), ("}", "#125;")):
        text = text.replace(char, code)
    return text


# ----------------------------------------------------------------------------- PNG

def write_png(machine: Machine, path: str | Path) -> Path:
    """The top-level state graph drawn with networkx and matplotlib."""
    graph = state_graph(machine)
    simple = nx.DiGraph()
    simple.add_nodes_from(graph.nodes(data=True))
    for source, target, data in graph.edges(data=True):  # one arrow per pair, guards stacked
        label = textwrap.fill(data["label"], 28)
        if simple.has_edge(source, target):
            label = simple.edges[source, target]["label"] + "\n" + label
        simple.add_edge(source, target, label=label)
    positions = _layered_layout(simple, machine.initial)

    figure = Figure(figsize=(max(6.0, 2.2 * len(positions) ** 0.5 * 2), 6.0))
    FigureCanvasAgg(figure)
    axes = figure.add_subplot()
    axes.set_axis_off()
    axes.set_title(machine.name)
    colours = [("#c8f7c5" if d["success"] else "#f7c5c5") if d["final"] else
               ("#c5d8f7" if d["sub_machine"] else "#eeeeee") for _, d in simple.nodes(data=True)]
    nx.draw_networkx_nodes(simple, positions, ax=axes, node_color=colours, node_size=2200,
                           edgecolors="black")
    nx.draw_networkx_labels(simple, positions, ax=axes, font_size=8)
    style = "arc3,rad=0.15"
    nx.draw_networkx_edges(simple, positions, ax=axes, arrows=True, arrowsize=15,
                           node_size=2200, connectionstyle=style)
    nx.draw_networkx_edge_labels(simple, positions, ax=axes, font_size=6,
                                 edge_labels=nx.get_edge_attributes(simple, "label"),
                                 connectionstyle=style)
    figure.savefig(path, dpi=100, bbox_inches="tight")
    return Path(path)


def _layered_layout(graph: nx.DiGraph, initial: str) -> dict:
    """Columns by distance from the initial state: reads left to right like the machine runs."""
    depth = nx.single_source_shortest_path_length(graph, initial) if initial in graph else {}
    last = max(depth.values(), default=-1) + 1
    for node in graph.nodes:
        graph.nodes[node]["layer"] = depth.get(node, last)
    return nx.multipartite_layout(graph, subset_key="layer")
