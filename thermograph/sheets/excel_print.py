"""sympy expressions back to Excel formulas that parse to the same tree and compute the same number.

:func:`to_excel` is the inverse of :func:`~thermograph.sheets.formula.parse_formula` for the
expressions it produces: numbers are written as exact decimals or quotients, function calls by
their registered names, Piecewise as nested IFs, and leading negations are parenthesised where
Excel's tight unary minus would change the meaning. The workbook writer uses it for the
expressions thermograph generates; formula text read from a workbook is written back as read.
"""

from __future__ import annotations

import sympy as sp

from thermograph.errors import ExpressionError
from thermograph.sheets.formula import _NOT_FINITE, _exact_number, _short, name_problem
from thermograph.sheets.functions import (MAX_DECIMAL_DIGITS, MAX_EXACT_BITS, REGISTRY,
                                          FunctionRegistry, decimal_digits, exact_fits)

_ADD, _MUL, _POW, _ATOM = 3, 4, 5, 9
_RELATIONS = {sp.Eq: "=", sp.Ne: "<>", sp.StrictLessThan: "<", sp.StrictGreaterThan: ">",
              sp.LessThan: "<=", sp.GreaterThan: ">="}


def to_excel(expr: sp.Basic, *, functions: FunctionRegistry = REGISTRY) -> str:
    """Write a sympy expression as an Excel formula (with the leading ``=``).

    ``parse_formula(to_excel(e), names=...)`` gives back ``e`` (the same sympy tree) for
    expressions that :func:`parse_formula` produces, and Excel computes the same number.
    One known exception: sympy may rewrite the conditions of nested IFs into exact
    constants no Excel literal can hold (``LN(2.001)<x%`` inside two IFs becomes
    ``x > log((2001/1000)^100)``); then this raises. A workbook writer should write back
    the formula text it read, and use this for expressions it generated.
    Rationals are written as exact decimals (``0.0035``) or quotients (``1/3``); sympy
    Floats as the shortest decimal of their double (they come back as Rationals of equal
    value). Leading negations are parenthesised where Excel's tight unary minus would
    change the meaning (``-(x^2)``, not ``-x^2``).

    Parameters
    ----------
    expr
        A sympy expression over symbols whose names are valid formula names.
    functions
        Registry used to write function calls by their registered names.

    Returns
    -------
    str

    Raises
    ------
    ExpressionError
        If ``expr`` holds something a formula cannot express (a symbol name that is not a
        valid name, an unregistered function, a Piecewise without an otherwise value,
        complex or infinite numbers).
    """
    return "=" + _Printer(functions).text(expr)


def _format_decimal(m: int, e: int) -> str:
    """``m * 10**e`` (m > 0) as an Excel number literal."""
    digits = str(m)
    lead = len(digits) - 1 + e                       # exponent of the leading digit
    mantissa = digits[0] + ("." + digits[1:] if len(digits) > 1 else "")
    scientific = f"{mantissa}E{'+' if lead >= 0 else '-'}{abs(lead):02d}"
    if e >= 0:
        positional = digits + "0" * e if e <= len(scientific) else scientific
    else:
        point = len(digits) + e
        positional = digits[:point] + "." + digits[point:] if point > 0 else \
            "0." + "0" * (-point) + digits
    return positional if len(positional) <= len(scientific) else scientific


def _format_rational(r: sp.Rational) -> tuple[str, int]:
    """An exact literal for a non-negative Rational and its precedence level."""
    dec = decimal_digits(r)
    if dec is not None:
        m, e = dec
        if m == 0:
            return "0", _ATOM
        text = _format_decimal(m, e)
        digits = len(str(m))
        if digits <= 15 or (digits <= MAX_DECIMAL_DIGITS and (
                len(text) <= len(str(r.p)) + len(str(r.q)) + 1
                or int(r.q).bit_length() > MAX_EXACT_BITS)):
            return text, _ATOM
    if r.q == 1:
        return _format_integer(int(r.p)), _ATOM
    return f"{_format_integer(int(r.p))}/{_format_integer(int(r.q))}", _MUL


def _format_integer(n: int) -> str:
    if n == 0:
        return "0"
    if n.bit_length() > MAX_EXACT_BITS:
        raise ExpressionError(f"cannot write a {n.bit_length()}-bit integer as an Excel number "
                              "(Excel's numbers end at about 1.8E+308)")
    m, e = n, 0
    while m % 10 == 0:
        m //= 10
        e += 1
    return _format_decimal(m, e)


class _Printer:
    def __init__(self, functions: FunctionRegistry):
        self.functions = functions

    def fail(self, what: str) -> ExpressionError:
        return ExpressionError(f"cannot write {what} as an Excel formula")

    def text(self, e: sp.Basic) -> str:
        return self.p(e)[0]

    def wrap(self, e: sp.Basic, above: int) -> str:
        s, level = self.p(e)
        return s if level > above else f"({s})"

    def p(self, e: sp.Basic) -> tuple[str, int]:
        if e in _NOT_FINITE:
            raise self.fail(f"the number {e} (not a finite real number)")
        if e.is_Number:
            return self.number(e)
        if e is sp.pi:
            return "PI()", _ATOM
        if e is sp.E:
            return "EXP(1)", _ATOM
        if e is sp.true or e is sp.false:
            return ("TRUE" if e is sp.true else "FALSE"), _ATOM
        if e.is_Symbol:
            return self.symbol(e), _ATOM
        if e.is_Add:
            return self.add(e)
        if e.is_Mul:
            return self.mul(e)
        if e.is_Pow:
            return self.power(e)
        if isinstance(e, sp.Piecewise):
            return self.piecewise(e), _ATOM
        if isinstance(e, sp.ITE):
            return f"IF({','.join(self.text(a) for a in e.args)})", _ATOM
        if isinstance(e, sp.core.relational.Relational) and type(e) in _RELATIONS:
            return (f"{self.wrap(e.lhs, 1)}{_RELATIONS[type(e)]}{self.wrap(e.rhs, 1)}", 1)
        if isinstance(e, sp.log) and len(e.args) == 1:
            return f"LN({self.text(e.args[0])})", _ATOM
        if isinstance(e, sp.core.function.Application):
            fn = self.functions.for_sympy(e)
            if fn is None and isinstance(e, (sp.re, sp.im, sp.arg, sp.conjugate)):
                raise self.fail(f"{type(e).__name__}(...) (sympy adds it for complex symbols, "
                                "e.g. ABS(EXP(x)) = EXP(re(x)): give formulas real symbols, "
                                "sympy.Symbol(name, real=True))")
            if fn is None:
                raise self.fail(f"the function {type(e).__name__} (not a registered function)")
            args = e.args if fn.sympy_func is not sp.atan2 else e.args[::-1]
            return f"{fn.name}({','.join(self.text(a) for a in args)})", _ATOM
        raise self.fail(f"{e} ({type(e).__name__})")

    def number(self, e: sp.Number) -> tuple[str, int]:
        if e.is_Rational:
            r = e
        elif e.is_Float and e.is_finite:
            r = _exact_number(repr(float(e))) if e._prec <= 53 else sp.Rational(e)
        else:
            raise self.fail(f"the number {e} (not a finite real number)")
        if r < 0:
            return "-" + self.number(-r)[0], _ADD
        if not exact_fits(r):
            raise self.fail(f"the number {_short(r)} (outside Excel's range 2.2251E-308 to "
                            "1.8E+308, or too many digits to write exactly)")
        return _format_rational(r)

    def symbol(self, e: sp.Symbol) -> str:
        problem = name_problem(e.name)
        if problem:
            raise self.fail(f"the symbol {e.name!r} ({problem})")
        return e.name

    def add(self, e: sp.Add) -> tuple[str, int]:
        terms = list(e.args)
        positive = [t for t in terms if not _negative(t)]
        negative = [t for t in terms if _negative(t)]
        if positive:
            parts = [self.p(positive[0])[0]]
            rest = positive[1:] + negative
        else:
            parts = [self.p(negative[0])[0]]         # a leading '-' written by mul()/number()
            rest = negative[1:]
        for t in rest:
            if _negative(t):
                parts.append("-" + self.wrap(-t, _ADD))
            else:
                parts.append("+" + self.wrap(t, _ADD))
        return "".join(parts), _ADD

    def mul(self, e: sp.Expr) -> tuple[str, int]:
        coeff, factors = e.as_coeff_mul()
        sign = "-" if coeff < 0 else ""
        coeff = -coeff if sign else coeff
        numer, denom = [], []
        for f in factors:
            if f.is_Pow and f.exp.is_Rational and f.exp < 0:
                denom.append(f.base if f.exp == -1 else sp.Pow(f.base, -f.exp))
            else:
                numer.append(f)
        numer, denom = self.fold_log(numer, denom)
        top: list[tuple[str, int]] = []          # numerator items with their levels
        bottom: list[str] = []
        if coeff != 1:
            if coeff.is_Rational and coeff.q != 1 and (decimal_digits(coeff) is None
                                                       or coeff.q <= 16):
                # x/3 and PI()*D^2/4 read better than 0.25*...; 0.0035*x better than 7*x/2000
                if coeff.p != 1:
                    top.append((_format_integer(int(coeff.p)), _ATOM))
                bottom.append(_format_integer(int(coeff.q)))
            else:
                top.append(self.p(coeff))
        for f in numer:
            if isinstance(f, str):
                top.append((f, _ATOM))
            else:
                text, level = self.p(f)
                top.append((text, level) if level > _MUL else (f"({text})", 0))
        for f in denom:
            bottom.append(self.wrap(f, _MUL))
        if sign and top and top[0][1] == 0:
            # -(a+b)*c would parse as (-a-b)*c, which sympy keeps apart from -1*(a+b)*c
            top.insert(0, ("1", _ATOM))
        elif sign and top and top[0][1] <= _POW:
            # Excel's '-' takes the next operand only: -x^2 would be (-x)^2
            top[0] = (f"({top[0][0]})", _ATOM)
        if not top:
            top = [("1", _ATOM)]
        if len(top) == 1 and not bottom:
            text, level = top[0]
            return (sign + text, _ADD) if sign else (text, level)
        # a/b/c, not a/(b*c): the parser then builds the same flat Mul, whereas (2*(x+1))
        # would be distributed by sympy into (2*x+2)
        text = "*".join(t for t, _ in top) + "".join("/" + d for d in bottom)
        return (sign + text, _ADD) if sign else (text, _MUL)

    def power(self, e: sp.Pow) -> tuple[str, int]:
        base, exp = e.args
        if exp == sp.Rational(1, 2):
            return f"SQRT({self.text(base)})", _ATOM
        if exp.is_Rational and exp < 0:
            return self.mul(e)                       # 1/x^2, 1/SQRT(x)
        # '^' is left-associative in Excel, so a power as base needs no parentheses
        left, level = self.p(base)
        if not (level > _POW or (level == _POW and base.is_Pow)):
            left = f"({left})"
        return f"{left}^{self.wrap(exp, _POW)}", _POW

    def fold_log(self, numer: list, denom: list) -> tuple[list, list]:
        """``log(x)/log(b)`` (b a number) is written LOG10(x) or LOG(x,b), as it was parsed."""
        for d in denom:
            if not (isinstance(d, sp.log) and len(d.args) == 1 and d.args[0].is_Number):
                continue
            for k, f in enumerate(numer):
                if isinstance(f, sp.log) and len(f.args) == 1:
                    b, arg = d.args[0], self.text(f.args[0])
                    call = f"LOG10({arg})" if b == 10 else f"LOG({arg},{self.text(b)})"
                    rest = list(denom)
                    rest.remove(d)
                    return numer[:k] + [call] + numer[k + 1:], rest
        return numer, denom

    def piecewise(self, e: sp.Piecewise) -> str:
        pieces = list(e.args)
        if pieces[-1][1] is not sp.true:
            raise self.fail(f"{e} (a Piecewise needs an otherwise value, (expr, True))")
        text = self.text(pieces[-1][0])
        for value, cond in reversed(pieces[:-1]):
            text = f"IF({self.text(cond)},{self.text(value)},{text})"
        return text


def _negative(t: sp.Basic) -> bool:
    if t.is_Number:
        return t < 0
    if t.is_Mul:
        c = t.as_coeff_mul()[0]
        return c.is_Number and c < 0
    return False

