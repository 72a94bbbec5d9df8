"""Vectorised batches of variants (thermograph.simulate.batch) against closed forms and one-at-a-time runs.

References: the lumped-capacitance step response written out in the test; the
ordinary ``simulate`` of each variant (same method, same tolerances); the energy
audit's closure, which holds for every variant by construction of the integrals.
"""

import numpy as np
import pytest
import sympy as sp

from thermograph.compile import compile_graph
from thermograph.errors import ThermographError
from thermograph.graph import EngineGraph
from thermograph.simulate import Schedule, Series, simulate
from thermograph.simulate.batch import parameter_matrix, simulate_batch

T_AMB = 293.15


def _heated_mass():
    # C dT/dt = Q - hA (T - T_amb): T = T_amb + Q/(hA) (1 - exp(-t hA / C)) from T(0) = T_amb
    g = EngineGraph("heated")
    g.input("T_amb")
    g.input("Q_in", 0.0)
    g.solid("mass", g.parameter("C", 2000.0, "J/K"))
    g.boundary("ambient", sp.Symbol("T_amb", real=True))
    g.convection("to_air", "mass", "ambient", area=g.parameter("A", 0.5, "m^2"), h=g.parameter("h", 10.0, "W/(m^2 K)"))
    g.source("heater", g.parameter("Q", 100.0, "W"), "mass")
    return g


def _chain():
    # three masses in a row, the first heated by an input that steps; nonlinear convection to air (h ~ dT^0.25)
    g = EngineGraph("chain")
    g.input("T_amb")
    g.input("P", 0.0)
    g.boundary("ambient", sp.Symbol("T_amb", real=True))
    for i, c in enumerate((500.0, 800.0, 1200.0)):
        g.solid(f"m{i}", g.parameter(f"C{i}", c, "J/K"))
    g.parameter("G", 2.0, "W/K")
    g.parameter("k_air", 1.5, "W/(m^2 K^1.25)")
    g.resistance("r01", "m0", "m1", R=1 / sp.Symbol("G", real=True))
    g.resistance("r12", "m1", "m2", R=1 / sp.Symbol("G", real=True))
    dT = sp.Symbol("T_m2", real=True) - sp.Symbol("T_amb", real=True)
    g.convection("air", "m2", "ambient", area=0.1, h=sp.Symbol("k_air", real=True) * (dT ** 2 + 1) ** sp.Rational(1, 8))
    g.source("heat", sp.Symbol("P", real=True), "m0")
    return g


def test_batch_follows_the_closed_form_for_every_variant():
    m = compile_graph(_heated_mass())
    hs = np.array([5.0, 10.0, 20.0, 40.0])
    res = simulate_batch(m, {"h": hs}, Schedule({"T_amb": T_AMB}), 600.0, start=T_AMB, rtol=1e-9, atol=1e-9,
                         output_dt=10.0)
    t = res.time
    for b, h in enumerate(hs):
        hA = h * 0.5
        exact = T_AMB + 100.0 / hA * (1 - np.exp(-t * hA / 2000.0))
        # tolerance 1e-9 relative on ~300 K: a few 1e-7 K after 60 steps' accumulation
        np.testing.assert_allclose(res.temperature("mass")[b], exact, atol=2e-6)
    assert np.all(res.closure_relative < 1e-9)


def test_batch_equals_one_at_a_time_runs():
    m = compile_graph(_chain())
    sched = Schedule({"T_amb": T_AMB, "P": Series(np.array([0.0, 200.0, 201.0, 900.0]),
                                                   np.array([150.0, 150.0, 40.0, 40.0]))})
    variants = [{"G": 2.0}, {"G": 0.5, "C0": 300.0}, {"k_air": 4.0}, {"C2": 3000.0, "G": 5.0}]
    res = simulate_batch(m, variants, sched, 900.0, start=T_AMB, rtol=1e-8, atol=1e-8, output_dt=5.0)
    for b, v in enumerate(variants):
        one = simulate(m.with_parameters(**v), sched, 900.0, start=T_AMB, rtol=1e-8, atol=1e-8, output_dt=5.0)
        np.testing.assert_array_equal(one.time, res.time)
        # both errors are within the tolerances (1e-8 of ~400 K accumulated over ~100 steps): 1e-4 K is well above
        # their sum and far below the variants' differences (kelvins)
        np.testing.assert_allclose(res.T[b], one.T, atol=1e-4)
        np.testing.assert_allclose(res.E[b], one.E, rtol=1e-5, atol=1e-2)
        assert res.closure_relative[b] == pytest.approx(one.audit.closure_relative, abs=1e-9)
    # the variants really differ (the test would pass trivially otherwise)
    assert np.ptp(res.T[:, 0, -1]) > 5.0
    r2 = res.result(1)
    assert r2.audit.closes and r2.model.parameter("G") == 0.5


def test_rms_tolerance_and_each_agree_within_tolerance():
    m = compile_graph(_chain())
    sched = Schedule({"T_amb": T_AMB, "P": 120.0})
    vals = {"G": np.linspace(0.5, 4.0, 6)}
    each = simulate_batch(m, vals, sched, 600.0, start=T_AMB, rtol=1e-7, atol=1e-7, output_dt=20.0)
    rms = simulate_batch(m, vals, sched, 600.0, start=T_AMB, rtol=1e-7, atol=1e-7, output_dt=20.0,
                         tolerance="rms")
    np.testing.assert_allclose(each.T, rms.T, atol=1e-3)
    # dividing the tolerances by sqrt(B) asks for more steps, never fewer
    assert each.stats["steps"] >= rms.stats["steps"]
    # without the energy integrals the temperatures stay within tolerance and there is no audit
    bare = simulate_batch(m, vals, sched, 600.0, start=T_AMB, rtol=1e-7, atol=1e-7, output_dt=20.0, audit=False)
    np.testing.assert_allclose(bare.T, each.T, atol=1e-3)
    assert bare.E.shape[1] == 0 and np.all(np.isnan(bare.closure_relative))
    with pytest.raises(ThermographError, match="without energy integrals"):
        bare.result(0)


def test_parameter_matrix_equals_with_parameters():
    m = compile_graph(_chain())
    variants = [{"G": 3.0}, {"C1": 10.0}]
    P = parameter_matrix(m, variants)
    for b, v in enumerate(variants):
        np.testing.assert_allclose(P[:, b], m.with_parameters(**v).p, rtol=1e-15)


def test_batch_errors_name_the_problem():
    g = _heated_mass()
    g.parameter("hA", sp.Symbol("h", real=True) * sp.Symbol("A", real=True), "W/K")
    m = compile_graph(g)
    sched = Schedule({"T_amb": T_AMB})
    with pytest.raises(ThermographError, match="unknown parameter 'nope'"):
        simulate_batch(m, [{"nope": 1.0}], sched, 10.0)
    with pytest.raises(ThermographError, match="hA is a formula"):
        simulate_batch(m, [{"hA": 1.0}], sched, 10.0)
    with pytest.raises(ThermographError, match="same number of values"):
        simulate_batch(m, {"h": [1.0, 2.0], "A": [1.0]}, sched, 10.0)
    with pytest.raises(ThermographError, match="tolerance must be"):
        simulate_batch(m, [{}], sched, 10.0, tolerance="max")


def test_a_batch_of_one_is_the_ordinary_run():
    m = compile_graph(_chain())
    sched = Schedule({"T_amb": T_AMB, "P": 80.0})
    res = simulate_batch(m, [{"G": 1.5}], sched, 300.0, start=T_AMB, output_dt=10.0)
    one = simulate(m.with_parameters(G=1.5), sched, 300.0, start=T_AMB, output_dt=10.0)
    np.testing.assert_array_equal(res.T[0], one.T)
    assert res.closure_relative[0] == one.audit.closure_relative
