"""Study ``hot-vs-cold``: aNEDC fuel from an ambient (cold) start and from the fully warm state (Section 6.3.2).

Definitions: cold-start fuel and hot-start fuel are the fuel over the aNEDC [kg]
from every node at ambient and from the steady state at the workbook's hot-start
point; the cold-start penalty is ``(cold - hot) / cold`` [%] (the thesis's
"4.4 % reduction compared to 0.72 kg"). Diagnostics of the penalty: the time the
bulk oil of the cold start takes to reach 90 degC, the fully warm reference of
the viscosity ratios [s]; the time after which the cold start's bulk oil stays
within 5 K below the hot start's at the same time of the cycle [s] (the other
reading of the thesis's "below the fully warm state": at the sump's 105-110 degC
5 K is about 10 % of the oil's viscosity); the coolant's time to 90 degC, the
shipped engines' thermostat start-to-open temperature [s]; the cold start's fuel over the urban
part (the four ECE-15 cycles, 0-780 s) and the extra-urban part (780-1180 s) [kg]
(trapezoidal rule on the fuel signal, split at the cycle's phase boundary); the
crankshaft group's cold-start penalty, the largest difference of its FMEP between
the cold and the hot start at the same time of the cycle [kPa]; the main bearings'
share of the cold start's friction work and of its rubbing friction work (every
group but the pumps) [%] (the crankshaft terms whose viscosity a bearing film sets).
"""

from __future__ import annotations

import numpy as np

from thermograph.errors import GraphError
from thermograph.graph.elements import FRICTION_GROUPS
from thermograph.simulate.crossing import settles_below
from thermograph.studies.plotting import cumulative_lines, time_lines
from thermograph.studies.runner import StudyResult, Timer, interpolate_crossing, percent, require_fuel, thesis_row
from thermograph.studies.transforms import FULLY_WARM_K, bulk_oil_node, coolant_node, main_bearing_terms

NAME = "hot-vs-cold"
CYCLE = "anedc"


def _row(q, v, u):
    return thesis_row(NAME, q, v, u)


def penalty(cold, hot) -> float:
    """Cold-start penalty ``(cold - hot) / cold`` of the cycle fuel [%]."""
    return percent(cold.fuel_g - hot.fuel_g, cold.fuel_g)


def time_to_fully_warm(d, node: str | None = None) -> float:
    """First time ``node`` (default: the bulk oil) of run ``d`` reaches 90 degC, the reference of the viscosity
    ratios (Section 3.9) [s]; NaN if it never does."""
    T = d.series(f"T:{node or bulk_oil_node(d.result.model.graph)}")
    return interpolate_crossing(d.time, T, FULLY_WARM_K)


#: How far below the hot start a node may be and count as fully warm [K]. At the sump's 105-110 degC the Ford
#: 913c oil's viscosity changes by B / (T - C)^2 = 2.0 % per K (Vogel, Table 4.4), so 5 K is about 10 %.
JOIN_HOT_K = 5.0


def time_to_join_hot(cold, hot, node: str | None = None, within: float = JOIN_HOT_K) -> float:
    """Time [s] after which ``node`` (default: the bulk oil) of run ``cold`` stays less than ``within`` K below
    the same node of run ``hot`` at the same time of the cycle, interpolated linearly between the cold run's
    samples (the hot run's interpolated onto them).

    The cold run's first time if it is never that far behind, NaN if it still is at its last sample. Being ahead
    of the hot start (an overshoot) counts as joined.
    """
    name = f"T:{node or bulk_oil_node(cold.result.model.graph)}"
    lag = np.interp(cold.time, hot.time, hot.series(name)) - cold.series(name)
    return settles_below(cold.time, lag, within)


def coolant_time_to_fully_warm(d) -> float | None:
    """:func:`time_to_fully_warm` of the bulk coolant [s] (the shipped thermostats' start-to-open); None when the
    engine has no coolant fluid."""
    try:
        return time_to_fully_warm(d, coolant_node(d.result.model.graph))
    except GraphError:
        return None


def _oil_sentence(t: float) -> str:
    return ("its bulk oil does not reach 90 degC within the cycle" if np.isnan(t) else
            f"its bulk oil reaches 90 degC after {t:.0f} s")


def _join_sentence(t: float) -> str:
    return (f"is still more than {JOIN_HOT_K:g} K below the hot start's at the end" if np.isnan(t) else
            f"stays within {JOIN_HOT_K:g} K of the hot start's after {t:.0f} s")


def fuel_by_part(d, cycle) -> tuple[float, float] | None:
    """Fuel of run ``d`` before and after the start of the cycle's extra-urban phase ``EUDC`` [g]; None if the
    cycle has no such phase or the run stops before its end."""
    start, end = next(((a, b) for name, a, b in getattr(cycle, "phases", ()) if name == "EUDC"), (None, None))
    if start is None or d.time[-1] < end - 1e-9:
        return None
    tt = np.union1d(d.time, [start])  # the boundary as a sample of both parts
    ff = np.interp(tt, d.time, d.series("fuel"))
    before, after = tt <= start, tt >= start
    return float(np.trapezoid(ff[before], tt[before])), float(np.trapezoid(ff[after], tt[after]))


def study(ctx) -> StudyResult:
    clock = Timer()
    require_fuel(ctx.graph, NAME)
    model = ctx.study_model()  # the study engine at its neutral knobs is the engine as built
    cold = ctx.run(model, CYCLE, "cold", label="cold start")
    hot = ctx.run(model, CYCLE, "hot", label="hot start")
    pen = penalty(cold, hot)
    fw_c, fw_h = cold.friction_total_J / 1e3, hot.friction_total_J / 1e3
    rows = [_row("cold-start fuel", cold.fuel_g / 1e3, "kg"), _row("hot-start fuel", hot.fuel_g / 1e3, "kg"),
            _row("cold-start penalty", pen, "%"), _row("friction work, cold start", fw_c, "kJ"),
            _row("friction work, hot start", fw_h, "kJ"),
            _row("extra friction work of the cold start", fw_c - fw_h, "kJ")]
    mains = main_bearing_terms(ctx.graph)
    t_join = time_to_join_hot(cold, hot)
    rows += [_row("time for the bulk oil to reach 90 degC", time_to_fully_warm(cold), "s"),
             _row(f"time for the bulk oil to stay within {JOIN_HOT_K:g} K of the hot start", t_join, "s")]
    t_coolant = coolant_time_to_fully_warm(cold)
    if t_coolant is not None:  # an engine without a coolant fluid has no such row
        rows += [_row("time for the coolant to reach 90 degC", t_coolant, "s")]
    parts = fuel_by_part(cold, ctx.cycle(CYCLE))
    if parts is not None:
        rows += [_row("cold-start fuel over the urban part (0-780 s)", parts[0] / 1e3, "kg"),
                 _row("cold-start fuel over the extra-urban part (780-1180 s)", parts[1] / 1e3, "kg")]
    if "crankshaft" in cold.groups_J:
        crank_hot = np.interp(cold.time, hot.time, hot.series("FMEP:crankshaft"))
        rows += [_row("crankshaft friction penalty of the cold start, highest",
                      float(np.max(cold.series("FMEP:crankshaft") - crank_hot)), "kPa")]
    if mains:
        rows += [_row("main bearings' share of the cold-start friction work", percent(cold.friction_of(mains),
                                                                                      cold.friction_total_J), "%"),
                 _row("main bearings' share of the cold-start rubbing friction work",
                      percent(cold.friction_of(mains), cold.rubbing_J), "%")]
    found = set(cold.groups_J) | set(hot.groups_J)  # in the order every other table gives the friction groups
    groups = [grp for grp in FRICTION_GROUPS if grp in found] + sorted(found - set(FRICTION_GROUPS))
    table = (["friction group", "cold start [kJ]", "hot start [kJ]", "cold / hot"],
             [[grp, cold.groups_J.get(grp, 0) / 1e3, hot.groups_J.get(grp, 0) / 1e3,
               cold.groups_J.get(grp, 0) / hot.groups_J[grp] if hot.groups_J.get(grp) else None] for grp in groups])
    share_fric = percent(fw_c - fw_h, fw_c)
    verdict = (f"Over the aNEDC the engine uses {cold.fuel_g / 1e3:.3f} kg of fuel from a cold start and "
               f"{hot.fuel_g / 1e3:.3f} kg fully warm: the cold start costs {pen:.1f} % "
               f"({'inside' if 3.5 <= pen <= 5.5 else 'outside'} the 3.5-5.5 % band around the thesis's 4.5 %). "
               f"The cold start does {fw_c - fw_h:.0f} kJ more friction work ({share_fric:.0f} % of its "
               f"{fw_c:.0f} kJ); {_oil_sentence(time_to_fully_warm(cold))} and {_join_sentence(t_join)} "
               f"(thesis: below fully warm for about 1100 s).")
    plots = {"fuel_cumulative": cumulative_lines(cold.time, {"cold start": cold.series("fuel"),
                                                             "hot start": hot.series("fuel")},
                                                 "cumulative fuel [g]", "aNEDC fuel (thesis Fig. 6.8)"),
             "friction": time_lines(cold.time, {"cold start": cold.series("FMEP:total"),
                                                "hot start": hot.series("FMEP:total")},
                                    "total FMEP [kPa]", "friction penalty of the cold start (thesis Fig. 6.9)")}
    return StudyResult(NAME, "Hot versus cold start over the aNEDC", rows, verdict, table, plots,
                       definitions=[__doc__.split("Definitions: ")[1].strip()], seconds=clock())
