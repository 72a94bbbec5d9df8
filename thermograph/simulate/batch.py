"""Many parameter variants of one compiled model integrated together, as one system.

All variants are columns of one state matrix ``(n + q, B)``: one evaluation of the
generated (element-wise) right-hand side serves every variant, and scipy's BDF
method -- the same method as :func:`thermograph.simulate.simulate` -- steps the
stacked system. Its Jacobian is block diagonal (variants do not interact), so
the linear algebra is done per block: every Newton matrix ``I - c J`` is
inverted as a stack of ``B`` small ``n x n`` blocks (``numpy.linalg.inv`` on a
``(B, n, n)`` array), and the energy integrals, which do not feed back, are
eliminated from it in closed form::

    [I - c Jxx   0] [dx]   [bx]          dx = (I - c Jxx)^-1 bx
    [ -c Jqx     I] [dq] = [bq]    ->    dq = bq + c Jqx dx

Error control: BDF measures the local error as the root mean square over all
components. With ``tolerance="each"`` (default) rtol and atol are divided by
``sqrt(B)``, which makes the error norm of every single variant at most the
one-at-a-time tolerance (the stacked norm squared is the sum of the variants'
norms squared over ``B``); ``"rms"`` keeps the tolerances as given (faster, every
variant's error bounded only on average).
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np
from scipy import sparse as sps
from scipy.integrate import BDF

from thermograph.errors import SimulationError, ThermographError
from thermograph.simulate.inputs import Schedule

KELVIN = 273.15
#: Relative finite-difference step of the batched Jacobian (same as the model's own).
FD_STEP = 1e-7


class _Blocks:
    """``c J`` of the stacked system as per-variant blocks: Jxx (B, n, n) dense, Jqx as values (B, nnz)."""

    __array_ufunc__ = None  # so that numpy scalars times a block matrix come to __rmul__

    def __init__(self, xx, qx):
        self.xx, self.qx = xx, qx

    def __rmul__(self, c):
        return _Blocks(c * self.xx, c * self.qx)

    __mul__ = __rmul__


class _Identity:
    """The identity of the stacked system; ``I - c J`` gives the Newton matrix to invert."""

    __array_ufunc__ = None

    def __sub__(self, cJ: _Blocks):
        return cJ


class _BlockLU:
    """Inverts ``I - c J`` block by block and solves with it (the energy integrals in closed form)."""

    def __init__(self, n, q, B, rows_q, cols_q, stats):
        self.n, self.q, self.B, self.cols_q, self.stats = n, q, B, cols_q, stats
        # sums the (B, nnz) products c Jqx[e] dx[col e] into their rows
        self.to_rows = sps.csr_matrix((np.ones(len(rows_q)), (np.arange(len(rows_q)), rows_q)),
                                      shape=(len(rows_q), q))

    def lu(self, cJ: _Blocks):
        self.stats["nlu"] += 1
        try:
            inv = np.linalg.inv(np.eye(self.n) - cJ.xx)
        except np.linalg.LinAlgError:
            raise SimulationError("the Newton matrix of a variant is singular (a variant without a thermal path "
                                  "or with zero heat capacity?)") from None
        return inv, cJ.qx

    def solve(self, LU, b):
        inv, cqx = LU
        n = self.n
        b = b.reshape(self.B, n + self.q)
        dx = np.matmul(inv, b[:, :n, None])[:, :, 0]
        dq = b[:, n:] + (self.to_rows.T @ (cqx * dx[:, self.cols_q]).T).T
        return np.concatenate([dx, dq], axis=1).ravel()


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
        from thermograph.simulate.results import Result, SolverStats
        if self.E.shape[1] != self.model.q:
            raise ThermographError("this batch ran without energy integrals (audit=False): no Result with an audit")
        m = self.model.with_parameters(**self.values[b])
        U = self.schedule.matrix(m.inputs, m.input_nominal, self.time)
        S = np.repeat(m.switch_initial[:, None], len(self.time), axis=1)
        T, E = self.T[b], self.E[b]
        audit = make_audit(m.quadrature_names, m.external, E[:, -1], E[:, 0], m.capacities(), m.states,
                           T[:, -1], T[:, 0])
        stats = SolverStats(method="BDF (batch)", rtol=self.stats.get("rtol", 0.0), atol=self.stats.get("atol", 0.0))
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


def simulate_batch(model, values, schedule: Schedule | None = None, t_end: float | None = None, start="cold", *,
                   rtol: float = 1e-6, atol: float = 1e-6, output_dt: float = 1.0,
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
        Tolerances of one variant, as for ``simulate`` (atol in K; energy integrals get 1e3 atol in J).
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
    z0 = np.concatenate([X0, np.zeros((q, B))]).T.ravel()
    scale = 1.0 / np.sqrt(B) if tolerance == "each" else 1.0
    atol_vec = np.tile(np.concatenate([np.full(n, atol), np.full(q, 1e3 * atol)]), B) * scale
    stats = {"nfev": 0, "njev": 0, "nlu": 0, "steps": 0, "rtol": rtol, "atol": atol, "variants": B}
    colour, n_col, rows, cols = model._colouring()
    rows_x, cols_x = rows[rows < n], cols[rows < n]
    rows_q, cols_q = rows[rows >= n] - n, cols[rows >= n]
    if not audit:
        rows_q, cols_q = rows_q[:0], cols_q[:0]
    linalg = _BlockLU(n, q, B, rows_q, cols_q, stats)
    r_all = np.concatenate([rows_x, n + rows_q])
    c_all = np.concatenate([cols_x, cols_q])

    def fun(t, z):
        u = schedule.matrix(names, nominal, t)
        Z = z.reshape(B, n + q).T
        d = model.rhs(t, Z, u, s0, P, K)[: n + q]
        if not np.all(np.isfinite(d)):
            bad = np.flatnonzero(~np.all(np.isfinite(d), axis=0))
            raise SimulationError(f"non-finite temperature derivatives in variant(s) {bad[:10].tolist()} "
                                  f"({variants[bad[0]]})", location=f"t = {t:.3f} s")
        return np.ascontiguousarray(d.T).ravel()

    def jac(t, z):
        # coloured forward differences of every variant in one evaluation: columns (B, colours + 1)
        stats["njev"] += 1
        u = schedule.matrix(names, nominal, t)
        X = z.reshape(B, n + q)[:, :n].T
        h = FD_STEP * np.maximum(np.abs(X), 1.0)
        Xp = np.repeat(X[:, :, None], n_col + 1, axis=2)
        Xp[np.arange(n), :, colour] += h
        # states (n, B, colours + 1) against parameters (n_p, B, 1): the generated code broadcasts
        F = model.rhs(t, Xp, u, s0, P[:, :, None], K_arr[:, :, None])
        # only the structural non-zeros: (nnz, B)
        vals = (F[r_all, :, colour[c_all]] - F[r_all, :, n_col]) / h[c_all]
        Jxx = np.zeros((B, n, n))
        Jxx[:, rows_x, cols_x] = vals[: len(rows_x)].T
        return _Blocks(Jxx, vals[len(rows_x):].T)

    t_out = np.arange(0.0, t_end + 0.5 * output_dt, output_dt)
    t_out = t_out[t_out <= t_end]
    if t_out[-1] < t_end:
        t_out = np.append(t_out, t_end)
    stops = np.concatenate([[0.0], schedule.breakpoints(names, 0.0, t_end), [t_end]])
    Zout = np.empty((len(z0), len(t_out)))  # filled in place: for 1000 VIPER variants this is 1.3 GB
    Zout[:, 0] = z0
    k_out = 1
    t0, z = 0.0, z0
    for t1 in stops[1:]:
        solver = BDF(fun, t0, z, float(t1), rtol=rtol * scale, atol=atol_vec,
                     jac=sps.csc_matrix((len(z0), len(z0))))
        # the block-diagonal linear algebra in place of scipy's dense or sparse LU
        solver.jac, solver.I = jac, _Identity()
        solver.J = jac(t0, z)
        solver.lu, solver.solve_lu = linalg.lu, linalg.solve
        want = t_out[(t_out > t0) & (t_out <= t1)]
        i = 0
        while solver.status == "running":
            solver.step()
            stats["steps"] += 1
            if solver.status == "failed":
                raise SimulationError(f"the solver stopped: {solver.message}", location=f"t = {solver.t:.3f} s")
            j = i
            while j < len(want) and want[j] <= solver.t:
                j += 1
            if j > i:
                dense = solver.dense_output()
                Zout[:, k_out:k_out + j - i] = np.atleast_2d(dense(want[i:j])).reshape(len(z0), -1)
                k_out += j - i
                i = j
        stats["nfev"] += solver.nfev
        stats["segments"] = stats.get("segments", 0) + 1
        t0, z = float(t1), solver.y.copy()
    Z = Zout.reshape(B, n + q, -1)
    T, E = Z[:, :n], Z[:, n:]
    closure = _closure(model, P, T, E, u0, s0) if audit else np.full(B, np.nan)
    stats["wall_s"] = _time.perf_counter() - wall0
    return BatchResult(model, t_out, T, E, variants, closure, schedule, stats)


def _single(model, values, schedule, t_end, start, rtol, atol, output_dt, audit, wall0) -> BatchResult:
    from thermograph.simulate.run import simulate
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
