"""Writing a study's outputs: ``study.json``, ``table.csv``, one SVG per plot and ``study.html``.

Every file is written atomically (temporary file, then rename). The page is the
Jinja template ``templates/study.html.j2`` (autoescaped; only the SVG drawn by
:mod:`thermograph.report.study_plots` from the study's plot descriptions is
inserted as markup).
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

from markupsafe import Markup

from thermograph.report.files import atomic_write_text, write_json
from thermograph.report.html import environment
from thermograph.report.study_plots import render as draw
from thermograph.report.tables import fmt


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


def _caption(stem: str, plot) -> str:
    """A plot's title (the study's words) and the SVG file it is also written to."""
    title = plot.args[3] if getattr(plot, "args", None) and len(plot.args) > 3 and plot.args[3] else ""
    return f"{title} ({stem}.svg)" if title else f"{stem}.svg"


def render(result, engine: str = "", svgs: dict | None = None) -> str:
    svgs = {k: draw(v) for k, v in result.plots.items()} if svgs is None else svgs
    env = environment()
    env.filters["cell"] = lambda v: fmt(v) if not isinstance(v, float) else (f"{v:.4g}" if v == v else "—")
    env.filters["rst"] = inline_code
    captions = {k: _caption(k, result.plots.get(k)) for k in svgs}
    return env.get_template("study.html.j2").render(
        study=result, engine=engine, rows=result.rows, columns=list(result.table[0]), table=list(result.table[1]),
        plots={k: Markup(v) for k, v in svgs.items()}, captions=captions)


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
