"""Excel formulas to sympy and back, parsed safely (no eval, exec or sympify of user text).

A workbook cell holds a number, an Excel formula (``=PI()*BORE^2/4``) or, in expression
columns, a bare expression (``h_mist*A_liner*(T_liner_mid - T_oil_mist)``).
:func:`parse_formula` turns any of them into a sympy expression over the names a caller
provides; :func:`free_names` lists the names a formula uses (to order parameters and find
circular definitions). The way back, a sympy expression written as a formula that parses to
the same expression and that Excel computes to the same number, is
:func:`thermograph.sheets.excel_print.to_excel`.

The grammar is Excel's, with Excel's precedence (Microsoft, "Calculation operators and
precedence in Excel"), loosest first::

    comparison  = <> < > <= >=      (one per formula part; chained comparisons are refused)
    additive    + -                 (left-associative)
    multiplicative * /              (left-associative)
    power       ^                   (left-associative: 2^3^2 = (2^3)^2 = 64)
    percent     postfix %           (50% = 0.5; binds tighter than ^: 2^50% = 2^0.5)
    negation    prefix - +          (binds tighter than ^: -2^2 = (-2)^2 = 4)
    operands    numbers (1, 0.5, .5, 1E-3, 1e+5), names, TRUE/FALSE, NAME(args), (...)

Everything else is refused with an :class:`~thermograph.errors.ExpressionError` whose
location is the caller's ``"Sheet!Cell"`` plus ``", character N"`` and whose message shows
the formula with a caret under the offending character: cell references (use a defined
name, the workbook contract), text and ``&``, arrays, Python syntax (``**``, attributes,
lambdas, comprehensions, dunder names ...).

Numbers are kept exact: a literal becomes the sympy Rational of its decimal string, whose
nearest double is exactly the double Excel reads (Excel keeps 15 significant digits; longer
literals are kept exactly here, so Excel may differ from the 16th digit on). Exact
constants stay writable as Excel literals (numerator and denominator within 2^1024, or a
terminating decimal in Excel's range); a constant power beyond that (``1.0001^1000000``)
becomes its double as a sympy Float, which is what Excel computes. Constant
sub-expressions are also evaluated in double precision as Excel does, only to report
Excel's errors where Excel would (``1/0`` is ``#DIV/0!``, ``SQRT(-1)`` and ``1E308*10``
are ``#NUM!``), IF evaluating only the branch it takes, as Excel does; an error in a
branch that a condition over names may take is reported too.

Names should map to real symbols (``sympy.Symbol(name, real=True)``), as thermograph's
quantities are: with complex symbols sympy rewrites e.g. ``ABS(EXP(x))`` as ``exp(re(x))``,
which no formula can write back. :func:`name_problem` says whether a string can be a
formula name at all (the reader can check parameter and node names with it).

Limits (exceeding one is an ExpressionError, never a RecursionError or a hang; the worst
formula within them parses in about a second), the first four checked by the tokenizer and
parser of :mod:`thermograph.sheets.formula_syntax`: ``MAX_LENGTH`` characters (Excel's),
``MAX_TOKENS`` tokens, ``MAX_NESTING`` nested parentheses and function calls
(Excel's 64 nested functions), ``MAX_DEPTH`` levels of operators,
:data:`MAX_SYMBOLIC_MINMAX_ARGS` non-constant MIN/MAX arguments per call and
:data:`MAX_SYMBOLIC_MINMAX_TOTAL` per formula (sympy's Min/Max canonicalisation is
quadratic in them: 255 symbolic arguments take 30 s).
"""

from __future__ import annotations

import difflib
import keyword
import math
import numbers
import re
from dataclasses import dataclass
from fractions import Fraction
from typing import Callable, Mapping, Union

import sympy as sp

from thermograph.errors import ExpressionError
from thermograph.sheets.functions import (CONDITION, MAX_DECIMAL_DIGITS, MAX_EXACT_BITS,
                                          NUMBER, REGISTRY, FormulaFunction, FunctionRegistry,
                                          exact_fits, excel_power, _pow)
from thermograph.sheets.formula_syntax import (IDENT, PYTHON_KEYWORDS, Call, Chain, Compare, Name, Node, Num,
                                               Prefix, clip, error_at, formula_source, is_cell_reference,
                                               syntax_tree)

#: Non-constant arguments of one MIN or MAX call, and of all MIN/MAX calls in a formula.
MAX_SYMBOLIC_MINMAX_ARGS = 8
MAX_SYMBOLIC_MINMAX_TOTAL = 32
#: Excel's smallest positive number (its "specifications and limits" give 2.2251E-308).
_EXCEL_SMALLEST = 2.2250738585072e-308


Names = Union[Mapping[str, sp.Basic], Callable[[str], Union[sp.Basic, None]], "NameTable"]



# --- names ------------------------------------------------------------------------------

class NameTable:
    """Names a formula may use, resolved case-insensitively as Excel resolves defined names.

    Parameters
    ----------
    mapping
        Canonical name -> sympy expression (usually a Symbol). Two names that differ only
        in case are ambiguous: using either is an error.

    Notes
    -----
    Build one table and pass it to many :func:`parse_formula` calls to index the
    names once.
    """

    def __init__(self, mapping: Mapping[str, sp.Basic]):
        self.mapping = mapping
        self._index: dict[str, list[str]] = {}
        for key in mapping:
            if isinstance(key, str):
                self._index.setdefault(key.lower(), []).append(key)

    def canonical(self, name: str) -> list[str]:
        """The canonical names that ``name`` matches (none, one, or several if ambiguous)."""
        return self._index.get(name.lower(), [])

    def suggestions(self, name: str, n: int = 3) -> list[str]:
        """Close matches for an unknown ``name`` (difflib, case-insensitive), those of its family first: for a
        deleted ``h_cool`` the other heat transfer coefficients (``h_coolant_min``) before ``T_coolant``, which
        shares more letters but is a temperature."""
        close = difflib.get_close_matches(name.lower(), list(self._index), n=max(n, 10), cutoff=0.6)
        family = name.lower().split("_")[0]
        close.sort(key=lambda c: c.split("_")[0] != family)  # stable: by similarity within each part
        return [self._index[c][0] for c in close[:n]]


def _as_table(names) -> NameTable | Callable:
    if isinstance(names, NameTable):
        return names
    if isinstance(names, Mapping):
        return NameTable(names)
    if callable(names):
        return names
    raise TypeError("names must be a mapping of name -> sympy expression, a NameTable or a "
                    f"callable, not {type(names).__name__}")


# --- from the syntax tree to sympy --------------------------------------------------------

class _NamesTypeError(TypeError):
    """The caller's names gave something that is not a sympy expression (a programming
    error, not the formula's fault: it is not turned into an ExpressionError)."""


class _ExcelValue:
    """An Excel error value (#DIV/0!, #NUM!) met in a constant part, raised only if used."""

    __slots__ = ("error",)

    def __init__(self, error: ExpressionError):
        self.error = error


@dataclass
class _Val:
    expr: sp.Basic
    value: object          # float, bool, None (not constant) or _ExcelValue
    kind: str              # NUMBER or CONDITION
    pos: int


_FAILED = sp.nan
_NOT_FINITE = (sp.zoo, sp.nan, sp.oo, -sp.oo, sp.I)


def _exact_number(text: str) -> sp.Rational:
    """The exact Rational of a decimal literal (after its double was found finite)."""
    f = Fraction(text)
    return sp.Integer(f.numerator) if f.denominator == 1 else sp.Rational(f.numerator,
                                                                          f.denominator)


def _float_of(expr: sp.Basic) -> float | None:
    if expr.is_Number:
        try:
            v = float(expr)
        except (TypeError, OverflowError):
            return None
        return v if math.isfinite(v) else None
    if expr is sp.pi:
        return math.pi
    return None


class _Builder:
    def __init__(self, text, location, names, functions: FunctionRegistry):
        self.text, self.location = text, location
        self.names = names
        self.functions = functions
        self.minmax_symbolic = 0
        self.checked_pieces: set = set()        # Piecewises whose branches were checked

    # errors
    def error(self, pos: int, message: str) -> ExpressionError:
        return error_at(self.text, pos, message, self.location)

    def excel_error(self, pos: int, exc: BaseException, what: str) -> _ExcelValue:
        code = "#DIV/0!" if isinstance(exc, ZeroDivisionError) else "#NUM!"
        reason = {"math domain error": "the argument is outside the function's domain",
                  "math range error": "the result exceeds Excel's largest number (about "
                                      "1.8E+308)"}.get(str(exc), str(exc)) \
            or "the result is out of range"
        return _ExcelValue(self.error(pos, f"{what}: {reason} (Excel gives {code})"))

    def constant(self, pos: int, what: str, f: Callable, *args) -> float | _ExcelValue:
        """Evaluate ``f(*args)`` on floats the way Excel would; errors become Excel values."""
        try:
            v = float(f(*args))
        except (ArithmeticError, ValueError) as exc:
            return self.excel_error(pos, exc, what)
        if not math.isfinite(v):
            return self.excel_error(pos, OverflowError("the result exceeds Excel's largest "
                                                       "number (about 1.8E+308)"), what)
        return v

    def need_number(self, v: _Val, where: str) -> None:
        if v.kind != NUMBER:
            raise self.error(v.pos, f"{where} is a condition (TRUE/FALSE), not a number: turn it "
                                    "into a number with IF(condition, value_if_true, "
                                    "value_if_false)")

    def as_condition(self, v: _Val) -> _Val:
        if v.kind == CONDITION:
            return v
        if isinstance(v.value, _ExcelValue):
            return _Val(sp.false, v.value, CONDITION, v.pos)
        cond = sp.Ne(v.expr, 0)             # Excel: any non-zero number is TRUE
        return _Val(cond, _truth(cond), CONDITION, v.pos)

    # nodes
    def build(self, node: Node) -> _Val:
        try:
            return self.dispatch(node)
        except _NamesTypeError:
            raise
        except (TypeError, ValueError, ArithmeticError, AttributeError, NotImplementedError,
                IndexError, KeyError) as exc:
            # sympy refused to build this part (e.g. comparing a complex constant): the
            # formula is at fault, so say where, instead of letting sympy's error escape
            raise self.error(node.pos, f"this part cannot be built: {type(exc).__name__}: "
                                       f"{clip(str(exc), 80)}") from None

    def dispatch(self, node: Node) -> _Val:
        if isinstance(node, Num):
            return self.number(node)
        if isinstance(node, Name):
            return self.name(node)
        if isinstance(node, Chain):
            return self.chain(node)
        if isinstance(node, Prefix):
            return self.prefix(node)
        if isinstance(node, Compare):
            return self.compare(node)
        return self.call(node)

    def number(self, node: Num) -> _Val:
        text = node.text
        shown = clip(text)
        mantissa = re.split("[eE]", text)[0]
        if len(mantissa) > MAX_DECIMAL_DIGITS:
            raise self.error(node.pos, f"the number {shown} has {len(mantissa)} digits; Excel "
                                       "keeps 15 significant digits (thermograph keeps up to "
                                       "about 300 exactly)")
        v = float(text)
        if math.isinf(v):
            raise self.error(node.pos, f"the number {shown} is larger than Excel's largest "
                                       "number (about 1.8E+308)")
        if abs(v) < _EXCEL_SMALLEST:             # zero, or below Excel's smallest number
            if any(c in "123456789" for c in mantissa):
                raise self.error(node.pos, f"the number {shown} is smaller than Excel's "
                                           "smallest positive number (about 2.2E-308)")
            return _Val(sp.Integer(0), 0.0, NUMBER, node.pos)   # 0E999999999: no 10**999999999
        exact = _exact_number(text)
        if not exact_fits(exact):
            raise self.error(node.pos, f"the number {shown} cannot be kept exactly (more than "
                                       f"{MAX_EXACT_BITS} bits in numerator or denominator)")
        return _Val(exact, v, NUMBER, node.pos)

    def name(self, node: Name) -> _Val:
        word = node.name
        upper = word.upper()
        if upper in ("TRUE", "FALSE"):
            truth = upper == "TRUE"
            return _Val(sp.true if truth else sp.false, truth, CONDITION, node.pos)
        resolved = self.resolve(node)
        if isinstance(resolved, numbers.Real) and not isinstance(resolved, bool):
            resolved = _python_number(resolved, self.location)
        if not isinstance(resolved, sp.Basic):
            raise _NamesTypeError(f"names must resolve to sympy expressions; {word!r} gave "
                                  f"{type(resolved).__name__}")
        if isinstance(resolved, sp.logic.boolalg.Boolean) and not isinstance(resolved, sp.Expr):
            return _Val(resolved, _truth(resolved), CONDITION, node.pos)
        return _Val(resolved, _float_of(resolved), NUMBER, node.pos)

    def resolve(self, node: Name) -> sp.Basic:
        word = node.name
        if isinstance(self.names, NameTable):
            found = self.names.canonical(word)
            if len(found) == 1:
                return self.names.mapping[found[0]]
            if len(found) > 1:
                raise self.error(node.pos, f"the name {word} is ambiguous: "
                                           f"{' and '.join(sorted(found))} differ only in case, "
                                           "and Excel names are case-insensitive; rename one")
            suggestions = self.names.suggestions(word)
        else:
            resolved = self.names(word)
            if resolved is not None:
                return resolved
            suggestions = []
        message = f"unknown name {word}"
        if self.functions.lookup(word) is not None:
            message += f": {self.functions.lookup(word).name} is a function, call it as " \
                       f"{self.functions.lookup(word).name}(...)"
        elif keyword.iskeyword(word.lower()):
            message += f" ({word!r} is Python, not part of an Excel formula)"
        elif suggestions:
            message += "; did you mean " + " or ".join(suggestions) + "?"
        raise self.error(node.pos, message)

    def chain(self, node: Chain) -> _Val:
        vals = [self.build(o) for o in node.operands]
        self.need_number(vals[0], f"the operand before '{node.ops[0][0]}'")
        for v, (op, _) in zip(vals[1:], node.ops):
            self.need_number(v, f"the operand after '{op}'")
        if node.level == 5:
            return self.power_chain(vals, node.ops)
        # Excel evaluates left to right in doubles: an error in the constant prefix is an
        # error whatever follows; a constant zero divisor is #DIV/0! even after a name.
        value: object = vals[0].value
        for v, (op, pos) in zip(vals[1:], node.ops):
            if isinstance(v.value, _ExcelValue):
                value = v.value if not isinstance(value, _ExcelValue) else value
                continue
            if op == "/" and (v.value == 0.0 or v.expr == 0):
                err = self.excel_error(pos, ZeroDivisionError("division by zero"), "'/'")
                value = value if isinstance(value, _ExcelValue) else err
                continue
            if isinstance(value, _ExcelValue) or value is None or v.value is None:
                value = value if isinstance(value, _ExcelValue) else None
                continue
            f = {"+": float.__add__, "-": float.__sub__, "*": float.__mul__,
                 "/": float.__truediv__}[op]
            value = self.constant(pos, f"'{op}'", f, value, v.value)
        if isinstance(value, _ExcelValue):
            return _Val(_FAILED, value, NUMBER, node.pos)
        if node.level == 3:
            terms = [vals[0].expr] + [v.expr if op == "+" else -v.expr
                                      for v, (op, _) in zip(vals[1:], node.ops)]
            expr = sp.Add(*terms)
        else:
            factors = [vals[0].expr] + [v.expr if op == "*" else sp.Pow(v.expr, -1)
                                        for v, (op, _) in zip(vals[1:], node.ops)]
            expr = sp.Mul(*factors)
        return self.finish(_Val(expr, value, NUMBER, node.pos), node.pos, "the result")

    def power_chain(self, vals: list[_Val], ops) -> _Val:
        acc = vals[0]
        for v, (_, pos) in zip(vals[1:], ops):
            acc = self.power(acc, v, pos)
        return acc

    def power(self, base: _Val, exponent: _Val, pos: int) -> _Val:
        for v in (base, exponent):
            if isinstance(v.value, _ExcelValue):
                return _Val(_FAILED, v.value, NUMBER, base.pos)
        value = None
        if base.value is not None and exponent.value is not None:
            value = self.constant(pos, "'^'", _pow, base.value, exponent.value)
            if isinstance(value, _ExcelValue):
                return _Val(_FAILED, value, NUMBER, base.pos)
        try:
            expr = excel_power(base.expr, exponent.expr)
        except (ArithmeticError, ValueError) as exc:
            return _Val(_FAILED, self.excel_error(pos, exc, "'^'"), NUMBER, base.pos)
        return self.finish(_Val(expr, value, NUMBER, base.pos), pos, "'^'")

    def prefix(self, node: Prefix) -> _Val:
        v = self.build(node.operand)
        self.need_number(v, "the operand of '-'" if node.negations else "the operand of '%'")
        if isinstance(v.value, _ExcelValue):
            return v
        expr, value = v.expr, v.value
        if node.negations % 2:
            expr = -expr
            value = -value if value is not None else None
        if node.percents:
            expr = expr * sp.Rational(1, 100 ** node.percents)
            for _ in range(min(node.percents, 400) if value is not None else 0):
                value /= 100.0                       # Excel: each % divides by 100
        return self.finish(_Val(expr, value, NUMBER, node.pos),
                           node.percent_pos if node.percents else node.pos,
                           "'%'" if node.percents else "'-'")

    def compare(self, node: Compare) -> _Val:
        left, right = self.build(node.left), self.build(node.right)
        for v, side in ((left, "left"), (right, "right")):
            if v.kind != NUMBER:
                raise self.error(v.pos if side == "right" else node.pos,
                                 f"the {side} side of '{node.op}' is a condition, not a number: "
                                 "thermograph compares numbers only (for a<b<c write "
                                 "AND(a<b, b<c))")
        for v in (left, right):
            if isinstance(v.value, _ExcelValue):
                return _Val(sp.false, v.value, CONDITION, node.pos)
        relation = {"=": sp.Eq, "<>": sp.Ne, "<": sp.Lt, ">": sp.Gt, "<=": sp.Le,
                    ">=": sp.Ge}[node.op]
        expr = relation(left.expr, right.expr)
        return _Val(expr, _truth(expr), CONDITION, node.pos)

    def call(self, node: Call) -> _Val:
        fn = self.functions.lookup(node.name)
        if fn is None and isinstance(self.names, NameTable) and self.names.canonical(node.name):
            raise self.error(node.pos, f"{node.name} is a name, not a function: Excel needs * to "
                                       f"multiply, {node.name}*(...)")
        if fn is None:
            close = difflib.get_close_matches(node.name.upper(),
                                              [n.upper() for n in self.functions.names()],
                                              n=3, cutoff=0.6)
            canon = {n.upper(): n for n in self.functions.names()}
            hint = ("; did you mean " + " or ".join(canon[c] for c in close) + "?") if close \
                else " (see the documented list of functions)"
            raise self.error(node.pos, f"unknown function {node.name}{hint}")
        n = len(node.args)
        if not fn.min_args <= n <= fn.max_args:
            raise self.error(node.pos, f"{fn.name} takes {fn.arity_text()} ({fn.signature()}), "
                                       f"found {n}")
        if fn.sympy_func is sp.Piecewise:
            return self.if_call(fn, node)
        vals = []
        for k, arg in enumerate(node.args):
            v = self.build(arg)
            if fn.arg_kind(k) == CONDITION:
                v = self.as_condition(v)
            else:
                self.need_number(v, f"the {_ordinal(k)} argument of {fn.name}")
            vals.append(v)
        for v in vals:
            if isinstance(v.value, _ExcelValue):
                return _Val(_FAILED if fn.result_kind == NUMBER else sp.false, v.value,
                            fn.result_kind, node.pos)
        if fn.sympy_func in (sp.Min, sp.Max):
            self.count_minmax(fn, vals, node.pos)
        what = f"{fn.name}({', '.join(_show(v) for v in vals)})"
        value = None
        if fn.numeric is not None and all(v.value is not None for v in vals):
            value = self.constant(node.pos, what, fn.numeric, *[v.value for v in vals])
            if isinstance(value, _ExcelValue):
                return _Val(_FAILED, value, fn.result_kind, node.pos)
        try:
            expr = fn.build(*[v.expr for v in vals])
        except (ArithmeticError, ValueError) as exc:
            return _Val(_FAILED, self.excel_error(node.pos, exc, what), fn.result_kind, node.pos)
        except ExpressionError as exc:
            raise self.error(node.pos, f"{what}: {exc.message}") from None
        except Exception as exc:                     # a registered correlation failed
            raise self.error(node.pos, f"{what} failed: {type(exc).__name__}: {exc}") from None
        if not isinstance(expr, sp.Basic):
            raise self.error(node.pos, f"{fn.name} returned {type(expr).__name__}, not a sympy "
                                       "expression (a bug in its registration)")
        if fn.result_kind == CONDITION:
            return _Val(expr, _truth(expr), CONDITION, node.pos)
        return self.finish(_Val(expr, value, NUMBER, node.pos), node.pos, what)

    def if_call(self, fn: FormulaFunction, node: Call) -> _Val:
        cond = self.as_condition(self.build(node.args[0]))
        branches = [self.build(node.args[1]), self.build(node.args[2])]
        # IF gives a number, or a condition when both branches are conditions (as in Excel)
        kind = CONDITION if all(v.kind == CONDITION for v in branches) else NUMBER
        if kind == NUMBER:
            for k, v in enumerate(branches, start=1):
                self.need_number(v, f"the {_ordinal(k)} argument of IF")
        failed = _FAILED if kind == NUMBER else sp.false
        if isinstance(cond.value, _ExcelValue):
            return _Val(failed, cond.value, kind, node.pos)
        if cond.value is True or cond.value is False:   # Excel evaluates only that branch
            chosen = branches[0] if cond.value else branches[1]
            return _Val(chosen.expr, chosen.value, kind, node.pos)
        for v in branches:
            if isinstance(v.value, _ExcelValue):     # the branch may be taken: report it now
                return _Val(failed, v.value, kind, node.pos)
        if kind == CONDITION:
            expr = sp.ITE(cond.expr, branches[0].expr, branches[1].expr)
            return _Val(expr, _truth(expr), CONDITION, node.pos)
        # Nested IFs stay nested Piecewises: merging them costs sympy O(n^2) per level.
        expr = sp.Piecewise((branches[0].expr, cond.expr), (branches[1].expr, True))
        # sympy may decide the IF itself (equal branches, a condition true by assumptions):
        # then the value is that branch's, constant or not
        value = next((b.value for b in branches if expr == b.expr), None)
        return self.finish(_Val(expr, value, NUMBER, node.pos), node.pos, "IF")

    def count_minmax(self, fn: FormulaFunction, vals: list[_Val], pos: int) -> None:
        # sympy flattens MAX(a, MAX(b, c)) into one Max, so count the flattened arguments
        symbolic = sum(len(v.expr.args) if v.expr.func is fn.sympy_func else 1
                       for v in vals if v.value is None)
        self.minmax_symbolic += symbolic
        if symbolic > MAX_SYMBOLIC_MINMAX_ARGS:
            raise self.error(pos, f"{fn.name} has {symbolic} arguments that are not constants; "
                                  f"thermograph allows {MAX_SYMBOLIC_MINMAX_ARGS} (sympy's "
                                  "Min/Max get slow with more): split it into parameters")
        if self.minmax_symbolic > MAX_SYMBOLIC_MINMAX_TOTAL:
            raise self.error(pos, f"more than {MAX_SYMBOLIC_MINMAX_TOTAL} non-constant MIN/MAX "
                                  "arguments in one formula; split it into several parameters")

    def finish(self, v: _Val, pos: int, what: str) -> _Val:
        """Check a result: constants that sympy made infinite or complex are Excel errors, and
        exact constants stay within :data:`MAX_EXACT_BITS` (a constant value beyond it becomes
        Excel's double)."""
        expr = _canonical(v.expr)
        if expr is not v.expr:
            v = _Val(expr, v.value, v.kind, v.pos)
        if expr.is_Rational and not exact_fits(expr) and isinstance(v.value, float):
            v = _Val(sp.Float(v.value), v.value, NUMBER, v.pos)
            expr = v.expr
        if isinstance(expr, sp.Piecewise) or (v.value is None and expr.has(sp.Piecewise)):
            # sympy moves functions into Piecewise branches (SQRT(IF(c, a, b)) becomes
            # IF(c, SQRT(a), SQRT(b))): a constant branch that is not real is an error of
            # this formula, as the branch may be taken.
            for piece in expr.atoms(sp.Piecewise) - self.checked_pieces:
                self.checked_pieces.add(piece)
                for branch, _ in piece.args:
                    if branch.is_number and (branch.has(*_NOT_FINITE)
                                             or branch.is_extended_real is False):
                        err = self.error(pos, f"{what} can take a value that is not a finite "
                                              f"real number ({_short(branch)})")
                        return _Val(_FAILED, _ExcelValue(err), NUMBER, v.pos)
        for c in _coefficients(expr):
            if not exact_fits(c):
                raise self.error(pos, f"an exact constant in {what} needs more than "
                                      f"{MAX_EXACT_BITS} bits in its numerator or denominator; "
                                      "simplify the formula or split it into parameters")
        if expr.has(*_NOT_FINITE):
            if expr.is_Number or v.value is not None:
                message = f"{what} is infinite or not a real number in exact arithmetic " \
                          "(Excel gives #NUM! or #DIV/0!, or a huge rounded value)"
            else:   # SQRT(-x^2) is I*ABS(x) for real x: Excel gives #NUM!
                message = f"{what} is not a real number ({_short(expr)}; Excel gives #NUM!)"
            return _Val(_FAILED, _ExcelValue(self.error(pos, message)), NUMBER, v.pos)
        return v


def _canonical(expr: sp.Basic) -> sp.Basic:
    """``expr`` with its top two levels rebuilt, as parsing its Excel text rebuilds them.

    sympy's automatic evaluation does not always reach a fixed point: x*ABS(x)^3 leaves a
    Mul inside a Mul for real x, ABS(ABS(2*x)) gives 2*Abs(Abs(x)), ABS(-ABS(x)) gives
    Abs(Abs(x)). Rebuilding the node and its children gives the tree that the round trip
    through to_excel gives (all found by the fuzz tests).
    """
    if not expr.args:
        return expr
    expr = expr.func(*(a.func(*a.args) if a.args else a for a in expr.args))
    if not expr.args:
        return expr
    for _ in range(2):
        if expr.is_Mul and any(a.is_Mul for a in expr.args):
            expr = sp.Mul(*expr.args)
        elif expr.is_Add and any(a.is_Add for a in expr.args):
            expr = sp.Add(*expr.args)
        else:
            break
    return expr


def _rebuilt(expr: sp.Basic) -> sp.Basic:
    """``expr`` rebuilt bottom-up until sympy's evaluation reaches a fixed point.

    This is the tree that parsing ``to_excel(expr)`` builds: sympy can leave non-canonical
    pieces deep inside (ABS(IF(x+1<2^0.5, 0, 1)) keeps -(1 - sqrt(2)) in a condition),
    which one more construction evaluates. Depth is bounded by ``formula_syntax.MAX_DEPTH``.
    """
    for _ in range(3):
        memo: dict = {}

        def rebuild(e):
            if not e.args:
                return e
            if e not in memo:
                memo[e] = e.func(*[rebuild(a) for a in e.args])
            return memo[e]

        new = rebuild(expr)
        if new == expr:
            return new
        expr = new
    return expr


def _short(expr: sp.Basic) -> str:
    try:
        text = str(expr)
    except ValueError:          # Python refuses to print integers of more than 4300 digits
        return "(thousands of digits)"
    return text if len(text) <= 40 else text[:37] + "..."


def _coefficients(expr: sp.Basic):
    """The Rational constants at the top of ``expr`` (itself, or in its terms and factors)."""
    if expr.is_Rational:
        yield expr
    elif expr.is_Add or expr.is_Mul:
        for a in expr.args:
            if a.is_Rational:
                yield a
            elif a.is_Mul and a.args[0].is_Rational:
                yield a.args[0]


def _truth(expr: sp.Basic):
    if expr is sp.true:
        return True
    if expr is sp.false:
        return False
    return None


def _ordinal(k: int) -> str:
    return {0: "first", 1: "second", 2: "third"}.get(k, f"{k + 1}th")


def _show(v: _Val) -> str:
    if isinstance(v.value, float):
        return f"{v.value:.15g}"
    if isinstance(v.value, bool):
        return "TRUE" if v.value else "FALSE"
    return "..."


# --- public API -------------------------------------------------------------------------

def parse_formula(text, *, names: Names, functions: FunctionRegistry = REGISTRY,
                  location: str | None = None) -> sp.Expr:
    """Parse a cell's content into a sympy expression.

    Parameters
    ----------
    text
        The cell's content: a number (int or float), a formula starting with ``=``
        (``"=PI()*BORE^2/4"``), or a bare expression without ``=`` (expression columns).
    names
        Resolves the names the formula uses: a mapping of canonical name -> sympy
        expression (matched case-insensitively, like Excel's defined names), a
        :class:`NameTable` built from one, or a callable ``name -> expression or None``.
    functions
        The callable functions (default: Excel built-ins and registered correlations).
    location
        Where the text comes from, e.g. ``"Parameters!C7"``; errors append
        ``", character N"``.

    Returns
    -------
    sympy.Expr
        Exact where Excel's arithmetic is exact; numbers as sympy Rationals.

    Raises
    ------
    ExpressionError
        For anything that is not a valid formula of thermograph's Excel subset, an unknown
        or ambiguous name, a wrong number of arguments, or a constant that Excel would turn
        into an error (#DIV/0!, #NUM!). The message shows the formula with a caret under
        the offending character and says what was expected.
    """
    if isinstance(text, bool) or not isinstance(text, (str, numbers.Real)):
        found = "TRUE/FALSE" if isinstance(text, bool) else \
            "an empty cell" if text is None else f"a {type(text).__name__}"
        raise ExpressionError(f"expected a number or a formula, found {found}", location)
    if not isinstance(text, str):
        return _python_number(text, location)
    tree = syntax_tree(text, location, functions)
    builder = _Builder(text, location, _as_table(names), functions)
    try:
        result = builder.build(tree)
    except RecursionError:
        raise error_at(text, 0, "the formula is nested too deeply", location) from None
    if result.kind != NUMBER:
        raise error_at(text, result.pos, "the formula gives TRUE or FALSE (a condition), expected "
                                         "a number: use IF(condition, value_if_true, "
                                         "value_if_false)", location)
    if isinstance(result.value, _ExcelValue):
        raise result.value.error
    if result.expr.has(*_NOT_FINITE):
        raise error_at(text, formula_source(text)[1], "the formula's value is not a finite real number",
                       location)
    return _rebuilt(result.expr)


def _python_number(x: numbers.Real, location: str | None) -> sp.Expr:
    """A number cell: ints exactly, floats as the shortest decimal that reads back as them,
    with the same range checks as a literal in a formula."""
    if isinstance(x, numbers.Rational) and not isinstance(x, numbers.Integral):
        r = sp.Rational(int(x.numerator), int(x.denominator))
        if not exact_fits(r):
            raise ExpressionError(f"the number {clip(str(x))} cannot be kept exactly (more "
                                  f"than {MAX_EXACT_BITS} bits)", location)
        return r
    if isinstance(x, numbers.Integral):
        if abs(int(x)).bit_length() > MAX_EXACT_BITS:
            raise ExpressionError("the number in the cell is larger than Excel's largest number "
                                  "(about 1.8E+308)", location)
        text = str(int(x))
    else:
        v = float(x)
        if not math.isfinite(v):
            raise ExpressionError(f"expected a finite number, found {v}", location)
        text = repr(v)
    try:
        return _Builder(text, None, {}, REGISTRY).number(Num(0, 1, text)).expr
    except ExpressionError as exc:
        raise ExpressionError(exc.message.split("\n")[0], location) from None


def name_problem(name: str) -> str | None:
    """Why ``name`` cannot be a name in a formula, or None if it can.

    A name is ASCII letters, digits and underscores, starting with a letter or '_', with
    no '__', not a cell reference (A1, XFD1048576, R1C1), not TRUE or FALSE and not a
    Python keyword. The workbook reader can check parameter and node names with it.
    """
    if not isinstance(name, str) or not IDENT.fullmatch(name):
        return "names are ASCII letters, digits and underscores, starting with a letter or '_'"
    if "__" in name:
        return "names may not contain '__'"
    if is_cell_reference(name):
        return f"{clip(name)} is a cell reference in Excel"
    if name.upper() in ("TRUE", "FALSE"):
        return f"{name} is Excel's condition {name.upper()}"
    if name in PYTHON_KEYWORDS:
        return f"{name!r} is a Python keyword"
    return None


def free_names(text, *, names: Mapping[str, sp.Basic] | NameTable | None = None,
               location: str | None = None) -> tuple[str, ...]:
    """The names a formula uses, in order of first appearance, each once.

    Only the syntax is checked (functions and argument counts are checked by
    :func:`parse_formula`). Names in both branches of an IF are listed.

    Parameters
    ----------
    text
        Cell content, as for :func:`parse_formula`; a number uses no names.
    names
        If given, each name is returned in its canonical spelling, and unknown or
        ambiguous names raise; otherwise names are returned as written (first spelling,
        repeated spellings in another case dropped).
    location
        As for :func:`parse_formula`.

    Returns
    -------
    tuple of str
    """
    if not isinstance(text, str):
        return ()
    tree = syntax_tree(text, location, REGISTRY)
    found: dict[str, str] = {}
    stack = [tree]
    nodes = []
    while stack:
        node = stack.pop()
        if isinstance(node, Name):
            nodes.append(node)
        elif isinstance(node, Chain):
            stack.extend(reversed(node.operands))
        elif isinstance(node, Prefix):
            stack.append(node.operand)
        elif isinstance(node, Compare):
            stack.extend((node.right, node.left))
        elif isinstance(node, Call):
            stack.extend(reversed(node.args))
    table = _as_table(names) if names is not None else None
    builder = _Builder(text, location, table, REGISTRY) if table is not None else None
    for node in nodes:
        if node.name.upper() in ("TRUE", "FALSE"):
            continue
        if builder is not None:
            builder.resolve(node)
            key = table.canonical(node.name)[0] if isinstance(table, NameTable) else node.name
            found.setdefault(key.lower(), key)
        else:
            found.setdefault(node.name.lower(), node.name)
    return tuple(found.values())
