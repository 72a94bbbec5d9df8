"""The report's plots as inline SVG text (matplotlib's SVG backend, no pyplot, no files).

Text stays text in the SVG (``svg.fonttype = none``) so the page is small and
searchable; ids are made unique per figure so several SVGs can share one
HTML page; a fixed hash salt and no date make the output reproducible.
"""

from __future__ import annotations

import io
import itertools
import re

import matplotlib as mpl
import numpy as np
from matplotlib.figure import Figure

RC = {"svg.fonttype": "none", "svg.hashsalt": "thermograph", "font.size": 9, "axes.titlesize": 10,
      "axes.spines.top": False, "axes.spines.right": False, "legend.frameon": False,
      "font.family": ["DejaVu Sans", "sans-serif"], "axes.grid": True, "grid.alpha": 0.3}
#: Colours of the friction groups (the same in every plot).
GROUP_COLOURS = {"crankshaft": "#1f77b4", "reciprocating": "#d62728", "valvetrain": "#2ca02c",
                 "auxiliary": "#9467bd", "total": "#222222", "rubbing": "#8c564b"}
_PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
            "#bcbd22", "#17becf", "#aec7e8", "#ffbb78", "#98df8a", "#ff9896", "#c5b0d5", "#c49c94"]
MAX_POINTS = 2500
_counter = itertools.count(1)


# the energy-audit bars' families; none takes a friction group's colour (GROUP_COLOURS), which the friction heat
# keeps there as in the donuts
_SOURCES = ["#ff7f0e", "#e7ba52", "#ffbb78", "#ff9896", "#8c6d31"]
_FRICTION = ["#9467bd", "#c5b0d5", "#6a3d9a", "#cab2d6", "#7b4173"]
_GROUPS = ["#17becf", "#bcbd22", "#e377c2", "#aec7e8", "#98df8a", "#9edae5", "#c49c94", "#f7b6d2", "#dbdb8d",
           "#393b79", "#637939", "#843c39", "#5254a3", "#b5cf6b"]


#: Colours of the shipped engines' node groups where a plot names them ("exchange with block"): the same in every
#: report whatever the legend's order, so that the VIPER's and the CVH's pages read alike; none is a friction
#: group's colour.
NODE_GROUP_COLOURS = {"block": "#17becf", "head": "#ff7f0e", "piston": "#e377c2", "crank": "#bcbd22",
                      "bearings": "#8c6d31", "oil_pan": "#aec7e8", "coolant": "#393b79", "ambient": "#98df8a",
                      "oil": "#c49c94", "valvetrain": "#ffbb78"}


def named_colours(names) -> dict[str, str]:
    """A colour for each legend name by what it names: a friction group (``friction: crankshaft``) its
    :data:`GROUP_COLOURS` one, a node group (``exchange with block``) its :data:`NODE_GROUP_COLOURS` one, anything
    else the next unused colour of the palette."""
    out, used = {}, set()
    for n in names:
        words = n.replace(":", " ").split()
        last = words[-1] if words else n
        if "friction" in words and last in GROUP_COLOURS:
            out[n] = GROUP_COLOURS[last]
        elif last in NODE_GROUP_COLOURS:
            out[n] = NODE_GROUP_COLOURS[last]
        else:
            continue
        used.add(out[n])
    spare = [c for c in _PALETTE + _GROUPS if c not in used and c not in GROUP_COLOURS.values()]
    for n in names:
        if n not in out:
            out[n] = spare.pop(0) if spare else _PALETTE[len(out) % len(_PALETTE)]
    return out


def palette(names, fixed=None) -> dict[str, str]:
    """A colour for each name, stable for a given order; ``fixed`` colours first (e.g. GROUP_COLOURS)."""
    fixed = fixed or {}
    return {n: fixed.get(n, _PALETTE[i % len(_PALETTE)]) for i, n in enumerate(names)}


def to_svg(fig: Figure) -> str:
    """The figure as an ``<svg>`` element (no XML prolog), ids prefixed to be unique in the page."""
    buf = io.StringIO()
    with mpl.rc_context(RC):
        fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": None}, bbox_inches="tight")
    text = buf.getvalue()
    text = text[text.index("<svg"):]
    p = f"f{next(_counter)}-"
    text = re.sub(r'id="([^"]+)"', lambda m: f'id="{p}{m.group(1)}"', text)
    text = re.sub(r"url\(#([^)]+)\)", lambda m: f"url(#{p}{m.group(1)})", text)
    text = re.sub(r'xlink:href="#([^"]+)"', lambda m: f'xlink:href="#{p}{m.group(1)}"', text)
    return text


def figure(w=8.0, h=3.6, **kw) -> Figure:
    """A figure of ``w`` x ``h`` inches in the report style."""
    with mpl.rc_context(RC):
        return Figure(figsize=(w, h), **kw)


def thin(t, *ys):
    """Every k-th sample so that a line has at most MAX_POINTS points."""
    step = max(1, int(np.ceil(len(t) / MAX_POINTS)))
    return (t[::step], *[y[::step] for y in ys])


def _phases(ax, phases):
    for i, (label, a, b) in enumerate(phases or ()):
        if i % 2 == 0:
            ax.axvspan(a, b, color="#000000", alpha=0.04, lw=0)
        ax.text((a + b) / 2, 1.0, label, transform=ax.get_xaxis_transform(), ha="center", va="bottom",
                fontsize=7, color="#555555")


def time_lines(t, series: dict[str, np.ndarray], ylabel: str, title: str = "", phases=(), colours=None,
               styles=None, emphasis=(), h=3.6) -> str:
    """Lines of several signals against time [s]."""
    with mpl.rc_context(RC):
        fig = figure(h=h)
        ax = fig.add_subplot()
        colours = colours or palette(list(series))
        for name, y in series.items():
            tt, yy = thin(np.asarray(t), np.asarray(y))
            ax.plot(tt, yy, lw=1.9 if name in (emphasis or ()) else 1.3, color=colours.get(name), label=name,
                    ls=(styles or {}).get(name, "-"))
        _phases(ax, phases)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(ylabel)
        if title:
            ax.set_title(title, pad=14 if phases else 6)
        ax.set_xlim(float(t[0]), float(t[-1]) if len(t) > 1 else float(t[0]) + 1)
        ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8)
        return to_svg(fig)


def friction_against_time(t, fmep: dict[str, np.ndarray], speed=None, phases=()) -> str:
    """FMEP of each friction group and the total against time (thesis Figure 4.17), engine speed below."""
    with mpl.rc_context(RC):
        fig = figure(h=4.6)
        gs = fig.add_gridspec(2, 1, height_ratios=(3, 1), hspace=0.12)
        ax = fig.add_subplot(gs[0])
        for name, y in fmep.items():
            tt, yy = thin(np.asarray(t), np.asarray(y))
            ax.plot(tt, yy, lw=1.6 if name == "total" else 1.2, color=GROUP_COLOURS.get(name), label=name)
        _phases(ax, phases)
        ax.set_ylabel("FMEP [kPa]")
        ax.set_ylim(bottom=0)
        ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8)
        ax.tick_params(labelbottom=False)
        ax2 = fig.add_subplot(gs[1], sharex=ax)
        if speed is not None:
            tt, nn = thin(np.asarray(t), np.asarray(speed))
            ax2.plot(tt, nn, lw=0.9, color="#555555")
        ax2.set_ylabel("N [rev/min]")
        ax2.set_xlabel("time [s]")
        ax.set_xlim(float(t[0]), float(t[-1]) if len(t) > 1 else float(t[0]) + 1)
        return to_svg(fig)


def temperatures_by_group(t, temps: dict[str, np.ndarray], groups: dict[str, list[str]], phases=()) -> str:
    """Small multiples: the temperatures [degC] of every node, one panel per node group."""
    names = [g for g in groups if groups[g]]
    cols = 2 if len(names) > 1 else 1
    rows = int(np.ceil(len(names) / cols))
    with mpl.rc_context(RC):
        fig = figure(w=9.0, h=2.3 * rows + 0.3)
        for i, grp in enumerate(names):
            ax = fig.add_subplot(rows, cols, i + 1)
            col = palette(groups[grp])
            for n in groups[grp]:
                tt, yy = thin(np.asarray(t), np.asarray(temps[n]))
                ax.plot(tt, yy, lw=1.1, color=col[n], label=n)
            ax.set_title(grp, fontsize=9, loc="left")
            ax.set_ylabel("T [degC]", fontsize=8)
            ax.tick_params(labelsize=7)
            ax.legend(fontsize=6.5, loc="lower right", ncol=1 + len(groups[grp]) // 6)
            if i >= len(names) - cols:
                ax.set_xlabel("time [s]", fontsize=8)
        fig.subplots_adjust(hspace=0.45, wspace=0.22)  # fixed spacing: tight_layout costs a second per page
        return to_svg(fig)


def stacked_balance(groups: dict[str, dict], colour_of=None, friction_groups=None) -> str:
    """Each node group's audit as two stacked bars: heat in (sources, friction, from other groups) and heat
    out (to other groups, storage) [kJ]; the two bars are equally long when the group closes.

    ``friction_groups`` (term -> friction group) draws the friction heat by group in the groups' colours, as the
    donuts do: thirteen terms in five purples could not be told apart (the terms are in the tables)."""
    cats: list[str] = []
    rows = []
    for name, grp in groups.items():
        ins = [(f"source {k}", v) for k, v in grp["sources"].items() if v > 0]
        friction: dict[str, float] = {}
        for k, v in grp["friction"].items():
            key = (friction_groups or {}).get(k, k)
            friction[key] = friction.get(key, 0.0) + v
        ins += [(f"friction {k}", v) for k, v in friction.items() if v > 0]
        ins += [(f"from {k}", v) for k, v in grp["exchange"].items() if v > 0]
        outs = [(f"to {k}", -v) for k, v in grp["exchange"].items() if v < 0]
        outs += [(f"source {k}", -v) for k, v in grp["sources"].items() if v < 0]
        if grp["storage"] >= 0:
            outs.append(("stored", grp["storage"]))
        else:
            ins.append(("released from storage", -grp["storage"]))
        rows.append((name, ins, outs))
        for c, _ in ins + outs:
            if c not in cats:
                cats.append(c)

    def family(c):
        return "group " + c.split(" ", 1)[1] if c.startswith(("from ", "to ")) else c

    fams = list(dict.fromkeys(family(c) for c in cats))
    col = {}
    counts = {"source": 0, "friction": 0, "group": 0}
    for f in fams:  # heat sources warm colours, friction purples (or its groups' own), node groups the rest
        kind, _, rest = f.partition(" ")
        if kind == "friction" and rest in GROUP_COLOURS:
            col[f] = GROUP_COLOURS[rest]
        elif kind in counts:
            pal = {"source": _SOURCES, "friction": _FRICTION, "group": _GROUPS}[kind]
            col[f] = pal[counts[kind] % len(pal)]
            counts[kind] += 1
    col["stored"] = "#bbbbbb"
    col["released from storage"] = "#dddddd"
    with mpl.rc_context(RC):
        fig = figure(w=9.0, h=0.75 * len(rows) + 1.4)
        ax = fig.add_subplot()
        seen = set()
        for i, (name, ins, outs) in enumerate(rows):
            y = len(rows) - 1 - i
            for side, parts, dy in (("in", ins, 0.19), ("out", outs, -0.19)):
                left = 0.0
                for c, v in parts:
                    f = family(c)
                    # hatched where heat leaves to another group; the legend's swatch is the plain colour
                    hatch = "//" if c.startswith("to ") else None
                    if hatch and f not in seen:
                        ax.barh(y + dy, 0, color=col[f], label=f)  # an empty bar for a solid legend entry
                        seen.add(f)
                    lab = f if f not in seen else None
                    seen.add(f)
                    ax.barh(y + dy, v, left=left, height=0.34, color=col[f], edgecolor="white", lw=0.5,
                            hatch=hatch, label=lab)
                    left += v
                ax.text(left, y + dy, f" {side} {left:.0f}", va="center", fontsize=7)
        ax.set_yticks(range(len(rows)), [r[0] for r in reversed(rows)])
        ax.set_xlabel("energy over the run [kJ]   (upper bar: in; lower, hatched where it leaves to another group: "
                      "out)", fontsize=8)
        ax.grid(axis="y", visible=False)
        ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=7.5)
        return to_svg(fig)


def bars(values: dict[str, float], xlabel: str, title: str = "", colours=None, percent_of=None) -> str:
    """Horizontal bars of named values, labelled with the value (and its share of ``percent_of``)."""
    names = list(values)
    with mpl.rc_context(RC):
        fig = figure(w=7.5, h=0.38 * len(names) + 1.0)
        ax = fig.add_subplot()
        col = colours or palette(names)
        y = np.arange(len(names))[::-1]
        v = np.array([values[n] for n in names], dtype=float)
        ax.barh(y, v, color=[col.get(n, "#777777") for n in names], height=0.6)
        for yi, vi in zip(y, v):
            lab = f" {vi:.1f}" + (f" ({100 * vi / percent_of:.1f} %)" if percent_of else "")
            ax.text(vi if vi > 0 else 0, yi, lab, va="center", fontsize=7.5)
        ax.set_yticks(y, names)
        ax.set_xlabel(xlabel)
        ax.grid(axis="y", visible=False)
        if title:
            ax.set_title(title)
        ax.margins(x=0.18)
        return to_svg(fig)


def donuts(panels: dict[str, tuple[dict[str, float], str]], fixed=None) -> str:
    """One donut per panel (title -> ({name: value}, unit)), wedges labelled with their share (Figures 4.8-4.9)."""
    with mpl.rc_context(RC):
        fig = figure(w=4.0 * len(panels), h=3.6)
        for i, (title, (vals, unit)) in enumerate(panels.items()):
            ax = fig.add_subplot(1, len(panels), i + 1)
            names = [k for k, v in vals.items() if v > 0]
            v = np.array([vals[k] for k in names])
            if v.sum() <= 0:
                ax.set_axis_off()
                ax.set_title(title + "\n(none)")
                continue
            col = palette(names, fixed)
            wedges, _, _ = ax.pie(v, colors=[col[k] for k in names], startangle=90, counterclock=False,
                                  autopct=lambda p: f"{p:.0f} %" if p >= 4 else "", pctdistance=0.78,
                                  wedgeprops={"width": 0.42, "edgecolor": "white"}, textprops={"fontsize": 8})
            ax.set_title(f"{title}\ntotal {v.sum():.1f} {unit}", fontsize=9)
            ax.legend(wedges, names, loc="upper center", bbox_to_anchor=(0.5, 0.02), fontsize=7.5, ncol=2)
            ax.set_aspect("equal")
        return to_svg(fig)
