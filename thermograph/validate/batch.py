"""Many variants of one compiled model integrated together on the analysis grid.

Fitting and ranking candidate effects needs the model's outputs for hundreds of
parameter values and added heat flows. Integrating each with
:func:`thermograph.simulate.simulate` would cost one adaptive run apiece; here all
variants are columns of one state matrix ``(n, B)`` and advance together with a
fixed-step BDF2 scheme on the uniform analysis grid (implicit Euler for the first
step), so one vectorised right-hand-side evaluation serves every variant::

    x_{k+1} - 4/3 x_k + 1/3 x_{k-1} = 2/3 h f(t_{k+1}, x_{k+1})

Newton's method uses the base variant's analytic Jacobian (a chord iteration;
variants whose iteration stalls get their own). The discretisation error of a
1 s step (a few hundredths of a kelvin on a warm-up, up to a tenth or two on the
fastest elements) is nearly the same for every variant, so it is removed by a
defect correction: the base variant is also run once with the adaptive solver,
and ``adaptive - fixed-step`` of the base is added to every variant's outputs.
What the diagnosis then reports after ``--apply`` comes from ordinary runs of the
patched workbook, not from this integrator.

Besides parameter values, a variant may carry extra heat flows into state nodes
that are linear in the states, ``Q = a . x + c(t)`` [W] (the generic "heat missing
at a node" candidates), and an added FMEP series [kPa] (an unmodelled friction term).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from thermograph.errors import SimulationError
from thermograph.simulate import Schedule, simulate

#: Newton tolerance of the implicit step [K] and iteration limits.
NEWTON_TOL = 1e-5
CHORD_ITER = 12
#: Sub-steps of the first step (the start is the fastest part of a warm-up).
FIRST_SUBSTEPS = 8
OWN_JACOBIAN_ITER = 8
#: Columns per block (memory: steps x states x columns floats).
BLOCK = 256
#: Tolerances of the adaptive reference run of the base variant.
REFERENCE_METHOD, REFERENCE_RTOL, REFERENCE_ATOL = "LSODA", 1e-6, 1e-6


@dataclass
class Variant:
    """One column: parameter values, extra heat flows and an added FMEP.

    values
        Base parameter name -> value (others at the model's values).
    heat
        List of (state node, a (n,) [W/K], c (T,) [W]): heat ``a . x + c`` into the node.
    fmep
        Added FMEP on the grid [kPa] (reported in ``FMEP:total`` and ``FMEP:rubbing``),
        or None.
    label
        Free text (what the column is for).
    """

    values: dict = field(default_factory=dict)
    heat: list = field(default_factory=list)
    fmep: np.ndarray | None = None
    label: str = ""


def parameter_vector(model, values: dict) -> np.ndarray:
    """The full parameter vector of ``model`` with some base parameters changed (no new model object).

    Same numbers as ``model.with_parameters(**values).p``, which compiles the
    generated module again for every variant; here only its ``parameters``
    function is evaluated. Falls back to ``with_parameters`` if the compiled
    model's internals change.
    """
    if not values:
        return model.p
    if hasattr(model, "parameter_vector"):
        return model.parameter_vector(**values)
    try:
        base = list(model.base_parameters)
        p_base = np.array(model._p_base, dtype=float)
        for name, v in values.items():
            if name not in base:
                return model.with_parameters(**values).p  # raises the model's own error
            p_base[base.index(name)] = v
        return np.asarray(model._mod.parameters(model._full_from_base(p_base)), dtype=float)
    except AttributeError:
        return model.with_parameters(**values).p


class Batch:
    """The fast twin of a model on a uniform grid; see the module docstring.

    Parameters
    ----------
    model
        A compiled model (usually the graph with every candidate effect at null).
    schedule
        Its operating inputs.
    grid
        Uniform output times starting at 0. [s]
    start
        ``"cold"``, a uniform temperature [K], ``{node: K}`` or ``"hot"``.
    outputs
        Observable names to return (``T:<node>``, ``FMEP:total``, ``fuel`` ...).
    hot_inputs
        Inputs of the hot-start conditioning point ({input: value}).
    reference
        An adaptive run of ``model`` on exactly ``grid`` (re-used instead of running one).
    extra
        Variants integrated together with the base run that the defect correction
        needs (their corrected outputs are in ``extra_outputs``): a batch for free.
    chunk
        Columns integrated together (a chord iteration runs until all columns of a
        chunk converge, so the chunking is part of what is computed).
    executor
        A ``dask.distributed.Client``: :meth:`run` sends its chunks to the cluster's
        workers (the batch travels once); the same chunks give the same numbers as
        a serial run.
    """

    def __init__(self, model, schedule: Schedule, grid, start="cold", outputs=(), hot_inputs=None, reference=None,
                 extra=(), chunk: int = BLOCK, executor=None):
        self.model = model
        # columns per integration; with an executor (a dask.distributed Client) the chunks are its tasks
        self.chunk, self.executor, self._remote_self = max(1, int(chunk)), executor, None
        self.schedule = schedule
        self.t = np.asarray(grid, dtype=float)
        steps = np.diff(self.t)
        if self.t.size < 3 or not np.allclose(steps, steps[0], rtol=1e-9, atol=1e-9) or self.t[0] != 0.0:
            raise SimulationError("the analysis grid must be uniform, start at 0 s and have at least 3 points")
        self.h = float(steps[0])
        self.start = start
        self.hot_inputs = hot_inputs
        self.outputs = tuple(outputs)
        self.U = schedule.matrix(model.inputs, model.input_nominal, self.t)
        self.n = model.n
        self.capacities = model.capacities()
        vd = model.graph.displacement
        self.V_d = model.parameter(vd) if vd else None
        self._p_cache: dict = {}
        self.iterations = 0  # chord iterations (right-hand-side evaluations of all columns), for profiling
        if reference is not None and (len(reference.time) != self.t.size or
                                      not np.allclose(reference.time, self.t)):
            raise SimulationError("the reference run is not on the analysis grid")
        self.reference = reference if reference is not None else simulate(
            model, schedule, float(self.t[-1]), start=start, t_eval=self.t, rtol=REFERENCE_RTOL,
            atol=REFERENCE_ATOL, method=REFERENCE_METHOD, hot_inputs=hot_inputs)
        ref = self.reference.observables
        missing = [o for o in self.outputs if o not in ref]
        if missing:
            raise SimulationError(f"the model has no output {', '.join(missing)}")
        extra = list(extra)
        #: labels of variants that could not be integrated (their outputs are the base's: they explain nothing)
        self.failed: list[str] = []
        try:
            # finite-difference Jacobians at a standstill take logs of zero speed terms: the finiteness checks,
            # not RuntimeWarnings from generated code, report what matters (as in _integrate_robust)
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                first = self._integrate([Variant()] + extra[: BLOCK - 1])
            done = BLOCK - 1
        except SimulationError:  # one of the extra columns: the base alone, the extras with run()'s fallback
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                first = self._integrate([Variant()])
            done = 0
        self.defect = {o: ref[o] - first[o][0] for o in self.outputs}
        self.base = {o: np.asarray(ref[o], dtype=float) for o in self.outputs}
        self.extra_outputs = {o: first[o][1:] + self.defect[o] for o in self.outputs}
        self._add_fmep(self.extra_outputs, extra[:done])
        if len(extra) > done:
            more = self.run(extra[done:])
            self.extra_outputs = {o: np.vstack([self.extra_outputs[o], more[o]]) for o in self.outputs}

    # ------------------------------------------------------------------ parameters
    def _p(self, values: dict) -> np.ndarray:
        key = tuple(sorted(values.items()))
        if key not in self._p_cache:
            if len(self._p_cache) > 4096:
                self._p_cache.clear()
            self._p_cache[key] = parameter_vector(self.model, values)
        return self._p_cache[key]

    def heat_of_fmep(self, fmep) -> np.ndarray:
        """Friction power [W] on the grid of an FMEP series [kPa] (four-stroke: FMEP 1e3 V_d N / 120)."""
        if self.V_d is None:
            raise SimulationError("the engine declares no displacement; friction power needs one")
        N = self.U[self.model.inputs.index("N")]
        return np.asarray(fmep) * 1e3 * self.V_d * N / 120.0

    # ------------------------------------------------------------------ integration
    def run(self, variants: list[Variant]) -> dict[str, np.ndarray]:
        """Outputs ``name -> (len(variants), T)`` for the variants, defect-corrected."""
        out = {o: np.empty((len(variants), self.t.size)) for o in self.outputs}
        blocks = [variants[b0:b0 + self.chunk] for b0 in range(0, len(variants), self.chunk)]
        if self.executor is not None and len(blocks) > 1:
            parts = self._remote(blocks)
        else:
            parts = [self._integrate_robust(block) for block in blocks]
        b0 = 0
        for block, res in zip(blocks, parts):
            for o in self.outputs:
                out[o][b0:b0 + len(block)] = res[o] + self.defect[o]
            b0 += len(block)
        self._add_fmep(out, variants)
        return out

    def _remote(self, blocks) -> list[dict]:
        """The chunks as tasks of the executor's cluster, results in order (failed labels merged)."""
        client = self.executor
        if self._remote_self is None:
            self._remote_self = client.scatter(self, broadcast=True)
        futures = [client.submit(_run_block, self._remote_self, block, pure=False) for block in blocks]
        parts = []
        for res, failed in client.gather(futures):
            parts.append(res)
            self.failed.extend(failed)
        return parts

    def __getstate__(self):
        # what a worker needs: no client, no cache of parameter vectors
        state = dict(self.__dict__)
        state.update(executor=None, _remote_self=None, _p_cache={})
        return state

    def _integrate_robust(self, variants: list[Variant]) -> dict[str, np.ndarray]:
        """:meth:`_integrate`, halving a block that fails until the failing variants are found.

        A variant that cannot be integrated (a screening step that makes a film balance
        unsolvable, temperatures that run away) gets the base outputs before the defect
        correction, so it changes nothing and explains nothing; its label is kept in
        ``failed``. One bad column must not stop the diagnosis of all the others.
        """
        try:
            # a column that runs away overflows in the generated code before the finiteness check names it:
            # that check, not a RuntimeWarning pointing into generated code, is the report
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                return self._integrate(variants)
        except SimulationError:
            if len(variants) == 1:
                self.failed.append(variants[0].label or repr(variants[0].values))
                return {o: (self.base[o] - self.defect[o])[None, :].copy() for o in self.outputs}
            half = len(variants) // 2
            a, b = self._integrate_robust(variants[:half]), self._integrate_robust(variants[half:])
            return {o: np.vstack([a[o], b[o]]) for o in self.outputs}

    def _add_fmep(self, out: dict, variants: list[Variant]) -> None:
        """Add each variant's extra FMEP [kPa] to the FMEP outputs (rows of ``out`` in the order of ``variants``)."""
        for o in ("FMEP:total", "FMEP:rubbing"):
            if o in out:
                for j, v in enumerate(variants):
                    if v.fmep is not None:
                        out[o][j] += v.fmep

    def _initial(self, P, variants):
        m, n, B = self.model, self.n, len(variants)
        u0 = self.U[:, 0]
        s0 = np.repeat(np.asarray(m.switch_initial, dtype=float)[:, None], B, axis=1)
        start = self.start
        if isinstance(start, str) and start == "hot":
            from thermograph.simulate.steady import steady_state
            u_hot = u0.copy()
            for name, v in (self.hot_inputs or {}).items():
                u_hot[m.inputs.index(name)] = float(v)
            x0 = np.empty((n, B))
            for b, v in enumerate(variants):
                mv = m.with_parameters(**v.values) if v.values else m
                x0[:, b], s0[:, b] = steady_state(mv, u_hot, s0[:, b])
            return x0, s0
        if isinstance(start, str):
            if start != "cold" or "T_amb" not in m.inputs:
                raise SimulationError(f"unknown start {start!r}")
            start = float(u0[m.inputs.index("T_amb")])
        if isinstance(start, dict):
            x0 = np.repeat(np.array([float(start[s]) for s in m.states])[:, None], B, axis=1)
        else:
            x0 = np.full((n, B), float(start))
        if m.initial_nodes:
            for b in range(B):
                for node, T in m.initial_overrides(u0, s0[:, b], P[:, b]).items():
                    if node in m.states:
                        x0[m.states.index(node), b] = T
        return x0, s0

    def _integrate(self, variants: list[Variant]) -> dict[str, np.ndarray]:
        m, n, h, t, U = self.model, self.n, self.h, self.t, self.U
        B, T = len(variants), t.size
        P = np.stack([self._p(v.values) for v in variants], axis=1)
        # extra heat: Q_b = A[b] . x_b + C[b](t) into node; assembled as (n, B) per step
        A = np.zeros((n, n, B))   # d(heat into node i)/dx_j for column b
        Cq = np.zeros((n, B, T))  # exogenous heat into node i [W]
        for b, v in enumerate(variants):
            for node, a, c in v.heat:
                i = m.states.index(node)
                if a is not None:
                    A[i, :, b] += a
                if c is not None:
                    Cq[i, b] += c
        has_heat = bool(np.any(A) or np.any(Cq))
        inv_c = 1.0 / self.capacities
        x0, s = self._initial(P, variants)
        X = np.empty((T, n, B))
        X[0] = x0
        S = np.empty((T, s.shape[0], B))
        S[0] = s
        ev_old = m.event_values(t[0], x0, U[:, 0], s, P) if m.events else None
        zq = np.zeros((m.q, B))

        def f(k, x, s, frac=None):
            if frac is None:
                d = m.rhs(t[k], np.vstack([x, zq]), U[:, k], s, P)[:n]
                cq = Cq[:, :, k] if has_heat else None
            else:  # inside the first step (sub-steps): inputs and heat interpolated
                tt = t[0] + frac * h
                uu = self.schedule.matrix(m.inputs, m.input_nominal, tt)
                d = m.rhs(tt, np.vstack([x, zq]), uu, s, P)[:n]
                cq = (1 - frac) * Cq[:, :, 0] + frac * Cq[:, :, 1] if has_heat else None
            if has_heat:
                d = d + inv_c[:, None] * (np.einsum("ijb,jb->ib", A, x) + cq)
            return d

        for k in range(T - 1):
            if k == 0:
                # the start is the fastest part of a warm-up: the first step in sub-steps (BDF2 after one Euler)
                x = self._first_step(X[0], s, P, f)
            else:
                rest, gam = (4.0 * X[k] - X[k - 1]) / 3.0, 2.0 * h / 3.0
                xp = 3.0 * (X[k] - X[k - 1]) + X[k - 2] if k > 1 else 2.0 * X[k] - X[k - 1]
                x = self._newton(k + 1, xp, rest, gam, s, P, f)
            X[k + 1] = x
            if m.events:
                ev = m.event_values(t[k + 1], x, U[:, k + 1], s, P)
                s = s.copy()
                for j, spec in enumerate(m.events):
                    old, new = ev_old[j], ev[j]
                    if spec.direction > 0:
                        hit = (old < 0) & (new >= 0)
                    elif spec.direction < 0:
                        hit = (old > 0) & (new <= 0)
                    else:
                        hit = (old * new <= 0) & (old != new)
                    for sw, val in spec.assign.items():
                        s[m.switches.index(sw), hit] = val
                ev_old = ev
            S[k + 1] = s
        return self._observe(X, S, P)

    def _first_step(self, x0, s, P, f):
        hs = self.h / FIRST_SUBSTEPS
        prev, x = None, x0
        for j in range(1, FIRST_SUBSTEPS + 1):
            frac = j / FIRST_SUBSTEPS
            if prev is None:
                rest, gam, xp = x, hs, x.copy()
            else:
                rest, gam, xp = (4.0 * x - prev) / 3.0, 2.0 * hs / 3.0, 2.0 * x - prev
            new = self._newton(1, xp, rest, gam, s, P, f, frac=frac)
            prev, x = x, new
        return x

    def _newton(self, k, xp, rest, gam, s, P, f, frac=None):
        m, n = self.model, self.n
        z0 = np.concatenate([xp[:, 0], np.zeros(m.q)])
        J = m.jacobian(self.t[k], z0, self.U[:, k], s[:, 0], P[:, 0], sparse=False)[:n, :n]
        Mi = np.linalg.inv(np.eye(n) - gam * J)
        x = xp
        for _ in range(CHORD_ITER):
            G = x - rest - gam * f(k, x, s, frac)
            dx = -(Mi @ G)
            x = x + dx
            self.iterations += 1
            if not np.all(np.isfinite(x)):
                raise SimulationError("a variant's temperatures became non-finite", location=f"t = {self.t[k]:.1f} s")
            if np.max(np.abs(dx)) < NEWTON_TOL:
                return x
        bad = np.flatnonzero(np.max(np.abs(dx), axis=0) >= NEWTON_TOL)
        for b in bad:  # a variant far from the base: its own Jacobian
            xb = x[:, b:b + 1]
            for _ in range(OWN_JACOBIAN_ITER):
                Jb = m.jacobian(self.t[k], np.concatenate([xb[:, 0], np.zeros(m.q)]), self.U[:, k], s[:, b],
                                P[:, b], sparse=False)[:n, :n]
                Gb = xb - rest[:, b:b + 1] - gam * self._f_col(f, k, x, xb, b, s, frac)
                dxb = -np.linalg.solve(np.eye(n) - gam * Jb, Gb)
                xb = xb + dxb
                if np.max(np.abs(dxb)) < NEWTON_TOL:
                    break
            else:
                raise SimulationError(f"the implicit step does not converge for variant {b}",
                                      location=f"t = {self.t[k]:.1f} s")
            x[:, b] = xb[:, 0]
        return x

    @staticmethod
    def _f_col(f, k, x, xb, b, s, frac=None):
        xx = x.copy()
        xx[:, b] = xb[:, 0]
        return f(k, xx, s, frac)[:, b:b + 1]

    def _observe(self, X, S, P) -> dict[str, np.ndarray]:
        m = self.model
        T, n, B = X.shape
        out = {o: np.empty((B, T)) for o in self.outputs}
        chunk = max(1, 20000 // max(B, 1))
        for k0 in range(0, T, chunk):
            k1 = min(T, k0 + chunk)
            L = k1 - k0
            x = X[k0:k1].transpose(1, 0, 2).reshape(n, L * B)          # (n, L*B), time-major blocks
            u = np.repeat(self.U[:, k0:k1], B, axis=1)
            s = S[k0:k1].transpose(1, 0, 2).reshape(S.shape[1], L * B)
            p = np.tile(P, (1, L))
            tt = np.repeat(self.t[k0:k1], B)
            obs = m.observe(tt, x, u, s, p)
            for o in self.outputs:
                out[o][:, k0:k1] = np.broadcast_to(obs[o], (L * B,)).reshape(L, B).T
        return out


def _run_block(batch: Batch, block: list[Variant]):
    """One task on a worker: a chunk's outputs before the defect correction, and the labels that failed."""
    n0 = len(batch.failed)
    res = batch._integrate_robust(block)
    return res, batch.failed[n0:]


__all__ = ["Batch", "Variant"]
