"""Formulas that switch on the time t (IF(t<300, ...)): the integrators stop at the switch.

Reference: an insulated mass heated by a switched source, C dT/dt = Q while the switch is on,
takes exactly Q times the time on (Q t_off for IF(t<t_off, Q, 0)), and its temperature rises by
that over C. Without the stop the stepper steps across the switch and smears it (the first test
shows that the check can fail).
"""

import numpy as np
import pytest
import sympy as sp

from thermograph.compile import compile_graph
from thermograph.graph import TIME, EngineGraph
from thermograph.simulate import Schedule, simulate
from thermograph.simulate import run as run_module
from thermograph.simulate.batch import simulate_batch
from thermograph.simulate.time_switches import time_switches

C, Q, T0 = 5000.0, 1000.0, 300.0
S = {name: sp.Symbol(name, real=True) for name in ("t_off", "t_ramp", "Q", "C")}


def _heated(power):
    g = EngineGraph("switched")
    g.parameter("Q", Q, "W")
    g.parameter("t_off", 300.0, "s")
    g.parameter("t_ramp", 60.0, "s")
    g.solid("mass", g.parameter("C", C, "J/K"))
    g.source("heater", power, "mass")
    return g


def _heat_J(model, t_end=600.0, **kw):
    r = simulate(model, Schedule(), t_end, start=T0, **kw)
    return r.audit.energies["heater"], r.T[0, -1]


@pytest.mark.parametrize("power, on_s", [
    (sp.Piecewise((S["Q"], TIME < S["t_off"]), (0, True)), 300.0),
    (sp.Piecewise((S["Q"], TIME <= S["t_off"]), (0, True)), 300.0),
    (sp.Piecewise((S["Q"], (TIME >= 60) & (TIME < 90)), (0, True)), 30.0),   # a 30 s window
    (sp.Piecewise((0, TIME < 100), (S["Q"], True)), 500.0),                 # switched on at 100 s
])
def test_a_switched_heater_delivers_its_power_times_its_time_on(power, on_s):
    m = compile_graph(_heated(power))
    E, T_end = _heat_J(m)
    assert E == pytest.approx(Q * on_s, rel=1e-12)
    assert T_end - T0 == pytest.approx(Q * on_s / C, rel=1e-9)


def test_without_the_stop_the_switch_is_smeared(monkeypatch):
    # what the first test guards against: the stepper steps across t = 300 s
    m = compile_graph(_heated(sp.Piecewise((S["Q"], TIME < S["t_off"]), (0, True))))
    monkeypatch.setattr(run_module, "time_switches", lambda *a: np.empty(0))
    E, _ = _heat_J(m)
    assert abs(E - Q * 300.0) > 1e-6 * Q * 300.0


def test_a_ramp_written_with_min_is_exact():
    # MIN(t/t_ramp, 1) Q: Q t_ramp / 2 during the ramp, then Q until 600 s (a kink, not a jump)
    m = compile_graph(_heated(S["Q"] * sp.Min(TIME / S["t_ramp"], 1)))
    E, _ = _heat_J(m)
    assert E == pytest.approx(Q * (60.0 / 2 + 540.0), rel=1e-9)


def test_the_times_found():
    def found(expr, lo=0.0, hi=600.0, **values):
        g = _heated(expr)
        m = compile_graph(g)
        m = m.with_parameters(**values) if values else m
        return time_switches(m.graph, m.parameter_names, m.p, lo, hi).tolist()

    t, q = TIME, S["Q"]
    assert found(sp.Piecewise((q, t < S["t_off"]), (0, True))) == [300.0]
    assert found(sp.Piecewise((q, t < S["t_off"]), (0, True)), t_off=120.0) == [120.0]   # the run's value
    assert found(sp.Piecewise((q, t < S["t_off"]), (0, True)), hi=200.0) == []          # outside the run
    assert found(q * sp.Min(t / S["t_ramp"], 1)) == [60.0]
    assert found(q * sp.Abs(t - 250) / 250) == [250.0]
    assert found(sp.Piecewise((q, t ** 2 < 10000), (0, True))) == [pytest.approx(100.0, rel=1e-12)]  # the root inside
    assert found(sp.Piecewise((q, sp.exp(t / 60) < 2), (0, True))) == []               # not polynomial in t
    T_mass = sp.Symbol("T_mass", real=True)
    assert found(sp.Piecewise((q, t < T_mass), (0, True))) == []                        # moves with the run
    assert found(q * (1 + t / 1000)) == []                                              # no switch at all


def test_a_batch_stops_at_every_variant_switch():
    m = compile_graph(_heated(sp.Piecewise((S["Q"], TIME < S["t_off"]), (0, True))))
    offs = [120.0, 300.0, 450.0]
    res = simulate_batch(m, {"t_off": offs}, Schedule(), 600.0, start=T0)
    heater = list(m.quadrature_names).index("heater")
    np.testing.assert_allclose(res.E[:, heater, -1], Q * np.array(offs), rtol=1e-12)
    np.testing.assert_allclose(res.T[:, 0, -1] - T0, Q * np.array(offs) / C, rtol=1e-9)


@pytest.mark.parametrize("method", ["BDF", "LSODA"])
def test_scipy_steppers_stop_at_the_switch_too(method):
    m = compile_graph(_heated(sp.Piecewise((S["Q"], TIME < S["t_off"]), (0, True))))
    E, _ = _heat_J(m, method=method)
    assert E == pytest.approx(Q * 300.0, rel=1e-9)
