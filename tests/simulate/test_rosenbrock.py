"""The ROS34PW2 stepper: order 3 (also with a wrong Jacobian: a W-method), steps end on the inputs' knots,
exact solutions of forced linear networks, exact energy closure, and the fast input track."""

import numpy as np
import pytest
import sympy as sp

from thermograph.compile import compile_graph
from thermograph.graph import EngineGraph
from thermograph.simulate import Schedule, Series, simulate
from thermograph.simulate import rosenbrock

C, G, T_AMB, T0 = 1000.0, 10.0, 293.15, 393.15  # J/K, W/K, K, K: tau = C/G = 100 s


def _lump():
    g = EngineGraph("lump")
    g.input("P", "W", nominal=0.0)
    g.solid("mass", C)
    g.boundary("ambient", T_AMB)
    g.resistance("air", "mass", "ambient", 1.0 / G)
    g.source("heater", sp.Symbol("P", real=True), "mass")
    return g


def _decay_error(model, h):
    """Error at 200 s of the free decay T - T_amb = 100 exp(-t/tau) with every step exactly h."""
    # tolerances so loose that first_step and max_step alone set the steps
    r = simulate(model, Schedule({"P": 0.0}), 200.0, start=T0, rtol=1e3, atol=1e3, max_step=h, first_step=h,
                 output_dt=h)
    assert r.stats.nreject == 0 and r.stats.nsteps == round(200.0 / h)
    exact = T_AMB + (T0 - T_AMB) * np.exp(-200.0 / (C / G))
    return abs(r.T[0, -1] - exact)


def test_third_order_convergence():
    # ROS34PW2 is of order 3 (Rang and Angermann 2005): halving the step divides the error by 2^3
    m = compile_graph(_lump())
    e = [_decay_error(m, h) for h in (20.0, 10.0, 5.0)]
    for coarse, fine in zip(e, e[1:]):
        assert 2 ** 2.7 < coarse / fine < 2 ** 3.3


@pytest.mark.parametrize("factor", [0.5, 0.6, 1.5, 2.0])
def test_order_holds_with_a_wrong_jacobian(monkeypatch, factor):
    # a W-method keeps its order for any matrix in place of the Jacobian: with 0.5-2 J (the range the stepper
    # uses when it keeps an inverted matrix for steps up to 2x longer or shorter than its own) the error
    # still falls as h^3 (a classical Rosenbrock method would drop to order 1 or 2), which is why one
    # Jacobian can serve 60 steps
    m = compile_graph(_lump())
    real = m.jacobian
    monkeypatch.setattr(m, "jacobian", lambda *a, **k: factor * real(*a, **k))
    e = [_decay_error(m, h) for h in (20.0, 10.0, 5.0)]
    for coarse, fine in zip(e, e[1:]):
        assert 2 ** 2.7 < coarse / fine < 2 ** 3.3


def test_ramped_heater_exact_solution_and_steps_on_the_knots():
    # P rises linearly 0 -> 1000 W over 0-100 s, then stays: C T' = P(t) - G (T - T_amb).
    # Ramp part with x = T - T_amb, a = 10 W/s: x = (a/G)(t - tau (1 - exp(-t/tau))); after 100 s x relaxes to
    # 1000/G = 100 K: x = 100 + (x(100) - 100) exp(-(t - 100)/tau).
    m = compile_graph(_lump())
    sched = Schedule({"P": Series(np.array([0.0, 100.0]), np.array([0.0, 1000.0]))})
    r = simulate(m, sched, 300.0, start=T_AMB)
    tau, a = C / G, 10.0
    x100 = a / G * (100.0 - tau * (1 - np.exp(-1.0)))
    t = r.time
    exact = np.where(t <= 100.0, a / G * (t - tau * (1 - np.exp(-t / tau))),
                     100.0 + (x100 - 100.0) * np.exp(-(t - 100.0) / tau))
    np.testing.assert_allclose(r.T[0] - T_AMB, exact, rtol=0, atol=2e-3)  # atol 1e-3 K + rtol 1e-5 per step
    assert r.audit.closure_relative < 1e-12  # the stages keep the linear invariant to rounding


@pytest.mark.parametrize("factor", [1.0, rosenbrock.INTEGRAL_TOLERANCE_FACTOR])
def test_energy_integrals_are_exact_integrals_at_their_tolerance(monkeypatch, factor):
    # the ramped heater of the test above: heater energy 1000 W x 100 s / 2 + 1000 W x 200 s, and the loss
    # G * integral of x dt in closed form. The integrals are held to INTEGRAL_TOLERANCE_FACTOR times the
    # temperatures' tolerance (rtol 1e-5: 1e-4 by default); measured 7e-6 at both factors (87 and 51 steps)
    monkeypatch.setattr(rosenbrock.Dense.__init__, "__defaults__", (factor,))
    m = compile_graph(_lump())
    sched = Schedule({"P": Series(np.array([0.0, 100.0]), np.array([0.0, 1000.0]))})
    r = simulate(m, sched, 300.0, start=T_AMB)
    tau, a = C / G, 10.0
    x100 = a / G * (100.0 - tau * (1 - np.exp(-1.0)))
    ramp = a / G * (100.0 ** 2 / 2 - tau * 100.0 + tau ** 2 * (1 - np.exp(-1.0)))
    relax = 100.0 * 200.0 + (x100 - 100.0) * tau * (1 - np.exp(-2.0))
    assert r.audit.energies["heater"] == pytest.approx(1000.0 * 100.0 / 2 + 1000.0 * 200.0, rel=1e-12)
    assert r.audit.energies["air"] == pytest.approx(G * (ramp + relax), rel=factor * 1e-5)
    assert r.audit.closure_relative < 1e-12


def test_no_step_crosses_a_knot(monkeypatch):
    # record the steps' ends: every knot of the inputs is one of them
    m = compile_graph(_lump())
    knots = np.array([0.0, 7.0, 19.5, 40.0, 41.0, 90.0])
    sched = Schedule({"P": Series(knots, np.array([0.0, 300.0, 50.0, 800.0, 0.0, 400.0]))})
    ends = []
    real = rosenbrock._hermite

    def spy(t0, h, *args):
        ends.append(t0 + h)
        return real(t0, h, *args)
    monkeypatch.setattr(rosenbrock, "_hermite", spy)
    simulate(m, sched, 120.0, start=T_AMB)
    for k in knots[1:]:
        assert np.min(np.abs(np.array(ends) - k)) == 0.0, k


def test_input_track_matches_the_schedule_and_its_left_limits():
    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.5, 2.0, 60))
    sched = Schedule({"P": Series(t, rng.uniform(0, 1e3, 60)),
                      "on": Series(t[::5], (np.arange(len(t[::5])) % 2).astype(float), "previous")})
    names, nominal = ["P", "on", "T_amb"], [0.0, 0.0, 298.15]
    track = sched.track(names, nominal, 0.0, t[-1] + 10.0)
    for tt in np.concatenate([rng.uniform(0.0, t[-1] + 10.0, 300), t]):
        np.testing.assert_allclose(track(tt), sched.matrix(names, nominal, tt), rtol=1e-12, atol=1e-9)
    jump = t[::5][1]
    assert track(jump)[1] == 1.0 and track(jump, left=True)[1] == 0.0  # a step input's value before its jump
    assert set(t[::5][1:]) <= set(track.interior())


def test_default_stepper_and_bdf_agree_on_a_cycle():
    # the same forced network under a kinked 1 Hz trace: the two integrators agree to their tolerances
    m = compile_graph(_lump())
    rng = np.random.default_rng(0)
    sched = Schedule({"P": Series(np.arange(0.0, 301.0), rng.uniform(0, 2000.0, 301))})
    a = simulate(m, sched, 300.0, start=T_AMB)
    b = simulate(m, sched, 300.0, start=T_AMB, method="BDF", rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(a.T, b.T, rtol=0, atol=5e-3)
    np.testing.assert_allclose(a.E[:, -1], b.E[:, -1], rtol=1e-4)


def test_sparse_algebra_of_a_large_network_gives_the_dense_answer(monkeypatch):
    # a 60-element conduction chain heated at one end: the sparse path (SuperLU) and the dense one agree
    from thermograph.compile.model import CompiledModel
    g = EngineGraph("chain")
    g.boundary("ambient", T_AMB)
    for i in range(60):
        g.solid(f"e{i}", 500.0)
        if i:
            g.resistance(f"k{i}", f"e{i - 1}", f"e{i}", 0.05)
    g.resistance("air", "e59", "ambient", 0.5)
    g.source("heater", 200.0, "e0")
    m = compile_graph(g)
    dense = simulate(m, None, 600.0, start=T_AMB)
    monkeypatch.setattr(CompiledModel, "SPARSE_ABOVE", 10)
    sparse = simulate(m, None, 600.0, start=T_AMB)
    np.testing.assert_allclose(sparse.T, dense.T, rtol=0, atol=1e-9)
    assert sparse.audit.closure_relative < 1e-12


@pytest.mark.parametrize("method", ["LSODA", "BDF"])
def test_scipys_steppers_see_a_heater_that_switches_on_after_a_standstill(method):
    # A lump at ambient with the heater off for 10 s (zero derivatives at both ends of any step in them), then
    # 500 W from 10 to 600 s, sampled at 1 Hz like a test bed, and off again. Analytic: T - T_amb =
    # P/G (1 - exp(-(t - 9.5)/tau)) while on; at 600 s 50 K (1 - exp(-5.905)) = 49.864 K.
    model = compile_graph(_lump())
    t = np.arange(0.0, 1201.0)
    P = np.where((t >= 10) & (t <= 600), 500.0, 0.0)
    r = simulate(model, Schedule({"P": Series(t, P)}), 1200.0, start=T_AMB, method=method, rtol=1e-8, atol=1e-8)
    T = r.temperature("mass")
    want = 50.0 * (1 - np.exp(-(600.0 - 9.5) / 100.0))  # the 1 Hz ramp from 9 to 10 s: a step at 9.5 s
    assert T[600] - T_AMB == pytest.approx(want, abs=0.05)


@pytest.mark.parametrize("undefined", ["nan", "complex"])
def test_a_stage_outside_the_range_rejects_the_step_and_the_run_goes_on(monkeypatch, undefined):
    # a trial stage of a long step may leave the physical range, where a correlation is undefined: NaN in NumPy,
    # a complex number from a fractional power of a negative Python float (the scalar right-hand side); the
    # stepper then tries the step shorter, as for a large error estimate, without a ComplexWarning, and the
    # free decay T - T_amb = 100 exp(-t/tau) comes out as without the fault
    import warnings
    m = compile_graph(_lump())
    ref = simulate(m, Schedule({"P": 0.0}), 200.0, start=T0)
    real, calls = m.rhs, {"n": 0}

    def once_undefined(t, z, u, s, *rest):
        calls["n"] += 1
        out = real(t, z, u, s, *rest)
        if calls["n"] != 3:  # the second stage of the first step
            return out
        return np.full_like(out, np.nan) if undefined == "nan" else out + (-1.0) ** 0.5  # Python: complex
    monkeypatch.setattr(m, "rhs", once_undefined)
    with warnings.catch_warnings():
        warnings.simplefilter("error", np.exceptions.ComplexWarning)
        r = simulate(m, Schedule({"P": 0.0}), 200.0, start=T0)
    assert r.stats.nreject == ref.stats.nreject + 1
    exact = T_AMB + (T0 - T_AMB) * np.exp(-200.0 / (C / G))
    assert abs(r.T[0, -1] - exact) < 1e-2 and abs(ref.T[0, -1] - exact) < 1e-2
