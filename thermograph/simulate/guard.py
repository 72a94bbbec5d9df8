"""Conservation as a guard: every run is checked for energy closure and physical bounds.

:func:`simulate` calls :func:`enforce` on every finished run. The check
(:func:`check`) is the DESIGN.md non-negotiable, made mechanical:

- the energy audit closes: ``|sources - storage - sinks|`` is at most
  :data:`~thermograph.simulate.audit.CLOSURE_TOLERANCE` (1e-6) of the throughput;
- no node temperature leaves :data:`~thermograph.simulate.results.T_MIN` -
  :data:`~thermograph.simulate.results.T_MAX` (150-1500 K: below any engine
  ambient, above any metal of the engine), no mass flow is negative and every
  output is finite (a NaN in an FMEP or a heat flow would reach the reports).

The outcome is kept on the result (``result.guard``, ``Result.summary()["guard"]``);
the reports show the closure and the bounds from ``summary.json``. Under the
strict mode (environment variable :data:`STRICT_ENV` set to ``1``, as the test
suite does in ``tests/conftest.py``) a run that fails the guard raises a
:class:`~thermograph.errors.SimulationError` carrying the run as ``partial``,
so no test can pass on a run that does not close.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

from thermograph.errors import SimulationError
from thermograph.simulate.audit import CLOSURE_TOLERANCE

#: Environment variable that turns a failed guard into a SimulationError.
STRICT_ENV = "THERMOGRAPH_STRICT"
_TRUE = ("1", "true", "yes", "on")


def strict_mode() -> bool:
    """True when :data:`STRICT_ENV` is set to 1/true/yes/on (case-insensitive)."""
    return os.environ.get(STRICT_ENV, "").strip().lower() in _TRUE


@dataclass(frozen=True)
class GuardReport:
    """What the guard found on one run.

    Attributes
    ----------
    closure_relative
        |closure| / throughput of the energy audit. [-]
    tolerance
        The closure the run must reach. [-]
    bounds
        Every violated bound, named (node or flow, value, time).
    """

    closure_relative: float
    tolerance: float = CLOSURE_TOLERANCE
    bounds: tuple[str, ...] = field(default_factory=tuple)

    @property
    def closes(self) -> bool:
        # a NaN closure is not a closure
        return self.closure_relative <= self.tolerance

    @property
    def ok(self) -> bool:
        return self.closes and not self.bounds

    def problems(self) -> list[str]:
        out = []
        if not self.closes:
            out.append(f"the energy audit does not close: closure {self.closure_relative:.3g} of the throughput, "
                       f"more than {self.tolerance:g}")
        out.extend(f"physical bound violated: {b}" for b in self.bounds)
        return out

    def as_dict(self) -> dict:
        return {"ok": self.ok, "closes": self.closes, "closure_relative": self.closure_relative,
                "tolerance": self.tolerance, "bounds": list(self.bounds), "strict": strict_mode()}


def check(result) -> GuardReport:
    """Check a finished run's energy closure and physical bounds.

    Parameters
    ----------
    result
        A :class:`~thermograph.simulate.Result`.

    Returns
    -------
    GuardReport
    """
    audit = result.audit
    closure = float(audit.closure_relative) if audit is not None else 0.0
    return GuardReport(closure, CLOSURE_TOLERANCE, tuple(result.bound_violations()))


def enforce(result, strict: bool | None = None) -> GuardReport:
    """Check ``result`` and, in strict mode, raise when it fails.

    Parameters
    ----------
    result
        A finished run.
    strict
        Raise on failure; default: :func:`strict_mode`.

    Raises
    ------
    SimulationError
        In strict mode, when the closure or a bound fails; ``partial`` is the run.
    """
    report = check(result)
    if (strict_mode() if strict is None else strict) and not report.ok:
        name = getattr(getattr(result.model, "graph", None), "name", "the model")
        t_end = float(result.time[-1]) if len(result.time) else 0.0
        raise SimulationError(f"run of {name} fails the conservation guard ({STRICT_ENV}=1): "
                              + "; ".join(report.problems()), location=f"t = {t_end:.3f} s", partial=result)
    return report


def check_variants(closure_relative, peak, final, states, variants) -> list[str]:
    """The guard for batches of variants that keep only each variant's closure, peak and final temperatures.

    Parameters
    ----------
    closure_relative
        Energy-audit closure of each variant over its throughput, shape (variants,). [-]
    peak, final
        Peak and final temperature of every state node, shape (variants, states). [K]
    states
        Names of the state nodes.
    variants
        Parameter values of each variant (mappings), to name the failing ones.

    Returns
    -------
    list of str
        One line per failing variant (empty when all pass). A minimum is not kept by batches: the final
        temperature stands in for the lower bound.
    """
    from thermograph.simulate.results import T_MAX, T_MIN
    import numpy as np
    out = []
    for b, v in enumerate(variants):
        label = ", ".join(f"{k} = {x:g}" for k, x in dict(v).items()) or f"variant {b}"
        c = float(closure_relative[b])
        if not c <= CLOSURE_TOLERANCE:
            out.append(f"{label}: the energy audit does not close ({c:.3g} of the throughput)")
        hi, lo = np.asarray(peak[b], dtype=float), np.asarray(final[b], dtype=float)
        for i in np.flatnonzero(~((hi <= T_MAX) & (lo >= T_MIN))):
            out.append(f"{label}: node {states[i]} leaves {T_MIN}-{T_MAX} K (peak {hi[i]:.1f} K, final {lo[i]:.1f} K)")
    return out


def enforce_variants(closure_relative, peak, final, states, variants, strict: bool | None = None) -> list[str]:
    """:func:`check_variants`, raising :class:`SimulationError` in strict mode when a variant fails."""
    problems = check_variants(closure_relative, peak, final, states, variants)
    if problems and (strict_mode() if strict is None else strict):
        shown = problems[:10] + ([f"... and {len(problems) - 10} more"] if len(problems) > 10 else [])
        raise SimulationError(f"{len(problems)} problem(s) of the conservation guard ({STRICT_ENV}=1): "
                              + "; ".join(shown))
    return problems


__all__ = ["GuardReport", "STRICT_ENV", "check", "check_variants", "enforce", "enforce_variants", "strict_mode"]
