"""Synthetic test-bed measurements with a hidden effect and realistic noise.

The diagnosis must work when the truth is not known, so it is tested on data
whose truth is known only here: the engine with a hidden effect added as rows
(a library effect at chosen values, or an effect the library does not have), run
with the adaptive solver, sampled like a test bed (about 1 Hz with jitter, drop-outs
and missing samples) and given noise:

- thermocouples: about +-1 K (K type, thesis Section 5.3): white noise of
  ``THERMOCOUPLE_SIGMA`` with lag-1 correlation ``THERMOCOUPLE_RHO`` (signal conditioning);
- FMEP from indicated minus brake mean effective pressure: ``FMEP_SIGMA`` = 10 kPa;
- fuel flow: ``FUEL_RELATIVE`` = 3 % of the reading.

Only signals a test bed has are kept (coolant, sump, gallery, liner, FMEP, fuel:
the caller chooses). Nothing here is imported by the diagnosis.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from thermograph.compile import compile_graph
from thermograph.graph import EngineGraph
from thermograph.graph.elements import Friction, Parameter, Source
from thermograph.simulate import Schedule, simulate
from thermograph.validate.effects import Patch, effect as library_effect, patched
from thermograph.validate.measurements import Measurements
from thermograph.validate.roles import resolve_roles

KELVIN = 273.15
THERMOCOUPLE_SIGMA = 1.0   # K
THERMOCOUPLE_RHO = 0.3     # lag-1 correlation at 1 Hz
FMEP_SIGMA = 10.0          # kPa
FUEL_RELATIVE = 0.03       # of the reading


@dataclass
class Noise:
    """Noise of the synthetic test bed (see the module docstring)."""

    thermocouple: float = THERMOCOUPLE_SIGMA
    rho: float = THERMOCOUPLE_RHO
    fmep: float = FMEP_SIGMA
    fuel: float = FUEL_RELATIVE
    sample_dt: float = 1.0
    jitter: float = 0.2
    dropouts: int = 2
    dropout_s: float = 20.0
    missing: float = 0.01

    def sigma(self, name: str, value=None):
        if name.startswith("T:") or name.startswith("T_"):
            return self.thermocouple
        if name.startswith("FMEP:"):
            return self.fmep
        if name == "fuel":
            return self.fuel * np.abs(value) if value is not None else self.fuel
        return 0.0


# -------------------------------------------------------------------------------- effects outside the library
def egr_coolant_heat(g: EngineGraph, value: float) -> EngineGraph:
    """Hidden: exhaust heat recovered into the coolant (an EGR or exhaust heat exchanger), a share of gas heat."""
    r = resolve_roles(g)
    p = Patch()
    p.add("parameters", Parameter("hidden_egr_share", sp.Float(value), "", "share of gas-side heat into coolant"))
    gas = sp.Add(*[g.sources[s].power for s in r.gas_sources])
    p.add("sources", Source("hidden_egr_heat", sp.Symbol("hidden_egr_share", real=True) * gas,
                            {r.coolant: sp.Integer(1)}, "coolant", "exhaust heat recovery into the coolant"))
    return p.apply(g)


def gearbox_sump_loss(g: EngineGraph, value: float) -> EngineGraph:
    """Hidden: the sump loses heat to a cold gearbox bell housing, ``UA (T_sump - T_amb)``."""
    r = resolve_roles(g)
    p = Patch()
    p.add("parameters", Parameter("hidden_UA_gearbox", sp.Float(value), "W/K", "sump to gearbox conductance"))
    from thermograph.graph.elements import Link
    p.add("links", Link("hidden_gearbox", "resistance", r.sump, r.ambient,
                        {"R": 1 / sp.Symbol("hidden_UA_gearbox", real=True)}, "ambient",
                        "sump heat to the gearbox bell housing"))
    return p.apply(g)


def balancer_friction(g: EngineGraph, value: float) -> EngineGraph:
    """Hidden: an unmodelled balancer-shaft friction ``value (1 + N/3000)`` kPa, its heat into the sump oil."""
    r = resolve_roles(g)
    p = Patch()
    p.add("parameters", Parameter("hidden_fmep_balancer", sp.Float(value), "kPa", "balancer shaft friction"))
    N = sp.Symbol("N", real=True)
    p.add("frictions", Friction("hidden_balancer", sp.Symbol("hidden_fmep_balancer", real=True) * (1 + N / 3000),
                                "auxiliary", {r.sump: sp.Integer(1)}, r.sump, "mixed", "balancer shafts"))
    return p.sync_friction_signals(g).apply(g)


#: Hidden effects that the library does not have: key -> (function(graph, value), node region it sits in).
OUTSIDE = {"egr_coolant_heat": (egr_coolant_heat, "coolant"), "gearbox_sump_loss": (gearbox_sump_loss, "oil"),
           "balancer_friction": (balancer_friction, "friction")}


def hidden_graph(base: EngineGraph, hidden: str | None, values=None, via_workbook: bool = True) -> EngineGraph:
    """The engine with its hidden effect, written to a workbook and read back when the workbook I/O exists.

    ``hidden`` is a library effect key (``values``: its parameters) or a key of
    :data:`OUTSIDE` (``values``: its one number), or None for the base engine.
    """
    if hidden is None:
        g = base.copy()
    elif hidden in OUTSIDE:
        g = OUTSIDE[hidden][0](base, float(values))
    else:
        g = patched(base, library_effect(hidden), dict(values))
    if via_workbook:
        try:
            from thermograph.sheets.workbook import read_workbook, write_workbook
        except ImportError:
            return g
        import tempfile
        import warnings
        from pathlib import Path

        from thermograph.errors import WorkbookError
        with tempfile.TemporaryDirectory() as d:
            path = Path(d) / "hidden.xlsx"
            try:
                write_workbook(g, path)
            except WorkbookError as exc:  # the engine itself cannot be a workbook yet: use the graph
                warnings.warn(f"hidden effect added to the graph, not through a workbook: {exc}", stacklevel=2)
                return g
            g = read_workbook(path)
    return g


def measure(result, signals, noise: Noise | None = None, seed: int = 0, phases=(), cycle: str = "",
            inputs: bool = True, source: str = "synthetic") -> Measurements:
    """Sample a run like a test bed and add noise (see :class:`Noise`).

    Parameters
    ----------
    result
        A :class:`~thermograph.simulate.Result` (its output times should be dense, 1 s or finer).
    signals
        Observable names to keep (``T:coolant``, ``FMEP:total``, ``fuel`` ...).
    seed
        Seed of the random generator (sampling jitter, gaps and noise).
    inputs
        Also record ``N``, ``torque`` and ``T_amb`` (exactly, as a test bed logs them).
    """
    noise = noise or Noise()
    rng = np.random.default_rng(seed)
    t_end = float(result.time[-1])
    base = np.arange(0.0, t_end + 1e-9, noise.sample_dt)
    jit = rng.uniform(-noise.jitter, noise.jitter, base.size) * noise.sample_dt
    jit[0] = 0.0
    t = np.clip(base + jit, 0.0, t_end)
    t = np.unique(t)
    obs = result.observables
    out = {}
    for s in signals:
        y = np.interp(t, result.time, obs[s])
        if s.startswith(("T:", "T_")):
            w = rng.normal(size=t.size)
            e = np.empty_like(w)
            e[0] = w[0]
            a = noise.rho
            for i in range(1, t.size):
                e[i] = a * e[i - 1] + np.sqrt(1 - a * a) * w[i]
            y = y + noise.thermocouple * e
        else:
            y = y + noise.sigma(s, y) * rng.normal(size=t.size)
        for _ in range(noise.dropouts):
            a0 = rng.uniform(0.1, 0.9) * t_end
            y[(t >= a0) & (t < a0 + noise.dropout_s)] = np.nan
        y[rng.uniform(size=t.size) < noise.missing] = np.nan
        out[s] = y
    ins = {}
    if inputs:
        for name in ("N", "torque", "T_amb"):
            if name in result.model.inputs:
                ins[name] = np.interp(t, result.time, result.U[result.model.inputs.index(name)])
    meta = {"phases": [tuple(p) for p in phases], "cycle": cycle or None, "start": "cold"}
    if "T_amb" in ins:
        meta["ambient_K"] = float(ins["T_amb"][0])
    return Measurements(t, out, ins, meta, {s: s for s in out}, source)


@dataclass
class Case:
    """A synthetic case: the engine, the hidden effect and its values, the cycle, what is measured, the seed."""

    hidden: str | None
    values: object = None
    cycle: str = "anedc"
    signals: tuple = ("T:coolant", "T:sump", "FMEP:total")
    seed: int = 0
    ambient: float = 298.15
    noise: Noise = field(default_factory=Noise)


def truth_run(base: EngineGraph, case: Case, dt: float = 0.5):
    """The hidden truth simulated with the adaptive solver at tight tolerances (1e-7: about 1 mK), a Result."""
    from thermograph.engine.cycles import get_cycle
    g = hidden_graph(base, case.hidden, case.values)
    from thermograph.engine.vehicle import vehicle_of
    model = compile_graph(g)
    cyc = get_cycle(case.cycle, vehicle=vehicle_of(base))
    sched = Schedule.from_cycle(cyc)
    sched.signals["T_amb"] = case.ambient
    t_eval = np.arange(0.0, cyc.t_end + 1e-9, dt)
    return simulate(model, sched, cyc.t_end, start="cold", t_eval=t_eval, rtol=1e-7, atol=1e-7), cyc


def synthesize(base: EngineGraph, case: Case, truth=None) -> Measurements:
    """Measurements of one synthetic case (``truth``: a cached :func:`truth_run` to reuse)."""
    result, cyc = truth if truth is not None else truth_run(base, case)
    return measure(result, case.signals, case.noise, case.seed, cyc.phases, cyc.name,
                   source=f"synthetic (seed {case.seed})")


def effect_size(truth, base, signals, noise: Noise | None = None) -> float:
    """How large a hidden effect is against the noise [-].

    For each signal, the RMS of ``truth - base`` over the samples where the
    effect acts (``|truth - base|`` at least half its largest value) over the
    per-sample noise sigma (fuel: of its mean reading); the largest over
    ``signals``. A cold-start correction that lives in the first minute is
    measured there, not diluted over the whole run; a steady offset is its value.
    ``truth`` and ``base`` are runs on the same output times.
    """
    noise = noise or Noise()
    out = 0.0
    for s in signals:
        a, b = truth.observables[s], base.observables[s]
        n = min(a.size, b.size)
        d = np.abs(a[:n] - b[:n])
        if not np.any(d > 0):
            continue
        acts = d >= 0.5 * d.max()
        sig = noise.sigma(s)
        if s == "fuel":
            sig = noise.fuel * float(np.mean(np.abs(b[:n])))
        out = max(out, float(np.sqrt(np.mean(d[acts] ** 2))) / sig)
    return out


def _parse_values(text: str):
    if not text:
        return None
    if "=" not in text:
        return float(text)
    out = {}
    for part in text.split(","):
        k, v = part.split("=")
        out[k.strip()] = float(v)
    return out


def main(argv=None) -> int:
    """``python -m thermograph.validate.synthetic``: write a synthetic measurement file with a hidden effect."""
    import argparse
    ap = argparse.ArgumentParser(prog="python -m thermograph.validate.synthetic",
                                 description="synthetic test-bed measurements with a hidden effect")
    ap.add_argument("engine", help="engine workbook or 'demo'")
    ap.add_argument("--hidden", help="library effect key or one of " + ", ".join(OUTSIDE) + " (default: none)")
    ap.add_argument("--values", default="", help="NAME=VALUE,... for a library effect, or one number")
    ap.add_argument("--cycle", default="anedc")
    ap.add_argument("--signals", default="T:coolant,T:sump,T:gallery,T:liner_mid,FMEP:total")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    from thermograph.engine.sources import load_engine
    g = load_engine(args.engine)
    case = Case(args.hidden, _parse_values(args.values), args.cycle, tuple(args.signals.split(",")), args.seed)
    m = synthesize(g, case)
    m.source = ""
    m.to_csv(args.out)
    print(f"wrote {args.out}: {', '.join(case.signals)} over {case.cycle}, seed {case.seed}")
    return 0


__all__ = ["Noise", "Case", "OUTSIDE", "hidden_graph", "measure", "truth_run", "synthesize", "effect_size"]


if __name__ == "__main__":
    raise SystemExit(main())
