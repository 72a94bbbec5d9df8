"""Several runs side by side: studies (hot against cold start, variants) and model against measurements.

:func:`comparison` takes summaries (``summary.json`` documents, or any dict
with some of their keys: a summary made from measurements has only what was
measured) and lines up every quantity any of them has, with the difference of
each to the reference run. The HTML page (``templates/compare.html.j2``) and
the workbook (``templates/compare_template.xlsx``) render that table; time
series given as frames (``time_s`` plus signal columns, the units of
``timeseries.csv``) are overlaid for the signals asked for.
"""

from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from thermograph.errors import ThermographError
from thermograph.report.files import atomic_write_text
from thermograph.report.tables import UNIT_FORMATS, fmt, no_negative_zero, pointer, resolve

#: (section, path in the summary, unit): the quantities compared, in order; ``*`` expands over keys.
QUANTITIES = (
    ("run", ("duration_s",), "s"),
    ("run", ("fuel_g",), "g"),
    ("energy", ("energy", "closure_relative"), "relative"),
    *(("energy", ("energy", k), "kJ") for k in ("fuel", "brake", "friction", "pumping", "coolant", "exhaust",
                                                 "ambient", "storage")),
    ("friction work", ("friction_kJ", "*"), "kJ"),
    ("final FMEP", ("final", "FMEP_kPa", "*"), "kPa"),
    ("final temperature", ("final", "T_degC", "*"), "degC"),
    ("time to 90 degC", ("warm_up", "nodes", "*", "reached_s", "90"), "s"),
    ("node group stored", ("groups", "*", "storage"), "kJ"),
    ("oil heat sources", ("oil_heat_sources", "terms", "*"), "kJ"),
    ("bearing film heat", ("film_heat", "destinations", "*"), "kJ"),
)


def _expand(summaries, path):
    """Concrete paths for a path with one ``*``: the union of keys over the summaries, in first-seen order."""
    if "*" not in path:
        return [path]
    i = path.index("*")
    keys: list[str] = []
    for s in summaries:
        try:
            node = resolve(s, pointer(*path[:i]))
        except (KeyError, IndexError, TypeError):
            continue
        if isinstance(node, dict):
            keys += [k for k in node if k not in keys]
    return [(*path[:i], k, *path[i + 1:]) for k in keys]


#: Plain names of the run-level keys (the others are node, group and term names).
_NAMES = {"duration_s": "duration", "fuel_g": "fuel mass", "closure_relative": "energy closure, relative",
          "vehicle_brakes": "vehicle brakes"}


def _label(section, path):
    if section in ("energy", "run"):
        return _NAMES.get(path[-1], path[-1])
    if section == "time to 90 degC":
        return path[-3]
    return path[-2] if section == "node group stored" else path[-1]


def _ratio_means_something(section: str, unit: str, ref, value) -> bool:
    """Whether a difference in per cent of the reference means anything.

    Not for a relative closure (round-off), a time to 90 degC (a time from the start: a hot start's is no -100 %),
    a temperature in degC (a per cent of a Celsius value depends on where the scale starts; the difference in K
    is the quantity), nor where the two values differ in sign (an oil losing heat where the other run's gains it:
    -1192 % says nothing) or the reference is zero."""
    if unit in ("relative", "degC") or section == "time to 90 degC":
        return False
    return bool(ref) and value is not None and value * ref >= 0


def fixed_text(v, unit: str) -> str:
    """A difference as text in its unit's fixed decimals (tables' formats, no switch to 1e-4 notation within a
    column, no negative zero); — for None."""
    if v is None:
        return "—"
    if unit not in UNIT_FORMATS:
        return fmt(v, unit)
    return no_negative_zero(UNIT_FORMATS[unit].format(v))


def comparison(summaries: Sequence[Mapping], labels: Sequence[str] | None = None, reference: int = 0) -> dict:
    """Every quantity of several runs side by side, with differences to the ``reference`` run.

    Parameters
    ----------
    summaries
        Two or more summary documents (:func:`~thermograph.report.summary.engine_summary`).
    labels
        A name for each (default ``run 1``, ``run 2`` ...).
    reference
        Index of the run the differences are taken from.

    Returns
    -------
    dict
        ``{"labels": [...], "reference": label, "rows": [{"section", "quantity", "unit", "key", "values",
        "texts", "delta", "delta_percent", "delta_texts", "percent_texts"}]}``; absent values are None, and so
        are differences that are no quantity (:func:`_ratio_means_something`; a time to 90 degC of 0 s, shown
        as "at the start").
    """
    summaries = list(summaries)
    if len(summaries) < 2:
        raise ThermographError(f"a comparison needs two or more runs, got {len(summaries)}")
    labels = list(labels) if labels is not None else [f"run {i + 1}" for i in range(len(summaries))]
    if len(labels) != len(summaries):
        raise ThermographError(f"{len(labels)} labels for {len(summaries)} runs: give one label per run")
    if len(set(labels)) != len(labels):
        raise ThermographError("the labels of the runs compared must differ: " + ", ".join(map(str, labels)))
    if not 0 <= reference < len(summaries):
        raise ThermographError(f"reference run {reference} does not exist (0 to {len(summaries) - 1})")
    rows = []
    for section, path, unit in QUANTITIES:
        for p in _expand(summaries, path):
            key = pointer(*p)
            vals = []
            for s in summaries:
                try:
                    v = resolve(s, key)
                except (KeyError, IndexError, TypeError):
                    v = None
                vals.append(float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None)
            if all(v is None for v in vals):
                continue
            milestone = section == "time to 90 degC"
            # a milestone at 0 s was passed before the run began (a hot start): no time to subtract from another
            usable = [None if v is None or (milestone and v == 0) else v for v in vals]
            ref = usable[reference]
            delta = [None if v is None or ref is None else v - ref for v in usable]
            pct = [None if d is None or not _ratio_means_something(section, unit, ref, usable[i]) else
                   100.0 * d / abs(ref) for i, d in enumerate(delta)]
            texts = ["at the start" if milestone and v == 0 else fmt(v, unit) for v in vals]
            rows.append({"section": section, "quantity": _label(section, p), "unit": unit, "key": key,
                         "values": vals, "texts": texts, "delta": delta, "delta_percent": pct,
                         "delta_texts": [fixed_text(d, unit) for d in delta],
                         "percent_texts": [fixed_text(x, "%") for x in pct]})
    return {"labels": labels, "reference": labels[reference], "rows": rows}


def _overlay(frames: Mapping[str, object], signals: Sequence[str]) -> dict[str, str]:
    from markupsafe import Markup

    from thermograph.report import plots
    if not isinstance(frames, Mapping):
        raise ThermographError(f"frames maps each run's label to its time series (a dict), got a "
                               f"{type(frames).__name__}")
    colours = plots.palette([str(k) for k in frames])  # one colour per run on every panel
    figs = {}
    for sig in signals:
        series, times = {}, []
        for label, fr in frames.items():
            if fr is None or sig not in fr or "time_s" not in fr:
                continue
            t = np.asarray(fr["time_s"], dtype=float)
            series[str(label)] = np.asarray(fr[sig], dtype=float)
            times.append(t)
        if not series:
            continue
        unit = "degC" if sig.startswith("T:") else "kPa" if sig.startswith("FMEP:") else ""
        # the runs may have different time bases: plot each on its own
        figs[sig] = Markup(_multi_time_lines(times, series, f"{sig} [{unit}]" if unit else sig, colours))
    return figs


def _multi_time_lines(times, series, ylabel, col):
    import matplotlib as mpl

    from thermograph.report import plots
    with mpl.rc_context(plots.RC):
        fig = plots.figure(w=6.4, h=3.0)
        ax = fig.add_subplot()
        for t, (name, y) in zip(times, series.items()):
            tt, yy = plots.thin(t, y)
            ax.plot(tt, yy, lw=1.3, color=col[name], label=name)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(ylabel)
        ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8)
        return plots.to_svg(fig)


def default_signals(summaries: Sequence[Mapping]) -> list[str]:
    """The key temperatures of the first run and the total FMEP."""
    key = list(summaries[0].get("key_nodes", []))[:6]
    return [f"T:{n}" for n in key] + ["FMEP:total"]


def render_comparison(summaries, labels=None, frames: Mapping[str, object] | None = None, signals=None,
                      title: str = "Comparison", reference: int = 0) -> str:
    """The comparison page as HTML text; ``frames`` maps each label to its time series (optional)."""
    from thermograph.report.html import environment
    table = comparison(summaries, labels, reference)
    figs = _overlay(frames, signals if signals is not None else default_signals(summaries)) if frames else {}
    return environment().get_template("compare.html.j2").render(title=title, c=table, figures=figs,
                                                                engines=[s.get("engine", "") for s in summaries])


def write_comparison_html(path, summaries, labels=None, frames=None, signals=None, title="Comparison",
                          reference: int = 0) -> Path:
    """Write the comparison page (atomically)."""
    return atomic_write_text(path, render_comparison(summaries, labels, frames, signals, title, reference))


def write_comparison_workbook(path, summaries, labels=None, template=None, reference: int = 0) -> Path:
    """Write the comparison workbook from ``templates/compare_template.xlsx`` (or ``template``)."""
    from thermograph.report.excel import template_path
    from thermograph.report.xltemplate import render_workbook
    table = comparison(summaries, labels, reference)
    energies = [r for r in table["rows"] if r["section"] == "energy" and r["unit"] == "kJ"]
    ctx = {"c": table, "labels": table["labels"], "energies": energies,
           "delta_headers": [f"{lab} - {table['reference']}" for lab in table["labels"]]}
    render_workbook(template or template_path("compare_template.xlsx"), ctx, path)
    return Path(path)
