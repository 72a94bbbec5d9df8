"""Study ``bulk-vs-local``: the coolant plunge with local-temperature and bulk-oil friction (Section 4.8, Fig. 4.20).

Definitions: the ``plunge`` cycle (a 60 K coolant drop imposed on the fully
warm engine at a fixed speed and load) with the bulk coolant held to the trace.
Both models start from the steady state at the cycle's first inputs. The local
model is the workbook's; the bulk-oil model evaluates every friction term's
viscosity at the sump oil temperature (same correlations and indices). For the
total FMEP F(t): rise = F(t) - F(t_plunge); peak rise = its largest value
[kPa]; rise time = time from the plunge start until the rise first reaches half
its peak [s]. The same for the reciprocating group (the piston friction of
Fig. 4.20).
"""

from __future__ import annotations

import numpy as np

from thermograph.studies.plotting import time_lines
from thermograph.studies.runner import NotApplicable, StudyResult, Timer, thesis_row
from thermograph.studies.transforms import bulk_oil_node, coolant_node, local_friction

NAME = "bulk-vs-local"
CYCLE = "plunge"
KELVIN = 273.15


def _row(q, v, u):
    return thesis_row(NAME, q, v, u)


def plunge_start(cycle) -> float:
    for label, a, _ in getattr(cycle, "phases", ()):
        if label == "plunge":
            return float(a)
    return float(cycle.time[0])


def response(t, F, t0) -> tuple[float, float]:
    """(peak rise [unit of F], rise time to half the peak [s]) of F after t0."""
    t, F = np.asarray(t), np.asarray(F)
    F0 = float(np.interp(t0, t, F))
    after = t >= t0
    rise = F[after] - F0
    peak = float(np.max(rise)) if rise.size else float("nan")
    if not rise.size or peak <= 0:
        return peak, float("nan")
    i = int(np.argmax(rise >= 0.5 * peak))
    return peak, float(t[after][i] - t0)


def study(ctx) -> StudyResult:
    clock = Timer()
    if not local_friction(ctx.graph):
        raise NotApplicable(f"study {NAME} compares the local-temperature friction model with the same engine's "
                            "friction at the bulk oil's viscosity (thesis Figure 4.20); this engine's friction terms "
                            f"already take the viscosity of {bulk_oil_node(ctx.graph)} (the bulk-oil model), so "
                            "the two would be one", location=f"engine {ctx.graph.name}")
    cyc = ctx.cycle(CYCLE)
    t0 = plunge_start(cyc)
    se = ctx.study_engine()
    held, bulk_w = se.knob("coolant_imposed"), se.knob("bulk_oil_weight")
    model = ctx.study_model(**{held: 1.0})
    # the fully warm state at the cycle's own first inputs (speed, load, warm coolant), not the workbook's point
    local = ctx.run(model, cyc, "hot", hot_inputs={}, label="local model")
    bulk = ctx.run(model.with_parameters(**{bulk_w: 1.0}), cyc, "hot", hot_inputs={}, label="bulk-oil model")
    out = {}
    for lab, d in (("local", local), ("bulk", bulk)):
        for sig in ("total", "reciprocating"):
            out[lab, sig] = response(d.time, d.series(f"FMEP:{sig}"), t0)
    (pl, tl), (pb, tb) = out["local", "total"], out["bulk", "total"]
    rows = [_row("peak friction rise, local model", pl, "kPa"), _row("peak friction rise, bulk-oil model", pb, "kPa"),
            _row("rise time, local model", tl, "s"), _row("rise time, bulk-oil model", tb, "s"),
            _row("rise time lag of the bulk-oil model", tb - tl, "s"),
            _row("peak rise, local minus bulk", pl - pb, "kPa"),
            _row("peak piston friction rise, local model", out["local", "reciprocating"][0], "kPa"),
            _row("peak piston friction rise, bulk-oil model", out["bulk", "reciprocating"][0], "kPa")]
    table = (["model", "signal", "peak rise [kPa]", "rise time to half peak [s]"],
             [[m, s, *out[m, s]] for m in ("local", "bulk") for s in ("total", "reciprocating")])
    faster = np.isfinite(tl) and (not np.isfinite(tb) or tb > tl)
    verdict = (f"After the 60 K coolant plunge at t = {t0:g} s, total friction rises by {pl:.1f} kPa with the local "
               f"model, half of it within {tl:.0f} s; with the bulk-oil viscosity it rises by {pb:.1f} kPa, half of it "
               f"after {tb:.0f} s. The local model responds {'faster' if faster else 'not faster'} and "
               f"{'more' if pl > pb else 'not more'} than the bulk-oil model (thesis Fig. 4.20: within seconds with "
               f"the local model, later and less with bulk oil).").replace("nan s", "no time (no rise)")
    c = f"T:{coolant_node(ctx.graph)}"
    plots = {"friction": time_lines(local.time, {"total, local": local.series("FMEP:total"),
                                                 "total, bulk oil": bulk.series("FMEP:total"),
                                                 "piston group, local": local.series("FMEP:reciprocating"),
                                                 "piston group, bulk oil": bulk.series("FMEP:reciprocating")},
                                    "FMEP [kPa]", "friction response to the coolant plunge (Fig. 4.20)",
                                    phases=getattr(cyc, "phases", ())),
             "temperatures": time_lines(local.time, {"coolant": local.series(c) - KELVIN,
                                                     "sump oil": local.series("T:sump") - KELVIN
                                                     if "T:sump" in local.result.observables
                                                     else local.series(c) * np.nan},
                                        "temperature [degC]", "coolant trace and oil (Fig. 4.19)")}
    return StudyResult(NAME, "Coolant plunge: local versus bulk-oil friction", rows, verdict, table, plots,
                       definitions=[__doc__.split("Definitions: ")[1].strip()], seconds=clock())
