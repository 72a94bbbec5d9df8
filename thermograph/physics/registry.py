"""The correlations that engine expressions may call by name.

Workbook formulas and graph expressions keep correlation calls compact —
``piston_skirt_fmep(N, BORE, STROKE) * vogel_viscosity_factor(T_liner_mid, 0.5)`` —
as sympy function applications, so equations print and round-trip in the
engineer's terms. The compiler replaces each call by the physics function
applied to its (symbolic) arguments, which is the one source of truth for the
formula, before generating code.

A function is callable by name when every argument is a quantity (number or
expression), i.e. it is one of the pure correlations of the physics layer;
fitting helpers, numeric root finders and table lookups are not. Names are the
function's own name when it is unique across the physics modules, else
``<module>_<name>`` (``oil_density``, ``coolant_density``); the module-prefixed
name always works too.
"""

from __future__ import annotations

import inspect
import numbers
from dataclasses import dataclass
from typing import Callable

import sympy as sp
from sympy.core.function import AppliedUndef

from thermograph.physics import (bearings, coolant, coolant_heat, exhaust, friction, fuel, gas_side, jets, oil,
                                 oil_circuit, pumping)

_MODULES = (oil, coolant, friction, fuel, pumping, exhaust, gas_side, coolant_heat, oil_circuit, bearings, jets)
_EXCLUDE_PREFIX = ("fit_", "solve_", "table_", "is_", "as_")
_EXCLUDE_SUFFIX = ("_map", "_breakdown")
_EXCLUDE = {"term_fmep", "sump_temperature_rate", "area_weighted_h", "fuel_and_pumping_exact", "fuel_and_pumping"}
#: Property names shared by several fluids: only the module-prefixed names are offered (oil_density ...).
_GENERIC = {"viscosity", "density", "specific_heat", "conductivity", "prandtl", "latent_heat", "surface_tension",
            "vapour_density", "saturation_temperature", "saturation_pressure", "kinematic_viscosity"}


@dataclass(frozen=True)
class Correlation:
    """A physics function callable by name: its name, the function, argument names and required count."""

    name: str
    function: Callable
    arguments: tuple[str, ...]
    required: int
    module: str
    summary: str

    def __call__(self, *args):
        return self.function(*args)


def _eligible(fn) -> tuple[tuple[str, ...], int] | None:
    name = fn.__name__
    if name.startswith("_") or name.startswith(_EXCLUDE_PREFIX) or name.endswith(_EXCLUDE_SUFFIX) or name in _EXCLUDE:
        return None
    try:
        sig = inspect.signature(fn)
    except (TypeError, ValueError):
        return None
    args, required = [], 0
    for p in sig.parameters.values():
        if p.kind not in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD):
            return None
        if p.default is p.empty:
            required += 1
        elif p.default is not None and (not isinstance(p.default, numbers.Real) or isinstance(p.default, bool)):
            return None  # an object-valued option (an oil record ...) is not a quantity
        args.append(p.name)
    return (tuple(args), required) if args else None


def _collect() -> dict[str, Correlation]:
    found: list[tuple[str, str, Callable, tuple, int]] = []
    for mod in _MODULES:
        short = mod.__name__.rsplit(".", 1)[-1]
        for name, fn in vars(mod).items():
            # a package (friction) offers what its modules define, under the package's name
            if not inspect.isfunction(fn) or not (fn.__module__ == mod.__name__
                                                  or fn.__module__.startswith(mod.__name__ + ".")):
                continue
            ok = _eligible(fn)
            if ok:
                found.append((short, name, fn, *ok))
    counts: dict[str, int] = {}
    for _, name, *_ in found:
        counts[name] = counts.get(name, 0) + 1
    out: dict[str, Correlation] = {}
    for short, name, fn, args, req in found:
        doc = (inspect.getdoc(fn) or "").split("\n", 1)[0]
        prefixed = name if name.startswith(short + "_") else f"{short}_{name}"
        bare = {name} if counts[name] == 1 and name not in _GENERIC else set()
        for alias in {prefixed} | bare:
            out[alias] = Correlation(alias, fn, args, req, short, doc)
    return dict(sorted(out.items()))


#: name -> Correlation, every physics function an expression may call.
CORRELATIONS: dict[str, Correlation] = _collect()


def call(name: str, *args) -> sp.Expr:
    """A compact sympy application ``name(args)`` (expanded by the compiler)."""
    if name not in CORRELATIONS:
        raise KeyError(name)
    return sp.Function(name, real=True)(*[sp.sympify(a) for a in args])


def applications(expr) -> list:
    """Correlation calls (and unknown function calls) inside an expression."""
    return sorted(expr.atoms(AppliedUndef), key=sp.default_sort_key)


def check_call(app) -> str | None:
    """None if ``app`` is a valid call of a known correlation, else a message saying what is wrong."""
    name = app.func.__name__
    corr = CORRELATIONS.get(name)
    if corr is None:
        import difflib
        close = difflib.get_close_matches(name, list(CORRELATIONS), n=3)
        return f"unknown function {name!r}" + (f" (did you mean {', '.join(close)}?)" if close else "")
    n = len(app.args)
    if not corr.required <= n <= len(corr.arguments):
        want = (f"{corr.required}" if corr.required == len(corr.arguments)
                else f"{corr.required} to {len(corr.arguments)}")
        return f"{name} takes {want} arguments ({', '.join(corr.arguments)}), got {n}"
    return None


def _apply(app):
    fn = CORRELATIONS[app.func.__name__].function
    if all(a.is_Number for a in app.args):  # numbers: evaluate with NumPy, not symbolically
        value = complex(fn(*[float(a) for a in app.args]))
        return sp.Float(value.real) if value.imag == 0 else sp.Float("nan")
    return sp.sympify(fn(*app.args))


def expand(expr):
    """Replace every correlation call by the physics function applied to its arguments (innermost first)."""
    expr = sp.sympify(expr)
    for _ in range(50):  # nesting depth bound
        apps = {a for a in expr.atoms(AppliedUndef) if a.func.__name__ in CORRELATIONS}
        if not apps:
            return expr
        inner = [a for a in apps if not any(x in apps for arg in a.args for x in arg.atoms(AppliedUndef))]
        expr = expr.xreplace({a: _apply(a) for a in inner})
    raise ValueError("correlation calls nested too deeply")
