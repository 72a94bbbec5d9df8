"""summary.json: totals by hand and by an independent solution, group audits that close, degraded cases."""

import json
import math

import numpy as np
import pandas as pd
import pytest
import scipy.linalg

from conftest import FORMULA, HOSTILE, hostile_graph

DESIGN_KEYS = {"duration_s", "fuel_g", "energy", "friction_kJ", "final"}
ENERGY_KEYS = {"closure_relative", "fuel", "brake", "friction", "pumping", "coolant", "exhaust", "ambient"}


def test_design_keys(cli_summary):
    assert DESIGN_KEYS <= set(cli_summary)
    assert ENERGY_KEYS <= set(cli_summary["energy"])
    assert {"crankshaft", "reciprocating", "valvetrain", "auxiliary", "rubbing", "total"} <= set(
        cli_summary["friction_kJ"])
    assert {"T_degC", "FMEP_kPa"} <= set(cli_summary["final"])


def _reference_solution(t_end):
    """The hostile engine's linear network solved with a matrix exponential (independent of the solver).

    Deviations x = T - T_amb; C1 x1' = 150 + 200 - (x1 - x2)/1, C2 x2' = 50 + (x1 - x2)/1 - x2/0.5, with the
    link and loss energies as two more states; returns x1, x2, E_link, E_loss at t_end [K, K, J, J].
    """
    C1, C2 = 2000.0, 3000.0
    M = np.zeros((5, 5))
    M[0, :2] = [-1 / C1, 1 / C1]
    M[1, :2] = [1 / C2, -1 / C2 - 2 / C2]
    M[2, :2] = [1.0, -1.0]
    M[3, 1] = 2.0
    M[0, 4], M[1, 4] = 350 / C1, 50 / C2  # constant inputs through the fifth, constant state
    z = scipy.linalg.expm(M * t_end) @ np.array([0, 0, 0, 0, 1.0])
    return z[:4]


def test_hostile_engine_audit_by_hand(hostile_run):
    result, s = hostile_run
    hot, cold = s["groups"][HOSTILE], s["groups"][FORMULA]
    # the 200 W heater split 3/4 : 1/4 for 120 s
    assert hot["sources"]["heater"] == pytest.approx(200 * 0.75 * 120 / 1e3, rel=1e-12)
    assert cold["sources"]["heater"] == pytest.approx(200 * 0.25 * 120 / 1e3, rel=1e-12)
    # friction P = FMEP 1e3 V_d N / 120 = 10e3 * 0.002 * 1200 / 120 = 200 W for 120 s
    assert s["friction_kJ"]["reciprocating"] == pytest.approx(24.0, rel=1e-12)
    assert hot["friction"]["rub"] == pytest.approx(24.0, rel=1e-12)
    # brake work 2 pi N/60 T t
    assert s["energy"]["brake"] == pytest.approx(2 * math.pi * 1200 / 60 * 20 * 120 / 1e3, rel=1e-12)
    x1, x2, E_link, E_loss = _reference_solution(120.0)
    # the integrals are held to 10x the temperatures' relative tolerance of 1e-5
    # (rosenbrock.INTEGRAL_TOLERANCE_FACTOR); measured 3.5e-6 (link) and 1.5e-5 (loss)
    assert hot["exchange"][FORMULA] == pytest.approx(-E_link / 1e3, rel=1e-4)
    assert cold["exchange"][HOSTILE] == pytest.approx(E_link / 1e3, rel=1e-4)
    assert cold["exchange"]["ambient"] == pytest.approx(-E_loss / 1e3, rel=1e-4)
    assert s["energy"]["ambient"] == pytest.approx(E_loss / 1e3, rel=1e-4)
    assert hot["storage"] == pytest.approx(2000 * x1 / 1e3, rel=1e-5)
    assert cold["storage"] == pytest.approx(3000 * x2 / 1e3, rel=1e-5)
    assert s["energy"]["coolant"] is None  # no coolant group: nothing to report, not 0 kJ
    for grp in (hot, cold):
        assert grp["exact"] and abs(grp["closure"]) < 1e-9 * s["energy"]["throughput_kJ"]


def test_demo_group_audits_close_exactly(cli_summary):
    s = cli_summary
    tol = 1e-9 * s["energy"]["throughput_kJ"]
    assert len(s["groups"]) >= 5
    for name, grp in s["groups"].items():
        assert grp["exact"], name
        assert abs(grp["in"] - grp["storage"]) < tol, name
    # the storage of the groups adds up to the engine's
    assert sum(g["storage"] for g in s["groups"].values()) == pytest.approx(s["energy"]["storage"], rel=1e-12)
    # every exchange is seen from both sides with opposite signs
    for name, grp in s["groups"].items():
        for other, e in grp["exchange"].items():
            if other in s["groups"]:
                assert s["groups"][other]["exchange"][name] == pytest.approx(-e, rel=1e-12)


def test_demo_coolant_and_ambient_are_the_sums_of_their_links(cli_summary):
    # demo.py: jacket_liner, jacket_head, jacket_block carry heat into the coolant; sump_air, block_air,
    # head_air and the radiator carry it to the ambient
    edges = cli_summary["audit_kJ"]["edges"]
    assert cli_summary["energy"]["coolant"] == pytest.approx(
        edges["jacket_liner"] + edges["jacket_head"] + edges["jacket_block"], rel=1e-12)
    assert cli_summary["energy"]["ambient"] == pytest.approx(
        edges["sump_air"] + edges["block_air"] + edges["head_air"] + edges["radiator"], rel=1e-12)


def test_demo_film_heat_goes_somewhere_and_oil_sources_make_its_storage(cli_summary):
    film = cli_summary["film_heat"]
    assert film["nodes"] == ["bearing_film"] and film["exact"]
    assert film["generated"] > 0
    # a film stores nothing: its destinations add up to the friction heat generated in it (Eq. 5.16)
    assert sum(film["destinations"].values()) == pytest.approx(film["generated"], rel=1e-9)
    assert sum(film["destinations_percent"].values()) == pytest.approx(100.0, rel=1e-9)
    # what heats the films, term by term, adds up to what is generated, each the share of its term's work that
    # its heat_to gives the film (audit R17: 119 kJ generated against 99.5 kJ of main-bearing friction, unexplained)
    assert sum(film["generated_by"].values()) == pytest.approx(film["generated"], rel=1e-12)
    for name, kJ in film["generated_by"].items():
        assert 0 < kJ <= cli_summary["friction"]["terms"][name]["work_kJ"] * (1 + 1e-12), name
    oil = cli_summary["oil_heat_sources"]
    assert oil["group"] == "oil"
    assert oil["in"] == pytest.approx(oil["storage"], rel=1e-9)
    assert oil["terms"]["friction: crankshaft"] == pytest.approx(cli_summary["friction_kJ"]["crankshaft"], rel=1e-12)


def test_friction_work_against_the_sampled_power(cli_outputs, cli_summary):
    """Exact integrals against the trapezoidal rule on timeseries.csv (1 s samples): close, not equal."""
    ts = pd.read_csv(cli_outputs / "timeseries.csv")
    for name, term in cli_summary["friction"]["terms"].items():
        sampled = np.trapezoid(ts[f"P:{name}"], ts["time_s"]) / 1e3
        assert term["work_kJ"] == pytest.approx(sampled, rel=2e-3), name
    groups = cli_summary["friction"]["groups"]
    assert sum(g["work_share_percent"] for g in groups.values()) == pytest.approx(100.0, rel=1e-12)
    assert groups["reciprocating"]["final_FMEP_kPa"] == pytest.approx(ts["FMEP:reciprocating"].iloc[-1], rel=1e-9)


def test_without_a_fuel_model_fuel_is_absent_and_said_so(cli_summary):
    assert cli_summary["fuel_g"] is None and cli_summary["energy"]["fuel"] is None
    assert cli_summary["fuel_utilisation"] is None
    assert any("fuel_power" in n for n in cli_summary["notes"])


def test_fuel_utilisation_with_fuel_and_pumping_signals():
    from thermograph.compile import compile_graph
    from thermograph.engine.cycles import get_cycle
    from thermograph.report.summary import engine_summary
    from thermograph.simulate import Schedule, simulate
    g = hostile_graph()
    g.signal("fuel_power", 10000.0, "W")
    g.signal("pumping_power", 500.0, "W")
    g.signal("fuel", 0.25, "g/s")
    sched = Schedule.from_cycle(get_cycle("fixed:1200:20:120"))
    sched.signals["T_amb"] = 293.15
    s = engine_summary(simulate(compile_graph(g), sched, start="cold"))
    fu = s["fuel_utilisation"]
    brake = 2 * math.pi * 1200 / 60 * 20 * 120 / 1e3
    assert s["fuel_g"] == pytest.approx(30.0, rel=1e-12)
    assert fu["fuel_kJ"] == pytest.approx(1200.0, rel=1e-12)
    assert fu["kJ"]["pumping"] == pytest.approx(60.0, rel=1e-12)
    assert fu["kJ"]["losses"] == pytest.approx(1200.0 - brake - 24.0 - 60.0, rel=1e-12)
    assert fu["percent"]["brake"] == pytest.approx(100 * brake / 1200.0, rel=1e-12)
    assert not any("pumping_power" in n for n in s["notes"])


def test_key_nodes_follow_the_thesis_list_or_the_engine(cli_summary):
    # coolant, sump, gallery, bearing film, mid-stroke liner, head (Sections 4.7, 5.7), as demo.py names them
    assert cli_summary["key_nodes"][:6] == ["coolant", "sump", "gallery", "bearing_film", "liner_mid", "head"]
    from thermograph.report.summary import key_nodes
    g = hostile_graph()
    assert key_nodes(g) == ["hot", "cold"]  # no hint matches: one node per group
    g.metadata["report"] = {"key_nodes": ["cold", "nosuch"]}
    assert key_nodes(g) == ["cold"]


def test_multi_cylinder_key_nodes_are_an_inboard_cylinder_and_bearing():
    # per-cylinder and per-bearing elements (Section 3.3): the middle of each family stands for the engine as the
    # single-cylinder element does (the end ones face the engine's end walls and run cooler)
    from thermograph.engine.viper import viper_engine
    from thermograph.report.summary import key_nodes
    single, multi = key_nodes(viper_engine()), key_nodes(viper_engine(cylinders="multi"))
    assert multi == [{"bearing_film": "bearing_film_b3", "liner_mid": "liner_mid_c2", "liner_top": "liner_top_c2",
                      "head_deck": "head_deck_c2"}.get(n, n) for n in single]


def test_warm_up_milestones_against_the_matrix_exponential(hostile_run):
    """First crossing times of the hostile engine's two masses, by brentq on its expm solution.

    The run starts at 20 degC: 20 degC is reached at the start (0.0) and 1000 degC never (None).
    """
    from scipy.optimize import brentq
    from thermograph.report.summary import warm_up
    result, s = hostile_run
    w = warm_up(result, ["hot", "cold", "nosuch"], thresholds_degC=(20.0, 21.0, 25.0, 30.0, 1000.0))
    assert set(w["nodes"]) == {"hot", "cold"} and w["thresholds_degC"] == [20.0, 21.0, 25.0, 30.0, 1000.0]
    for i, node in enumerate(("hot", "cold")):
        doc = w["nodes"][node]
        assert doc["start_degC"] == pytest.approx(20.0, abs=1e-9)
        assert doc["reached_s"]["20"] == 0.0 and doc["reached_s"]["1000"] is None
        x_end = _reference_solution(120.0)[i]
        assert doc["peak_degC"] == pytest.approx(20.0 + x_end, rel=1e-5)  # both masses only heat up
        for level in (21.0, 25.0, 30.0):  # hot reaches all three (40.4 degC at 120 s), cold only 21 (22.3)
            if x_end < level - 20.0:
                assert doc["reached_s"][f"{level:g}"] is None
                continue
            t_ref = brentq(lambda t: _reference_solution(t)[i] - (level - 20.0), 1e-9, 120.0, xtol=1e-9)
            assert doc["reached_s"][f"{level:g}"] == pytest.approx(t_ref, abs=0.02), (node, level)
    # the summary holds the same document for its key nodes, at the default milestones
    assert s["warm_up"]["thresholds_degC"] == [20.0, 40.0, 60.0, 80.0, 90.0]
    assert set(s["warm_up"]["nodes"]) == set(s["key_nodes"])


def _soaked_summaries(graph, cycle, temperatures, key, words):
    """The ``key`` entries (notes, cautions) containing ``words`` of runs of ``cycle`` soaked at each
    temperature [K]."""
    from thermograph.compile import compile_graph
    from thermograph.engine.cycles import get_cycle
    from thermograph.report.summary import engine_summary
    from thermograph.simulate import Schedule, simulate
    model = compile_graph(graph)
    out = {}
    for T in temperatures:
        sched = Schedule.from_cycle(get_cycle(cycle))
        sched.signals["T_amb"] = T
        out[T] = [n for n in engine_summary(simulate(model, sched, start=T))[key] if words in n]
    return out


def test_a_start_colder_than_the_friction_model_was_checked_at_gets_a_note():
    # the thesis checks the friction model on warm-ups from 20-25 degC (Sections 4.6-4.7, 7.1); a -7 degC soak
    # extrapolates it, a 25 degC start does not
    from thermograph.engine.demo import demo_engine
    notes = _soaked_summaries(demo_engine(), "fixed:1500:40:60", (266.15, 298.15), "notes", "checked against")
    assert len(notes[266.15]) == 1 and "-7 degC" in notes[266.15][0]
    assert notes[298.15] == []


def test_a_cold_start_below_the_checked_range_is_a_caution_run_prints(tmp_path, capsys):
    # -7 degC: friction extrapolated below the 20-25 degC warm-ups (thesis Sections 4.6-4.7): printed, even --quiet
    from thermograph.cli import main
    assert main(["run", "demo", "--cycle", "fixed:1500:40:60", "--start", "-7", "--out", str(tmp_path), "--quiet"]) == 0
    err = capsys.readouterr().err
    s = json.loads((tmp_path / "summary.json").read_text())
    assert len(s["cautions"]) == 1 and "-7 degC" in s["cautions"][0] and s["cautions"][0] in s["notes"]
    assert err == f"thermograph: warning: {s['cautions'][0]}\n"
    assert main(["run", "demo", "--cycle", "fixed:1500:40:60", "--start", "25", "--out", str(tmp_path / "w"),
                 "--quiet"]) == 0
    assert capsys.readouterr().err == ""


def test_a_friction_terms_viscosity_nodes_are_what_its_fmep_reads():
    # the Friction row's viscosity_node names one node; the FMEP of the VIPER's cam bearings reads the mean of
    # the intake and exhaust head metal (Section 4.2: valvetrain at the mean of the two), and the summary says so
    from thermograph.report.summary import _viscosity_nodes
    from thermograph.sheets.workbook import read_workbook
    from pathlib import Path
    g = read_workbook(Path(__file__).parents[2] / "engines" / "viper.xlsx")
    fr = g.frictions
    assert fr["cam_bearings"].viscosity_node == "head_intake"
    assert _viscosity_nodes(g, fr["cam_bearings"]) == ["head_exhaust", "head_intake"]
    assert _viscosity_nodes(g, fr["piston_skirt"]) == ["liner_mid"]
    assert _viscosity_nodes(g, fr["crank_seals"]) == []  # boundary lubrication: no viscosity


def test_a_fuel_loop_that_has_not_converged_is_a_caution():
    from thermograph.report.summary import FUEL_LOOP_TOLERANCE, fuel_loop_note
    t = np.array([0.0, 1.0, 2.0, 3.0])
    m2 = np.array([1.0e-3, 1.0e-3, 2.0e-3, 1.0e-3])
    # Newton from the shipped cycles: the last step under 1e-3 of the flow, no note
    assert fuel_loop_note(t, {"m_fuel_1": m2, "m_fuel_2": m2 * (1 + 1e-3)}) is None
    # a last step of 2 % at t = 2 s, and a negative last iterate at t = 3 s: two samples, 1.5 s by the trapezoids
    m3 = np.array([1.0e-3, 1.0e-3, 2.0e-3 * (1 + 2 * FUEL_LOOP_TOLERANCE), -1e-4])
    note = fuel_loop_note(t, {"m_fuel_1": m2 * 0.5, "m_fuel_2": m2, "m_fuel_3": m3})  # the last two iterates
    assert note.startswith("The fuel-pumping loop (Eq. 3.37, 6.4-6.6) had not converged from t = 2 s, for 1.5 s")
    assert "(2 output samples)" in note
    assert fuel_loop_note(t, {"m_fuel": m3}) is None  # an engine without the loop's iterates


def test_the_viper_at_full_load_from_minus_30_degc_says_its_fuel_loop_failed(monkeypatch):
    # -30 degC oil is ~850 x as viscous as at 90 degC (Vogel, Table 4.4): at 6000 rev/min and 250 N m the friction
    # (36 bar FMEP at the start) asks an indicated load the pumping model cannot give; from 25 degC it converges.
    # The cold run also leaves the physical bounds (which the run prints), so the strict guard of the tests is off
    monkeypatch.setenv("THERMOGRAPH_STRICT", "0")
    from thermograph.engine.viper import viper_engine
    cautions = _soaked_summaries(viper_engine(), "fixed:6000:250:20", (243.15, 298.15), "cautions", "fuel-pumping")
    assert len(cautions[243.15]) == 1 and cautions[298.15] == []


def test_the_fuel_energy_is_followed_to_where_it_went_on_the_viper():
    # Eq. 3.22 and 3.38: fuel = brake + exhaust + heat to the ambient + heat stored + unburnt (1 - eta_c) fuel +
    # the fuel pump's work, which heats no node; only the sampled signals' trapezoidal rule stays (audit R16)
    from pathlib import Path

    from thermograph.compile import compile_graph
    from thermograph.engine.cycles import get_cycle
    from thermograph.report.html import render_run
    from thermograph.report.summary import engine_summary
    from thermograph.sheets.workbook import read_workbook
    from thermograph.simulate import Schedule, simulate
    model = compile_graph(read_workbook(Path(__file__).parents[2] / "engines" / "viper.xlsx"))
    cycle = get_cycle("fixed:2000:30:120")
    sched = Schedule.from_cycle(cycle)
    sched.signals["T_amb"] = 298.15
    result = simulate(model, sched, start="cold")
    s = engine_summary(result, cycle=cycle, start="cold")
    fu, e = s["fuel_utilisation"], s["energy"]
    d = fu["destinations_kJ"]
    assert fu["eta_c"] == model.parameter("eta_c") < 1
    assert d["unburnt"] == pytest.approx((1 - model.parameter("eta_c")) * e["fuel"], rel=1e-12)
    assert d["outside"] == pytest.approx(sum(s["friction_heat_outside_kJ"].values()), rel=1e-12) and d["outside"] > 0
    assert fu["destinations_sum_kJ"] == pytest.approx(sum(d.values()), rel=1e-12)
    # the rest is sampling error, far below either of the two rows that were missing
    assert abs(fu["rest_kJ"]) < 0.1 * min(d["unburnt"], d["outside"]) and abs(fu["rest_kJ"]) < 1e-3 * e["fuel"]
    page = render_run(result, s, figures=False)
    assert "Where the fuel energy went" in page and "unburnt fuel (1 - eta_c)" in page
    assert 'data-key="/fuel_utilisation/destinations_kJ/outside"' in page


def test_heat_taken_from_the_exhaust_is_said_to_be_counted_twice(tmp_path):
    # A boundary at the exhaust gas temperature (T_exhaust + 273.15) with a 3 W/K exchanger to the sump: the heat
    # enters the engine, but the exhaust energy is the engine-out exhaust_power, which no link debits (audit D2).
    # Reference: the exchanger's own energy integral, and the fuel's destinations closing with that heat taken off.
    from pathlib import Path

    import openpyxl

    from thermograph.compile import compile_graph
    from thermograph.engine.cycles import get_cycle
    from thermograph.report.summary import engine_summary
    from thermograph.sheets.workbook import read_workbook
    from thermograph.simulate import Schedule, simulate
    wb = openpyxl.load_workbook(Path(__file__).parents[2] / "engines" / "viper.xlsx")

    def add(sheet, **values):
        ws = wb[sheet]
        header = [str(c.value).split(" ")[0] for c in ws[1]]
        row = ws.max_row + 1
        for k, v in values.items():
            ws.cell(row, header.index(k) + 1, v)
    add("Nodes", name="exhaust_gas", kind="boundary", temperature="=T_exhaust+273.15", group="exhaust")
    add("Links", name="exh_oil_hx", kind="resistance", a="exhaust_gas", b="sump", R="=1/3")
    path = tmp_path / "exhaust_hx.xlsx"
    wb.save(path)
    model = compile_graph(read_workbook(path))
    cycle = get_cycle("fixed:2000:30:120")
    sched = Schedule.from_cycle(cycle)
    sched.signals["T_amb"] = 298.15
    result = simulate(model, sched, start="cold")
    s = engine_summary(result, cycle=cycle, start="cold")
    taken = result.audit.energies["exh_oil_hx"] / 1e3
    assert taken > 100  # about 3 W/K x 700 K for 120 s
    assert s["energy"]["from_boundaries"] == {"exhaust_gas": pytest.approx(taken, rel=1e-9)}
    assert any(c.startswith(f"Heat came into the engine from boundaries at the exhaust gas temperature "
                            f"({taken:.4g} kJ from exhaust_gas)") for c in s["cautions"]), s["cautions"]
    fu = s["fuel_utilisation"]
    assert fu["destinations_kJ"]["from_boundaries"] == pytest.approx(-taken, rel=1e-9)
    assert abs(fu["rest_kJ"]) < 1e-3 * s["energy"]["fuel"]
