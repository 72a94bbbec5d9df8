"""Graph transforms the studies apply to an engine before compiling it.

Every transform copies the :class:`~thermograph.graph.EngineGraph` it is given
(the original is never changed), finds what it acts on from the graph itself
(node names and kinds, node groups, friction groups, ``viscosity_node``) and
raises :class:`~thermograph.errors.GraphError` naming what is missing when the
engine lacks it. Numeric knobs are added as parameters, so a sweep is
``CompiledModel.with_parameters`` on one compiled variant, never a recompile.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import sympy as sp
from sympy.core.function import AppliedUndef

from thermograph.errors import GraphError
from thermograph.graph.elements import Friction, Link, temperature_symbol
from thermograph.graph.validation import temperatures_read
from thermograph.studies.runner import PUMP_GROUP

R = dict(real=True)


def _sym(name: str) -> sp.Symbol:
    return sp.Symbol(name, **R)


# ---------------------------------------------------------------------------------------------------- finders
def bulk_oil_node(g) -> str:
    """The bulk oil: a node named ``sump``, else the largest well-mixed fluid of the ``oil`` group."""
    if "sump" in g.nodes and g.nodes["sump"].kind in ("fluid", "boundary"):
        return "sump"
    oil = [n for n in g.nodes.values() if n.kind == "fluid" and n.group == "oil"]
    if not oil:
        raise GraphError("the engine has no bulk oil: expected a fluid node named 'sump' or a fluid node of "
                         "group 'oil'", location=f"engine {g.name}")
    return oil[0].name


def coolant_node(g) -> str:
    """The bulk coolant: a fluid node named ``coolant``, else the first fluid node of group ``coolant``."""
    if "coolant" in g.nodes and g.nodes["coolant"].kind == "fluid":
        return "coolant"
    cool = [n for n in g.nodes.values() if n.kind == "fluid" and n.group == "coolant"]
    if not cool:
        raise GraphError("the engine has no bulk coolant: expected a fluid node named 'coolant' or a fluid node "
                         "of group 'coolant'", location=f"engine {g.name}")
    return cool[0].name


def oil_nodes(g) -> list[str]:
    """Nodes of the oil group (``oil``), boundaries excluded."""
    out = [n.name for n in g.nodes.values() if n.group == "oil" and n.kind != "boundary"]
    if not out:
        raise GraphError("the engine has no node of group 'oil'", location=f"engine {g.name}")
    return out


def mist_links(g) -> list[str]:
    """Links between the oil and the engine structure through the crankcase mist.

    A link qualifies when one end is an oil node and the other a solid, and
    either the link's or the oil node's name contains ``mist`` (VIPER's
    ``mist_<wall>`` links into ``crankcase_mist``; the demo's ``mist_*`` links
    into the sump).
    """
    oil = set(oil_nodes(g))
    out = []
    for lk in g.links.values():
        ends = (lk.a, lk.b)
        o = [e for e in ends if e in oil]
        s = [e for e in ends if e in g.nodes and g.nodes[e].kind == "solid"]
        if len(o) == 1 and len(s) == 1 and ("mist" in lk.name.lower() or "mist" in o[0].lower()):
            out.append(lk.name)
    if not out:
        raise GraphError("no crankcase mist links found: expected links between an oil node and a solid whose "
                         "name (or the oil node's) contains 'mist'", location=f"engine {g.name}")
    return out


def oil_cooler_link(g) -> Link:
    """The oil-coolant exchanger: an ``exchanger`` link between an oil node and a coolant node."""
    for lk in g.links.values():
        if lk.kind != "exchanger":
            continue
        groups = {g.nodes[lk.a].group, g.nodes[lk.b].group}
        if groups == {"oil", "coolant"}:
            return lk
    raise GraphError("the engine has no oil cooler: expected an exchanger link between a node of group 'oil' "
                     "and a node of group 'coolant'", location=f"engine {g.name}")


def cooler_effectiveness_parameter(g) -> str:
    """Name of the parameter that is the oil cooler's effectiveness (a numeric base parameter)."""
    lk = oil_cooler_link(g)
    eps = lk.params.get("effectiveness")
    if isinstance(eps, sp.Symbol) and eps.name in g.parameters and g.parameters[eps.name].value.is_Number:
        return eps.name
    raise GraphError(f"the oil cooler's effectiveness must be a numeric parameter to be swept, found {eps}",
                     location=f"link {lk.name}")


def film_nodes(g) -> list[str]:
    return [n.name for n in g.nodes.values() if n.kind == "film"]


def _at_film(g) -> list[str]:
    films = set(film_nodes(g))
    return [fr.name for fr in g.frictions.values() if fr.viscosity_node in films]


def _at_liner(g) -> list[str]:
    return [fr.name for fr in g.frictions.values() if fr.group == "reciprocating" and fr.viscosity_node
            and fr.viscosity_node in g.nodes and g.nodes[fr.viscosity_node].kind == "solid"]


def bearing_terms(g) -> list[str]:
    """Friction terms whose viscosity is set by a bearing oil film (main bearings, big ends)."""
    out = _at_film(g)
    if not out:
        raise GraphError("no bearing friction terms: expected friction rows whose viscosity node is a film node",
                         location=f"engine {g.name}")
    return out


def main_bearing_terms(g) -> list[str]:
    """Crankshaft friction terms whose viscosity a bearing film sets (the main bearings); empty if none."""
    films = set(film_nodes(g))
    return [fr.name for fr in g.frictions.values() if fr.group == "crankshaft" and fr.viscosity_node in films]


def piston_terms(g) -> list[str]:
    """Reciprocating friction terms whose viscosity is set by a structure (liner) node: the piston assembly."""
    out = _at_liner(g)
    if not out:
        raise GraphError("no piston friction terms: expected reciprocating friction rows whose viscosity node is "
                         "a solid (the mid-stroke liner)", location=f"engine {g.name}")
    return out


#: The PNH correlations that say what a term models (Eq. 4.4-4.9 and the legacy Eq. 3.27-3.32), for engines
#: whose friction terms all take the bulk oil's viscosity and so cannot be told apart by their viscosity node.
PISTON_CORRELATIONS = frozenset({"piston_skirt_fmep", "piston_ring_fmep", "ring_gas_loading_fmep"})
BEARING_CORRELATIONS = frozenset({"crankshaft_main_bearing_fmep", "big_end_bearing_fmep"})


def _calls(expr) -> set[str]:
    return {type(f).__name__ for f in sp.sympify(expr).atoms(AppliedUndef)}


def local_friction(g) -> bool:
    """Whether the engine has the local-temperature friction model (Chapter 4): piston terms at a liner (solid)
    node and bearing terms at a film node."""
    return bool(_at_liner(g)) and bool(_at_film(g))


def piston_assembly_terms(g) -> list[str]:
    """The piston assembly's friction terms (skirt, rings): :func:`piston_terms` under the local model; under a
    bulk-oil model the reciprocating terms that call a piston correlation (:data:`PISTON_CORRELATIONS`)."""
    if local_friction(g):
        return piston_terms(g)
    out = [fr.name for fr in g.frictions.values()
           if fr.group == "reciprocating" and _calls(fr.fmep) & PISTON_CORRELATIONS]
    if not out:
        raise GraphError("no piston friction terms: expected reciprocating friction rows at the mid-stroke liner or "
                         f"calling {', '.join(sorted(PISTON_CORRELATIONS))}", location=f"engine {g.name}")
    return out


def journal_bearing_terms(g) -> list[str]:
    """The main and big-end bearings' friction terms: :func:`bearing_terms` under the local model; under a
    bulk-oil model the terms that call a bearing correlation (:data:`BEARING_CORRELATIONS`)."""
    if local_friction(g):
        return bearing_terms(g)
    out = [fr.name for fr in g.frictions.values() if _calls(fr.fmep) & BEARING_CORRELATIONS]
    if not out:
        raise GraphError("no bearing friction terms: expected friction rows at a bearing film or calling "
                         f"{', '.join(sorted(BEARING_CORRELATIONS))}", location=f"engine {g.name}")
    return out


def pump_terms(g) -> list[str]:
    """Friction terms of the ``auxiliary`` group (the engine-driven pumps)."""
    out = [fr.name for fr in g.frictions.values() if fr.group == PUMP_GROUP]
    if not out:
        raise GraphError("the engine has no auxiliary (pump) friction terms", location=f"engine {g.name}")
    return out


def _node_temperatures(g, expr) -> set[sp.Symbol]:
    names = {f"T_{n}" for n in g.nodes}
    return {s for s in sp.sympify(expr).free_symbols if s.name in names}


def temperature_nodes(g, terms) -> list[str]:
    """The nodes whose temperatures the FMEP of ``terms`` reads, directly or through signals (their viscosity
    temperatures: each term's liner, film or head metal, every film of the big ends' mean), sorted."""
    return sorted({t[2:] for n in terms for t in temperatures_read(g, sp.sympify(g.frictions[n].fmep))})


def _new_parameter(g, name, value, unit, description):
    if name in g.parameters:
        raise GraphError(f"the engine already has a parameter {name!r}; a study transform needs that name",
                         location=f"parameter {name}")
    return g.parameter(name, value, unit, description, "thermograph.studies")


# ---------------------------------------------------------------------------------------------------- transforms
@dataclass(frozen=True)
class Knob:
    """How a study sets a numeric value of a variant: a parameter (``with_parameters``) or an input (schedule)."""

    kind: str  # "parameter" or "input"
    name: str


def with_oil_heater(g, name: str = "study_oil_heater"):
    """A copy with a supplementary heater into the bulk oil and the knob that sets its power [W].

    An engine that already declares a heater into the bulk oil whose power is
    a single input or numeric parameter (VIPER's ``oil_heater`` row, power
    ``P_oil_heater``) keeps it; otherwise a Source row heating the bulk oil by
    a new parameter ``P_<name>`` (0 W) is added.
    """
    new = g.copy()
    sump = bulk_oil_node(new)
    for s in new.sources.values():
        if dict(s.to) == {sump: 1} or (len(s.to) == 1 and sump in s.to and s.to[sump] == 1):
            p = s.power
            if isinstance(p, sp.Symbol) and p.name in new.inputs:
                return new, Knob("input", p.name)
            if isinstance(p, sp.Symbol) and p.name in new.parameters and new.parameters[p.name].value.is_Number:
                return new, Knob("parameter", p.name)
    pname = f"P_{name}"
    P = _new_parameter(new, pname, 0.0, "W", "supplementary heat into the bulk oil (oil-heating study)")
    new.source(name, P, sump, "oil", "supplementary bulk oil heater (oil-heating study)")
    return new, Knob("parameter", pname)


def _with_link_factor(g, names: list[str], name: str, description: str):
    """A copy whose links ``names`` carry a new factor parameter ``name`` (1.0: as built).

    Convection ``h`` and conduction ``area`` are multiplied by it; a resistance becomes the
    heat link ``k (T_a - T_b) / R``; a heat link's ``Q`` is multiplied.
    """
    new = g.copy()
    k = _new_parameter(new, name, 1.0, "", description)
    for n in names:
        lk = new.links[n]
        P = dict(lk.params)
        kind = lk.kind
        if kind == "convection":
            P["h"] = P["h"] * k
        elif kind == "conduction":
            P["area"] = P["area"] * k
        elif kind == "resistance":
            kind, P = "heat", {"Q": k * (temperature_symbol(lk.a) - temperature_symbol(lk.b)) / P["R"]}
        elif kind == "heat":
            P["Q"] = P["Q"] * k
        else:
            raise GraphError(f"a link of kind {kind} cannot be scaled by {name}", location=f"link {n}")
        new.links[n] = Link(lk.name, kind, lk.a, lk.b, P, lk.group, lk.description)
    return new


def with_mist_coupling(g, name: str = "mist_coupling"):
    """A copy whose crankcase mist links to the structure carry a new factor ``name`` (1.0: as built).

    ``name`` = 0 decouples the mist from the walls, as baffles or an insulating
    finish on the crankcase and crankshaft would (thesis Section 6.4.4).
    """
    return _with_link_factor(g, mist_links(g), name, "factor on the crankcase mist to structure links (1 as "
                                                      "built, 0 decoupled; oil-heating study)")


def jet_links(g) -> list[str]:
    """Links between a piston and the oil of the piston cooling jets: an oil node whose name contains ``jet``
    and a solid."""
    oil = set(oil_nodes(g))
    out = [lk.name for lk in g.links.values()
           if any(e in oil and "jet" in e.lower() for e in (lk.a, lk.b))
           and any(e in g.nodes and g.nodes[e].kind == "solid" for e in (lk.a, lk.b))]
    if not out:
        raise GraphError("no piston cooling jet links found: expected links between a solid and an oil node "
                         "whose name contains 'jet'", location=f"engine {g.name}")
    return out


def with_jet_coupling(g, name: str = "jet_coupling"):
    """A copy whose piston cooling jets' heat transfer carries a new factor ``name`` (1.0: as built; 0: the
    jets' oil still flows but takes no heat from the pistons, Section 5.10's engine without jets)."""
    return _with_link_factor(g, jet_links(g), name, "factor on the piston cooling jets' heat transfer (1 as "
                                                    "built; oil-heat-sources study)")


def without_mist_coupling(g):
    """A copy with the crankcase mist decoupled from the structure (:func:`with_mist_coupling` at 0)."""
    return with_mist_coupling(g).with_parameters(mist_coupling=0.0)


def with_friction_scale(g, name: str = "friction_scale"):
    """A copy whose every friction term is multiplied by a new parameter ``name`` (1.0)."""
    new = g.copy()
    k = _new_parameter(new, name, 1.0, "", "factor on every friction term (friction-fuel study)")
    for fr in list(new.frictions.values()):
        new.frictions[fr.name] = Friction(fr.name, fr.fmep * k, fr.group, fr.heat_to, fr.viscosity_node,
                                          fr.regime, fr.description)
    _refresh_friction_signals(g, new)
    return new


def with_capacity_scales(g, structure: str = "capacity_scale_structure", coolant: str = "capacity_scale_coolant"):
    """A copy whose solid nodes' heat capacities are multiplied by a new parameter ``structure`` (1.0) and the
    bulk coolant's by a new parameter ``coolant`` (1.0).

    The thermal masses the thesis does not give (its element masses and circuit volumes are not in its text):
    the sensitivity of the cold-start figures to them says how much they matter. Returns the graph and
    ``{"structure": name, "coolant": name}``.
    """
    cool = coolant_node(g)
    new = g.copy()
    k_s = _new_parameter(new, structure, 1.0, "", "factor on every solid node's heat capacity (sensitivity)")
    k_c = _new_parameter(new, coolant, 1.0, "", "factor on the bulk coolant's heat capacity (sensitivity)")
    for node in list(new.nodes.values()):
        if node.kind == "solid" and node.capacity is not None:
            new.nodes[node.name] = replace(node, capacity=node.capacity * k_s)
    new.nodes[cool] = replace(new.nodes[cool], capacity=new.nodes[cool].capacity * k_c)
    return new, {"structure": structure, "coolant": coolant}


def with_pump_factors(g, external: str = "P_external_pumps"):
    """A copy where each pump term has its own factor and an external power can drive the pumps.

    Every ``auxiliary`` term ``i`` becomes ``fmep_i * k_i * max(0, 1 - P_ext / P_pumps)``
    with ``k_i`` a new parameter ``pump_factor_<name>`` (1.0), ``P_ext`` the new
    parameter ``external`` [W] (0) and ``P_pumps = sum_j fmep_j k_j 1e3 V_d N / 120``
    the pumps' power [W]: external power takes over the pump load up to its size.
    Returns the graph and {term: factor parameter}.
    """
    if not g.displacement or g.displacement not in g.parameters:
        raise GraphError("the engine names no displacement parameter, so pump power cannot be computed",
                         location=f"engine {g.name}")
    new = g.copy()
    names = pump_terms(new)
    factors = {n: f"pump_factor_{n}" for n in names}
    ks = {n: _new_parameter(new, p, 1.0, "", f"factor on the {n} load (ancillary-pumps study)")
          for n, p in factors.items()}
    P_ext = _new_parameter(new, external, 0.0, "W", "external power driving the pumps (ancillary-pumps study)")
    N, Vd = _sym("N"), _sym(g.displacement)
    P_pumps = sp.Add(*[new.frictions[n].fmep * ks[n] for n in names]) * 1000 * Vd * N / 120
    share = sp.Max(0, 1 - P_ext / sp.Max(P_pumps, 1.0))  # 1 W floor: stopped engine, no division by zero
    for n in names:
        fr = new.frictions[n]
        new.frictions[n] = Friction(fr.name, fr.fmep * ks[n] * share, fr.group, fr.heat_to, fr.viscosity_node,
                                    fr.regime, fr.description)
    _refresh_friction_signals(g, new)
    return new, factors


def _rewrite_frictions(g, terms: list[str], mapping) -> "object":
    new = g.copy()
    for n in terms:
        fr = new.frictions[n]
        new.frictions[n] = Friction(fr.name, fr.fmep.xreplace(mapping(fr)), fr.group, fr.heat_to,
                                    fr.viscosity_node, fr.regime, fr.description)
    _refresh_friction_signals(g, new)
    return new


def with_viscosity_offset(g, terms: list[str], offset_name: str, offset: float = 0.0):
    """A copy where the viscosity temperature of ``terms`` is raised by a new parameter ``offset_name`` [K].

    Every node temperature in those terms' FMEP (they depend on temperature
    only through the viscosity ratio) becomes ``T + offset``; heat flows and
    every other expression are untouched.
    """
    new = g.copy()
    dT = _new_parameter(new, offset_name, float(offset), "K", "viscosity temperature offset (local-temperature "
                                                                "study)")
    return _rewrite_frictions(new, terms, lambda fr: {T: T + dT for T in _node_temperatures(new, fr.fmep)})


def with_bulk_oil_viscosity(g, name: str = "bulk_oil_weight", weight: float = 1.0):
    """A copy where the friction terms' viscosity temperature moves to the bulk oil's by a new parameter ``name``.

    Every node temperature ``T`` in every FMEP expression becomes
    ``T + w (T_sump - T)``: ``w`` = 0 is the local model as built, ``w`` = 1 the
    legacy treatment of Section 3.9 (every viscosity at the bulk oil) on the
    local model's own correlations and indices, as Figure 4.20 compares them.
    The full legacy model (original PNH constants, one index 0.24,
    Eq. 3.27-3.32) is a different engine (``engines/cvh.xlsx``); this transform
    changes only which temperature the viscosity sees.
    """
    new = g.copy()
    w = _new_parameter(new, name, float(weight), "", "0: local viscosity temperatures, 1: bulk oil for every "
                                                     "friction term (bulk-vs-local study)")
    Ts = temperature_symbol(bulk_oil_node(g))
    terms = [fr.name for fr in g.frictions.values() if _node_temperatures(g, fr.fmep) - {Ts}]
    return _rewrite_frictions(new, terms, lambda fr: {T: T + w * (Ts - T) for T in _node_temperatures(g, fr.fmep)
                                                      if T != Ts})


#: The fully warm temperature of the friction model's viscosity ratios (Section 3.9: 90 degC). [K]
FULLY_WARM_K = 363.15


def with_reference_viscosity(g, name: str = "reference_viscosity_weight", weight: float = 1.0,
                             T_ref: float = FULLY_WARM_K):
    """A copy where the friction terms' viscosity temperature moves to a fixed ``T_ref`` [K] by a new parameter.

    Every node temperature ``T`` in every FMEP expression becomes ``T + w (T_ref - T)``: ``w`` = 0 is
    the engine as built, ``w`` = 1 every viscosity at ``T_ref`` (default 90 degC, the reference of the
    viscosity ratios, Section 3.9), so the friction law can be read apart from the thermal state it
    runs at. Heat flows and every other expression are untouched.
    """
    new = g.copy()
    w = _new_parameter(new, name, float(weight), "", "0: viscosity at the local temperatures, 1: at the "
                                                     f"reference {T_ref:g} K (warm-up-friction study)")
    terms = [fr.name for fr in g.frictions.values() if _node_temperatures(g, fr.fmep)]
    return _rewrite_frictions(new, terms, lambda fr: {T: T + w * (sp.Float(T_ref) - T)
                                                      for T in _node_temperatures(g, fr.fmep)})


def with_imposed_coolant(g, input_name: str = "T_coolant_imposed", tau: float = 0.5, on: float = 1.0):
    """A copy whose bulk coolant follows an imposed temperature trace (the plunge test, Section 4.8).

    A boundary node ``<coolant>_trace`` at the input ``input_name`` [K] is
    joined to the coolant by a heat link ``C (T_imposed - T_coolant) / tau``
    (``tau`` [s], a new parameter ``tau_coolant_imposed``): the coolant state
    tracks the trace with a lag of ``tau``, short against the 15 s fall, and the
    heat the trace removes is counted by the energy audit as heat to a boundary.
    The link carries a new parameter ``coolant_imposed`` (``on``; 0 leaves the
    engine as built).
    """
    new = g.copy()
    c = coolant_node(new)
    if input_name not in new.inputs:
        new.input(input_name, "K", "imposed bulk coolant temperature (coolant plunge)", 363.15)
    tau_s = _new_parameter(new, "tau_coolant_imposed", float(tau), "s", "lag of the coolant behind the imposed "
                                                                          "trace")
    b = f"{c}_trace"
    new.boundary(b, _sym(input_name), "coolant_trace", "imposed coolant temperature trace")
    on_p = _new_parameter(new, "coolant_imposed", float(on), "", "1: the coolant follows the imposed trace, 0: "
                                                                  "as built (bulk-vs-local study)")
    C = new.nodes[c].capacity
    new.heat(f"{c}_held", b, c, on_p * C / tau_s * (temperature_symbol(b) - temperature_symbol(c)), group="coolant",
             description="holds the coolant at the imposed trace")
    return new


@dataclass
class StudyEngine:
    """The engine with every study knob that its parts allow, at values that leave it as built.

    ``knobs`` maps a knob to its parameter (or input) name; ``missing`` maps a
    knob the engine cannot have to the reason (raised when a study asks for it).
    """

    graph: object
    knobs: dict
    missing: dict

    def knob(self, name: str):
        if name in self.knobs:
            return self.knobs[name]
        raise GraphError(self.missing.get(name, f"no study knob {name!r}"), location=f"engine {self.graph.name}")


def study_engine(g) -> StudyEngine:
    """All the study transforms stacked on one copy of ``g``, neutral, so one compile serves every study.

    Knobs: ``heater`` (a :class:`Knob`), ``mist_coupling``, ``jet_coupling``, ``friction_scale``,
    ``pump_factors`` ({term: parameter}), ``P_external_pumps``,
    ``dT_viscosity_liner``, ``dT_viscosity_bearings``, ``bulk_oil_weight``,
    ``coolant_imposed`` (with the input ``T_coolant_imposed``), ``capacity_scales``
    ({"structure": parameter, "coolant": parameter}).
    """
    knobs, missing = {}, {}

    def attempt(key, fn):
        nonlocal g
        try:
            g, value = fn(g)
            knobs[key] = value
        except GraphError as exc:
            missing[key] = exc.message if hasattr(exc, "message") else str(exc)

    attempt("heater", with_oil_heater)
    attempt("mist_coupling", lambda x: (with_mist_coupling(x), "mist_coupling"))
    attempt("jet_coupling", lambda x: (with_jet_coupling(x), "jet_coupling"))
    attempt("dT_viscosity_liner", lambda x: (with_viscosity_offset(x, piston_terms(x), "dT_viscosity_liner"),
                                             "dT_viscosity_liner"))
    attempt("dT_viscosity_bearings", lambda x: (with_viscosity_offset(x, bearing_terms(x), "dT_viscosity_bearings"),
                                                "dT_viscosity_bearings"))
    attempt("bulk_oil_weight", lambda x: (with_bulk_oil_viscosity(x, weight=0.0), "bulk_oil_weight"))
    attempt("coolant_imposed", lambda x: (with_imposed_coolant(x, on=0.0), "coolant_imposed"))
    attempt("pump_factors", with_pump_factors)
    if "pump_factors" in knobs:
        knobs["P_external_pumps"] = "P_external_pumps"
    attempt("friction_scale", lambda x: (with_friction_scale(x), "friction_scale"))
    attempt("capacity_scales", with_capacity_scales)
    return StudyEngine(g, knobs, missing)


def _refresh_friction_signals(old, new) -> None:
    """Signals built as the sum of the friction FMEPs (VIPER's ``FMEP_engine``) follow the rewritten terms."""
    total_old = sp.Add(*[fr.fmep for fr in old.frictions.values()])
    total_new = sp.Add(*[fr.fmep for fr in new.frictions.values()])
    for name, (expr, unit) in list(new.signals.items()):
        if expr == total_old or (expr.count_ops() < 400 and sp.expand(expr - total_old) == 0):
            new.signals[name] = (total_new, unit)


__all__ = ["Knob", "StudyEngine", "study_engine", "with_mist_coupling", "bulk_oil_node", "coolant_node", "oil_nodes",
           "mist_links", "jet_links", "oil_cooler_link", "cooler_effectiveness_parameter", "bearing_terms",
           "main_bearing_terms", "piston_terms", "piston_assembly_terms", "journal_bearing_terms",
           "local_friction", "PISTON_CORRELATIONS", "BEARING_CORRELATIONS", "pump_terms", "temperature_nodes", "film_nodes", "with_oil_heater",
           "without_mist_coupling", "with_friction_scale", "with_pump_factors", "with_viscosity_offset",
           "with_bulk_oil_viscosity", "with_imposed_coolant", "with_capacity_scales", "with_jet_coupling"]
