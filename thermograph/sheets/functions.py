"""The functions a workbook formula may call: Excel built-ins and thermograph correlations.

A formula calls a function by name, case-insensitively (``SQRT``, ``sqrt`` and
``Sqrt`` are one function, as in Excel). Each :class:`FormulaFunction` carries

- ``build``: a callable that takes sympy arguments and returns the sympy result
  (formulas stay symbolic; the compiler lambdifies them later);
- ``numeric``: optionally, the same function on Python floats with Excel's
  double-precision semantics. The parser uses it on constant arguments only, to
  report what Excel would report (``SQRT(-1)`` is ``#NUM!``) and to stop constant
  overflow before sympy builds huge exact numbers. It signals Excel's errors by
  raising ``ZeroDivisionError`` (``#DIV/0!``) or ``ValueError``/``OverflowError``
  (``#NUM!``);
- ``args``: the argument list as the documentation prints it, e.g. ``"number,
  [base]"``; the number of arguments is read from it (``[...]`` is optional,
  ``...`` repeats the last argument up to Excel's 255);
- ``doc``: one line, with the unit of each argument and of the result in brackets.

:data:`REGISTRY` holds Excel's built-ins and every correlation of
``thermograph.physics.registry`` (:func:`register_correlations`): ``vogel(T_liner_mid)``
in a formula builds the compact call that the compiler expands into
``thermograph.physics.oil.vogel``. Other layers may register more, in :data:`REGISTRY` or
in a copy of it::

    functions = REGISTRY.copy()
    functions.register("heater", lambda P, t: P * sp.Heaviside(t), args="P, t",
                       doc="supplementary heater; P power [W], t time [s] -> [W]")

:meth:`FunctionRegistry.describe` prints the list for the workbook documentation.
"""

from __future__ import annotations

import inspect
import math
import re
from dataclasses import dataclass
from typing import Callable, Iterator

import sympy as sp

#: Excel's limit on the number of arguments of one function call.
EXCEL_MAX_ARGS = 255

#: Argument and result kinds: a number, or a condition (TRUE/FALSE) as IF, AND, OR and NOT use.
NUMBER = "number"
CONDITION = "condition"


@dataclass(frozen=True)
class FormulaFunction:
    """One function callable from a formula.

    Attributes
    ----------
    name
        Canonical spelling, used when writing formulas back (``"SQRT"``, ``"vogel"``).
    build
        Takes sympy arguments, returns the sympy result.
    args
        Argument list as documented, e.g. ``"number, [base]"``.
    doc
        One line: what it computes, argument and result units in brackets.
    min_args, max_args
        Allowed number of arguments (read from ``args``).
    numeric
        Optional float version with Excel's semantics, used on constant arguments.
    arg_kinds
        Kind of each argument (:data:`NUMBER` or :data:`CONDITION`); the last one repeats.
    result_kind
        :data:`NUMBER` or :data:`CONDITION`.
    sympy_func
        The sympy class this function builds, so that :func:`~thermograph.sheets.excel_print.to_excel`
        can write it back by name; ``None`` means "a sympy function of the same name".
    origin
        ``"excel"`` for Excel built-ins, ``"thermograph"`` for correlations.
    """

    name: str
    build: Callable[..., sp.Basic]
    args: str
    doc: str
    min_args: int
    max_args: int
    numeric: Callable[..., float] | None = None
    arg_kinds: tuple[str, ...] = (NUMBER,)
    result_kind: str = NUMBER
    sympy_func: type | None = None
    origin: str = "thermograph"

    def arg_kind(self, index: int) -> str:
        """Kind of argument ``index`` (0-based); the last declared kind repeats."""
        return self.arg_kinds[min(index, len(self.arg_kinds) - 1)]

    def signature(self) -> str:
        """``NAME(args)`` as the documentation prints it."""
        return f"{self.name}({self.args})"

    def arity_text(self) -> str:
        """How many arguments it takes, in words (for error messages)."""
        lo, hi = self.min_args, self.max_args
        if lo == hi:
            return f"{lo} argument" + ("" if lo == 1 else "s")
        if hi == EXCEL_MAX_ARGS:
            return f"{lo} to {hi} arguments"
        return f"{lo} or {hi} arguments" if hi == lo + 1 else f"{lo} to {hi} arguments"


def _arg_count(args: str) -> tuple[int, int]:
    """(min, max) number of arguments from a documented argument list like ``"x, [base]"``."""
    items = [a.strip() for a in args.split(",") if a.strip()]
    if items and items[-1] == "...":
        required = sum(1 for a in items[:-1] if not a.startswith("["))
        return required, EXCEL_MAX_ARGS
    required = sum(1 for a in items if not a.startswith("["))
    return required, len(items)


def _valid_function_name(name: str) -> bool:
    return (name.isascii() and name.replace("_", "a").isalnum() and not name[0].isdigit()
            and "__" not in name)


class FunctionRegistry:
    """Functions callable from formulas, looked up case-insensitively.

    Parameters
    ----------
    functions
        Initial functions.
    """

    def __init__(self, functions=()):
        self._by_key: dict[str, FormulaFunction] = {}
        for f in functions:
            self._add(f, replace=False)

    def _add(self, f: FormulaFunction, replace: bool) -> FormulaFunction:
        if not _valid_function_name(f.name):
            raise ValueError(f"function name {f.name!r} must be letters, digits and single "
                             "underscores")
        key = f.name.lower()
        if key in self._by_key and not replace:
            raise ValueError(f"a function named {self._by_key[key].name} is already registered "
                             "(pass replace=True to replace it)")
        self._by_key[key] = f
        return f

    def register(self, name: str, build: Callable[..., sp.Basic], *, args: str, doc: str,
                 numeric: Callable[..., float] | None = None, sympy_func: type | None = None,
                 replace: bool = False) -> FormulaFunction:
        """Make ``name(args)`` callable from formulas.

        Parameters
        ----------
        name
            Function name as formulas write it (letters, digits, underscores); matched
            case-insensitively.
        build
            Callable taking sympy expressions (one per argument), returning a sympy expression.
        args
            Argument list as documented, e.g. ``"T"`` or ``"T, [p]"``; brackets mark optional
            arguments, a final ``...`` repeats the last one.
        doc
            One line: what it computes, with argument and result units in brackets.
        numeric
            Optional float version (Excel semantics) used to check constant arguments.
        sympy_func
            The sympy class ``build`` returns, if it is not named ``name``; lets
            ``to_excel`` write the call back.
        replace
            Replace an existing function of the same name instead of raising.

        Returns
        -------
        FormulaFunction
        """
        lo, hi = _arg_count(args)
        return self._add(FormulaFunction(name=name, build=build, args=args, doc=doc, min_args=lo,
                                         max_args=hi, numeric=numeric, sympy_func=sympy_func),
                         replace=replace)

    def lookup(self, name: str) -> FormulaFunction | None:
        """The function called ``name`` (any case), or None."""
        return self._by_key.get(name.lower())

    def for_sympy(self, expr: sp.Basic) -> FormulaFunction | None:
        """The function that writes the sympy function application ``expr`` back, or None."""
        for f in self._by_key.values():
            if f.sympy_func is not None and expr.func is f.sympy_func:
                return f
        f = self._by_key.get(getattr(expr.func, "__name__", "").lower())
        if f is None or f.sympy_func is not None:
            return None
        # a compact correlation call vogel(T), or a sympy Function class named like it
        if isinstance(expr, sp.core.function.AppliedUndef) or type(expr).__name__ == f.name:
            return f
        return None

    def names(self) -> list[str]:
        """Canonical names, sorted."""
        return sorted((f.name for f in self._by_key.values()), key=str.lower)

    def copy(self) -> "FunctionRegistry":
        """An independent registry with the same functions (to register without side effects)."""
        return FunctionRegistry(self._by_key.values())

    def describe(self) -> str:
        """The documented list: one ``NAME(args) -- doc`` line per function, Excel ones first."""
        rows = sorted(self._by_key.values(), key=lambda f: (f.origin != "excel", f.name.lower()))
        width = min(max((len(f.signature()) for f in rows), default=0), 32)
        return "\n".join(f"{f.signature():<{width}}  {f.doc}" for f in rows)

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and name.lower() in self._by_key

    def __iter__(self) -> Iterator[FormulaFunction]:
        return iter(sorted(self._by_key.values(), key=lambda f: f.name.lower()))

    def __len__(self) -> int:
        return len(self._by_key)


# --- Excel's double-precision semantics for constant arguments -------------------------

def _pow(base: float, exponent: float) -> float:
    """``base^exponent`` as Excel evaluates it (``#NUM!`` for 0^0 and negative^fraction)."""
    if base == 0.0:
        if exponent == 0.0:
            raise ValueError("0^0 is undefined")
        if exponent < 0.0:
            raise ZeroDivisionError("0 to a negative power divides by zero")
    if base < 0.0 and not float(exponent).is_integer():
        raise ValueError("a negative number to a fractional power is not a real number")
    return math.pow(base, exponent)


def _log(x: float, base: float = 10.0) -> float:
    if x <= 0.0 or base <= 0.0:
        raise ValueError("the logarithm of zero or a negative number is undefined")
    if base == 1.0:
        raise ZeroDivisionError("a logarithm to base 1 divides by zero")
    return math.log(x) / math.log(base)


def _ln(x: float) -> float:
    if x <= 0.0:
        raise ValueError("the logarithm of zero or a negative number is undefined")
    return math.log(x)


def _sqrt(x: float) -> float:
    if x < 0.0:
        raise ValueError("the square root of a negative number is not a real number")
    return math.sqrt(x)


def _inverse_trig(f):
    def g(x: float) -> float:
        if not -1.0 <= x <= 1.0:
            raise ValueError(f"the argument {x:.15g} is outside [-1, 1]")
        return f(x)
    return g


def _atan2(x: float, y: float) -> float:
    if x == 0.0 and y == 0.0:
        raise ZeroDivisionError("ATAN2(0, 0) is undefined")
    return math.atan2(y, x)


def _mod(n: float, d: float) -> float:
    if d == 0.0:
        raise ZeroDivisionError("MOD by zero")
    return n - d * math.floor(n / d)


def _sign(x: float) -> float:
    return float((x > 0) - (x < 0))


# --- sympy side -------------------------------------------------------------------------

#: Bits of the numerator and of the denominator of an exact constant. 1024 bits is the
#: range of a double (2^1024 = 1.8E+308), so an exact constant can always be written back
#: as an Excel quotient of two literals. Constant powers beyond it are evaluated in double
#: precision (a sympy Float, Excel's value): 1.0001^1000000 has a 4-million-digit exact
#: numerator but is simply 2.67E+43 in Excel.
MAX_EXACT_BITS = 1024
#: Significant digits of an exact decimal constant (a double has at most 767; 2^1024 has 309).
MAX_DECIMAL_DIGITS = 330


def decimal_digits(r: sp.Rational) -> tuple[int, int] | None:
    """``(m, e)`` with ``r == m * 10**e`` and no trailing zeros in ``m``, if ``r``'s decimal
    expansion terminates (its denominator is 2^a 5^b), else None."""
    q = int(r.q)
    twos = (q & -q).bit_length() - 1
    q >>= twos
    fives = 0
    while q % 5 == 0:
        q //= 5
        fives += 1
    if q != 1:
        return None
    k = max(twos, fives)
    m = int(r.p) * 10 ** k // int(r.q)
    if m == 0:
        return 0, 0
    e = -k
    while m % 10 == 0:
        m //= 10
        e += 1
    return m, e


def exact_fits(r: sp.Rational) -> bool:
    """True if ``r`` can be written exactly as an Excel literal or quotient of two literals.

    That is: numerator and denominator within :data:`MAX_EXACT_BITS` bits, or a terminating
    decimal of at most :data:`MAX_DECIMAL_DIGITS` digits within Excel's number range
    (2.2250738585072E-308, Excel's smallest number, has a 1067-bit denominator).
    """
    p_bits, q_bits = int(r.p).bit_length(), int(r.q).bit_length()
    if p_bits <= MAX_EXACT_BITS and q_bits <= MAX_EXACT_BITS:
        return True
    if q_bits > 2 * MAX_EXACT_BITS or p_bits > 2 * MAX_EXACT_BITS:
        return False
    dec = decimal_digits(r)
    if dec is None:
        return False
    digits = len(str(abs(dec[0])))
    lead = digits - 1 + dec[1]          # decimal exponent of the leading digit
    return digits <= MAX_DECIMAL_DIGITS and -308 <= lead <= 307


def excel_power(base: sp.Expr, exponent: sp.Expr) -> sp.Expr:
    """``base^exponent`` in sympy, with Excel's domain errors for exact constants.

    Raises ``ValueError`` (``#NUM!``) for ``0^0`` and a negative number to a fractional
    power, ``ZeroDivisionError`` (``#DIV/0!``) for zero to a negative power. Constant
    powers too large to keep exactly (more than :data:`MAX_EXACT_BITS`) become the
    double-precision value as a sympy Float.
    """
    if base.is_Number and exponent.is_Number:
        if base == 0 and exponent == 0:
            raise ValueError("0^0 is undefined")
        if base == 0 and exponent.is_negative:
            raise ZeroDivisionError("0 to a negative power divides by zero")
        if base.is_negative and not exponent.is_integer:
            raise ValueError("a negative number to a fractional power is not a real number")
        if base.is_Rational and exponent.is_Rational and abs(base) != 1 and \
                max(int(base.p).bit_length(), int(base.q).bit_length()) * abs(exponent) \
                > MAX_EXACT_BITS:
            return sp.Float(_pow(float(base), float(exponent)))
    return sp.Pow(base, exponent)


def _exact_log(x, base=None):
    return sp.log(x) if base is None else sp.log(x, base)


def _excel(name, build, args, doc, numeric=None, *, arg_kinds=(NUMBER,), result_kind=NUMBER,
           sympy_func=None) -> FormulaFunction:
    lo, hi = _arg_count(args)
    return FormulaFunction(name=name, build=build, args=args, doc=doc, min_args=lo, max_args=hi,
                           numeric=numeric, arg_kinds=arg_kinds, result_kind=result_kind,
                           sympy_func=sympy_func, origin="excel")


#: Excel's built-in functions that thermograph formulas may use (Excel's argument order).
EXCEL_FUNCTIONS = (
    _excel("PI", lambda: sp.pi, "", "pi = 3.14159265358979 [-]", lambda: math.pi),
    _excel("SQRT", sp.sqrt, "number", "square root of number (>= 0)", _sqrt),
    _excel("EXP", sp.exp, "number", "e raised to number", math.exp, sympy_func=sp.exp),
    _excel("LN", sp.log, "number", "natural logarithm of number (> 0)", _ln, sympy_func=sp.log),
    _excel("LOG", lambda x, b=10: _exact_log(x, b), "number, [base]",
           "logarithm of number to base (default 10)", _log),
    _excel("LOG10", lambda x: _exact_log(x, 10), "number", "base-10 logarithm of number",
           lambda x: _log(x, 10.0)),
    _excel("ABS", sp.Abs, "number", "absolute value", abs, sympy_func=sp.Abs),
    _excel("SIGN", sp.sign, "number", "-1, 0 or 1 by the sign of number", _sign,
           sympy_func=sp.sign),
    _excel("INT", sp.floor, "number", "number rounded down to an integer", math.floor,
           sympy_func=sp.floor),
    _excel("MOD", sp.Mod, "number, divisor", "remainder with the sign of divisor", _mod,
           sympy_func=sp.Mod),
    # numeric forms take the arguments as a tuple: min(x) of a single number would iterate it
    _excel("MIN", sp.Min, "number1, ...", "smallest of the arguments", lambda *a: min(a), sympy_func=sp.Min),
    _excel("MAX", sp.Max, "number1, ...", "largest of the arguments", lambda *a: max(a), sympy_func=sp.Max),
    _excel("SUM", sp.Add, "number1, ...", "sum of the arguments", lambda *a: math.fsum(a)),
    _excel("PRODUCT", sp.Mul, "number1, ...", "product of the arguments", lambda *a: math.prod(a)),
    _excel("AVERAGE", lambda *a: sp.Add(*a) / len(a), "number1, ...",
           "arithmetic mean of the arguments", lambda *a: math.fsum(a) / len(a)),
    _excel("POWER", excel_power, "number, power", "number raised to power (same as ^)", _pow),
    _excel("SIN", sp.sin, "angle", "sine; angle [rad]", math.sin, sympy_func=sp.sin),
    _excel("COS", sp.cos, "angle", "cosine; angle [rad]", math.cos, sympy_func=sp.cos),
    _excel("TAN", sp.tan, "angle", "tangent; angle [rad]", math.tan, sympy_func=sp.tan),
    _excel("ASIN", sp.asin, "number", "arcsine of number in [-1, 1] -> [rad]",
           _inverse_trig(math.asin),
           sympy_func=sp.asin),
    _excel("ACOS", sp.acos, "number", "arccosine of number in [-1, 1] -> [rad]",
           _inverse_trig(math.acos),
           sympy_func=sp.acos),
    _excel("ATAN", sp.atan, "number", "arctangent -> [rad]", math.atan, sympy_func=sp.atan),
    _excel("ATAN2", lambda x, y: sp.atan2(y, x), "x_num, y_num",
           "angle of the point (x_num, y_num) -> [rad] (Excel's order: x first)", _atan2,
           sympy_func=sp.atan2),
    _excel("SINH", sp.sinh, "number", "hyperbolic sine", math.sinh, sympy_func=sp.sinh),
    _excel("COSH", sp.cosh, "number", "hyperbolic cosine", math.cosh, sympy_func=sp.cosh),
    _excel("TANH", sp.tanh, "number", "hyperbolic tangent", math.tanh, sympy_func=sp.tanh),
    _excel("RADIANS", lambda x: x * sp.pi / 180, "angle", "angle [deg] -> [rad]", math.radians),
    _excel("DEGREES", lambda x: x * 180 / sp.pi, "angle", "angle [rad] -> [deg]", math.degrees),
    _excel("IF", lambda c, a, b: sp.Piecewise((a, c), (b, True)),
           "condition, value_if_true, value_if_false",
           "value_if_true where condition holds, else value_if_false", None,
           arg_kinds=(CONDITION, NUMBER), sympy_func=sp.Piecewise),
    _excel("AND", sp.And, "condition1, ...", "TRUE when every condition holds", None,
           arg_kinds=(CONDITION,), result_kind=CONDITION, sympy_func=sp.And),
    _excel("OR", sp.Or, "condition1, ...", "TRUE when any condition holds", None,
           arg_kinds=(CONDITION,), result_kind=CONDITION, sympy_func=sp.Or),
    _excel("NOT", sp.Not, "condition", "TRUE when condition does not hold", None,
           arg_kinds=(CONDITION,), result_kind=CONDITION, sympy_func=sp.Not),
    _excel("TRUE", lambda: sp.true, "", "the condition TRUE", None, result_kind=CONDITION),
    _excel("FALSE", lambda: sp.false, "", "the condition FALSE", None, result_kind=CONDITION),
)

_UNIT = re.compile(r"\[[^\[\]]*\]")


def _numpydoc_units(fn) -> tuple[dict[str, str], str]:
    """Argument units and the result unit ("[K]") read from a numpydoc docstring."""
    doc = inspect.getdoc(fn) or ""
    units: dict[str, str] = {}
    result = ""
    section, current = None, None
    lines = doc.splitlines()
    for k, line in enumerate(lines):
        if k + 1 < len(lines) and set(lines[k + 1].strip()) == {"-"} and line.strip():
            section, current = line.strip(), None
            continue
        if set(line.strip()) == {"-"}:
            continue
        if section == "Parameters":
            if line and not line.startswith(" "):
                current = line.split(":")[0].strip()
            elif current and current not in units:
                found = _UNIT.findall(line)
                if found:
                    units[current] = found[-1]
        elif section == "Returns" and not result:
            found = _UNIT.findall(line)
            if found:
                result = found[-1]
    return units, result


def register_correlations(registry: FunctionRegistry, correlations=None) -> list[str]:
    """Register the physics correlations (``thermograph.physics.registry.CORRELATIONS``).

    Each becomes callable by its name; a call builds the compact application
    ``name(args)`` that the compiler expands into the physics function, so equations
    print in the engineer's terms and formulas round-trip. The documentation line is the
    function's summary with the units of its arguments and result from its docstring.
    Names that clash with an already registered function (an Excel built-in) are skipped.

    Parameters
    ----------
    registry
        Where to register.
    correlations
        Name -> ``Correlation`` (default: all of ``thermograph.physics.registry``).

    Returns
    -------
    list of str
        The names skipped because of a clash.
    """
    from thermograph.physics import registry as physics

    correlations = physics.CORRELATIONS if correlations is None else correlations
    skipped = []
    for name, corr in correlations.items():
        if name in registry:
            skipped.append(name)
            continue
        units, result = _numpydoc_units(corr.function)
        args = ", ".join(a if k < corr.required else f"[{a}]"
                         for k, a in enumerate(corr.arguments))
        described = ", ".join(f"{a} {units[a]}" for a in corr.arguments if a in units)
        doc = corr.summary.rstrip(".") + (f"; {described}" if described else "") + \
            (f" -> {result}" if result else "")
        registry.register(name, (lambda n: lambda *a: physics.call(n, *a))(name), args=args,
                          doc=doc)
    return skipped


#: The registry formulas use by default: Excel built-ins and thermograph's physics
#: correlations; other layers may register more.
REGISTRY = FunctionRegistry(EXCEL_FUNCTIONS)
register_correlations(REGISTRY)
