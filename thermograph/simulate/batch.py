"""Many parameter variants of one compiled model integrated together, as one system.

All variants are columns of one state matrix ``(n + q, B)``: one evaluation of the
generated (element-wise) right-hand side serves every variant, and the Rosenbrock-W
stepper of :func:`thermograph.simulate.simulate`
(:mod:`thermograph.simulate.rosenbrock`, same tolerances, same knots of the inputs)
steps the stacked system. Its Jacobian is block diagonal (variants do not
interact), so the linear algebra is done per block: every iteration matrix
``I - gamma h J`` is inverted as a stack of ``B`` small ``n x n`` blocks
(``numpy.linalg.inv`` on a ``(B, n, n)`` array), and the energy integrals, which do
not feed back, are eliminated from it in closed form::

    [I - c Jxx   0] [kx]   [rx]          kx = (I - c Jxx)^-1 rx
    [ -c Jqx     I] [kq] = [rq]    ->    kq = rq + c Jqx kx

Error control: with ``tolerance="each"`` (default) a step is accepted when the
error norm of every single variant is within the one-at-a-time tolerance (the
largest of the variants' norms); ``"rms"`` bounds the root mean square of the
variants' norms (fewer steps when a few variants are hard, every variant's error
bounded only on average).
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np
from scipy import sparse as sps

from thermograph.errors import SimulationError, ThermographError
from thermograph.simulate import rosenbrock
from thermograph.simulate.inputs import Schedule
from thermograph.simulate.results import SolverStats
from thermograph.simulate.rosenbrock import GAMMA
from thermograph.simulate.run import integral_atol, simulate
from thermograph.simulate.time_switches import SegmentClock, time_switches

KELVIN = 273.15
#: Relative finite-difference step of the batched Jacobian (same as the model's own).
FD_STEP = 1e-7


class _Blocks:
    """``J`` of the stacked system as per-variant blocks: Jxx (B, n, n) dense, Jqx as values (nnz, B)."""

    def __init__(self, xx, qx):
        self.xx, self.qx = xx, qx


class _BlockAlgebra:
    """The linear algebra of :mod:`~thermograph.simulate.rosenbrock` block by block over ``B`` variants.

    A stacked vector is ``(n + q, B)`` raveled: state-major, so that every row the
    generated right-hand side reads or writes is contiguous (temperatures first).
    """

    def __init__(self, n, q, B, rows_q, cols_q, each: bool,
                 integral_factor: float = rosenbrock.INTEGRAL_TOLERANCE_FACTOR):
        self.n, self.q, self.B, self.cols_q, self.each = n, q, B, cols_q, each
        self.integral_factor = integral_factor
        # sums the (nnz, B) products Jqx[e] v[col e] into their rows
        self.to_rows = sps.csr_matrix((np.ones(len(rows_q)), (np.arange(len(rows_q)), rows_q)),
                                      shape=(len(rows_q), q)).T.tocsr()
        self.shape = (n + q, B)

    def jacobian(self, jac, t, z):
        return jac(t, z)

    def temperatures(self, nz):
        return np.repeat(np.arange(self.n + self.q) < self.n, self.B)

    def factor(self, J: _Blocks, gh):
        try:
            return np.linalg.inv(np.eye(self.n) - gh * J.xx)
        except np.linalg.LinAlgError:
            raise SimulationError("the iteration matrix of a variant is singular (a variant without a thermal "
                                  "path or with zero heat capacity?)") from None

    def _qx(self, J: _Blocks, vx):
        # vx (n, B) -> Jqx vx (q, B)
        return self.to_rows @ (J.qx * vx[self.cols_q])

    @staticmethod
    def _blocks(M, v):
        # per-variant products M[b] @ v[:, b] of (B, n, n) blocks with (n, B) columns
        return np.matmul(M, v.T[:, :, None])[:, :, 0].T

    def stage(self, W_inv, J, r, comb, hJ):
        # as rosenbrock.Dense.stage, block by block
        n = self.n
        r = r.reshape(self.shape)
        k = np.empty_like(r)
        rx = r[:n]
        if comb is not None:
            cx = comb.reshape(self.shape)[:n]
            rx = rx + hJ * self._blocks(J.xx, cx)
        k[:n] = self._blocks(W_inv, rx)
        if self.q:
            v = GAMMA * k[:n] if comb is None else cx + GAMMA * k[:n]
            k[n:] = r[n:] + hJ * self._qx(J, v)
        return k.ravel()

    def scale(self, z, z_new, f, elapsed, rtol, atol):
        # as rosenbrock.Dense.scale, variant by variant
        size = np.maximum(np.abs(z), np.abs(z_new)).reshape(self.shape)
        if self.q:
            size[self.n:] = np.maximum(size[self.n:], np.abs(f.reshape(self.shape)[self.n:]) * elapsed)
        return atol + rtol * size.ravel()

    def rms(self, e):
        e = e.reshape(self.shape)
        per = np.sqrt(np.mean(e[: self.n] ** 2, axis=0))
        if self.q:
            per = np.maximum(per, np.sqrt(np.mean(e[self.n:] ** 2, axis=0)) / self.integral_factor)
        return float(per.max() if self.each else np.sqrt(np.mean(per ** 2)))


@dataclass
class BatchResult:
    """Temperatures and energy integrals of every variant on the output times.

    Attributes
    ----------
    time
        Output times. [s]
    T
        Node temperatures, shape (B, n states, n times). [K]
    E
        Energy integrals (one per link, source, friction term), shape (B, q, n times). [J]
    values
        The parameter values of each variant (base parameter name -> value).
    closure_relative
        Energy-audit closure of each variant over the run, over its throughput. [-]
    """

    model: object
    time: np.ndarray
    T: np.ndarray
    E: np.ndarray
    values: list
    closure_relative: np.ndarray
    schedule: Schedule
    stats: dict = field(default_factory=dict)

    def __len__(self):
        return self.T.shape[0]

    def temperature(self, node: str) -> np.ndarray:
        """Temperature of one state node in every variant, shape (B, n times). [K]"""
        if node not in self.model.states:
            raise ThermographError(f"no state node {node!r} (states: {', '.join(self.model.states)})")
        return self.T[:, self.model.states.index(node)]

    def final_degC(self) -> dict[str, np.ndarray]:
        """Final temperature of every state node, per variant. [degC]"""
        return {s: self.T[:, i, -1] - KELVIN for i, s in enumerate(self.model.states)}

    def result(self, b: int):
        """Variant ``b`` as an ordinary :class:`~thermograph.simulate.results.Result` (observables, audit, CSV)."""
        from thermograph.simulate.audit import make_audit
        from thermograph.simulate.results import Result
        if self.E.shape[1] != self.model.q:
            raise ThermographError("this batch ran without energy integrals (audit=False): no Result with an audit")
        m = self.model.with_parameters(**self.values[b])
        U = self.schedule.matrix(m.inputs, m.input_nominal, self.time)
        S = np.repeat(m.switch_initial[:, None], len(self.time), axis=1)
        T, E = self.T[b], self.E[b]
        audit = make_audit(m.quadrature_names, m.external, E[:, -1], E[:, 0], m.capacities(), m.states,
                           T[:, -1], T[:, 0])
        stats = SolverStats(method=f"{rosenbrock.METHOD} (batch)", rtol=self.stats.get("rtol", 0.0),
                            atol=self.stats.get("atol", 0.0))
        stats.nfev, stats.wall_s = self.stats.get("nfev", 0), self.stats.get("wall_s", 0.0)
        return Result(m, self.time, T, E, U, S, audit, stats, [], self.schedule)


def _variant_values(model, values) -> list[dict]:
    """``values`` as a list of {name: value}: given as such, or as {name: array of B values}."""
    if isinstance(values, Mapping):
        arrays = {k: np.atleast_1d(np.asarray(v, dtype=float)) for k, v in values.items()}
        sizes = {len(a) for a in arrays.values()}
        if len(sizes) > 1:
            raise ThermographError(f"every varied parameter needs the same number of values, got "
                                   f"{', '.join(f'{k}: {len(a)}' for k, a in arrays.items())}")
        B = sizes.pop() if sizes else 1
        return [{k: float(a[b]) for k, a in arrays.items()} for b in range(B)]
    out = [dict(v) for v in values]
    if not out:
        raise ThermographError("a batch needs at least one variant")
    return out


def parameter_matrix(model, variants: Sequence[Mapping[str, float]]) -> np.ndarray:
    """Full parameter vectors of the variants, shape (n parameters, B), in one vectorised evaluation."""
    base = list(model.base_parameters)
    Pb = np.repeat(np.asarray(model._p_base, dtype=float)[:, None], len(variants), axis=1)
    for b, vals in enumerate(variants):
        for name, v in vals.items():
            if name not in model.parameter_names:
                raise ThermographError(f"unknown parameter {name!r}", location=f"parameter {name}")
            if name not in base:
                raise ThermographError(f"parameter {name} is a formula; edit the graph to vary it",
                                       location=f"parameter {name}")
            Pb[base.index(name), b] = v
    return np.asarray(model._mod.parameters(model._full_from_base(Pb)), dtype=float)


class _NonFinite(rosenbrock.NonFinite):
    """Non-finite derivatives of some variants: (message, time [s])."""


def simulate_batch(model, values, schedule: Schedule | None = None, t_end: float | None = None, start="cold", *,
                   rtol: float | None = None, atol: float | None = None, output_dt: float = 1.0,
                   tolerance: str = "each", audit: bool = True) -> BatchResult:
    """Integrate ``B`` parameter variants of ``model`` together over ``schedule``.

    Parameters
    ----------
    model
        A :class:`~thermograph.compile.model.CompiledModel` without events (switches stay at their initial values).
    values
        The variants: a list of {base parameter: value}, or {base parameter: sequence of B values}.
    schedule, t_end
        Inputs over time and the end time [s] (default: the schedule's duration), as for ``simulate``.
    start
        ``"cold"`` (every node at the ambient input at t = 0), or a uniform start temperature. [K]
    rtol, atol
        Tolerances of one variant, as for ``simulate`` (atol in K; energy integrals as in ``simulate``,
        :func:`~thermograph.simulate.run.integral_atol`;
        defaults those of the Rosenbrock-W stepper).
    output_dt
        Spacing of the output times. [s]
    tolerance
        ``"each"``: every variant's error norm within rtol/atol; ``"rms"``: the tolerances apply to the
        root mean square over all variants (see the module docstring).
    audit
        Carry the energy integrals (and give every variant its audit closure). Without them the
        stacked system has n instead of n + q components per variant (VIPER: 30 instead of 135),
        which makes the solver's own vector work about four times smaller.
    """
    wall0 = _time.perf_counter()
    if model.events:
        raise ThermographError(f"batches do not handle events yet ({', '.join(e.name for e in model.events)}): "
                               f"run these variants one at a time with simulate()")
    if tolerance not in ("each", "rms"):
        raise ThermographError(f"tolerance must be 'each' or 'rms', not {tolerance!r}")
    schedule = schedule or Schedule()
    t_end = float(t_end if t_end is not None else (schedule.duration or 0.0))
    if not t_end > 0:
        raise ThermographError("the run needs a positive duration: give t_end or a schedule with a duration")
    rtol = rosenbrock.RTOL if rtol is None else float(rtol)
    atol = rosenbrock.ATOL if atol is None else float(atol)
    variants = _variant_values(model, values)
    B, n, q_model = len(variants), model.n, model.q
    if B == 1:
        # one variant: the ordinary run (plain-Python right-hand side; NumPy's per-call cost on one column
        # is ~10x that of the floats, so a batch of one would be the slowest way to do it)
        return _single(model, variants[0], schedule, t_end, start, rtol, atol, output_dt, audit, wall0)
    q = q_model if audit else 0
    P = parameter_matrix(model, variants)
    K = model.constants(P)
    K_arr = np.array([np.broadcast_to(k, (B,)) for k in K]).reshape(len(K), B)
    names, nominal = model.inputs, model.input_nominal
    s0 = np.asarray(model.switch_initial, dtype=float)
    u0 = schedule.matrix(names, nominal, 0.0)
    if isinstance(start, str):
        if start != "cold":
            raise ThermographError(f"a batch starts 'cold' or from a temperature in K, not {start!r}")
        if "T_amb" not in names:
            raise ThermographError("a cold start puts every node at ambient, but the model has no T_amb input")
        start = float(u0[names.index("T_amb")])
    X0 = np.full((n, B), float(start))
    if model.initial_nodes:
        init = model._mod.initial(0.0, P, u0, s0)
        for node, v in zip(model.initial_nodes, init):
            if node in model.states:
                X0[model.states.index(node)] = v
    z0 = np.concatenate([X0, np.zeros((q, B))]).ravel()
    atol_vec = np.repeat(np.concatenate([np.full(n, atol), np.full(q, integral_atol(atol))]), B)
    solver_stats = SolverStats(method=f"{rosenbrock.METHOD} (batch)", rtol=rtol, atol=atol)
    colour, n_col, rows, cols = model._colouring()
    rows_x, cols_x = rows[rows < n], cols[rows < n]
    rows_q, cols_q = rows[rows >= n] - n, cols[rows >= n]
    if not audit:
        rows_q, cols_q = rows_q[:0], cols_q[:0]
    algebra = _BlockAlgebra(n, q, B, rows_q, cols_q, each=tolerance == "each")
    r_all = np.concatenate([rows_x, n + rows_q])
    c_all = np.concatenate([cols_x, cols_q])

    track = schedule.track(names, nominal, 0.0, t_end)
    inputs = track.at

    def fun(t, z):
        u = inputs(t)
        d = model.rhs(clock(t), z.reshape(n + q, B), u, s0, P, K)[: n + q]
        if not np.all(np.isfinite(d)):  # at a trial stage the stepper retries shorter; else it ends the run
            bad = np.flatnonzero(~np.all(np.isfinite(d), axis=0))
            raise _NonFinite(f"non-finite temperature derivatives in variant(s) {bad[:10].tolist()} "
                             f"({variants[bad[0]]})", t)
        return np.ascontiguousarray(d).ravel()

    def jac(t, z):
        # coloured forward differences of every variant in one evaluation: columns (B, colours + 1)
        u = inputs(t)
        X = z.reshape(n + q, B)[:n]
        h = FD_STEP * np.maximum(np.abs(X), 1.0)
        Xp = np.repeat(X[:, :, None], n_col + 1, axis=2)
        Xp[np.arange(n), :, colour] += h
        # states (n, B, colours + 1) against parameters (n_p, B, 1): the generated code broadcasts
        F = model.rhs(clock(t), Xp, u, s0, P[:, :, None], K_arr[:, :, None])
        # only the structural non-zeros: (nnz, B)
        vals = (F[r_all, :, colour[c_all]] - F[r_all, :, n_col]) / h[c_all]
        Jxx = np.zeros((B, n, n))
        Jxx[:, rows_x, cols_x] = vals[: len(rows_x)].T
        return _Blocks(Jxx, vals[len(rows_x):])

    t_out = np.arange(0.0, t_end + 0.5 * output_dt, output_dt)
    t_out = t_out[t_out <= t_end]
    if t_out[-1] < t_end:
        t_out = np.append(t_out, t_end)
    # every variant's formula switches on t too (a sweep of a switch-off time moves it)
    switches = time_switches(model.graph, model.parameter_names, P, 0.0, t_end)
    stops = np.unique(np.concatenate([[0.0], schedule.breakpoints(names, 0.0, t_end), switches, [t_end]]))
    clock = SegmentClock(active=len(switches) > 0)  # read by fun and jac, which run only after this line
    Zout = np.empty((len(z0), len(t_out)))  # filled in place: for 1000 VIPER variants this is 1.3 GB
    Zout[:, 0] = z0
    k_out = [1]

    def emit(tt, Zs):
        Zout[:, k_out[0]:k_out[0] + len(tt)] = Zs
        k_out[0] += len(tt)

    t0, z, wstate = 0.0, z0, {}
    for t1 in stops[1:]:
        track.segment_end = float(t1)
        clock.segment(t0, t1)
        want = t_out[(t_out > t0) & (t_out <= t1)]
        try:
            rosenbrock.integrate(fun, jac, t0, float(t1), z, algebra, rtol, atol_vec, np.inf, want, [],
                                 solver_stats, emit, knots=track.interior(), state=wstate)
        except rosenbrock.Stalled as exc:
            raise SimulationError(f"the solver stopped: {exc.message}", location=f"t = {exc.t:.3f} s") from None
        except _NonFinite as exc:
            raise SimulationError(exc.args[0], location=f"t = {exc.args[1]:.3f} s") from None
        solver_stats.segments += 1
        t0, z = float(t1), Zout[:, k_out[0] - 1].copy()
    stats = {"nfev": solver_stats.nfev, "njev": solver_stats.njev, "nlu": solver_stats.nlu,
             "steps": solver_stats.nsteps, "rejected": solver_stats.nreject, "rtol": rtol, "atol": atol,
             "variants": B, "segments": solver_stats.segments}
    Z = Zout.reshape(n + q, B, -1).transpose(1, 0, 2)  # (B, n + q, times), a view: no copy of the 1.3 GB
    T, E = Z[:, :n], Z[:, n:]
    closure = _closure(model, P, T, E, u0, s0) if audit else np.full(B, np.nan)
    stats["wall_s"] = _time.perf_counter() - wall0
    return BatchResult(model, t_out, T, E, variants, closure, schedule, stats)


def _single(model, values, schedule, t_end, start, rtol, atol, output_dt, audit, wall0) -> BatchResult:
    if isinstance(start, str) and start != "cold":
        raise ThermographError(f"a batch starts 'cold' or from a temperature in K, not {start!r}")
    r = simulate(model.with_parameters(**values), schedule, t_end, start, rtol=rtol, atol=atol, output_dt=output_dt)
    E = r.E if audit else r.E[:0]
    closure = np.array([r.audit.closure_relative if audit else np.nan])
    stats = {"nfev": r.stats.nfev, "njev": r.stats.njev, "nlu": r.stats.nlu, "steps": None, "rtol": rtol,
             "atol": atol, "variants": 1, "segments": r.stats.segments, "wall_s": _time.perf_counter() - wall0}
    return BatchResult(model, r.time, r.T[None], E[None], [dict(values)], closure, schedule, stats)


def _closure(model, P, T, E, u0, s0) -> np.ndarray:
    """Relative energy-audit closure of every variant (as :func:`~thermograph.simulate.audit.make_audit`)."""
    B = T.shape[0]
    obs = model.observe(0.0, np.full((model.n, B), 300.0), np.repeat(u0[:, None], B, axis=1),
                        np.repeat(s0[:, None], B, axis=1), P)
    C = np.array([np.broadcast_to(obs[f"C:{s}"], (B,)) for s in model.states])  # (n, B)
    dE = (E[:, :, -1] - E[:, :, 0]).T  # (q, B)
    storage = C * (T[:, :, -1] - T[:, :, 0]).T
    ext = [(model.quadrature_names.index(k), sign) for k, sign in model.external.items()
           if k in model.quadrature_names]
    into = sum(sign * dE[i] for i, sign in ext) if ext else np.zeros(B)
    through = sum(np.abs(dE[i]) for i, _ in ext) + np.abs(storage).sum(axis=0)
    closure = np.abs(into - storage.sum(axis=0))
    return np.where(through > 0, closure / np.where(through > 0, through, 1.0), 0.0)


__all__ = ["simulate_batch", "BatchResult", "parameter_matrix"]
