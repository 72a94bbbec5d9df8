"""Shared subexpressions found without rebuilding the expressions (compile.subexpressions).

What is checked: every temporary really occurs more than once and comes after the
temporaries it uses; code printed from a block computes the block's expressions (also
where the printer builds new subexpressions itself, e.g. ``(x + y)**2`` out of
``(x + y)**-2``, which must never name a temporary assigned later); the observables
of a compiled model equal sympy's evaluation of their expressions; the fast path that skips
``sympy.cse`` on a formula with nothing to share gives exactly what ``cse`` gives.
"""

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from thermograph.compile import compile_graph
from thermograph.compile.codegen import _Cse, _ScalarPrinter, _Writer
from thermograph.compile.subexpressions import Block, nothing_to_share
from thermograph.graph import EngineGraph

a, b, c, d = sp.symbols("x_0 x_1 x_2 x_3", real=True)


def _occurrences(sub, exprs):
    return sum(1 for e in exprs for node in sp.preorder_traversal(e) if node == sub)


def test_temporaries_are_repeated_and_ordered():
    s = a + b
    q = sp.exp(s) * c
    exprs = [q + s**2, sp.sin(q) * d, sp.Max(q, s) - 1]  # (q * d would flatten into one product)
    blk = Block(exprs, "c0_")
    temps = [e for _, e in blk.temps]
    assert s in temps and q in temps
    for e in temps:
        assert _occurrences(e, exprs) >= 2, e
    # children first: s (inside q) is assigned before q
    assert temps.index(s) < temps.index(q)
    # nothing that occurs once becomes a temporary
    assert (q + s**2) not in temps and sp.exp(s) not in temps


class _Names:
    # what _Writer needs of codegen.Names: symbols print as themselves
    code = {a: "x_0", b: "x_1", c: "x_2", d: "x_3"}


@pytest.mark.parametrize("scalar", [False, True])
def test_printed_block_computes_the_expressions(scalar):
    s = a + b
    # printing the temporary c/s**2 the printer builds s**2 itself (from s**-2); s**2 is a temporary too,
    # assigned later: looking it up there would use a name before it is assigned
    exprs = [c / s**2 + sp.sin(c / s**2), s**2 * d + sp.sqrt(s**2 + 1),
             sp.Piecewise((s * c, c > 1), (s * d, True)) + s * c, -s * c * d + s * c]
    w = _Writer(_Names(), scalar=scalar, cse=_Cse())
    w.block([f"_o{i}" for i in range(len(exprs))], exprs, indent=0)
    env = {"math": math, "numpy": np}
    vals = {"x_0": 0.7, "x_1": 1.9, "x_2": 1.3, "x_3": -0.4}
    env.update(vals)
    exec("\n".join(w.lines), env)  # noqa: S102 (our own generated code)
    point = {a: 0.7, b: 1.9, c: 1.3, d: -0.4}
    for i, e in enumerate(exprs):
        assert float(env[f"_o{i}"]) == pytest.approx(float(e.subs(point)), rel=1e-14)
    assert isinstance(w.printer, _ScalarPrinter) == scalar
    assert any(line.startswith("c0_") for line in w.lines)  # the block did share something


def test_observables_equal_sympy_at_random_states():
    # observables share subexpressions (a link's heat flow sits in its Q: signal and in the energy integrals)
    g = EngineGraph("shared")
    g.input("T_amb")
    g.boundary("ambient", sp.Symbol("T_amb", real=True))
    T0, T1 = sp.Symbol("T_m0", real=True), sp.Symbol("T_m1", real=True)
    g.solid("m0", 400.0)
    g.solid("m1", 900.0)
    h = 5.0 * sp.Max(T0 - T1, 1.0) ** sp.Rational(1, 3) / (T0 + T1) ** 2 * 1e5
    g.convection("c01", "m0", "m1", area=0.1, h=h)
    g.convection("c1a", "m1", "ambient", area=0.2, h=h + 2.0)
    g.source("q", 20.0 * (1 + sp.exp(-(T0 - 300) / 40)), "m0")
    m = compile_graph(g, use_cache=False)
    rng = np.random.default_rng(7)
    for _ in range(3):
        x = rng.uniform(290.0, 380.0, m.n)
        obs = m.observe(0.0, x, np.array([293.15]), np.zeros(0))
        point = {sp.Symbol("T_amb", real=True): 293.15, T0: x[m.states.index("m0")], T1: x[m.states.index("m1")]}
        for name, expr in m.system.observables.items():
            assert float(obs[name]) == pytest.approx(float(sp.sympify(expr).xreplace(point)), rel=1e-12), name


_leaves = st.sampled_from([a, b, c, d, sp.Integer(2), sp.Integer(-3), sp.Rational(1, 4), sp.Float(0.5),
                           sp.Float(-1.25), sp.pi])


def _grow(children):
    return st.one_of(
        st.tuples(children, children).map(lambda t: t[0] + t[1]),
        st.tuples(children, children).map(lambda t: t[0] - t[1]),
        st.tuples(children, children).map(lambda t: t[0] * t[1]),
        st.tuples(children, children).map(lambda t: t[0] / t[1]),
        st.tuples(children, st.sampled_from([2, -1, -2, sp.Rational(1, 2), sp.Rational(-1, 3), 1.5]))
          .map(lambda t: t[0] ** t[1]),
        children.map(sp.exp),
        st.tuples(children, children).map(lambda t: _max(*t)),
    )


def _max(x, y):
    try:
        return sp.Max(x, y)
    except ValueError:  # a complex number from a power of a negative one
        return x * y


_exprs = st.recursive(_leaves, _grow, max_leaves=8)


@settings(max_examples=150, deadline=None)
@given(_exprs)
def test_nothing_to_share_means_cse_returns_the_expression(expr):
    # the fast path must give exactly what sympy's cse gives, or decline
    expr = sp.sympify(expr)
    if nothing_to_share(expr):
        reps, (reduced,) = sp.cse([expr], symbols=sp.numbered_symbols("c0_"))
        assert reps == []
        assert reduced == expr and sp.srepr(reduced) == sp.srepr(expr)


def test_nothing_to_share_declines_what_cse_would_change():
    s = a + b
    assert nothing_to_share(sp.pi * a**2 / 4)           # a typical parameter formula
    assert not nothing_to_share(sp.exp(s) + s**2)      # s occurs twice
    assert not nothing_to_share(a * b * c + a * b * d)  # two products share a*b
    assert not nothing_to_share(-a - b - c)            # cse pulls the sign out of the sum
    assert not nothing_to_share(c / (a + b) ** 2)      # cse looks at (a + b)**2
    assert not nothing_to_share(sp.exp(a**-2) + sp.exp(a**2))  # ... and at a**2 (found by hypothesis)
