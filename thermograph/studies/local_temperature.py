"""Study ``local-temperature``: +10 K on the mid-stroke liner versus +10 K on the bearing oil (Sections 4.7, 7.1).

Definitions: a 1500 s fixed-speed warm-up at 2000 rev/min and 30 N m from a cold
start (the thesis's Figure 4.16 warm-up is at 2000 rev/min; 30 N m is the light
load of its fully warm friction figures and the workbook's hot-start point).
In one variant the viscosity temperature of the piston terms (those evaluated at
the mid-stroke liner) is raised by 10 K; in the other that of the bearing terms
(evaluated at the main bearing film, which the bearing feed supplies). Only the
temperature the viscosity sees changes, as in the thesis's "raised by 10 degC
over the value recorded during normal running"; heat flows follow the changed
friction. Friction reduction is ``(W_f - W_f,variant) / W_f`` [%] of the total
friction work over the 1500 s.
"""

from __future__ import annotations

from thermograph.studies.plotting import time_lines
from thermograph.studies.runner import NotApplicable, StudyResult, Timer, percent, thesis_row
from thermograph.studies.transforms import bulk_oil_node, local_friction, piston_terms, temperature_nodes

NAME = "local-temperature"
SPEED_RPM, TORQUE_NM, SECONDS = 2000.0, 30.0, 1500.0
OFFSET_K = 10.0


def _row(q, v, u):
    return thesis_row(NAME, q, v, u)


def _liners(g) -> str:
    """The node or nodes whose temperature the piston terms' viscosity follows (one per cylinder in multi mode)."""
    nodes = temperature_nodes(g, piston_terms(g))
    return nodes[0] if len(nodes) == 1 else f"{len(nodes)} liners' ({', '.join(nodes)})"


def study(ctx) -> StudyResult:
    clock = Timer()
    g = ctx.graph
    if not local_friction(g):
        raise NotApplicable(f"study {NAME} raises the viscosity temperature of the piston terms at the mid-stroke "
                            "liner and of the bearing terms at the bearing film, the local-temperature friction "
                            "model's (thesis Chapter 4); this engine has no friction row at a liner and a film (its "
                            f"terms take the viscosity of {bulk_oil_node(g)}, the bulk-oil model), so there are not "
                            "two places to warm", location=f"engine {g.name}")
    cycle = f"fixed:{SPEED_RPM:g}:{TORQUE_NM:g}:{SECONDS:g}"
    se = ctx.study_engine()
    k_liner, k_bear = se.knob("dT_viscosity_liner"), se.knob("dT_viscosity_bearings")
    model = ctx.study_model()
    base = ctx.run(model, cycle, "cold", label="normal")
    liner = ctx.run(model.with_parameters(**{k_liner: OFFSET_K}), cycle, "cold", label="+10 K liner")
    bear = ctx.run(model.with_parameters(**{k_bear: OFFSET_K}), cycle, "cold", label="+10 K bearings")
    W0 = base.friction_total_J
    r_l = percent(W0 - liner.friction_total_J, W0)
    r_b = percent(W0 - bear.friction_total_J, W0)
    rows = [_row("friction reduction, +10 K on the mid-stroke liner", r_l, "%"),
            _row("friction reduction, +10 K on the bearing oil", r_b, "%"),
            _row("liner advantage (liner minus bearing reduction)", r_l - r_b, "%"),
            _row("friction work of the warm-up", W0 / 1e3, "kJ")]
    groups = sorted(base.groups_J)
    table = (["friction group", "normal [kJ]", "+10 K liner [kJ]", "+10 K bearings [kJ]"],
             [[grp, base.groups_J[grp] / 1e3, liner.groups_J[grp] / 1e3, bear.groups_J[grp] / 1e3]
              for grp in groups])
    verdict = (f"In a {SECONDS:g} s warm-up at {SPEED_RPM:g} rev/min and {TORQUE_NM:g} N m, +10 K on the "
               f"viscosity temperature of the {_liners(g)} terms cuts friction work by {r_l:.2f} %, +10 K on the "
               f"bearing oil by {r_b:.2f} % (thesis 2.3 % and 1.2 %): the liner is "
               f"{'the better' if r_l > r_b else 'not the better'} place to raise temperature.")
    plots = {"friction": time_lines(base.time, {"normal": base.series("FMEP:total"),
                                                "+10 K liner": liner.series("FMEP:total"),
                                                "+10 K bearings": bear.series("FMEP:total")},
                                    "total FMEP [kPa]", "warm-up friction (thesis Fig. 4.18)")}
    return StudyResult(NAME, "Local temperature: liner versus bearing oil", rows, verdict, table, plots,
                       definitions=[__doc__.split("Definitions: ")[1].strip()], seconds=clock())
