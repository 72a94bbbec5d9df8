"""Tests of thermograph.physics.pumping (Eq. 6.1-6.6 and the fuel-PMEP loop)."""

import itertools

import pytest
import sympy as sp

from thermograph.physics import fuel, pumping as p

V_S = 1.999e-3  # VIPER swept volume [m^3]


def test_intake_manifold_pressure_hand_value():
    # Eq. 6.4: V = 1.999e-3 * 2000/120 * 0.75 = 0.0249875 m3/s; rho = 0.01/0.0249875 = 0.40020 kg/m3;
    # Eq. 6.3: P = 0.40020 * 287.05 * 300 = 34,464 Pa.
    assert p.intake_manifold_density(0.01, V_S, 2000) == pytest.approx(0.40020, rel=1e-4)
    assert p.intake_manifold_pressure(0.01, V_S, 2000, 300.0) == pytest.approx(34464, rel=1e-4)


def test_exhaust_manifold_pressure_units():
    # Eq. 6.5 in bar with kg/s: 174*0.05^2 + 0.36*0.05 + 1.1325 = 1.5855 bar; 1.1325 bar at no flow.
    assert p.exhaust_manifold_pressure(0.05) == pytest.approx(1.5855e5)
    assert p.exhaust_manifold_pressure(0.0) == pytest.approx(1.1325e5)


def test_pmep_hand_value():
    # Eq. 6.6 in bar: 0.3*(1.2 - 0.5) + 0.03*1.0/0.5 + 0.2 = 0.47 bar.
    assert p.pumping_mep(1.2e5, 0.5e5, 1e5) == pytest.approx(0.47e5)


ENVELOPE = list(itertools.product([700, 1000, 1500, 2000, 3000, 4500], [0, 10, 30, 60, 90, 150, 250],
                                  [50e3, 100e3, 250e3]))


def test_loop_error_against_exact_solution():
    # NEDC envelope (thesis Fig. 4.15 / Table 6.1 range): 700-4500 rpm, 0-250 N m, FMEP 0.5-2.5 bar.
    worst = {2: 0.0, 3: 0.0}
    for N, tq, fm in ENVELOPE:
        b = fuel.brake_mean_effective_pressure(tq, V_S)
        exact = p.fuel_and_pumping_exact(b, fm, 0.0, N, V_S, 300.0, 1e5)
        for steps in worst:
            got = p.fuel_and_pumping(b, fm, 0.0, N, V_S, 300.0, 1e5, steps=steps)
            worst[steps] = max(worst[steps], abs(got["m_f"] / exact["m_f"] - 1))
    assert worst[3] < 1e-7      # the documented bound of the default
    assert worst[2] > worst[3]  # each Newton step helps (and the test can see it)


def test_loop_is_self_consistent():
    b = fuel.brake_mean_effective_pressure(30.0, V_S)
    r = p.fuel_and_pumping(b, 1.2e5, 0.0, 1500, V_S, 300.0, 1e5)
    # The returned quantities satisfy Eq. 3.37, 6.3-6.6 with each other.
    assert r["m_air"] == pytest.approx(14.7 * r["m_f"])
    assert r["P_man"] == pytest.approx(p.intake_manifold_pressure(r["m_air"], V_S, 1500, 300.0))
    assert r["P_ex"] == pytest.approx(p.exhaust_manifold_pressure(r["m_air"] + r["m_f"]))
    assert r["pmep"] == pytest.approx(p.pumping_mep(r["P_ex"], r["P_man"], 1e5))
    assert r["m_f"] == pytest.approx(fuel.fuel_mass_flow(b + 1.2e5 + r["pmep"], V_S, 1500), rel=1e-9)
    # Light load 1500 rpm, 30 N m: throttled (P_man well below ambient), PMEP of a few
    # tenths of a bar (thesis Fig. 6.4 NEDC PMEP, reported within +/- 0.1 bar of measured).
    assert 0.2e5 < r["P_man"] < 0.6e5
    assert 0.3e5 < r["pmep"] < 0.7e5


def test_loop_symbolic_equals_numeric():
    bm, Nn = sp.symbols("bmep N")
    r = p.fuel_and_pumping(bm, 1.2e5, 0.0, Nn, V_S, 300.0, 1e5)
    assert isinstance(r["m_f"], sp.Basic)
    num = p.fuel_and_pumping(2e5, 1.2e5, 0.0, 1800.0, V_S, 300.0, 1e5)
    assert float(r["m_f"].subs({bm: 2e5, Nn: 1800.0})) == pytest.approx(num["m_f"], rel=1e-10)


@pytest.mark.parametrize("func, values", [
    (p.intake_manifold_density, (0.01, V_S, 2000.0)),
    (p.intake_manifold_pressure, (0.01, V_S, 2000.0, 300.0)),
    (p.exhaust_manifold_pressure, (0.03,)),
    (p.pumping_mep, (1.2e5, 0.5e5, 1e5)),
])
def test_symbolic_equals_numeric(func, values):
    syms = sp.symbols(" ".join(f"x{i}" for i in range(len(values))))
    syms = syms if isinstance(syms, tuple) else (syms,)
    expr = func(*syms)
    assert float(expr.subs(dict(zip(syms, values)))) == pytest.approx(float(func(*values)), rel=1e-10)


def test_newton_steps_as_separate_functions_equal_fuel_and_pumping():
    # the engine writes the loop as named steps (small expressions); they must be the same iteration
    from thermograph.physics import pumping
    args = (2.0e5, 1.2e5, 0.0, 1500.0, 0.002, 300.0, 1.0e5)
    m = pumping.fuel_flow_first_guess(*args[:5])
    for _ in range(3):
        m = pumping.fuel_newton_step(m, *args)
    ref = pumping.fuel_and_pumping(*args)
    assert m == ref["m_f"]
    assert pumping.pmep_of_fuel(m, 0.002, 1500.0, 300.0, 1.0e5) == ref["pmep"]


# --- overrun: negative brake demand (thermograph's extension; the thesis's aNEDC has torque >= 0) ---

def test_overrun_fuel_flow_by_hand():
    # k = V_s N / (120 Q_LHV eta_c eta_gi) = 1.999e-3 * 1500 / (120 * 44e6 * 0.98 * 0.30) = 1.93131e-9 kg/(s Pa)
    k = V_S * 1500.0 / (120.0 * 44e6 * 0.98 * 0.30)
    assert k == pytest.approx(1.93131e-9, rel=1e-5)
    m0 = 2.5e-4  # the zero-load fuel [kg/s]
    assert p.overrun_fuel_flow(m0, 1e5, 1500.0, V_S) == m0          # fired: the loop's fuel, unchanged
    assert p.overrun_fuel_flow(m0, -5e4, 1500.0, V_S) == pytest.approx(m0 - 5e4 * k, rel=1e-12)
    assert p.overrun_fuel_flow(m0, -2e5, 1500.0, V_S) == 0.0        # below -m0/k = -1.294e5 Pa: cut off
    # the cut-off sits at minus the motoring MEP of the converged loop, m0 = k (FMEP + PMEP)
    fmep = 1.0e5
    r = p.fuel_and_pumping(0.0, fmep, 0.0, 1500.0, V_S, 300.0, 1e5)
    motoring = fmep + r["pmep"]
    assert p.overrun_fuel_flow(r["m_f"], -0.999 * motoring, 1500.0, V_S) > 0.0
    assert p.overrun_fuel_flow(r["m_f"], -1.001 * motoring, 1500.0, V_S) == 0.0


def test_delivered_bmep_is_the_demand_or_the_motoring_mep():
    # Eq. 3.35 with zero indicated work: BMEP = -(FMEP + AMEP + PMEP)
    assert p.delivered_bmep(-2e4, 9e4, 0.0, 4e4) == -2e4
    assert p.delivered_bmep(-2e5, 9e4, 1e4, 4e4) == -1.4e5
    assert p.delivered_bmep(3e5, 9e4, 0.0, 4e4) == 3e5
    b = sp.Symbol("b")
    assert float(p.delivered_bmep(b, 9e4, 0.0, 4e4).subs(b, -2e5)) == -1.3e5
