"""The compiled model: generated NumPy functions plus the names that give them meaning.

``compile_graph(graph)`` returns a new, frozen :class:`CompiledModel`. It keeps
its own copy of the graph, so later edits of the graph never change it.
Parameter values are arguments of the generated functions: ``with_parameters``
gives a variant without recompiling.

The state vector seen by the solver is ``z = [T of every state node (K),
E of every energy integral (J)]``; the energy integrals (one per link, source,
friction term and boundary flow) make the energy audit exact: the closure
``sum C_i dT_i = sum of external energies`` is a linear invariant of the
system, which the BDF and Radau methods preserve.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import time
import types
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from thermograph.compile import cache
from thermograph.compile.codegen import CODEGEN_VERSION, generate
from thermograph.compile.equations import SymbolicSystem, build_system
from thermograph.errors import CompileError, GraphError, SimulationError
from thermograph.graph import EngineGraph
from thermograph.graph import parameters as parammod


@dataclass(frozen=True)
class EventSpec:
    name: str
    direction: int
    assign: dict


@dataclass
class CompileInfo:
    """How the model was obtained: from the cache or compiled, and how long it took [s]."""

    cached: bool
    seconds: float
    n_states: int
    n_algebraic: int
    n_quadratures: int
    jacobian_nonzeros: int
    timings: dict = field(default_factory=dict)


_MODULES: dict[str, types.ModuleType] = {}


def _module(source: str) -> types.ModuleType:
    """The generated module of ``source``, executed once per process (it holds no state, so variants share it)."""
    key = hashlib.sha256(source.encode()).hexdigest()
    mod = _MODULES.get(key)
    if mod is None:
        mod = types.ModuleType("thermograph_generated_model")
        # our own generated code (no user text reaches it, see codegen)
        exec(compile(source, "<thermograph generated model>", "exec"), mod.__dict__)  # noqa: S102
        if len(_MODULES) > 64:  # a long session compiling many structures: keep memory bounded
            _MODULES.clear()
        _MODULES[key] = mod
    return mod


class CompiledModel:
    """A frozen, compiled engine model. Build with :func:`compile_graph`."""

    def __init__(self, graph: EngineGraph, source: str, meta: dict, p_base: np.ndarray, info: CompileInfo,
                 system: SymbolicSystem | None = None):
        self.graph = graph
        self.source = source
        self.meta = meta
        self.info = info
        self._system = system
        self._mod = _module(source)
        self.states: tuple[str, ...] = tuple(meta["states"])
        self.algebraic_names: tuple[str, ...] = tuple(meta["algebraic"])  # nodes and signals, in solve order
        self.algebraic_nodes: tuple[str, ...] = tuple(meta["algebraic_nodes"])
        self.signals: tuple[str, ...] = tuple(meta["signals"])
        self.inputs: tuple[str, ...] = tuple(meta["inputs"])
        self.switches: tuple[str, ...] = tuple(meta["switches"])
        self.switch_initial = np.array(meta["switch_initial"], dtype=float)
        self.parameter_names: tuple[str, ...] = tuple(meta["params"])
        self.base_parameters: tuple[str, ...] = tuple(meta["base"])
        self.observable_names: tuple[str, ...] = tuple(meta["observables"])
        self.quadrature_names: tuple[str, ...] = tuple(meta["quadratures"])
        self.external: dict[str, int] = dict(meta["external"])
        self.events = [EventSpec(e["name"], e["direction"], e["assign"]) for e in meta["events"]]
        self.initial_nodes: tuple[str, ...] = tuple(meta["initial_nodes"])
        self.input_nominal = np.array(meta["input_nominal"], dtype=float)
        pat = meta["pattern"]
        self._pattern = {b: (np.array([i for bb, i, _ in pat if bb == b], dtype=int),
                             np.array([j for bb, _, j in pat if bb == b], dtype=int),
                             np.array([k for k, (bb, _, _) in enumerate(pat) if bb == b], dtype=int))
                         for b in ("Fx", "Fy", "Gx", "Gy", "Qx", "Qy")}
        self.analytic_jacobian = bool(meta.get("analytic_jacobian", True))
        self._p_base = np.asarray(p_base, dtype=float)
        self.p = self._mod.parameters(self._full_from_base(self._p_base))
        self._set_constants()
        self.n = len(self.states)
        self.m = len(self.algebraic_names)
        self.q = len(self.quadrature_names)
        self._obs_index = {name: i for i, name in enumerate(self.observable_names)}

    def __reduce__(self):
        # pickles as what it was built from (the generated module is executed again, once per process):
        # how a model travels to the workers of a distributed sweep
        return (CompiledModel, (self.graph, self.source, self.meta, self._p_base, self.info))

    # ---------------------------------------------------------------- parameters
    def _set_constants(self):
        # parameter-only subexpressions of the right-hand side, and Python-float copies for the scalar path
        self._k = self._mod.constants(self.p)
        self._p_list = [float(v) for v in np.ravel(self.p)] if np.ndim(self.p) == 1 else None
        self._k_list = [float(v) for v in self._k] if self._p_list is not None else None

    def constants(self, p=None):
        """Parameter-only subexpressions of the right-hand side for parameter vector(s) ``p``."""
        return self._k if p is None else self._mod.constants(p)

    def parameter_vector(self, **values) -> np.ndarray:
        """The full parameter vector with some base parameters changed (same as ``with_parameters(...).p``)."""
        p_base = self._p_base.copy()
        for name, v in values.items():
            if name not in self.parameter_names:
                raise GraphError(f"unknown parameter {name!r}", location=f"parameter {name}")
            if name not in self.base_parameters:
                raise GraphError(f"parameter {name} is a formula; edit the graph to change it",
                                 location=f"parameter {name}")
            p_base[self.base_parameters.index(name)] = v
        return self._mod.parameters(self._full_from_base(p_base))

    def _full_from_base(self, p_base):
        full = np.zeros((len(self.parameter_names),) + np.shape(p_base)[1:])
        idx = [self.parameter_names.index(b) for b in self.base_parameters]
        full[idx] = p_base
        return full

    def parameter(self, name: str) -> float:
        """Numeric value of a parameter (formulas evaluated)."""
        try:
            return float(np.asarray(self.p[self.parameter_names.index(name)]).ravel()[0])
        except ValueError:
            raise GraphError(f"unknown parameter {name!r}", location=f"parameter {name}") from None

    def with_parameters(self, **values) -> "CompiledModel":
        """A variant with new numeric values for some base parameters (no recompilation).

        A parameter defined by a formula cannot be overridden here: change the
        graph (its formula is part of the compiled structure).
        """
        p_base = self._p_base.copy()
        for name, v in values.items():
            if name not in self.parameter_names:
                raise GraphError(f"unknown parameter {name!r}", location=f"parameter {name}")
            if name not in self.base_parameters:
                raise GraphError(f"parameter {name} is a formula; edit the graph to change it",
                                 location=f"parameter {name}")
            p_base[self.base_parameters.index(name)] = v
        g = self.graph.with_parameters(**values)
        # same symbolic structure, but inspection must show the variant's parameter values
        system = dataclasses.replace(self._system, graph=g) if self._system is not None else None
        return CompiledModel(g, self.source, self.meta, p_base, self.info, system)

    # ---------------------------------------------------------------- numerics
    def algebraic(self, t, x, u, s, p=None):
        """Temperatures of the stream and film nodes [K] for states ``x``."""
        try:
            p, k = (self.p, self._k) if p is None else (p, self._mod.constants(p))
            return self._mod.algebraic(t, x, p, u, s, k)
        except self._mod.FilmNotConverged as exc:
            k = exc.args[0]
            raise SimulationError(f"the balance of film node {self.algebraic_names[k]} has no solution near "
                                  f"the current state (Newton's method did not converge)",
                                  location=f"t = {float(np.ravel(t)[0]):.3f} s") from None

    def rhs(self, t, z, u, s, p=None, k=None):
        """Time derivative of the augmented state ``z = [T, E]``.

        ``p`` is a full parameter vector (``(n_p,)`` or ``(n_p, B)`` for a batch);
        ``k`` its :meth:`constants` when the caller has them already.
        """
        try:
            if p is None and np.ndim(z) == 1 and self._p_list is not None:
                try:
                    # one state vector: the generated plain-Python version, on floats
                    out = self._mod.rhs_scalar(float(t), np.asarray(z[: self.n]).tolist(), self._p_list,
                                               np.asarray(u).tolist(), np.asarray(s).tolist(), self._k_list)
                    return np.array(out)
                except self._mod.FilmNotConverged:
                    raise
                except (ArithmeticError, ValueError, TypeError):
                    pass  # a domain error or overflow: NumPy's version gives the inf/nan the caller checks for
            if p is None:
                p, k = self.p, self._k
            elif k is None:
                k = self._mod.constants(p)
            return self._mod.rhs(t, z[: self.n], p, u, s, k)
        except self._mod.FilmNotConverged as exc:
            k = exc.args[0]
            raise SimulationError(f"the balance of film node {self.algebraic_names[k]} has no solution near "
                                  f"the current state (Newton's method did not converge)",
                                  location=f"t = {float(np.ravel(t)[0]):.3f} s") from None

    #: Above this size the Jacobian is assembled and returned as a sparse matrix.
    SPARSE_ABOVE = 150

    def jacobian(self, t, z, u, s, p=None, sparse: bool | None = None):
        """Jacobian of :meth:`rhs` with respect to ``z`` (algebraic nodes eliminated by the chain rule).

        ``J = F_x - F_y G_y^-1 G_x`` where F is the state derivative, G the algebraic
        residuals in solve order (G_y lower triangular). Dense for small models,
        ``scipy.sparse.csc_matrix`` above :attr:`SPARSE_ABOVE` states + integrals.
        """
        p = self.p if p is None else p
        n, m, q = self.n, self.m, self.q
        sparse = (n + q > self.SPARSE_ABOVE) if sparse is None else sparse
        if not self.analytic_jacobian:
            return self._jacobian_fd(t, z, u, s, p, sparse)
        x = z[: self.n]
        y = self.algebraic(t, x, u, s, p)
        vals = self._mod.jacobian_values(t, x, y, p, u, s)
        if sparse:
            return self._jacobian_sparse(vals)

        def block(name, shape):
            out = np.zeros(shape)
            r, c, k = self._pattern[name]
            if len(k):
                out[r, c] = vals[k]
            return out

        Fx, Fy = block("Fx", (n, n)), block("Fy", (n, m))
        J = np.zeros((n + q, n + q))
        Qx = block("Qx", (q, n))
        if m:
            Gx, Gy = block("Gx", (m, n)), block("Gy", (m, m))
            dy_dx = -np.linalg.solve(Gy, Gx)
            J[:n, :n] = Fx + Fy @ dy_dx
            J[n:, :n] = Qx + block("Qy", (q, m)) @ dy_dx
        else:
            J[:n, :n] = Fx
            J[n:, :n] = Qx
        return J

    def _jacobian_fd(self, t, z, u, s, p, sparse):
        """Forward differences in one vectorised evaluation of the perturbed states.

        Columns that share no row of the structural pattern are perturbed together
        (a greedy column colouring), so a sparse network needs a few columns, not one per
        state. The energy integrals do not feed back, so their columns are zero.
        """
        n, q = self.n, self.q
        x = np.asarray(z[:n], dtype=float)
        h = 1e-7 * np.maximum(np.abs(x), 1.0)
        colour, n_col, rows, cols = self._colouring()
        X = np.repeat(x[:, None], n_col + 1, axis=1)
        X[np.arange(n), colour] += h
        U = np.repeat(np.asarray(u, dtype=float)[:, None], n_col + 1, axis=1)
        Sw = np.repeat(np.asarray(s, dtype=float)[:, None], n_col + 1, axis=1)
        P = np.asarray(p, dtype=float)
        P = np.repeat(P[:, None], n_col + 1, axis=1) if P.ndim == 1 else P
        F = self._mod.rhs(t, X, P, U, Sw, self._mod.constants(P))
        vals = (F[rows, colour[cols]] - F[rows, n_col]) / h[cols]
        if sparse:
            from scipy import sparse as sps
            return sps.csc_matrix((vals, (rows, cols)), shape=(n + q, n + q))
        J = np.zeros((n + q, n + q))
        J[rows, cols] = vals
        return J

    def _colouring(self):
        """Column colours for :meth:`_jacobian_fd` from :meth:`jacobian_sparsity` (computed once)."""
        if getattr(self, "_colours", None) is None:
            P = self.jacobian_sparsity()[:, : self.n]
            rows, cols = np.nonzero(P)
            colour = np.full(self.n, -1, dtype=int)
            col_rows = [np.flatnonzero(P[:, j]) for j in range(self.n)]
            taken: list[np.ndarray] = []  # rows already covered by each colour
            for j in range(self.n):
                for c, cover in enumerate(taken):
                    if not cover[col_rows[j]].any():
                        cover[col_rows[j]] = True
                        colour[j] = c
                        break
                else:
                    cover = np.zeros(P.shape[0], dtype=bool)
                    cover[col_rows[j]] = True
                    taken.append(cover)
                    colour[j] = len(taken) - 1
            self._colours = (colour, len(taken), rows, cols)
        return self._colours

    def _jacobian_sparse(self, vals):
        from scipy import sparse as sps
        n, m, q = self.n, self.m, self.q

        def block(name, shape):
            r, c, k = self._pattern[name]
            return sps.csr_matrix((vals[k], (r, c)), shape=shape)

        Jx = block("Fx", (n, n))
        Jq = block("Qx", (q, n))
        if m:
            Gx = block("Gx", (m, n)).toarray()
            Gy = block("Gy", (m, m)).toarray()
            dy_dx = sps.csr_matrix(-np.linalg.solve(Gy, Gx))
            Jx = Jx + block("Fy", (n, m)) @ dy_dx
            Jq = Jq + block("Qy", (q, m)) @ dy_dx
        left = sps.vstack([Jx, Jq])
        return sps.hstack([left, sps.csr_matrix((n + q, q))]).tocsc()

    def jacobian_sparsity(self) -> np.ndarray:
        """Boolean pattern of the Jacobian of :meth:`rhs` (states depend on states through algebraic nodes)."""
        n, m, q = self.n, self.m, self.q
        P = np.zeros((n + q, n + q), dtype=bool)

        def mask(name, shape):
            out = np.zeros(shape, dtype=bool)
            r, c, _ = self._pattern[name]
            out[r, c] = True
            return out

        dep = mask("Gx", (m, n)).astype(float)
        Gy = mask("Gy", (m, m)).astype(float)
        # reachability through the algebraic chain: y_k depends on x through earlier y's
        for _ in range(m):
            dep = np.minimum(1.0, dep + Gy @ dep)
        P[:n, :n] = mask("Fx", (n, n)) | ((mask("Fy", (n, m)).astype(float) @ dep) > 0)
        P[n:, :n] = mask("Qx", (q, n)) | ((mask("Qy", (q, m)).astype(float) @ dep) > 0)
        return P

    def observe(self, t, x, u, s, p=None) -> dict[str, np.ndarray]:
        """Every observable signal (heat flows, friction, stream temperatures ...) for states ``x``."""
        p = self.p if p is None else p
        y = self.algebraic(t, x, u, s, p)
        vals = self._mod.observe(t, x, y, p, u, s)
        return {name: vals[i] for name, i in self._obs_index.items()}

    def observe_with(self, t, x, y, u, s, p=None) -> dict[str, np.ndarray]:
        """The observables at states ``x`` with the stream and film values ``y`` given, not solved for.

        Where a film's balance has no solution, the terms around it can still be evaluated with the films held at
        the values of a good state, which names a term that is not finite there."""
        vals = self._mod.observe(t, x, y, self.p if p is None else p, u, s)
        return {name: vals[i] for name, i in self._obs_index.items()}

    def event_values(self, t, x, u, s, p=None):
        p = self.p if p is None else p
        y = self.algebraic(t, x, u, s, p)
        return self._mod.events(t, x, y, p, u, s)

    def initial_overrides(self, u0, s0, p=None) -> dict[str, float]:
        """Start temperatures [K] that the graph sets for particular nodes."""
        if not self.initial_nodes:
            return {}
        vals = self._mod.initial(0.0, self.p if p is None else p, u0, s0)
        return {n: float(v) for n, v in zip(self.initial_nodes, vals)}

    def capacities(self) -> np.ndarray:
        """Heat capacity [J/K] of every state node."""
        n0 = np.zeros(self.n)
        obs = self.observe(0.0, n0 + 300.0, self.input_nominal, self.switch_initial)
        return np.array([float(obs[f"C:{s}"]) for s in self.states])

    # ---------------------------------------------------------------- symbolic inspection
    @property
    def system(self) -> SymbolicSystem:
        """The symbolic system this model was compiled from (rebuilt on demand after a cache hit)."""
        if self._system is None:
            self._system = build_system(self.graph)
        return self._system

    def __repr__(self):
        return (f"CompiledModel({self.graph.name!r}: {self.n} states, {len(self.algebraic_nodes)} algebraic nodes, "
                f"{len(self.signals)} signals, {self.q} energy "
                f"integrals, {'cached' if self.info.cached else 'compiled'} in {self.info.seconds:.2f} s)")


#: Above this many operations in the balances the Jacobian is taken by vectorised finite differences.
#: The symbolic Jacobian of VIPER (2600 operations) took half of its cold compile (7 s of 14 s, 2026-12-13)
#: and saves under 0.1 s per aNEDC over coloured differences, so it is kept for small models only.
ANALYTIC_JACOBIAN_MAX_OPS = 1000


def compile_graph(graph: EngineGraph, use_cache: bool = True, analytic_jacobian: bool | None = None) -> CompiledModel:
    """Compile an engine graph into a :class:`CompiledModel` (validating it first).

    ``analytic_jacobian``: generate the symbolic Jacobian (True), use vectorised
    finite differences (False), or decide by the size of the balances (None).
    """
    t0 = time.perf_counter()
    graph = graph.copy()
    timings = {}
    params = list(parammod.dependency_order(graph.parameters))
    base, derived = parammod.base_and_derived(graph.parameters, params)
    p_base = np.array([float(graph.parameters[b].value) for b in base])
    fingerprint = graph.fingerprint()
    k = cache.key(fingerprint, CODEGEN_VERSION)
    hit = cache.load(k) if use_cache else None
    if hit is not None:
        # the structure is cached; its values may differ, so validate unless these exact values passed before
        values = json.dumps([fingerprint, [(b, float(graph.parameters[b].value)) for b in base],
                             sorted((i.name, i.nominal) for i in graph.inputs.values()),
                             sorted((w.name, w.initial) for w in graph.switches.values())])
        vkey = "valid-" + hashlib.sha256(values.encode()).hexdigest()[:40]
        if not cache.has_marker(vkey):
            graph.validate()
            cache.set_marker(vkey)
        source, meta = hit
        if meta.get("base") == base:
            info = CompileInfo(True, time.perf_counter() - t0, len(meta["states"]), len(meta["algebraic"]),
                               len(meta["quadratures"]), len(meta["pattern"]))
            return CompiledModel(graph, source, meta, p_base, info)
    system = build_system(graph)
    timings["equations"] = time.perf_counter() - t0
    for name, capacity in zip(system.states, system.capacities):
        # as in the balances: boundary temperatures replaced, correlation calls expanded (a capacity may call one)
        system.observables[f"C:{name}"] = capacity
    inputs = list(graph.inputs)
    switches = list(graph.switches)
    events = list(graph.events.values())
    initial_nodes = list(graph.initial)
    if analytic_jacobian is None:
        # counted until the bound is passed (size_ops is then a lower bound): only the decision is needed
        size = 0
        for e in [*system.net_heat, *(a.explicit if a.explicit is not None else a.residual for a in system.algebraic)]:
            size += sp.count_ops(e)
            if size > ANALYTIC_JACOBIAN_MAX_OPS:
                break
        analytic_jacobian = size <= ANALYTIC_JACOBIAN_MAX_OPS
        timings["size_ops"] = size
    try:
        from thermograph.physics import registry
        source, pattern, meta = generate(system, params, {d: registry.expand(graph.parameters[d].value)
                                                          for d in derived}, inputs,
                                         switches, [e.condition for e in events],
                                         [graph.initial[n] for n in initial_nodes], analytic_jacobian)
    except (TypeError, ValueError, NotImplementedError) as exc:  # a construct the printer cannot turn into NumPy
        raise CompileError(f"an expression cannot be compiled to NumPy: {exc}") from None
    timings["codegen"] = time.perf_counter() - t0 - timings["equations"]
    meta.update({
        "states": system.states,
        "algebraic": [a.name for a in system.algebraic],
        "algebraic_nodes": [a.name for a in system.algebraic if a.kind == "node"],
        "signals": [a.name for a in system.algebraic if a.kind == "signal"],
        "inputs": inputs,
        "input_nominal": [graph.inputs[i].nominal for i in inputs],
        "switches": switches,
        "switch_initial": [graph.switches[s].initial for s in switches],
        "params": params,
        "base": base,
        "external": system.external,
        "events": [{"name": e.name, "direction": e.direction, "assign": dict(e.assign)} for e in events],
        "initial_nodes": initial_nodes,
        "pattern": pattern,
        "observables": list(system.observables),
    })
    if use_cache:
        cache.store(k, source, meta)
    info = CompileInfo(False, time.perf_counter() - t0, len(system.states), len(system.algebraic),
                       len(system.quadratures), len(pattern), timings)
    return CompiledModel(graph, source, meta, p_base, info, system)


__all__ = ["compile_graph", "CompiledModel", "CompileInfo", "sp"]
