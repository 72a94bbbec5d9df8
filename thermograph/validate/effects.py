"""The library of candidate physical effects, each a parametrised, nested patch of the graph.

An effect is what a model may be missing: turbocharger heat into the oil, a
bearing clearance that grows as the block warms, a head whose valvetrain oil is
cooler than its metal ... Each one is a :class:`Patch` — rows that would be added
to (or changed in) the engine workbook: parameters, sources, links, friction
terms — with physical bounds on its parameters. Every patch is **nested**: at the
null values of its parameters it reproduces the base model exactly (a factor of
1, a share of 0, an added heat of 0 W), so "the effect is absent" is one point of
the candidate's family and fitting can only improve on the base model.

Effects find what they act on through :mod:`thermograph.validate.roles`, so the
same library applies to any engine; an effect whose parts are missing (no oil
cooler in the engine) is not applicable and says why.

Each effect declares the signals and the phases it should affect; the diagnosis
report holds that declaration against where the residual actually is.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Callable

import sympy as sp

from thermograph.errors import GraphError
from thermograph.graph import TIME, EngineGraph
from thermograph.graph.elements import Parameter
from thermograph.graph import parameters as parammod
from thermograph.physics.registry import call
from thermograph.validate.roles import Roles, resolve_roles, temperature as T

R = dict(real=True)
COLLECTIONS = ("parameters", "nodes", "links", "flows", "sources", "frictions")
SHEETS = {"parameters": "Parameters", "nodes": "Nodes", "links": "Links", "flows": "Flows",
          "sources": "Sources", "frictions": "Friction", "signals": "Signals"}


@dataclass(frozen=True)
class EffectParameter:
    """One parameter of an effect.

    ``null`` reproduces the base model; ``lower``/``upper`` are physical bounds;
    ``nominal`` is a typical value, used as the screening point of a shape
    parameter (one that does nothing while the amplitude is null, like a time
    constant), or None for an amplitude parameter (screened at its null).
    ``step`` is the finite-difference step of its sensitivity.
    """

    name: str
    null: float
    lower: float
    upper: float
    unit: str
    description: str
    nominal: float | None = None
    step: float | None = None
    origin: str = ""

    @property
    def symbol(self) -> sp.Symbol:
        return sp.Symbol(self.name, **R)

    @property
    def is_shape(self) -> bool:
        return self.nominal is not None

    def fd_step(self) -> float:
        return self.step if self.step is not None else 1e-3 * (self.upper - self.lower)


@dataclass
class Patch:
    """Rows to add to (or change in) a graph: ``rows`` is a list of (collection, action, item).

    ``action`` is ``"add"`` (a new row) or ``"change"`` (a row of that name replaced).
    """

    rows: list = field(default_factory=list)
    params: list = field(default_factory=list)

    def parameter(self, par: "EffectParameter") -> None:
        """Add the row of an effect parameter at its null value and remember it as fitted."""
        self.rows.append(("parameters", "add", _param(par)))
        self.params.append(par)

    def add(self, collection: str, item) -> None:
        self.rows.append((collection, "add", item))

    def change(self, collection: str, item) -> None:
        self.rows.append((collection, "change", item))

    def apply(self, graph: EngineGraph) -> EngineGraph:
        """A new graph: ``graph`` with these rows (the input graph is not changed)."""
        g = graph.copy()
        for coll, action, item in self.rows:
            if coll == "signals":
                name, expr = item
                if action == "add":
                    if name in g.signals:
                        raise GraphError(f"the patch adds signal {name!r}, which the engine already has",
                                         location=f"signal {name}")
                    g.signals[name] = (sp.sympify(expr), "K")
                else:
                    g.signals[name] = (sp.sympify(expr), g.signals[name][1])
                continue
            store = getattr(g, coll)
            if action == "add":
                if item.name in store:
                    raise GraphError(f"the patch adds {coll[:-1]} {item.name!r}, which the engine already has",
                                     location=f"{SHEETS[coll]} {item.name}")
                store[item.name] = item
                g._order.append((coll, item.name))
            else:
                if item.name not in store:
                    raise GraphError(f"the patch changes {coll[:-1]} {item.name!r}, which the engine does not have",
                                     location=f"{SHEETS[coll]} {item.name}")
                store[item.name] = item
        return g

    def sync_friction_signals(self, graph: EngineGraph) -> "Patch":
        """Keep signals that sum the engine's friction terms (a total FMEP that sets the fuel flow) in step.

        An engine may define a signal as the sum of its friction terms' FMEP (the
        VIPER fuel model does); when the patch changes or adds friction rows, the
        signal's row changes to the new sum, so fuel follows friction.
        """
        old = [f.fmep for f in graph.frictions.values()]
        total = sp.Add(*old)
        names = [k for k, (e, _) in graph.signals.items() if e == total]
        if not names:
            return self
        new = dict(graph.frictions)
        for coll, action, item in self.rows:
            if coll == "frictions":
                new[item.name] = item
        new_total = sp.Add(*[f.fmep for f in new.values()])
        for k in names:
            self.rows.append(("signals", "change", (k, new_total)))
        return self

    def with_values(self, values: dict[str, float], notes: dict[str, str] | None = None) -> "Patch":
        """The same rows with new numbers for the patch's own parameters (fitted values)."""
        out = Patch(params=list(self.params))
        for coll, action, item in self.rows:
            if coll == "parameters" and getattr(item, "name", None) in values:
                desc = item.description + (f"; {notes[item.name]}" if notes and item.name in notes else "")
                item = dataclasses.replace(item, value=sp.Float(values[item.name]), description=desc)
            out.rows.append((coll, action, item))
        return out

    def describe(self) -> list[dict]:
        """The rows as plain dicts (sheet, action, name, what) for reports and diagnosis.json."""
        out = []
        for coll, action, item in self.rows:
            if coll == "signals":
                out.append({"sheet": SHEETS[coll], "action": action, "name": item[0],
                            "row": f"{item[0]} = {sp.sstr(item[1])} [K]"})
                continue
            out.append({"sheet": SHEETS[coll], "action": action, "name": item.name, "row": _row_text(coll, item)})
        return out


def _row_text(coll, item) -> str:
    if coll == "parameters":
        return f"{item.name} = {sp.sstr(item.value)} {item.unit}".strip()
    if coll == "sources":
        return f"power = {sp.sstr(item.power)}; to {', '.join(f'{k}: {sp.sstr(v)}' for k, v in item.to.items())}"
    if coll == "frictions":
        heat = ", ".join(f"{k}: {sp.sstr(v)}" for k, v in item.heat_to.items())
        return f"fmep = {sp.sstr(item.fmep)}; heat to {heat or 'outside'}"
    if coll == "links":
        return f"{item.kind} {item.a} -> {item.b}: " + ", ".join(f"{k} = {sp.sstr(v)}" for k, v in item.params.items())
    if coll == "nodes":
        return f"{item.kind} {item.name}" + (f", capacity = {sp.sstr(item.capacity)}" if item.capacity is not None
                                            else "")
    return str(item)


@dataclass
class Effect:
    """A candidate effect: parameters with bounds, the rows it adds, what it touches and should affect.

    ``build(graph, roles)`` returns the :class:`Patch` (with the parameters at their
    null values) or raises :class:`NotApplicable`.
    """

    key: str
    title: str
    description: str
    parameters: tuple[EffectParameter, ...]
    build: Callable[[EngineGraph, Roles], Patch]
    nodes: Callable[[Roles], list[str]]
    signals: tuple[str, ...]
    phases: tuple[str, ...]
    reference: str = ""
    kind: str = "library"

    def null(self) -> dict[str, float]:
        return {p.name: p.null for p in self.parameters}

    def bounds(self):
        return [p.lower for p in self.parameters], [p.upper for p in self.parameters]


class NotApplicable(Exception):
    """The engine lacks what an effect acts on (the message says what)."""


def _param(p: EffectParameter, value=None) -> Parameter:
    v = p.null if value is None else value
    return Parameter(p.name, sp.Float(v), p.unit, p.description, p.origin or "thermograph diagnose (effect library)")


def _mul_h(link, factor):
    params = dict(link.params)
    if link.kind == "convection":
        params["h"] = params["h"] * factor
    elif link.kind == "resistance":
        params["R"] = params["R"] / factor
    else:
        raise NotApplicable(f"link {link.name} is a {link.kind}; only convection and resistance links scale")
    return dataclasses.replace(link, params=params)


def _need(ok, what):
    if not ok:
        raise NotApplicable(what)


def _visc_factor(roles: Roles, T_oil, n):
    """``(mu(T)/mu(T_ref))^n`` with the engine's Vogel constants (Eq. 4.12, 4.5) when it has them."""
    if roles.vogel_B is not None:
        return call("vogel_viscosity_factor", T_oil, n, roles.T_ref, roles.vogel_B, roles.vogel_C)
    return call("vogel_viscosity_factor", T_oil, n, roles.T_ref)


# ------------------------------------------------------------------------------------------------ the library
P_TURBO_UA = EffectParameter("UA_turbo_oil", 0.0, 0.0, 5.0, "W/K",
                             "conductance from exhaust gas to the oil through the turbocharger bearing housing",
                             step=0.05)
P_TURBO_SHARE = EffectParameter("turbo_oil_share", 0.0, 0.0, 0.15, "",
                                "share of the gas-side heat that reaches the oil through the turbocharger",
                                step=0.002)


def _turbo(g: EngineGraph, r: Roles) -> Patch:
    _need(r.sump, "no sump oil node")
    p = Patch()
    if r.exhaust_temperature is not None:
        par = P_TURBO_UA
        power = par.symbol * sp.Max(r.exhaust_temperature - T(r.sump), 0)
    else:
        _need(r.gas_sources, "neither an exhaust temperature signal nor gas-side heat sources")
        par = P_TURBO_SHARE
        power = par.symbol * sp.Add(*[g.sources[s].power for s in r.gas_sources])
    p.parameter(par)
    from thermograph.graph.elements import Source
    p.add("sources", Source("turbo_oil_heat", power, {r.sump: sp.Integer(1)}, "oil",
                            "heat from the turbocharger bearing housing into the oil draining to the sump"))
    return p


P_BETA = EffectParameter("beta_clearance", 0.0, 0.0, 0.012, "1/K",
                         "relative growth of the main bearing clearance per kelvin of housing temperature "
                         "(aluminium housing on a steel journal: (23-12)e-6 x 26.5 mm / 30 um = 0.0097)", step=2e-4)


def _clearance(g: EngineGraph, r: Roles) -> Patch:
    _need(r.main_bearings and r.bearing_housing, "no main bearing friction term with a film viscosity node")
    p = Patch()
    p.parameter(P_BETA)
    factor = sp.exp(-P_BETA.symbol * (T(r.bearing_housing) - r.T_ref))
    for name in r.main_bearings:
        fr = g.frictions[name]
        p.change("frictions", dataclasses.replace(fr, fmep=fr.fmep * factor))
    return p.sync_friction_signals(g)


P_FLOOD = EffectParameter("w_valvetrain_oil", 0.0, 0.0, 1.0, "",
                          "weight of the head oil temperature in the valvetrain viscosity temperature "
                          "(0: head metal, 1: the oil flooding the head)", step=0.01)


def _flooded(g: EngineGraph, r: Roles) -> Patch:
    _need(r.valvetrain_terms and r.valvetrain_oil, "no viscous valvetrain friction term")
    p = Patch()
    p.parameter(P_FLOOD)
    w, To = P_FLOOD.symbol, T(r.valvetrain_oil)
    changed = 0
    for name in r.valvetrain_terms:
        fr = g.frictions[name]
        metal = [s for s in fr.fmep.free_symbols if s.name.startswith("T_") and s.name[2:] in g.nodes
                 and g.nodes[s.name[2:]].kind == "solid"]
        if not metal:
            continue
        fmep = fr.fmep.xreplace({s: s - w * (s - To) for s in metal})
        p.change("frictions", dataclasses.replace(fr, fmep=fmep))
        changed += 1
    _need(changed, "no valvetrain friction term depends on a metal temperature")
    return p.sync_friction_signals(g)


P_CS_A = EffectParameter("A_cold_start", 0.0, 0.0, 1.0, "",
                         "initial excess of friction at engine start, C_f0 - 1 (Eq. 4.4: 0.55 exp(-T_oil/35 degC))",
                         step=0.005)
P_CS_TAU = EffectParameter("tau_cold_start", 50.0, 10.0, 300.0, "s",
                           "decay time of the cold-start friction correction (Eq. 4.3, 50 s)", nominal=50.0, step=1.0)


def _cold_start(g: EngineGraph, r: Roles) -> Patch:
    _need(g.frictions, "no friction terms")
    p = Patch()
    p.parameter(P_CS_A)
    p.parameter(P_CS_TAU)
    factor = 1 + P_CS_A.symbol * sp.exp(-TIME / P_CS_TAU.symbol)
    for fr in g.frictions.values():
        p.change("frictions", dataclasses.replace(fr, fmep=fr.fmep * factor))
    return p.sync_friction_signals(g)


P_SHARE = EffectParameter("oil_share_extra", 0.0, 0.0, 0.6, "",
                          "share of the friction heat now put into metal that goes into the oil instead", step=0.005)


def _heat_share(g: EngineGraph, r: Roles) -> Patch:
    _need(r.sump, "no sump oil node")
    p = Patch()
    p.parameter(P_SHARE)
    s = P_SHARE.symbol
    n = 0
    for fr in g.frictions.values():
        metal = {k: v for k, v in fr.heat_to.items() if g.nodes[k].kind == "solid"}
        if not metal:
            continue
        heat = {k: (v * (1 - s) if k in metal else v) for k, v in fr.heat_to.items()}
        heat[r.sump] = heat.get(r.sump, 0) + s * sp.Add(*metal.values())
        p.change("frictions", dataclasses.replace(fr, heat_to=heat))
        n += 1
    _need(n, "no friction term puts heat into metal")
    return p.sync_friction_signals(g)


P_MIST = EffectParameter("k_mist", 1.0, 0.2, 5.0, "", "factor on the crankcase mist heat transfer coefficients "
                         "(Eq. 3.20: 50 W/(m^2 K))", step=0.01)


def _mist(g: EngineGraph, r: Roles) -> Patch:
    _need(r.mist_links, "no crankcase mist links")
    p = Patch()
    p.parameter(P_MIST)
    for name in r.mist_links:
        p.change("links", _mul_h(g.links[name], P_MIST.symbol))
    return p


P_AMB = EffectParameter("k_ambient", 1.0, 0.3, 5.0, "",
                        "factor on the heat transfer coefficients to ambient (10 W/(m^2 K) still air, Section 3.8; "
                        "a cooling fan raises it several times)", step=0.01)


def _ambient(g: EngineGraph, r: Roles) -> Patch:
    _need(r.ambient_links, "no convection links to ambient")
    p = Patch()
    p.parameter(P_AMB)
    for name in r.ambient_links:
        p.change("links", _mul_h(g.links[name], P_AMB.symbol))
    return p


P_COOLER = EffectParameter("k_oil_cooler", 1.0, 0.0, 3.0, "",
                           "factor on the oil cooler effectiveness (0.2, Section 5.5; 0 = bypassed)", step=0.01)


def _cooler(g: EngineGraph, r: Roles) -> Patch:
    _need(r.coolers, "no oil cooler (exchanger link)")
    p = Patch()
    p.parameter(P_COOLER)
    for name in r.coolers:
        lk = g.links[name]
        params = dict(lk.params)
        params["effectiveness"] = sp.Min(params["effectiveness"] * P_COOLER.symbol, 0.95)
        p.change("links", dataclasses.replace(lk, params=params))
    return p


P_SUMP = EffectParameter("k_sump_mass", 1.0, 0.3, 1.5, "",
                         "effective share of the sump oil that takes part in the circulation (stratification)",
                         step=0.005)


def _sump_mass(g: EngineGraph, r: Roles) -> Patch:
    _need(r.sump, "no sump oil node")
    p = Patch()
    p.parameter(P_SUMP)
    node = g.nodes[r.sump]
    p.change("nodes", dataclasses.replace(node, capacity=node.capacity * P_SUMP.symbol))
    return p


P_PISTON = EffectParameter("w_piston_bulk", 0.0, 0.0, 1.0, "",
                           "weight of the bulk (sump) oil temperature in the piston viscosity temperature "
                           "(0: mid-stroke liner, Sec. 4.2.2; 1: bulk oil, Eq. 4.1)", step=0.01)


def _piston_visc(g: EngineGraph, r: Roles) -> Patch:
    _need(r.piston_terms and r.sump and r.liner, "no piston friction term at the liner temperature")
    p = Patch()
    p.parameter(P_PISTON)
    Tl, Ts, w = T(r.liner), T(r.sump), P_PISTON.symbol
    for name in r.piston_terms:
        fr = g.frictions[name]
        p.change("frictions", dataclasses.replace(fr, fmep=fr.fmep.xreplace({Tl: Tl + w * (Ts - Tl)})))
    return p.sync_friction_signals(g)


P_PUMP = EffectParameter("dn_pump", 0.0, -0.5, 0.5, "",
                         "change of the viscosity index of the oil pump term (Table 4.1: n = 0.6)", step=0.005)


def _pump(g: EngineGraph, r: Roles) -> Patch:
    _need(r.pump_terms and r.sump, "no viscosity-dependent pump friction term")
    p = Patch()
    p.parameter(P_PUMP)
    for name in r.pump_terms:
        fr = g.frictions[name]
        p.change("frictions", dataclasses.replace(fr, fmep=fr.fmep * _visc_factor(r, T(r.sump), P_PUMP.symbol)))
    return p.sync_friction_signals(g)


LIBRARY: tuple[Effect, ...] = (
    Effect("turbo_oil_heat", "turbocharger heat into the oil",
           "The turbocharger's bearing housing is fed from the front gallery and drains to the sump; exhaust heat "
           "conducted into its oil is not in the model.", (P_TURBO_UA,), _turbo,
           lambda r: [r.sump], ("T:oil", "T:coolant"), ("warming", "warm", "EUDC"),
           "thesis Section 5.2 (turbocharger fed from the front gallery)"),
    Effect("bearing_clearance", "thermal expansion of the main bearing clearance",
           "The aluminium housing grows away from the steel journal as it warms, so the clearance rises and the "
           "Petroff shear (mu/c) falls faster than viscosity alone predicts.", (P_BETA,), _clearance,
           lambda r: [r.bearing_housing] + r.main_bearings, ("FMEP", "T:oil"), ("cold", "warming"),
           "thesis Section 4.2.1 (thermal expansion coefficients matter); Petroff, Eq. 4.6"),
    Effect("flooded_head", "valvetrain oil cooler than the head metal (flooded head)",
           "The valvetrain runs in oil pooled on the head deck; its viscosity follows that oil rather than the "
           "head metal.", (P_FLOOD,), _flooded, lambda r: r.head + r.valvetrain_terms, ("FMEP",),
           ("cold", "warming"), "thesis Section 4.2.3 (valvetrain at the head metal temperature)"),
    Effect("cold_start_friction", "cold-start friction correction",
           "Friction above what viscosity predicts in the first minutes after start: C_f = 1 + (C_f0 - 1) "
           "exp(-t/tau).", (P_CS_A, P_CS_TAU), _cold_start, lambda r: [], ("FMEP", "fuel"), ("cold",),
           "thesis Eq. 4.3-4.4 (Burrows, thesis ref. [72])"),
    Effect("friction_heat_to_oil", "share of friction heat that goes to the oil",
           "More of the rubbing heat is carried away by the oil than the model assigns to it (the legacy model "
           "put 20 % into the oil).", (P_SHARE,), _heat_share, lambda r: [r.sump], ("T:oil", "T:metal"),
           ("warming", "warm"), "thesis Section 3.9 (20 % of friction power to the oil)"),
    Effect("mist_htc", "crankcase mist heat transfer coefficient",
           "The oil mist in the crankcase exchanges more (or less) heat with the liner and crankcase walls than "
           "50 W/(m^2 K).", (P_MIST,), _mist, lambda r: list(r.mist_links), ("T:oil", "T:liner"),
           ("warming", "warm"), "thesis Eq. 3.20"),
    Effect("ambient_htc", "ambient heat transfer coefficient (fan or no fan)",
           "Heat loss to the test cell differs from 10 W/(m^2 K) still air: a cooling fan, an enclosure.",
           (P_AMB,), _ambient, lambda r: list(r.ambient_links), ("T:coolant", "T:oil"), ("warm",),
           "thesis Section 3.8"),
    Effect("oil_cooler", "oil cooler effectiveness",
           "The oil-coolant exchanger transfers more or less than its nominal effectiveness.", (P_COOLER,), _cooler,
           lambda r: list(r.coolers), ("T:oil", "T:coolant"), ("warming", "warm"), "thesis Section 5.5, Eq. 5.15"),
    Effect("sump_mass", "effective sump oil mass (stratification)",
           "Only part of the sump oil takes part in the circulation early in the warm-up (a stratified or "
           "baffled sump), so the circulating oil warms faster.", (P_SUMP,), _sump_mass, lambda r: [r.sump],
           ("T:oil",), ("cold", "warming"), "thesis Section 2 (Law et al., sump design; ref. [46])"),
    Effect("piston_viscosity", "which temperature sets the piston viscosity (liner or bulk oil)",
           "The piston assembly's oil is nearer the bulk oil temperature than the mid-stroke liner's.",
           (P_PISTON,), _piston_visc, lambda r: r.piston_terms, ("FMEP",), ("cold", "warming"),
           "thesis Sections 4.1-4.2.2 (bulk oil Eq. 4.1 vs local liner temperature)"),
    Effect("pump_viscosity", "viscosity dependence of the oil pump",
           "The oil pump's drive torque depends more (or less) on the oil viscosity than index 0.6.", (P_PUMP,),
           _pump, lambda r: r.pump_terms, ("FMEP",), ("cold",), "thesis Eq. 4.10 and Table 4.1"),
)


def library() -> tuple[Effect, ...]:
    """The effects of the library (see the module docstring)."""
    return LIBRARY


def _already_in(graph: EngineGraph, patch: Patch) -> None:
    """Raise NotApplicable when the engine already has the effect (a workbook written by ``--apply``)."""
    have = [p.name for p in patch.params if p.name in graph.parameters]
    if have:
        raise NotApplicable(f"already in the engine (parameter {', '.join(have)})")


def applicable(graph: EngineGraph, effects=None) -> tuple[list[tuple[Effect, Patch]], dict[str, str]]:
    """The effects that apply to ``graph`` with their null patches, and why the others do not."""
    roles = resolve_roles(graph)
    out, skipped = [], {}
    for eff in effects or LIBRARY:
        try:
            patch = eff.build(graph, roles)
            _already_in(graph, patch)
            out.append((eff, patch))
        except NotApplicable as exc:
            skipped[eff.key] = str(exc)
    return out, skipped


def combined(graph: EngineGraph, effects=None) -> tuple[EngineGraph, list, dict[str, str]]:
    """One graph holding every applicable effect at its null values (identical to ``graph`` in behaviour).

    Patches are applied in turn, each built on the graph patched so far, so that
    effects changing the same row (the cold-start factor and the clearance factor
    on a bearing term) compose. The fitting of any one effect varies only its own
    parameters of this one compiled graph. Returns the graph, the applied effects as
    (effect, its parameters in this engine) and why the others do not apply.
    """
    roles = resolve_roles(graph)
    g = graph
    used, skipped = [], {}
    for eff in effects or LIBRARY:
        try:
            patch = eff.build(g, roles)
            _already_in(g, patch)
        except NotApplicable as exc:
            skipped[eff.key] = str(exc)
            continue
        g = patch.apply(g)
        used.append((eff, tuple(patch.params)))
    return g, used, skipped


def patched(graph: EngineGraph, effect: Effect, values: dict[str, float] | None = None,
            notes: dict[str, str] | None = None) -> EngineGraph:
    """``graph`` with one effect added, its parameters at ``values`` (default null)."""
    patch = effect.build(graph, resolve_roles(graph))
    if values:
        patch = patch.with_values(values, notes)
    return patch.apply(graph)


def effect(key: str) -> Effect:
    """A library effect by key."""
    for e in LIBRARY:
        if e.key == key:
            return e
    import difflib
    close = difflib.get_close_matches(key, [e.key for e in LIBRARY], n=3)
    raise KeyError(f"no effect {key!r}" + (f"; did you mean {', '.join(close)}?" if close else ""))


def resolved_value(graph: EngineGraph, expr) -> float | None:
    """Numeric value of a parameter expression of ``graph`` (None if it depends on states or inputs)."""
    vals = parammod.resolve(graph.parameters)
    e = sp.sympify(expr).xreplace({sp.Symbol(k, real=True): v for k, v in vals.items()})
    try:
        return float(e)
    except (TypeError, ValueError):
        return None


__all__ = ["Effect", "EffectParameter", "Patch", "LIBRARY", "library", "applicable", "combined", "patched",
           "effect", "NotApplicable", "resolved_value"]
