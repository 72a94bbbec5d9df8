"""Study ``ancillary-pumps``: fuel to drive the pumps over the aNEDC and what 1 kW of external power saves (6.4.3).

Definitions: every auxiliary (pump) term gets its own factor and an external
power ``P_ext`` takes over the pumps' load up to its size
(``fmep_i max(0, 1 - P_ext / P_pumps)``). Fuel to drive a pump is
``fuel(all pumps) - fuel(that pump's factor 0)`` [g] over the aNEDC from cold
(Table 6.1); all pumps together is the run with every factor 0. The saving of
1 kW is ``(fuel - fuel(P_ext = 1000 W)) / fuel`` [%]: the external source drives
the pumps, never more than their load. A pump's heat (oil pump into the oil,
coolant pump into the coolant) goes with its load, as the thesis removes the
load from the crankshaft.
"""

from __future__ import annotations

import numpy as np

from thermograph.studies.plotting import time_lines
from thermograph.studies.runner import StudyResult, Timer, percent, require_fuel, thesis_row

NAME = "ancillary-pumps"
CYCLE = "anedc"
EXTERNAL_W = 1000.0


def _row(q, v, u):
    return thesis_row(NAME, q, v, u)


def _label(term: str) -> str:
    return term.replace("_", " ")


def study(ctx) -> StudyResult:
    clock = Timer()
    require_fuel(ctx.graph, NAME)
    se = ctx.study_engine()
    factors, p_ext = se.knob("pump_factors"), se.knob("P_external_pumps")
    model = ctx.study_model()
    base = ctx.run(model, CYCLE, "cold", label="engine-driven pumps")
    single = {t: ctx.run(model.with_parameters(**{k: 0.0}), CYCLE, "cold", label=f"without {t}")
              for t, k in factors.items()}
    none = ctx.run(model.with_parameters(**{k: 0.0 for k in factors.values()}), CYCLE, "cold", label="no pumps")
    ext = ctx.run(model.with_parameters(**{p_ext: EXTERNAL_W}), CYCLE, "cold", label="1 kW drives the pumps")
    rows = []
    for t, d in single.items():
        rows.append(_row(f"fuel to drive the {_label(t)}", base.fuel_g - d.fuel_g, "g"))
    f_all = base.fuel_g - none.fuel_g
    s_ext = percent(base.fuel_g - ext.fuel_g, base.fuel_g)
    rows += [_row("fuel to drive all pumps", f_all, "g"),
             _row("fuel to drive all pumps, share of cycle fuel", percent(f_all, base.fuel_g), "%"),
             _row("fuel saving of 1 kW driving the pumps", s_ext, "%")]
    t = base.time
    P = {_label(n): base.series(f"P:{n}") for n in factors}
    P_tot = np.sum(list(P.values()), axis=0)
    covered = percent(float(np.trapezoid(np.minimum(P_tot, EXTERNAL_W), t)), float(np.trapezoid(P_tot, t)))
    table = (["pump", "work [kJ]", "mean power [W]", "peak power [W]", "fuel to drive it [g]", "share of fuel [%]"],
             [[_label(n), base.friction_J[n] / 1e3, base.friction_J[n] / (t[-1] - t[0]), float(np.max(P[_label(n)])),
               base.fuel_g - single[n].fuel_g, percent(base.fuel_g - single[n].fuel_g, base.fuel_g)]
              for n in factors])
    verdict = (f"Driving the pumps ({', '.join(_label(n) for n in factors)}) costs {f_all:.1f} g of the "
               f"{base.fuel_g:.0f} g of aNEDC fuel ({percent(f_all, base.fuel_g):.1f} %; thesis Table 6.1 "
               f"8.8 + 21 + 4.3 g). {EXTERNAL_W:g} W of external power covers {covered:.0f} % of the pump work and "
               f"saves {s_ext:.2f} % of fuel (thesis 4.7 %).")
    plots = {"pump_power": time_lines(t, {**P, "all pumps": P_tot}, "pump power [W]",
                                      "power to drive the pumps over the aNEDC (thesis Fig. 4.4)")}
    return StudyResult(NAME, "Ancillary pumps", rows, verdict, table, plots,
                       definitions=[__doc__.split("Definitions: ")[1].strip()], seconds=clock())
