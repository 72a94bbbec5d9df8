"""Parameter sweeps fanned out with Dask (``dask.distributed``), or run serially.

A sweep is the grid (Cartesian product) of the values of some base parameters.
The grid is cut into chunks; each chunk is one vectorised batch
(:func:`thermograph.simulate.batch.simulate_batch`) and one Dask task. The
compiled model travels to the workers once (it pickles as its graph, generated
source and metadata; nothing is recompiled there). ``scheduler``:

- ``None`` or ``"local"``: a ``LocalCluster`` on this machine (started and closed here);
- an address (``tcp://host:8786``): an existing cluster;
- ``"serial"``: no Dask; the same chunks in this process, in order.

The chunks and their order are the same in every case, and each chunk is
computed by the same code, so the serial and distributed results are the same
numbers (tested bit for bit on a LocalCluster).
"""

from __future__ import annotations

import itertools
import re
import time as _time
from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from thermograph.errors import ThermographError
from thermograph.simulate.balances import friction_work
from thermograph.simulate.batch import simulate_batch
from thermograph.simulate.crossing import first_crossing
from thermograph.simulate.inputs import Schedule

KELVIN = 273.15
#: The warm-up milestone a sweep reports for every node, the run's headline one: 90 degC, the fully warm oil of
#: the friction model's viscosity ratios (thesis Section 3.9). [K]
WARM_K = 90.0 + KELVIN
#: Variants per task: big enough that one vectorised batch amortises the solver's Python per step.
DEFAULT_CHUNK = 100

_VARY = re.compile(r"^\s*([A-Za-z_]\w*)\s*=\s*([^:]+):([^:]+):([^:]+)\s*$")


def parse_vary(spec: str) -> tuple[str, np.ndarray]:
    """``NAME=START:STOP:COUNT`` -> (name, COUNT evenly spaced values from START to STOP inclusive)."""
    m = _VARY.match(spec)
    if not m:
        raise ThermographError(f"--vary expects NAME=START:STOP:COUNT (e.g. h_ambient=5:20:4), not {spec!r}")
    name, a, b, c = m.groups()
    try:
        start, stop, count = float(a), float(b), int(c)
    except ValueError:
        raise ThermographError(f"--vary {spec!r}: START and STOP must be numbers and COUNT a whole number") from None
    if count < 1:
        raise ThermographError(f"--vary {spec!r}: COUNT must be at least 1")
    if count == 1 and start != stop:
        raise ThermographError(f"--vary {spec!r}: COUNT 1 is a single value, so START and STOP must be equal")
    # 12 digits: 0.2:1.0:5 gives 0.6, not linspace's 0.6000000000000001, in sweep.csv and in the variants
    return name, np.array([float(f"{v:.12g}") for v in np.linspace(start, stop, count)])


def parse_varies(specs) -> dict[str, np.ndarray]:
    """Every ``--vary`` of a sweep: name -> values; a name given twice is an error (which would win?)."""
    out: dict[str, np.ndarray] = {}
    for spec in specs:
        name, values = parse_vary(spec)
        if name in out:
            raise ThermographError(f"--vary {name} is given twice; give each parameter once")
        out[name] = values
    return out


def check_name(graph, name: str) -> None:
    """Raise unless ``name`` is a parameter a sweep can vary: a number in the workbook, not a formula or an input."""
    import difflib
    if name in ("N", "torque"):
        raise ThermographError(f"--vary {name}: {name} is an input of the cycle, not a parameter; a fixed point "
                               f"sets it with --cycle fixed:RPM:NM:SECONDS (one sweep per operating point)")
    if name in graph.inputs or name == "T_amb":
        how = ("--ambient DEGC or a start temperature sets it" if name == "T_amb" else
               f"a cycle CSV with a {name} column (time_s,N,torque,{name}) sets it over time")
        raise ThermographError(f"--vary {name}: {name} is an input of the cycle, not a parameter; {how} "
                               f"(one sweep per cycle)")
    if name in graph.signals or name in graph.switches:
        kind = "a signal, computed from other quantities" if name in graph.signals else "a switch of the Events sheet"
        cell = graph.metadata.get("cells", {}).get(f"{'signal' if name in graph.signals else 'switch'} {name}")
        raise ThermographError(f"--vary {name}: {name} is {kind}{f' ({cell})' if cell else ''}, not a parameter; "
                               f"vary the parameters its formula reads")
    if name not in graph.parameters:
        close = difflib.get_close_matches(name, list(graph.parameters), n=3)
        raise ThermographError(f"--vary {name}: no parameter {name!r} in {graph.name}"
                               + (f"; did you mean {', '.join(close)}?" if close else ""))
    if not graph.parameters[name].value.is_Number:
        raise ThermographError(f"cannot vary {name}: it is a formula; vary the parameters it is made of",
                               location=f"parameter {name}")


def _whole_number_names() -> set[str]:
    """Parameters that count or code something (Tables 3.1-3.2: cylinders, valves, materials, follower type)."""
    from dataclasses import fields

    from thermograph.engine.dimensions import EngineDimensions
    return {f.metadata["promets"] for f in fields(EngineDimensions)
            if f.metadata.get("promets") and f.metadata.get("kind") in ("count", "material", "code")}


def validate_values(graph, vary: Mapping[str, Sequence[float]]) -> None:
    """Check every varied value, one parameter at a time, as a workbook holding it would be checked (an
    effectiveness outside [0, 1], a negative coefficient ...); raises naming the parameter and value.

    A count or a code takes whole values only (3.5 cylinders, material 1.5), and a parameter a multi-cylinder
    layout was generated for (Operating ``structural``) is not varied at all: its rows would not follow."""
    from thermograph.errors import GraphError
    for name in vary:
        check_name(graph, name)
    structural = str(graph.metadata.get("operating", {}).get("structural", ""))
    whole = _whole_number_names()
    for name, values in vary.items():
        if re.search(rf"(^|;)\s*{re.escape(name)}\s*=", structural):
            raise ThermographError(f"--vary {name}: the rows of this multi-cylinder workbook were generated for one "
                                   f"{name} (Operating structural: {structural}); generate one engine per value")
        bad = [float(v) for v in values if name in whole and float(v) != round(float(v))]
        if bad:
            raise ThermographError(f"--vary {name} = {bad[0]:g}: {name} counts or codes something and takes whole "
                                   f"values; choose START, STOP and COUNT so that every value is whole")
    for name, values in vary.items():
        for x in dict.fromkeys(float(v) for v in values):
            try:
                graph.with_parameters(**{name: x}).validate()
            except GraphError as exc:
                raise ThermographError(f"--vary {name} = {x:g}: {exc.message}", location=exc.location) from None


def held_numbers(graph, vary: Mapping[str, Sequence[float]]) -> list[str]:
    """What a sweep of a main dimension leaves as it is: the rows ``thermograph generate`` sizes with that
    dimension (:mod:`thermograph.engine.generate`) that are numbers in this workbook, so the swept engines keep
    them. Formula rows (NUM_JETS = NUM_CYL, V_SWEPT ...) follow the sweep; these do not.

    NUM_CYL: NUM_BEARINGS (an inline engine's NUM_CYL + 1); NUM_CYL, BORE or STROKE (the swept volume): the sump
    oil OIL_VOL, the radiator and oil cooler sizing, the rated torque; BORE or STROKE: the dimensions sized for
    the bore and stroke (valves, spacing, crank and rod). Returns ``"NAME value unit"`` items, empty when the
    sweep varies none of these dimensions."""
    from thermograph.engine.generate import BORE_STROKE_SIZED, SCALED_WITH_DISPLACEMENT
    varied = set(vary)
    names: list[str] = []
    if "NUM_CYL" in varied:
        names.append("NUM_BEARINGS")
    if varied & {"NUM_CYL", "BORE", "STROKE"}:
        names += ["OIL_VOL", *SCALED_WITH_DISPLACEMENT]
    if varied & {"BORE", "STROKE"}:
        names += list(BORE_STROKE_SIZED)
    out = []
    for name in dict.fromkeys(names):
        p = graph.parameters.get(name)
        if name not in varied and p is not None and p.value.is_Number:
            out.append(f"{name} {float(p.value):g}" + (f" {p.unit}" if p.unit else ""))
    torque = graph.metadata.get("operating", {}).get("max_torque_Nm")
    if varied & {"NUM_CYL", "BORE", "STROKE"} and torque is not None:
        out.append(f"the rated {float(torque):g} N m (Operating max_torque_Nm)")
    return out


def grid(vary: Mapping[str, Sequence[float]]) -> list[dict]:
    """Every combination of the varied values (the last name varies fastest)."""
    names = list(vary)
    return [dict(zip(names, map(float, combo))) for combo in itertools.product(*(vary[n] for n in names))]


def _variants_text(variants: list[dict]) -> str:
    """The values a batch of variants spans, for a message: ``oil_C = 290 ... 330, h_mist = 50``."""
    parts = []
    for name in variants[0]:
        vals = sorted({v[name] for v in variants})
        parts.append(f"{name} = {vals[0]:g}" + (f" ... {vals[-1]:g}" if len(vals) > 1 else ""))
    return ", ".join(parts)


def _run_chunk(model, variants, schedule, t_end, start, rtol, atol, output_dt):
    """One task: a batch of variants; returns what the sweep keeps of it (small, to travel back)."""
    try:
        res = simulate_batch(model, variants, schedule, t_end, start, rtol=rtol, atol=atol, output_dt=output_dt)
    except ThermographError as exc:  # a solver failure inside a batch: say which variants it was running
        n = len(variants)
        exc.message += (f" (in a batch of {n} variant{'s' if n > 1 else ''}: {_variants_text(variants)}; run one "
                        f"alone with its value in the workbook to see which)")
        exc.args = (f"{exc.location}: {exc.message}" if exc.location else exc.message,)
        raise
    fuel, friction = np.full(len(res), np.nan), np.zeros(len(res))
    for b in range(len(res)):  # what a run's summary.json gives, from the same samples and integrals
        r = res.result(b)
        if "fuel" in r.observables:
            fuel[b] = np.trapezoid(r.observables["fuel"], r.time) if len(r.time) > 1 else 0.0
        friction[b] = sum(friction_work(r).values()) / 1e3
    warm = np.array([[np.nan if (tc := first_crossing(res.time, res.T[b, i], WARM_K)) is None else tc
                      for i in range(res.T.shape[1])] for b in range(len(res))])
    return {"final": res.T[:, :, -1], "max": res.T.max(axis=2), "closure": res.closure_relative,
            "fuel_g": fuel, "friction_kJ": friction, "warm_s": warm, "steps": res.stats["steps"],
            "wall_s": res.stats["wall_s"]}


@dataclass
class SweepResult:
    """Per-variant outcomes of a sweep, in grid order.

    Attributes
    ----------
    variants
        Parameter values of each variant.
    final, peak
        Final and peak temperature of every state node, shape (variants, states). [K]
    closure_relative
        Energy-audit closure of each variant over its throughput. [-]
    fuel_g, friction_kJ
        Fuel over the run (NaN for an engine without a fuel model) [g] and the work of every friction term
        together [kJ], per variant, as ``summary.json`` of a run gives them.
    warm_s
        When each state node first reaches 90 degC (NaN: not in the run), shape (variants, states), from the
        1 s samples as a run's ``warm_up``. [s]
    """

    states: tuple
    variants: list
    final: np.ndarray
    peak: np.ndarray
    closure_relative: np.ndarray
    scheduler: str
    stats: dict = field(default_factory=dict)
    fuel_g: np.ndarray | None = None
    friction_kJ: np.ndarray | None = None
    warm_s: np.ndarray | None = None

    def rows(self) -> list[dict]:
        """One flat record per variant: the varied values, fuel [g] and friction work [kJ], final and peak
        temperatures [degC], when each node reaches 90 degC [s] (None: not reached), closure."""
        out = []
        for b, v in enumerate(self.variants):
            row = dict(v)
            if self.fuel_g is not None and not np.isnan(self.fuel_g[b]):
                row["fuel_g"] = float(self.fuel_g[b])
            if self.friction_kJ is not None:
                row["friction_kJ"] = float(self.friction_kJ[b])
            row.update({f"T_end:{s}": float(self.final[b, i] - KELVIN) for i, s in enumerate(self.states)})
            row.update({f"T_max:{s}": float(self.peak[b, i] - KELVIN) for i, s in enumerate(self.states)})
            if self.warm_s is not None:
                row.update({f"t_90degC:{s}": None if np.isnan(self.warm_s[b, i]) else float(self.warm_s[b, i])
                            for i, s in enumerate(self.states)})
            row["closure_relative"] = float(self.closure_relative[b])
            out.append(row)
        return out


def dask_client(scheduler, n_workers: int = 2, processes: bool = True, timeout: float = 10.0):
    """(client, cluster or None): a LocalCluster for ``None``/``"local"``, else the scheduler at that address."""
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise ThermographError("distributed runs need Dask: pip install 'thermograph[dask]' "
                               "(or run serially: --serial)") from None
    if scheduler in (None, "local"):
        cluster = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=processes,
                               dashboard_address=None)
        return Client(cluster), cluster
    try:
        return Client(scheduler, timeout=f"{timeout}s"), None
    except (OSError, TimeoutError, ValueError) as exc:
        raise ThermographError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None


def sweep(model, vary: Mapping[str, Sequence[float]], schedule: Schedule | None = None, t_end: float | None = None,
          start="cold", *, scheduler: str | None = None, chunk: int = DEFAULT_CHUNK, n_workers: int = 2,
          processes: bool = True, rtol: float | None = None, atol: float | None = None, output_dt: float = 1.0,
          timeout: float = 10.0) -> SweepResult:
    """Run every combination of ``vary`` ({base parameter: values}) over ``schedule``.

    Parameters
    ----------
    model
        A compiled model (:func:`thermograph.compile.compile_graph`).
    vary
        Base parameter name -> the values it takes; the sweep is their Cartesian product.
    start
        ``"cold"`` or a uniform start temperature. [K]
    scheduler
        ``None``/``"local"`` (a LocalCluster of ``n_workers`` workers, ``processes`` or threads),
        a scheduler address, or ``"serial"``.
    chunk
        Variants per task (one vectorised batch each).
    rtol, atol
        Tolerances of every variant (default: the stepper's, as for ``simulate``).
    output_dt
        Sampling of the temperatures the peaks and the fuel are taken from; 1 s as a run's. [s]
    timeout
        How long to try to reach a scheduler given by address. [s]
    """
    wall0 = _time.perf_counter()
    if not vary:
        raise ThermographError("a sweep needs at least one parameter to vary")
    for name in vary:
        if name not in model.parameter_names:
            raise ThermographError(f"cannot vary {name!r}: not a parameter of {model.graph.name}",
                                   location=f"parameter {name}")
        if name not in model.base_parameters:
            raise ThermographError(f"cannot vary {name}: it is a formula; vary the parameters it is made of",
                                   location=f"parameter {name}")
    if chunk < 1:
        raise ThermographError("chunk must be at least 1 variant")
    variants = grid(vary)
    chunks = [variants[i:i + chunk] for i in range(0, len(variants), chunk)]
    args = (schedule, t_end, start, rtol, atol, output_dt)
    if scheduler == "serial":
        parts = [_run_chunk(model, c, *args) for c in chunks]
        label = "serial"
    else:
        client, cluster = dask_client(scheduler, n_workers, processes, timeout)
        try:
            remote = client.scatter(model, broadcast=True)
            futures = [client.submit(_run_chunk, remote, c, *args, pure=False) for c in chunks]
            parts = client.gather(futures)
            label = "local cluster" if cluster is not None else str(scheduler)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    stats = {"tasks": len(chunks), "variants": len(variants), "wall_s": _time.perf_counter() - wall0,
             "task_wall_s": [p["wall_s"] for p in parts], "steps": [p["steps"] for p in parts]}
    return SweepResult(tuple(model.states), variants, np.concatenate([p["final"] for p in parts]),
                       np.concatenate([p["max"] for p in parts]), np.concatenate([p["closure"] for p in parts]),
                       label, stats, np.concatenate([p["fuel_g"] for p in parts]),
                       np.concatenate([p["friction_kJ"] for p in parts]), np.concatenate([p["warm_s"] for p in parts]))


__all__ = ["sweep", "SweepResult", "grid", "parse_vary", "dask_client"]
