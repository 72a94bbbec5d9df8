"""Operating inputs as functions of time: constants, piecewise and interpolated series.

A :class:`Schedule` gives the value of every input of a compiled model at any
time. Inputs it does not name take the model's nominal value. Series are
interpolated linearly (``"linear"``) or held from the previous sample
(``"previous"``, a step function); the times where a series is not smooth are
the schedule's *breakpoints*, at which the integrator restarts so that it never
steps across a jump.
"""

from __future__ import annotations

from bisect import bisect_left, bisect_right
from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np

from thermograph.errors import ThermographError


@dataclass(frozen=True)
class Series:
    """A sampled input: times [s] (strictly increasing) and values, held constant outside."""

    time: np.ndarray
    values: np.ndarray
    kind: str = "linear"

    def __post_init__(self):
        t = np.asarray(self.time, dtype=float)
        v = np.asarray(self.values, dtype=float)
        if t.ndim != 1 or t.shape != v.shape or len(t) == 0:
            raise ThermographError("an input series needs equally long 1-D time and value arrays")
        if np.any(np.diff(t) <= 0):
            i = int(np.argmax(np.diff(t) <= 0))
            raise ThermographError(f"input series times must increase strictly; sample {i + 1} at t = {t[i + 1]} s "
                                   f"does not come after t = {t[i]} s")
        if not np.all(np.isfinite(v)):
            raise ThermographError(f"input series has non-finite values at t = {t[~np.isfinite(v)][:3]} s")
        if self.kind not in ("linear", "previous"):
            raise ThermographError(f"unknown interpolation {self.kind!r}: expected linear or previous")
        object.__setattr__(self, "time", t)
        object.__setattr__(self, "values", v)

    def __call__(self, t):
        if self.kind == "linear":
            return np.interp(t, self.time, self.values)
        idx = np.clip(np.searchsorted(self.time, t, side="right") - 1, 0, len(self.time) - 1)
        return self.values[idx]

    def breakpoints(self) -> np.ndarray:
        # jumps of a step function; the kinks of a linear interpolant are left to
        # the error control (restarting at every 1 Hz sample would cost more)
        if self.kind == "previous":
            jumps = np.diff(self.values) != 0
            return self.time[1:][jumps]
        return np.array([])

    def kinks(self) -> np.ndarray:
        """Sample times where a linear interpolant changes slope, its first and last sample included (the
        values are held outside them). [s]"""
        if self.kind != "linear" or len(self.time) < 2:
            return np.array([])
        slope = np.diff(self.values) / np.diff(self.time)
        bend = np.abs(np.diff(slope)) > 1e-12 * (1.0 + np.abs(slope[1:]))
        return np.concatenate([self.time[:1], self.time[1:-1][bend], self.time[-1:]])


Signal = float | Series | Callable[[np.ndarray], np.ndarray]


class Schedule:
    """Values of a model's inputs over time.

    Parameters
    ----------
    signals
        Input name -> a constant, a :class:`Series`, or a vectorised function of time.
    duration
        Length of the schedule [s] (a run's default end time).
    """

    def __init__(self, signals: Mapping[str, Signal] | None = None, duration: float | None = None,
                 name: str = "", phases=None):
        self.signals = dict(signals or {})
        self.name = name
        self.phases = list(phases or [])
        if duration is None:
            ends = [s.time[-1] for s in self.signals.values() if isinstance(s, Series)]
            duration = max(ends) if ends else None
        self.duration = duration

    @classmethod
    def from_cycle(cls, cycle) -> "Schedule":
        """From any object with ``time``, ``columns`` (name -> values) and optional
        ``interpolation`` (name -> kind), ``name`` and ``phases`` (a drive cycle)."""
        interp = getattr(cycle, "interpolation", {}) or {}
        kinds = interp if isinstance(interp, Mapping) else {}
        signals = {name: Series(np.asarray(cycle.time), np.asarray(vals), kinds.get(name, "linear"))
                   for name, vals in cycle.columns.items()}
        return cls(signals, float(np.asarray(cycle.time)[-1]), getattr(cycle, "name", ""),
                   getattr(cycle, "phases", []))

    def matrix(self, names, nominal, t) -> np.ndarray:
        """Input values: array (len(names),) for scalar t, (len(names), len(t)) for an array of times."""
        t = np.asarray(t, dtype=float)
        out = np.empty((len(names),) + t.shape)
        for i, name in enumerate(names):
            sig = self.signals.get(name, nominal[i])
            if isinstance(sig, (int, float, np.floating)):
                out[i] = float(sig)
            else:
                out[i] = sig(t)
        return out

    def breakpoints(self, names, t0: float, t1: float) -> np.ndarray:
        pts = [s.breakpoints() for n, s in self.signals.items() if n in names and isinstance(s, Series)]
        if not pts:
            return np.array([])
        allp = np.unique(np.concatenate(pts))
        return allp[(allp > t0) & (allp < t1)]

    def track(self, names, nominal, t0: float, t1: float) -> "InputTrack":
        """Fast evaluation of the inputs on [t0, t1] (see :class:`InputTrack`)."""
        return InputTrack(self, names, nominal, t0, t1)

    def unknown(self, names) -> list[str]:
        """Signals of this schedule that the model does not use."""
        return sorted(set(self.signals) - set(names))


class InputTrack:
    """The inputs of a schedule on [t0, t1] as affine pieces between their knots.

    Between two consecutive knots (the kinks of linear series, the jumps of step
    series, t0 and t1) every constant and series input is ``u_k + (t - t_k) s_k``:
    evaluating that costs a bisection and two small array operations, where
    :meth:`Schedule.matrix` interpolates every series again (about 30 us a call
    for the aNEDC, paid at every right-hand-side evaluation). The knots are also
    where a one-step integrator should end a step, so that the right-hand side is
    smooth within each step. A schedule with an input given as a Python function
    has no knots to offer: :attr:`affine` is False and calls go to
    :meth:`Schedule.matrix`.
    """

    def __init__(self, schedule: Schedule, names, nominal, t0: float, t1: float):
        self.schedule, self.names, self.nominal = schedule, list(names), list(nominal)
        sigs = [schedule.signals.get(n, nominal[i]) for i, n in enumerate(self.names)]
        self.affine = all(isinstance(g, (int, float, np.floating, Series)) for g in sigs)
        pts = [np.array([t0, t1], dtype=float)]
        if self.affine:
            for g in sigs:
                if isinstance(g, Series):
                    pts.append(g.kinks() if g.kind == "linear" else g.breakpoints())
        knots = np.unique(np.concatenate(pts))
        self.knots = knots[(knots >= t0) & (knots <= t1)]
        if not self.affine:
            return
        K = len(self.knots)
        U = np.empty((K, len(sigs)))
        S = np.zeros((K, len(sigs)))
        for i, g in enumerate(sigs):
            if isinstance(g, Series):
                U[:, i] = g(self.knots)  # a step series is right-continuous: the new value at its jump
                if g.kind == "linear" and K > 1:
                    S[:-1, i] = np.diff(U[:, i]) / np.diff(self.knots)
            else:
                U[:, i] = float(g)
        self._U, self._S, self._k = U, S, self.knots.tolist()

    #: End of the segment being integrated [s] (set by the integrator): there, :meth:`at` gives the
    #: value before a step input's jump, so a segment's last stages do not see the next segment's input.
    segment_end = np.inf

    def at(self, t) -> np.ndarray:
        """Inputs at ``t`` within the current segment (see :attr:`segment_end`)."""
        return self(t, left=self.affine and t >= self.segment_end)

    def interior(self) -> np.ndarray:
        """Knots strictly inside (t0, t1): where the inputs bend. [s]"""
        return self.knots[1:-1]

    def __call__(self, t, left: bool = False) -> np.ndarray:
        """Inputs at ``t``; ``left=True`` gives the limit from below (a step input before its jump)."""
        if not self.affine or np.ndim(t):
            if left and not self.affine:
                raise ThermographError("left limits need a schedule of constants and series")
            return self.schedule.matrix(self.names, self.nominal, t)
        k = (bisect_left if left else bisect_right)(self._k, t) - 1
        k = min(max(k, 0), len(self._k) - 1)
        return self._U[k] + (t - self._k[k]) * self._S[k]
