"""The result of a run: states, energy integrals, inputs, observables, audit and solver statistics."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from thermograph.files import atomic_write_text
from thermograph.graph.validation import T_MAX, T_MIN  # the physical bounds every run is checked against

KELVIN = 273.15
#: The prefixed columns of ``timeseries.csv`` in their order, with their units (temperatures in degC in files).
COLUMN_UNITS = {"T:": "degC", "Q:": "W", "P:": "W", "FMEP:": "kPa", "mdot:": "kg/s", "H:": "W"}


@dataclass
class SolverStats:
    """Work done by the solver over all segments of a run."""

    method: str
    rtol: float
    atol: float
    nfev: int = 0
    njev: int = 0
    nlu: int = 0
    nsteps: int = 0
    nreject: int = 0
    segments: int = 0
    wall_s: float = 0.0

    def as_dict(self) -> dict:
        return dict(self.__dict__)


@dataclass
class Result:
    """A run. Temperatures inside are in K; the frame and files are in degC."""

    model: object
    time: np.ndarray
    T: np.ndarray
    E: np.ndarray
    U: np.ndarray
    S: np.ndarray
    audit: object
    stats: SolverStats
    events: list
    schedule: object
    _obs: dict | None = field(default=None, repr=False)
    #: What the conservation guard found (:class:`~thermograph.simulate.guard.GuardReport`), set by simulate.
    guard: object | None = field(default=None, repr=False)

    @property
    def observables(self) -> dict[str, np.ndarray]:
        """Every compiled observable over the output times (computed once)."""
        if self._obs is None:
            if len(self.time) == 0:
                self._obs = {}
            else:
                # the vectorised code reaches its limits through inf arithmetic at edge points (engine stopped:
                # the log of a zero jet Reynolds number); a value that stays non-finite is named by
                # :meth:`non_finite`, not by a RuntimeWarning pointing into generated code
                with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                    obs = self.model.observe(self.time, self.T, self.U, self.S)
                self._obs = {k: np.broadcast_to(v, self.time.shape).astype(float) for k, v in obs.items()}
        return self._obs

    def non_finite(self) -> dict[str, float]:
        """Observables that are not finite somewhere: name -> first time [s]."""
        return {k: float(self.time[np.flatnonzero(~np.isfinite(v))[0]])
                for k, v in self.observables.items() if not np.all(np.isfinite(v))}

    def temperature(self, node: str) -> np.ndarray:
        """Temperature of any node [K] over time."""
        return self.observables[f"T:{node}"]

    def signal(self, name: str) -> np.ndarray:
        """Any signal by its timeseries name (``T:`` in degC, as in files)."""
        return self.frame()[name].to_numpy()

    def frame(self):
        """A pandas DataFrame, time x signals, with the units of ``timeseries.csv``."""
        import pandas as pd
        obs = self.observables
        cols = {"time_s": self.time}
        for prefix in COLUMN_UNITS:  # the column order of timeseries.csv
            for k, v in obs.items():
                if k.startswith(prefix):
                    cols[k] = v - KELVIN if prefix == "T:" else v
        for k, v in obs.items():
            if ":" not in k:
                cols[k] = v
        for i, name in enumerate(self.model.inputs):
            cols[name] = self.U[i] - (KELVIN if name.startswith("T_") else 0.0)
        for i, name in enumerate(self.model.switches):
            cols[f"switch:{name}"] = self.S[i]
        return pd.DataFrame(cols)

    def units(self) -> dict[str, str]:
        """The unit of every column of :meth:`frame` (``timeseries.csv``), in its order."""
        g = self.model.graph
        out = {"time_s": "s"}
        for prefix, unit in COLUMN_UNITS.items():
            out.update({k: unit for k in self.observables if k.startswith(prefix)})
        signals = g.signal_rows()
        for k in self.observables:
            if ":" not in k:
                out[k] = "g/s" if k == "fuel" else (signals[k][1] if k in signals else "")
        for name in self.model.inputs:
            unit = g.inputs[name].unit if name in g.inputs else ""
            out[name] = "degC" if name.startswith("T_") and unit == "K" else unit
        out.update({f"switch:{name}": "" for name in self.model.switches})
        return out

    def to_csv(self, path) -> Path:
        """Write the frame as CSV atomically (temporary file, then rename)."""
        return atomic_write_text(path, self.frame().to_csv(index=False, float_format="%.10g"))

    def final_temperatures(self) -> dict[str, float]:
        """Last temperature of every node [degC]."""
        return {k[2:]: float(v[-1] - KELVIN) for k, v in self.observables.items() if k.startswith("T:")}

    def bound_violations(self) -> list[str]:
        """Temperatures outside 150-1500 K, negative mass flows and non-finite outputs, named."""
        out = [f"output {k} is not finite from t = {t0:.1f} s" for k, t0 in self.non_finite().items()]
        for k, v in self.observables.items():
            if k.startswith("T:") and len(v) and (np.nanmin(v) < T_MIN or np.nanmax(v) > T_MAX):
                i = int(np.argmax((v < T_MIN) | (v > T_MAX)))
                out.append(f"node {k[2:]} at {v[i]:.1f} K at t = {self.time[i]:.1f} s (bounds {T_MIN}-{T_MAX} K)")
            if k.startswith("mdot:") and len(v) and np.nanmin(v) < -1e-12:
                i = int(np.argmin(v))
                out.append(f"flow {k[5:]} negative ({v[i]:.3g} kg/s) at t = {self.time[i]:.1f} s")
        return out

    def summary(self) -> dict:
        a = self.audit
        return {
            "duration_s": float(self.time[-1]) if len(self.time) else 0.0,
            "solver": self.stats.as_dict(),
            "audit": a.summary() if a is not None else None,
            "events": list(self.events),
            "bounds": self.bound_violations(),
            "guard": self.guard.as_dict() if self.guard is not None else None,
            "final": {"T_degC": self.final_temperatures()},
        }
