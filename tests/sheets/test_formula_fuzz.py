"""Fuzz tests of the formula parser (issue 9, point 3).

Properties:
- whatever the text, parse_formula returns a sympy expression or raises ExpressionError,
  and nothing else escapes (no RecursionError, ValueError, sympy errors ...);
- every call finishes quickly (hypothesis deadline);
- formulas generated from Excel's grammar evaluate to the value an independent
  double-precision evaluator with Excel's precedence gives (the oracle below), and survive
  the round trip through to_excel structurally.

The example counts are bounded so that the whole file runs in a few seconds, and the
examples are derandomized so that CI is reproducible; set THERMOGRAPH_FUZZ_EXAMPLES (say
5000) and THERMOGRAPH_FUZZ_RANDOM=1 to search harder locally.
"""

from __future__ import annotations

import math
import os
from datetime import timedelta

import pytest
import sympy as sp
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

from thermograph.errors import ExpressionError
from thermograph.sheets import free_names, parse_formula, to_excel
from thermograph.sheets.functions import exact_fits

EXAMPLES = int(os.environ.get("THERMOGRAPH_FUZZ_EXAMPLES", "150"))
DERANDOMIZE = not os.environ.get("THERMOGRAPH_FUZZ_RANDOM")
FUZZ = settings(max_examples=EXAMPLES, deadline=timedelta(seconds=2), derandomize=DERANDOMIZE,
                suppress_health_check=[HealthCheck.too_slow])

# Real symbols, as thermograph's quantities are (complex ones make sympy write ABS(EXP(x))
# as EXP(re(x)), which no formula can say).
X, Y, Z = sp.symbols("x y z", real=True)
BORE = sp.Symbol("BORE", real=True)
NAMES = {"x": X, "y": Y, "z": Z, "BORE": BORE}


def _parse_or_expression_error(text):
    try:
        result = parse_formula(text, names=NAMES, location="Fuzz!A1")
    except ExpressionError as exc:
        assert exc.location.startswith("Fuzz!A1")
        # the parser's safety net for sympy refusing to build something: it keeps users from
        # tracebacks, but each case found here is a gap to close with a proper message
        assert "cannot be built" not in exc.message, exc.message
        return None
    assert isinstance(result, sp.Expr)
    return result


# --- random text and token soups: only ExpressionError may escape -----------------------

FORMULA_CHARS = "0123456789.eE+-*/^%=<>(),:;!$&'\"[]{}@#`\\_ xyzBORE\tSQRTIFPLNMAXabc\n_.~|?"


@FUZZ
@given(st.text(alphabet=FORMULA_CHARS, max_size=120))
def test_random_formula_characters(text):
    _parse_or_expression_error(text)
    _parse_or_expression_error("=" + text)


@FUZZ
@given(st.text(max_size=60))
def test_random_unicode(text):
    _parse_or_expression_error(text)


TOKENS = [
    "1", "0", "2.5", ".5", "1E-3", "1e+308", "9E307", "1E-400", "0.000001", "123456789012345678",
    "0E999999999", "1E-999999999", "0.00000000000000000000000000000000001E40",
    "x", "y", "BORE", "bore", "unknown", "A1", "$B$3", "Sheet1!A1", "TRUE", "FALSE", "pi",
    "+", "-", "*", "/", "^", "%", "=", "<>", "<", ">", "<=", ">=", "**", "==", "&", ",", ";",
    "(", ")", ")", "(", " ", "PI()", "SQRT(", "EXP(", "LN(", "LOG(", "LOG10(", "ABS(",
    "MIN(", "MAX(", "IF(", "AND(", "OR(", "NOT(", "POWER(", "SIN(", "ATAN2(", "SUM(",
    "MOD(", "INT(", "RADIANS(", "__import__", "'os'", ".__class__", "lambda", ":", "[", "]",
    "for", "in", "\"text\"", "`", "#DIV/0!", "{1,2}", "@", "0^0", "-1^0.5", "1/0",
]


@FUZZ
@given(st.lists(st.sampled_from(TOKENS), max_size=40))
def test_token_soup(tokens):
    _parse_or_expression_error("=" + "".join(tokens))


@FUZZ
@given(st.lists(st.sampled_from(TOKENS), max_size=40))
def test_free_names_token_soup(tokens):
    text = "=" + "".join(tokens)
    try:
        found = free_names(text)
    except ExpressionError:
        return
    # each name is an identifier written in the formula (as typed; functions such as SQRT are not names)
    assert all(isinstance(n, str) and n.isidentifier() and n in text for n in found), found


@settings(max_examples=max(EXAMPLES // 5, 10), deadline=timedelta(seconds=3),
          derandomize=DERANDOMIZE)
@given(st.sampled_from(["(", "-", "EXP(", "x^", "MAX(x,", "IF(x>0,1,", "1+", "%"]),
       st.integers(min_value=1, max_value=4500))
def test_long_repetitions_are_bounded(piece, count):
    # Beyond the nesting, depth, token and length limits the parser must refuse, not recurse.
    text = "=" + piece * count + "1" if piece != "%" else "=1" + "%" * count
    _parse_or_expression_error(text)


# --- formulas from Excel's grammar against an independent evaluator --------------------

class _Fragile(Exception):
    """The double-precision value is too close to a cancellation to compare with exact sympy."""


class _ExcelError(Exception):
    pass


def _near(a, b, scale):
    return abs(a - b) <= 1e-9 * max(1.0, scale)


def _check(v, *operands):
    if math.isinf(v) or math.isnan(v):
        raise _ExcelError
    scale = max([abs(o) for o in operands] + [1.0])
    if v != 0 and abs(v) < 1e-9 * scale:
        raise _Fragile                      # cancellation: exact and double may disagree
    if v == 0 and operands and all(o != 0 for o in operands):
        raise _Fragile                      # underflow or exact cancellation in doubles only:
        # EXP(0-EXP(7)) is 0 in Excel but positive exactly, so a comparison can differ
    return v


def _pow(a, b):
    if a == 0 and b <= 0 or a < 0 and not float(b).is_integer():
        raise _ExcelError
    try:
        return _check(math.pow(a, b), a, b)
    except OverflowError:
        raise _ExcelError from None


# Excel's precedence, loosest first (Microsoft, "Calculation operators and precedence in
# Excel"): comparison < +- < */ < ^ < % < negation; all binary operators left-associative.
_PREC = {"+": 3, "-": 3, "*": 4, "/": 4, "^": 5}


@st.composite
def _excel_tree(draw, depth=0):
    """A random expression tree: ('num', text) | ('name', n) | ('neg', t) | ('pct', t) |
    ('bin', op, a, b) | ('call', NAME, args) | ('if', (cmp, a, b), t, f)."""
    leaf = depth >= 4 or draw(st.integers(0, 3)) == 0
    if leaf:
        if draw(st.booleans()) and draw(st.booleans()):
            return ("name", draw(st.sampled_from(["x", "y", "z", "BORE", "bore"])))
        return ("num", draw(st.sampled_from(["0", "1", "2", "3", "7", "0.5", "2.5", "1E-3",
                                             ".25", "1.5E+2", "10"])))
    kind = draw(st.sampled_from(["bin", "bin", "bin", "neg", "pct", "call", "if"]))
    sub = _excel_tree(depth + 1)
    if kind == "neg":
        return ("neg", draw(sub))
    if kind == "pct":
        return ("pct", draw(sub))
    if kind == "bin":
        op = draw(st.sampled_from(["+", "-", "*", "/", "^"]))
        right = draw(sub)
        if op == "/":       # divide by a literal power of two: exact in doubles too
            right = ("num", draw(st.sampled_from(["2", "4", "0.5"])))
        if op == "^":       # exponents that keep values real and moderate
            right = ("num", draw(st.sampled_from(["1", "2", "3", "0.5"])))
        return ("bin", op, draw(sub), right)
    if kind == "call":
        name = draw(st.sampled_from(["SQRT", "EXP", "ABS", "MIN", "MAX", "SIN", "COS", "SUM",
                                     "ATAN", "POWER", "LN"]))
        n = {"MIN": 3, "MAX": 2, "SUM": 3, "POWER": 2}.get(name, 1)
        args = [draw(sub) for _ in range(n)]
        if name == "POWER":
            args[1] = ("num", draw(st.sampled_from(["2", "3"])))
        return ("call", name, args)
    cmp = draw(st.sampled_from(["<", ">", "=", "<>", "<=", ">="]))
    return ("if", (cmp, draw(sub), draw(sub)), draw(sub), draw(sub))


def _text(t, parent_prec=0, right=False):
    """Excel text for tree ``t``, parenthesised only where Excel's precedence requires."""
    kind = t[0]
    if kind in ("num", "name"):
        return t[1]
    if kind == "neg":
        inner = _text(t[1])
        # '-' applies to the next operand only, so -(a^b) needs parentheses, (-a)^b not
        return "-" + (inner if t[1][0] in ("num", "name", "call", "neg", "if") else f"({inner})")
    if kind == "pct":
        inner = _text(t[1])
        return (inner if t[1][0] in ("num", "name", "call", "if") else f"({inner})") + "%"
    if kind == "bin":
        op = t[1]
        p = _PREC[op]
        text = _text(t[2], p) + op + _text(t[3], p, right=True)
        needs = p < parent_prec or (p == parent_prec and right)
        return f"({text})" if needs else text
    if kind == "call":
        return f"{t[1]}({','.join(_text(a) for a in t[2])})"
    cmp, a, b = t[1]
    return f"IF({_text(a)}{cmp}{_text(b)},{_text(t[2])},{_text(t[3])})"


_ORACLE_FUNCS = {
    "SQRT": lambda a: math.sqrt(a) if a >= 0 else (_ for _ in ()).throw(_ExcelError),
    "EXP": lambda a: math.exp(a) if a < 709 else (_ for _ in ()).throw(_ExcelError),
    "LN": lambda a: math.log(a) if a > 0 else (_ for _ in ()).throw(_ExcelError),
    "ABS": abs, "MIN": min, "MAX": max, "SIN": math.sin, "COS": math.cos, "ATAN": math.atan,
    "SUM": lambda *a: a[0] + a[1] + a[2], "POWER": _pow,
}


def _oracle(t, env):
    """Excel's value of tree ``t`` in doubles, evaluating IF lazily."""
    kind = t[0]
    if kind == "num":
        return float(t[1])
    if kind == "name":
        return env[t[1].lower()]
    if kind == "neg":
        return -_oracle(t[1], env)
    if kind == "pct":
        return _oracle(t[1], env) / 100
    if kind == "bin":
        a, b = _oracle(t[2], env), _oracle(t[3], env)
        op = t[1]
        if op == "^":
            return _pow(a, b)
        v = {"+": a + b, "-": a - b, "*": a * b, "/": a / b if b else math.inf}[op]
        return _check(v, a, b)
    if kind == "call":
        args = [_oracle(a, env) for a in t[2]]
        if t[1] == "SIN" or t[1] == "COS":
            if abs(args[0]) > 1e6:
                raise _Fragile                  # exact vs double argument reduction
        return _check(float(_ORACLE_FUNCS[t[1]](*args)), *args)
    cmp, a, b = t[1]
    va, vb = _oracle(a, env), _oracle(b, env)
    if va != vb and _near(va, vb, max(abs(va), abs(vb))):
        raise _Fragile
    if va == vb and (va != 0 or vb != 0):
        raise _Fragile                          # exact equality of two doubles may be luck
    truth = {"<": va < vb, ">": va > vb, "=": va == vb, "<>": va != vb, "<=": va <= vb,
             ">=": va >= vb}[cmp]
    return _oracle(t[2] if truth else t[3], env)


def _uses_names(t):
    if t[0] == "name":
        return True
    return any(_uses_names(c) for c in t[1:] if isinstance(c, tuple)) or \
        (t[0] == "call" and any(_uses_names(a) for a in t[2])) or \
        (t[0] == "if" and any(_uses_names(c) for c in t[1][1:]))


@settings(max_examples=EXAMPLES * 2, deadline=timedelta(seconds=2), derandomize=DERANDOMIZE,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(_excel_tree())
# regressions found by this test: sympy's non-canonical Abs(Abs(x)); SQRT of an IF that
# sympy turns into a complex constant; a nested-IF condition rewritten into a huge constant
@example(tree=("bin", "+", ("call", "ABS", [("neg", ("call", "ABS", [("name", "x")]))]),
               ("num", "0")))
@example(tree=("if", ("<", ("num", "0"), ("name", "x")), ("num", "0"), ("if", ("<", (
    "num", "0"), ("bin", "^", ("bin", "-", ("name", "BORE"), ("num", "1")), ("num", "0.5"))),
    ("num", "0"), ("num", "1"))))
@example(tree=("bin", "^", ("bin", "-", ("call", "SQRT", [("if", ("<", ("num", "0"), (
    "name", "x")), ("num", "2"), ("num", "2"))]), ("num", "2")), ("num", "0.5")))
@example(tree=("call", "ABS", [("if", ("<", ("bin", "+", ("name", "x"), ("num", "1")),
                                      ("bin", "^", ("num", "2"), ("num", "0.5"))),
                                ("num", "0"), ("num", "1"))]))
@example(tree=("if", ("<", ("num", "0"), ("call", "SQRT", [("neg", ("if", (
    "<", ("num", "0"), ("name", "x")), ("num", "0"), ("num", "1")))])), ("num", "0"),
    ("num", "0")))
@example(tree=("if", ("<", ("num", "0"), ("if", ("<", ("call", "LN", [
    ("bin", "+", ("num", "1E-3"), ("num", "2"))]), ("if", ("<", ("num", "0"), ("name", "x")),
    ("pct", ("name", "x")), ("num", "0"))), ("num", "0"), ("num", "1"))), ("num", "0"),
    ("num", "1")))
def test_grammar_formulas_match_excel_precedence_and_round_trip(tree):
    text = "=" + _text(tree)
    env = {"x": 0.75, "y": 1.25, "z": 2.0, "bore": 0.0875}
    try:
        expected = _oracle(tree, env)
        expected_error = False
    except _Fragile:
        assume(False)
    except (_ExcelError, ZeroDivisionError, OverflowError, ValueError):
        expected_error = True
    try:
        expr = parse_formula(text, names=NAMES)
    except ExpressionError:
        # A constant error (#NUM!, #DIV/0!) is what Excel reports too. The one allowed
        # difference: an error in an IF branch that a condition over names may take.
        assert expected_error or (_uses_names(tree) and "IF(" in text), text
        return
    # Without names every Excel error is known at parse time and must have been raised.
    assert not (expected_error and not _uses_names(tree)), text
    subs = {X: sp.Rational(3, 4), Y: sp.Rational(5, 4), Z: 2, BORE: sp.Rational(875, 10000)}
    if not expected_error:
        try:
            value = complex(expr.subs(subs).evalf(30))
        except TypeError:
            # sympy evaluates both IF branches on substitution and refuses to compare a
            # complex number in the one Excel does not take (SQRT(BORE-1) with BORE = 0.0875)
            assume(False)
        assert value.imag == 0 and math.isclose(value.real, expected, rel_tol=1e-9,
                                                abs_tol=1e-12), (text, expr, expected)
    # round trip: the same sympy tree again
    try:
        written = to_excel(expr)
    except ExpressionError as exc:
        # The one known exception: sympy's rewriting of nested IF conditions can create an
        # exact constant that no Excel literal holds (LN(2.001)<x% inside two IFs becomes
        # x > log((2001/1000)^100)). It must be that, not a constant of the formula.
        huge = [r for r in expr.atoms(sp.Rational) if not exact_fits(r)]
        assert huge and "cannot write the number" in exc.message and "IF(" in text, text
        return
    assert parse_formula(written, names=NAMES) == expr, (text, written)


@FUZZ
@given(st.lists(st.sampled_from(["x", "y", "2", "0.5", "PI()", "EXP(x)", "SQRT(y)", "(x+1)",
                                 "LN(z)", "ABS(x)"]), min_size=1, max_size=8),
       st.lists(st.sampled_from(["+", "-", "*", "/", "^"]), min_size=7, max_size=7),
       st.lists(st.booleans(), min_size=8, max_size=8))
def test_round_trip_of_operator_chains(operands, ops, negate):
    parts = [("-" if neg else "") + o for o, neg in zip(operands, negate)]
    text = "=" + parts[0] + "".join(op + p for op, p in zip(ops, parts[1:]))
    expr = _parse_or_expression_error(text)
    assume(expr is not None)
    written = to_excel(expr)
    back = parse_formula(written, names=NAMES)
    assert back == expr, (text, written)
    point = {X: sp.Rational(7, 10), Y: sp.Rational(13, 10), Z: sp.Rational(17, 10)}
    a, b = complex(expr.subs(point).evalf(20)), complex(back.subs(point).evalf(20))
    assert a == pytest.approx(b, rel=1e-12, abs=1e-300) or (math.isnan(abs(a)) and
                                                             math.isnan(abs(b)))


def test_oracle_agrees_with_documented_precedence():
    # The oracle itself, checked against Excel's documented results before it judges the
    # parser: -2^2 = 4 (negation first), 2^3^2 = 64 (left-associative), 5+2*3 = 11.
    tree = ("bin", "^", ("neg", ("num", "2")), ("num", "2"))
    assert _text(tree) == "-2^2" and _oracle(tree, {}) == 4.0
    tree = ("bin", "^", ("bin", "^", ("num", "2"), ("num", "3")), ("num", "2"))
    assert _text(tree) == "2^3^2" and _oracle(tree, {}) == 64.0
    tree = ("neg", ("bin", "^", ("num", "2"), ("num", "2")))
    assert _text(tree) == "-(2^2)" and _oracle(tree, {}) == -4.0
    tree = ("bin", "+", ("num", "5"), ("bin", "*", ("num", "2"), ("num", "3")))
    assert _text(tree) == "5+2*3" and _oracle(tree, {}) == 11.0
