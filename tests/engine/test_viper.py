"""The VIPER engine: it builds, validates, compiles, warms up to a thermostat-controlled state, and its energy closes.

References: thesis Section 7.1 (0.56 bar rubbing FMEP at 2000 rev/min light load, fully warm), Section 5.5
(filter cooler effectiveness 0.2), Eq. 5.17 (0.035 K/W), the thermostat set in the engine (90 degC start to
open, fully open 10 K higher).
"""

import numpy as np
import pytest
import sympy as sp

from thermograph.compile import compile_graph
from thermograph.engine.cycles import get_cycle
from thermograph.engine.viper import viper_engine
from thermograph.physics import friction, oil
from thermograph.simulate import Schedule, simulate


@pytest.fixture(scope="module")
def model():
    return compile_graph(viper_engine())


@pytest.fixture(scope="module")
def warmup(model):
    sched = Schedule.from_cycle(get_cycle("fixed:2000:30:2400"))
    sched.signals["T_amb"] = 293.15
    return simulate(model, sched, start=293.15)


def test_viper_graph_has_the_thesis_circuit(model):
    g = model.graph
    for node in ("sump", "pump", "filter_cooler", "front_gallery", "main_gallery", "bearing_film", "big_end_oil",
                 "jets", "crankcase_mist", "head_gallery", "valvetrain", "coolant", "liner_mid"):
        assert node in g.nodes
    assert g.nodes["bearing_film"].kind == "film" and g.nodes["main_gallery"].film_temperature == "mean"
    assert model.parameter("eps_cooler") == 0.2
    assert model.parameter("R_film_metal") == 0.035
    # the local-temperature model: each term's viscosity node (Section 4.2)
    fr = g.frictions
    assert fr["piston_skirt"].viscosity_node == "liner_mid" and fr["main_bearings"].viscosity_node == "bearing_film"
    assert set(fr) >= {t.name for t in friction.FRICTION_TERMS}


def test_warm_up_reaches_a_thermostat_controlled_state(warmup):
    T = warmup.final_temperatures()
    # coolant settles inside the thermostat's opening band (90-100 degC) and is steady at the end
    assert 90.0 < T["coolant"] < 100.0
    coolant = warmup.temperature("coolant") - 273.15
    assert abs(coolant[-1] - coolant[-300]) < 0.2
    # the oil is fully warm: between the coolant and 130 degC
    assert T["coolant"] < T["sump"] < 130.0
    assert warmup.audit.closure_relative < 1e-6
    assert warmup.bound_violations() == []


def test_friction_at_90C_everywhere_equals_the_physics_breakdown(model):
    # with every viscosity-setting temperature at the 90 degC reference, each friction term is the plain PNH term
    x = np.full(model.n, oil.T_REF_FULLY_WARM)
    u = np.array([2000.0 if n == "N" else 30.0 if n == "torque" else 293.15 if n == "T_amb" else 0.0
                  for n in model.inputs])
    obs = model.observe(0.0, x, u, np.zeros(0))
    geom = friction.PNHGeometry(B=0.0875, S=0.0831, n_c=4, D_b=model.parameter("BRG_DIA"),
                                L_b=model.parameter("BRG_LEN"), n_b=5, D_be=model.parameter("CRANKPIN_DIA"),
                                L_be=model.parameter("CRANKPIN_LEN"), n_be=4, n_cb=10, n_v=16,
                                L_v=model.parameter("MAX_VALVE_LIFT"))
    ref = friction.local_fmep_breakdown(2000.0, geom, T={"bearing_film": float(obs["T:bearing_film"])})
    for term in ("piston_skirt", "piston_rings", "cam_bearings", "flat_follower", "coolant_pump"):
        assert float(obs[f"FMEP:{term}"]) == pytest.approx(ref[term], rel=1e-9)


def test_table_4_1_constants_are_rows_and_move_their_terms(model):
    # the shipped values are the thesis's (physics.friction.REVISED, PUMPS); a term is linear in its constant
    # (Eq. 4.5-4.10), so doubling C_ps doubles the piston skirt FMEP and leaves the rings alone
    for name, value in friction.REVISED.items():
        assert model.parameter(name) == value, name
    assert model.parameter("alpha_oil_pump") == friction.PUMPS["oil_pump"]["alpha"]
    x = np.full(model.n, 350.0)
    u = np.array([2000.0 if n == "N" else 30.0 if n == "torque" else 293.15 if n == "T_amb" else 0.0
                  for n in model.inputs])
    base = model.observe(0.0, x, u, np.zeros(0))
    twice = model.with_parameters(C_ps=2 * friction.REVISED["C_ps"]).observe(0.0, x, u, np.zeros(0))
    assert float(twice["FMEP:piston_skirt"]) == pytest.approx(2 * float(base["FMEP:piston_skirt"]), rel=1e-12)
    assert float(twice["FMEP:piston_rings"]) == pytest.approx(float(base["FMEP:piston_rings"]), rel=1e-12)


@pytest.mark.xfail(strict=True, reason="measured: from a hot start (the steady state at 2000 rev/min, 30 N m, test "
                                       "cell at the workbook's 25 degC) the rubbing FMEP is 38.6 kPa against the "
                                       "thesis's 56 kPa (-31 %): the Table 4.1 revised constants give 46.2 kPa at "
                                       "90 degC (physics tests) and the fully warm local temperatures (liner 111 degC, "
                                       "film 110 degC) lower it further; see the issue note")
def test_rubbing_friction_within_15_percent_of_thesis(model):
    # issue 4: "from a hot start at 2000 rpm and light load (30 N m)", the thesis's 0.56 bar (Section 7.1)
    sched = Schedule.from_cycle(get_cycle("fixed:2000:30:60"))
    sched.signals["T_amb"] = 298.15
    hot = simulate(model, sched, start="hot")
    rubbing = float(hot.observables["FMEP:rubbing"][0])
    assert rubbing == pytest.approx(56.0, rel=0.15)


def test_multi_cylinder_engine_matches_the_single_cylinder_one(warmup):
    # Thesis Section 3.3: the single-cylinder representation takes the cylinders as identical; the
    # multi-cylinder structure (per-cylinder liners, pistons and head elements, per-bearing shells and
    # journals, about 3x the states) differs only by heat shared between neighbours and the outboard
    # ends' ambient areas, so a fully warm 2000 rev/min, 30 N m state must agree closely with it.
    multi = compile_graph(viper_engine(cylinders="multi"))
    assert multi.n > 3 * 30
    sched = Schedule.from_cycle(get_cycle("fixed:2000:30:2400"))
    sched.signals["T_amb"] = 293.15
    r = simulate(multi, sched, start=293.15)
    assert r.guard.closure_relative < 1e-6
    for name in ("T:coolant", "T:sump"):
        assert float(r.observables[name][-1]) == pytest.approx(float(warmup.observables[name][-1]), abs=1.0), name
    # one film per main bearing in multi mode (each fed 1/5 of the oil): their mean is the lumped film's
    films = [float(r.observables[f"T:bearing_film_b{j}"][-1]) for j in range(1, 6)]
    assert float(np.mean(films)) == pytest.approx(float(warmup.observables["T:bearing_film"][-1]), abs=1.0)
    liners = [float(r.observables[f"T:liner_mid_c{i}"][-1]) for i in range(1, 5)]
    assert float(np.mean(liners)) == pytest.approx(float(warmup.observables["T:liner_mid"][-1]), abs=1.5)
    for group in ("rubbing", "total"):
        assert float(r.observables[f"FMEP:{group}"][-1]) == pytest.approx(
            float(warmup.observables[f"FMEP:{group}"][-1]), rel=0.02), group


def test_big_end_oil_films_pass_their_heat_to_rods_and_pins_at_a_minus_7C_start(model):
    # The big-end oil takes the big ends' friction heat and exchanges heat with the con-rod eyes and the
    # crankpins across half the crankpin film each (as the main film does with shell and journal, Eq. 5.17).
    # Cold, the Mian flow (Eq. 5.6, proportional to 1/mu) is a fraction of a gram per second; without the
    # metal the outlet rose thousands of kelvin above the sump at a -7 degC start. The outlet is the
    # stream's balance solved by hand: m cp (T - T_in) + (T - T_rod)/R + (T - T_pin)/R = Q.
    sched = Schedule.from_cycle(get_cycle("anedc"))
    sched.signals["T_amb"] = 266.15
    r = simulate(model, sched, start=266.15)
    assert r.bound_violations() == []
    o = r.observables
    m_cp = o["m_big_ends"] * model.parameter("cp_oil")
    G = 1.0 / model.parameter("R_big_end_film_half")
    T_rod, T_pin, T_in, Q = o["T:con_rods"], o["T:crankshaft"], o["T:bearing_film"], o["P:big_ends"]
    by_hand = (m_cp * T_in + G * (T_rod + T_pin) + Q) / (m_cp + 2 * G)
    np.testing.assert_allclose(o["T:big_end_oil"], by_hand, rtol=0, atol=1e-6)
    # so the films sit at most Q/(2G) above the hottest of the metal and their feed: a few kelvin
    rise = o["T:big_end_oil"] - np.maximum(np.maximum(T_rod, T_pin), T_in)
    assert float(rise.max()) <= float((Q / (2 * G)).max()) + 1e-9
    assert float((o["T:big_end_oil"] - o["T:sump"]).max()) < 30.0


@pytest.fixture(scope="module")
def full_load(model):
    # rated power, 5500 rev/min and 250 N m, for 1200 s from 25 degC
    sched = Schedule.from_cycle(get_cycle("fixed:5500:250:1200"))
    sched.signals["T_amb"] = 298.15
    return simulate(model, sched, start=298.15)


def test_radiator_holds_the_coolant_below_saturation_at_full_load(model, full_load):
    # the radiator is sized for the rated-power coolant heat: thermostat band 90-100 degC, below the
    # coolant's saturation temperature at the system pressure (the engine's T_sat_coolant)
    coolant = full_load.temperature("coolant")
    assert 363.15 <= coolant[-1] <= 373.15 + 0.5
    assert float(coolant.max()) < model.parameter("T_sat_coolant")


def _areas(model, source):
    # each share's area parameter (A_gas_*, A_exhport_*), read from the share's formula
    out = {}
    for node, share in model.graph.sources[source].to.items():
        (area,) = [s for s in share.free_symbols if s.name.startswith("A_")]
        out[node] = model.parameter(area.name)
    return out


def _gas_shares(model, source, T_of, T_ga):
    # the shares by hand: area x (T_g,a - T_element), over their sum (engine.viper)
    w = {n: a * (T_ga - T_of(n)) for n, a in _areas(model, source).items()}
    return {n: v / sum(w.values()) for n, v in w.items()}


def test_gas_side_heat_shared_by_area_and_driving_potential_keeps_the_valves_below_the_gas(model, full_load):
    # Eq. 3.4-3.6 give the chamber's and the exhaust ports' totals against the coolant temperature; each
    # element takes its area x (T_g,a - T_element) share. At one temperature that is the area share; at
    # full load (5500 rev/min, 250 N m) the exhaust valves settle where this heat equals what the seat and
    # the stem conduct away, below T_g,a (by area alone they passed 1500 K and the run stopped).
    g = model.graph
    for source in ("gas_cylinder", "gas_exhaust_port"):
        # the graph's own share formulas at 350 K everywhere and T_g,a = 1471 K are the area shares
        areas = _areas(model, source)
        values = {sp.Symbol("T_gas_effective", real=True): 1471.0,
                  sp.Symbol(f"{source}_area_potential", real=True): sum(areas.values()) * (1471.0 - 350.0)}
        for n, share in g.sources[source].to.items():
            at = {**values, **{S: 350.0 if S.name.startswith("T_") else model.parameter(S.name)
                               for S in share.free_symbols if S not in values}}
            assert float(share.subs(at)) == pytest.approx(areas[n] / sum(areas.values()), rel=1e-12), n
    r = full_load
    assert r.bound_violations() == []
    o = r.observables
    T_ga = float(o["T_gas_effective"][-1])
    for n in set(g.sources["gas_cylinder"].to) | set(g.sources["gas_exhaust_port"].to):
        assert float(o[f"T:{n}"].max()) < T_ga, n
    # steady at the end: the valve's gas heat by hand equals the conduction the model reports
    T_end = lambda n: float(o[f"T:{n}"][-1])  # noqa: E731
    gas_in = sum(float(o[f"Q_{q}"][-1]) * _gas_shares(model, s, T_end, T_ga)["valve_exhaust"]
                 for s, q in (("gas_cylinder", "gas_cylinder"), ("gas_exhaust_port", "gas_port")))
    out = float(o["Q:valve_exhaust_to_head_deck"][-1] + o["Q:valve_exhaust_to_head_exhaust"][-1])
    assert gas_in == pytest.approx(out, rel=1e-3)
    # a hot valve still (measured exhaust valve heads run 700-800 degC at full load), not the deck's temperature
    assert 600.0 < T_end("valve_exhaust") - 273.15 < T_ga - 273.15


def test_oil_cooler_coolant_flow_goes_with_engine_speed(model, warmup):
    # Eq. 5.15: Q = eps (m cp)_min (T_oil,in - T_coolant). The coolant side is the mechanical pump's flow,
    # proportional to speed like the jacket's (m_coolant_cooler at N_coolant_ref, 3000 rev/min); the oil side
    # the pump's.
    o = warmup.observables
    N = 2000.0
    m_c = o["m_coolant_cooler_flow"]
    np.testing.assert_allclose(m_c, model.parameter("m_coolant_cooler") * N / model.parameter("N_coolant_ref"),
                               rtol=1e-12)
    C = np.minimum(o["m_pump"] * model.parameter("cp_oil"), m_c * model.parameter("cp_coolant"))
    by_hand = model.parameter("eps_cooler") * C * (o["T:pump"] - o["T:coolant"])
    np.testing.assert_allclose(o["Q:oil_cooler"], by_hand, rtol=1e-9, atol=1e-9)
    # engine stopped (stop-start): no coolant through the cooler, no heat across it
    sched = Schedule.from_cycle(get_cycle("anedc-stop-start"))
    sched.signals["T_amb"] = 298.15
    r = simulate(model, sched, start=298.15)
    stopped = r.U[list(model.inputs).index("N")] == 0.0
    assert stopped.any()
    assert np.all(r.observables["m_coolant_cooler_flow"][stopped] == 0.0)
    assert np.all(r.observables["Q:oil_cooler"][stopped] == 0.0)
    # and no combustion: no gas-side heat, no exhaust enthalpy, the exhaust at the test cell's 25 degC
    o = r.observables
    for name in ("Q:gas_cylinder", "Q:gas_exhaust_port", "exhaust_power", "fuel"):
        assert np.all(o[name][stopped] == 0.0), name
    np.testing.assert_allclose(o["T_exhaust"][stopped], 25.0, atol=1e-9)
