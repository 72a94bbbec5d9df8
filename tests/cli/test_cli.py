"""The command line: outputs of `run`, `equations`, and user errors as exit code 2 without a traceback."""

import json

import pytest

from thermograph.cli import main


def test_run_demo_writes_the_four_outputs(tmp_path, capsys):
    code = main(["run", "demo", "--cycle", "fixed:1500:40:600", "--start", "20", "--out", str(tmp_path), "--quiet"])
    assert code == 0
    for name in ("timeseries.csv", "summary.json", "report.html", "audit.xlsx"):
        assert (tmp_path / name).stat().st_size > 0
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["duration_s"] == 600.0
    assert s["energy"]["closes"] and s["energy"]["closure_relative"] < 1e-6
    # brake work of a fixed point is exact: 2 pi N/60 T t
    assert s["energy"]["brake"] == pytest.approx(2 * 3.141592653589793 * 1500 / 60 * 40 * 600 / 1e3, rel=1e-9)
    header = (tmp_path / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert header[0] == "time_s" and "T:sump" in header and "FMEP:total" in header and "N" in header
    html = (tmp_path / "report.html").read_text()
    assert "Energy closure" in html and "closes to better than 1e-6" in html
    assert capsys.readouterr().err == ""  # --quiet


def test_run_prints_when_the_first_key_nodes_reach_90_degC(tmp_path, capsys):
    assert main(["run", "demo", "--cycle", "fixed:1500:40:600", "--start", "20", "--out", str(tmp_path)]) == 0
    s = json.loads((tmp_path / "summary.json").read_text())
    first = list(s["warm_up"]["nodes"].items())[:2]
    want = ", ".join(f"{n} not reached" if d["reached_s"]["90"] is None else f"{n} after {d['reached_s']['90']:.0f} s"
                     for n, d in first)
    assert f"thermograph: 90 degC: {want}\n" in capsys.readouterr().err


def test_run_with_scipys_bdf_gives_the_same_answer(tmp_path):
    # --method cross-checks the default Rosenbrock-W stepper against scipy's BDF: same fuel and friction to
    # their tolerances (1e-5 and 1e-6 relative per step), the method named in summary.json
    out = {}
    for method in ("ROS34PW2", "BDF"):
        d = tmp_path / method
        assert main(["run", "demo", "--cycle", "anedc", "--out", str(d), "--quiet", "--method", method]) == 0
        out[method] = json.loads((d / "summary.json").read_text())
        assert out[method]["solver"]["method"] == method
    a, b = out["ROS34PW2"], out["BDF"]
    assert a["energy"]["friction"] == pytest.approx(b["energy"]["friction"], rel=1e-4)
    assert a["final"]["T_degC"]["sump"] == pytest.approx(b["final"]["T_degC"]["sump"], abs=0.01)


def test_the_run_methods_of_the_cli_are_simulates():
    from thermograph.cli import RUN_METHODS
    from thermograph.simulate.run import METHODS
    assert RUN_METHODS == METHODS


def test_equations_text_and_latex(capsys):
    assert main(["equations", "demo", "--node", "gallery"]) == 0
    out = capsys.readouterr().out
    assert "energy balance of stream node gallery" in out and "closed form: T_gallery" in out
    assert main(["equations", "demo", "--node", "bearing_film", "--format", "latex"]) == 0
    assert "% energy balance of film node bearing_film" in capsys.readouterr().out


@pytest.mark.parametrize("argv, message", [
    (["equations", "demo", "--node", "galery"], r"no node named 'galery' \(did you mean gallery"),
    (["run", "demo", "--cycle", "nosuch"], r"unknown cycle"),
    (["run", "demo", "--start", "warm"], r"--start must be cold, hot or a temperature"),
    (["run", "missing.xlsx"], r"missing.xlsx: no such workbook"),
    (["run", "engine.txt"], r"expected an engine workbook"),
    (["new", "engine.xls"], r"engine.xls: an engine workbook is an .xlsx file"),
    # a 1e7 s run at 1 s outputs would need tens of GB: refused before it runs (8 h took 583 MB)
    (["run", "demo", "--cycle", "fixed:2000:30:1e7"], r"runs are limited to 500000 s"),
    (["diagnose", "demo", "--measurements", "m.csv", "--force"], r"--force overwrites the patched workbook of "
                                                                 r"--apply; without --apply there is none"),
    (["equations", "demo", "--term", ""], r"--term needs a name; without --term every node's balance is printed"),
    (["equations", "demo", "--node", " "], r"--node needs a name"),
])
def test_user_errors_exit_2_with_one_message(argv, message, capsys, tmp_path):
    assert main(argv + (["--out", str(tmp_path)] if argv[0] == "run" else [])) == 2
    err = capsys.readouterr().err
    assert err.startswith("thermograph: error: ")
    assert "Traceback" not in err
    import re
    assert re.search(message, err)


def test_outputs_never_replace_an_input_file(tmp_path, capsys):
    # a workbook called audit.xlsx, a cycle file called timeseries.csv, or measurements called timeseries.csv
    # in the output folder: refused before the run, the file's bytes unchanged
    import hashlib
    import shutil
    from pathlib import Path
    from thermograph.engine.demo import demo_engine
    from thermograph.sheets.workbook import write_workbook

    def digest(p):
        return hashlib.sha256(Path(p).read_bytes()).hexdigest()

    book = write_workbook(demo_engine(), tmp_path / "audit.xlsx")
    cycle = tmp_path / "timeseries.csv"
    cycle.write_text("time_s,N,torque\n0,1500,40\n60,1500,40\n")
    before = digest(book), digest(cycle)
    assert main(["run", str(book), "--cycle", "fixed:1500:40:60", "--out", str(tmp_path), "--quiet"]) == 2
    assert "would overwrite the input file" in capsys.readouterr().err
    assert main(["run", "demo", "--cycle", str(cycle), "--out", str(tmp_path), "--quiet"]) == 2
    assert "the output timeseries.csv would overwrite the input file" in capsys.readouterr().err
    meas = tmp_path / "m"
    meas.mkdir()
    shutil.copy(cycle, meas / "timeseries.csv")
    assert main(["compare", "demo", "--measurements", str(meas / "timeseries.csv"), "--out", str(meas),
                 "--quiet"]) == 2
    assert "would overwrite the input file" in capsys.readouterr().err
    assert (digest(book), digest(cycle)) == before and digest(meas / "timeseries.csv") == before[1]
    assert main(["run", "demo", "--out", "", "--quiet"]) == 2
    assert "--out is empty" in capsys.readouterr().err


def test_quiet_still_says_why_a_run_failed(tmp_path, capsys, monkeypatch):
    # the template's example engine without its radiator row has 5 W/K to the air against kW of heat: its hot
    # start is far beyond the physical bounds, so the run exits 1; --quiet hides progress, not the reason (the
    # tests' strict guard, which makes such a run an error, is off here as it is for users)
    import openpyxl
    monkeypatch.setenv("THERMOGRAPH_STRICT", "0")
    book = tmp_path / "t.xlsx"
    assert main(["new", str(book)]) == 0
    capsys.readouterr()
    wb = openpyxl.load_workbook(book)
    links = wb["Links"]
    (row,) = [r for r in range(2, links.max_row + 1) if links.cell(row=r, column=1).value == "radiator"]
    links.delete_rows(row)
    wb.save(book)
    code = main(["run", str(book), "--start", "hot", "--cycle", "fixed:2000:30:300", "--out", str(tmp_path / "o"),
                 "--quiet"])
    err = capsys.readouterr().err
    assert code == 1 and "physical bound violated" in err, err


def test_run_plunge_holds_the_coolant_to_the_trace_from_a_fully_warm_start(tmp_path, capsys):
    # the plunge cycle carries T_coolant_imposed: a 60 K fall from 90 degC at 300-315 s (engine.cycles.plunge);
    # run holds the bulk coolant to it (as the bulk-vs-local study does) and, with no --start, starts fully warm
    import csv
    assert main(["run", "viper", "--cycle", "plunge", "--out", str(tmp_path)]) == 0
    assert "imposes the coolant temperature" in capsys.readouterr().err
    rows = list(csv.DictReader((tmp_path / "timeseries.csv").open()))
    T = {int(float(r["time_s"])): float(r["T:coolant"]) for r in rows}
    F = {int(float(r["time_s"])): float(r["FMEP:total"]) for r in rows}
    assert T[0] == pytest.approx(90.0, abs=1.0)   # fully warm at the trace's 90 degC (0.5 s lag of the hold)
    assert T[315] == pytest.approx(30.0, abs=2.5)  # the trace's bottom, 90 - 60 degC
    assert F[330] > F[299] + 3.0                    # friction rises with the cold liner (thesis Section 4.8)
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["start"] == "hot" and s["energy"]["closes"]


def test_a_soak_start_names_the_nodes_that_keep_their_own_start_temperature(tmp_path, capsys):
    # Nodes 'initial' overrides the run's start (schema: "own start temperature, else the run's start"); a
    # --start soak says which nodes it does not reach, and they start where the workbook says
    import csv

    import openpyxl
    wb_path = tmp_path / "engine.xlsx"
    assert main(["new", str(wb_path)]) == 0
    wb = openpyxl.load_workbook(wb_path)
    ws = wb["Nodes"]
    head = [c.value for c in ws[1]]
    row = next(r for r in range(2, ws.max_row + 1) if ws.cell(r, head.index("name") + 1).value == "sump")
    ws.cell(row, head.index("initial [K]") + 1, 303.15)
    wb.save(wb_path)
    out = tmp_path / "out"
    assert main(["run", str(wb_path), "--start", "-7", "--cycle", "fixed:1500:20:10", "--out", str(out)]) == 0
    assert "own start temperature (Nodes 'initial'), not the soak: sump 30.0 degC" in capsys.readouterr().err
    first = next(csv.DictReader((out / "timeseries.csv").open()))
    assert float(first["T:sump"]) == pytest.approx(30.0) and float(first["T:block"]) == pytest.approx(-7.0)


def test_ambient_sets_the_test_cell_apart_from_a_warm_restart(tmp_path, capsys):
    # a warm engine (70 degC) restarted in a 25 degC cell: without --ambient the cell would be soaked at 70 too
    import csv
    args = ["run", "viper", "--start", "70", "--cycle", "fixed:1500:20:120"]
    assert main(args + ["--ambient", "25", "--out", str(tmp_path / "a")]) == 0
    assert main(args + ["--out", str(tmp_path / "b")]) == 0
    first = next(csv.DictReader((tmp_path / "a" / "timeseries.csv").open()))
    assert float(first["T:sump"]) == pytest.approx(70.0) and float(first["T:ambient"]) == pytest.approx(25.0)
    a, b = (json.loads((tmp_path / d / "summary.json").read_text()) for d in "ab")
    assert a["ambient_degC"] == pytest.approx(25.0) and b["ambient_degC"] == pytest.approx(70.0)
    # the cooler cell takes more heat from the engine's outer walls
    assert a["energy"]["ambient"] > b["energy"]["ambient"] + 1.0
    capsys.readouterr()
    assert main(args + ["--ambient", "-200", "--out", str(tmp_path / "c")]) == 2  # T_MIN is 150 K
    assert "ambient temperature -200 degC lies outside the physical bounds" in capsys.readouterr().err


def test_run_warns_beyond_the_engines_rated_range(tmp_path, capsys):
    # VIPER's Operating sheet: 340 N m full load (177 kW version), 6500 rev/min; 900 N m is 56 bar BMEP
    assert main(["run", "viper", "--cycle", "fixed:2000:900:30", "--out", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    assert "warning: the cycle asks for torque up to 900 N m, beyond the engine's rated 340 N m" in err
    s = json.loads((tmp_path / "summary.json").read_text())
    assert any("beyond the engine's rated 340 N m" in n for n in s["notes"])
    assert main(["run", "viper", "--cycle", "fixed:2000:30:30", "--out", str(tmp_path / "in")]) == 0
    assert "rated" not in capsys.readouterr().err


def test_without_dask_the_batches_run_here_with_a_note(tmp_path, capsys, monkeypatch):
    # `pip install .` has no Dask (the [dask] extra): sweep and diagnose fall back to serial instead of failing
    import importlib.util
    import json
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "distributed" else real(name, *a))
    assert main(["sweep", "demo", "--vary", "h_ambient=5:15:2", "--cycle", "fixed:2000:30:60",
                 "--out", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    assert "thermograph: Dask is not installed (pip install 'thermograph[dask]' for a local cluster): running the " \
           "batches here, one after the other" in err
    assert json.loads((tmp_path / "sweep.json").read_text())["scheduler"] == "serial"
    # an address asked for still needs Dask, and says so
    import thermograph.simulate.sweep as sw
    monkeypatch.setattr(sw, "dask_client", lambda *a, **k: (_ for _ in ()).throw(
        sw.ThermographError("distributed runs need Dask: pip install 'thermograph[dask]' (or run serially: --serial)")))
    assert main(["sweep", "demo", "--vary", "h_ambient=5:15:2", "--cycle", "fixed:2000:30:60", "--scheduler",
                 "tcp://10.0.0.1:8786", "--out", str(tmp_path / "b")]) == 2
    assert "distributed runs need Dask" in capsys.readouterr().err


def test_a_failed_command_leaves_no_empty_folder_it_made(tmp_path, capsys, monkeypatch):
    # the sweep fails after its output folder was made: the folders it made go, a folder that was there stays
    import thermograph.simulate.sweep as sw
    from thermograph.errors import SimulationError

    def fails(*args, **kwargs):
        raise SimulationError("the balance of film node f has no solution", location="t = 0.000 s")
    monkeypatch.setattr(sw, "sweep", fails)
    bad = ["sweep", "demo", "--vary", "h_ambient=5:15:2", "--serial", "--cycle", "fixed:2000:30:60", "--quiet"]
    assert main(bad + ["--out", str(tmp_path / "new" / "deeper")]) == 2
    assert "no solution" in capsys.readouterr().err and not (tmp_path / "new").exists()
    (tmp_path / "kept").mkdir()
    assert main(bad + ["--out", str(tmp_path / "kept" / "sweep")]) == 2
    assert (tmp_path / "kept").is_dir() and not (tmp_path / "kept" / "sweep").exists()
    (tmp_path / "kept" / "sweep").mkdir()  # an existing (empty) output folder is the user's: kept
    assert main(bad + ["--out", str(tmp_path / "kept" / "sweep")]) == 2
    assert (tmp_path / "kept" / "sweep").is_dir()


def test_a_workbooks_vehicle_sets_the_nedc_based_cycles(tmp_path, capsys):
    # Operating vehicle_* rows describe the car the aNEDC is computed for; the run's brake work is that cycle's
    # (2 pi N/60 T integrated), less than for the VIPER's heavier Jaguar XF, and summary.json names the car
    import numpy as np

    from thermograph.engine.cycles import get_cycle
    from thermograph.engine.demo import demo_engine
    from thermograph.engine.vehicle import VIPER_XF, vehicle_from_operating
    from thermograph.sheets.workbook import read_workbook, write_workbook
    g = demo_engine()
    op = {"vehicle_name": "a 1300 kg test car", "vehicle_mass_kg": 1300}
    g.metadata["operating"] = dict(op)
    path = write_workbook(g, tmp_path / "car.xlsx")
    assert read_workbook(path).metadata["operating"].items() >= op.items()  # the rows round-trip
    assert main(["run", str(path), "--cycle", "anedc", "--out", str(tmp_path / "car"), "--quiet"]) == 0
    assert main(["run", "demo", "--cycle", "anedc", "--out", str(tmp_path / "xf"), "--quiet"]) == 0
    car, xf = (json.loads((tmp_path / d / "summary.json").read_text()) for d in ("car", "xf"))
    assert car["vehicle"] == "a 1300 kg test car" and xf["vehicle"] == VIPER_XF.name
    assert car["vehicle_rows"] == op and "vehicle_rows" not in xf  # what the workbook changed
    cycle = get_cycle("anedc", vehicle=vehicle_from_operating(op))
    t = np.arange(0.0, cycle.t_end + 0.01, 0.05)
    expected = np.trapezoid(2 * np.pi * cycle.value("N", t) / 60 * np.maximum(cycle.value("torque", t), 0), t) / 1e3
    assert car["energy"]["brake"] == pytest.approx(expected, rel=2e-3)
    assert car["energy"]["brake"] < 0.9 * xf["energy"]["brake"]
    assert "for a 1300 kg test car" in (tmp_path / "car" / "report.html").read_text()


@pytest.mark.parametrize("argv", [["run", "demo", "--rtol", "-1"], ["run", "demo", "--atol", "0"],
                                  ["sweep", "demo", "--vary", "h_ambient=5:10:2", "--workers", "0"]])
def test_tolerances_and_worker_counts_must_be_above_zero(argv, capsys):
    # refused by the argument parser (exit 2) before anything runs: a negative rtol had run and been reported
    with pytest.raises(SystemExit) as stop:
        main(argv)
    assert stop.value.code == 2 and "must be above 0" in capsys.readouterr().err


def test_a_run_whose_coolant_passes_its_saturation_temperature_is_cautioned(tmp_path, capsys):
    # the CVH's T_sat_coolant is 119 degC; a 130 degC soak puts the coolant above it, where the model keeps a liquid
    assert main(["run", "cvh", "--cycle", "fixed:2000:30:60", "--start", "130", "--out", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    s = json.loads((tmp_path / "summary.json").read_text())
    assert any("above its saturation temperature T_sat_coolant = 119 degC" in c for c in s["cautions"])
    assert "running fixed:2000:30:60 from 130 degC" in err
    assert main(["run", "cvh", "--cycle", "fixed:2000:30:60", "--start", "90", "--out", str(tmp_path / "b"),
                 "--quiet"]) == 0
    assert json.loads((tmp_path / "b" / "summary.json").read_text())["cautions"] == []


def test_a_run_that_stops_says_when_its_fuel_loop_had_failed(tmp_path, capsys, monkeypatch):
    # a 6-cylinder CVH at 6000 rev/min and 250 N m from -30 degC: the friction extrapolated to oil ~850 x as viscous
    # as at 90 degC (Vogel, Table 4.4) asks an indicated load the fuel-pumping loop cannot meet, and the gas-side
    # heat of its diverged fuel flow stops the solver; the error says both, and keeps the results up to then
    from thermograph.cli import main
    from thermograph.engine.generate import generate
    from thermograph.sheets.workbook import write_workbook
    monkeypatch.setenv("THERMOGRAPH_STRICT", "0")
    path = write_workbook(generate("cvh", {"NUM_CYL": 6})[0], tmp_path / "i6.xlsx")
    code = main(["run", str(path), "--cycle", "fixed:6000:250:300", "--start", "-30", "--out", str(tmp_path / "o"),
                 "--quiet"])
    err = capsys.readouterr().err
    assert code != 0 and "the solver stopped" in err and "The fuel-pumping loop (Eq. 3.37, 6.4-6.6) had not" in err
    assert (tmp_path / "o" / "timeseries.csv").exists()
