"""The comparison and diagnosis documents: ``comparison.json``, ``diagnosis.json`` and their HTML page.

The JSON documents carry every number (DESIGN.md: per-signal errors and noise
floors before, ranked ``candidates`` with ``effect``, ``nodes``, fitted
``parameters``, ``score`` and errors after, ``significant`` and a one-line
``verdict``). The page is rendered from ``templates/diagnosis.html.j2`` with
Jinja's autoescaping; only the SVG that :mod:`thermograph.validate.svg` writes
(which escapes its own text) is inserted as markup. Files are written atomically.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import jinja2
import numpy as np
from markupsafe import Markup

from thermograph.errors import ThermographError
from thermograph.files import atomic_write_text
from thermograph.validate import svg
from thermograph.validate.compare import Comparison, metrics_document

KELVIN = 273.15
TEMPLATE = "diagnosis.html.j2"


def _clean(x):
    """JSON-ready: NaN and inf become None, NumPy scalars and arrays become Python ones."""
    if isinstance(x, dict):
        return {str(k): _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, np.ndarray):
        return _clean(x.tolist())
    if isinstance(x, (np.floating, float)):
        v = float(x)
        return v if math.isfinite(v) else None
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x


def atomic_write(path, text: str) -> Path:
    """Write text through a temporary file and a rename (no half-written outputs), creating the folder."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return atomic_write_text(path, text)


def write_json(path, doc) -> Path:
    return atomic_write(path, json.dumps(_clean(doc), indent=2, allow_nan=False) + "\n")


def comparison_document(cmp: Comparison) -> dict:
    """``comparison.json``: what was compared and the error tables."""
    m = cmp.measurements
    return {"measurements": {"file": m.source, "signals": list(cmp.signals), "samples": int(m.time.size),
                             "duration_s": float(m.t_end)},
            "run": {"inputs": cmp.setup.cycle, "start": cmp.setup.start if isinstance(cmp.setup.start, str)
                    else f"{cmp.setup.start - KELVIN:g} degC", "ambient_degC": cmp.setup.ambient - KELVIN,
                    "phases": [list(p) for p in cmp.setup.phases]},
            "warnings": cmp.start_mismatches(),
            "errors": metrics_document(cmp)}


def _param_rows(fit) -> list[dict]:
    c = fit.candidate
    rows = []
    for j, (p, v) in enumerate(zip(c.params, fit.theta)):
        ci = None if fit.ci is None else [float(fit.ci[j, 0]), float(fit.ci[j, 1])]
        rows.append({"name": p.name, "value": float(v), "unit": p.unit, "null": p.null, "lower": p.lower,
                     "upper": p.upper, "ci95": ci, "at_bound": p.name in fit.at_bound,
                     "description": p.description})
    return rows


def diagnosis_document(d, applied=None, rows_for: int = 5) -> dict:
    """``diagnosis.json`` (see the module docstring)."""
    doc = comparison_document(d.comparison)
    doc["errors_before"] = doc.pop("errors")
    cands = []
    for rank, key in enumerate(d.order, start=1):
        fit, sc = d.fits[key], d.scores[key]
        c = fit.candidate
        item = {"rank": rank, **c.describe(), "parameters": _param_rows(fit), "score": sc.ic_gain,
                "criteria": sc.as_dict(), "passes": sc.passes, "refined": fit.refined, "starts": fit.starts,
                "errors_after": {s: v for s, v in d.after.get(key, {}).items()}}
        if rank <= rows_for:
            try:
                item["rows"] = c.patch(d.graph, fit.values()).describe()
            except Exception as exc:  # a row that cannot be written is reported, not hidden
                item["rows"] = [{"error": str(exc)}]
        cands.append(item)
    loc = dict(d.localisation)
    doc.update({"verdict": d.verdict, "significant": d.significant, "summary": list(d.summary),
                "candidates": cands,
                "ambiguous": [{"with": k, "cosine": cs} for k, cs in d.ambiguous],
                "separating_experiment": d.separating,
                "localisation": loc, "not_applicable": dict(d.skipped), "timings_s": dict(d.timings)})
    if applied is not None:
        doc["applied"] = applied_document(applied)
    return _clean(doc)


def applied_document(a) -> dict:
    rows = []
    for s, before in a.before.items():
        after = a.after.get(s)
        if after is None:
            continue
        b, f = before["overall"], after["overall"]
        rows.append({"signal": s, "unit": before["unit"], "rmse_before": b["rmse"], "rmse_after": f["rmse"],
                     "bias_before": b["bias"], "bias_after": f["bias"], "noise_floor": b["noise_floor"],
                     "after_over_noise": (f["rmse"] / b["noise_floor"]) if b["noise_floor"] else None})
    return {"candidate": a.key, "effect": a.title, "workbook": str(a.workbook) if a.workbook else None,
            "rows": a.rows, "errors": rows, "errors_after": a.after}


def prediction_misses(doc, d, n: int) -> list[str]:
    """Signals whose RMSE after applying candidate ``n`` (a full re-run of the patched engine) is far from what the
    fit predicted (the batch integration, linear about the base far from it): the re-run is the one to trust.
    Far: more than 20 % and half a noise floor apart."""
    key = d.order[n - 1]
    predicted = d.after.get(key, {})
    out = []
    for r in doc["applied"]["errors"]:
        p = predicted.get(r["signal"], {}).get("rmse")
        if p is None or r["rmse_after"] is None:
            continue
        if abs(p - r["rmse_after"]) > max(0.2 * r["rmse_after"], 0.5 * (r["noise_floor"] or 0.0)):
            out.append(f"{r['signal']} {r['rmse_after']:.3g} (predicted {p:.3g})")
    return out


# ------------------------------------------------------------------------------------------------ workbook
def write_patched_workbook(graph, path) -> Path | None:
    """Write the patched engine as a workbook (``sheets.workbook.write_workbook``); None when that is not available."""
    try:
        from thermograph.sheets.workbook import write_workbook
    except ImportError:
        return None
    path = Path(path)
    write_workbook(graph, path)
    return path


# ------------------------------------------------------------------------------------------------ HTML
def _templates() -> Path:
    here = Path(__file__).resolve().parent.parent
    for cand in (here / "_templates", here.parent / "templates"):
        if (cand / TEMPLATE).is_file():
            return cand
    raise ThermographError(f"the diagnosis template {TEMPLATE} is missing from this installation")


def _env() -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(_templates())),
                             autoescape=jinja2.select_autoescape(["html", "j2"], default=True),
                             undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True)

    def num(v, digits=3):
        if v is None or (isinstance(v, float) and not math.isfinite(v)):
            return "—"
        if isinstance(v, (int, np.integer)):
            return str(int(v))
        return f"{v:.{digits}g}"
    env.filters["num"] = num

    def fixed(v, unit):
        """A column of one unit in fixed decimals (RMSE 9.00 K, not '9' beside '8.54')."""
        if v is None or (isinstance(v, float) and not math.isfinite(v)):
            return "—"
        places = _DECIMALS.get(unit, 3)
        text = f"{v:.{places}f}"
        return text if float(text) != 0 else f"{0:.{places}f}"  # no "-0.00"
    env.filters["fixed"] = fixed
    return env


#: Decimals of a column by its unit (K to 0.01 K, fuel to 0.0001 g/s ...; "ratio": RMSE over noise).
_DECIMALS = {"K": 2, "degC": 2, "kPa": 2, "g/s": 4, "W": 1, "s": 0, "ratio": 2}


def _heat_colour(v) -> str:
    """Background of an error-map cell: white at 1x the noise, red from 3x."""
    if v is None:
        return "#ffffff"
    x = max(0.0, min(1.0, (float(v) - 1.0) / 2.0))
    g = int(255 - 150 * x)
    return f"#ff{g:02x}{g:02x}"


def _figures(cmp: Comparison, after_cmp=None) -> list[dict]:
    figs = []
    bands = [tuple(p) for p in cmp.setup.phases] if len(cmp.setup.phases) > 1 else []
    grid = cmp.setup.grid
    for s in cmp.signals:
        t, y = cmp.measurements.valid(s)
        off = KELVIN if s.startswith("T:") else 0.0
        unit = "degC" if s.startswith("T:") else cmp.units.get(s, "")
        model = cmp.result.observables[s]
        series = [("measured", t, y - off, "dots"), ("model", grid, model - off, "line")]
        if after_cmp is not None and s in after_cmp.result.observables:
            series.append(("model after --apply", grid, after_cmp.result.observables[s] - off, "dash"))
        # shown as model - measured, the sign of the errors table's bias (the fits work on measured - model)
        tr, r = cmp.residual_at_samples(s)
        res = [("model - measured", tr, -r, "dots")]
        if after_cmp is not None:
            ta, ra = after_cmp.residual_at_samples(s)
            res.append(("after --apply", ta, -ra, "dots"))
        figs.append({"signal": s,
                     "values": Markup(svg.lines(series, "time [s]", f"{s} [{unit}]", bands=bands)),
                     "residual": Markup(svg.lines(res, "time [s]", f"residual [{cmp.units.get(s, '')}]",
                                                  bands=bands))})
    return figs


def _trend_figures(trends) -> list[dict]:
    out = []
    for s, tr in trends.items():
        best = tr["best"]
        row = tr["drivers"][best]
        out.append({"signal": s, "driver": best, "eta2": row["eta2"],
                     "svg": Markup(svg.lines([("bin mean of model - measured", row["centres"],
                                              [-m for m in row["means"]], "line")],
                                             best, f"{s} residual", width=360, height=200))})
    return out


def write_html(path, doc: dict, cmp: Comparison, title: str, diagnosis=None, after_cmp=None) -> Path:
    """The comparison or diagnosis page (``diagnosis`` None: only the comparison sections)."""
    emap = None
    if diagnosis is not None:
        emap = diagnosis.localisation["error_map"]
        emap = {"columns": emap["columns"],
                "rows": [{"signal": r["signal"], "cells": [{"v": v, "bg": _heat_colour(v)} for v in r["cells"]]}
                         for r in emap["rows"]]}
    ctx = {"title": title, "doc": doc, "figures": _figures(cmp, after_cmp), "error_map": emap,
           "trends": _trend_figures(diagnosis.localisation["trends"]) if diagnosis is not None else [],
           "diagnosis": diagnosis is not None}
    text = _env().get_template(TEMPLATE).render(**ctx)
    return atomic_write(path, text)


__all__ = ["comparison_document", "diagnosis_document", "applied_document", "write_json", "write_html",
           "write_patched_workbook", "atomic_write"]
