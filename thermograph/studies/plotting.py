"""The plots a study asks for, as descriptions; the report layer draws them.

A study states what to plot (:class:`Plot`: which kind of chart and its data);
:mod:`thermograph.report.study_plots` turns each into SVG when the study's
outputs are written, so this layer does no drawing (DESIGN.md: studies sit
below report).
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Plot:
    """One chart: ``kind`` names a function of :mod:`thermograph.report.study_plots`, called with ``args``
    and ``kwargs``."""

    kind: str
    args: tuple = ()
    kwargs: dict = field(default_factory=dict)


def time_lines(t, series: dict, ylabel: str, title: str = "", phases=(), extra: dict | None = None) -> Plot:
    """Signals against time [s]; ``extra`` adds {label: (time, values)} on their own time bases."""
    return Plot("time_lines", (t, series, ylabel, title), {"phases": phases, "extra": extra})


def cumulative_lines(t, series: dict, ylabel: str, title: str = "", extra: dict | None = None) -> Plot:
    """Cumulative integrals of rates against time (fuel [g/s] -> [g])."""
    return Plot("cumulative_lines", (t, series, ylabel, title), {"extra": extra})


def xy_lines(lines: dict, xlabel: str, ylabel: str, title: str = "", markers: bool = False,
             hline: float | None = None, from_zero: bool = False, hline_label: str | None = None) -> Plot:
    """Lines of {label: (x, y)}; ``hline`` a dashed reference level, named by ``hline_label``."""
    return Plot("xy_lines", (lines, xlabel, ylabel, title), {"markers": markers, "hline": hline,
                                                                "from_zero": from_zero, "hline_label": hline_label})


def bars(values: dict, xlabel: str, title: str = "") -> Plot:
    """Horizontal bars of {label: value}."""
    return Plot("bars", (values, xlabel, title))
