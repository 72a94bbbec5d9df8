"""Study ``oil-heat-sources``: where the oil's heat comes from over the aNEDC (Section 5.6, Figure 5.10, 7.1).

Definitions: every term of the oil group's balance that crosses into the oil
(links and flows from non-oil nodes, friction dissipated in oil nodes, heat
sources) over the aNEDC from cold, from the solver's exact integrals, is put in
one category by the element and the oil node it enters: ``cooler`` (an
exchanger), ``mist`` (a link or node named mist), ``jets``, ``bearings`` (film
nodes, bearing and big-end oil), ``head`` (valvetrain and head gallery),
``galleries`` (block galleries), ``sump`` (the bulk oil's walls), ``pump``
(the oil pump's heat) and otherwise the node's name. A category's net heat into
the oil over the cycle is the sum of its terms; the shares are of the sum of the
categories whose net heat is positive (the sources; negative ones are sinks).
The main bearing friction heat is the friction work of the crankshaft terms
whose viscosity a bearing film sets (all of it enters the film), as a share of
the sources' heat [%]. In the oil nodes that valvetrain friction heats, the ratio
of the net heat from solid nodes to the friction heat over the cycle [x]. The
jets' heat in the oil's net heat: the same cycle with the jets taking no heat
from the pistons (their oil still flows; the pistons then lose that heat through
the rings and skirt, Section 5.10's engine without jets); the difference of the
oil's net heat over the cycle (all its terms from outside the oil, its storage)
is the part of the jets' heat that stays in the oil [kJ], and its share of the
jets' heat [%].
"""

from __future__ import annotations

from thermograph.studies.plotting import bars
from thermograph.studies.runner import StudyResult, Timer, node_heat, percent, thesis_row
from thermograph.studies.transforms import bulk_oil_node, main_bearing_terms, oil_nodes

NAME = "oil-heat-sources"
CYCLE = "anedc"


def _row(q, v, u):
    return thesis_row(NAME, q, v, u)


def category(g, node: str, kind: str, element: str, sump: str) -> str:
    """The heat-source category of one term of oil node ``node`` (see the module notes)."""
    if kind == "link" and g.links[element].kind == "exchanger":
        return "cooler"
    if kind == "source":
        return f"source {element}"
    low, el = node.lower(), element.lower()
    if "mist" in el or "mist" in low:
        return "mist"
    if "jet" in low:
        return "jets"
    if g.nodes[node].kind == "film" or "bearing" in low or "big_end" in low:
        return "bearings"
    if "valvetrain" in low or "cam" in low or "head" in low:
        return "head"
    if "gallery" in low:
        return "galleries"
    if node == sump:
        return "sump"
    if "pump" in low:
        return "pump"
    return node


def heat_sources(d) -> dict[str, float]:
    """Net heat into the oil over the run by category [J]."""
    from thermograph.simulate.balances import node_terms
    g = d.result.model.graph
    oil = set(oil_nodes(g))
    sump = bulk_oil_node(g)
    out: dict[str, float] = {}
    for x in node_terms(d.result):
        if x.node not in oil or (x.other is not None and x.other in oil):
            continue
        c = category(g, x.node, x.kind, x.name, sump)
        out[c] = out.get(c, 0.0) + x.total
    return out


def valvetrain_structure_ratio(d) -> float:
    """Net heat from solid nodes over friction heat, in the oil nodes valvetrain friction heats [x] (NaN: none)."""
    g = d.result.model.graph
    oil = set(oil_nodes(g))
    friction, structure = node_heat(d, {n for fr in g.frictions.values() if fr.group == "valvetrain"
                                        for n in fr.heat_to if n in oil})
    return structure / friction if friction > 0 else float("nan")


def study(ctx) -> StudyResult:
    clock = Timer()
    model = ctx.study_model()
    d = ctx.run(model, CYCLE, "cold", label="aNEDC")
    cats = heat_sources(d)
    positive = {k: v for k, v in cats.items() if v > 0}
    total = sum(positive.values())
    shares = {k: percent(v, total) for k, v in positive.items()}
    ranked = sorted(shares, key=shares.get, reverse=True)
    jets = shares.get("jets", 0.0)
    nxt = max((v for k, v in shares.items() if k != "jets"), default=0.0)
    rows = ([_row("piston cooling jets share", jets, "%"), _row("jets lead over the next source", jets - nxt, "%")]
            if "jets" in cats else [])  # an engine without jets has no lead of theirs to report
    rows += [_row("heat into the oil from its sources", total / 1e3, "kJ")]
    if "jets" in cats:
        rows += [_row("heat into the oil from the piston cooling jets", cats["jets"] / 1e3, "kJ")]
    rows += [_row("valvetrain oil: heat from the structure over friction heat", valvetrain_structure_ratio(d), "x")]
    se = ctx.study_engine()
    off_cats = None
    if "jet_coupling" in se.knobs and cats.get("jets", 0.0) > 0:
        off = ctx.run(model.with_parameters(**{se.knob("jet_coupling"): 0.0}), CYCLE, "cold", label="jets off")
        off_cats = heat_sources(off)
        kept = sum(cats.values()) - sum(off_cats.values())
        rows += [_row("jets' heat that stays in the oil's net heat", kept / 1e3, "kJ"),
                 _row("jets' heat that stays in the oil's net heat, share", percent(kept, cats["jets"]), "%")]
    mains = main_bearing_terms(ctx.graph)
    if mains:
        rows += [_row("main bearing friction heat, share of the oil's heat", percent(d.friction_of(mains), total),
                      "%")]
    rows += [_row(f"share: {k}", shares[k], "%") for k in ranked if k != "jets"]
    order = sorted(cats, key=cats.get, reverse=True)
    if off_cats is None:
        table = (["category", "net heat into the oil [kJ]", "share of the sources [%]"],
                 [[k, cats[k] / 1e3, shares.get(k)] for k in order])
    else:  # where the jets' heat went: every category with the jets off beside it
        table = (["category", "net heat into the oil [kJ]", "share of the sources [%]", "jets off [kJ]"],
                 [[k, cats[k] / 1e3, shares.get(k), off_cats.get(k, 0.0) / 1e3] for k in order])
    sinks = sorted((k for k, v in cats.items() if v < 0), key=cats.get)
    verdict = (f"Over the aNEDC the oil takes {total / 1e3:.0f} kJ from its sources; the largest is {ranked[0]} with "
               f"{shares[ranked[0]]:.0f} %" + (f", then {ranked[1]} with {shares[ranked[1]]:.0f} %"
                                               if len(ranked) > 1 else "")
               + (f". The piston cooling jets give {jets:.0f} % (thesis 56 %, the largest single source)"
                  if "jets" in cats else ". The engine has no piston cooling jets (on the VIPER the thesis finds them "
                                         "the largest single source, 56 %)")
               + (f"; the biggest sink is {sinks[0]} ({-cats[sinks[0]] / 1e3:.0f} kJ out)." if sinks else ".")
               + (f" Of the jets' {cats['jets'] / 1e3:.0f} kJ, {kept / 1e3:.0f} kJ "
                  f"({percent(kept, cats['jets']):.0f} %) stays in the oil's net heat (thesis 260 of 780 kJ)."
                  if off_cats is not None else ""))
    plots = {"sources": bars({k: cats[k] / 1e3 for k in sorted(cats, key=cats.get, reverse=True)},
                             "net heat into the oil over the aNEDC [kJ]", "oil heat sources and sinks (Fig. 5.10)")}
    return StudyResult(NAME, "Where the oil's heat comes from", rows, verdict, table, plots,
                       definitions=[__doc__.split("Definitions: ")[1].strip()], seconds=clock())
