"""What every study shares: compiling variants once, running cycles from cold or hot, and the study result.

A study is a function ``study(ctx) -> StudyResult``. The :class:`StudyContext`
holds the engine graph read from the workbook and compiles each variant
(a transformed graph) once per fingerprint; numeric sweeps go through
``CompiledModel.with_parameters`` (no recompile). Runs are summarised by
:class:`RunDigest`: cycle fuel [g] and friction work [J] by term and group.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from thermograph.errors import GraphError, ThermographError

KELVIN = 273.15
DEFAULT_AMBIENT_DEGC = 25.0
#: The friction group of the engine-driven pumps (graph.elements.FRICTION_GROUPS).
PUMP_GROUP = "auxiliary"


@dataclass
class RunDigest:
    """The numbers a study takes from one run.

    Attributes
    ----------
    fuel_g
        Fuel over the run (trapezoidal rule on the ``fuel`` signal). [g]
    friction_J
        Friction work of every term over the run (the solver's exact integrals where they exist). [J]
    """

    label: str
    result: object
    fuel_g: float
    friction_J: dict[str, float]
    groups_J: dict[str, float]

    @property
    def friction_total_J(self) -> float:
        return float(sum(self.friction_J.values()))

    @property
    def rubbing_J(self) -> float:
        """Friction work of every group but the pumps (the thesis's AMEP of Eq. 3.35). [J]"""
        return float(sum(v for grp, v in self.groups_J.items() if grp != PUMP_GROUP))

    def friction_of(self, terms) -> float:
        """Friction work of the named terms over the run. [J]"""
        return float(sum(self.friction_J[t] for t in terms))

    @property
    def time(self) -> np.ndarray:
        return self.result.time

    def series(self, name: str) -> np.ndarray:
        return self.result.observables[name]


class NotApplicable(GraphError):
    """The study's question does not arise on this engine (a local-temperature comparison on a bulk-oil engine):
    ``study all`` writes it as a page saying why instead of failing."""


@dataclass
class StudyResult:
    """What a study found: the headline rows of ``study.json``, a detail table, plots and a verdict.

    ``rows`` are ``{"quantity", "value", "unit", "thesis"}`` (DESIGN.md; ``study.json`` adds ``band`` and
    ``in_band``, :meth:`banded_rows`); ``table`` is
    ``(columns, rows of values)``; ``plots`` maps a file stem to SVG text;
    ``definitions`` say exactly what each quantity is.
    """

    name: str
    title: str
    rows: list[dict]
    verdict: str
    table: tuple[list[str], list[list]] = ((), ())
    plots: dict[str, str] = field(default_factory=dict)
    definitions: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    seconds: float = 0.0
    vehicle: str = ""  # the car the NEDC-based cycles were computed for
    applicable: bool = True

    def value(self, quantity: str) -> float | None:
        for r in self.rows:
            if r["quantity"] == quantity:
                return r["value"]
        raise KeyError(quantity)

    def banded_rows(self) -> list[dict]:
        """The rows with the band of :data:`thermograph.studies.thesis.REFERENCE` (``[low, high]``, either end
        null when open; null for a row compared only) and ``in_band`` (true/false; null without a band)."""
        from thermograph.studies.thesis import band_of, in_band
        out = []
        for r in self.rows:
            band = band_of(self.name, r["quantity"])
            out.append({**r, "band": list(band) if band is not None else None, "in_band": in_band(r["value"], band)})
        return out

    def document(self) -> dict:
        """The ``study.json`` document."""
        doc = {"study": self.name, "title": self.title, "rows": self.banded_rows(),
               "verdict": self.verdict, "definitions": list(self.definitions), "notes": list(self.notes),
               "seconds": self.seconds, "applicable": self.applicable}
        if self.vehicle:
            doc["vehicle"] = self.vehicle
        return doc


def row(quantity: str, value, unit: str, thesis=None) -> dict:
    """One ``study.json`` row; NaN becomes null."""
    v = None if value is None or (isinstance(value, float) and not math.isfinite(value)) else float(value)
    return {"quantity": quantity, "value": v, "unit": unit, "thesis": thesis}


def thesis_row(study: str, quantity: str, value, unit: str) -> dict:
    """A ``study.json`` row with the thesis's figure for ``quantity`` of ``study`` (thermograph.studies.thesis)."""
    from thermograph.studies.thesis import thesis_value
    return row(quantity, value, unit, thesis_value(study, quantity))


def percent(part: float, whole: float) -> float:
    return 100.0 * part / whole if whole else float("nan")


class StudyContext:
    """The engine under study and the machinery to compile and run its variants.

    Parameters
    ----------
    graph
        The engine graph read from the workbook (never changed).
    t_end
        Optional cap on every run's duration [s] (short runs for tests); None runs whole cycles.
    progress
        Optional ``callable(text)`` told what runs.
    """

    def __init__(self, graph, t_end: float | None = None, progress=None):
        self.graph = graph
        self.t_end = t_end
        self.progress = progress
        self._models: dict[str, object] = {}
        self._engine = None
        op = graph.metadata.get("operating", {}) if isinstance(graph.metadata.get("operating"), dict) else {}
        self.operating = op
        self.ambient_K = float(op.get("ambient_degC", DEFAULT_AMBIENT_DEGC)) + KELVIN
        self.runs = 0
        self.vehicle_cycles = 0  # NEDC-based cycles asked for (they depend on the car)

    def study_engine(self):
        """The engine with every study knob (:func:`~thermograph.studies.transforms.study_engine`), built once."""
        if self._engine is None:
            from thermograph.studies.transforms import study_engine
            self._engine = study_engine(self.graph)
        return self._engine

    def study_model(self, **values):
        """The compiled study engine (one compile for every study), with knob values ``values``."""
        model = self.compile(self.study_engine().graph)
        return model.with_parameters(**values) if values else model

    def compile(self, graph=None):
        """The compiled model of ``graph`` (default: the engine), compiled once per structure."""
        from thermograph.compile import compile_graph
        graph = self.graph if graph is None else graph
        key = graph.fingerprint()
        if key not in self._models:
            self._models[key] = compile_graph(graph)
        # parameter values are arguments: a graph of the same structure with other values gets them here
        base = self._models[key]
        changed = {n: float(p.value) for n, p in graph.parameters.items()
                   if p.value.is_Number and n in base.base_parameters and base.parameter(n) != float(p.value)}
        return base.with_parameters(**changed) if changed else base

    def cycle(self, spec: str):
        from thermograph.engine.cycles import VEHICLE_CYCLES, get_cycle
        from thermograph.engine.vehicle import vehicle_of
        if spec.strip().lower() in VEHICLE_CYCLES:
            self.vehicle_cycles += 1  # the study's page then names the car these cycles were computed for
        return get_cycle(spec, vehicle=vehicle_of(self.graph))

    def hot_inputs(self, model) -> dict | None:
        """Inputs of the fully warm conditioning point (the workbook's ``hot_start``, e.g. fixed:2000:30)."""
        spec = self.operating.get("hot_start")
        if not spec:
            return None
        parts = str(spec).split(":")
        try:
            point = {"N": float(parts[1]), "torque": float(parts[2])}
        except (IndexError, ValueError):
            raise ThermographError(f"a hot-start point is fixed:RPM:NM, not {spec!r}", location="Operating") from None
        return {k: v for k, v in point.items() if k in model.inputs}

    def run(self, model, cycle="anedc", start="cold", inputs: dict | None = None, label: str = "",
            t_end: float | None = None, hot_inputs: dict | None = None) -> RunDigest:
        """Run ``model`` over ``cycle`` and digest the result.

        Parameters
        ----------
        model
            A compiled model (a study variant).
        cycle
            A cycle name or spec for :func:`~thermograph.engine.cycles.get_cycle`, or a DriveCycle.
        start
            ``"cold"`` (every node at ambient), ``"hot"`` (the fully warm steady state) or a start
            temperature. [K]
        inputs
            Constant values of further inputs, e.g. a heater power. [W]
        t_end
            End of the run, capped at the cycle's end (default: the context's cap, else the cycle). [s]
        hot_inputs
            Inputs of the fully warm point of a hot start (default: the workbook's ``hot_start``; ``{}``
            takes the cycle's first inputs). [rev/min, N m]
        """
        from thermograph.simulate import Schedule, simulate
        cyc = self.cycle(cycle) if isinstance(cycle, str) else cycle
        sched = Schedule.from_cycle(cyc)
        if "T_amb" in model.inputs and "T_amb" not in sched.signals:
            sched.signals["T_amb"] = self.ambient_K
        for k, v in (inputs or {}).items():
            if k not in model.inputs:
                raise ThermographError(f"input {k!r} is not an input of the model (inputs: {', '.join(model.inputs)})")
            sched.signals[k] = float(v)
        cap = t_end if t_end is not None else self.t_end
        end = min(float(sched.duration), float(cap)) if cap else None
        hot = hot_inputs if hot_inputs is not None else (self.hot_inputs(model) if start == "hot" else None)
        if self.progress:
            self.progress(f"{label or cyc.name} ({start})")
        result = simulate(model, sched, t_end=end, start=start, hot_inputs=hot)
        self.runs += 1
        return digest(result, label)


def digest(result, label: str = "") -> RunDigest:
    """Fuel [g] and friction work [J] by term and group of a run."""
    from thermograph.simulate.balances import friction_work
    obs = result.observables
    t = result.time
    fuel = float(np.trapezoid(obs["fuel"], t)) if "fuel" in obs and len(t) > 1 else float("nan")
    work = friction_work(result)
    groups: dict[str, float] = {}
    for fr in result.model.graph.frictions.values():
        groups[fr.group] = groups.get(fr.group, 0.0) + work[fr.name]
    return RunDigest(label, result, fuel, work, groups)


def node_heat(d, nodes, t0: float | None = None, t1: float | None = None) -> tuple[float, float]:
    """Friction heat dissipated in ``nodes`` and net heat into them from solid nodes, between t0 and t1. [J]

    From the cumulative energies of :func:`thermograph.simulate.balances.node_terms` (the solver's integrals
    where they exist); the whole run without t0 and t1.
    """
    from thermograph.simulate.balances import node_terms
    g = d.result.model.graph
    last = len(d.time) - 1
    i0 = 0 if t0 is None else min(int(np.searchsorted(d.time, t0)), last)
    i1 = last if t1 is None else min(int(np.searchsorted(d.time, t1)), last)
    friction = structure = 0.0
    for x in node_terms(d.result):
        if x.node not in nodes:
            continue
        gained = float(x.energy[i1] - x.energy[i0])
        if x.kind == "friction":
            friction += gained
        elif x.kind == "link" and x.other is not None and g.nodes[x.other].kind == "solid":
            structure += gained
    return friction, structure


def require_fuel(graph, study: str) -> None:
    """Studies of fuel need the engine's ``fuel`` signal [g/s]."""
    if "fuel" not in graph.signals:
        raise ThermographError(f"study {study} compares fuel, but the engine defines no 'fuel' signal [g/s]; add "
                               f"a fuel row (a signal named fuel) to the workbook", location=f"engine {graph.name}")


class Timer:
    def __init__(self):
        self.t0 = time.perf_counter()

    def __call__(self) -> float:
        return time.perf_counter() - self.t0


def interpolate_crossing(x, y, level: float) -> float:
    """The first x [unit of x] where the piecewise-linear y(x) reaches ``level``; NaN if it never does."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    for i in range(len(x) - 1):
        a, b = y[i] - level, y[i + 1] - level
        if a == 0:
            return float(x[i])
        if a * b < 0:
            return float(x[i] + (x[i + 1] - x[i]) * a / (a - b))
    if len(y) and y[-1] == level:
        return float(x[-1])
    return float("nan")
