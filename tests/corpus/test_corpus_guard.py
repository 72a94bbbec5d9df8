"""The conservation guard: every run checks its energy closure and bounds; strict mode (the suite's) raises.

Reference values are hand calculations on one lumped mass (C dT/dt = P - (T - T_amb)/R).
"""

import json

import numpy as np
import pytest

from thermograph.compile import compile_graph
from thermograph.errors import SimulationError
from thermograph.graph import EngineGraph
from thermograph.simulate import guard, simulate


def _mass(power=100.0, capacity=1000.0, R=0.5):
    g = EngineGraph("one_mass")
    g.solid("mass", capacity)
    g.boundary("ambient", 293.15)
    g.resistance("air", "mass", "ambient", R)
    g.source("heater", power, "mass")
    return g


class _Leaky:
    """A compiled model whose balances gain 10 W at ``mass`` that no energy integral sees (a compiler bug)."""

    def __init__(self, model):
        self._m = model

    def __getattr__(self, name):
        return getattr(self._m, name)

    def rhs(self, t, z, u, s):
        dz = np.array(self._m.rhs(t, z, u, s), dtype=float)
        dz[self._m.states.index("mass")] += 10.0 / 1000.0  # 10 W into C = 1000 J/K
        return dz


def test_the_suite_runs_strict():
    # tests/conftest.py sets it for every test and subprocess
    assert guard.strict_mode()


def test_a_closing_run_passes_and_says_so():
    r = simulate(compile_graph(_mass()), None, 200.0, start=293.15)
    assert r.guard.ok and r.guard.closes and r.guard.bounds == ()
    assert r.guard.closure_relative <= 1e-6
    doc = r.summary()["guard"]
    assert doc["ok"] is True and doc["strict"] is True and doc["tolerance"] == 1e-6
    json.dumps(doc)  # summary documents are JSON


def test_strict_mode_trips_on_an_energy_leak():
    # 10 W for 100 s that no integral sees: 1 kJ missing against a throughput of ~2 x 10 kJ (100 W heater)
    leaky = _Leaky(compile_graph(_mass()))
    with pytest.raises(SimulationError, match=r"^t = 100\.000 s: run of one_mass fails the conservation guard "
                                              r"\(THERMOGRAPH_STRICT=1\): the energy audit does not close: "
                                              r"closure 0\.0\d+ of the throughput") as info:
        simulate(leaky, None, 100.0, start=293.15)
    assert info.value.partial is not None and info.value.partial.time[-1] == 100.0


def test_without_strict_mode_the_failure_is_recorded_not_raised(monkeypatch):
    monkeypatch.setenv(guard.STRICT_ENV, "0")
    r = simulate(_Leaky(compile_graph(_mass())), None, 100.0, start=293.15)
    assert not r.guard.ok and not r.guard.closes
    # the missing 1 kJ against storage ~10 kJ + heater 10 kJ + loss: a few percent, far above 1e-6
    assert 0.01 < r.guard.closure_relative < 0.1
    s = r.summary()["guard"]
    assert s["ok"] is False and s["strict"] is False


def test_strict_mode_trips_on_a_temperature_bound():
    # 1 MW into 1000 J/K: +1000 K/s (the loss through 10 K/W is < 0.03 %), so 1500 K is passed after 1.2 s and the
    # first output sample beyond it, t = 2 s, is at 293.15 + 2000 = 2293 K
    m = compile_graph(_mass(power=1e6, R=10.0))
    with pytest.raises(SimulationError, match=r"physical bound violated: node mass at 229[23]\.\d K at t = 2\.0 s "
                                              r"\(bounds 150\.0-1500\.0 K\)"):
        simulate(m, None, 5.0, start=293.15)


def test_strict_mode_trips_on_a_negative_mass_flow():
    import sympy as sp
    from thermograph.simulate import Schedule, Series
    m_pump = sp.Symbol("m_pump", real=True)
    g = EngineGraph("backflow")
    g.input("m_pump", "kg/s", nominal=0.05)
    g.fluid("sump", 10000.0, 2000.0)
    g.stream("gallery", 2000.0)
    g.boundary("ambient", 293.15)
    g.resistance("air", "sump", "ambient", 1.0)
    g.convection("wall", "gallery", "ambient", area=0.1, h=100.0)
    # the pump runs backwards from 50 s on (a measured trace through zero): in = out at the gallery, so the
    # graph is valid, but a negative flow is unphysical; at 60 s the ramp 0.05 - 0.001 t is at -0.01 kg/s
    g.flow("pump", "sump", "gallery", m_pump)
    g.flow("back", "gallery", "sump", m_pump)
    sched = Schedule({"m_pump": Series(np.array([0.0, 60.0]), np.array([0.05, -0.01]), "linear")})
    with pytest.raises(SimulationError, match=r"physical bound violated: flow pump negative \(-0\.01 kg/s\) at "
                                              r"t = 60\.0 s"):
        simulate(compile_graph(g), sched, 60.0, start=293.15)


def test_strict_mode_trips_on_an_output_that_is_not_finite():
    # an output (it heats nothing) that is the log of a quantity reaching zero at 50 s: the run integrates,
    # the reports would show nan, so the guard names it and the time it goes wrong
    import sympy as sp
    g = _mass()
    T = sp.Symbol("T_mass", real=True)
    g.signal("log_margin", sp.log(sp.Max(0, 340.0 - T)), "-")
    m = compile_graph(g)
    with pytest.raises(SimulationError, match=r"physical bound violated: output log_margin is not finite from "
                                              r"t = \d+\.\d s"):
        simulate(m, None, 2000.0, start=293.15)


def test_a_nan_closure_does_not_close():
    assert not guard.GuardReport(float("nan")).closes


def test_the_batch_guard_names_the_failing_variants():
    # two variants of 3 nodes: the first closes and stays in bounds, the second leaks and its node b peaks at 1600 K
    states = ("a", "b", "c")
    peak = np.array([[400.0, 500.0, 300.0], [400.0, 1600.0, 300.0]])
    final = np.array([[350.0, 450.0, 300.0], [350.0, 1400.0, 300.0]])
    problems = guard.check_variants(np.array([1e-9, 2e-3]), peak, final, states, [{"h": 5.0}, {"h": 10.0}])
    assert problems == ["h = 10: the energy audit does not close (0.002 of the throughput)",
                        "h = 10: node b leaves 150.0-1500.0 K (peak 1600.0 K, final 1400.0 K)"]
    with pytest.raises(SimulationError, match=r"^2 problem\(s\) of the conservation guard \(THERMOGRAPH_STRICT=1\): "
                                              r"h = 10: the energy audit does not close"):
        guard.enforce_variants(np.array([1e-9, 2e-3]), peak, final, states, [{"h": 5.0}, {"h": 10.0}])
    # a variant run without its audit (NaN closure) does not pass either
    assert guard.check_variants(np.array([np.nan]), peak[:1], final[:1], states, [{}]) == [
        "variant 0: the energy audit does not close (nan of the throughput)"]


def test_a_sweep_is_guarded_and_writes_its_files_atomically(tmp_path, capsys, monkeypatch):
    from corpus_builders import run_cli, workbook
    out = tmp_path / "out"
    argv = ["sweep", str(workbook(tmp_path)), "--vary", "C_m=500:1000:2", "--serial", "--cycle", "fixed:1500:40:60",
            "--start", "20", "--out", str(out), "--quiet"]
    assert run_cli(argv, capsys)[0] == 0
    doc = json.loads((out / "sweep.json").read_text())
    assert doc["guard"] == {"ok": True, "problems": []} and len(doc["variants"]) == 2
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert sorted(before) == ["sweep.csv", "sweep.json"]
    import thermograph.report.files as files
    real = files.atomic_write_text

    def ctrl_c_on_json(path, text):
        if "sweep.staged.json" in str(path):
            raise KeyboardInterrupt
        return real(path, text)
    monkeypatch.setattr(files, "atomic_write_text", ctrl_c_on_json)
    code, err = run_cli(argv[:3] + ["C_m=600:900:2"] + argv[4:], capsys)
    assert code == 130 and {p.name: p.read_bytes() for p in out.iterdir()} == before
