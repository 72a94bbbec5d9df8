"""Overrun and motoring on the VIPER engine: a negative brake demand cuts the fuel, and the engine delivers no more
braking than its own friction and pumping.

References: thesis Eq. 3.35 (IMEP_g = BMEP + FMEP + AMEP + PMEP) and Eq. 3.37 (fuel from IMEP_g); with the fuel cut
off IMEP_g = 0, so the brake MEP is minus FMEP + PMEP. The thesis's aNEDC holds torque >= 0 (an eddy-current
dynamometer), so these are checks of thermograph's extension against the same two equations, and of energy
conservation.
"""

import math

import numpy as np
import pytest

from thermograph.compile import compile_graph
from thermograph.engine.cycles import DriveCycle, get_cycle
from thermograph.engine.viper import viper_engine
from thermograph.report.summary import engine_summary
from thermograph.simulate import Schedule, simulate


@pytest.fixture(scope="module")
def model():
    return compile_graph(viper_engine())


def _observe(model, N, torque, T=333.15):
    u = np.array([N if n == "N" else torque if n == "torque" else 293.15 if n == "T_amb" else 0.0
                  for n in model.inputs])
    return model.observe(0.0, np.full(model.n, T), u, model.switch_initial)


def test_a_small_negative_demand_is_met_with_less_fuel(model):
    # 1500 rev/min at 60 degC: FMEP + PMEP ~ 160 kPa, a motoring torque of ~25 N m; -5 N m is met by firing
    zero, low = _observe(model, 1500.0, 0.0), _observe(model, 1500.0, -5.0)
    assert 0.0 < float(low["fuel"]) < float(zero["fuel"])
    # the engine delivers the demand: brake power = 2 pi N/60 T
    assert float(low["brake_power"]) == pytest.approx(2 * math.pi * 1500.0 / 60 * -5.0, rel=1e-9)
    # Eq. 3.37: 5 N m less brake torque is 4 pi 5 / V_d less IMEP, k x that less fuel, PMEP held at zero load
    vd = 4 * math.pi * 30.0 / float(_observe(model, 1500.0, 30.0)["BMEP"])  # V_d from BMEP = 4 pi T / V_d
    k = vd * 1500.0 / (120 * 44e6 * 0.98 * 0.30)
    assert (float(zero["fuel"]) - float(low["fuel"])) / 1e3 == pytest.approx(k * 4 * math.pi * 5.0 / vd, rel=1e-9)
    assert float(low["PMEP"]) == pytest.approx(float(zero["PMEP"]), rel=1e-12)


def test_below_the_motoring_torque_the_fuel_is_cut_and_the_engine_absorbs_its_friction_and_pumping(model):
    o = _observe(model, 1500.0, -80.0)
    assert float(o["fuel"]) == 0.0
    # brake power = -(friction + pumping power), not the -80 N m asked for
    P_f = float(o["FMEP_engine"]) * 1e3 * 1.999e-3 * 1500.0 / 120
    assert float(o["brake_power"]) == pytest.approx(-(P_f + float(o["pumping_power"])), rel=1e-3)
    assert -80.0 < float(o["torque_brake"]) < 0.0
    # no combustion, so next to no gas-side heat: what is left comes from the floor gas flow of the Reynolds number
    # (m_gas_min, 1e-6 kg/s per cylinder; 24 W here), under 2 % of the friction heat
    assert 0.0 <= float(o["Q_gas_cylinder"]) + float(o["Q_gas_port"]) < 0.02 * P_f
    # Eq. 3.22 without combustion: the exhaust carries the pumping work less the gas-side heat, in the zero-load air
    Q_gas = float(o["Q_gas_cylinder"]) + float(o["Q_gas_port"])
    assert float(o["exhaust_power"]) == pytest.approx(float(o["pumping_power"]) - Q_gas, rel=1e-3)
    assert float(o["m_exhaust"]) == pytest.approx(float(_observe(model, 1500.0, 0.0)["m_air"]) + 0.0, rel=1e-3)


def test_a_motored_run_conserves_energy_and_reports_the_wheels_work(model):
    sched = Schedule.from_cycle(get_cycle("fixed:2000:-80:300"))
    sched.signals["T_amb"] = 293.15
    r = simulate(model, sched, start=293.15)
    assert r.audit.closure_relative < 1e-6
    assert np.all(r.observables["fuel"] == 0.0)
    s = engine_summary(r)
    e = s["energy"]
    # the wheels' work pays exactly for friction and pumping, and the engine warms on it
    assert e["motoring"] == pytest.approx(e["friction"] + e["pumping"], rel=1e-3)
    assert e["brake"] == pytest.approx(-e["motoring"], rel=1e-12)
    demanded = 2 * math.pi * 2000.0 / 60 * 80.0 * 300.0 / 1e3  # kJ of braking asked for
    assert e["vehicle_brakes"] == pytest.approx(demanded - e["motoring"], rel=1e-6)
    assert s["fuel_cut_s"] == pytest.approx(300.0)
    assert s["fuel_g"] == 0.0 and s["fuel_utilisation"] is None
    assert r.final_temperatures()["sump"] > 20.5
    assert any("motored" in n for n in s["notes"])


def test_fuel_cut_in_the_nedc_overrun_saves_fuel(model):
    # the same cycle with the overrun demand held at zero load (as on a dynamometer) must burn more
    nedc = get_cycle("nedc")
    clipped = DriveCycle("nedc-zero-load", nedc.time, {**nedc.columns, "torque": np.maximum(nedc.columns["torque"], 0)},
                         phases=nedc.phases)
    out = {}
    for c in (nedc, clipped):
        sched = Schedule.from_cycle(c)
        sched.signals["T_amb"] = 298.15
        r = simulate(model, sched, start=298.15)
        assert r.audit.closure_relative < 1e-6
        out[c.name] = engine_summary(r, c)
    cut, held = out["nedc"], out["nedc-zero-load"]
    over = float(np.sum(nedc.columns["overrun"]))  # 1 Hz samples flagged overrun [s]
    assert 0.5 * over < cut["fuel_cut_s"] <= over + 1.0
    assert held["fuel_cut_s"] == 0.0 and held["energy"]["motoring"] == 0.0
    assert cut["fuel_g"] < held["fuel_g"]
    # the fuel utilisation splits fuel + the wheels' work: the shares add up to 100 %, the brake part is delivered
    fu = cut["fuel_utilisation"]
    assert fu["in_kJ"] == pytest.approx(cut["energy"]["fuel"] + cut["energy"]["motoring"], rel=1e-12)
    assert sum(fu["percent"].values()) == pytest.approx(100.0, rel=1e-12)
    assert fu["kJ"]["brake"] == pytest.approx(cut["energy"]["brake"] + cut["energy"]["motoring"], rel=1e-9)
    # brake: the delivered work is the same; the overrun adds the negative (motoring) part
    assert cut["energy"]["brake"] + cut["energy"]["motoring"] == pytest.approx(held["energy"]["brake"], rel=1e-3)


def test_a_cycle_with_the_engine_off_throughout_closes(model):
    # nothing happens: the engine stands at ambient; closure and throughput are both round-off (1.9e-9 J), and
    # the closure is measured against at least 1 J (simulate.audit.THROUGHPUT_FLOOR_J) instead of reading 100 %
    off = DriveCycle("off", [0.0, 600.0], {"N": [0.0, 0.0], "torque": [0.0, 0.0]})
    sched = Schedule.from_cycle(off)
    sched.signals["T_amb"] = 298.15
    r = simulate(model, sched, start=298.15)
    assert r.audit.throughput < 1e-3
    assert r.audit.closes and r.guard.ok
    assert np.all(r.observables["fuel"] == 0.0)
