"""Solver choices agree; faults stop with the simulated time, the nodes and their last good values."""

import numpy as np
import pytest
import sympy as sp

from thermograph.compile import compile_graph
from thermograph.errors import SimulationError
from thermograph.graph import EngineGraph
from thermograph.simulate import Schedule, simulate


def _cooling():
    g = EngineGraph("cooling")
    g.solid("mass", 2000.0)
    g.solid("lid", 500.0)
    g.boundary("ambient", 293.15)
    g.convection("air", "mass", "ambient", area=0.5, h=10.0)
    g.resistance("contact", "mass", "lid", 0.5)
    return g


@pytest.mark.parametrize("method", ["BDF", "Radau", "LSODA"])
def test_scipy_methods_agree_with_the_default_stepper(method):
    m = compile_graph(_cooling())
    ref = simulate(m, None, 500.0, start={"mass": 373.15, "lid": 293.15}, rtol=1e-9, atol=1e-9)
    other = simulate(m, None, 500.0, start={"mass": 373.15, "lid": 293.15}, method=method, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(other.T, ref.T, rtol=1e-7)
    assert other.audit.closure_relative < 1e-6


def test_nan_stops_with_time_nodes_and_partial_results():
    # a source that becomes undefined once the lid passes 350 K (sqrt of a negative number)
    g = EngineGraph("faulty")
    g.solid("lid", 500.0)
    g.boundary("ambient", 293.15)
    g.resistance("air", "lid", "ambient", 0.05)
    T = sp.Symbol("T_lid", real=True)
    g.source("heater", 2000.0 * (1 + 1e-9 * sp.sqrt(350.0 - T)), "lid")
    m = compile_graph(g)
    with pytest.raises(SimulationError, match=r"t = \d+\.\d+ s: non-finite temperature derivatives at nodes lid; "
                                              r"last good values at t = .* lid 7\d\.\d+ degC; "
                                              r"not finite there: Q:heater$") as info:
        with np.errstate(invalid="ignore"):
            simulate(m, None, 2000.0, start=293.15)
    partial = info.value.partial
    assert partial is not None and len(partial.time) > 10
    assert partial.T[0].max() <= 350.0 + 1e-6
    # the lid heats at 4 K/s initially, so 350 K comes after about 14 s
    assert 10.0 < partial.time[-1] < 40.0


def test_step_inputs_restart_the_integrator():
    g = EngineGraph("step")
    g.input("P_heater", "W", nominal=0.0)
    g.solid("mass", 1000.0)
    g.boundary("ambient", 293.15)
    g.resistance("air", "mass", "ambient", 0.1)
    g.source("heater", sp.Symbol("P_heater", real=True), "mass")
    from thermograph.simulate import Series
    sched = Schedule({"P_heater": Series(np.array([0.0, 100.0, 200.0]), np.array([0.0, 500.0, 0.0]), "previous")})
    r = simulate(compile_graph(g), sched, 300.0, start=293.15, rtol=1e-10, atol=1e-10)
    # exact: T rises with tau = R C = 100 s towards +50 K between 100 s and 200 s, then decays
    tau = 100.0
    T200 = 293.15 + 50.0 * (1 - np.exp(-100.0 / tau))
    i200 = np.flatnonzero(r.time == 200.0)[0]
    assert r.T[0, i200] == pytest.approx(T200, rel=1e-9)
    assert r.T[0, -1] == pytest.approx(293.15 + (T200 - 293.15) * np.exp(-100.0 / tau), rel=1e-9)
    assert r.stats.segments == 3


def test_a_friction_row_that_turns_nan_is_named_not_the_film_it_spreads_to(tmp_path):
    # A Friction row =0.5*SQRT(400-T_sump) is finite at the reader's check points (263-375 K) and NaN once the
    # sump passes 400 K. Its NaN feeds FMEP_total, the fuel and the gas-side heat, and so the bearing film, whose
    # Newton solve failed first: the error had blamed the film. Now the row itself is named, with its cell.
    from pathlib import Path

    import openpyxl

    from thermograph.sheets.workbook import read_workbook
    wb = openpyxl.load_workbook(Path(__file__).resolve().parents[2] / "engines" / "viper.xlsx")
    ws = wb["Friction"]
    header = [str(c.value).split(" ")[0] for c in ws[1]]
    row = ws.max_row + 1
    for key, value in {"name": "bs", "group": "crankshaft", "fmep": "=0.5*SQRT(400-T_sump)",
                       "heat_to": "sump"}.items():
        ws.cell(row, header.index(key) + 1, value)
    # a 2 kW sump heater so that the sump passes 400 K within a short run
    ws = wb["Sources"]
    header = [str(c.value).split(" ")[0] for c in ws[1]]
    for key, value in {"name": "heater", "power": "=4000", "to": "sump"}.items():
        ws.cell(ws.max_row + 1 if key == "name" else ws.max_row, header.index(key) + 1, value)
    path = tmp_path / "nan_row.xlsx"
    wb.save(path)
    m = compile_graph(read_workbook(path))
    u = {"N": 2000.0, "torque": 30.0, "T_amb": 298.15}
    with pytest.raises(SimulationError) as info:
        simulate(m, Schedule({k: v for k, v in u.items() if k in m.inputs}), 1200.0, start=298.15)
    text = info.value.message
    culprits = text.split("not finite there: ", 1)[1]
    assert culprits.startswith(f"FMEP:bs (Friction!A{row})"), text
    assert "bearing_film has no solution" not in text
    partial = info.value.partial
    sump = partial.T[m.states.index("sump")]
    assert 395.0 < sump[-1] <= 400.0 + 1e-6  # it ran up to the edge of the row's domain
