"""Integrate a compiled model over a schedule of inputs.

- methods: ROS34PW2 (default: the Rosenbrock-W stepper of
  :mod:`thermograph.simulate.rosenbrock`, which ends its steps where the inputs
  bend), or scipy's BDF, Radau, LSODA, with the compiled Jacobian, stepped
  here (not through ``solve_ivp``) so that outputs are kept as soon as they are passed;
- events: terminal zero crossings set switches (a thermostat opening), then
  the integration restarts from the event;
- the integration also restarts at the jumps of step inputs;
- every right-hand-side evaluation is checked for finite values; a fault stops
  the run with the simulated time, the nodes that went wrong and their last
  good temperatures, and the results up to that time are kept;
- every finished run passes the conservation guard (:mod:`thermograph.simulate.guard`:
  energy closure and physical bounds), which raises in strict mode.
"""

from __future__ import annotations

import math
import time as _time

import numpy as np
from scipy.integrate import BDF, LSODA, Radau

from thermograph.errors import SimulationError, ThermographError
from thermograph.simulate import rosenbrock
from thermograph.simulate.audit import make_audit
from thermograph.simulate.guard import enforce
from thermograph.simulate.inputs import Schedule
from thermograph.simulate.results import Result, SolverStats
from thermograph.simulate.time_switches import SegmentClock, time_switches

KELVIN = 273.15


class _Fault(rosenbrock.NonFinite):
    def __init__(self, t, bad, integrals=(), z=None, u=None):
        self.t, self.bad, self.integrals, self.z, self.u = t, bad, list(integrals), z, u


class _FilmFault(rosenbrock.NonFinite):
    """A film's balance without a solution at a state: rejects a trial step as a non-finite stage does."""

    def __init__(self, error, t, z, u):
        self.error, self.t, self.z, self.u = error, t, z, u


class _Stalled(Exception):
    """The solver gave up (step size too small: a diverging or very stiff model)."""

    def __init__(self, t, message):
        self.t, self.message = t, message


def _initial_state(model, schedule, start, s0, hot_inputs=None):
    u0 = schedule.matrix(model.inputs, model.input_nominal, 0.0)
    if isinstance(start, str):
        if start == "hot":
            from thermograph.simulate.steady import steady_state
            u_hot = u0.copy()
            for name, v in (hot_inputs or {}).items():
                if name not in model.inputs:
                    raise ThermographError(f"hot-start input {name!r} is not an input of the model "
                                           f"(inputs: {', '.join(model.inputs)})")
                u_hot[model.inputs.index(name)] = float(v)
            x0, s0 = steady_state(model, u_hot, s0)
            return x0, s0
        if start == "cold":
            if "T_amb" not in model.inputs:
                raise ThermographError("a cold start puts every node at ambient, but the model has no T_amb input; "
                                       "give a start temperature instead")
            start = float(u0[model.inputs.index("T_amb")])
        else:
            raise ThermographError(f"unknown start {start!r}: expected 'cold', 'hot', a temperature or a mapping")
    if isinstance(start, dict):
        missing = sorted(set(model.states) - set(start))
        if missing:
            raise ThermographError(f"start temperatures missing for nodes {', '.join(missing)}")
        x0 = np.array([float(start[s]) for s in model.states])
    else:
        x0 = np.full(model.n, float(start))
        for node, T in model.initial_overrides(u0, s0).items():
            if node in model.states:
                x0[model.states.index(node)] = T
    return x0, s0


def simulate(model, schedule: Schedule | None = None, t_end: float | None = None, start="cold", *,
             method: str = rosenbrock.METHOD, rtol: float | None = None, atol: float | None = None,
             max_step: float = np.inf, first_step: float | None = None,
             output_dt: float = 1.0, t_eval=None, switches=None, progress=None, hot_inputs=None) -> Result:
    """Integrate ``model`` from ``start`` over ``schedule`` until ``t_end`` [s].

    Parameters
    ----------
    start
        ``"cold"`` (every node at the ambient input), ``"hot"`` (steady state at
        the inputs of t = 0, or at ``hot_inputs`` {input: value} where given: the
        fully warm conditioning point), a uniform temperature [K], or {node: temperature [K]}.
    method
        ``"ROS34PW2"`` (default) or one of scipy's ``"BDF"``, ``"Radau"``, ``"LSODA"``.
    rtol, atol
        Solver tolerances (atol in K for temperatures; energy integrals get
        :func:`integral_atol`, and ROS34PW2 holds them to
        ``rosenbrock.INTEGRAL_TOLERANCE_FACTOR`` times the tolerance). Defaults:
        1e-5 and 1e-3 K for ROS34PW2 (an error estimate per step; measured on the
        VIPER aNEDC it is more accurate than BDF at its defaults), 1e-6 and 1e-6 K
        for scipy's methods.
    max_step, first_step
        Largest step and first step [s] (default: no limit; from the rates at the start).
    output_dt
        Spacing of the output times [s] (ignored when ``t_eval`` is given).
    progress
        Optional ``callable(t, t_end)`` told the simulated time now and then
        (at most every 0.1 s of wall time) and once at the end.
    """
    schedule = schedule or Schedule()
    t_end = float(t_end if t_end is not None else (schedule.duration or 0.0))
    if not t_end > 0:
        raise ThermographError("the run needs a positive duration: give t_end or a schedule with a duration")
    if method not in METHODS:
        raise ThermographError(f"unknown method {method!r}: expected one of {', '.join(METHODS)}")
    own = method == rosenbrock.METHOD
    rtol = (rosenbrock.RTOL if own else 1e-6) if rtol is None else float(rtol)
    atol = (rosenbrock.ATOL if own else 1e-6) if atol is None else float(atol)
    s = np.array(model.switch_initial if switches is None else switches, dtype=float)
    wall0 = _time.perf_counter()
    x0, s = _initial_state(model, schedule, start, s, hot_inputs)
    z0 = np.concatenate([x0, np.zeros(model.q)])
    if t_eval is None:
        t_eval = np.arange(0.0, t_end + 0.5 * output_dt, output_dt)
        t_eval = t_eval[t_eval <= t_end]
        if t_eval[-1] < t_end:
            t_eval = np.append(t_eval, t_end)
    t_eval = np.asarray(t_eval, dtype=float)
    # segments end at the inputs' jumps and where a formula switches on t (IF(t<300, ...))
    switches = time_switches(model.graph, model.parameter_names, model.p, 0.0, t_end)
    stops = np.unique(np.concatenate([[0.0], schedule.breakpoints(model.inputs, 0.0, t_end), switches, [t_end]]))
    clock = SegmentClock(active=len(switches) > 0)

    names, nominal = model.inputs, model.input_nominal
    track = schedule.track(names, nominal, 0.0, t_end)
    inputs, knots = track.at, track.interior()
    if method != rosenbrock.METHOD and len(knots) > 1:
        # scipy's steppers do not stop at the inputs' kinks: where the derivatives vanish at both ends of a step
        # (an engine standing still at ambient) they would step over a whole measured cycle and never warm up
        max_step = min(max_step, float(np.median(np.diff(knots))))
    stats = SolverStats(method=method, rtol=rtol, atol=atol)
    last_good = {"t": 0.0, "x": x0.copy(), "dx": np.zeros(model.n)}
    tick = {"wall": 0.0}

    def fun(t, z):
        if progress is not None:
            now = _time.perf_counter()
            if now - tick["wall"] > 0.1:
                tick["wall"] = now
                progress(t, t_end)
        try:
            dz = model.rhs(clock(t), z, inputs(t), s_cur)
        except SimulationError as exc:  # a film's balance without a solution: at a trial stage, a step too long
            raise _FilmFault(exc, t, z.copy(), inputs(t)) from None
        if dz.dtype.kind == "c":  # a fractional power of a negative Python float at a state outside the range
            dz = np.where(dz.imag == 0, dz.real, np.nan)
        # one sum is finite only if every derivative is (or they overflow together): the full test only then
        if not math.isfinite(dz.sum()) and not np.all(np.isfinite(dz)):
            bad = [model.states[i] for i in np.flatnonzero(~np.isfinite(dz[: model.n]))]
            raise _Fault(t, bad, [model.quadrature_names[j] for j in np.flatnonzero(~np.isfinite(dz[model.n:]))],
                         z.copy(), inputs(t))
        # views, not copies (the steppers make new arrays): read only to word an error
        last_good["t"], last_good["x"], last_good["dx"] = t, z[: model.n], dz[: model.n]
        return dz

    def jac(t, z):
        return model.jacobian(clock(t), z, inputs(t), s_cur)

    def make_event(k, spec):
        def ev(t, z):
            return float(model.event_values(t, z[: model.n], inputs(t), s_cur)[k])
        ev.terminal = True
        ev.direction = spec.direction
        return ev

    atol_vec = np.concatenate([np.full(model.n, atol), np.full(model.q, integral_atol(atol))])
    ts, zs, ss = [], [], []
    events_log = []
    t0, z = 0.0, z0
    s_cur = s
    wstate = {"h": first_step}  # step size and Jacobian of the Rosenbrock stepper, carried across segments

    def emit(tt, zz):  # outputs of a segment, with the switches in force (s_cur read at call time)
        ts.append(tt)
        zs.append(zz)
        ss.append(np.repeat(s_cur[:, None], len(tt), axis=1))
    algebra = (rosenbrock.Sparse if model.n + model.q > model.SPARSE_ABOVE else rosenbrock.Dense)(model.n)
    if t_eval[0] == 0.0:
        ts.append(np.array([0.0]))
        zs.append(z0[:, None].copy())
        ss.append(s_cur[:, None].copy())
    # fun() checks every derivative and reports non-finite ones by node: numpy's warnings would only add noise
    # (a RuntimeWarning line before the one-paragraph error)
    numpy_errors = np.seterr(invalid="ignore", divide="ignore", over="ignore")
    try:
        while t0 < t_end:
            t1 = float(stops[stops > t0][0])
            track.segment_end = t1
            clock.segment(t0, t1)
            watched = [e for e in model.events if _could_fire(e, s_cur, model)]
            evs = [make_event(model.events.index(e), e) for e in watched]
            seg_eval = np.append(t_eval[(t_eval > t0) & (t_eval < t1)], t1)
            if own:
                try:
                    fired = rosenbrock.integrate(fun, jac, t0, t1, z, algebra, rtol, atol_vec, max_step, seg_eval,
                                                 evs, stats, emit, knots=knots, state=wstate)
                finally:
                    stats.segments += 1
            else:
                fired = _segment(fun, jac, t0, t1, z, method, rtol, atol_vec, max_step, seg_eval, evs, stats, emit,
                                 first_step if t0 == 0.0 else None)
            if fired is not None:
                k, te, ze = fired
                spec = watched[k]
                s_cur = s_cur.copy()
                for sw, val in spec.assign.items():
                    s_cur[model.switches.index(sw)] = val
                events_log.append({"event": spec.name, "time_s": te, **dict(spec.assign)})
                wstate["J"] = None  # the switched model has another Jacobian
                t0, z = te, ze
                continue
            t0, z = t1, zs[-1][:, -1]
    except _Fault as f:
        partial = _assemble(model, schedule, ts, zs, ss, events_log, stats, wall0, x0, z0) if ts else None
        if f.bad:
            last = ", ".join(f"{n} {_degC(last_good['x'][model.states.index(n)])} degC" for n in f.bad)
            # the terms that fail at the state itself first: with the streams, films and signals held, a NaN
            # does not spread from one friction row through the fuel to every gas-side term
            text = (f"non-finite temperature derivatives at nodes {', '.join(f.bad)}; last good values at "
                    f"t = {last_good['t']:.3f} s: {last}"
                    + (_culprits_films_held(model, f, last_good, inputs, s_cur) or _culprits(model, f, s_cur)))
        else:  # only energy integrals: a heat flow too large for a double, at finite temperature derivatives
            text = (f"non-finite energy integrals of {', '.join(f.integrals)}; the nodes changing fastest at "
                    f"t = {last_good['t']:.3f} s are {_suspects(model, last_good)}")
        raise SimulationError(text, location=f"t = {f.t:.3f} s", partial=partial) from None
    except (rosenbrock.Stalled, _Stalled) as f:
        partial = _assemble(model, schedule, ts, zs, ss, events_log, stats, wall0, x0, z0) if ts else None
        raise SimulationError(f"the solver stopped ({f.message}): the model diverges or is too stiff; the nodes "
                              f"changing fastest at t = {last_good['t']:.3f} s are {_suspects(model, last_good)}",
                              location=f"t = {f.t:.3f} s", partial=partial) from None
    except _FilmFault as f:  # also where shorter steps did not help: the model has no solution there
        partial = _assemble(model, schedule, ts, zs, ss, events_log, stats, wall0, x0, z0) if ts else None
        text = f.error.message + _culprits_films_held(model, f, last_good, inputs, s_cur)
        raise SimulationError(text, location=f.error.location, partial=partial) from None
    except SimulationError as exc:
        if exc.partial is None and ts:
            exc.partial = _assemble(model, schedule, ts, zs, ss, events_log, stats, wall0, x0, z0)
        raise
    finally:
        np.seterr(**numpy_errors)
    if progress is not None:
        progress(t_end, t_end)
    result = _assemble(model, schedule, ts, zs, ss, events_log, stats, wall0, x0, z0)
    result.guard = enforce(result)  # closure and bounds of every run; raises in strict mode
    return result


_METHODS = {"BDF": BDF, "Radau": Radau, "LSODA": LSODA}
#: Every method ``simulate`` takes, the default first.
METHODS = (rosenbrock.METHOD, *_METHODS)


def integral_atol(atol: float) -> float:
    """Absolute tolerance of the energy integrals [J] for a temperature tolerance ``atol`` [K].

    The integrals grow to kJ or MJ, so rtol sets their accuracy; the absolute part
    only matters while one is near zero: 1e3 atol (a 1 kJ/K capacity) but at most
    1 mJ, so that a short run of a small engine is not integrated to a coarser
    relative accuracy than a long one (at atol = 1e-3 K, 1 J would be 1e-3 of a
    kJ-sized integral).
    """
    return min(1e3 * atol, 1e-3)


def _segment(fun, jac, t0, t1, z0, method, rtol, atol, max_step, t_out, events, stats, emit, first_step=None):
    """Integrate from t0 to t1 step by step, emitting outputs at ``t_out`` as soon as they are passed.

    Outputs are handed over after every accepted step, so a fault later in the
    segment keeps everything before it. Terminal events are located on the
    step's dense output; returns (event index, time, state) or None.
    """
    if method not in _METHODS:
        raise ThermographError(f"unknown method {method!r}: expected one of {', '.join(_METHODS)}")
    solver = _METHODS[method](fun, t0, z0, t1, rtol=rtol, atol=atol, max_step=max_step, jac=jac,
                              first_step=first_step)
    g_old = [ev(t0, z0) for ev in events]
    i_out = 0
    try:
        while solver.status == "running":
            message = solver.step()  # scipy's OdeSolver reports a failure by the return value, not an attribute
            if solver.status == "failed":
                raise _Stalled(solver.t, message)
            t_new = solver.t
            cache = {}

            def dense_of():
                if "d" not in cache:
                    cache["d"] = solver.dense_output()
                return cache["d"]
            hit = rosenbrock.first_crossing(events, g_old, solver.t_old, t_new, solver.y, dense_of)
            t_stop = hit[1] if hit else t_new
            j = i_out
            while j < len(t_out) and t_out[j] <= t_stop:
                j += 1
            if j > i_out:
                tt = t_out[i_out:j]
                emit(tt, np.atleast_2d(dense_of()(tt)).reshape(len(z0), -1) if len(tt) else None)
                i_out = j
            if hit:
                ze = dense_of()(hit[1])
                emit(np.array([hit[1]]), ze[:, None])
                return hit[0], hit[1], ze
    finally:
        stats.nfev += int(solver.nfev)
        stats.njev += int(solver.njev)
        stats.nlu += int(solver.nlu)
        stats.segments += 1
    return None


def _degC(T) -> str:
    """A temperature [K] in degC for a message: two decimals, or three digits when it has run away."""
    v = float(T) - KELVIN
    return f"{v:.2f}" if abs(v) < 1e5 else f"{v:.3g}"


def _culprits(model, fault, s_cur) -> str:
    """The terms and signals that are not finite at the faulty state, each with its workbook cell if known."""
    if fault.z is None:
        return ""
    try:
        with np.errstate(all="ignore"):
            obs = model.observe(fault.t, fault.z[: model.n], fault.u, s_cur)
    except Exception:  # the words of an error must not raise another one
        return ""
    return _not_finite(model, obs)


def _culprits_films_held(model, fault, last_good, inputs, s_cur) -> str:
    """The terms not finite at the failing state with the streams, films and signals held at the last good state's
    values: where a friction row turns NaN it feeds the fuel, the gas-side heat and so every film, and the films
    (or every derivative) fail with it; held, only what fails at the state itself is named."""
    t, z, u = fault.t, fault.z, fault.u
    try:
        with np.errstate(all="ignore"):
            y = model.algebraic(last_good["t"], np.asarray(last_good["x"]), inputs(last_good["t"]), s_cur)
            obs = model.observe_with(t, z[: model.n], y, u, s_cur)
    except Exception:  # the words of an error must not raise another one
        return ""
    return _not_finite(model, obs)


def _not_finite(model, obs) -> str:
    bad = [k for k, v in obs.items() if not k.startswith("T:") and not np.all(np.isfinite(v))]
    if not bad:
        return ""
    cells = model.graph.metadata.get("cells", {})
    g = model.graph
    labels = []
    for k in bad[:6]:
        name = k.split(":", 1)[-1]
        kind = ("source" if name in g.sources else "link" if name in g.links else "friction"
                if name in g.frictions else "signal" if name in g.signals else None)
        cell = cells.get(f"{kind} {name}") if kind else None
        labels.append(f"{k} ({cell})" if cell else k)
    return f"; not finite there: {', '.join(labels)}" + (" ..." if len(bad) > 6 else "")


def _suspects(model, last_good, k: int = 3) -> str:
    """The ``k`` states whose temperatures changed fastest at the last good evaluation, with values and rates."""
    rate = np.abs(np.nan_to_num(last_good["dx"], nan=0.0, posinf=0.0, neginf=0.0))
    idx = [i for i in np.argsort(-rate, kind="stable")[:k] if rate[i] > 0] or list(range(min(k, model.n)))
    return ", ".join(f"{model.states[i]} {_degC(last_good['x'][i])} degC ({last_good['dx'][i]:.3g} K/s)" for i in idx)


def _could_fire(spec, s_cur, model) -> bool:
    """An event whose assignment would change nothing is not watched (no re-firing)."""
    return any(s_cur[model.switches.index(sw)] != v for sw, v in spec.assign.items())


def _assemble(model, schedule, ts, zs, ss, events_log, stats, wall0, x0, z0) -> Result:
    t = np.concatenate(ts) if ts else np.array([])
    Z = np.concatenate(zs, axis=1) if zs else np.zeros((len(z0), 0))
    S = np.concatenate(ss, axis=1) if ss else np.zeros((len(model.switches), 0))
    # keep one sample per time (the event point appears at the end of one segment and the start of the next)
    keep = np.ones(len(t), dtype=bool)
    if len(t) > 1:
        keep[1:] = np.diff(t) > 0
    t, Z, S = t[keep], Z[:, keep], S[:, keep]
    stats.wall_s = _time.perf_counter() - wall0
    U = schedule.matrix(model.inputs, model.input_nominal, t)
    caps = model.capacities()
    if len(t):
        audit = make_audit(model.quadrature_names, model.external, Z[model.n:, -1], z0[model.n:], caps,
                           model.states, Z[: model.n, -1], x0)
    else:
        audit = None
    return Result(model, t, Z[: model.n], Z[model.n:], U, S, audit, stats, events_log, schedule)
