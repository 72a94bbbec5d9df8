"""Runs that go wrong, through ``thermograph run``: a NaN-producing model, a run outside the physical bounds.

The corpus engine's m1 (C = 1000 J/K, R_wall = 0.1 K/W to air at 300 K) gets half of the source ``s``.
"""

import json

from corpus_builders import assert_user_error, cell, run_cli, workbook

RUN = ["--cycle", "fixed:1500:40:600", "--start", "20", "--quiet"]


def test_a_nan_stops_the_run_names_time_node_and_last_values_and_keeps_results(tmp_path, capsys):
    # 5 kW, half into m1: m1 heats at about 2.5 K/s towards 300 K + 2500 W x 0.1 K/W = 550 K and passes 400 K,
    # (126.85 degC), where SQRT(400 - T_m1) (a correlation used outside its range) becomes NaN; the source heats
    # m1 and m2, so both derivatives go NaN, and m1's last good value is just below 126.85 degC
    edit = cell("Sources", 2, 1, "=5000*(1+1E-9*SQRT(400-T_m1))")
    out = tmp_path / "out"
    code, err = run_cli(["run", str(workbook(tmp_path, edit)), "--out", str(out), *RUN], capsys)
    assert_user_error(code, err, r"^t = \d+\.\d{3} s: non-finite temperature derivatives at nodes m1, m2; last "
                                 r"good values at t = \d+\.\d{3} s: m1 (1[01]\d|12[0-6])\.\d\d degC, m2 .*\(results up to that time are in "
                                 r"\S*out/timeseries.csv\)")
    rows = (out / "timeseries.csv").read_text().splitlines()
    assert rows[0].startswith("time_s,") and 10 < len(rows) < 600  # the run up to the fault, not the whole cycle
    assert not (out / "summary.json").exists()


def _hot(tmp_path):
    # 10 MW, half into m1: +5000 K/s; 1500 K is passed in the first second (ambient 300 K, R 0.1 K/W: the loss
    # is below 1.5e4 W until then)
    return workbook(tmp_path, cell("Sources", 2, 1, 1e7))


def test_a_run_outside_the_bounds_says_so(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("THERMOGRAPH_STRICT", "0")  # a user's run: recorded and reported, not raised
    out = tmp_path / "out"
    code, err = run_cli(["run", str(_hot(tmp_path)), "--out", str(out), *RUN], capsys)
    assert code == 1, err
    s = json.loads((out / "summary.json").read_text())
    assert s["guard"]["ok"] is False and s["guard"]["closes"] is True
    assert s["guard"]["bounds"][0].startswith("node m1 at ") and "(bounds 150.0-1500.0 K)" in s["guard"]["bounds"][0]
    html = (out / "report.html").read_text()
    assert "Physical bounds violated: node m1 at " in html


def test_in_strict_mode_a_run_outside_the_bounds_is_an_error(tmp_path, capsys):
    out = tmp_path / "out"
    code, err = run_cli(["run", str(_hot(tmp_path)), "--out", str(out), *RUN], capsys)
    assert_user_error(code, err, r"^t = 600\.000 s: run of corpus fails the conservation guard \(THERMOGRAPH_STRICT=1\): "
                                 r"physical bound violated: node m1 at \d+\.\d K at t = 1\.0 s")
    assert (out / "timeseries.csv").exists() and not (out / "summary.json").exists()


def test_a_diverging_model_stops_naming_the_runaway_node_and_keeps_results(tmp_path, capsys):
    # half of 1E-4 T^3 W into m1 (C = 1000 J/K): the gain 1.5E-4 T^2 W/K outgrows the 10 W/K loss to air from
    # T = 258 K on, so from 293 K T_m1 runs away in finite time; the solver's step shrinks to nothing (this
    # crashed with an AttributeError: scipy reports the failure as step()'s return value)
    out = tmp_path / "out"
    code, err = run_cli(["run", str(workbook(tmp_path, cell("Sources", 2, 1, "=1E-4*T_m1^3"))), "--out", str(out),
                         *RUN], capsys)
    assert_user_error(code, err, r"^t = \d+\.\d{3} s: the solver stopped \(step size [\d.e+-]+ s too small at "
                                 r"t = [\d.e+]+ s\): the model diverges or is too stiff; the nodes changing "
                                 r"fastest at t = \d+\.\d{3} s are m1 [\d.e+]+ degC \([\d.e+]+ K/s\), m2 ")
    rows = (out / "timeseries.csv").read_text().splitlines()
    assert rows[0].startswith("time_s,") and len(rows) > 10
