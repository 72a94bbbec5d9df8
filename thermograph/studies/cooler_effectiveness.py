"""Study ``cooler-effectiveness``: oil filter cooler effectiveness from 0.2 to 1.0 over the aNEDC (Section 6.4.2).

Definitions: the exchanger between the oil and the coolant has its
effectiveness parameter set to each value (one compiled model, new parameter
values) and the aNEDC is run from cold. Fuel saving is
``(fuel(0.2) - fuel(1.0)) / fuel(0.2)`` [%]. Piston friction is the cycle work of
the reciprocating terms whose viscosity is set by the liner; bearing friction
the work of the terms whose viscosity is set by a bearing film (main bearings,
big ends); their changes are ``(W(1.0) - W(0.2)) / W(0.2)`` [%]. An engine with
the bulk-oil friction model (the CVH) has every term at the sump oil's viscosity;
its piston and bearing terms are those that call the PNH piston (skirt, rings) and
journal bearing (main, big end) correlations, and both follow the bulk oil.
"""

from __future__ import annotations

import numpy as np

from thermograph.studies.plotting import time_lines, xy_lines
from thermograph.studies.runner import StudyResult, Timer, percent, require_fuel, thesis_row
from thermograph.studies.transforms import (bulk_oil_node, coolant_node, cooler_effectiveness_parameter,
                                            journal_bearing_terms, local_friction, piston_assembly_terms)

NAME = "cooler-effectiveness"
CYCLE = "anedc"
EFFECTIVENESS = (0.2, 0.4, 0.6, 0.8, 1.0)
KELVIN = 273.15


def _row(q, v, u):
    return thesis_row(NAME, q, v, u)


def sweep(ctx, values, cycle=CYCLE, model=None):
    """Runs at each effectiveness (on ``model``, default the study engine); returns (runs, piston, bearing terms)."""
    g = ctx.graph
    name = cooler_effectiveness_parameter(g)
    pistons, bearings = piston_assembly_terms(g), journal_bearing_terms(g)
    model = ctx.study_model() if model is None else model
    runs = [ctx.run(model.with_parameters(**{name: e}), cycle, "cold", label=f"effectiveness {e:g}") for e in values]
    return runs, pistons, bearings


def study(ctx, values=EFFECTIVENESS) -> StudyResult:
    clock = Timer()
    require_fuel(ctx.graph, NAME)
    values = tuple(float(v) for v in values)
    runs, pistons, bearings = sweep(ctx, values)
    fuel = np.array([d.fuel_g for d in runs])
    Wp = np.array([d.friction_of(pistons) / 1e3 for d in runs])
    Wb = np.array([d.friction_of(bearings) / 1e3 for d in runs])
    Wt = np.array([d.friction_total_J / 1e3 for d in runs])
    saving = percent(fuel[0] - fuel[-1], fuel[0])
    dp, db = percent(Wp[-1] - Wp[0], Wp[0]), percent(Wb[-1] - Wb[0], Wb[0])
    rows = [_row(f"fuel saving, effectiveness {values[0]:.1f} -> {values[-1]:.1f}", saving, "%"),
            _row(f"piston friction change, {values[0]:.1f} -> {values[-1]:.1f}", dp, "%"),
            _row(f"bearing friction change, {values[0]:.1f} -> {values[-1]:.1f}", db, "%"),
            _row(f"total friction change, {values[0]:.1f} -> {values[-1]:.1f}", percent(Wt[-1] - Wt[0], Wt[0]), "%")]
    sump, cool = f"T:{bulk_oil_node(ctx.graph)}", f"T:{coolant_node(ctx.graph)}"
    table = (["effectiveness", "fuel [g]", "piston friction [kJ]", "bearing friction [kJ]", "total friction [kJ]",
              "final sump oil [degC]", "final coolant [degC]"],
             [[e, d.fuel_g, p, b, t, float(d.series(sump)[-1] - KELVIN), float(d.series(cool)[-1] - KELVIN)]
              for e, d, p, b, t in zip(values, runs, Wp, Wb, Wt)])
    verdict = (f"Raising the oil cooler effectiveness from {values[0]:g} to {values[-1]:g} "
               f"{'saves' if saving >= 0 else 'costs'} {abs(saving):.2f} % of the aNEDC fuel (thesis 0.3-0.4 %; the "
               f"issue asks for less than 0.6 %). ")
    if local_friction(ctx.graph):
        verdict += (f"Piston friction {'rises' if dp > 0 else 'falls'} by {abs(dp):.2f} % as the liner cools with "
                    f"the coolant, bearing friction {'falls' if db < 0 else 'rises'} by {abs(db):.2f} % as the oil "
                    f"warms (thesis: piston up, bearings down).")
    else:
        d_oil = float(runs[-1].series(sump)[-1] - runs[0].series(sump)[-1])
        verdict += (f"Every friction term of this engine takes the bulk oil's viscosity, so piston and bearing "
                    f"friction move together ({dp:+.2f} % and {db:+.2f} %, the sump oil {d_oil:+.1f} K at the "
                    f"end); the thesis's piston up, bearings down is the local-temperature model's.")
    x = np.array(values)
    plots = {"fuel": xy_lines({"fuel": (x, fuel)}, "oil cooler effectiveness", "aNEDC fuel [g]",
                              "fuel against cooler effectiveness (Fig. 6.18)", markers=True),
             "friction": xy_lines({"piston": (x, 100 * (Wp / Wp[0] - 1)),
                                   "bearings": (x, 100 * (Wb / Wb[0] - 1)), "total": (x, 100 * (Wt / Wt[0] - 1))},
                                  "oil cooler effectiveness", f"friction work change from {values[0]:g} [%]",
                                  "component friction (Fig. 6.19)", markers=True),
             "temperatures": time_lines(runs[0].time, {f"sump oil, {values[0]:g}": runs[0].series(sump) - KELVIN,
                                                       f"sump oil, {values[-1]:g}": runs[-1].series(sump) - KELVIN,
                                                       f"coolant, {values[0]:g}": runs[0].series(cool) - KELVIN,
                                                       f"coolant, {values[-1]:g}": runs[-1].series(cool) - KELVIN},
                                        "temperature [degC]", "oil and coolant warm-up (Fig. 6.17)")}
    return StudyResult(NAME, "Oil cooler effectiveness", rows, verdict, table, plots,
                       definitions=[__doc__.split("Definitions: ")[1].strip()], seconds=clock())
