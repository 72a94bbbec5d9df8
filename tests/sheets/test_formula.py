"""Tests of the Excel-formula parser, its function registry and the writer back to Excel.

Reference values:
- Precedence and associativity: Microsoft, "Calculation operators and precedence in Excel"
  (order: negation, percent, exponentiation, * and /, + and -, &, comparison; its examples
  =5+2*3 is 11 and =(5+2)*3 is 21). The consequences -2^2 = 4 and 2^3^2 = 64 are the
  well-known Excel behaviours the brief names; every value in PRECEDENCE below was also
  computed by LibreOffice 7.4 Calc (headless, from an openpyxl-written workbook), which
  follows Excel here.
- Function values are hand calculations (LOG(8,2) = 3, ATAN2 in Excel's (x, y) order ...).
- Error codes (#DIV/0!, #NUM!) are Excel's documented results for 1/0, SQRT(-1), LN(0),
  0^0 and POWER of a negative number to a fraction.
"""

from __future__ import annotations

import math
import re
from fractions import Fraction

import pytest
import sympy as sp

from thermograph.errors import ExpressionError
from thermograph.sheets import (MAX_LENGTH, MAX_NESTING, MAX_TOKENS, REGISTRY, NameTable,
                                free_names, parse_formula, to_excel)
from thermograph.sheets.formula import MAX_SYMBOLIC_MINMAX_ARGS
from thermograph.sheets.formula_syntax import MAX_DEPTH

# real symbols, as the workbook reader should make them (see the module docstring)
BORE, STROKE, X, Y = sp.symbols("BORE STROKE x y", real=True)
T_LINER = sp.Symbol("T_liner_mid", real=True)
NAMES = {"BORE": BORE, "STROKE": STROKE, "x": X, "y": Y, "T_liner_mid": T_LINER}


def parse(text, **kw):
    kw.setdefault("names", NAMES)
    return parse_formula(text, **kw)


def raises(text, message, location="Parameters!C7", **kw):
    """Assert the error's full first line: location, character and message."""
    with pytest.raises(ExpressionError, match="^" + re.escape(f"{location}, {message}")):
        parse(text, location="Parameters!C7", **kw)


# --- Excel's precedence and numbers -----------------------------------------------------

PRECEDENCE = [
    ("=5+2*3", 11),                    # Microsoft's example
    ("=(5+2)*3", 21),                  # Microsoft's example
    ("=-2^2", 4),                      # negation binds tighter than ^
    ("=0-2^2", -4),                    # binary minus is below ^
    ("=-(2^2)", -4),
    ("=2^3^2", 64),                    # ^ is left-associative: (2^3)^2
    ("=2^-2", sp.Rational(1, 4)),
    ("=2^-1^2", sp.Rational(1, 4)),    # (2^-1)^2
    ("=2^3^-1", sp.Rational(1, 8)),    # (2^3)^-1
    ("=50%", sp.Rational(1, 2)),
    ("=2^50%", sp.sqrt(2)),            # % binds tighter than ^
    ("=-2%^2", sp.Rational(4, 10000)),
    ("=(1+2)%", sp.Rational(3, 100)),
    ("=5%%", sp.Rational(5, 10000)),
    ("=10^-3%", 10 ** sp.Rational(-3, 100)),
    ("=2*-3^2", 18),                   # 2*((-3)^2)
    ("=1-2^2", -3),
    ("=--2", 2),
    ("=+2", 2),
    ("=-PI()^2", sp.pi ** 2),
    ("=1E-3", sp.Rational(1, 1000)),
    ("=.5", sp.Rational(1, 2)),
    ("=1e+5", 100000),
    ("=1.", 1),
    ("=LOG(100)", 2),                  # default base 10
    ("=LOG(8,2)", 3),
    ("=LOG10(1000)", 3),
    ("=IF(1<2,3,4)", 3),
    ("=IF(2,3,4)", 3),                 # a non-zero number is TRUE
    ("=IF(0,3,4)", 4),
    ("=IF(AND(1<2,2<3),1,0)", 1),
    ("=IF(OR(1>2,NOT(2>3)),1,0)", 1),
    ("=IF(1<>1,1,IF(2>=2,5,6))", 5),
    ("=ATAN2(1,2)", sp.atan(2)),       # Excel's order: ATAN2(x_num, y_num)
    ("=RADIANS(180)", sp.pi),
    ("=DEGREES(PI())", 180),
    ("=SUM(1,2,3)", 6),
    ("=MAX(1,2,3)", 3),
    ("=MIN(3,-1)", -1),
    ("=MAX(1)", 1), ("=MIN(-2)", -2), ("=PRODUCT(2)", 2),  # one number: Excel gives it back
    ("=POWER(2,0.5)", sp.sqrt(2)),
    ("=SQRT(16)", 4),
    ("=ABS(-3)", 3),
    ("=MOD(-7,3)", 2),                 # Excel: the sign of the divisor
    ("=INT(-2.5)", -3),                # Excel's INT rounds down
    ("=AVERAGE(1,2,6)", 3),
]


@pytest.mark.parametrize("text, expected", PRECEDENCE)
def test_precedence_and_functions_match_excel(text, expected):
    result = parse(text)
    assert sp.simplify(result - expected) == 0
    assert float(result) == pytest.approx(float(expected), rel=1e-15)


def test_formula_stays_symbolic_in_the_parameters():
    assert parse("=PI()*BORE^2/4") == sp.pi * BORE ** 2 / 4
    assert parse("=PI()/4*BORE^2*STROKE") == sp.pi * BORE ** 2 * STROKE / 4


@pytest.mark.parametrize("literal", ["0.1", "1E-3", "3.14159265358979", "123456.789",
                                     "2.2250738585072E-308", "9.99999999999999E+307", "0.0875"])
def test_number_literals_are_exact_and_equal_excels_double(literal):
    # Excel reads a literal as the nearest double; the exact Rational rounds to that double.
    value = parse("=" + literal)
    assert value == sp.Rational(Fraction(literal).numerator, Fraction(literal).denominator)
    assert float(value) == float(literal)


def test_python_numbers_keep_the_shortest_decimal():
    # a number cell (openpyxl gives floats) is the shortest decimal that reads back as it
    assert parse_formula(0.1, names={}) == sp.Rational(1, 10)
    assert float(parse_formula(0.1, names={})) == 0.1
    assert parse_formula(3, names={}) == 3
    assert parse_formula(Fraction(1, 3), names={}) == sp.Rational(1, 3)
    with pytest.raises(ExpressionError, match=r"^C1: the number 1e-320 is smaller than Excel's "
                                              r"smallest positive number"):
        parse_formula(1e-320, names={}, location="C1")
    with pytest.raises(ExpressionError, match=r"^C1: the number in the cell is larger than "
                                              r"Excel's largest number"):
        parse_formula(10 ** 400, names={}, location="C1")


def test_bare_expressions_whitespace_and_case():
    assert parse("T_liner_mid - x") == T_LINER - X
    assert parse("  =  BORE *\n STROKE ") == BORE * STROKE
    assert parse("=sqrt(4)+Sqrt(9)+SQRT(16)") == 9           # function names: any case
    assert parse("=bore*Stroke") == BORE * STROKE            # defined names: any case
    assert parse("=t_LINER_mid") == T_LINER


def test_exact_arithmetic_where_excel_rounds():
    # 0.1+0.2 is exactly 3/10 here; Excel's double sum rounds to 0.30000000000000004,
    # which Excel (and LibreOffice) display and compare as 0.3.
    assert parse("=0.1+0.2") == sp.Rational(3, 10)


def test_if_is_a_piecewise_and_lazy_like_excel():
    assert parse("=IF(x>0,x,0)") == sp.Piecewise((X, X > 0), (0, True))
    assert parse("=IF(x,1,2)") == sp.Piecewise((1, sp.Ne(X, 0)), (2, True))
    # Excel evaluates only the branch taken: no #DIV/0! here
    assert parse("=IF(FALSE,1/0,2)") == 2
    assert parse("=IF(TRUE(),SQRT(4),LN(0))") == 2


def test_min_max_are_sympy_min_max():
    assert parse("=MIN(MAX(x,0),1)") == sp.Min(sp.Max(X, 0), 1)


# --- names ------------------------------------------------------------------------------

def test_unknown_name_suggests_close_matches():
    raises("=PI()*BOR^2/4", "character 7: unknown name BOR; did you mean BORE?")
    raises("=T_liner_md", "character 2: unknown name T_liner_md; did you mean T_liner_mid?")
    raises("=zzz", "character 2: unknown name zzz")
    # a deleted coefficient: the other coefficients first, not the temperature that shares more letters
    names = {n: sp.Symbol(n) for n in ("T_coolant", "h_coolant_min", "h_ambient")}
    raises("=h_cool", "character 2: unknown name h_cool; did you mean h_coolant_min or T_coolant?", names=names)


def test_ambiguous_names_are_reported():
    names = {"Bx": sp.Symbol("Bx"), "BX": sp.Symbol("BX")}
    raises("=bx+1", "character 2: the name bx is ambiguous: BX and Bx differ only in case, "
                    "and Excel names are case-insensitive; rename one", names=names)


def test_names_as_callable_and_name_table():
    seen = []

    def resolve(name):
        seen.append(name)
        return BORE if name.lower() == "bore" else None

    assert parse("=Bore*2", names=resolve) == 2 * BORE
    assert seen == ["Bore"]
    raises("=other", "character 2: unknown name other", names=resolve)
    table = NameTable(NAMES)
    assert parse("=bore+x", names=table) == BORE + X
    assert parse("=2*BORE", names={"BORE": 0.0875}) == sp.Rational(7, 40)


def test_function_used_as_a_name_and_a_name_used_as_a_function():
    raises("=PI*2", "character 2: unknown name PI: PI is a function, call it as PI(...)")
    raises("=BORE(2)", "character 2: BORE is a name, not a function: Excel needs * to "
                       "multiply, BORE*(...)")


@pytest.mark.parametrize("name, problem", [
    ("BORE", None), ("T_liner_mid", None), ("_x", None), ("XFE1", None),   # past column XFD
    ("A1", "A1 is a cell reference in Excel"), ("XFD1048576", "is a cell reference"),
    ("R2C3", "is a cell reference"), ("true", "is Excel's condition TRUE"),
    ("a__b", "may not contain '__'"), ("lambda", "is a Python keyword"),
    ("oil_sump.T", "names are ASCII letters"), ("2x", "names are ASCII letters"),
    ("\u00b5", "names are ASCII letters"),
])
def test_name_problem(name, problem):
    from thermograph.sheets import name_problem

    found = name_problem(name)
    assert (found is None) if problem is None else (problem in found)


def test_free_names_in_order_once_and_in_both_if_branches():
    assert free_names("=PI()*BORE^2/4*STROKE+bore") == ("BORE", "STROKE")
    assert free_names("=IF(TRUE,x,y)") == ("x", "y")
    assert free_names("=stroke*bore", names=NAMES) == ("STROKE", "BORE")
    assert free_names(0.5) == ()
    with pytest.raises(ExpressionError, match=r"^C3, character 2: unknown name BOR; did you "
                                              r"mean BORE\?"):
        free_names("=BOR", names=NAMES, location="C3")


# --- rejected input, each with its exact message ------------------------------------------

def test_full_error_message_with_caret():
    with pytest.raises(ExpressionError) as info:
        parse("=PI()*BORE^2/4*)", location="Parameters!C7")
    assert str(info.value) == (
        "Parameters!C7, character 16: expected a number, a name, a function call or '(' "
        "after '*', found ')'\n"
        "    =PI()*BORE^2/4*)\n"
        "                   ^")
    assert info.value.location == "Parameters!C7, character 16"


def test_location_is_optional():
    with pytest.raises(ExpressionError, match=r"^character 3: '\*\*' is Python"):
        parse("=x**2")


def test_long_formulas_show_a_window_around_the_caret():
    text = "=" + "+".join(["x"] * 60) + "+)" + "+x" * 30
    with pytest.raises(ExpressionError) as info:
        parse(text)
    _, shown, caret = info.value.message.split("\n")
    assert shown.startswith("    ...") and shown.endswith("...")
    assert shown[caret.index("^")] == ")"


REFERENCES = [
    ("=A1*2", "character 2: A1 is a cell reference; formulas refer to parameters by defined "
              "name (the workbook contract): define a name for the cell and use it"),
    ("=$B$3", "character 2: unexpected '$': '$' marks a cell reference"),
    ("=XFD1048576", "character 2: XFD1048576 is a cell reference"),
    ("=R1C1", "character 2: R1C1 is a cell reference"),
    ("=A1:B2", "character 2: A1 is a range"),
    ("=1:1", "character 3: ranges (1:1, A1:B2) are not supported"),
    ("=Sheet1!A1", "character 2: sheet references (Sheet1!...) are not supported"),
    ("='My Sheet'!A1", "character 2: unexpected \"'\": quotes are not part of a formula"),
    ("=x[1]", "character 3: unexpected '[': brackets are not part of a formula"),
]
TEXT_AND_ARRAYS = [
    ('="abc"', "character 2: unexpected '\"': text (\"...\") is not supported"),
    ("=x&y", "character 3: unexpected '&': '&' joins text in Excel"),
    ("={1,2}", "character 2: unexpected '{': array constants ({1,2,3}) are not supported"),
    ("=#REF!", "character 2: unexpected '#': '#' starts an Excel error value"),
]
PYTHON = [
    ("=__import__('os')", "character 2: names containing '__' (__import__) are not allowed"),
    ("=x.__class__", "character 3: '.' after the name x: attribute access is not part of a "
                     "formula"),
    ("=os.system(1)", "character 4: '.' after the name os: attribute access"),
    ("=(1).real", "character 5: unexpected '.': '.' must be part of a number"),
    ("=lambda x: x", "character 2: 'lambda' is Python, not part of an Excel formula"),
    ("=[i for i in x]", "character 2: unexpected '['"),
    ("=x if y else 1", "character 4: 'if' is Python, not part of an Excel formula"),
    ("=not x", "character 2: 'not' is Python, not part of an Excel formula"),
    ("=x**2", "character 3: '**' is Python: Excel writes powers with ^ (x^2)"),
    ("=x==y", "character 3: '==' is Python: Excel compares with a single '='"),
    ("=x!=y", "character 3: '!=' is Python: Excel writes 'not equal' as <>"),
    ("=x//2", "character 3: '//' is Python"),
    ("=x;y", "character 3: unexpected ';': ';' is not part of a formula: separate function "
             "arguments with ','"),
    ("=`x`", "character 2: unexpected '`': backticks are not part of a formula"),
    ("=x@y", "character 3: unexpected '@'"),
    ("=x\\y", "character 3: unexpected '\\\\'"),
    ("=x\u2212y", "character 3: unexpected character '\u2212': use '-' instead"),
    ("=\u00e9", "character 2: unexpected character '\u00e9': names are ASCII letters, digits "
                "and underscores"),
]
SYNTAX = [
    ("=PI()*BORE^2/4*)", "character 16: expected a number, a name, a function call or '(' "
                         "after '*', found ')'"),
    ("=x+", "character 4: expected a number, a name, a function call or '(' after '+', "
            "found the end of the formula"),
    ("=(1+2", "character 6: expected ')' to close the '(' at character 2, found the end of "
              "the formula"),
    ("=SQRT(2", "character 8: expected ')' to close the '(' of SQRT at character 6"),
    ("=1+2)", "character 5: unmatched ')': there is no '(' to close"),
    ("=2x", "character 3: expected an operator after the number 2, found 'x' (Excel needs * "
            "to multiply: write 2*x...)"),
    ("=x y", "character 4: expected an operator or the end of the formula after the name x, "
             "found the name y (Excel needs * to multiply)"),
    # a unit typed after the number: the SI value to write, not "write 71.9*mm"
    ("71.9 mm", "character 6: a cell holds a number or a formula without a unit (the unit is the row's unit "
                "column or the column's, in SI): write 0.0719 for 71.9 mm (m)"),
    ("=2bar", "character 3: a cell holds a number or a formula without a unit (the unit is the row's unit column "
              "or the column's, in SI): write 200000 for 2 bar (Pa)"),
    ("90 degC", "character 4: a cell holds a number or a formula without a unit (the unit is the row's unit "
                "column or the column's, in SI): write 363.15 for 90 degC (K = degC + 273.15)"),
    ("22 kg", "character 4: a cell holds a number or a formula without a unit (the unit is the row's unit "
              "column or the column's, in SI): write 22"),
    ("=SQRT (2)", "character 7: expected an operator or the end of the formula after the "
                  "name SQRT, found '(' (no space is allowed between a function name and "
                  "its '(')"),
    ("=1E", "character 3: malformed number '1E': an exponent needs digits, e.g. 1E-3"),
    ("=1.2.3", "character 5: malformed number '1.2.': a number has one decimal point"),
    ("=1,5", "character 3: expected an operator or the end of the formula after the number "
             "1, found ',' (write decimals with '.', e.g. 0.5; ',' separates function "
             "arguments)"),
    ("=MAX(1,,2)", "character 8: expected an argument after ',' in MAX(...), found ',' "
                   "(Excel reads an empty argument as 0: write the value)"),
    ("=%", "character 2: expected a number, a name, a function call or '(' at the start of "
           "the formula, found '%' ('%' follows a number, as in 50%)"),
    ("=", "character 2: expected a number or a formula, found an empty formula"),
    ("", "character 1: expected a number or a formula, found an empty cell"),
    ("=SQR(2)", "character 2: unknown function SQR; did you mean SQRT?"),
    ("=MAX()", "character 2: MAX takes 1 to 255 arguments (MAX(number1, ...)), found 0"),
    ("=LOG(1,2,3)", "character 2: LOG takes 1 or 2 arguments (LOG(number, [base])), found 3"),
    ("=IF(x>0,1)", "character 2: IF takes 3 arguments (IF(condition, value_if_true, "
                   "value_if_false)), found 2"),
]
CONDITIONS = [
    ("=x<y", "character 3: the formula gives TRUE or FALSE (a condition), expected a number: "
             "use IF(condition, value_if_true, value_if_false)"),
    ("=(1<2)*3", "character 4: the operand before '*' is a condition (TRUE/FALSE), not a "
                 "number"),
    ("=1<2<3", "character 5: the left side of '<' is a condition, not a number: thermograph "
               "compares numbers only (for a<b<c write AND(a<b, b<c))"),
    ("=SQRT(TRUE)", "character 7: the first argument of SQRT is a condition"),
]
EXCEL_ERRORS = [
    ("=1/0", "character 3: '/': division by zero (Excel gives #DIV/0!)"),
    ("=x/(1-1)", "character 3: '/': division by zero (Excel gives #DIV/0!)"),
    ("=SQRT(-1)", "character 2: SQRT(-1): the square root of a negative number is not a real "
                  "number (Excel gives #NUM!)"),
    ("=LN(0)", "character 2: LN(0): the logarithm of zero or a negative number is undefined "
               "(Excel gives #NUM!)"),
    ("=0^0", "character 3: '^': 0^0 is undefined (Excel gives #NUM!)"),
    ("=(-8)^(1/3)", "character 6: '^': a negative number to a fractional power is not a real "
                    "number (Excel gives #NUM!)"),
    ("=POWER(-8,1/3)", "character 2: POWER(-8, 0.333333333333333): a negative number to a "
                       "fractional power"),
    ("=1E308*10", "character 7: '*': the result exceeds Excel's largest number (about "
                  "1.8E+308) (Excel gives #NUM!)"),
    ("=EXP(1000)", "character 2: EXP(1000): the result exceeds Excel's largest number"),
    ("=ASIN(2)", "character 2: ASIN(2): the argument 2 is outside [-1, 1] (Excel gives #NUM!)"),
    ("=LOG(5,1)", "character 2: LOG(5, 1): a logarithm to base 1 divides by zero (Excel "
                  "gives #DIV/0!)"),
    ("=ATAN2(0,0)", "character 2: ATAN2(0, 0): ATAN2(0, 0) is undefined (Excel gives "
                    "#DIV/0!)"),
    ("=1E400", "character 2: the number 1E400 is larger than Excel's largest number"),
    ("=1E-400", "character 2: the number 1E-400 is smaller than Excel's smallest positive "
                "number"),
    ("=IF(x>0,1/0,2)", "character 10: '/': division by zero (Excel gives #DIV/0!)"),
    ("=SQRT(IF(x>0,SIN(150),1))", "character 2: SQRT(...) can take a value that is not a "
                                  "finite real number"),
    ("=SQRT(0-x^2)", "character 2: SQRT(...) is not a real number (I*Abs(x); Excel gives "
                     "#NUM!)"),                  # for real x; note -x^2 is (-x)^2 in Excel
    ("=IF(0<SQRT(-IF(0<x,0,1)),0,0)", "character 7: SQRT(...) is not a real number"),
]


@pytest.mark.parametrize("text, message", REFERENCES + TEXT_AND_ARRAYS + PYTHON + SYNTAX
                         + CONDITIONS + EXCEL_ERRORS)
def test_rejected_formulas_say_where_and_why(text, message):
    raises(text, message)


@pytest.mark.parametrize("cell, found", [(True, "TRUE/FALSE"), (None, "an empty cell"),
                                         ([1], "a list"), (float("nan"), None)])
def test_non_formula_cells(cell, found):
    message = f"expected a number or a formula, found {found}" if found else \
        "expected a finite number, found nan"
    with pytest.raises(ExpressionError, match="^" + re.escape(f"Parameters!C7: {message}")):
        parse_formula(cell, names=NAMES, location="Parameters!C7")


_FORBIDDEN_CALLS = {"eval", "exec", "compile", "sympify", "parse_expr", "__import__", "literal_eval"}


def _forbidden_calls(source: str) -> list:
    """Calls by name or attribute (sp.sympify, builtins.eval, sympy_parser.parse_expr ...) that evaluate text;
    re.compile builds a regular expression, not code, and sympify(x, strict=True) refuses text (SympifyError)."""
    import ast
    found = []
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, ast.Call):
            continue
        f = node.func
        name = f.id if isinstance(f, ast.Name) else f.attr if isinstance(f, ast.Attribute) else None
        owner = f.value.id if isinstance(f, ast.Attribute) and isinstance(f.value, ast.Name) else None
        strict = any(k.arg == "strict" and isinstance(k.value, ast.Constant) and k.value.value is True
                     for k in node.keywords)
        if name in _FORBIDDEN_CALLS and not (name == "compile" and owner == "re") \
                and not (name == "sympify" and strict):
            found.append((node.lineno, ast.unparse(node)[:60]))
    return found


def test_the_parser_source_has_no_eval_exec_or_sympify():
    import importlib
    import inspect
    import pkgutil

    import thermograph.sheets as sheets
    # every module of the sheets layer, which reads the workbooks' text (the parser is formula_syntax and formula)
    names = sorted(m.name for m in pkgutil.iter_modules(sheets.__path__))
    assert {"formula", "formula_syntax", "functions", "excel_print", "workbook"} <= set(names)
    for name in names:
        module = importlib.import_module(f"thermograph.sheets.{name}")
        assert not _forbidden_calls(inspect.getsource(module)), module.__name__
    # what the check sees: bare and attribute calls, not a regular expression's compile
    assert [n for n, _ in _forbidden_calls("a = sp.sympify(t)\nb = builtins.eval(t)\nc = eval(t)\n"
                                             "d = re.compile(t)\ne = compile(t, 'f', 'exec')\n"
                                             "f = sp.sympify(t, strict=True)\ng = sp.sympify(t, strict=s)")] \
        == [1, 2, 3, 5, 7]
    with pytest.raises(sp.SympifyError):  # why strict=True passes the check
        sp.sympify("1+1", strict=True)


def test_sympify_and_eval_are_never_reached(monkeypatch):
    # Parsing must not go through sympy's string parser (it uses eval).
    def forbidden(*args, **kwargs):
        raise AssertionError("sympify/parse_expr called on user text")

    monkeypatch.setattr(sp, "sympify", forbidden)
    monkeypatch.setattr(sp.parsing.sympy_parser, "parse_expr", forbidden)
    monkeypatch.setattr("builtins.eval", forbidden)
    assert parse("=PI()*BORE^2/4+IF(x>0,SQRT(x),0)") == \
        sp.pi * BORE ** 2 / 4 + sp.Piecewise((sp.sqrt(X), X > 0), (0, True))


# --- limits -------------------------------------------------------------------------------

def test_length_limit_is_excels():
    ok = "=" + "+".join(["1"] * ((MAX_LENGTH - 1) // 2))   # 8191 characters, many tokens
    with pytest.raises(ExpressionError, match="more than 4096 tokens"):
        parse(ok)
    raises("=" + "x" * MAX_LENGTH, f"character {MAX_LENGTH + 1}: the formula is "
                                   f"{MAX_LENGTH + 1} characters long; Excel's limit is "
                                   f"{MAX_LENGTH}")


def test_token_limit():
    text = "=" + "+".join(["x"] * (MAX_TOKENS // 2 + 1))      # MAX_TOKENS + 1 tokens
    raises(text, f"character {MAX_TOKENS + 2}: the formula has more than {MAX_TOKENS} tokens")
    assert parse("=" + "+".join(["x"] * (MAX_TOKENS // 2))) == (MAX_TOKENS // 2) * X


def test_nesting_limit_is_excels_64_levels():
    assert parse("=" + "(" * MAX_NESTING + "x" + ")" * MAX_NESTING) == X
    assert parse("=" + "ABS(" * MAX_NESTING + "x" + ")" * MAX_NESTING) == sp.Abs(X)
    raises("=" + "(" * (MAX_NESTING + 1) + "x" + ")" * (MAX_NESTING + 1),
           f"character {MAX_NESTING + 2}: more than 64 nested parentheses and function calls "
           "(Excel allows 64 nested levels of functions)")


def test_depth_limit_on_chained_powers():
    parse("=" + "^".join(["x", "y"] * (MAX_DEPTH // 2)))
    with pytest.raises(ExpressionError, match=f"nested more than {MAX_DEPTH} operators deep"):
        parse("=" + "^".join(["x", "y"] * (MAX_DEPTH // 2 + 1)))


def test_zero_with_a_huge_exponent_is_zero_at_once():
    # Fraction("0E999999999") would compute 10**999999999 (found while fuzzing by hand)
    assert parse("=0E999999999+0.0E-999999999") == 0


def test_long_sign_runs_and_percent_runs_do_not_recurse():
    assert parse("=" + "-" * 4000 + "x") == X
    with pytest.raises(ExpressionError, match=r"an exact constant in '%' needs more than 1024 "
                                              r"bits"):
        parse("=x" + "%" * 300)


def test_symbolic_min_max_arguments_are_bounded():
    names = {f"v_{i}": sp.Symbol(f"v_{i}") for i in range(20)}
    ok = "=MAX(" + ",".join(f"v_{i}" for i in range(MAX_SYMBOLIC_MINMAX_ARGS)) + ",1,2,3)"
    parse(ok, names=names)
    raises("=MAX(" + ",".join(f"v_{i}" for i in range(MAX_SYMBOLIC_MINMAX_ARGS + 1)) + ")",
           "character 2: MAX has 9 arguments that are not constants; thermograph allows 8",
           names=names)


def test_huge_constant_power_becomes_excels_double():
    # 1.0001^1000000 has a 4-million-digit exact numerator. Excel raises the double nearest
    # 1.0001 to the power 1e6, which amplifies that double's error a million times: its value
    # differs from the exact e^(1e6 ln 1.0001) = 2.67471099314e43 in the 11th digit.
    value = parse("=1.0001^1000000")
    assert isinstance(value, sp.Float)
    assert float(value) == math.pow(1.0001, 1e6)
    assert float(value) == pytest.approx(math.exp(1e6 * math.log1p(1e-4)), rel=1e-9)


# --- writing back to Excel ------------------------------------------------------------------

WRITTEN = [
    (sp.pi * BORE ** 2 / 4, "=PI()*BORE^2/4"),
    (-X ** 2, "=-(x^2)"),                          # not -x^2, which Excel reads as (-x)^2
    (-X ** 2 * Y, "=-y*x^2"),                      # (-y)*x^2: the '-' takes y only
    (-X * Y, "=-x*y"),
    ((-2) ** X, "=(-2)^x"),
    (X ** sp.Rational(1, 3), "=x^(1/3)"),
    ((X ** Y) ** X, "=x^y^x"),                     # left-associative, as Excel reads it
    (X ** (Y ** X), "=x^(y^x)"),
    (sp.sqrt(X), "=SQRT(x)"),
    (1 / sp.sqrt(X), "=1/SQRT(x)"),
    (sp.Rational(7, 2000) * X, "=0.0035*x"),
    (X / 3, "=x/3"),
    (X / 2 / (Y + 1), "=x/2/(1+y)"),
    (sp.Rational(10) ** 300 * X, "=1E+300*x"),
    (sp.log(X, 10), "=LOG10(x)"),
    (sp.log(X, 2), "=LOG(x,2)"),
    (sp.log(X), "=LN(x)"),
    (sp.exp(-X), "=EXP(-x)"),
    (sp.E, "=EXP(1)"),
    (sp.atan2(Y, X), "=ATAN2(x,y)"),               # Excel's (x_num, y_num) order
    (sp.Piecewise((X, X > 0), (0, True)), "=IF(x>0,x,0)"),
    (sp.Piecewise((1, sp.And(X > 0, Y <= 1)), (2, True)), "=IF(AND(y<=1,x>0),1,2)"),
    (sp.Min(sp.Max(X, 0), 1), "=MIN(1,MAX(0,x))"),
    (sp.Float(0.1) * X, "=0.1*x"),
    (X - Y, "=x-y"),
    (-X - Y, "=-x-y"),
]


@pytest.mark.parametrize("expr, text", WRITTEN)
def test_to_excel_writes_excel_syntax(expr, text):
    assert to_excel(expr) == text


@pytest.mark.parametrize("expr", [e for e, _ in WRITTEN if not e.has(sp.Float)])
def test_to_excel_round_trips_structurally(expr):
    assert parse(to_excel(expr)) == expr


@pytest.mark.parametrize("text", [
    "=PI()*BORE^2/4", "=-x^2+y", "=x/2/(x+1)", "=2^-x", "=1/(x*y)^0.5", "=EXP(-x/y)*SIN(x)",
    "=IF(x>1,1,IF(y<2,2,3))", "=LN(x)/LN(3)*2", "=x%", "=-(x^2)*y", "=IF(x<>y,1,0)+x",
    "=ABS(x-1)+MOD(x,3)+INT(x/2)", "=x*123456789012345678", "=1E-20*x", "=AVERAGE(x,y,1)",
    "=IF(OR(x>1,AND(y<1,x=2)),1,0)", "=ACOS(x)+ASIN(0.5)",
    "=IF(0<IF(0<x,0,x),1,2)",          # sympy turns this condition into ITE: written as IF
])
def test_parse_write_parse_gives_the_same_tree(text):
    expr = parse(text)
    assert parse(to_excel(expr)) == expr


def test_to_excel_refuses_what_a_formula_cannot_say():
    with pytest.raises(ExpressionError, match=r"^cannot write the number I"):
        to_excel(sp.I)
    with pytest.raises(ExpressionError, match=r"^cannot write the symbol 'A1'"):
        to_excel(sp.Symbol("A1") + 1)
    with pytest.raises(ExpressionError, match=r"^cannot write the symbol 'oil_sump.T'"):
        to_excel(sp.Symbol("oil_sump.T"))
    with pytest.raises(ExpressionError, match=r"^cannot write the function g \(not a "
                                              r"registered function\)"):
        to_excel(sp.Function("g")(X))
    with pytest.raises(ExpressionError, match=r"a Piecewise needs an otherwise value"):
        to_excel(sp.Piecewise((X, X > 0)))
    with pytest.raises(ExpressionError, match=r"^cannot write the number zoo"):
        to_excel(sp.zoo)
    with pytest.raises(ExpressionError, match=r"^cannot write the number 1/1000000000.*outside "
                                              r"Excel's range"):
        to_excel(sp.Rational(1, 10 ** 320) * X)


# --- the function registry ------------------------------------------------------------------

def test_registered_function_is_called_by_name_in_any_case():
    a, b, c = sp.Rational(7, 100000), 1000, 150        # Vogel-like constants (Eq. 4.12 form)
    functions = REGISTRY.copy()
    functions.register("visc", lambda T: a * sp.exp(b / (T - c)), args="T",
                       doc="Vogel viscosity, Eq. 4.12; T oil temperature [K] -> [Pa s]")
    expected = a * sp.exp(b / (T_LINER - c))
    assert parse("=visc(T_liner_mid)", functions=functions) == expected
    assert parse("=VISC(t_liner_mid)", functions=functions) == expected
    raises("=visc(1,2)", "character 2: visc takes 1 argument (visc(T)), found 2",
           functions=functions)
    assert "visc" not in REGISTRY                      # the copy kept it local
    raises("=visc(x)", "character 2: unknown function visc")


def test_registered_sympy_function_is_written_back_by_name():
    functions = REGISTRY.copy()
    visc = sp.Function("visc")
    functions.register("visc", visc, args="T", doc="viscosity; T [K] -> [Pa s]")
    expr = parse("=2*visc(T_liner_mid)", functions=functions)
    assert expr == 2 * visc(T_LINER)
    assert to_excel(expr, functions=functions) == "=2*visc(T_liner_mid)"
    assert parse(to_excel(expr, functions=functions), functions=functions) == expr


def test_physics_correlations_are_callable_compact_and_expand_to_the_physics():
    from thermograph.physics import oil
    from thermograph.physics import registry as physics

    T = T_LINER
    expr = parse("=2*VOGEL(T_liner_mid)", names={"T_liner_mid": T})
    assert expr == 2 * physics.call("vogel", T)          # compact: prints as vogel(...)
    assert to_excel(expr) == "=2*vogel(T_liner_mid)"
    assert parse(to_excel(expr), names={"T_liner_mid": T}) == expr
    # the compiler's expansion gives the one source of truth, Eq. 4.12
    assert sp.simplify(physics.expand(expr) - 2 * oil.vogel(T)) == 0
    doc = REGISTRY.lookup("vogel").doc
    assert doc.startswith("Low-shear dynamic viscosity") and "T [K]" in doc and \
        doc.endswith("-> [Pa s]")
    raises("=vogel()", "character 2: vogel takes 1 to 4 arguments (vogel(T, [A], [B], [C])), "
                       "found 0")


def test_registered_function_failure_is_an_expression_error():
    functions = REGISTRY.copy()

    def broken(T):
        raise KeyError("no oil data")

    functions.register("broken", broken, args="T", doc="always fails; T [K]")
    raises("=1+broken(x)", "character 4: broken(...) failed: KeyError: 'no oil data'",
           functions=functions)


def test_registry_rules_and_documented_list():
    functions = REGISTRY.copy()
    with pytest.raises(ValueError, match="already registered"):
        functions.register("sqrt", sp.sqrt, args="x", doc="")
    with pytest.raises(ValueError, match="letters, digits and single underscores"):
        functions.register("bad.name", sp.sqrt, args="x", doc="")
    f = functions.register("clamp", lambda x, lo=0, hi=1: sp.Min(sp.Max(x, lo), hi),
                           args="x, [lo], [hi]", doc="x limited to [lo, hi]")
    assert (f.min_args, f.max_args) == (1, 3)
    assert REGISTRY.lookup("MAX").max_args == 255
    listing = REGISTRY.describe().splitlines()
    assert len(listing) == len(REGISTRY)
    assert any(line.startswith("LOG(number, [base])") and "default 10" in line
               for line in listing)
    for name in ["PI", "SQRT", "EXP", "LN", "LOG", "LOG10", "ABS", "MIN", "MAX", "IF", "POWER",
                 "SIN", "COS", "TAN", "ASIN", "ACOS", "ATAN", "RADIANS", "DEGREES", "SUM",
                 "AND", "OR", "NOT"]:
        assert name in REGISTRY, name
