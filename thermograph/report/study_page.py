"""Writing a study's outputs: ``study.json``, ``table.csv``, one SVG per plot and ``study.html``.

Every file is written atomically (temporary file, then rename). The page is the
Jinja template ``templates/study.html.j2`` (autoescaped; only the SVG drawn by
:mod:`thermograph.report.study_plots` from the study's plot descriptions is
inserted as markup).
"""

from __future__ import annotations

import csv
import io
import math
import re
from pathlib import Path

from markupsafe import Markup

from thermograph.report.files import atomic_write_text, write_json
from thermograph.report.html import environment
from thermograph.report.study_plots import render as draw
from thermograph.report.tables import fmt, no_negative_zero


def table_csv(columns, rows) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for r in rows:
        w.writerow(["" if v is None else (f"{v:.6g}" if isinstance(v, float) else v) for v in r])
    return buf.getvalue()


def inline_code(text: str) -> Markup:
    """A docstring sentence as HTML: escaped, its ``literal`` spans (reStructuredText) as ``<code>``."""
    parts = str(text).split("``")
    return Markup("").join(Markup("<code>{}</code>").format(p) if i % 2 else Markup.escape(p)
                           for i, p in enumerate(parts))


#: Decimals a study shows for a value of each unit, the same down a column, so the changes a study is about
#: (1-2 kJ of friction, 16 g of fuel) are digits of the table and its rows can be recomputed from it.
UNIT_DECIMALS = {"kJ": 1, "g": 1, "kg": 4, "%": 2, "K": 2, "degC": 1, "s": 0, "kPa": 2, "W": 0, "x": 2,
                 "g/kJ": 4, "kJ/K": 2}
#: Significant digits of a column's largest magnitude for a unit not in :data:`UNIT_DECIMALS`.
DIGITS = 4


def fixed(v, decimals: int) -> str:
    """``v`` with ``decimals`` decimals; never a negative zero; — for None or NaN; text as it is."""
    if v is None or (isinstance(v, float) and v != v):
        return "—"
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return fmt(v)
    return no_negative_zero(f"{v:.{decimals}f}")


def decimals_for(unit: str, values) -> int:
    """Decimals for numbers of ``unit``: :data:`UNIT_DECIMALS`, else :data:`DIGITS` significant digits of the
    largest magnitude among ``values`` (0-6)."""
    if unit in UNIT_DECIMALS:
        return UNIT_DECIMALS[unit]
    mags = [abs(v) for v in values if isinstance(v, (int, float)) and not isinstance(v, bool) and v == v and v]
    if not mags:
        return 2
    return min(6, max(0, DIGITS - 1 - math.floor(math.log10(max(mags)))))


def _unit_of(header: str) -> str:
    """The unit a column header gives in brackets (``fuel [g]``), or ''."""
    m = re.search(r"\[([^\]]*)\]\s*$", str(header))
    return m.group(1) if m else ""


def band_text(band, decimals: int) -> str:
    """``low to high``, ``≥ low`` or ``≤ high``; — for an unbanded row."""
    if band is None:
        return "—"
    lo, hi = band
    if lo is not None and hi is not None:
        return f"{fixed(lo, decimals)} to {fixed(hi, decimals)}"
    return f"≥ {fixed(lo, decimals)}" if lo is not None else f"≤ {fixed(hi, decimals)}"


def result_cells(rows) -> list[dict]:
    """The Results table: each banded row (``study.json``) with value, thesis figure and band in its unit's
    decimals, and whether it is inside the band."""
    out = []
    for r in rows:
        d = decimals_for(r["unit"], [r["value"], r["thesis"], *(r.get("band") or ())])
        out.append({**r, "value_text": fixed(r["value"], d), "thesis_text": fixed(r["thesis"], d),
                    "band_text": band_text(r.get("band"), d),
                    "in_band_text": {True: "yes", False: "no", None: ""}[r.get("in_band")]})
    return out


def detail_cells(columns, table) -> list[list[str]]:
    """The Details table as text: fixed decimals per column (the unit in its header, else its magnitude)."""
    cols = list(zip(*table)) if table else []
    decimals = [decimals_for(_unit_of(c), cols[i] if i < len(cols) else ()) for i, c in enumerate(columns)]
    return [[fixed(v, decimals[i]) if i < len(decimals) else fmt(v) for i, v in enumerate(r)] for r in table]


def _caption(stem: str, plot) -> str:
    """A plot's title (the study's words) and the SVG file it is also written to."""
    title = plot.args[3] if getattr(plot, "args", None) and len(plot.args) > 3 and plot.args[3] else ""
    return f"{title} ({stem}.svg)" if title else f"{stem}.svg"


def render(result, engine: str = "", svgs: dict | None = None) -> str:
    svgs = {k: draw(v) for k, v in result.plots.items()} if svgs is None else svgs
    env = environment()
    env.filters["rst"] = inline_code
    captions = {k: _caption(k, result.plots.get(k)) for k in svgs}
    columns, table = list(result.table[0]), [list(r) for r in result.table[1]]
    return env.get_template("study.html.j2").render(
        study=result, engine=engine, rows=result_cells(result.banded_rows()), columns=columns,
        table=detail_cells(columns, table), plots={k: Markup(v) for k, v in svgs.items()}, captions=captions)


def write_study(result, out, engine: str = "") -> Path:
    """Write the outputs of ``result`` into the folder ``out`` (created); returns the folder."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    doc = result.document()
    doc["engine"] = engine
    write_json(out / "study.json", doc)
    atomic_write_text(out / "table.csv", table_csv(*result.table))
    svgs = {stem: draw(plot) for stem, plot in result.plots.items()}
    for stem, svg in svgs.items():
        atomic_write_text(out / f"{stem}.svg", svg)
    atomic_write_text(out / "study.html", render(result, engine, svgs))
    return out
