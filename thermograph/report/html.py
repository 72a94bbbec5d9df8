"""The HTML report of a run, from the Jinja template ``templates/report.html.j2`` (autoescaped).

Self-contained: plots are inline SVG, equations MathML, styles inline; the
page loads nothing (its Content-Security-Policy forbids it) and runs no
script. Every name that comes from a workbook is escaped by Jinja's
autoescaping; only the SVG and MathML this package generates are inserted as
markup, and their generators escape the text they contain.
"""

from __future__ import annotations

import copy

from pathlib import Path

import jinja2
import numpy as np
from markupsafe import Markup

from thermograph.report import tables
from thermograph.simulate.balances import group_of, node_terms
from thermograph.report.files import atomic_write_text
from thermograph.simulate.heat_paths import CARRIED_BY_OIL, film_heat_destinations, oil_heat_sources

KELVIN = 273.15


def templates_dir() -> Path:
    """The report templates: shipped inside the wheel, or the repository's top-level ``templates/``."""
    here = Path(__file__).resolve().parent.parent
    for cand in (here / "_templates", here.parent / "templates"):
        if cand.is_dir():
            return cand
    raise FileNotFoundError("thermograph's report templates are missing from this installation")


def environment() -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(templates_dir())),
                             autoescape=jinja2.select_autoescape(["html", "j2"], default=True),
                             undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True)
    env.filters["fmt"] = tables.fmt
    return env


#: A run longer than twice this also gets its key temperatures over the first this many seconds. [s]
WARM_UP_ZOOM_S = 1800.0


def _figures(result, summary: dict, terms) -> dict[str, Markup]:
    from thermograph.report import plots
    from thermograph.report.graph_drawing import draw_graph
    g = result.model.graph
    t = result.time
    obs = result.observables
    phases = summary.get("phases", ())
    phases = phases if len(phases) > 1 else ()  # one phase over the whole run (a fixed point) marks nothing
    figs: dict[str, str] = {}
    e = summary["energy"]
    if summary.get("fuel_utilisation"):
        fu = summary["fuel_utilisation"]
        figs["fuel"] = plots.bars(fu["kJ"], "energy over the cycle [kJ]", percent_of=fu.get("in_kJ", fu["fuel_kJ"]))
    else:
        vals = {k: e[k] for k in ("brake", "friction", "pumping", "coolant", "exhaust", "ambient", "storage")
                if e.get(k) is not None}
        figs["fuel"] = plots.bars(vals, "energy over the cycle [kJ]")
    if summary.get("groups"):
        by_term = summary.get("friction", {}).get("terms", {})
        figs["groups"] = plots.stacked_balance(summary["groups"],
                                               friction_groups={k: v["group"] for k, v in by_term.items()})
    fr = summary.get("friction", {})
    if fr.get("groups"):
        figs["friction_split"] = plots.donuts(
            {"FMEP at the last sample": ({k: v["final_FMEP_kPa"] for k, v in fr["groups"].items()}, "kPa"),
             "friction work over the run": ({k: v["work_kJ"] for k, v in fr["groups"].items()}, "kJ")},
            plots.GROUP_COLOURS)
        figs["friction_terms"] = plots.donuts(
            {"by term, last sample": ({k: v["final_FMEP_kPa"] for k, v in fr["terms"].items()}, "kPa"),
             "by term, over the run": ({k: v["work_kJ"] for k, v in fr["terms"].items()}, "kJ")})
        fmep = {k: obs[f"FMEP:{k}"] for k in (*fr["groups"], "total") if f"FMEP:{k}" in obs}
        speed = result.U[result.model.inputs.index("N")] if "N" in result.model.inputs else None
        figs["friction_time"] = plots.friction_against_time(t, fmep, speed, phases)
    key = summary.get("key_nodes", [])
    if key:
        figs["key_temperatures"] = plots.time_lines(t, {n: obs[f"T:{n}"] - KELVIN for n in key},
                                                    "temperature [degC]", phases=phases)
        if len(t) and t[-1] > WARM_UP_ZOOM_S * 2:  # a long run squeezes the warm-up into the first few per cent
            first = t <= WARM_UP_ZOOM_S
            figs["key_temperatures_start"] = plots.time_lines(
                t[first], {n: obs[f"T:{n}"][first] - KELVIN for n in key}, "temperature [degC]",
                title=f"the first {WARM_UP_ZOOM_S / 60:.0f} minutes")
    groups: dict[str, list[str]] = {}
    for n in g.nodes.values():
        groups.setdefault(group_of(n), []).append(n.name)
    figs["all_temperatures"] = plots.temperatures_by_group(
        t, {n: obs[f"T:{n}"] - KELVIN for n in g.nodes}, groups, phases)
    oil = oil_heat_sources(result, terms)
    if oil:
        series = dict(oil["series"])
        series["net (stored)"] = np.sum(list(oil["series"].values()), axis=0)
        colours = plots.named_colours(list(series))  # by what each line is, the same on every engine's page
        colours["net (stored)"] = "#222222"
        figs["oil"] = plots.time_lines(t, series, "cumulative heat into the oil [kJ]", phases=phases,
                                       colours=colours, styles={"net (stored)": "--"}, emphasis=("net (stored)",))
    film = film_heat_destinations(result, terms)
    if film:
        p = film["power"]
        series = {"friction heat generated" if k == "generated" else k: v for k, v in p.items()}
        colours = plots.palette(list(series)[1:])
        colours["friction heat generated"] = "#222222"
        figs["film"] = plots.time_lines(t, series, "heat flow [W]", phases=phases, colours=colours,
                                        styles={CARRIED_BY_OIL: "--"}, emphasis=("friction heat generated",))
    figs["graph"] = draw_graph(g)
    return {k: Markup(v) for k, v in figs.items()}  # generated SVG: matplotlib escapes the text in it


def context(result, summary: dict, figures: bool = True, terms=None, equations=None) -> dict:
    """Everything the template needs: the summary, its tables, figures and the equations (``terms`` and
    ``equations`` as :func:`run_documents` gives them, when the audit workbook is written from the same)."""
    from thermograph.report.equations import node_equations
    g = result.model.graph
    terms = node_terms(result) if terms is None else terms
    s = summary
    eqs = node_equations(result, terms) if equations is None else copy.deepcopy(equations)
    for doc in eqs:
        for key in ("lhs_mathml", "closed_form_mathml"):
            doc[key] = Markup(doc[key]) if doc[key] else None  # generated MathML: the printer escapes text
        for row in (*doc["terms"], *doc["defined"]):
            row["mathml"] = Markup(row["mathml"]) if row["mathml"] else None
    return {
        "s": s,
        "result_rows": tables.result_rows(s),
        "run_rows": tables.run_rows(s),
        "closure_rows": tables.closure_rows(s),
        "energy_rows": tables.energy_rows(s),
        "fuel_rows": tables.fuel_rows(s),
        "fuel_destination_rows": tables.fuel_destination_rows(s),
        "fuel_mass": tables.num(s, "g", "fuel_g"),
        "group_rows": tables.group_rows(s),
        "group_balance_rows": tables.group_balance_rows(s),
        "friction_rows": tables.friction_rows(s),
        "friction_group_rows": tables.friction_group_rows(s),
        "temperature_rows": tables.temperature_rows(s, g),
        "warm_up_rows": tables.warm_up_rows(s),
        "warm_up_headers": tables.warm_up_headers(s),
        "oil_rows": tables.oil_rows(s),
        "film_rows": tables.film_rows(s),
        "figures": _figures(result, s, terms) if figures else {},
        "equations": eqs,
        "nodes": [{"name": n.name, "kind": n.kind, "group": n.group, "description": n.description}
                  for n in g.nodes.values()],
        "links": [{"name": lk.name, "kind": lk.kind, "a": lk.a, "b": lk.b, "description": lk.description}
                  for lk in g.links.values()]
        + [{"name": f.name, "kind": "flow", "a": f.a, "b": f.b, "description": f.description}
           for f in g.flows.values()],
        "description": g.metadata.get("description", ""),
    }


def run_documents(result) -> tuple[list, list[dict]]:
    """(balance terms, node equations) of a run: what the page and the audit workbook both show, computed once
    (3 s on the VIPER, most of it the MathML of every balance)."""
    from thermograph.report.equations import node_equations
    terms = node_terms(result)
    return terms, node_equations(result, terms)


def render_run(result, summary: dict, figures: bool = True, documents=None) -> str:
    """The report page of a run as HTML text (``documents``: :func:`run_documents`, if already made)."""
    terms, eqs = documents if documents is not None else (None, None)
    return environment().get_template("report.html.j2").render(**context(result, summary, figures, terms, eqs))


def write_run_report(path, result, summary: dict, documents=None) -> Path:
    """Write ``report.html`` for a run (atomically)."""
    return atomic_write_text(path, render_run(result, summary, documents=documents))
