"""Run the model on the measured test and hold it against the measurements.

:func:`setup_for` works out how the test was run (the measured speed and torque,
or the drive cycle the file names; the start; the ambient), :func:`compare` runs
the model once with the adaptive solver and reports per signal RMSE, bias,
maximum error, R2 and the noise floor, overall, per cycle phase and per warm-up
stage (by coolant temperature). :class:`Data` puts the measurements on the
uniform analysis grid the diagnosis fits on (bin means, with counts and weights).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from thermograph.errors import MeasurementError, ThermographError
from thermograph.simulate import Schedule, Series, simulate
from thermograph.validate import metrics
from thermograph.validate.measurements import Measurements

KELVIN = 273.15
DEFAULT_AMBIENT = 298.15
#: Largest number of analysis grid points (the step is 1 s up to this many seconds).
MAX_GRID = 2500
#: Solver and tolerances of the comparison runs (LSODA at 1e-6: within 0.01 K of a 1e-10 run on a warm-up).
METHOD, RTOL, ATOL = "LSODA", 1e-6, 1e-6
#: A first measured temperature further than this from the model's (and three noise floors) is a start that
#: does not match the test. [K]
START_TOLERANCE_K = 5.0


@dataclass
class Setup:
    """How a measured test is reproduced: inputs, start, analysis grid and phases."""

    schedule: Schedule
    start: object
    hot_inputs: dict | None
    t_end: float
    grid: np.ndarray
    phases: list
    cycle: str
    ambient: float

    @property
    def h(self) -> float:
        return float(self.grid[1] - self.grid[0])


def _hot_point(graph) -> dict | None:
    spec = graph.metadata.get("operating", {}).get("hot_start")
    if not spec:
        return None
    parts = str(spec).split(":")
    try:
        return {"N": float(parts[1]), "torque": float(parts[2])}
    except (IndexError, ValueError):
        raise ThermographError(f"a hot-start point is fixed:RPM:NM, not {spec!r}", location="Operating") from None


def setup_for(meas: Measurements, graph, cycle=None, start=None) -> Setup:
    """The schedule, start and analysis grid that reproduce a measured test.

    Parameters
    ----------
    meas
        The measurements (their ``N`` and ``torque`` columns drive the model when present).
    graph
        The engine graph (its ``Operating`` metadata gives defaults).
    cycle
        A cycle name or path when the file carries no speed and torque (default:
        the file's ``# cycle:`` line, then the workbook's cycle).
    start
        ``"cold"``, ``"hot"`` or a start temperature [degC]; default the file's
        ``# start:`` line, then the workbook's start, then cold.
    """
    op = graph.metadata.get("operating", {}) if hasattr(graph, "metadata") else {}
    where = meas.source or "measurements"
    if meas.meta.get("ambient_K") is not None:
        T_amb = float(meas.meta["ambient_K"])
    elif op.get("ambient_degC") is not None:
        T_amb = float(op["ambient_degC"]) + KELVIN
    else:
        T_amb = DEFAULT_AMBIENT
    signals, phases, name = {}, list(meas.meta.get("phases") or []), meas.meta.get("name", "")
    if "N" in meas.inputs and "torque" in meas.inputs:
        if cycle is not None:
            raise MeasurementError(f"the file's N and torque columns drive the model, so the cycle {cycle!r} "
                                   f"would be ignored: give one or the other", where)
        signals["N"] = Series(meas.time, meas.inputs["N"])
        signals["torque"] = Series(meas.time, meas.inputs["torque"])
        name = name or "measured inputs"
    else:
        spec = cycle or meas.meta.get("cycle") or (op.get("cycle") if not meas.inputs else None)
        if spec is None:
            raise MeasurementError("the file carries no N and torque columns and names no cycle: add the columns, "
                                   "a '# cycle: NAME' line, or give the cycle", where)
        from thermograph.engine.cycles import get_cycle
        from thermograph.engine.vehicle import vehicle_of
        cyc = get_cycle(spec, vehicle=vehicle_of(graph))
        sched = Schedule.from_cycle(cyc)
        signals.update({k: v for k, v in sched.signals.items() if k in ("N", "torque")})
        phases = phases or [tuple(p) for p in cyc.phases]
        name = cyc.name
        if cyc.t_end < meas.t_end - 1e-6:
            raise MeasurementError(f"the measurements run to {meas.t_end:g} s but cycle {cyc.name} ends at "
                                   f"{cyc.t_end:g} s", where)
    if "T_amb" in meas.inputs:
        signals["T_amb"] = Series(meas.time, meas.inputs["T_amb"])
    else:
        signals["T_amb"] = T_amb
    st = start if start is not None else meas.meta.get("start") or op.get("start") or "cold"
    hot = None
    if isinstance(st, str) and st not in ("cold", "hot"):
        try:
            st = float(st) + KELVIN
        except ValueError:
            raise ThermographError(f"a start is cold, hot or a temperature in degC, not {st!r}") from None
    elif isinstance(st, (int, float)):
        st = float(st) + KELVIN
    if st == "hot":
        hot = _hot_point(graph)
    t_end = float(meas.t_end)
    if t_end <= 10.0:
        raise MeasurementError(f"the measurements cover only {t_end:g} s from the start; a warm-up needs minutes",
                               where)
    h = max(1.0, float(math.ceil(t_end / MAX_GRID)))
    grid = np.arange(0.0, math.floor(t_end / h) * h + h / 2, h)
    if not phases:
        phases = [("run", 0.0, float(grid[-1]))]
    return Setup(Schedule(signals, float(grid[-1]), name, phases), st, hot, float(grid[-1]), grid, phases, name,
                 T_amb)


@dataclass
class Data:
    """Measurements on the analysis grid: bin means, counts and per-sample noise floors.

    ``value[s]`` and ``count[s]`` are arrays over the whole grid (NaN / 0 where a
    signal has no sample in the bin); the weight of a bin is ``sqrt(count) / sigma``.
    """

    grid: np.ndarray
    signals: list[str]
    value: dict[str, np.ndarray]
    count: dict[str, np.ndarray]
    sigma: dict[str, float]

    def weight(self, s: str) -> np.ndarray:
        return np.sqrt(self.count[s]) / self.sigma[s]

    @property
    def n(self) -> int:
        """Number of bins with data (all signals)."""
        return int(sum((self.count[s] > 0).sum() for s in self.signals))

    def residual(self, outputs: dict[str, np.ndarray]) -> np.ndarray:
        """Weighted residuals ``(measured - model) sqrt(count)/sigma``, stacked over signals [-].

        ``outputs[s]`` is ``(T,)`` or ``(B, T)``; the result is ``(M,)`` or ``(B, M)``
        with ``M = len(signals) * T`` (zeros where a bin has no data).
        """
        parts = []
        for s in self.signals:
            y = np.where(self.count[s] > 0, self.value[s], 0.0)
            parts.append((y - np.asarray(outputs[s])) * self.weight(s))
        return np.concatenate(parts, axis=-1)

    def weighted(self, outputs: dict[str, np.ndarray]) -> np.ndarray:
        """Weighted model outputs, stacked as :meth:`residual` (for signatures)."""
        return np.concatenate([np.asarray(outputs[s]) * self.weight(s) for s in self.signals], axis=-1)

    def rows_of(self, s: str) -> slice:
        i = self.signals.index(s)
        T = self.grid.size
        return slice(i * T, (i + 1) * T)

    def mask(self) -> np.ndarray:
        """Rows of the stacked vector that hold data."""
        return np.concatenate([self.count[s] > 0 for s in self.signals])


@dataclass
class Comparison:
    """The model against the measurements (see :func:`compare`)."""

    measurements: Measurements
    setup: Setup
    result: object
    signals: list[str]
    model_at_samples: dict[str, np.ndarray]
    overall: dict[str, dict]
    by_phase: dict[str, dict[str, dict]]
    by_stage: dict[str, dict[str, dict]]
    noise: dict[str, float]
    units: dict[str, str] = field(default_factory=dict)
    #: Per temperature signal: when model and measurement reach 40-90 degC (metrics.warm_up_times).
    warm_up: dict[str, dict] = field(default_factory=dict)

    def data(self) -> Data:
        """The measurements binned on the analysis grid, weighted by these noise floors."""
        grid = self.setup.grid
        h = self.setup.h
        value, count = {}, {}
        for s in self.signals:
            t, y = self.measurements.valid(s)
            k = np.rint(t / h).astype(int)
            ok = (k >= 0) & (k < grid.size)
            k, y = k[ok], y[ok]
            c = np.bincount(k, minlength=grid.size).astype(float)
            tot = np.bincount(k, weights=y, minlength=grid.size)
            with np.errstate(invalid="ignore", divide="ignore"):
                value[s] = np.where(c > 0, tot / np.maximum(c, 1), np.nan)
            count[s] = c
        return Data(grid, list(self.signals), value, count, dict(self.noise))

    def start_mismatches(self, tolerance_K: float = START_TOLERANCE_K) -> list[str]:
        """Temperatures whose first measured sample (in the first minute) is far from the model's there.

        A record that begins with the engine already warm, compared with a cold start, is misfit from the
        first sample; no missing effect explains that, so it is said before any diagnosis. Far: more than
        ``tolerance_K`` [K] and three noise floors."""
        out = []
        for sig in self.signals:
            if not sig.startswith("T:"):
                continue
            t, r = self.residual_at_samples(sig)
            if not t.size or t[0] > 60.0:
                continue
            if abs(r[0]) > max(tolerance_K, 3.0 * self.noise.get(sig, 0.0)):
                y = self.measurements.signals[sig]
                first = float(y[np.isfinite(y)][0])
                out.append(f"{sig} starts at {first - KELVIN:.1f} degC in the measurements but "
                           f"{first - r[0] - KELVIN:.1f} degC in the model (t = {t[0]:g} s): the test did not start "
                           f"as the model did; give the start (--start, or a '# start:' line) or log from the start")
        return out

    def residual_at_samples(self, s: str) -> tuple[np.ndarray, np.ndarray]:
        """Sample times [s] and ``measured - model`` where ``s`` was measured."""
        y = self.measurements.signals[s]
        ok = np.isfinite(y) & np.isfinite(self.model_at_samples[s])
        return self.measurements.time[ok], (y - self.model_at_samples[s])[ok]


def unit_of(name: str, graph=None) -> str:
    """Display unit of a signal (temperatures shown in degC; differences are the same in K)."""
    if name.startswith("T:"):
        return "K"
    if name.startswith("FMEP:"):
        return "kPa"
    if name.startswith(("Q:", "P:")):
        return "W"
    if graph is not None and name in getattr(graph, "signals", {}):
        return graph.signals[name][1]
    return ""


def evaluate(meas: Measurements, setup: Setup, result, signals, floors=None, graph=None) -> Comparison:
    """Metrics of a finished run against the measurements (no simulation here)."""
    obs = result.observables
    grid = np.asarray(result.time)
    at, overall, by_phase, by_stage, noise = {}, {}, {}, {}, {}
    ref_T = None
    for cand in ("T:coolant",):
        if cand in meas.signals and np.isfinite(meas.signals[cand]).sum() > 10:
            t, y = meas.valid(cand)
            ref_T = np.interp(meas.time, t, y)
        elif cand in obs:
            ref_T = np.interp(meas.time, grid, obs[cand])
    stages = metrics.stage_masks(ref_T) if ref_T is not None else {}
    phases = metrics.phase_masks(meas.time, setup.phases)
    inside = meas.time <= grid[-1] + 1e-9
    for s in signals:
        m = np.interp(meas.time, grid, obs[s])
        m[~inside] = np.nan
        at[s] = m
        y = meas.signals[s]
        floor = (floors or {}).get(s)
        if floor is None:
            floor = metrics.noise_floor(y[inside], m[inside], time=meas.time[inside])
        noise[s] = floor
        overall[s] = metrics.table(y, m, floor)
        by_phase[s] = {label: metrics.table(np.where(mask, y, np.nan), m, floor) for label, mask in phases.items()
                       if np.any(mask & np.isfinite(y))}
        by_stage[s] = {label: metrics.table(np.where(mask, y, np.nan), m, floor) for label, mask in stages.items()
                       if np.any(mask & np.isfinite(y))}
    units = {s: unit_of(s, graph) for s in signals}
    warm = {s: metrics.warm_up_times(meas.time, meas.signals[s], at[s]) for s in signals if s.startswith("T:")}
    return Comparison(meas, setup, result, list(signals), at, overall, by_phase, by_stage, noise, units,
                      {s: w for s, w in warm.items() if w})


def compare(model, meas: Measurements, cycle=None, start=None, setup: Setup | None = None,
            floors=None) -> Comparison:
    """Run ``model`` (compiled) on the measured test and compare every measured signal.

    Raises
    ------
    MeasurementError
        When a measured signal is not an output of the model (with close names).
    """
    from thermograph.validate.measurements import suggest
    graph = model.graph
    known = set(model.observable_names)
    signals = [s for s in meas.signals]
    bad = [s for s in signals if s not in known]
    if bad:
        lines = []
        for s in bad:
            close = suggest(s, [k for k in known if not k.startswith(("C:", "H:"))])
            lines.append(f"signal {meas.headers.get(s, s)!r} is not an output of {graph.name}"
                         + (f"; did you mean {', '.join(close)}?" if close else ""))
        raise MeasurementError("; ".join(lines), meas.source or None)
    setup = setup or setup_for(meas, graph, cycle, start)
    meas = without_friction_at_standstill(meas, setup)
    result = simulate(model, setup.schedule, setup.t_end, start=setup.start, t_eval=setup.grid, rtol=RTOL,
                      atol=ATOL, method=METHOD, hot_inputs=setup.hot_inputs)
    return evaluate(meas, setup, result, signals, floors, graph)


def without_friction_at_standstill(meas: Measurements, setup: Setup) -> Measurements:
    """The measurements with their FMEP samples dropped where the engine stands (N = 0).

    A mean effective pressure is a work per cycle: with the engine stopped there is none to measure (a test
    bed logs 0 or a held value), while the model's FMEP columns keep the value at their floor speed (friction
    power, FMEP x N, is 0). Compared, the stops would read as friction the model has and the engine has not."""
    fmep = [k for k in meas.signals if k.startswith("FMEP:")]
    if not fmep:
        return meas
    N = setup.schedule.matrix(["N"], np.array([1.0]), meas.time)[0]
    stopped = np.asarray(N, dtype=float) <= 0.0
    if not stopped.any():
        return meas
    signals = {k: (np.where(stopped, np.nan, v) if k in fmep else v) for k, v in meas.signals.items()}
    return replace(meas, signals=signals)


def metrics_document(cmp: Comparison) -> dict:
    """Per-signal error tables (JSON-ready): overall, by phase, by stage, with units; for temperatures
    the warm-up timing (``warm_up``) where the measurement passes 40-90 degC."""
    def clean(d):
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in d.items()}
    out = {s: {"unit": cmp.units.get(s, ""), "overall": clean(cmp.overall[s]),
               "phases": {p: clean(v) for p, v in cmp.by_phase[s].items()},
               "stages": {p: clean(v) for p, v in cmp.by_stage[s].items()}} for s in cmp.signals}
    for s, w in cmp.warm_up.items():
        out[s]["warm_up"] = w
    return out


__all__ = ["Setup", "setup_for", "Data", "Comparison", "compare", "evaluate", "metrics_document", "unit_of"]
