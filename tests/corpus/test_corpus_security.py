"""Expressions are parsed, never executed: Python in a cell is an error at that cell, and nothing runs.

tests/sheets/test_formula.py has the parser's own cases (``__import__``, attribute access, lambda, list
comprehension, ``**`` ...); these add what it lacks, and run the attacks through a workbook and the CLI.
"""

import builtins

import pytest
import sympy as sp

from corpus_builders import assert_user_error, cell, run_cli, workbook
from thermograph.errors import ExpressionError
from thermograph.sheets import REGISTRY, parse_formula

NAMES = {"x": sp.Symbol("x", real=True), "y": sp.Symbol("y", real=True)}

ATTACKS = [
    # (formula, regex of the message after "P!B2, ")
    ("=__builtins__", r"character 2: names containing '__' \(__builtins__\) are not allowed"),
    ("=x__", r"character 2: names containing '__' \(x__\) are not allowed"),
    ("=IF(x,__import__('os'),1)", r"character 7: names containing '__' \(__import__\)"),
    ("=().__class__.__bases__[0].__subclasses__()", r"character 3: expected a number, a name, a function call"),
    ("=EXP(x).func", r"character 8: unexpected '\.': '\.' must be part of a number"),
    ("=x.__dict__", r"character 3: '\.' after the name x: attribute access is not part of a formula"),
    ("=globals()", r"character 2: unknown function globals"),
    ("=eval(1)", r"character 2: unknown function eval"),
    ("=exec(1)", r"character 2: unknown function exec"),
    ("=getattr(x,1)", r"character 2: unknown function getattr"),
    ("=open(1)", r"character 2: unknown function open"),
    ("=Symbol(1)", r"character 2: unknown function Symbol"),  # sympy's own constructors are not functions here
    ("=S(1)", r"character 2: unknown function S"),
    ("=(x for x in y)", r"character 5: 'for' is Python, not part of an Excel formula"),
    ("={x for x in y}", r"character 2: unexpected '\{'"),
    ("=import os", r"character 2: 'import' is Python"),
    ("=yield x", r"character 2: 'yield' is Python"),
    ("=await x", r"character 2: 'await' is Python"),
    ("=f'x'", r"character 3: unexpected \"'\""),
    ("=SUM(*x)", r"character 6: expected a number, a name, a function call or '\('"),
    ("=x;import os", r"character 3: unexpected ';'"),
    ("=\x00", r"character 2: unexpected character U\+0000"),
    ("=\u200bx", r"character 2: unexpected character U\+200B"),
]


@pytest.mark.parametrize("formula, pattern", ATTACKS, ids=[a[0] for a in ATTACKS])
def test_python_is_refused(formula, pattern):
    with pytest.raises(ExpressionError, match=r"^P!B2, " + pattern):
        parse_formula(formula, names=NAMES, functions=REGISTRY, location="P!B2")


def test_parsing_never_evaluates_text(monkeypatch):
    # every formula of this corpus, and some valid ones, parse while sympy's string parser fails and eval/exec
    # record what they are given (imports exec code objects, which is not user text): the parser is a grammar
    # of its own, not a front end to them
    import sympy.parsing.sympy_parser as sympy_parser

    def forbidden(*args, **kwargs):
        raise AssertionError("user text reached sympy's parse_expr")
    seen = []
    real_eval, real_exec = builtins.eval, builtins.exec

    def spy(real):
        def call(source, *args, **kwargs):
            seen.append(source)
            return real(source, *args, **kwargs)
        return call
    valid = ["=PI()*x^2/4", "=IF(x>1,SQRT(x),EXP(-y))", "=MAX(x,y)+MIN(1,2)", "0.3*x"]
    monkeypatch.setattr(sympy_parser, "parse_expr", forbidden)
    monkeypatch.setattr(builtins, "eval", spy(real_eval))
    monkeypatch.setattr(builtins, "exec", spy(real_exec))
    for f in valid:
        parse_formula(f, names=NAMES, functions=REGISTRY)
    for f, _ in ATTACKS:
        with pytest.raises(ExpressionError):
            parse_formula(f, names=NAMES, functions=REGISTRY)
    texts = [x for x in seen if isinstance(x, str)]
    assert not any(f.lstrip("=")[:6] in t for t in texts for f, _ in ATTACKS + [(v, "") for v in valid]), texts


CELLS = [
    # (sheet, row, column index, cell) where a workbook carries the attack
    ("Parameters", 3, 1, "Parameters!B3"),
    ("Links", 4, 6, "Links!G4"),
    ("Flows", 2, 3, "Flows!D2"),
    ("Sources", 2, 1, "Sources!B2"),
    ("Friction", 2, 2, "Friction!C2"),
    ("Nodes", 4, 5, "Nodes!F4"),
]


@pytest.mark.parametrize("sheet, row, col, where", CELLS, ids=[c[3] for c in CELLS])
def test_an_attack_in_a_workbook_cell_runs_nothing(tmp_path, capsys, monkeypatch, sheet, row, col, where):
    monkeypatch.chdir(tmp_path)
    attack = "=__import__('os').system('touch PWNED')"
    code, err = run_cli(["equations", str(workbook(tmp_path, cell(sheet, row, col, attack)))], capsys)
    # (a node without its cp is a second, consequential problem: then the list starts at the same cell)
    assert_user_error(code, err, rf"^{where}, character 2: (2 problems .*\n  - {where}, character 2: )?names "
                                 rf"containing '__' \(__import__\) are not allowed")
    assert not (tmp_path / "PWNED").exists()


def test_an_attack_in_a_fraction_runs_nothing(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, err = run_cli(["equations", str(workbook(tmp_path, cell("Sources", 2, 2, "m1: __import__('os'); m2: 1")))],
                        capsys)
    assert_user_error(code, err, r"^Sources!C2, character 1: names containing '__' \(__import__\)")
    assert list(tmp_path.iterdir()) == [tmp_path / "engine.xlsx"]
