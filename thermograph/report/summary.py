"""Engine-level totals of a run for ``summary.json`` and the reports.

Reads a :class:`~thermograph.simulate.Result` only. Every number the HTML
and Excel reports show comes from this document, so the three agree.

Cycle energies [kJ] come from the solver's exact energy integrals where the
thermal network has them (friction work, heat to the coolant and the ambient,
the node-group audit; see :mod:`thermograph.simulate.balances`) and from the
trapezoidal rule on the output samples for engine-level signals the network
does not integrate (brake work from the signal ``brake_power`` [W], or from the
inputs ``N`` [rev/min] and ``torque`` [N m] for an engine without it; fuel,
pumping and exhaust from the signals ``fuel`` [g/s] and ``fuel_power``,
``pumping_power``, ``exhaust_power`` [W] when the engine defines them; absent
ones are null). In overrun ``brake`` is negative, ``motoring`` is the work the
wheels put into the engine and ``vehicle_brakes`` the braking it could not absorb.

Keys required by DESIGN.md: ``duration_s``, ``fuel_g``, ``energy``
(``closure_relative``, ``fuel``, ``brake``, ``friction``, ``pumping``,
``coolant``, ``exhaust``, ``ambient`` in kJ), ``friction_kJ`` by group,
``final`` (``T_degC`` by node, ``FMEP_kPa`` by group). Further keys:
``fuel_utilisation`` (thesis Figure 6.10, Section 6.3.3), ``fuel_cut_s``, ``friction``
(and ``friction_heat_outside_kJ``, the work of terms whose heat enters no node)
(per term and group at the last sample and over the cycle, Figures 4.8-4.9),
``groups`` (energy audit of every node group), ``oil_heat_sources``
(Figure 5.10), ``film_heat`` (Figure 5.12), ``key_nodes``, ``warm_up`` (when each key node first
reaches 20, 40, 60, 80 and 90 degC: :func:`warm_up`), ``phases``, ``solver``,
``compile``, ``events``, ``bounds``, ``audit_kJ``, ``timeseries_units`` (the unit of every column of
``timeseries.csv``), ``notes`` and ``cautions`` (the notes that question the run's validity, such as friction
extrapolated below the temperatures the friction model was checked at; ``run`` prints them as warnings).
"""

from __future__ import annotations

import re

import numpy as np

from thermograph.graph.elements import FRICTION_GROUPS
from thermograph.physics.exhaust import brake_power
from thermograph.simulate.balances import friction_work, group_of, node_terms
from thermograph.simulate.crossing import first_crossing
from thermograph.report.energy_groups import group_audit
from thermograph.simulate.heat_paths import film_heat_destinations, oil_heat_sources

KELVIN = 273.15
#: Friction groups that make up the rubbing friction (DESIGN.md, timeseries columns).
RUBBING = ("crankshaft", "reciprocating", "valvetrain")
#: Node-name fragments of the key temperatures of the thesis (coolant, sump, gallery, bearing film,
#: mid-stroke liner, head; Sections 4.7, 5.7), in display order.
KEY_NAME_HINTS = ("coolant", "sump", "gallery", "film", "liner_mid", "liner", "head")
MAX_KEY_NODES = 8
#: Warm-up milestones [degC]: 90 degC is the thesis's fully warm oil (Section 3.9, the friction
#: model's viscosity reference) and the shipped engines' thermostat start-to-open temperature.
WARM_UP_DEGC = (20.0, 40.0, 60.0, 80.0, 90.0)


def _integral(t, y) -> float:
    return float(np.trapezoid(y, t)) if len(t) > 1 else 0.0


def _inboard(node: str, names: list[str]) -> str:
    """For one of a family of per-cylinder or per-bearing nodes (``liner_mid_c1`` .. ``_c4``, ``bearing_film_b1``
    .. ``_b5``: multi mode, Section 3.3) the middle one, an inboard cylinder or bearing, which stands for the
    engine as the single-cylinder layout's element does (the end ones run cooler); any other node itself."""
    m = re.fullmatch(r"(.+_[cb])(\d+)", node)
    if not m:
        return node
    members = [(re.fullmatch(rf"{re.escape(m.group(1))}(\d+)", n), n) for n in names]
    family = [n for _, n in sorted((int(k.group(1)), n) for k, n in members if k)]
    return family[(len(family) - 1) // 2] if len(family) > 2 else node


def key_nodes(graph) -> list[str]:
    """Nodes whose temperatures the reports plot first.

    ``metadata['report']['key_nodes']`` when the engine names them; otherwise
    the nodes whose names contain the hints of :data:`KEY_NAME_HINTS` (first
    match of each hint), filled up with the first node of every other group.
    """
    cfg = graph.metadata.get("report") if isinstance(graph.metadata.get("report"), dict) else {}
    names = [n.name for n in graph.nodes.values() if n.kind != "boundary"]
    if cfg.get("key_nodes"):
        return [n for n in cfg["key_nodes"] if n in graph.nodes]
    out: list[str] = []
    for hint in KEY_NAME_HINTS:
        hit = next((k for k in (_inboard(n, names) for n in names if hint in n.lower()) if k not in out), None)
        if hit:
            out.append(hit)
    seen = {group_of(graph.nodes[n]) for n in out}
    for n in names:
        if len(out) >= MAX_KEY_NODES:
            break
        grp = group_of(graph.nodes[n])
        if grp not in seen:
            out.append(n)
            seen.add(grp)
    return out[:MAX_KEY_NODES]


def warm_up(result, nodes, thresholds_degC=WARM_UP_DEGC) -> dict:
    """When each node first reaches each temperature of ``thresholds_degC`` during the run.

    ``{"thresholds_degC": [...], "nodes": {node: {"start_degC", "peak_degC", "reached_s": {"40": t,
    ...}}}}``. A time [s from the start] is the first upward crossing, interpolated linearly between
    output samples; 0.0 where the node starts at or above the temperature, None where it never
    reaches it. Keys of ``reached_s`` are the thresholds written with ``%g``.
    """
    t = np.asarray(result.time, dtype=float)
    obs = result.observables
    out = {"thresholds_degC": [float(x) for x in thresholds_degC], "nodes": {}}
    for n in nodes:
        if f"T:{n}" not in obs or not len(t):
            continue
        T = np.asarray(obs[f"T:{n}"], dtype=float) - KELVIN
        reached = {}
        for level in thresholds_degC:
            at = first_crossing(t, T, level)
            reached[f"{level:g}"] = None if at is None else at - float(t[0])
        out["nodes"][n] = {"start_degC": float(T[0]), "peak_degC": float(T.max()), "reached_s": reached}
    return out


def _heat_into(terms, graph, select) -> float:
    """Net heat [J] into the nodes picked by ``select`` from the other nodes of the engine (not boundaries).

    Counted on the engine side of each link and flow, so a selected boundary
    (an imposed coolant trace) counts too; friction and sources dissipated in
    selected nodes are added.
    """
    total = 0.0
    for x in terms:
        here = graph.nodes[x.node]
        if x.kind in ("link", "flow"):
            if not select(here) and select(graph.nodes[x.other]):
                total -= x.total
        elif select(here):
            total += x.total
    return total


def _brake_work(t, obs, inputs) -> dict | None:
    """Brake work [J]: ``net`` (signed), ``delivered`` (positive part), ``motoring`` (work the wheels or a
    dynamometer put into the engine, >= 0) and ``vehicle_brakes`` (braking demanded beyond the motored engine's
    drag, >= 0; None without the demand).

    The engine's own ``brake_power`` signal [W] when it has one (it knows its motoring torque in overrun),
    else the inputs ``N`` [rev/min] and ``torque`` [N m] taken as delivered."""
    demand = None
    if "N" in inputs and "torque" in inputs:
        demand = brake_power(inputs["N"], inputs["torque"])  # Eq. 3.23
    power = obs.get("brake_power", demand)
    if power is None:
        return None
    out = {"net": _integral(t, power), "delivered": _integral(t, np.maximum(power, 0.0)),
           "motoring": _integral(t, np.maximum(-power, 0.0)),
           "vehicle_brakes": None if demand is None else _integral(t, np.maximum(power - demand, 0.0))}
    scale = 1e-9 * (out["delivered"] + out["motoring"] + 1.0)  # round-off where the engine meets the demand
    return {k: (0.0 if v is not None and abs(v) < scale else v) for k, v in out.items()}


#: Coldest start the thesis checks the friction model against (warm-ups from 20-25 degC, Sections 4.6-4.7, 7.1);
#: a start more than 5 K below it gets a note. [degC]
FRICTION_CHECKED_FROM_DEGC = 20.0


def _viscosity_nodes(g, fr) -> list[str]:
    """The nodes whose temperatures a friction term's FMEP reads (its viscosity temperature; the row's
    ``viscosity_node`` names one of them), sorted; empty for a term without a viscosity node."""
    from thermograph.studies.transforms import temperature_nodes
    return temperature_nodes(g, [fr.name]) if fr.viscosity_node else []


def _cold_friction_note(g, obs) -> str | None:
    """A note when the oil at a rubbing surface starts colder than the friction model was checked at."""
    nodes = sorted({n for fr in g.frictions.values() for n in _viscosity_nodes(g, fr) if f"T:{n}" in obs})
    if not nodes or "FMEP:total" not in obs:
        return None
    coldest = min(nodes, key=lambda n: float(obs[f"T:{n}"][0]))
    T0 = float(obs[f"T:{coldest}"][0]) - KELVIN
    if T0 >= FRICTION_CHECKED_FROM_DEGC - 5.0:
        return None
    F = obs["FMEP:total"]
    return (f"The rubbing surfaces started as cold as {T0:.0f} degC ({coldest}, whose temperature sets a friction "
            f"term's viscosity), colder than the 20-25 degC warm-ups the friction model was checked against (thesis "
            f"Sections 4.6-4.7 and 7.1): the peak total FMEP of {float(F.max()):.0f} kPa "
            f"({float(F.max()) / float(F[-1]):.1f} x its last value) extrapolates the Vogel viscosity and the "
            "terms' viscosity indices.")


def _boundary_heat(terms, g) -> dict[str, float]:
    """Net heat [kJ] into the engine from each boundary node that exchanges any: the ambient, a heat exchanger on
    the exhaust, a test-cell supply. A boundary is a reservoir, so outside the ambient this heat enters from
    beyond the energy balance of the fuel."""
    out = {}
    for n in g.nodes.values():
        if n.kind == "boundary":
            q = -_heat_into(terms, g, lambda x, name=n.name: x.name == name) / 1e3
            if q:
                out[n.name] = q
    return out


def _outside_ambient(g, boundary_kJ) -> dict[str, float]:
    """The boundaries' heat of :func:`_boundary_heat` without the ambient's (group ``ambient`` or none)."""
    return {n: q for n, q in boundary_kJ.items() if g.nodes[n].group not in ("ambient", "")}


#: The exhaust signal of the fuel's energy balance (Eq. 3.22): the engine-out exhaust enthalpy flow [W].
EXHAUST_SIGNAL = "exhaust_power"


def _exhaust_recovery_note(g, boundary_kJ) -> str | None:
    """A caution where a boundary whose temperature is the exhaust's (it reads ``exhaust_power``, directly or
    through a signal such as T_exhaust) gives heat to the engine: the exhaust energy is the engine-out
    exhaust_power, which no link debits, so that heat is counted twice (once in the exhaust, once in the engine)."""
    reads = {EXHAUST_SIGNAL}
    changed = True
    while changed:  # the signals that depend on the exhaust power, directly or through other signals
        changed = False
        for name, (expr, _) in g.signals.items():
            if name not in reads and {s.name for s in expr.free_symbols} & reads:
                reads.add(name)
                changed = True
    hot = {n: q for n, q in boundary_kJ.items()
           if g.nodes[n].temperature is not None and {s.name for s in g.nodes[n].temperature.free_symbols} & reads
           and abs(q) >= 1.0}
    if not hot:
        return None
    parts = ", ".join(f"{q:.4g} kJ from {n}" for n, q in hot.items())
    return (f"Heat came into the engine from boundaries at the exhaust gas temperature ({parts}): the exhaust "
            f"energy reported is the engine-out {EXHAUST_SIGNAL} (Eq. 3.22), which no link debits, so that heat is "
            f"counted in the exhaust as well; the exhaust leaving the exchanger carries that much less.")


def _boiling_coolant_note(model, obs) -> str | None:
    """A note when the coolant is ever above its saturation temperature (``T_sat_coolant``): the model treats it
    as a liquid (nucleate boiling at the walls, not bulk boiling), so a start or a run up there is out of range."""
    g = model.graph
    if "T_sat_coolant" not in model.parameter_names:  # a formula of the system pressure in the shipped engines
        return None
    T_sat = float(model.parameter("T_sat_coolant"))
    fluids = [n.name for n in g.nodes.values() if n.group == "coolant" and n.kind == "fluid" and f"T:{n.name}" in obs]
    hot = {n: float(np.max(obs[f"T:{n}"])) for n in fluids if float(np.max(obs[f"T:{n}"])) > T_sat}
    if not hot:
        return None
    node = max(hot, key=hot.get)
    return (f"The coolant ({node}) reached {hot[node] - KELVIN:.0f} degC, above its saturation temperature "
            f"T_sat_coolant = {T_sat - KELVIN:.0f} degC: the model keeps it a liquid (nucleate boiling at the "
            "walls, Eq. 3.12, not bulk boiling), so the run is outside what it describes.")


#: The fuel-pumping loop's last Newton step, relative to the fuel flow, above which the loop has not converged
#: (on the shipped cycles the last step is below 1e-3; Newton's error after it is about its square). [-]
FUEL_LOOP_TOLERANCE = 1e-2


def fuel_loop_note(t, obs) -> str | None:
    """A note when the fuel-pumping loop (Eq. 3.37 with PMEP of the fuel's air, Eq. 6.4-6.6: the Newton iterates
    ``m_fuel_0`` .. ``m_fuel_k``) has not converged, or ends at a negative flow: there the fuel, the air and the
    gas-side heat are not the model's (an indicated load far beyond the pumping model, e.g. friction extrapolated
    to a -30 degC start at full load)."""
    iterates = sorted((int(k.rsplit("_", 1)[1]), k) for k in obs
                      if k.startswith("m_fuel_") and k.rsplit("_", 1)[1].isdigit())
    if len(iterates) < 2:
        return None
    last, before = obs[iterates[-1][1]], obs[iterates[-2][1]]
    bad = (np.abs(last - before) > FUEL_LOOP_TOLERANCE * np.abs(last)) | (last < 0.0)
    if not bad.any():
        return None
    first = float(t[np.argmax(bad)])
    share = _integral(t, bad.astype(float)) if len(t) > 1 else 0.0
    return (f"The fuel-pumping loop (Eq. 3.37, 6.4-6.6) had not converged from t = {first:.4g} s, for {share:.4g} s "
            f"of the run in all ({int(bad.sum())} output samples): the load asked of the engine, with its friction, "
            "is beyond what the pumping model describes, so the fuel, the air and the gas-side heat there are not "
            "the model's.")


def _fuel_cut_time(t, obs, inputs) -> float | None:
    """Time [s] the engine turns with its fuel cut off (overrun, a motored test)."""
    if "fuel" not in obs or "N" not in inputs:
        return None
    return _integral(t, ((obs["fuel"] <= 0.0) & (inputs["N"] > 0.0)).astype(float))


def _fuel_utilisation(energy, delivered) -> dict | None:
    """Fuel energy split as in Figure 6.10: brake, friction, pumping and the rest (losses) [kJ, %].

    The brake part is the work delivered (the positive part of the brake power). Work the wheels put in while
    the engine is motored pays for some friction and pumping, so it is an input beside the fuel: the shares
    are of ``fuel + motoring`` (``in_kJ``; the fuel alone without overrun, as in the thesis) and
    ``losses = fuel + motoring - brake - friction - pumping``."""
    fuel = energy["fuel"]
    if not fuel:
        return None
    parts = {"brake": delivered, "friction": energy["friction"], "pumping": energy["pumping"]}
    used = {k: v for k, v in parts.items() if v is not None}
    total_in = fuel + (energy.get("motoring") or 0.0)
    used["losses"] = total_in - sum(used.values())
    return {"fuel_kJ": fuel, "in_kJ": total_in, "kJ": used,
            "percent": {k: 100.0 * v / total_in for k, v in used.items()}}


#: The workbook parameter of the combustion efficiency (Eq. 3.38): the share of the fuel's heating value released.
COMBUSTION_EFFICIENCY = "eta_c"


def _fuel_destinations(fu, energy, eta_c, outside_kJ) -> None:
    """Where the fuel energy went, added to the fuel utilisation ``fu`` as ``destinations_kJ`` [kJ]: the brake
    work delivered, the exhaust, the heat to the ambient (the coolant's through the radiator included), the heat
    stored, the unburnt fuel ``(1 - eta_c) W_fuel`` (Eq. 3.38) and the work leaving the model (friction terms
    whose heat enters no node: the fuel pump). With the energy audit's closure they add up to the fuel energy
    (and the wheels' motoring work); ``rest_kJ`` is what they miss: the trapezoidal rule on the sampled fuel,
    brake and exhaust signals against the solver's exact integrals, and any heat source that is not the fuel."""
    # the delivered brake work: with the motoring work on the input side, net + motoring = delivered
    parts = {"brake": fu["kJ"].get("brake"), "exhaust": energy["exhaust"], "ambient": energy["ambient"],
             "storage": energy["storage"],
             "unburnt": None if eta_c is None else (1.0 - eta_c) * energy["fuel"],
             "outside": sum(outside_kJ.values()),
             # heat from a boundary outside the ambient came from beyond the fuel's balance: taken off again
             "from_boundaries": -sum(energy.get("from_boundaries", {}).values()) or None}
    fu["destinations_kJ"] = {k: v for k, v in parts.items() if v is not None}
    fu["destinations_sum_kJ"] = sum(fu["destinations_kJ"].values())
    fu["rest_kJ"] = fu["in_kJ"] - fu["destinations_sum_kJ"]
    fu["eta_c"] = eta_c


def _percent(part, whole):
    return 100.0 * part / whole if whole else None


def _friction_distribution(g, obs, work) -> dict:
    """Friction by term and group: FMEP at the last sample (fully warm at the end of a warm-up) [kPa] and
    work over the run [kJ], each with its share of the total [%] (thesis Figures 4.8-4.9)."""
    terms = {fr.name: {"group": fr.group, "final_FMEP_kPa": float(obs[f"FMEP:{fr.name}"][-1]),
                       "work_kJ": work[fr.name] / 1e3, "viscosity_node": fr.viscosity_node,
                       # what the FMEP reads: a multi-cylinder term or the valvetrain reads the mean of several
                       "viscosity_nodes": _viscosity_nodes(g, fr),
                       "regime": fr.regime, "description": fr.description} for fr in g.frictions.values()}
    tot_f = sum(v["final_FMEP_kPa"] for v in terms.values())
    tot_w = sum(v["work_kJ"] for v in terms.values())
    groups: dict[str, dict] = {}
    for v in terms.values():
        grp = groups.setdefault(v["group"], {"final_FMEP_kPa": 0.0, "work_kJ": 0.0})
        grp["final_FMEP_kPa"] += v["final_FMEP_kPa"]
        grp["work_kJ"] += v["work_kJ"]
    for v in (*terms.values(), *groups.values()):
        v["final_share_percent"] = _percent(v["final_FMEP_kPa"], tot_f)
        v["work_share_percent"] = _percent(v["work_kJ"], tot_w)
    return {"terms": terms, "groups": groups, "total_final_FMEP_kPa": tot_f, "total_work_kJ": tot_w}


def engine_summary(result, cycle=None, start=None) -> dict:
    """The ``summary.json`` document of a run (DESIGN.md: signals and files; module notes).

    Parameters
    ----------
    result
        A finished run (:class:`~thermograph.simulate.Result`).
    cycle
        The drive cycle it ran (a :class:`~thermograph.engine.cycles.DriveCycle` or its name), for
        the report's labels and phases; optional.
    start
        The start as the user gave it (``cold``, ``hot`` or a temperature in degC); optional.
    """
    t = result.time
    obs = result.observables
    model = result.model
    g = model.graph
    terms = node_terms(result)
    out: dict = {"engine": g.name, "duration_s": float(t[-1]) if len(t) else 0.0}
    if cycle is not None:
        out["cycle"] = getattr(cycle, "name", str(cycle))
        out["phases"] = [[str(a), float(b), float(c)] for a, b, c in getattr(cycle, "phases", ())]
        if out["cycle"] in ("nedc", "anedc", "anedc-stop-start"):  # the car these cycles were computed for
            from thermograph.engine.vehicle import VIPER_XF, vehicle_of
            from thermograph.sheets.schema import VEHICLE_KEYS
            car = vehicle_of(g)
            out["vehicle"] = (car or VIPER_XF).name
            if car is not None:  # what the workbook changed; the rest is the XF's
                op = g.metadata["operating"]
                out["vehicle_rows"] = {k: op[k] for k in (*VEHICLE_KEYS, "max_torque_Nm") if k in op}
    if start is not None:
        out["start"] = str(start)
    inputs = dict(zip(model.inputs, result.U))
    if "T_amb" in inputs and len(t):
        out["ambient_degC"] = float(inputs["T_amb"][0]) - KELVIN  # the test cell at the start
    brake = _brake_work(t, obs, inputs)
    work = friction_work(result)
    friction_by_group = {grp: 0.0 for grp in FRICTION_GROUPS}
    for fr in g.frictions.values():
        friction_by_group[fr.group] = friction_by_group.get(fr.group, 0.0) + work[fr.name]
    friction = sum(friction_by_group.values())
    fuel_g = _integral(t, obs["fuel"]) if "fuel" in obs else None

    def sig(name):
        return _integral(t, obs[name]) / 1e3 if name in obs else None

    # an engine without a coolant group has no heat into the coolant to report (None, not 0)
    has_coolant = any(n.group == "coolant" for n in g.nodes.values())
    coolant = _heat_into(terms, g, lambda n: n.group == "coolant") / 1e3 if has_coolant else None
    ambient = _heat_into(terms, g, lambda n: n.kind == "boundary" and n.group in ("ambient", "")) / 1e3
    boundary_kJ = _boundary_heat(terms, g)  # once, for the energies and the exhaust caution
    a = result.audit
    out["fuel_g"] = fuel_g
    out["energy"] = {
        "closure_relative": a.closure_relative,
        "closes": a.closes,
        "closure_kJ": a.closure / 1e3,
        "throughput_kJ": a.throughput / 1e3,
        "fuel": sig("fuel_power"),
        "brake": brake["net"] / 1e3 if brake else None,
        "motoring": brake["motoring"] / 1e3 if brake else None,
        "vehicle_brakes": brake["vehicle_brakes"] / 1e3 if brake and brake["vehicle_brakes"] is not None else None,
        "friction": friction / 1e3,
        "pumping": sig("pumping_power"),
        "coolant": coolant,
        "exhaust": sig(EXHAUST_SIGNAL),
        "ambient": ambient,
        "storage": sum(a.storage.values()) / 1e3,
        "from_boundaries": _outside_ambient(g, boundary_kJ),
    }
    out["fuel_utilisation"] = _fuel_utilisation(out["energy"], brake["delivered"] / 1e3 if brake else None)
    out["fuel_cut_s"] = _fuel_cut_time(t, obs, inputs)
    out["friction_kJ"] = {k: v / 1e3 for k, v in friction_by_group.items()}
    out["friction_kJ"]["rubbing"] = sum(friction_by_group.get(k, 0.0) for k in RUBBING) / 1e3
    out["friction_kJ"]["total"] = friction / 1e3
    final_fmep = {k[5:]: float(v[-1]) for k, v in obs.items() if k.startswith("FMEP:") and k[5:] in
                  (*FRICTION_GROUPS, "rubbing", "total")}
    out["final"] = {"T_degC": result.final_temperatures(), "FMEP_kPa": final_fmep}
    out["friction"] = _friction_distribution(g, obs, work)
    # work done on something outside the model (the fuel pump's load): in the friction total, in no group
    out["friction_heat_outside_kJ"] = {fr.name: work[fr.name] / 1e3 for fr in g.frictions.values() if not fr.heat_to}
    if out["fuel_utilisation"]:
        eta_c = (float(model.parameter(COMBUSTION_EFFICIENCY))
                 if COMBUSTION_EFFICIENCY in model.parameter_names else None)
        _fuel_destinations(out["fuel_utilisation"], out["energy"], eta_c, out["friction_heat_outside_kJ"])
    out["key_nodes"] = key_nodes(g)
    out["warm_up"] = warm_up(result, out["key_nodes"])
    out["groups"] = group_audit(result, terms)
    oil = oil_heat_sources(result, terms)
    out["oil_heat_sources"] = {k: v for k, v in oil.items() if k != "series"} if oil else None
    film = film_heat_destinations(result, terms)
    out["film_heat"] = {k: v for k, v in film.items() if k != "power"} if film else None
    out["timeseries_units"] = result.units()  # timeseries.csv's headers are bare names (DESIGN.md)
    out["solver"] = result.stats.as_dict()
    out["compile"] = {"cached": model.info.cached, "seconds": model.info.seconds, "states": model.n,
                      "algebraic": len(model.algebraic_nodes), "signals": len(model.signals), "energy_integrals": model.q}
    out["events"] = list(result.events)
    out["bounds"] = result.bound_violations()
    out["audit_kJ"] = {
        "storage": {k: v / 1e3 for k, v in a.storage.items()},
        "external": {k: a.external[k] * a.energies[k] / 1e3 for k in a.external},
        "edges": {k: v / 1e3 for k, v in a.energies.items()},
    }
    notes = []
    if out["energy"]["fuel"] is None:
        notes.append("The engine defines no fuel_power signal: fuel energy and its utilisation are not reported.")
    for k in ("pumping", "exhaust"):
        if out["energy"][k] is None:
            notes.append(f"The engine defines no {k}_power signal: {k} energy is not reported.")
    e = out["energy"]
    if e["motoring"]:
        notes.append(f"The engine was motored (negative brake torque) and took {e['motoring']:.4g} kJ from the "
                     f"wheels or the dynamometer; its fuel was cut off for {out['fuel_cut_s'] or 0:.4g} s."
                     + (" The fuel utilisation counts that work beside the fuel." if e["fuel"] else ""))
    if e["vehicle_brakes"]:
        notes.append(f"The cycle asks for {e['vehicle_brakes']:.4g} kJ more braking than the motored engine "
                     "absorbs (its friction and pumping): the vehicle's brakes take it.")
    # where the run leaves what the model was checked against
    out["cautions"] = [c for c in (_cold_friction_note(g, obs), _boiling_coolant_note(model, obs),
                                   fuel_loop_note(t, obs), _exhaust_recovery_note(g, boundary_kJ)) if c]
    notes.extend(out["cautions"])
    inexact = [name for name, grp in out["groups"].items() if not grp["exact"]]
    if inexact:
        notes.append("Groups with mass flows to other groups or a share of a heat source that depends on "
                     "temperatures (" + ", ".join(inexact) + ") have those terms integrated by the trapezoidal "
                     "rule on the output samples, not by the solver; their closure is that rule's error.")
    out["notes"] = notes
    return out
