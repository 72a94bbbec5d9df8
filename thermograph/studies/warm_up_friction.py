"""Study ``warm-up-friction``: each friction group from a cold start to fully warm at 2000 rev/min (Sections 4.7, 7.1).

Definitions: a 2400 s fixed-speed warm-up at 2000 rev/min and 30 N m (the
thesis's Figure 4.16 warm-up speed; 30 N m is its light load) from every node
at 25 degC and, with the test cell at 20 degC too, from 20 degC (the thesis's
"start temperatures in the range 20-25 degC"). A group's friction at the start is
its FMEP at t = 0 [kPa], fully warm its FMEP at the end of the warm-up; the
reduction is start minus end [kPa], the ratio start / end [x]. The piston
assembly is the reciprocating terms whose viscosity is set at the mid-stroke
liner (skirt and rings; the big ends are the rest of the reciprocating group), or,
in an engine with the bulk-oil friction model, those that call the PNH piston
skirt and ring correlations. A
group's half-fall time is the first time its excess over the fully warm value
falls to half the excess at the start [s]. The fully warm rubbing FMEP is the
sum of every group but the pumps (``auxiliary``) in the steady state at 2000
rev/min and 30 N m (the hot start), and the group shares are of that sum [%]; the
same sum with every friction term's viscosity at 90 degC, the reference of the
viscosity ratios (Section 3.9), reads the friction law apart from the fully warm
temperatures it runs at [kPa].
The share of the bearing films' friction heat the oil carries off in a window of
the 25 degC warm-up is one minus the heat the films conduct to the metal over the
friction heat dissipated in them, both integrated over the window [%] (an engine
without film nodes, whose bearing heat goes straight into an oil node, has no such
rows).
"""

from __future__ import annotations

import numpy as np

from thermograph.errors import GraphError
from thermograph.studies.plotting import time_lines
from thermograph.studies.runner import (KELVIN, PUMP_GROUP, StudyResult, Timer, interpolate_crossing, node_heat,
                                        percent, thesis_row)
from thermograph.studies.transforms import film_nodes, piston_assembly_terms, with_reference_viscosity

NAME = "warm-up-friction"
SPEED_RPM, TORQUE_NM, SECONDS = 2000.0, 30.0, 2400.0
STARTS_DEGC = (25.0, 20.0)
WINDOW_S = 60.0  # first and last minute: Jarrier's "engine start" and "after 40 minutes" (Section 5.6)


def _row(q, v, u):
    return thesis_row(NAME, q, v, u)


def _groups(g) -> list[str]:
    return sorted({fr.group for fr in g.frictions.values()})


def _piston(d, terms) -> np.ndarray:
    return sum(d.series(f"FMEP:{n}") for n in terms)


def _difference(a: float, b: float) -> float:
    """a - b, exactly 0 where it is rounding (a bulk-oil engine's groups follow one temperature, so their
    ratios and half-fall times are equal and the difference is 1e-16 of noise)."""
    d = a - b
    return 0.0 if abs(d) <= 1e-9 * max(abs(a), abs(b)) else d


def _half_fall_time(t, y) -> float:
    """First time [s] at which y - y[-1] has fallen to half of y[0] - y[-1]; NaN without a fall."""
    excess = y - y[-1]
    if not excess[0] > 0:
        return float("nan")
    return interpolate_crossing(t, excess, 0.5 * excess[0])


def film_heat_to_oil(d, t0: float, t1: float) -> float:
    """Share of the friction heat dissipated in the film nodes that the oil carries off between t0 and t1 [%].

    One minus the films' conduction to solid nodes over the friction heat into them (NaN without film nodes
    or friction in them).
    """
    friction, from_metal = node_heat(d, set(film_nodes(d.result.model.graph)), t0, t1)
    return 100.0 * (1.0 + from_metal / friction) if friction > 0 else float("nan")


def study(ctx) -> StudyResult:
    clock = Timer()
    g = ctx.graph
    model = ctx.study_model()
    cycle = f"fixed:{SPEED_RPM:g}:{TORQUE_NM:g}:{SECONDS:g}"
    pistons = piston_assembly_terms(g)
    films = bool(film_nodes(g))
    groups = _groups(g)
    if "crankshaft" not in groups:
        raise GraphError("study warm-up-friction compares the crankshaft group with the piston assembly, but no "
                         "friction row has the group crankshaft", location=f"engine {g.name}")
    rows, table_rows, runs, ratio, drop, to_oil = [], [], {}, {}, {}, ()
    for degC in STARTS_DEGC:
        T0 = degC + KELVIN
        ambient = {"T_amb": T0} if "T_amb" in model.inputs and abs(T0 - ctx.ambient_K) > 1e-9 else None
        d = ctx.run(model, cycle, T0, inputs=ambient, label=f"warm-up from {degC:g} degC")
        runs[degC] = d
        crank, piston = d.series("FMEP:crankshaft"), _piston(d, pistons)
        ratio[degC], drop[degC] = crank[0] / crank[-1], piston[0] - piston[-1]
        tag = f", {degC:g} degC start"
        rows += [_row(f"crankshaft friction, start / fully warm{tag}", ratio[degC], "x"),
                 _row(f"piston assembly friction reduction{tag}", drop[degC], "kPa")]
        if degC == STARTS_DEGC[0]:
            # the relations of Section 4.7, at the thesis's upper start temperature
            to_oil = (film_heat_to_oil(d, 0.0, WINDOW_S), film_heat_to_oil(d, d.time[-1] - WINDOW_S, d.time[-1]))
            rows += [_row("crankshaft minus piston assembly ratio (start / fully warm)",
                          _difference(ratio[degC], piston[0] / piston[-1]), "x"),
                     _row("piston assembly minus crankshaft reduction",
                          _difference(drop[degC], crank[0] - crank[-1]), "kPa"),
                     _row("crankshaft minus piston assembly half-fall time",
                          _difference(_half_fall_time(d.time, crank), _half_fall_time(d.time, piston)), "s")]
            if films:
                rows += [_row("bearing friction heat carried off by the oil, first minute", to_oil[0], "%"),
                         _row("bearing friction heat carried off by the oil, last minute", to_oil[1], "%")]
        for grp in groups:
            y = d.series(f"FMEP:{grp}")
            table_rows.append([f"{grp} ({degC:g} degC start)", y[0], y[-1], y[0] / y[-1] if y[-1] else None,
                               _half_fall_time(d.time, y)])
        table_rows.append([f"piston assembly ({degC:g} degC start)", piston[0], piston[-1], piston[0] / piston[-1],
                           _half_fall_time(d.time, piston)])
    hot = ctx.run(model, f"fixed:{SPEED_RPM:g}:{TORQUE_NM:g}:60", "hot", label="fully warm", hot_inputs={})
    at = {grp: float(hot.series(f"FMEP:{grp}")[0]) for grp in groups}
    piston_hot = float(_piston(hot, pistons)[0])
    rubbing, total = float(hot.series("FMEP:rubbing")[0]), float(hot.series("FMEP:total")[0])
    at_ref = ctx.run(ctx.compile(with_reference_viscosity(g)), f"fixed:{SPEED_RPM:g}:{TORQUE_NM:g}:60", "hot",
                     label="fully warm, viscosity at 90 degC", hot_inputs={})
    rubbing_ref = float(at_ref.series("FMEP:rubbing")[0])
    rows += [_row("rubbing FMEP, fully warm", rubbing, "kPa"),
             _row("rubbing FMEP, fully warm, every viscosity at 90 degC", rubbing_ref, "kPa"),
             _row("total FMEP with the pumps, fully warm", total, "kPa"),
             _row("share of the rubbing FMEP: piston assembly", percent(piston_hot, rubbing), "%")]
    rows += [_row(f"share of the rubbing FMEP: {grp}", percent(at[grp], rubbing), "%")
             for grp in groups if grp != PUMP_GROUP]
    table = (["friction group", "start [kPa]", "fully warm [kPa]", "start / fully warm", "half-fall time [s]"],
             table_rows)
    d25 = runs[STARTS_DEGC[0]]
    verdict = (f"In a {SECONDS:g} s warm-up at {SPEED_RPM:g} rev/min and {TORQUE_NM:g} N m the crankshaft group "
               f"falls {ratio[25.0]:.1f}x from a 25 degC start and {ratio[20.0]:.1f}x from 20 degC (thesis 6.5x), "
               f"the piston assembly by {drop[25.0]:.0f} and {drop[20.0]:.0f} kPa (thesis 0.7 bar). Fully warm the "
               f"rubbing FMEP is {rubbing:.1f} kPa (thesis 0.56 bar; {rubbing_ref:.1f} kPa with every viscosity at "
               f"90 degC), {total:.1f} kPa with the pumps; "
               f"the piston assembly has {percent(piston_hot, rubbing):.0f} % of it (thesis 44 %). "
               + (f"The bearing films give the oil {to_oil[0]:.0f} % of their friction heat in the first minute and "
                  f"{to_oil[1]:.0f} % in the last (thesis, after Jarrier: 20 % at start, 90 % after 40 minutes)."
                  if films else "The engine has no bearing film nodes: its bearing friction heat goes straight into "
                                "the oil."))
    plots = {"friction": time_lines(d25.time, {grp: d25.series(f"FMEP:{grp}") for grp in groups}
                                    | {"piston assembly": _piston(d25, pistons)},
                                    "FMEP [kPa]", "friction groups in a 2000 rev/min warm-up (thesis Fig. 4.16)")}
    return StudyResult(NAME, "Friction groups from cold to fully warm", rows, verdict, table, plots,
                       definitions=[__doc__.split("Definitions: ")[1].strip()], seconds=clock())
