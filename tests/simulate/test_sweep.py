"""Parameter sweeps (thermograph.simulate.sweep): grid, serial run, and a Dask LocalCluster giving the same numbers.

References: the steady state of a heated mass, T = T_amb + Q / (h A), reached after
many time constants; the serial sweep itself for the distributed one (same chunks,
same code: identical floats).
"""

import numpy as np
import pytest
import sympy as sp

from thermograph.compile import compile_graph
from thermograph.errors import ThermographError
from thermograph.graph import EngineGraph
from thermograph.simulate import Schedule
from thermograph.simulate.sweep import grid, parse_varies, parse_vary, sweep, validate_values

T_AMB = 293.15


def _model():
    g = EngineGraph("heated")
    g.input("T_amb")
    g.solid("mass", g.parameter("C", 200.0, "J/K"))
    g.boundary("ambient", sp.Symbol("T_amb", real=True))
    g.convection("to_air", "mass", "ambient", area=g.parameter("A", 0.5, "m^2"), h=g.parameter("h", 10.0, "W/(m^2 K)"))
    g.source("heater", g.parameter("Q", 100.0, "W"), "mass")
    g.parameter("hA", sp.Symbol("h", real=True) * sp.Symbol("A", real=True), "W/K")
    return compile_graph(g)


def test_varied_values_are_checked_like_workbook_values():
    # a negative convection coefficient or a parameter given twice is refused before anything runs
    from thermograph.engine.demo import demo_engine
    g = demo_engine()
    validate_values(g, parse_varies(["h_ambient=5:20:4"]))  # physical values pass
    with pytest.raises(ThermographError,
                       match=r"(?s)--vary h_ambient = -5: .*link sump_air: h must be positive, found -5"):
        validate_values(g, parse_varies(["h_ambient=-5:20:2"]))
    with pytest.raises(ThermographError, match=r"--vary h_ambient is given twice"):
        parse_varies(["h_ambient=5:20:2", "h_ambient=1:2:2"])
    with pytest.raises(ThermographError, match=r"COUNT 1 is a single value"):
        parse_vary("h_ambient=5:20:1")
    assert list(parse_vary("h_ambient=5:5:1")[1]) == [5.0]


def test_a_name_a_sweep_cannot_vary_is_refused_before_its_values():
    from thermograph.engine.demo import demo_engine
    g = demo_engine()
    with pytest.raises(ThermographError, match=r"^--vary h_ambiant: no parameter 'h_ambiant' in .*; did you mean "
                                               r"h_ambient"):
        validate_values(g, parse_varies(["h_ambiant=5:20:4"]))
    with pytest.raises(ThermographError, match=r"--vary N: N is an input of the cycle, not a parameter; a fixed "
                                               r"point sets it with --cycle fixed:RPM:NM:SECONDS"):
        validate_values(g, parse_varies(["N=1000:2000:2"]))
    with pytest.raises(ThermographError, match=r"cannot vary hA: it is a formula"):
        validate_values(_model().graph, parse_varies(["hA=1:2:2"]))
    # another input is set over time by a cycle file, not by fixed:RPM:NM:SECONDS; a signal is a formula
    g.input("P_heater", "W", nominal=0.0)
    g.signal("T_out", 300.0, "K")
    with pytest.raises(ThermographError, match=r"--vary P_heater: P_heater is an input of the cycle, not a "
                                               r"parameter; a cycle CSV with a P_heater column \(time_s,N,torque,"
                                               r"P_heater\) sets it"):
        validate_values(g, parse_varies(["P_heater=0:1000:2"]))
    with pytest.raises(ThermographError, match=r"--vary T_out: T_out is a signal, computed from other quantities, "
                                               r"not a parameter"):
        validate_values(g, parse_varies(["T_out=300:400:2"]))


def test_counts_take_whole_values_and_a_generated_layout_is_not_varied():
    g = _model().graph
    g.parameter("NUM_CYL", 4)
    validate_values(g, parse_varies(["NUM_CYL=3:6:4"]))  # 3, 4, 5, 6 cylinders: each a whole engine
    with pytest.raises(ThermographError, match=r"--vary NUM_CYL = 3\.5: NUM_CYL counts or codes something and "
                                               r"takes whole values"):
        validate_values(g, parse_varies(["NUM_CYL=3:4:3"]))
    g.metadata["operating"] = {"structural": "NUM_CYL=4; NUM_BEARINGS=5"}  # a multi-cylinder workbook's rows
    with pytest.raises(ThermographError, match=r"--vary NUM_CYL: the rows of this multi-cylinder workbook were "
                                               r"generated for one NUM_CYL"):
        validate_values(g, parse_varies(["NUM_CYL=3:6:4"]))


def test_a_dimension_sweep_names_the_rows_that_do_not_follow_it():
    # generate sizes NUM_BEARINGS (NUM_CYL + 1), the sump oil, radiator, oil cooler flow and rated torque with
    # the cylinder count (engine/generate.py); a sweep of NUM_CYL in a workbook keeps its numbers, and says so,
    # while formula rows (NUM_JETS = NUM_CYL, N_cam_bearings) follow and are not listed
    from thermograph.engine.viper import viper_engine
    from thermograph.simulate.sweep import held_numbers
    g = viper_engine()
    held = held_numbers(g, {"NUM_CYL": [3, 4]})
    assert held[0] == "NUM_BEARINGS 5" and "OIL_VOL 0.0045 m^3" in held and "UA_radiator 1200 W/K" in held
    assert held[-1] == "the rated 340 N m (Operating max_torque_Nm)"
    assert not any(h.startswith(("NUM_JETS", "N_cam_bearings", "NUM_VALVES")) for h in held)
    # a bearing count written as a formula of the cylinders follows, so it is not listed
    g2 = g.with_parameters(NUM_BEARINGS=sp.Symbol("NUM_CYL", real=True) + 1)
    assert not any(h.startswith("NUM_BEARINGS") for h in held_numbers(g2, {"NUM_CYL": [3, 4]}))
    # the bore keeps the valves and crank sized for the VIPER's bore; a coefficient's sweep holds nothing back
    assert "IN_VALVE_DIA 0.035 m" in held_numbers(g, {"BORE": [0.085, 0.088]})
    assert held_numbers(g, {"h_mist": [40, 50]}) == []


def test_varied_values_print_as_typed():
    # linspace's 0.2 + 2 * 0.2 is 0.6000000000000001; the variant (and sweep.csv) hold 0.6
    assert list(parse_vary("eps_cooler=0.2:1.0:5")[1]) == [0.2, 0.4, 0.6, 0.8, 1.0]


def test_a_failing_batch_names_its_variants(monkeypatch):
    import thermograph.simulate.sweep as sw
    from thermograph.errors import SimulationError

    def fails(*args, **kwargs):
        raise SimulationError("the balance of film node f has no solution", location="t = 0.000 s")
    m = _model()
    monkeypatch.setattr(sw, "simulate_batch", fails)
    with pytest.raises(SimulationError, match=r"^t = 0\.000 s: the balance of film node f has no solution \(in a "
                                              r"batch of 3 variants: h = 5 \.\.\. 20, Q = 50; run one alone"):
        sweep(m, {"h": [5.0, 10.0, 20.0], "Q": [50.0]}, Schedule({"T_amb": T_AMB}), 10.0, scheduler="serial")


def test_parse_vary_and_grid():
    name, vals = parse_vary("h_ambient=5:20:4")
    assert name == "h_ambient" and np.allclose(vals, [5.0, 10.0, 15.0, 20.0])
    cells = grid({"a": [1.0, 2.0], "b": [10.0, 20.0, 30.0]})
    assert len(cells) == 6 and cells[0] == {"a": 1.0, "b": 10.0} and cells[1] == {"a": 1.0, "b": 20.0}
    with pytest.raises(ThermographError, match="NAME=START:STOP:COUNT"):
        parse_vary("h_ambient=5:20")
    with pytest.raises(ThermographError, match="COUNT must be at least 1"):
        parse_vary("h=1:2:0")


def test_serial_sweep_reaches_the_steady_states():
    m = _model()
    sched = Schedule({"T_amb": T_AMB})
    # time constant C / (hA) is at most 200 / 2.5 = 80 s: 3000 s is > 35 of them, so the end is the steady state
    res = sweep(m, {"h": [5.0, 10.0, 20.0], "Q": [50.0, 100.0]}, sched, 3000.0, start=T_AMB, scheduler="serial",
                chunk=4, output_dt=100.0)
    assert res.stats["tasks"] == 2 and len(res.variants) == 6
    for b, v in enumerate(res.variants):
        assert res.final[b, 0] == pytest.approx(T_AMB + v["Q"] / (v["h"] * 0.5), abs=1e-3)
    assert np.all(res.closure_relative < 1e-9)
    row = res.rows()[0]
    assert row["h"] == 5.0 and row["T_end:mass"] == pytest.approx(res.final[0, 0] - 273.15)


def test_local_cluster_gives_the_serial_numbers():
    m = _model()
    sched = Schedule({"T_amb": T_AMB})
    vary = {"h": np.linspace(4.0, 20.0, 5), "C": [100.0, 300.0]}
    serial = sweep(m, vary, sched, 500.0, start=T_AMB, scheduler="serial", chunk=3)
    # threads keep the test to a couple of seconds; the model still travels pickled through the scheduler
    dist = sweep(m, vary, sched, 500.0, start=T_AMB, scheduler="local", n_workers=2, processes=False, chunk=3)
    assert dist.scheduler == "local cluster" and dist.stats["tasks"] == 4
    np.testing.assert_array_equal(dist.final, serial.final)
    np.testing.assert_array_equal(dist.peak, serial.peak)
    assert dist.variants == serial.variants


def test_sweep_refuses_what_it_cannot_vary():
    m = _model()
    with pytest.raises(ThermographError, match="cannot vary 'nope'"):
        sweep(m, {"nope": [1.0]}, Schedule({"T_amb": T_AMB}), 10.0, scheduler="serial")
    with pytest.raises(ThermographError, match="hA: it is a formula"):
        sweep(m, {"hA": [1.0]}, Schedule({"T_amb": T_AMB}), 10.0, scheduler="serial")
    with pytest.raises(ThermographError, match="cannot reach the Dask scheduler"):
        sweep(m, {"h": [1.0]}, Schedule({"T_amb": T_AMB}), 10.0, scheduler="tcp://127.0.0.1:9",
              timeout=1.0)


def test_sweep_command_writes_one_row_per_variant(tmp_path):
    import csv
    import json

    from thermograph.cli import main
    code = main(["sweep", "demo", "--vary", "h_ambient=5:15:3", "--vary", "UA_radiator=300:600:2", "--serial",
                 "--cycle", "fixed:2000:30:120", "--out", str(tmp_path), "--quiet"])
    assert code == 0
    rows = list(csv.DictReader(open(tmp_path / "sweep.csv")))
    assert len(rows) == 6 and float(rows[-1]["h_ambient"]) == 15.0 and float(rows[-1]["UA_radiator"]) == 600.0
    info = json.load(open(tmp_path / "sweep.json"))
    assert info["scheduler"] == "serial" and info["stats"]["variants"] == 6
    # every column's unit: the varied parameters' from the workbook, temperatures in degC
    assert info["units"]["h_ambient"] == "W/(m^2 K)" and info["units"]["friction_kJ"] == "kJ"
    assert set(info["units"]) == set(rows[0]) and info["units"][next(k for k in rows[0] if "T_end:" in k)] == "degC"
    assert main(["sweep", "demo", "--vary", "h_ambient=5:15", "--serial", "--out", str(tmp_path)]) == 2


def test_each_variant_has_the_fuel_and_friction_work_of_its_own_run():
    # the reference is the ordinary run of the same workbook value: summary.json's fuel_g and friction work
    from pathlib import Path

    from thermograph.engine.cycles import get_cycle
    from thermograph.engine.sources import load_engine
    from thermograph.report.summary import engine_summary
    from thermograph.simulate import simulate
    g = load_engine(str(Path(__file__).parents[2] / "engines" / "viper.xlsx"))
    m = compile_graph(g)
    sched = Schedule.from_cycle(get_cycle("fixed:2000:30:120"))
    sched.signals["T_amb"] = 298.15
    res = sweep(m, {"eps_cooler": [0.2, 1.0]}, sched, 120.0, start=298.15, scheduler="serial")
    for b, eps in enumerate((0.2, 1.0)):
        s = engine_summary(simulate(m.with_parameters(eps_cooler=eps), sched, 120.0, start=298.15))
        assert res.fuel_g[b] == pytest.approx(s["fuel_g"], rel=1e-4)
        assert res.friction_kJ[b] == pytest.approx(s["friction"]["total_work_kJ"], rel=1e-4)
        assert res.rows()[b]["fuel_g"] == res.fuel_g[b]
    assert res.friction_kJ[1] != res.friction_kJ[0]  # the cooler changes the oil's temperature, so its friction


def test_each_variant_says_when_its_nodes_reach_90_degc():
    # C dT/dt = Q - hA (T - T_amb) from T_amb: T reaches T90 at t = -C/(hA) ln(1 - (T90 - T_amb) hA / Q),
    # if Q/(hA) > T90 - T_amb: h = 1 and 2 W/(m^2 K) settle 200 and 100 K above ambient and pass 90 degC after
    # 172 and 241 s; h = 10 settles 20 K above it and never does
    m = _model()
    res = sweep(m, {"h": [1.0, 2.0, 10.0]}, Schedule({"T_amb": T_AMB}), 600.0, start=T_AMB, scheduler="serial")
    T90, C, A, Q = 363.15, 200.0, 0.5, 100.0
    for b, h in enumerate((1.0, 2.0)):
        hA = h * A
        exact = -C / hA * np.log(1 - (T90 - T_AMB) * hA / Q)
        assert res.rows()[b]["t_90degC:mass"] == pytest.approx(exact, abs=0.05)  # 1 s samples, linear between
    assert res.rows()[2]["t_90degC:mass"] is None
