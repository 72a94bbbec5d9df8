"""The diagnosis end to end on synthetic measurements with hidden effects (the fast subset that runs in CI).

The full set (ten seeds per case, both cycles) is ``test_diagnose_full.py`` (marked slow).
"""

import json

import numpy as np
import pytest

from thermograph.cli import main
from thermograph.validate.diagnose import apply_candidate, diagnose
from validate_cases import ANEDC, FIXED, FRICTION, TEMPERATURES, engine, measurements, size


def affected(d, factor=1.5):
    """Signals whose error before was above ``factor`` times their noise floor."""
    cmp = d.comparison
    return [s for s in cmp.signals if cmp.overall[s]["rmse"] > factor * cmp.noise[s]]


def test_library_effect_ranked_first_and_applied():
    meas = measurements("mist_htc", {"k_mist": 3.0}, TEMPERATURES, ANEDC, seed=0)
    assert size("mist_htc", {"k_mist": 3.0}, TEMPERATURES, ANEDC) >= 3.0
    d = diagnose(engine(), meas)
    assert d.significant and d.order[0] == "mist_htc"
    fit = d.fits["mist_htc"]
    lo, hi = fit.ci[0]
    assert lo <= 3.0 <= hi and 0.2 <= fit.theta[0] <= 5.0        # the truth inside the interval and the bounds
    hit = affected(d)
    assert "T:sump" in hit
    a = apply_candidate(d, 1)
    assert a.rows[0]["name"] == "k_mist"
    for s in hit:
        # the error falls to within 1.5x the noise floor (shown by re-running the patched engine)
        assert a.after[s]["overall"]["rmse"] <= 1.5 * d.comparison.noise[s], s
        assert a.after[s]["overall"]["rmse"] < 0.6 * d.comparison.overall[s]["rmse"], s


def test_cold_start_friction_from_fmep():
    vals = {"A_cold_start": 0.4, "tau_cold_start": 60.0}
    meas = measurements("cold_start_friction", vals, FRICTION, FIXED, seed=1)
    d = diagnose(engine(), meas)
    assert d.order[0] == "cold_start_friction" and d.significant
    A, tau = d.fits["cold_start_friction"].theta
    assert A == pytest.approx(0.4, rel=0.15) and tau == pytest.approx(60.0, rel=0.25)


def test_nothing_missing_in_pure_noise():
    meas = measurements(None, None, TEMPERATURES + ("FMEP:total",), ANEDC, seed=3)
    d = diagnose(engine(), meas)
    assert not d.significant
    assert d.verdict.startswith("Nothing significant is missing")
    assert d.localisation["calibration"]["kind"] == "none"


def test_effect_outside_the_library_found_at_its_node():
    meas = measurements("gearbox_sump_loss", 5.0, TEMPERATURES, ANEDC, seed=0)
    d = diagnose(engine(), meas)
    loc = d.localisation["nodes"][0]
    assert (loc["node"], loc["region"]) == ("sump", "oil")
    generic = [k for k in d.order if k.startswith("generic_heat:sump")]
    assert generic and d.scores[generic[0]].passes
    n = d.order.index(generic[0]) + 1
    a = apply_candidate(d, n)
    for s in affected(d):
        # the generic candidate removes at least half of the error
        assert a.after[s]["overall"]["rmse"] <= 0.5 * d.comparison.overall[s]["rmse"], s


def test_a_biased_thermocouple_is_a_sensor_not_physics():
    meas = measurements(None, None, TEMPERATURES, ANEDC, seed=4)
    meas.signals["T:sump"] = meas.signals["T:sump"] + 3.0
    d = diagnose(engine(), meas)
    assert d.order[0] == "sensor_offset:sump" and d.significant
    assert d.fits["sensor_offset:sump"].theta[0] == pytest.approx(3.0, abs=0.2)


def test_a_confusable_pair_is_ambiguous_with_a_separating_experiment():
    meas = measurements("piston_viscosity", {"w_piston_bulk": 0.7}, ("FMEP:total",), FIXED, seed=0)
    d = diagnose(engine(), meas)
    top2 = {d.order[0]} | {k for k, _ in d.ambiguous}
    assert d.significant and top2 == {"piston_viscosity", "flooded_head"}
    assert "Ambiguous with" in d.verdict
    best = d.separating["best"]
    assert best["experiment"] and best["separation"] > 0


def test_cli_compare_and_diagnose(tmp_path, capsys):
    meas = measurements("sump_mass", {"k_sump_mass": 0.6}, TEMPERATURES, ANEDC, seed=2)
    f = meas.to_csv(tmp_path / "test_bed.csv")
    assert main(["compare", "demo", "--measurements", str(f), "--out", str(tmp_path / "c"), "--quiet"]) == 0
    doc = json.loads((tmp_path / "c" / "comparison.json").read_text())
    assert set(doc["errors"]) == set(TEMPERATURES)
    # warm-up timing: the model's times are its own first crossings in the written timeseries (1 s grid; the
    # comparison reads the model at the jittered sample times, so within a second), the difference is model -
    # measured, and the smaller sump oil mass of the test bed warms the measured sump early
    import pandas as pd
    from thermograph.simulate.crossing import first_crossing
    ts = pd.read_csv(tmp_path / "c" / "timeseries.csv")
    sump = doc["errors"]["T:sump"]["warm_up"]
    assert sump, "the measured sump passes 40 degC"
    for s, e in doc["errors"].items():
        for level, v in e.get("warm_up", {}).items():
            own = first_crossing(ts["time_s"].to_numpy(), ts[s].to_numpy(), float(level))  # degC in the CSV
            assert (v["model"] is None) == (own is None), (s, level)
            if own is not None:
                assert v["model"] == pytest.approx(own, abs=1.0), (s, level)
                assert v["difference"] == pytest.approx(v["model"] - v["measured"], abs=1e-9)
    assert all(v["difference"] is None or v["difference"] > 0 for v in sump.values())
    assert any(v["difference"] is not None for v in sump.values()), "model and test bed both pass some level"
    page = (tmp_path / "c" / "comparison.html").read_text()
    assert "Warm-up timing" in page
    # the by-phase table has a header of phases and stages, units by signal, and says what a stage is (audit R9);
    # a column of one unit has fixed decimals: the sump's RMSE in K to 0.01 (R11)
    import re
    by_phase = page[page.index("By phase and warm-up stage"):page.index("Warm-up timing")]
    assert re.search(r"<tr><th>signal</th>(<th>[^<]+</th>)+<th>cold</th><th>warming</th><th>warm</th></tr>", by_phase)
    assert "<td>T:sump [K]</td>" in by_phase and "cold below 50 degC" in by_phase
    rmse = doc["errors"]["T:sump"]["overall"]["rmse"]
    assert f'<td class="num">{rmse:.2f}</td>' in page
    assert main(["diagnose", "demo", "--measurements", str(f), "--out", str(tmp_path / "d"), "--apply", "1",
                 "--quiet"]) == 0
    doc = json.loads((tmp_path / "d" / "diagnosis.json").read_text())
    assert doc["significant"] is True and doc["candidates"][0]["key"] == "sump_mass"
    assert {"effect", "nodes", "parameters", "score", "errors_after"} <= set(doc["candidates"][0])
    rows = {r["signal"]: r for r in doc["applied"]["errors"]}
    assert rows["T:sump"]["rmse_after"] < rows["T:sump"]["rmse_before"]
    html = (tmp_path / "d" / "diagnosis.html").read_text()
    assert "effective sump oil mass" in html and "<script" not in html
    # --apply again into the same folder: refused before the diagnosis unless --force, and never over the input
    patched = tmp_path / "d" / "demo_with_candidate_1.xlsx"
    capsys.readouterr()
    assert main(["diagnose", "demo", "--measurements", str(f), "--out", str(tmp_path / "d"), "--apply", "1",
                 "--quiet"]) == 2
    assert "pass --force" in capsys.readouterr().err
    before = patched.stat().st_mtime_ns
    assert main(["diagnose", "demo", "--measurements", str(f), "--out", str(tmp_path / "d"), "--apply", "1",
                 "--force", "--quiet"]) == 0
    assert patched.stat().st_mtime_ns != before
    before = patched.stat().st_mtime_ns
    # the patched workbook diagnosed in turn (looking for a second effect): the applied effect is part of the
    # engine now, not a candidate again, and its --apply goes to a new file beside it (the input is kept)
    assert main(["diagnose", str(patched), "--measurements", str(f), "--out", str(tmp_path / "d"), "--apply", "1",
                 "--quiet"]) == 0
    doc = json.loads((tmp_path / "d" / "diagnosis.json").read_text())
    assert "already in the engine" in doc["not_applicable"]["sump_mass"]
    assert (tmp_path / "d" / "demo_with_candidate_1_with_candidate_1.xlsx").exists()
    assert patched.stat().st_mtime_ns == before
    # with the effect added, what remains is the noise
    assert doc["significant"] is False
    # a measurement name the engine does not have: exit 2, one paragraph naming the column and a suggestion
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,N,torque,T:sumpp\n0,800,20,25\n60,800,20,26\n")
    capsys.readouterr()
    assert main(["compare", "demo", "--measurements", str(bad), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "column D (T:sumpp)" in err and "did you mean T:sump" in err and "Traceback" not in err
    with pytest.raises(SystemExit):
        main(["diagnose", "demo"])   # --measurements is required


def test_sizes_of_the_fast_cases():
    # the fast cases are real tests of the 3x-noise criterion, not of tiny effects (effect_size definition)
    assert size("cold_start_friction", {"A_cold_start": 0.4, "tau_cold_start": 60.0}, FRICTION, FIXED) >= 3.0
    assert size("gearbox_sump_loss", 5.0, TEMPERATURES, ANEDC) >= 3.0
    assert np.isfinite(size("piston_viscosity", {"w_piston_bulk": 0.7}, ("FMEP:total",), FIXED))


def test_fits_on_a_dask_local_cluster_equal_the_serial_run():
    # issue 8: the fits' batches fan out as chunks of columns on a LocalCluster (2 worker processes); the same
    # chunks computed here give the same numbers, bit for bit
    meas = measurements("sump_mass", {"k_sump_mass": 0.6}, TEMPERATURES, ANEDC, seed=2)
    serial = diagnose(engine(), meas, scheduler="serial", chunk=64)
    dist = diagnose(engine(), meas, scheduler="local", n_workers=2, chunk=64)
    assert dist.order == serial.order and dist.order[0] == "sump_mass"
    for k, f in serial.fits.items():
        assert np.array_equal(dist.fits[k].theta, f.theta) and dist.fits[k].chi2 == f.chi2, k


def test_a_record_that_starts_warm_against_a_cold_start_is_flagged_before_any_diagnosis():
    # synthetic demo test bed (aNEDC from cold, noise ~0.5 K); the same record shifted 60 K up at every sample
    # is a test that started warm: its first samples are 60 K from the cold model's, far beyond 5 K and three
    # noise floors (compare.START_TOLERANCE_K); the unshifted record is not flagged
    import dataclasses

    from thermograph.compile import compile_graph
    from thermograph.validate.compare import compare
    meas = measurements(None, None, TEMPERATURES, ANEDC, seed=0)
    model = compile_graph(engine())
    assert compare(model, meas).start_mismatches() == []
    warm = dataclasses.replace(meas, signals={k: v + 60.0 for k, v in meas.signals.items()})
    flagged = compare(model, warm).start_mismatches()
    assert len(flagged) == len(TEMPERATURES)
    assert all("in the measurements but" in w and "give the start" in w for w in flagged)


def test_a_top_candidate_at_its_bound_is_said_to_explain_part_of_the_misfit_at_most():
    # the crankcase mist 12x as strong as built, where the effect's factor stops at 5 (effects.py): the mist is
    # still the best candidate, but the verdict must not present 5 as the answer
    meas = measurements("mist_htc", {"k_mist": 12.0}, TEMPERATURES, ANEDC, seed=0)
    d = diagnose(engine(), meas)
    assert d.significant and d.order[0] == "mist_htc"
    assert d.fits["mist_htc"].at_bound == ["k_mist"]
    assert "k_mist is at the bound of the effect's range" in d.verdict


def test_an_applied_rerun_far_from_the_fits_prediction_is_named():
    # audit case: a warm record diagnosed against a cold start; the fit predicted T:sump 15.9 K after candidate 1,
    # the re-run of the patched engine gave 24.3 K (noise 0.94): named; 1.05 against 1.0 (noise 1.0) is not
    from types import SimpleNamespace

    from thermograph.validate.report import prediction_misses
    doc = {"applied": {"errors": [{"signal": "T:sump", "rmse_after": 24.3, "noise_floor": 0.94},
                                  {"signal": "T:x", "rmse_after": 1.0, "noise_floor": 1.0}]}}
    d = SimpleNamespace(order=["c"], after={"c": {"T:sump": {"rmse": 15.9}, "T:x": {"rmse": 1.05}}})
    assert prediction_misses(doc, d, 1) == ["T:sump 24.3 (predicted 15.9)"]


def test_measured_fmep_is_not_compared_while_the_engine_stands():
    # stop-start: a test bed logs FMEP 0 with the engine stopped, the model's FMEP column keeps its floor-speed
    # value (its friction power, FMEP x N, is 0); those samples are dropped from FMEP comparisons only
    import dataclasses

    from thermograph.simulate import Schedule, Series
    from thermograph.validate.compare import Setup, without_friction_at_standstill
    t = np.arange(0.0, 10.0)
    N = np.where((t >= 3) & (t <= 5), 0.0, 1500.0)
    meas = dataclasses.replace(measurements(None, None, FRICTION, ANEDC, seed=0), time=t,
                               signals={"FMEP:total": np.full(10, 50.0), "T:sump": np.full(10, 300.0)})
    setup = Setup(Schedule({"N": Series(t, N)}, 9.0), "cold", None, 9.0, t, [], "x", 298.15)
    out = without_friction_at_standstill(meas, setup)
    assert np.isnan(out.signals["FMEP:total"][3:6]).all() and np.isfinite(out.signals["FMEP:total"][:3]).all()
    assert np.isfinite(out.signals["T:sump"]).all()


def test_residual_plots_have_the_sign_of_the_bias(monkeypatch):
    # one convention on the page (audit R8): the errors table's bias is model - measured, and so are the residual
    # plots; the fits keep measured - model internally. A smaller test-bed sump oil mass warms the measured sump
    # early, so the model runs cold: a negative bias, and the residual points below zero by about as much.
    from thermograph.compile import compile_graph
    from thermograph.validate import report
    from thermograph.validate.compare import compare
    meas = measurements("sump_mass", {"k_sump_mass": 0.6}, TEMPERATURES, ANEDC, seed=2)
    cmp = compare(compile_graph(engine()), meas)
    calls = []
    monkeypatch.setattr(report.svg, "lines", lambda series, *a, **kw: calls.append(series) or "<svg/>")
    report._figures(cmp)
    residual = dict(zip(cmp.signals, calls[1::2]))["T:sump"]  # a values plot, then a residual plot, per signal
    label, _, values, _ = residual[0]
    bias = cmp.overall["T:sump"]["bias"]
    assert label == "model - measured" and bias < -1.0
    assert np.mean(values) == pytest.approx(bias, rel=0.2)
