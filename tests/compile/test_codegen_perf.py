"""The compiler's fast paths give the same numbers as its plain NumPy path.

What is checked (no timing: speed lives in benchmarks/): the plain-Python
right-hand side for one state vector equals the element-wise NumPy one; it hands
over to NumPy on a domain error, so a bad state still shows up as a non-finite
derivative; the parameter-only constants follow a variant's values; the coloured
finite-difference Jacobian equals the analytic one; a compiled model survives
pickling (how it travels to distributed workers).
"""

import pickle

import numpy as np
import pytest
import sympy as sp

from thermograph.compile import compile_graph
from thermograph.graph import EngineGraph
from thermograph.simulate import Schedule, simulate


def _net():
    # a heated chain with a stream between two masses, a Piecewise, a Max and a sqrt of a state difference
    g = EngineGraph("net")
    g.input("T_amb")
    g.input("P", 50.0)
    g.boundary("ambient", sp.Symbol("T_amb", real=True))
    for i, c in enumerate((500.0, 800.0, 1200.0, 300.0)):
        g.solid(f"m{i}", g.parameter(f"C{i}", c, "J/K"))
    g.parameter("G", 2.0, "W/K")
    g.parameter("A", 0.2, "m^2")
    T = {i: sp.Symbol(f"T_m{i}", real=True) for i in range(4)}
    Ta = sp.Symbol("T_amb", real=True)
    g.resistance("r01", "m0", "m1", R=1 / sp.Symbol("G", real=True))
    g.resistance("r12", "m1", "m2", R=2 / sp.Symbol("G", real=True))
    g.resistance("r23", "m2", "m3", R=sp.Symbol("A", real=True) / sp.Symbol("G", real=True) ** 2)
    h = 3.0 * sp.sqrt(sp.Max((T[2] - Ta) ** 2, 1.0)) ** sp.Rational(1, 2) * sp.Piecewise((1.2, T[2] > 330), (1.0, True))
    g.convection("air", "m2", "ambient", area=sp.Symbol("A", real=True), h=h)
    g.convection("air3", "m3", "ambient", area=0.05, h=sp.Symbol("G", real=True) * 4)
    g.source("heat", sp.Symbol("P", real=True) * (1 + sp.exp(-(T[0] - 300) / 50)), "m0")
    return g


def _states(m, k=7, seed=3):
    rng = np.random.default_rng(seed)
    X = 290.0 + 80.0 * rng.random((m.n, k))
    return np.vstack([X, np.zeros((m.q, k))])


def test_scalar_rhs_equals_the_numpy_rhs():
    m = compile_graph(_net(), use_cache=False)
    u = np.array([293.15, 80.0])
    s = np.zeros(0)
    Z = _states(m)
    for k in range(Z.shape[1]):
        fast = m.rhs(0.0, Z[:, k], u, s)                               # plain-Python path
        ref = m._mod.rhs(0.0, Z[: m.n, k], m.p, u, s, m.constants())  # element-wise NumPy
        np.testing.assert_allclose(fast, ref, rtol=1e-13, atol=1e-13)
    # the whole block at once (columns), as batches and the Jacobian use it
    block = m.rhs(0.0, Z, u[:, None] * np.ones((1, Z.shape[1])), np.zeros((0, Z.shape[1])), m.p)
    for k in range(Z.shape[1]):
        np.testing.assert_allclose(block[:, k], m.rhs(0.0, Z[:, k], u, s), rtol=1e-13, atol=1e-13)


def test_domain_error_falls_back_to_numpy_and_is_reported():
    # sqrt of a negative number: math raises, NumPy gives nan, and the run names the node
    g = EngineGraph("bad")
    g.solid("m", 100.0)
    g.source("q", sp.sqrt(350 - sp.Symbol("T_m", real=True)), "m")
    m = compile_graph(g, use_cache=False)
    with np.errstate(invalid="ignore"):
        d = m.rhs(0.0, np.array([400.0] + [0.0] * m.q), np.zeros(0), np.zeros(0))
    assert np.isnan(d[0])
    from thermograph.errors import SimulationError
    with pytest.raises(SimulationError, match="non-finite temperature derivatives at nodes m"), \
            np.errstate(invalid="ignore"):
        simulate(m, None, 10.0, start=400.0)


def test_constants_follow_the_variant():
    m = compile_graph(_net(), use_cache=False)
    v = m.with_parameters(G=5.0, A=0.4)
    z = _states(m, 1)[:, 0]
    u = np.array([293.15, 80.0])
    # the variant's derivatives from its own constants equal the NumPy path fed its parameter vector
    np.testing.assert_allclose(v.rhs(0.0, z, u, np.zeros(0)),
                               m._mod.rhs(0.0, z[: m.n], v.p, u, np.zeros(0), m.constants(v.p)), rtol=1e-13)
    assert not np.allclose(v.rhs(0.0, z, u, np.zeros(0)), m.rhs(0.0, z, u, np.zeros(0)))
    np.testing.assert_allclose(m.parameter_vector(G=5.0, A=0.4), v.p, rtol=1e-15)


def test_coloured_differences_equal_the_analytic_jacobian():
    g = _net()
    exact = compile_graph(g, use_cache=False, analytic_jacobian=True)
    fd = compile_graph(g, use_cache=False, analytic_jacobian=False)
    colour, n_col, *_ = fd._colouring()
    assert n_col < fd.n  # the chain's columns share colours (otherwise this would test plain differences)
    u = np.array([293.15, 80.0])
    for z in _states(exact, 3).T:
        Ja = exact.jacobian(0.0, z, u, np.zeros(0), sparse=False)
        Jf = fd.jacobian(0.0, z, u, np.zeros(0), sparse=False)
        # forward differences with a 1e-7 relative step: about 1e-7 of the largest entry
        np.testing.assert_allclose(Jf, Ja, atol=1e-6 * np.abs(Ja).max())
        Js = fd.jacobian(0.0, z, u, np.zeros(0), sparse=True)
        np.testing.assert_allclose(Js.toarray(), Jf, rtol=0, atol=0)


def test_compiled_model_pickles():
    m = compile_graph(_net(), use_cache=False).with_parameters(G=3.0)
    back = pickle.loads(pickle.dumps(m))
    z = _states(m, 1)[:, 0]
    u = np.array([293.15, 80.0])
    np.testing.assert_array_equal(back.rhs(0.0, z, u, np.zeros(0)), m.rhs(0.0, z, u, np.zeros(0)))
    assert back.parameter("G") == 3.0
    r1 = simulate(m, Schedule({"T_amb": 293.15}), 100.0, start=300.0)
    r2 = simulate(back, Schedule({"T_amb": 293.15}), 100.0, start=300.0)
    np.testing.assert_array_equal(r1.T, r2.T)
