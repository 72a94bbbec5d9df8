"""The Excel audit workbook of a run, rendered from the template ``templates/audit_template.xlsx``.

Sheets of the default template: Summary, EnergyAudit, FrictionDistribution,
Timeseries, Equations, Parameters, with native charts listed in its
``_charts`` sheet. The layout lives in the template (see
:mod:`thermograph.report.xltemplate` for its conventions); this module only
builds the context, from ``summary.json``'s numbers (the same rows as the
HTML report, :mod:`thermograph.report.tables`) and the run's time series.

Text from the workbook (names, descriptions) is written as text cells: a
name starting with ``=`` never becomes a formula.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from thermograph.report import tables
from thermograph.report.plots import GROUP_COLOURS, palette
from thermograph.report.xltemplate import render_workbook

TEMPLATE = "audit_template.xlsx"
#: Time-series columns the workbook carries by prefix (all of them are in ``timeseries.csv``).
TIMESERIES_PREFIXES = ("T:", "FMEP:", "P:")
#: Most rows of the workbook's time series: a longer run keeps every k-th sample and the last
#: (``timeseries.csv`` keeps every sample); a 4 h run at 1 Hz wrote 17 MB and took a minute.
MAX_TIMESERIES_ROWS = 4000


def template_path(name: str = TEMPLATE) -> Path:
    from thermograph.report.html import templates_dir
    return templates_dir() / name


def _header(col: str, units: dict) -> str:
    """A time-series column name with its unit in brackets (``T:coolant [degC]``)."""
    if col == "time_s":
        return "time [s]"
    return f"{col} [{units[col]}]" if units.get(col) else col


def timeseries_table(result, prefixes=TIMESERIES_PREFIXES) -> dict:
    """Headers (with units) and rows of the time series for the workbook: time, inputs, signals and the
    columns whose names start with ``prefixes``; heat flows of single links stay in ``timeseries.csv``."""
    frame = result.frame()
    cols = [c for c in frame.columns if c == "time_s" or c.startswith(prefixes) or ":" not in c]
    data = frame[cols].to_numpy(dtype=float)
    step = -(-len(data) // MAX_TIMESERIES_ROWS) if len(data) > MAX_TIMESERIES_ROWS else 1
    keep = np.unique(np.r_[np.arange(0, len(data), step), len(data) - 1]) if len(data) else np.arange(0)
    rows = [[None if not np.isfinite(x) else float(x) for x in r] for r in data[keep]]
    units = result.units()
    return {"columns": cols, "headers": [_header(c, units) for c in cols], "rows": rows, "every": step,
            "csv_columns": len(frame.columns), "samples": len(data)}


def _audit_rows(s) -> list[dict]:
    """Every audit number in one long table (section, group, kind, term, kJ, share, key) for pivoting."""
    out = [{"section": "engine", "group": "", "kind": "energy", "term": r["label"], "share": None, **r}
           for r in tables.energy_rows(s)]
    out += [{"section": "closure", "group": "", "kind": "throughput" if r["label"].startswith("throughput") else "closure",
             "term": r["label"], "share": None, **r} for r in tables.closure_rows(s)]
    for r in tables.fuel_rows(s):
        out.append({"section": "fuel use", "group": "", "kind": "fuel", "term": r["quantity"],
                    "share": r["percent"]["value"], **r["kJ"]})
    out += [{"section": "node group", "share": None, **r} for r in tables.group_rows(s)]
    oil = s.get("oil_heat_sources") or {}
    out += [{"section": "oil", "group": oil.get("group", ""), "kind": "oil heat", "share": None, **r}
            for r in tables.oil_rows(s)]
    for r in tables.film_rows(s):
        share = r["share"]["value"] if r.get("share") else None
        out.append({"section": "bearing films", "group": "", "kind": "film heat", **r, "share": share})
    return out


def _run_format(row) -> str:
    """``sci`` (a closure), ``one`` (kJ, g: 0.0), ``three`` (a time in s: 0.000) or ``general`` (counts, text),
    the formats of the Summary sheet's run rows; the cell keeps the exact value of ``summary.json``."""
    key, label = row.get("key") or "", row.get("label", "")
    if not isinstance(row.get("value"), float):
        return "general"
    if key.endswith(("closure_relative", "closure_kJ")):
        return "sci"
    if row.get("unit") in ("g", "kJ") or "[kJ]" in label:
        return "one"
    if "[s]" in label or row.get("unit") == "s":
        return "three"
    return "general"


def workbook_context(result, summary: dict, equations: list[dict] | None = None) -> dict:
    """The names a template can use (see the default template for examples).

    ``s`` (the summary), ``run``, ``energy``, ``closure``, ``fuel``, ``audit`` (every audit number,
    long format), ``group_balance``, ``friction_groups``, ``friction_totals``, ``friction_terms``,
    ``temperatures``, ``warm_up`` (``node``, ``start``, ``peak``, ``reached``: a list of times [s]) and
    ``warm_up_headers``, ``oil``, ``film``, ``timeseries`` (``headers``, ``rows``, ``columns``),
    ``key_temperature_headers``, ``fmep_group_headers``, ``equations`` (one row per term),
    ``parameters``, ``notes``. Number cells are dicts with ``value``, ``unit``, ``key``, ``text``.
    """
    from thermograph.simulate.balances import node_terms
    from thermograph.report.equations import node_equations
    s = summary
    if equations is None:
        equations = node_equations(result, node_terms(result))
    ts = timeseries_table(result)
    header_of = dict(zip(ts["columns"], ts["headers"]))
    eq_rows, params = [], {}
    for doc in equations:
        for t in doc["terms"]:
            eq_rows.append({"node": doc["node"], "kind": doc["kind"], "group": doc["group"], "term": t["term"],
                            "expression": t["text"], "energy_kJ": t["energy_kJ"]})
        for d in doc.get("defined", ()):
            eq_rows.append({"node": doc["node"], "kind": doc["kind"], "group": doc["group"],
                            "term": f"where {d['name']} [{d['unit']}] =" if d["unit"] else f"where {d['name']} =",
                            "expression": d["text"] or d["note"], "energy_kJ": None})
        if doc["closed_form_text"]:
            eq_rows.append({"node": doc["node"], "kind": doc["kind"], "group": doc["group"],
                            "term": f"closed form: T_{doc['node']} =", "expression": doc["closed_form_text"],
                            "energy_kJ": None})
        for p in doc["parameters"]:
            params[p["name"]] = p
    groups = tables.friction_group_rows(s)
    run = [{"label": r["label"], "value": r.get("value") if r.get("key") else r.get("text"),
            "unit": r.get("unit", ""), "key": r.get("key", "")} for r in tables.run_rows(s)]
    run += [{"label": r["label"], "value": r["value"], "unit": "", "key": r["key"]} for r in tables.closure_rows(s)]
    if s.get("fuel_g") is not None:  # the HTML page has it beside the energies
        run.append({"label": "fuel mass", "value": s["fuel_g"], "unit": "g", "key": "/fuel_g"})
    for r in run:  # the number format of each row (the template has a row per format): as the HTML page shows it
        r["format"] = _run_format(r)
    return {
        "s": s,
        "run": run,
        "energy": tables.energy_rows(s),
        "closure": tables.closure_rows(s),
        "fuel": tables.fuel_rows(s),
        "audit": _audit_rows(s),
        "group_balance": tables.group_balance_rows(s),
        "friction_groups": [r for r in groups if r["group"] not in ("rubbing", "total")],
        "friction_totals": [r for r in groups if r["group"] in ("rubbing", "total")],
        "friction_terms": tables.friction_rows(s),
        "temperatures": tables.temperature_rows(s, result.model.graph),
        "warm_up": [{"node": r["node"], "start": r["start"]["value"], "peak": r["peak"]["value"],
                     "reached": [c["value"] for c in r["cells"]]} for r in tables.warm_up_rows(s)],
        "warm_up_headers": tables.warm_up_headers(s),
        "oil": tables.oil_rows(s),
        "film": tables.film_rows(s),
        "timeseries": ts,
        "key_temperature_headers": [header_of[f"T:{n}"] for n in s.get("key_nodes", []) if f"T:{n}" in header_of],
        "fmep_group_headers": [header_of[f"FMEP:{g}"] for g in (*s.get("friction", {}).get("groups", {}), "total")
                               if f"FMEP:{g}" in header_of],
        # the HTML page's colours for the same series, in the same order
        "key_temperature_colours": list(palette([n for n in s.get("key_nodes", [])
                                                 if f"T:{n}" in header_of]).values()),
        "fmep_group_colours": [GROUP_COLOURS.get(g, "#7f7f7f") for g in (*s.get("friction", {}).get("groups", {}),
                                                                           "total") if f"FMEP:{g}" in header_of],
        "equations": eq_rows,
        "parameters": sorted(params.values(), key=lambda p: p["name"]),
        "notes": list(s.get("notes", [])) + _timeseries_notes(ts),
    }


def _timeseries_notes(ts) -> list[str]:
    """What the Timeseries sheet leaves out of ``timeseries.csv``."""
    notes = [f"The Timeseries sheet has {len(ts['columns'])} of the {ts['csv_columns']} columns of "
             "timeseries.csv: time, inputs, signals, temperatures, friction and friction power (the heat flow of "
             "every link and stream is only in the CSV)."]
    if ts["every"] > 1:
        nth = {2: "2nd", 3: "3rd"}.get(ts["every"], f"{ts['every']}th")
        notes.append(f"The Timeseries sheet keeps every {nth} output sample and the last "
                     f"({len(ts['rows'])} rows of {ts['samples']}); timeseries.csv has them all.")
    return notes


def write_audit(path, result, summary: dict, template=None, equations=None) -> Path:
    """Write ``audit.xlsx`` for a run from ``template`` (default: the shipped audit template)."""
    render_workbook(template or template_path(), workbook_context(result, summary, equations), path)
    return Path(path)
