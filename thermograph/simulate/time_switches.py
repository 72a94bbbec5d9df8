"""Where a workbook formula switches on the time ``t``: the integrator stops there.

A Sources row ``=IF(t<300, 1000, 0)`` is a 1 kW heater for the first 300 s. The inputs' own
jumps and kinks are known from the schedule (:mod:`thermograph.simulate.inputs`); a switch
written into a formula is not, and a stepper that steps across it smears it over the step
(a 1 kW heater switched off at 300 s delivered 299.3 kJ instead of 300 kJ on a 600 s run
at 2000 rev/min). :func:`time_switches` finds those times from the graph's expressions, with
the run's parameter values, so that :func:`thermograph.simulate.run.simulate` and the batch
end a segment there as they do at a step of an input.

Found: comparisons (``IF(t<t_off, ...)``, ``AND``/``OR`` of them), ``MIN``/``MAX`` of
arguments that read ``t`` (``MIN(t/60, 1)``: a kink) and ``ABS`` (``ABS(t-300)``), wherever
both sides are polynomials in ``t`` whose coefficients are numbers and parameters. A switch
that also depends on a temperature, an input or a signal moves with the run and is not a
fixed time (write it as an Events row, which the integrators locate); one that is not
polynomial in ``t`` (``EXP(t/60) < 2``) is left to the step-size control.
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from thermograph.graph import TIME


def _differences(expr: sp.Basic):
    """The expressions whose zeros in ``t`` are switches of ``expr``."""
    for rel in expr.atoms(sp.core.relational.Relational):
        if TIME in rel.free_symbols:
            yield rel.lhs - rel.rhs
    for mm in expr.atoms(sp.Min, sp.Max):
        args = mm.args
        for i, a in enumerate(args):
            for b in args[i + 1:]:
                if TIME in (a - b).free_symbols:
                    yield a - b
    for ab in expr.atoms(sp.Abs):
        if TIME in ab.args[0].free_symbols:
            yield ab.args[0]


def switch_polynomials(graph) -> list[tuple[str, sp.Poly]]:
    """(where, polynomial in t over parameters) for every switch on the time in the graph's expressions.

    Events rows are left out: their conditions are located by the integrators already."""
    parameters = {sp.Symbol(name, real=True) for name in graph.parameters}
    out, seen = [], set()
    for where, expr in graph.expressions():
        if where.startswith("event ") or not isinstance(expr, sp.Basic) or TIME not in expr.free_symbols:
            continue
        for f in _differences(expr):
            if not (f.free_symbols - {TIME}) <= parameters:
                continue  # reads a temperature, an input or a signal: not a fixed time
            try:
                poly = sp.Poly(sp.expand(f), TIME)
            except sp.PolynomialError:
                continue
            if poly.degree() < 1 or any(TIME in c.free_symbols for c in poly.all_coeffs()):
                continue
            key = poly.as_expr()
            if key not in seen:
                seen.add(key)
                out.append((where, poly))
    return out


def time_switches(graph, parameter_names, p, t0: float, t1: float) -> np.ndarray:
    """Sorted times in (t0, t1) [s] at which a formula of ``graph`` switches on ``t``.

    Parameters
    ----------
    graph
        The engine graph the model was compiled from.
    parameter_names, p
        The compiled model's parameter names and values, one column per variant for a batch
        (``(n_p,)`` or ``(n_p, B)``): a sweep of ``t_off`` moves the switch.
    t0, t1
        The run's span [s].
    """
    polys = switch_polynomials(graph)
    if not polys:
        return np.empty(0)
    p = np.asarray(p, dtype=float)
    columns = p.reshape(len(parameter_names), -1)
    index = {name: i for i, name in enumerate(parameter_names)}
    found = []
    for _, poly in polys:
        coeffs = poly.all_coeffs()
        symbols = sorted({s for c in coeffs for s in c.free_symbols}, key=lambda s: s.name)
        for col in range(columns.shape[1]):
            values = {s: sp.Float(columns[index[s.name], col]) for s in symbols}
            try:
                c = [float(k.xreplace(values)) for k in coeffs]
            except (TypeError, ValueError, OverflowError):  # a coefficient undefined at these values (1/0)
                continue
            if not all(np.isfinite(c)) or c[0] == 0:
                continue
            if len(c) == 2:  # the usual case, t against a time: exactly the time
                real = np.array([-c[1] / c[0]])
            else:
                roots = np.roots(c)
                real = roots.real[np.abs(roots.imag) <= 1e-9 * np.maximum(1.0, np.abs(roots.real))]
            found.extend(real[(real > t0) & (real < t1)])
    return np.unique(np.asarray(found, dtype=float))


class SegmentClock:
    """The time a formula reads inside the segment being integrated, a hair inside its ends.

    A segment ends at a switch: its last stages, evaluated at the end itself, must see the
    formula before the switch (``IF(t<300, ...)`` still on at t = 300), and the next segment's
    first stages the formula after it (``IF(t<=300, ...)`` already off). Only a model with
    switches on ``t`` is given the shifted time (1e-9 of the time, 0.3 us at 300 s); the
    inputs have their own left limits (:attr:`thermograph.simulate.inputs.Track.segment_end`).
    """

    def __init__(self, active: bool):
        self.active = active
        self.lo, self.hi = 0.0, np.inf

    def segment(self, lo: float, hi: float) -> None:
        self.lo, self.hi = float(lo), float(hi)

    def __call__(self, t: float) -> float:
        if not self.active:
            return t
        hair = 1e-9 * max(1.0, abs(self.hi))
        return min(max(t, self.lo + hair), self.hi - hair) if self.hi - self.lo > 4 * hair else t


__all__ = ["time_switches", "switch_polynomials", "SegmentClock"]
