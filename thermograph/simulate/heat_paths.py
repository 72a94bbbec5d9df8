"""Where the oil gets its heat from, and where the heat of the bearing films goes.

``oil_heat_sources`` is the thesis's Figure 5.10 (cumulative heat to the oil
from each source over the aNEDC, Section 5.6): the terms of the oil group's
balance, friction dissipation by friction group, heat sources by name, and heat
exchanged with each other node group (the structure, the coolant through an
oil cooler, the ambient).

``film_heat_destinations`` is Figure 5.12 (heat dissipated in the main
bearings and where it goes, Eq. 5.16-5.17): for the film nodes together, the
friction heat generated in them and its destinations, heat conducted to each
neighbouring node group (shell, journal) and heat carried away by the oil
(``m c_p (T_o - T_i)``). A film has no heat capacity, so generation equals the
sum of destinations at every instant; the oil's share is computed as that
difference of exact integrals (:func:`~thermograph.simulate.balances.algebraic_flow_energy`).
"""

from __future__ import annotations

import numpy as np

from thermograph.simulate.balances import Term, algebraic_flow_energy, cumulative, group_of

#: Label of heat carried out of the films by their oil flow.
CARRIED_BY_OIL = "net heat carried away by the oil"


def oil_group(graph) -> str | None:
    """The node group reported as the oil: ``metadata['report']['oil_group']``, else ``oil`` if present."""
    cfg = graph.metadata.get("report", {}) if isinstance(graph.metadata.get("report"), dict) else {}
    groups = {n.group for n in graph.nodes.values() if n.kind != "boundary"}
    name = cfg.get("oil_group", "oil")
    return name if name in groups else None


def oil_heat_sources(result, terms: list[Term]) -> dict | None:
    """Heat into the oil group by source over the run (Figure 5.10), or None without an oil group.

    Returns
    -------
    dict
        ``{"group": name, "terms": {label: kJ}, "in": kJ, "storage": kJ, "exact": bool}`` and, not for
        JSON, ``"series": {label: cumulative kJ over time}``.
    """
    g = result.model.graph
    grp = oil_group(g)
    if grp is None:
        return None
    by: dict[str, np.ndarray] = {}
    exact = True
    for x in terms:
        if group_of(g.nodes[x.node]) != grp:
            continue
        if x.kind in ("link", "flow"):
            other = g.nodes[x.other]
            if other.kind != "boundary" and group_of(other) == grp:
                continue
            label = f"exchange with {other.group or other.name}"
        elif x.kind == "friction":
            label = f"friction: {g.frictions[x.name].group}"
        else:
            label = f"source: {x.name}"
        by[label] = by.get(label, 0.0) + x.energy / 1e3
        exact = exact and x.exact
    storage = sum(v for k, v in (result.audit.storage.items() if result.audit else ())
                  if g.nodes[k].group == grp) / 1e3
    tot = {k: float(v[-1]) for k, v in by.items()}
    return {"group": grp, "terms": tot, "in": sum(tot.values()), "storage": storage, "exact": exact,
            "series": by}


def film_heat_destinations(result, terms: list[Term]) -> dict | None:
    """Friction heat generated in the film nodes and where it goes (Figure 5.12), or None without films.

    Returns
    -------
    dict
        ``{"nodes": [...], "generated": kJ, "generated_by": {friction term or source: kJ into the films},
        "destinations": {label: kJ leaving the films}, "destinations_percent": {label: % of generated},
        "exact": bool}``
        and, not for JSON, ``"power": {label: W over time}`` with ``"generated"`` among the labels.
    """
    g = result.model.graph
    films = [n.name for n in g.nodes.values() if n.kind == "film"]
    if not films:
        return None
    t = result.time
    gen_P = np.zeros(len(t))
    gen_E = np.zeros(len(t))
    dest_P: dict[str, np.ndarray] = {}
    dest_E: dict[str, np.ndarray] = {}
    flow_P = np.zeros(len(t))
    by: dict[str, float] = {}  # which terms heat the films: the main bearings' and others' (turbulent dissipation)
    exact = True
    for x in terms:
        if x.node not in films:
            continue
        if x.kind in ("friction", "source"):
            gen_P = gen_P + x.power
            gen_E = gen_E + x.energy
            by[x.name] = by.get(x.name, 0.0) + (float(x.energy[-1]) / 1e3 if len(t) else 0.0)
            exact = exact and x.exact
        elif x.kind == "flow":
            flow_P = flow_P - x.power
        else:
            other = g.nodes[x.other]
            if other.kind == "film":  # film to film: internal to the films
                continue
            label = f"to {other.group or other.name}"
            dest_P[label] = dest_P.get(label, 0.0) - x.power
            dest_E[label] = dest_E.get(label, 0.0) - x.energy
            exact = exact and x.exact
    flow_E = None
    parts = [algebraic_flow_energy(terms, n) for n in films]
    if all(p is not None for p in parts):
        flow_E = -np.sum(parts, axis=0)  # heat leaving with the oil = minus the net enthalpy in
    else:
        flow_E = cumulative(t, flow_P)
        exact = False
    if np.any(flow_P != 0) or np.any(flow_E != 0):
        dest_P[CARRIED_BY_OIL] = flow_P
        dest_E[CARRIED_BY_OIL] = flow_E
    last = (lambda a: float(a[-1]) / 1e3) if len(t) else (lambda a: 0.0)
    gen = last(gen_E)
    dest = {k: last(v) for k, v in dest_E.items()}
    return {"nodes": films, "generated": gen, "generated_by": by, "destinations": dest,
            "destinations_percent": {k: 100.0 * v / gen if gen else None for k, v in dest.items()},
            "exact": exact, "power": {"generated": gen_P, **dest_P}}
