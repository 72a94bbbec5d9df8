"""Generic candidates for effects outside the library: unmodelled heat at a node, unmodelled friction.

When no library effect fits, the tool should still say where and roughly how:
"heat is missing at the sump, roughly proportional to exhaust minus oil
temperature". A generic candidate is a heat flow into one state node (or an
extra FMEP) that is a sparse linear combination of physically meaningful drivers:

- heat at node i [W]: ``sum_k theta_k d_k`` over temperature differences to the
  nodes it is linked to, to the coolant, the sump oil and ambient (``T_j - T_i``,
  theta a conductance [W/K] >= 0), the exhaust temperature minus the node's, engine
  speed, brake power, gas-side heat and friction power (theta a share [-] or W per
  unit), and a constant;
- extra friction [kPa]: a constant, ``N/1000``, ``(N/1000)^2`` and viscosity ratios
  ``(mu/mu_ref)^n`` at the liner, sump, bearing film and head temperatures (the
  PNH term shapes, Eq. 4.5-4.10), its heat shared as the model shares its friction heat.

The drivers are found by forward stepwise regression (each step adds the driver
that lowers the effective information criterion most, at most three) on the
output sensitivities of the null model, for every state node; the best node (and
the friction term, where FMEP is measured) become candidates that are then fitted
on the true model like any other. Temperature-difference drivers act on the
states (the added heat feeds back exactly); the others are taken from the base run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import sympy as sp

from thermograph.compile.equations import friction_power
from thermograph.graph.elements import Friction, Parameter, Source
from thermograph.physics import friction as friction_physics
from thermograph.physics import oil as oil_physics
from thermograph.physics.registry import call
from thermograph.validate.batch import Variant
from thermograph.validate.effects import EffectParameter, Patch
from thermograph.validate.fitting import Candidate, effective_n, linear_fit
from thermograph.validate.roles import resolve_roles, temperature as T

KELVIN = 273.15
#: Heat [W] of one sensitivity step, and the largest heat a generic term may add at its driver's RMS.
HEAT_STEP = 10.0
HEAT_MAX = 3000.0
FMEP_STEP = 1.0      # kPa
FMEP_MAX = 100.0     # kPa
MAX_DRIVERS = 3
#: An added driver must lower the effective BIC by at least this much.
STEP_GAIN = 10.0


@dataclass
class Driver:
    """One driver of a generic candidate: numeric form on the grid and symbolic form for the workbook.

    Heat drivers: the heat per unit theta is ``a . x + c(t)`` [W]; friction drivers:
    the FMEP per unit theta is ``c(t)`` [kPa].
    """

    label: str
    unit: str
    a: np.ndarray | None
    c: np.ndarray | None
    expr: sp.Expr
    nonnegative: bool
    rms: float


def _rms(x) -> float:
    x = np.asarray(x, dtype=float)
    return float(np.sqrt(np.mean(x * x))) if x.size else 0.0


def _base_expr(drivers: list[Driver], nulls: dict | None) -> list[Driver]:
    """Driver expressions with the effect parameters of the combined graph at their null values.

    The drivers are read from the graph that carries every library effect at null;
    a generic candidate's rows go into the base engine, which has none of them.
    """
    if not nulls:
        return drivers
    sub = {sp.Symbol(k, real=True): sp.Float(v) for k, v in nulls.items()}
    for d in drivers:
        d.expr = sp.sympify(d.expr).xreplace(sub)
    return drivers


def heat_drivers(model, run, node: str, nulls: dict | None = None) -> list[Driver]:
    """Drivers of unmodelled heat into state node ``node`` (see the module docstring).

    ``run`` is the base run on the analysis grid (a Result: ``observables``, ``U``,
    ``time``); ``nulls``: null values of the effect parameters in ``model``
    (removed from the expressions).
    """
    g = model.graph
    r = resolve_roles(g)
    ref = run.observables
    states = list(model.states)
    n = len(states)
    i = states.index(node)
    Ti = ref[f"T:{node}"]
    out: list[Driver] = []
    others = []
    for lk in g.links.values():
        if node in (lk.a, lk.b):
            others.append(lk.b if lk.a == node else lk.a)
    for f in g.flows.values():
        if node in (f.a, f.b):
            others.append(f.b if f.a == node else f.a)
    others += [x for x in (r.coolant, r.sump, r.ambient) if x]
    seen = set()
    for j in others:
        if j == node or j in seen or j not in g.nodes:
            continue
        seen.add(j)
        a = np.zeros(n)
        a[i] = -1.0
        c = None
        if j in states:
            a[states.index(j)] += 1.0
            dT = ref[f"T:{j}"] - Ti
        else:
            c = np.asarray(ref[f"T:{j}"], dtype=float)
            dT = c - Ti
        out.append(Driver(f"T_{j} - T_{node}", "W/K", a, c, T(j) - T(node), True, _rms(dT)))
    if r.exhaust_temperature is not None and "T_exhaust" in ref:
        unit = g.signals["T_exhaust"][1].lower()
        Tex = np.asarray(ref["T_exhaust"]) + (KELVIN if unit in ("degc", "c") else 0.0)
        a = np.zeros(n)
        a[i] = -1.0
        out.append(Driver(f"T_exhaust - T_{node}", "W/K", a, Tex, r.exhaust_temperature - T(node), True,
                          _rms(Tex - Ti)))
    U = run.U
    N = U[model.inputs.index("N")] if "N" in model.inputs else None
    Nsym, tq = sp.Symbol("N", real=True), sp.Symbol("torque", real=True)
    if N is not None:
        out.append(Driver("N", "W/(rev/min)", None, N.copy(), Nsym, False, _rms(N)))
        if "torque" in model.inputs:
            tau = U[model.inputs.index("torque")]
            Pb = 2 * np.pi * N / 60 * np.maximum(tau, 0)
            out.append(Driver("brake power", "-", None, Pb, 2 * sp.pi * Nsym / 60 * sp.Max(tq, 0), False, _rms(Pb)))
    if r.gas_sources:
        Qg = sum(np.asarray(ref[f"Q:{s}"]) for s in r.gas_sources)
        out.append(Driver("gas-side heat", "-", None, Qg, sp.Add(*[g.sources[s].power for s in r.gas_sources]),
                          False, _rms(Qg)))
    if g.frictions and g.displacement:
        Pf = sum(np.asarray(ref[f"P:{f}"]) for f in g.frictions)
        expr = sp.Add(*[friction_power(g, fr.fmep) for fr in g.frictions.values()])
        out.append(Driver("friction power", "-", None, Pf, expr, False, _rms(Pf)))
    one = np.ones(np.asarray(run.time).size)
    out.append(Driver("constant", "W", None, one, sp.Integer(1), False, 1.0))
    return _base_expr([d for d in out if d.rms > 0], nulls)


def friction_drivers(model, run, nulls: dict | None = None) -> list[Driver]:
    """Drivers of an unmodelled friction term [kPa per unit theta] (see the module docstring)."""
    g = model.graph
    r = resolve_roles(g)
    ref = run.observables
    U = run.U
    if "N" not in model.inputs:
        return []
    N = U[model.inputs.index("N")]
    Nsym = sp.Symbol("N", real=True)
    out = [Driver("constant", "kPa", None, np.ones(N.size), sp.Integer(1), False, 1.0),
           Driver("N/1000", "kPa", None, N / 1000, Nsym / 1000, False, _rms(N / 1000)),
           Driver("(N/1000)^2", "kPa", None, (N / 1000) ** 2, (Nsym / 1000) ** 2, False, _rms((N / 1000) ** 2))]
    Tref = float(r.T_ref) if r.T_ref.is_Number else float(model.parameter(str(r.T_ref)))
    B = float(model.parameter("oil_B")) if r.vogel_B is not None else oil_physics.FORD_913C.B
    C = float(model.parameter("oil_C")) if r.vogel_C is not None else oil_physics.FORD_913C.C
    film = None
    if r.main_bearings:
        film = g.frictions[r.main_bearings[0]].viscosity_node
    for node, nexp in ((r.liner, 0.5), (r.sump, 1.0), (film, 1.0), (r.head[0] if r.head else None, 1.0)):
        if not node or f"T:{node}" not in ref:
            continue
        Tn = np.asarray(ref[f"T:{node}"])
        ratio = friction_physics.vogel_viscosity_factor(Tn, nexp, Tref, B, C)
        if r.vogel_B is not None:
            expr = call("vogel_viscosity_factor", T(node), nexp, r.T_ref, r.vogel_B, r.vogel_C)
        else:
            expr = call("vogel_viscosity_factor", T(node), nexp, r.T_ref)
        out.append(Driver(f"(mu/mu_ref)^{nexp:g} at {node}", "kPa", None, np.asarray(ratio, float), expr, False,
                          _rms(ratio)))
    return _base_expr(out, nulls)


def friction_power_series(model, run):
    """``fmep -> power``: friction power [W] on the grid of an FMEP series [kPa] (four-stroke, 1e3 V_d N / 120)."""
    vd = model.graph.displacement
    V_d = model.parameter(vd) if vd else 0.0
    N = run.U[model.inputs.index("N")] if "N" in model.inputs else np.zeros(np.asarray(run.time).size)

    def power(fmep):
        return np.asarray(fmep) * 1e3 * V_d * N / 120.0
    return power


def friction_heat_shares(model) -> dict[str, float]:
    """How the model shares its friction heat among state nodes (time-average of the nominal shares) [-].

    Heat into an algebraic node (a bearing film, an oil stream) is counted at the
    sump, where that oil goes.
    """
    from thermograph.validate.effects import resolved_value
    g = model.graph
    r = resolve_roles(g)
    shares: dict[str, float] = {}
    for fr in g.frictions.values():
        for node, frac in fr.heat_to.items():
            v = resolved_value(g, frac)
            v = 0.0 if v is None else v
            target = node if node in model.states else (r.sump if g.nodes[node].kind != "boundary" else None)
            if target:
                shares[target] = shares.get(target, 0.0) + v
    tot = sum(shares.values())
    return {k: v / tot for k, v in shares.items()} if tot > 0 else ({r.sump: 1.0} if r.sump else {})


class GenericHeat(Candidate):
    """Unmodelled heat into one state node, a linear combination of drivers."""

    def __init__(self, node: str, drivers: list[Driver], region: str):
        self.node = node
        self.drivers = list(drivers)
        self.key = f"generic_heat:{node}:" + "+".join(d.label for d in drivers)
        self.title = f"heat missing at {node}"
        self.kind = "generic"
        self.description = ("unmodelled heat into " + node + ", roughly " +
                            " + ".join(f"theta x ({d.label})" for d in drivers))
        self.region = region
        params = []
        for k, d in enumerate(drivers):
            top = HEAT_MAX / max(d.rms, 1e-12)
            params.append(EffectParameter(f"theta_{node}_{k}", 0.0, 0.0 if d.nonnegative else -top, top, d.unit,
                                          f"coefficient of {d.label} in the heat missing at {node}",
                                          step=HEAT_STEP / max(d.rms, 1e-12)))
        self.params = tuple(params)
        self.nodes = (node,)
        self.signals = ()
        self.phases = ()

    def variant(self, theta) -> Variant:
        heat = []
        for th, d in zip(theta, self.drivers):
            heat.append((self.node, None if d.a is None else th * d.a, None if d.c is None else th * d.c))
        return Variant(heat=heat, label=self.key)

    def patch(self, graph, values, notes=None) -> Patch:
        p = Patch()
        terms = []
        for par, d in zip(self.params, self.drivers):
            name = f"Q_missing_{self.node}_{len(terms)}"
            desc = par.description + (f"; {notes[par.name]}" if notes and par.name in notes else "")
            p.add("parameters", Parameter(name, sp.Float(values[par.name]), d.unit, desc,
                                          "thermograph diagnose (generic heat)"))
            terms.append(sp.Symbol(name, real=True) * d.expr)
        p.add("sources", Source(f"missing_heat_{self.node}", sp.Add(*terms), {self.node: sp.Integer(1)},
                                graph.nodes[self.node].group, "heat found missing by thermograph diagnose"))
        return p


class GenericFriction(Candidate):
    """An unmodelled friction term, a linear combination of PNH-shaped drivers [kPa]."""

    def __init__(self, drivers: list[Driver], shares: dict[str, float], power_of_fmep):
        self.drivers = list(drivers)
        self.shares = dict(shares)
        self.power_of_fmep = power_of_fmep
        dest = "+".join(sorted(self.shares))
        self.key = f"generic_friction:{dest}:" + "+".join(d.label for d in drivers)
        self.title = "friction missing"
        self.kind = "generic"
        self.description = "an unmodelled friction term, roughly " + " + ".join(f"theta x {d.label}"
                                                                                for d in drivers)
        self.region = "friction"
        self.params = tuple(EffectParameter(f"fmep_missing_{k}", 0.0, -FMEP_MAX / max(d.rms, 1e-12),
                                            FMEP_MAX / max(d.rms, 1e-12), "kPa",
                                            f"coefficient of {d.label} in the missing FMEP",
                                            step=FMEP_STEP / max(d.rms, 1e-12)) for k, d in enumerate(drivers))
        self.nodes = tuple(shares)
        self.signals = ("FMEP:total",)
        self.phases = ()

    def variant(self, theta) -> Variant:
        fmep = sum(th * d.c for th, d in zip(theta, self.drivers))
        P = self.power_of_fmep(fmep)
        heat = [(node, None, share * P) for node, share in self.shares.items()]
        return Variant(heat=heat, fmep=np.asarray(fmep, float), label=self.key)

    def patch(self, graph, values, notes=None) -> Patch:
        p = Patch()
        terms = []
        for k, (par, d) in enumerate(zip(self.params, self.drivers)):
            name = f"fmep_missing_{k}"
            desc = par.description + (f"; {notes[par.name]}" if notes and par.name in notes else "")
            p.add("parameters", Parameter(name, sp.Float(values[par.name]), "kPa", desc,
                                          "thermograph diagnose (generic friction)"))
            terms.append(sp.Symbol(name, real=True) * d.expr)
        heat = {node: sp.Float(s) for node, s in self.shares.items()}
        p.add("frictions", Friction("missing_friction", sp.Add(*terms), "auxiliary", heat, None, "",
                                    "friction found missing by thermograph diagnose"))
        return p.sync_friction_signals(graph)


def stepwise(G: np.ndarray, r0: np.ndarray, lo: np.ndarray, hi: np.ndarray, data, max_terms=MAX_DRIVERS):
    """Forward stepwise bounded regression of ``r0`` on the columns of ``G``; returns (chosen, theta, ic_gain).

    The criterion is the effective BIC ``f chi2 + k ln(n_eff)`` with ``f = n_eff / n``.
    A further driver is added only if it lowers chi2 by more than :data:`STEP_GAIN`
    plus ``ln(n_eff)``, both on the ``n_eff`` of the current fit's residual (one
    scale for the comparison: an added column must explain structure, not shift
    the estimate of the noise).
    """
    n = int(data.mask().sum())
    chi0 = float(r0 @ r0)
    chosen: list[int] = []
    theta = np.zeros(0)
    chi_cur, f_cur, ln_cur = chi0, None, None
    ic = 0.0
    for _ in range(max_terms):
        trial = None
        for j in range(G.shape[1]):
            if j in chosen or not np.any(G[:, j]):
                continue
            idx = chosen + [j]
            th, chi = linear_fit(G[:, idx], r0, lo[idx], hi[idx])
            if trial is None or chi < trial[2]:
                trial = (idx, th, chi)
        if trial is None:
            break
        idx, th, chi = trial
        if chosen:
            if f_cur * (chi_cur - chi) - ln_cur < STEP_GAIN:
                break
        res = r0 - G[:, idx] @ th
        n_eff, _ = effective_n(res, data)
        f = n_eff / max(n, 1)
        ln = math.log(max(n_eff, 2.0))
        new_ic = f * (chi0 - chi) - len(idx) * ln
        if not chosen and new_ic <= 0:
            break
        chosen, theta, chi_cur, f_cur, ln_cur, ic = list(idx), th, chi, f, ln, new_ic
    return chosen, theta, ic


__all__ = ["Driver", "heat_drivers", "friction_drivers", "friction_heat_shares", "friction_power_series", "GenericHeat", "GenericFriction",
           "stepwise"]
