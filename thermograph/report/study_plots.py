"""The studies' plots drawn as SVG text, in the report style (thermograph.report.plots, matplotlib without pyplot).

A study describes each chart as a :class:`thermograph.studies.plotting.Plot`; :func:`render` draws it.
"""

from __future__ import annotations

import matplotlib as mpl
import numpy as np

from thermograph.report import plots as rp


def time_lines(t, series: dict, ylabel: str, title: str = "", phases=(), extra: dict | None = None) -> str:
    """Signals against time [s]; ``extra`` adds {label: (time, values)} on their own time bases."""
    if not extra:
        return rp.time_lines(np.asarray(t), {k: np.asarray(v) for k, v in series.items()}, ylabel, title,
                             phases=phases)
    lines = {k: (np.asarray(t), np.asarray(v)) for k, v in series.items()}
    lines.update({k: (np.asarray(a), np.asarray(b)) for k, (a, b) in extra.items()})
    return xy_lines(lines, "time [s]", ylabel, title)


def cumulative_lines(t, series: dict, ylabel: str, title: str = "", extra: dict | None = None) -> str:
    """Cumulative integrals of rates against time (fuel [g/s] -> [g])."""
    def cum(tt, y):
        tt, y = np.asarray(tt), np.asarray(y)
        out = np.zeros(len(tt))
        out[1:] = np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(tt))
        return out
    lines = {k: (np.asarray(t), cum(t, v)) for k, v in series.items()}
    lines.update({k: (np.asarray(a), cum(a, b)) for k, (a, b) in (extra or {}).items()})
    return xy_lines(lines, "time [s]", ylabel, title)


def xy_lines(lines: dict, xlabel: str, ylabel: str, title: str = "", markers: bool = False,
             hline: float | None = None, from_zero: bool = False, hline_label: str | None = None) -> str:
    """Lines of {label: (x, y)}; ``hline`` a dashed reference level, named in the legend by ``hline_label``."""
    with mpl.rc_context(rp.RC):
        fig = rp.figure()
        ax = fig.add_subplot()
        col = rp.palette(list(lines))
        for name, (x, y) in lines.items():
            xx, yy = rp.thin(np.asarray(x, float), np.asarray(y, float))
            ax.plot(xx, yy, lw=1.4, color=col[name], label=name, marker="o" if markers else None, ms=4)
        if hline is not None:
            ax.axhline(hline, color="#777777", lw=0.8, ls="--", label=hline_label)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.margins(y=0.08)  # a marker at the top or bottom value drawn whole
        if from_zero:
            ax.set_ylim(bottom=0)
        if title:
            ax.set_title(title)
        ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8)
        return rp.to_svg(fig)


def bars(values: dict, xlabel: str, title: str = "") -> str:
    return rp.bars(values, xlabel, title)


def render(plot) -> str:
    """SVG text of a :class:`~thermograph.studies.plotting.Plot`."""
    draw = {"time_lines": time_lines, "cumulative_lines": cumulative_lines, "xy_lines": xy_lines, "bars": bars}
    return draw[plot.kind](*plot.args, **plot.kwargs)
