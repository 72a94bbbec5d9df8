"""The report's tables as rows of numbers that point back into ``summary.json``.

Every number cell carries ``key``, the JSON pointer (RFC 6901) of its value in
the summary document, so the HTML page (``data-key`` attributes), the Excel
workbook (a ``key`` column) and ``summary.json`` can be checked to hold the
same numbers. Both renderers use these rows; neither computes a number.
"""

from __future__ import annotations

import math

_FORMATS = {"kJ": "{:.1f}", "%": "{:.1f}", "degC": "{:.1f}", "kPa": "{:.2f}", "g": "{:.1f}", "s": "{:.1f}",
            "W": "{:.0f}", "K": "{:.2f}"}
#: The fixed format of each unit's numbers, for other pages that show them (the comparison's differences).
UNIT_FORMATS = _FORMATS


def no_negative_zero(text: str) -> str:
    """``-0.00`` as ``0.00``: a number rounded to zero in fixed decimals is no negative quantity."""
    return text[1:] if text.startswith("-") and float(text) == 0 else text


def pointer(*parts) -> str:
    """JSON pointer of a path (``~`` and ``/`` in names escaped as RFC 6901 asks)."""
    return "".join("/" + str(p).replace("~", "~0").replace("/", "~1") for p in parts)


def resolve(doc, ptr: str):
    """The value at a JSON pointer in ``doc`` (KeyError if absent)."""
    cur = doc
    for raw in ptr.split("/")[1:]:
        part = raw.replace("~1", "/").replace("~0", "~")
        cur = cur[int(part)] if isinstance(cur, list) else cur[part]
    return cur


def fmt(value, unit: str = "") -> str:
    """The text a report shows for a number of ``unit`` (— for absent, 3 significant digits if tiny)."""
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, str):
        return value
    if isinstance(value, int):
        return str(value)
    v = float(value)
    if not math.isfinite(v):
        return str(v)
    if unit in ("", "1", "relative"):
        return f"{v:.3g}" if abs(v) >= 1e-3 or v == 0 else f"{v:.2e}"
    text = _FORMATS.get(unit, "{:.4g}").format(v)
    if v != 0 and float(text) == 0:  # a closure of 1e-11 kJ is not zero: show it
        return f"{v:.2e}"
    return text


def num(summary, unit, *path) -> dict:
    """A number cell: its value, unit, JSON pointer and display text."""
    key = pointer(*path)
    try:
        v = resolve(summary, key)
    except (KeyError, IndexError, TypeError):
        v = None
    return {"value": v, "unit": unit, "key": key, "text": fmt(v, unit)}


def result_rows(s) -> list[dict]:
    """The run's results, for the top of the page: fuel [g], friction work [kJ] (total and rubbing), FMEP at the
    last sample [kPa] (total and rubbing), when the first two key nodes (the coolant and the sump oil on the shipped
    engines, as ``run`` prints them) reach 90 degC [s], and the energy closure.

    A number cell carries its JSON pointer; a milestone reached at the start or never is text instead (0.0 s is
    not a warm-up time, and an absent one is no number)."""
    rows = []
    if s.get("fuel_g") is not None:
        rows.append({"label": "fuel [g]", **num(s, "g", "fuel_g")})
    fk = s.get("friction_kJ", {})
    for grp, label in (("total", "friction work [kJ]"), ("rubbing", "rubbing friction work (no pumps) [kJ]")):
        if grp in fk:
            rows.append({"label": label, **num(s, "kJ", "friction_kJ", grp)})
    fm = s.get("final", {}).get("FMEP_kPa", {})
    for grp, label in (("total", "total FMEP at the end [kPa]"), ("rubbing", "rubbing FMEP at the end [kPa]")):
        if grp in fm:
            rows.append({"label": label, **num(s, "kPa", "final", "FMEP_kPa", grp)})
    nodes = (s.get("warm_up") or {}).get("nodes", {})
    for n in list(nodes)[:2]:
        reached = nodes[n]["reached_s"]
        if "90" not in reached:
            continue
        t = reached["90"]
        label = f"{n} reaches 90 degC [s]"
        if t is None:
            rows.append({"label": label, "text": "not in the run"})
        elif t == 0:
            rows.append({"label": label, "text": "at the start"})
        else:
            rows.append({"label": label, **num(s, "s", "warm_up", "nodes", n, "reached_s", "90")})
    rows.append({"label": "energy closure (relative to the throughput)",
                 **num(s, "relative", "energy", "closure_relative")})
    return rows


def _cycle_text(cycle) -> str:
    """The cycle as the run names it, a fixed point spelled out: ``fixed:2000:30:1200 (2000 rev/min, 30 N m,
    1200 s)``."""
    if not cycle:
        return "—"
    parts = str(cycle).split(":")
    if parts[0] == "fixed" and len(parts) == 4:
        try:
            rpm, nm, seconds = (float(p) for p in parts[1:])
        except ValueError:
            return str(cycle)
        return f"{cycle} ({rpm:g} rev/min, {nm:g} N m, {seconds:g} s)"
    return str(cycle)


def run_rows(s) -> list[dict]:
    """Run summary: engine, cycle, start, duration, model size, solver statistics."""
    rows = [("engine", {"text": s.get("engine", ""), "value": s.get("engine", "")}),
            ("cycle", {"text": _cycle_text(s.get("cycle")), "value": s.get("cycle")}),
            ("start", {"text": s.get("start", "—"), "value": s.get("start")}),
            ("duration [s]", num(s, "s", "duration_s"))]
    if s.get("fuel_cut_s"):
        rows.append(("time with the fuel cut off [s]", num(s, "s", "fuel_cut_s")))
    c = s.get("compile", {})
    rows += [("states / algebraic nodes / energy integrals",
              {"text": f"{c.get('states')} / {c.get('algebraic')} / {c.get('energy_integrals')}", "value": None}),
             ("model loaded from the cache in [s]" if c.get("cached") else "model compiled in [s]",
              num(s, "", "compile", "seconds"))]
    sv = s.get("solver", {})
    rows += [("solver", {"text": f"{sv.get('method')} (rtol {sv.get('rtol')}, atol {sv.get('atol')})",
                         "value": sv.get("method")}),
             ("steps (rejected)", {"text": f"{sv.get('nsteps')} ({sv.get('nreject')})", "value": sv.get("nsteps")}),
             ("right-hand side evaluations", num(s, "", "solver", "nfev")),
             ("Jacobian evaluations", num(s, "", "solver", "njev")),
             ("iteration matrices factorised", num(s, "", "solver", "nlu")),
             ("integration segments", num(s, "", "solver", "segments")),
             ("solver wall time [s]", num(s, "", "solver", "wall_s"))]
    return [{"label": k, **v} for k, v in rows]


def energy_rows(s) -> list[dict]:
    """Engine-level cycle energies [kJ] (fuel, brake, friction, pumping, coolant, exhaust, ambient, storage)."""
    labels = {"fuel": "fuel energy", "brake": "brake work", "friction": "friction work",
              "pumping": "pumping work", "coolant": "heat into the coolant", "exhaust": "exhaust energy",
              "ambient": "heat to the ambient", "storage": "heat stored in the engine"}
    rows = [{"quantity": k, "label": lab, **num(s, "kJ", "energy", k)} for k, lab in labels.items()]
    # overrun or a motored test only: brake work is then negative in part
    extra = {"motoring": "work the wheels put into the motored engine",
             "vehicle_brakes": "braking beyond the motored engine's drag (vehicle brakes)"}
    return rows + [{"quantity": k, "label": lab, **num(s, "kJ", "energy", k)} for k, lab in extra.items()
                   if s["energy"].get(k)]


def closure_rows(s) -> list[dict]:
    return [{"label": "closure relative to the throughput", **num(s, "relative", "energy", "closure_relative")},
            {"label": "closure [kJ]", **num(s, "kJ", "energy", "closure_kJ")},
            {"label": "throughput [kJ]", **num(s, "kJ", "energy", "throughput_kJ")}]


def fuel_rows(s) -> list[dict]:
    """Fuel utilisation (Figure 6.10): kJ and % of the fuel energy; empty without fuel."""
    fu = s.get("fuel_utilisation")
    if not fu:
        return []
    return [{"quantity": k, "kJ": num(s, "kJ", "fuel_utilisation", "kJ", k),
             "percent": num(s, "%", "fuel_utilisation", "percent", k)} for k in fu["kJ"]]


#: Labels of the fuel energy's destinations (summary ``fuel_utilisation.destinations_kJ``).
DESTINATIONS = {"brake": "brake work delivered", "exhaust": "exhaust energy",
                "ambient": "heat to the ambient (the coolant's through the radiator included)",
                "storage": "heat stored in the engine", "unburnt": "unburnt fuel (1 - eta_c)",
                "outside": "work leaving the model (friction heating no node: the fuel pump)",
                "from_boundaries": "less the heat from boundaries outside the ambient (an exhaust heat exchanger)"}


def fuel_destination_rows(s) -> list[dict]:
    """Where the fuel energy went [kJ, % of the fuel (and motoring)], then their sum and what they miss; empty
    without the destinations."""
    fu = s.get("fuel_utilisation") or {}
    if "destinations_kJ" not in fu:
        return []
    rows = [{"quantity": DESTINATIONS.get(k, k), **num(s, "kJ", "fuel_utilisation", "destinations_kJ", k)}
            for k in fu["destinations_kJ"]]
    rows.append({"quantity": "sum", "sum": True, **num(s, "kJ", "fuel_utilisation", "destinations_sum_kJ")})
    rows.append({"quantity": "rest (sampled signals against the exact integrals)", "sum": True,
                 **num(s, "kJ", "fuel_utilisation", "rest_kJ")})
    return rows


def group_rows(s) -> list[dict]:
    """Long-format audit of each node group: one row per term (source, friction, exchange, storage, closure)."""
    out = []
    for name, grp in s.get("groups", {}).items():
        for kind, field in (("source", "sources"), ("friction", "friction"), ("exchange", "exchange")):
            for term in grp[field]:
                out.append({"group": name, "kind": kind, "term": term if kind != "exchange" else f"with {term}",
                            **num(s, "kJ", "groups", name, field, term)})
        out.append({"group": name, "kind": "total in", "term": "sum of the above", **num(s, "kJ", "groups", name, "in")})
        out.append({"group": name, "kind": "storage", "term": "stored (sum of C dT)",
                    **num(s, "kJ", "groups", name, "storage")})
        out.append({"group": name, "kind": "closure", "term": "in - stored", **num(s, "kJ", "groups", name, "closure")})
    return out


def group_balance_rows(s) -> list[dict]:
    """One row per node group: sources, friction, heat in from / out to other groups, storage, closure [kJ]."""
    out = []
    for name, grp in s.get("groups", {}).items():
        row = {"group": name, "nodes": ", ".join(grp["nodes"]), "exact": grp["exact"]}
        for field in ("sources_total", "friction_total", "exchange_in", "exchange_out", "in", "storage", "closure"):
            row[field] = num(s, "kJ", "groups", name, field)
        out.append(row)
    return out


def friction_rows(s) -> list[dict]:
    """Friction by term: group, FMEP at the last sample and work over the cycle, with shares."""
    out = []
    for name, v in s.get("friction", {}).get("terms", {}).items():
        p = ("friction", "terms", name)
        nodes = v.get("viscosity_nodes") or ([v["viscosity_node"]] if v.get("viscosity_node") else [])
        out.append({"term": name, "group": v["group"], "viscosity_node": ", ".join(nodes) or None,
                    "regime": v.get("regime", ""), "description": v.get("description", ""),
                    "fmep": num(s, "kPa", *p, "final_FMEP_kPa"), "fmep_share": num(s, "%", *p, "final_share_percent"),
                    "work": num(s, "kJ", *p, "work_kJ"), "work_share": num(s, "%", *p, "work_share_percent")})
    return out


def friction_group_rows(s) -> list[dict]:
    """Friction by group: final FMEP [kPa] and cycle work [kJ] with shares of the total (rubbing, total after)."""
    out = []
    for grp in s.get("friction", {}).get("groups", {}):
        p = ("friction", "groups", grp)
        out.append({"group": grp, "fmep": num(s, "kPa", *p, "final_FMEP_kPa"),
                    "fmep_share": num(s, "%", *p, "final_share_percent"),
                    "work": num(s, "kJ", *p, "work_kJ"), "work_share": num(s, "%", *p, "work_share_percent")})
    for grp in ("rubbing", "total"):
        if grp in s.get("friction_kJ", {}):
            out.append({"group": grp, "fmep": num(s, "kPa", "final", "FMEP_kPa", grp), "fmep_share": None,
                        "work": num(s, "kJ", "friction_kJ", grp), "work_share": None})
    return out


def temperature_rows(s, graph=None) -> list[dict]:
    """Final temperature of every node [degC], key nodes first, with kind and group."""
    T = s.get("final", {}).get("T_degC", {})
    key = [n for n in s.get("key_nodes", []) if n in T]
    order = key + [n for n in T if n not in key]
    out = []
    for n in order:
        node = graph.nodes.get(n) if graph is not None else None
        out.append({"node": n, "key_node": n in key, "kind": node.kind if node else "",
                    "group": node.group if node else "", **num(s, "degC", "final", "T_degC", n)})
    return out


def warm_up_rows(s) -> list[dict]:
    """Per key node: start and peak temperature, and the time it first reaches each warm-up milestone [s]
    (0.0: at or above it at the start; absent: not reached)."""
    w = s.get("warm_up") or {}
    rows = []
    for n, doc in w.get("nodes", {}).items():
        cells = [num(s, "s", "warm_up", "nodes", n, "reached_s", level) for level in doc["reached_s"]]
        rows.append({"node": n, "start": num(s, "degC", "warm_up", "nodes", n, "start_degC"),
                     "peak": num(s, "degC", "warm_up", "nodes", n, "peak_degC"), "cells": cells})
    return rows


def warm_up_headers(s) -> list[str]:
    """Column headers of :func:`warm_up_rows`' milestones."""
    return [f"{x:g} degC [s]" for x in (s.get("warm_up") or {}).get("thresholds_degC", [])]


def oil_rows(s) -> list[dict]:
    oil = s.get("oil_heat_sources")
    if not oil:
        return []
    rows = [{"term": k, **num(s, "kJ", "oil_heat_sources", "terms", k)} for k in oil["terms"]]
    rows.append({"term": "net heat into the oil", **num(s, "kJ", "oil_heat_sources", "in")})
    rows.append({"term": "stored in the oil", **num(s, "kJ", "oil_heat_sources", "storage")})
    return rows


def film_rows(s) -> list[dict]:
    film = s.get("film_heat")
    if not film:
        return []
    rows = [{"term": "friction heat generated in the films", **num(s, "kJ", "film_heat", "generated"),
             "share": None}]
    for k in film.get("generated_by", {}):  # more than the main bearings' row when other terms heat the films
        rows.append({"term": f"of which {k}", **num(s, "kJ", "film_heat", "generated_by", k), "share": None})
    for k in film["destinations"]:
        rows.append({"term": k, **num(s, "kJ", "film_heat", "destinations", k),
                     "share": num(s, "%", "film_heat", "destinations_percent", k)})
    return rows
