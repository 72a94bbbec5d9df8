"""The model graph drawn as SVG: nodes by kind, edges by kind (``EngineGraph.to_networkx()``).

Heat sources and friction terms are drawn as nodes of their own with arrows
to the nodes they heat, as ``to_networkx`` declares them. The layout is
Kamada-Kawai on the undirected graph (deterministic: no random seed involved).
"""

from __future__ import annotations

import math
from collections import Counter

import matplotlib as mpl
import networkx as nx
from matplotlib.lines import Line2D

from thermograph.report.plots import RC, figure, to_svg

#: Marker, face colour and label of every node kind.
NODE_STYLE = {
    "solid": ("s", "#9aa9b8", "solid (metal, one state)"),
    "fluid": ("o", "#4a90d9", "fluid (well mixed, one state)"),
    "stream": ("D", "#9fd0f5", "stream (quasi-steady)"),
    "film": ("h", "#f5a623", "film (Newton)"),
    "boundary": ("^", "#ffffff", "boundary (prescribed T)"),
    "source": ("*", "#d0021b", "heat source"),
    "friction": ("P", "#8b3fb3", "friction term"),
}
#: Colour, line style, arrow and label of every edge kind.
EDGE_STYLE = {
    "conduction": ("#555555", "-", False, "conduction"),
    "convection": ("#1f77b4", "-", False, "convection"),
    "resistance": ("#8c564b", "--", False, "resistance"),
    "heat": ("#ff7f0e", ":", True, "heat flow (expression)"),
    "exchanger": ("#17becf", "-.", True, "exchanger"),
    "flow": ("#2ca02c", "-", True, "mass flow"),
    "source": ("#d0021b", "-", True, "source heat"),
    "friction": ("#8b3fb3", "-", True, "friction heat"),
}


def layout(G) -> dict:
    """Node positions in the unit square (Kamada-Kawai; one component each side by side)."""
    U = nx.Graph(G.to_undirected())
    if U.number_of_nodes() == 0:
        return {}
    if U.number_of_nodes() == 1:
        return {next(iter(U.nodes)): (0.5, 0.5)}
    return nx.kamada_kawai_layout(U)


#: Where a node's name may go, tried in order (offset in points, alignment): below, above, right, left, and
#: twice as far below and above.
_LABEL_SPOTS = (((0, -11), "center", "top"), ((0, 11), "center", "bottom"), ((9, 0), "left", "center"),
                ((-9, 0), "right", "center"), ((0, -22), "center", "top"), ((0, 22), "center", "bottom"))


def _place_labels(fig, ax, positions: dict) -> None:
    """Each node's name at the first of :data:`_LABEL_SPOTS` where it overlaps no name placed before it (in
    the renderer's own text extents), else below: names of nodes laid out close together ran into each other
    (head_intake and head_exhaust read as one word)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    renderer = FigureCanvasAgg(fig).get_renderer()
    placed = []
    def label(node, x, y, spot):
        (offset, ha, va) = spot
        text = ax.annotate(node, (x, y), xytext=offset, textcoords="offset points", ha=ha, va=va, fontsize=7.5,
                           zorder=4)
        return text, text.get_window_extent(renderer).expanded(1.04, 1.1)

    for node, (x, y) in positions.items():
        for spot in _LABEL_SPOTS:
            text, box = label(node, x, y, spot)
            if not any(box.overlaps(b) for b in placed):
                break
            text.remove()
        else:  # every spot taken: below, as before
            text, box = label(node, x, y, _LABEL_SPOTS[0])
        placed.append(box)


def draw_graph(graph) -> str:
    """The engine graph as an ``<svg>`` element."""
    G = graph.to_networkx()
    pos = layout(G)
    n = G.number_of_nodes()
    side = min(16.0, max(7.0, 1.5 * math.sqrt(max(n, 1))))
    with mpl.rc_context(RC):
        fig = figure(w=side + 2.5, h=side * 0.75)
        ax = fig.add_subplot()
        ax.set_axis_off()
        pair_count: Counter = Counter()
        for a, b, key, data in G.edges(keys=True, data=True):
            colour, ls, arrow, _ = EDGE_STYLE.get(data.get("kind"), ("#999999", "-", False, ""))
            pair = tuple(sorted((a, b)))
            k = pair_count[pair]
            pair_count[pair] += 1
            rad = 0.0 if k == 0 else (0.15 * ((k + 1) // 2) * (1 if k % 2 else -1))
            ax.annotate("", xy=pos[b], xytext=pos[a],
                        arrowprops={"arrowstyle": "-|>" if arrow else "-", "color": colour, "lw": 1.1, "ls": ls,
                                    "shrinkA": 7, "shrinkB": 7, "connectionstyle": f"arc3,rad={rad}",
                                    "mutation_scale": 9})
        for node, data in G.nodes(data=True):
            marker, face, _ = NODE_STYLE.get(data.get("kind"), ("o", "#cccccc", ""))
            x, y = pos[node]
            ax.scatter([x], [y], s=150 if marker != "*" else 220, marker=marker, c=face, edgecolors="#333333",
                       linewidths=0.8, zorder=3)
        _place_labels(fig, ax, {node: pos[node] for node in G.nodes})
        kinds_n = list(dict.fromkeys(d.get("kind") for _, d in G.nodes(data=True)))
        kinds_e = list(dict.fromkeys(d.get("kind") for _, _, d in G.edges(data=True)))
        handles = [Line2D([], [], ls="", marker=NODE_STYLE[k][0], markerfacecolor=NODE_STYLE[k][1],
                          markeredgecolor="#333333", markersize=8, label=NODE_STYLE[k][2])
                   for k in NODE_STYLE if k in kinds_n]
        handles += [Line2D([], [], color=EDGE_STYLE[k][0], ls=EDGE_STYLE[k][1], lw=1.4,
                           label=EDGE_STYLE[k][3] + (" (arrow: direction)" if EDGE_STYLE[k][2] else ""))
                    for k in EDGE_STYLE if k in kinds_e]
        ax.legend(handles=handles, loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8)
        ax.margins(0.08)
        return to_svg(fig)
