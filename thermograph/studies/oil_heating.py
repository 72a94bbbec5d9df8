"""Study ``oil-heating``: supplementary heat into the sump oil, 0-1500 W, over the aNEDC (Section 6.4.4).

Definitions: a heater puts a constant power P into the bulk (sump) oil for the
whole cycle from a cold start. Fuel benefit is ``(fuel(0 W) - fuel(P)) / fuel(0 W)``
[%] against the standard engine without heater. Retained share is
``(S_oil(P) - S_oil(0 W)) / (P t_cycle)`` [%]: the extra heat stored in the oil
nodes at the end of the cycle (sum of C dT of the oil group's state nodes, from
the energy audit) over the heat the heater put in; the rest left the oil by
changed exchanges with the structure, the coolant (oil cooler) and the ambient
(less friction heat counts too). The time-resolved share
``(S_oil(P, t) - S_oil(0 W, t)) / (P t)`` is plotted and its mean over the cycle
reported beside it, with the time it falls through 30 % (the thesis's figure).
The oil's heat capacity is the sum of C of the oil group's state nodes [kJ/K]; the
sump oil's rise is the heated run's bulk oil temperature minus the unheated one's
at the end of the cycle [K]. The oil group's balance closure
``|heat in - storage| / heat in`` is reported for every run. The mist-decoupled
engine has the crankcase mist links to the walls removed; its benefit is also
measured against the standard engine at 0 W. Power for 1 % is the linear
interpolation of benefit against P at 1 %.
"""

from __future__ import annotations

import numpy as np

from thermograph.simulate.crossing import settles_below
from thermograph.studies.plotting import time_lines, xy_lines
from thermograph.studies.runner import StudyResult, Timer, interpolate_crossing, percent, require_fuel, thesis_row
from thermograph.studies.transforms import bulk_oil_node

NAME = "oil-heating"
CYCLE = "anedc"
POWERS = (0.0, 250.0, 500.0, 750.0, 1000.0, 1500.0)
KELVIN = 273.15


def _row(q, v, u):
    return thesis_row(NAME, q, v, u)


def oil_balance(d) -> dict:
    """The oil group's cycle balance [J]: heat in by label, storage, and closure."""
    from thermograph.simulate.balances import node_terms
    from thermograph.simulate.heat_paths import oil_heat_sources
    oil = oil_heat_sources(d.result, node_terms(d.result))
    heat_in, storage = oil["in"] * 1e3, oil["storage"] * 1e3
    scale = max(abs(heat_in), abs(storage), sum(abs(v) for v in oil["terms"].values()) * 1e3, 1.0)
    return {"terms": {k: v * 1e3 for k, v in oil["terms"].items()}, "in": heat_in, "storage": storage,
            "closure_relative": abs(heat_in - storage) / scale, "exact": oil["exact"]}


def _oil_states(d) -> list[tuple[int, float]]:
    """(state index, heat capacity [J/K]) of the oil group's state nodes of run ``d``'s model."""
    m = d.result.model
    return [(i, float(c)) for i, (s, c) in enumerate(zip(m.states, m.capacities())) if m.graph.nodes[s].group == "oil"]


def oil_storage(d) -> np.ndarray:
    """Heat stored in the oil group's state nodes since the start, over time: sum of C (T(t) - T(0)). [J]"""
    r = d.result
    out = np.zeros(len(r.time))
    for i, c in _oil_states(d):
        out += c * (r.T[i] - r.T[i][0])
    return out


def retained_over_time(d0, d, power: float) -> np.ndarray:
    """Share of the heater's energy so far that the oil still holds, over time [%] (NaN at t = 0)."""
    t = d.time - d.time[0]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(t > 0, 100.0 * (oil_storage(d) - oil_storage(d0)) / (power * t), np.nan)


def retained_at_end(d0, d, power: float) -> float:
    """Extra heat in the oil at the end of run ``d`` over ``d0``, as a share of the heater's energy [%]."""
    duration = float(d0.time[-1] - d0.time[0])
    return percent(oil_balance(d)["storage"] - oil_balance(d0)["storage"], power * duration)


def oil_capacity(d) -> float:
    """Heat capacity of the oil group's state nodes of run ``d``'s model, sum of C [J/K]."""
    return sum(c for _, c in _oil_states(d))


def heater_run(ctx, model, knob, power, label, start="cold", inputs=None):
    """The aNEDC with the heater knob at ``power`` [W] (a parameter or an input of the study engine)."""
    if knob.kind == "parameter":
        return ctx.run(model.with_parameters(**{knob.name: power}), CYCLE, start, inputs=inputs, label=label)
    return ctx.run(model, CYCLE, start, inputs={**(inputs or {}), knob.name: power}, label=label)


def sweep(ctx, model, knob, powers):
    return [heater_run(ctx, model, knob, p, f"{p:g} W") for p in powers]


def study(ctx, powers=POWERS) -> StudyResult:
    clock = Timer()
    require_fuel(ctx.graph, NAME)
    powers = tuple(float(p) for p in powers)
    if powers[0] != 0.0:
        raise ValueError("the sweep starts at 0 W (the reference)")
    se = ctx.study_engine()
    knob, mist = se.knob("heater"), se.knob("mist_coupling")
    model = ctx.study_model()
    std = sweep(ctx, model, knob, powers)
    dec = sweep(ctx, model.with_parameters(**{mist: 0.0}), knob, powers)
    f0 = std[0].fuel_g
    ben_s = np.array([percent(f0 - d.fuel_g, f0) for d in std])
    ben_d = np.array([percent(f0 - d.fuel_g, f0) for d in dec])
    ben_d_own = np.array([percent(dec[0].fuel_g - d.fuel_g, dec[0].fuel_g) for d in dec])
    bal_s, bal_d = [oil_balance(d) for d in std], [oil_balance(d) for d in dec]

    def retained(runs):
        return np.array([retained_at_end(runs[0], d, p) if p else np.nan for d, p in zip(runs, powers)])

    ret_s, ret_d = retained(std), retained(dec)
    k_plot = (powers.index(1000.0) if 1000.0 in powers else len(powers) - 1)
    share_t = retained_over_time(std[0], std[k_plot], powers[k_plot])
    share_t_d = retained_over_time(dec[0], dec[k_plot], powers[k_plot])
    notes = []
    sump = f"T:{bulk_oil_node(ctx.graph)}"
    c_oil = oil_capacity(std[0])
    rise = float(std[k_plot].series(sump)[-1] - std[0].series(sump)[-1])
    duration = float(std[0].time[-1] - std[0].time[0])

    def power_for_one_percent(ben, label):
        if ben[0] >= 1.0:
            return 0.0
        p = interpolate_crossing(powers, ben, 1.0)
        if np.isfinite(p) or len(powers) < 2 or ben[-1] <= ben[-2]:
            return p
        # not reached in the sweep: the benefit is close to linear in P, extend the last segment
        p = powers[-1] + (1.0 - ben[-1]) * (powers[-1] - powers[-2]) / (ben[-1] - ben[-2])
        notes.append(f"Power for 1 % ({label}) is not reached within {powers[-1]:g} W: {p:.0f} W is the linear "
                     f"extrapolation of the last two points.")
        return p

    p1_s = power_for_one_percent(ben_s, "standard mist")
    p1_d = power_for_one_percent(ben_d, "mist decoupled")
    at = {p: i for i, p in enumerate(powers)}
    k1 = at.get(1000.0)
    rows = [_row("fuel benefit of 1 kW into the sump", ben_s[k1] if k1 is not None else None, "%"),
            _row("share of 1 kW retained in the oil", ret_s[k1] if k1 is not None else None, "%"),
            _row("fuel benefit of 1 kW, mist decoupled", ben_d[k1] if k1 is not None else None, "%"),
            _row("share of 1 kW retained in the oil, mist decoupled", ret_d[k1] if k1 is not None else None, "%"),
            _row(f"cycle mean of the share retained, {powers[k_plot]:g} W", float(np.nanmean(share_t)), "%"),
            _row(f"cycle mean of the share retained, {powers[k_plot]:g} W, mist decoupled",
                 float(np.nanmean(share_t_d)), "%"),
            _row(f"time the share retained, {powers[k_plot]:g} W, falls through 30 %",
                 settles_below(std[0].time, share_t, 30.0), "s"),
            _row("heat capacity of the oil", c_oil / 1e3, "kJ/K"),
            _row(f"sump oil rise at the end, {powers[k_plot]:g} W", rise, "K"),
            _row("fuel benefit of decoupling the mist alone", ben_d[0], "%"),
            _row("power for 1 % fuel", p1_s, "W"), _row("power for 1 % fuel, mist decoupled", p1_d, "W"),
            _row("power for 1 % lowered by decoupling the mist",
                 p1_s - p1_d if np.isfinite(p1_s) and np.isfinite(p1_d) else None, "W"),
            _row("largest oil balance closure error", max(b["closure_relative"] for b in bal_s + bal_d), "")]
    table = (["heater [W]", "fuel [g]", "benefit [%]", "retained [%]", "fuel, mist decoupled [g]",
              "benefit, mist decoupled [%]", "benefit vs decoupled at 0 W [%]", "retained, mist decoupled [%]",
              "final sump oil [degC]", "final sump oil, decoupled [degC]"],
             [[p, s.fuel_g, bs, rs if np.isfinite(rs) else None, d.fuel_g, bd, bo, rd if np.isfinite(rd) else None,
               float(s.series(f"T:{bulk_oil_node(ctx.graph)}")[-1] - KELVIN),
               float(d.series(f"T:{bulk_oil_node(ctx.graph)}")[-1] - KELVIN)]
              for p, s, d, bs, bd, bo, rs, rd in zip(powers, std, dec, ben_s, ben_d, ben_d_own, ret_s, ret_d)])
    if k1 is not None:
        where = {k: (bal_s[k1]["terms"].get(k, 0.0) - bal_s[0]["terms"].get(k, 0.0)) / 1e3
                 for k in sorted(set(bal_s[k1]["terms"]) | set(bal_s[0]["terms"]))}
        notes.append("Change of each oil heat term at 1 kW against 0 W [kJ]: "
                     + "; ".join(f"{k}: {round(v) or 0:+d}" for k, v in where.items()))  # no "-0"
    b1 = ben_s[k1] if k1 is not None else float("nan")
    r1 = ret_s[k1] if k1 is not None else float("nan")
    lower = np.isfinite(p1_s) and np.isfinite(p1_d) and p1_d < p1_s
    verdict = (f"1 kW into the sump oil saves {b1:.2f} % of the aNEDC fuel (thesis just under 1 %; band 0.6-1.3 %) "
               f"and {r1:.0f} % of the added heat is still in the oil at the end (thesis about 30 %; band 20-40 %): "
               f"the sump oil ends {rise:.1f} K above the unheated run's, where keeping 30 % of "
               f"{powers[k_plot]:g} W to the end would take the oil's {c_oil / 1e3:.1f} kJ/K "
               f"{0.3 * powers[k_plot] * duration / c_oil:.0f} K above it. "
               f"1 % of fuel needs {p1_s:.0f} W with the standard mist and {p1_d:.0f} W with the mist decoupled "
               f"from the crankcase walls (thesis 1 kW and about 350 W): decoupling "
               f"{'lowers' if lower else 'does not lower'} the power needed"
               + (f" (beyond {powers[-1]:g} W extrapolated)." if any("extrapolation" in n for n in notes) else ".")
               ).replace("nan W", "more than the largest power swept")
    i_plot = k1 if k1 is not None else len(powers) - 1
    plots = {"benefit": xy_lines({"standard mist": (np.array(powers), ben_s), "mist decoupled": (np.array(powers),
                                                                                                   ben_d)},
                                 "heater power [W]", "fuel benefit [%]", "fuel benefit of sump heating (Fig. 6.21)",
                                 markers=True, hline=1.0, hline_label="1 % of fuel (the power for 1 %)"),
             "retained": xy_lines({"standard mist": (np.array(powers[1:]), ret_s[1:]),
                                   "mist decoupled": (np.array(powers[1:]), ret_d[1:])},
                                  "heater power [W]", "retained in the oil [%]",
                                  "share of the added heat retained in the oil at the end of the cycle",
                                  markers=True, from_zero=True),
             "retained_over_time": time_lines(std[0].time, {"standard mist": share_t, "mist decoupled": share_t_d},
                                              "retained in the oil [%]",
                                              f"share of the heat of {powers[k_plot]:g} W still in the oil (Fig. 6.23)"),
             "sump_oil": time_lines(std[0].time, {"0 W": std[0].series(sump) - KELVIN,
                                                  f"{powers[i_plot]:g} W": std[i_plot].series(sump) - KELVIN,
                                                  f"{powers[i_plot]:g} W, mist decoupled":
                                                      dec[i_plot].series(sump) - KELVIN},
                                    "sump oil [degC]", "sump oil temperature (Fig. 6.22)")}
    return StudyResult(NAME, "Supplementary oil heating", rows, verdict, table, plots,
                       definitions=[__doc__.split("Definitions: ")[1].strip()], notes=notes, seconds=clock())
