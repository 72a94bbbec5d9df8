"""Every study on the demo engine (fast), the physics they must show, and their files; two on VIPER, short runs."""

import json
import re

import numpy as np
import pytest
from markupsafe import escape

from thermograph.cli import main
from thermograph.engine.demo import demo_engine
from thermograph.errors import GraphError, ThermographError
from thermograph.report.study_page import write_study
from thermograph.studies import STUDIES, run_study
from thermograph.studies.oil_heating import heater_run, oil_balance
from thermograph.studies.runner import StudyContext
from thermograph.studies.transforms import bearing_terms, piston_terms, with_oil_heater

from study_engines import ETA, LHV, demo_with_fuel

#: Runs on the demo are cut at this time [s]: past the plunge (300-315 s) and long enough for the warm-up
#: trends; the physics checked below holds at any duration.
DEMO_T_END = 420.0
NEEDS_A_COOLER: set = set()  # the test demo has an oil cooler (study_engines.py)


@pytest.fixture(scope="module")
def demo_results(demo_fuel, tmp_path_factory):
    out = tmp_path_factory.mktemp("studies")
    ctx = StudyContext(demo_fuel, t_end=DEMO_T_END)
    results = {}
    for name in STUDIES:
        if name in NEEDS_A_COOLER:
            continue
        results[name] = run_study(name, demo_fuel, out / name, ctx=ctx, writer=write_study)
    return out, results


def test_every_study_writes_study_json_table_plots_and_page(demo_results):
    out, results = demo_results
    assert set(results) == set(STUDIES) - NEEDS_A_COOLER
    for name, r in results.items():
        doc = json.loads((out / name / "study.json").read_text())
        assert doc["study"] == name
        assert doc["rows"], name
        for row in doc["rows"]:  # the DESIGN.md schema
            assert {"quantity", "value", "unit", "thesis"} <= set(row)
            assert isinstance(row["quantity"], str) and isinstance(row["unit"], str)
            assert row["value"] is None or isinstance(row["value"], float)
            assert row["thesis"] is None or isinstance(row["thesis"], (int, float))
        assert (out / name / "table.csv").read_text().count("\n") == len(r.table[1]) + 1
        svgs = list((out / name).glob("*.svg"))
        assert len(svgs) == len(r.plots) >= 1 and all(p.read_text().startswith("<svg") for p in svgs)
        page = (out / name / "study.html").read_text()
        assert "<script" not in page and str(escape(r.title)) in page
        # docstring literals render as code, not as reStructuredText markup; each plot's caption names its file
        assert "``" not in page, name
        assert all(f"{stem}.svg)" in page or f">{stem}.svg<" in page for stem in r.plots), name
        assert not list((out / name).glob(".*.tmp"))  # atomic writes leave no temporary files


def test_verdicts_carry_the_numbers(demo_results):
    _, results = demo_results
    pen = results["hot-vs-cold"].value("cold-start penalty")
    assert f"{pen:.1f} %" in results["hot-vs-cold"].verdict
    oil = results["hot-vs-cold"].value("time for the bulk oil to reach 90 degC")
    assert (("does not reach 90 degC within the cycle" if oil is None or np.isnan(oil) else f"after {oil:.0f} s")
            in results["hot-vs-cold"].verdict)
    share = results["friction-fuel"].value("friction saving for 1 % fuel, share of cycle friction work")
    assert f"{share:.1f} %" in results["friction-fuel"].verdict


def test_friction_groups_are_in_the_engines_order_and_notes_have_no_negative_zero(demo_results):
    # crankshaft, reciprocating, valvetrain, auxiliary as every other table gives them, not alphabetical (audit S5)
    from thermograph.graph.elements import FRICTION_GROUPS
    _, results = demo_results
    groups = [row[0] for row in results["hot-vs-cold"].table[1]]
    assert groups == [g for g in FRICTION_GROUPS if g in groups] and len(groups) > 1
    for r in results.values():
        assert not any(re.search(r"(?<![\d.])-0(?![\d.])", note) for note in r.notes), r.name


def test_a_study_names_the_car_only_where_it_drove_an_nedc_based_cycle(demo_results):
    # local-temperature is a fixed-speed warm-up: its header named the NEDC's car all the same (audit S4)
    from thermograph.engine.vehicle import vehicle_name
    _, results = demo_results
    car = vehicle_name(demo_engine())
    assert car and results["hot-vs-cold"].vehicle == car
    assert results["local-temperature"].vehicle == ""


def test_friction_fuel_slope_is_the_demo_fuels_own(demo_results):
    # The demo's fuel is (brake + friction power) / (eta LHV) (conftest): its slope against friction work is
    # exactly 1 / (eta LHV) [g/kJ]; the study's finite difference must find it (thermal feedback cannot move a
    # fuel that depends on friction work only).
    r = demo_results[1]["friction-fuel"]
    assert r.value("fuel slope") == pytest.approx(1e6 / (ETA * LHV), rel=2e-3)
    (_, w0, f0), (_, w1, f1), (_, w2, f2) = r.table[1]
    # the one-sided differences agree (fuel is linear in friction work here); 1 % because fuel is the trapezoidal
    # rule on 1 s samples while friction work is the solver's exact integral, and each difference is 5 % of W_f
    assert (f1 - f0) / (w1 - w0) == pytest.approx((f2 - f1) / (w2 - w1), rel=1e-2)
    # Eq. 6.12 holds exactly for such a fuel: 0.01 (W_f + W_b) with no pumping
    assert r.value("friction saving for 1 % fuel") == pytest.approx(
        r.value("Eq. 6.12 estimate of the saving for 1 % fuel"), rel=5e-3)
    # the same saving against the rubbing work alone (the hot-vs-cold cold run is the same run: its pump group
    # gives the rubbing work): larger by total / rubbing work
    cold_groups = {row[0]: row[1] for row in demo_results[1]["hot-vs-cold"].table[1]}
    W = r.value("cycle friction work")
    assert sum(cold_groups.values()) == pytest.approx(W, rel=1e-9)
    rubbing = W - cold_groups["auxiliary"]
    assert r.value("friction saving for 1 % fuel, share of the rubbing friction work") == pytest.approx(
        r.value("friction saving for 1 % fuel, share of cycle friction work") * W / rubbing, rel=1e-9)


def test_oil_heater_lowers_fuel_monotonically_and_keeps_part_of_its_heat(demo_results):
    r = demo_results[1]["oil-heating"]
    cols = r.table[0]
    rows = r.table[1]
    power = [x[0] for x in rows]
    for fuel_col, ret_col in (("fuel [g]", "retained [%]"), ("fuel, mist decoupled [g]", "retained, mist decoupled [%]")):
        fuel = np.array([x[cols.index(fuel_col)] for x in rows])
        assert np.all(np.diff(fuel) < 0), fuel_col  # more heat, warmer oil, less friction, less fuel
        retained = [x[cols.index(ret_col)] for x in rows[1:]]
        assert all(0 < v < 100 for v in retained), retained
    assert power[0] == 0
    assert r.value("largest oil balance closure error") < 1e-6


def test_oil_heating_capacity_and_rise_are_the_runs(demo_results, demo_fuel):
    r = demo_results[1]["oil-heating"]
    # the heat capacity is the sum of m cp of the graph's oil nodes that carry a state (fluids, not streams)
    ctx = StudyContext(demo_fuel, t_end=DEMO_T_END)
    model = ctx.study_model()
    caps = dict(zip(model.states, model.capacities()))
    oil = [n for n, node in demo_fuel.nodes.items() if node.group == "oil" and n in caps]
    assert oil and r.value("heat capacity of the oil") == pytest.approx(sum(caps[n] for n in oil) / 1e3, rel=1e-12)
    # the rise is the table's final sump oil at 1000 W minus at 0 W
    cols, rows = r.table
    final = {x[0]: x[cols.index("final sump oil [degC]")] for x in rows}
    assert r.value("sump oil rise at the end, 1000 W") == pytest.approx(final[1000.0] - final[0.0], rel=1e-9)
    assert f"{r.value('sump oil rise at the end, 1000 W'):.1f} K above" in r.verdict


def test_settles_below_hand_values():
    from thermograph.simulate.crossing import settles_below
    t = [0.0, 10.0, 20.0, 30.0, 40.0]
    # falls from 50 to 10 through 30 between 10 s (40) and 20 s (20): 15 s; a second dip and rise before that
    assert settles_below(t, [50.0, 40.0, 20.0, 10.0, 10.0], 30.0) == pytest.approx(15.0)
    assert settles_below(t, [20.0, 40.0, 25.0, 35.0, 10.0], 30.0) == pytest.approx(30.0 + 10 * 5 / 25)
    assert settles_below(t, [10.0, 20.0, 20.0, 10.0, 5.0], 30.0) == 0.0  # never reaches the level
    assert np.isnan(settles_below(t, [50.0, 40.0, 20.0, 10.0, 30.0], 30.0))  # ends at the level
    assert settles_below(t, [np.nan, 40.0, 20.0, np.nan, 10.0], 30.0) == pytest.approx(15.0)  # NaN skipped


def test_bulk_oil_model_responds_later_and_less_to_the_plunge(demo_results):
    r = demo_results[1]["bulk-vs-local"]
    # local: the liner follows the coolant within seconds; bulk: the sump oil lags behind its large capacity
    assert r.value("rise time lag of the bulk-oil model") > 0
    assert r.value("peak rise, local minus bulk") > 0


def test_a_warmer_liner_or_bearing_oil_each_lowers_the_demos_friction(demo_results):
    r = demo_results[1]["local-temperature"]
    # +10 K lowers viscosity, so both variants must reduce friction; which reduces it more depends on the
    # engine (the VIPER's liner advantage, thesis Section 4.7, is checked in test_thesis_bands.py)
    assert r.value("friction reduction, +10 K on the mid-stroke liner") > 0
    assert r.value("friction reduction, +10 K on the bearing oil") > 0


def test_studies_say_what_the_engine_lacks():
    g = demo_with_fuel()
    del g.links["oil_cooler"]
    with pytest.raises(GraphError, match="no oil cooler"):
        run_study("cooler-effectiveness", g, ctx=StudyContext(g, t_end=10.0))
    with pytest.raises(ThermographError, match="defines no 'fuel' signal"):
        run_study("hot-vs-cold", demo_engine())
    with pytest.raises(ThermographError, match="unknown study 'warp-drive'"):
        run_study("warp-drive", demo_engine())


def test_all_runs_what_it_can_and_names_what_it_cannot(tmp_path):
    g = demo_with_fuel()
    del g.links["oil_cooler"]
    with pytest.raises(ThermographError,
                       match=rf"1 of {len(STUDIES)} studies could not run: cooler-effectiveness .*no oil cooler"):
        run_study("all", g, tmp_path, ctx=StudyContext(g, t_end=30.0), writer=write_study)
    written = {p.parent.name for p in tmp_path.glob("*/study.json")}
    assert written == set(STUDIES) - {"cooler-effectiveness"}


def test_cli_study(tmp_path, capsys):
    assert main(["study", "local-temperature", "demo", "--out", str(tmp_path), "--quiet"]) == 0
    assert json.loads((tmp_path / "study.json").read_text())["study"] == "local-temperature"
    assert "local-temperature:" in capsys.readouterr().out
    assert main(["study", "nope", "demo", "--out", str(tmp_path)]) == 2
    assert "unknown study 'nope'" in capsys.readouterr().err


# --------------------------------------------------------------------------- CVH: the bulk-oil friction model
@pytest.fixture(scope="module")
def cvh_ctx():
    from thermograph.engine.cvh import cvh_engine
    return StudyContext(cvh_engine(), t_end=600.0)


def test_cvh_cooler_sweep_moves_piston_and_bearing_friction_with_the_bulk_oil(cvh_ctx):
    # Every CVH friction term takes the sump oil's viscosity (Eq. 3.32), so the piston assembly and the bearings
    # must move the same way, opposite to the sump oil's temperature: warmer oil, lower viscosity, less friction.
    from thermograph.studies.cooler_effectiveness import sweep
    runs, pistons, bearings = sweep(cvh_ctx, (0.2, 1.0), model=cvh_ctx.compile())
    assert pistons == ["piston_skirt", "piston_rings"] and bearings == ["main_bearings", "big_ends"]
    lo, hi = runs
    dT = float(np.mean(hi.series("T:sump") - lo.series("T:sump")))
    dWp = hi.friction_of(pistons) - lo.friction_of(pistons)
    dWb = hi.friction_of(bearings) - lo.friction_of(bearings)
    assert abs(dT) > 0.1
    assert np.sign(dWp) == np.sign(dWb) == -np.sign(dT)


def test_studies_of_the_local_model_refuse_a_bulk_oil_engine_saying_why(cvh_ctx, tmp_path, monkeypatch):
    from thermograph.studies import registry
    from thermograph.studies.runner import NotApplicable
    with pytest.raises(NotApplicable, match="bulk-oil model.*not two places to warm"):
        run_study("local-temperature", cvh_ctx.graph, ctx=cvh_ctx)
    with pytest.raises(NotApplicable, match="already take the viscosity of sump.*the two would be one"):
        run_study("bulk-vs-local", cvh_ctx.graph, ctx=cvh_ctx)
    # in 'all' they are pages saying why, not failures (the other studies are left out here: minutes on the CVH)
    monkeypatch.setattr(registry, "STUDIES", {n: registry.STUDIES[n] for n in ("local-temperature", "bulk-vs-local")})
    results = run_study("all", cvh_ctx.graph, tmp_path, ctx=cvh_ctx, writer=write_study)
    assert [r.applicable for r in results] == [False, False]
    doc = json.loads((tmp_path / "bulk-vs-local" / "study.json").read_text())
    assert doc["applicable"] is False and doc["verdict"].startswith("Not applicable to ") and doc["rows"] == []
    assert "not two places to warm" in (tmp_path / "local-temperature" / "study.html").read_text()


def test_cvh_warm_up_friction_runs_without_film_rows(cvh_ctx):
    r = run_study("warm-up-friction", cvh_ctx.graph, ctx=StudyContext(cvh_ctx.graph))
    quantities = [row["quantity"] for row in r.rows]
    assert not any("bearing friction heat carried off" in q for q in quantities)
    assert "no bearing film nodes" in r.verdict
    # the bulk model's piston assembly falls as the sump oil warms (Eq. 3.32, index 0.24)
    assert r.value("piston assembly friction reduction, 25 degC start") > 0


# ------------------------------------------------------------------------------------------- VIPER, short runs
VIPER_T_END = 600.0  # the first two urban cycles of the aNEDC: oil and coolant warming, thermostat closed


@pytest.fixture(scope="module")
def viper_ctx(viper_graph):
    return StudyContext(viper_graph, t_end=VIPER_T_END)


def test_viper_cooler_sweep_raises_piston_friction_and_lowers_bearing_friction(viper_ctx):
    from thermograph.studies.cooler_effectiveness import sweep
    runs, pistons, bearings = sweep(viper_ctx, (0.2, 1.0), model=viper_ctx.compile())
    assert set(pistons) >= {"piston_skirt", "piston_rings"} and set(bearings) >= {"main_bearings", "big_ends"}
    lo, hi = runs
    # Section 6.4.2: the better coupled oil warms (bearings fall) and the coolant, so the liner, cools (pistons rise)
    assert hi.friction_of(pistons) > lo.friction_of(pistons)
    assert hi.friction_of(bearings) < lo.friction_of(bearings)


def test_viper_oil_heater_retained_share_and_closure(viper_ctx):
    g, knob = with_oil_heater(viper_ctx.graph)
    model = viper_ctx.compile(g)
    runs = [heater_run(viper_ctx, model, knob, p, f"{p} W") for p in (0.0, 1000.0)]
    assert runs[1].fuel_g < runs[0].fuel_g
    b0, b1 = oil_balance(runs[0]), oil_balance(runs[1])
    assert b0["closure_relative"] < 1e-6 and b1["closure_relative"] < 1e-6  # the oil group's balance closes
    heat = 1000.0 * VIPER_T_END
    retained = (b1["storage"] - b0["storage"]) / heat
    assert 0 < retained < 1
    # where the rest went: the changes of the oil's other terms account for the heater's energy
    others = sum(b1["terms"].get(k, 0.0) - b0["terms"].get(k, 0.0) for k in set(b0["terms"]) | set(b1["terms"]))
    assert others == pytest.approx(b1["storage"] - b0["storage"], rel=1e-6)
    assert bearing_terms(viper_ctx.graph) and piston_terms(viper_ctx.graph)


def test_viper_warm_up_friction_keeps_the_thesiss_group_statements(viper_graph):
    # Sections 4.7 and 7.1, a 2000 rev/min warm-up from 20-25 degC: "the crankshaft group shows the largest
    # relative change", "in absolute terms the [piston's] reduction is larger", the reciprocating group falls
    # quickly and the bearings "much slower"; the piston assembly falls by 0.7 bar (within 15 % at both ends of
    # the thesis's start range; the model gives 61 kPa from 25 degC, 72 kPa from 20 degC)
    res = run_study("warm-up-friction", viper_graph, ctx=StudyContext(viper_graph))
    assert res.value("crankshaft minus piston assembly ratio (start / fully warm)") > 0
    assert res.value("piston assembly minus crankshaft reduction") > 0
    assert res.value("crankshaft minus piston assembly half-fall time") > 0
    for start in (25, 20):
        assert res.value(f"piston assembly friction reduction, {start} degC start") == pytest.approx(70.0, rel=0.15)
        assert res.value(f"crankshaft friction, start / fully warm, {start} degC start") > 1
    # the colder start gives the larger fall (viscosity rises as the start temperature falls)
    assert (res.value("crankshaft friction, start / fully warm, 20 degC start")
            > res.value("crankshaft friction, start / fully warm, 25 degC start"))
    shares = [res.value(f"share of the rubbing FMEP: {grp}") for grp in ("crankshaft", "reciprocating", "valvetrain")]
    assert sum(shares) == pytest.approx(100.0)
    # the friction law at its reference viscosity: every rubbing term of the workbook evaluated by hand at
    # 2000 rev/min with every node at 90 degC (sympy, independent of the compiled model and of the hot state)
    from thermograph.physics.registry import expand
    import sympy as sp
    subs = {sp.Symbol(n, real=True): p.value for n, p in viper_graph.parameters.items()}
    subs.update({sp.Symbol("N", real=True): 2000.0, sp.Symbol("torque", real=True): 30.0})
    subs.update({sp.Symbol(f"T_{n}", real=True): 363.15 for n in viper_graph.nodes})
    by_hand = 0.0
    for fr in viper_graph.frictions.values():
        if fr.group != "auxiliary":
            expr = fr.fmep
            for _ in range(6):  # parameters given by formulas of other parameters
                expr = expr.xreplace(subs)
            by_hand += float(expand(expr).evalf())
    assert res.value("rubbing FMEP, fully warm, every viscosity at 90 degC") == pytest.approx(by_hand, rel=1e-9)
    # the fully warm engine runs above 90 degC (sump, liner and films near 110 degC): less friction than at 90
    assert res.value("rubbing FMEP, fully warm") < by_hand


def test_sensitivity_rows_follow_the_thermal_mass(demo_fuel):
    from thermograph.studies.sensitivity import COLUMNS, VARIANTS, sensitivity
    ctx = StudyContext(demo_fuel, t_end=DEMO_T_END)
    columns, rows = sensitivity(ctx)
    # a variant scaling a workbook parameter the engine lacks (the demo has no QC1C2 constant) is left out
    has = ctx.study_model().base_parameters
    assert columns == COLUMNS and [r[0] for r in rows] == [v.label for v in VARIANTS if all(n in has for n in v.scale)]
    # the thermal-mass, mist and start variants (seven) apply to any engine
    assert len(rows) == len(VARIANTS) - sum(not all(n in has for n in v.scale) for v in VARIANTS) >= 7
    by = {r[0]: dict(zip(columns, r)) for r in rows}
    # the as-built row is the hot-vs-cold study's pair, by the same definitions
    hvc = run_study("hot-vs-cold", demo_fuel, ctx=ctx)
    assert by["as built"]["cold-start penalty [%]"] == pytest.approx(hvc.value("cold-start penalty"), rel=1e-9)
    # more thermal mass warms the engine more slowly, so the cold start does more friction work
    extra = [by[k]["extra friction work [kJ]"] for k in ("as built", "structure heat capacity x1.5",
                                                          "structure heat capacity x2")]
    assert extra[0] < extra[1] < extra[2]
    assert by["structure x2 and coolant x1.5"]["extra friction work [kJ]"] > extra[2]
    # a colder start costs more friction; heat into the oil saves fuel in every variant
    assert by["start and test cell at 20 degC"]["extra friction work [kJ]"] > extra[0]
    assert all(r[columns.index("1 kW oil heating: fuel benefit [%]")] > 0 for r in rows)


def test_viper_sensitivity_the_oil_warms_later_with_more_thermal_mass(viper_graph):
    from thermograph.studies.sensitivity import Variant, sensitivity
    variants = (Variant("as built"), Variant("x2", {("capacity_scales", "structure"): 2.0}),
                Variant("C1 x0.8", scale={"C1_qc1c2": 0.8}))
    columns, rows = sensitivity(StudyContext(viper_graph), variants)
    by = {r[0]: dict(zip(columns, r)) for r in rows}
    t90 = "bulk oil at 90 degC [s]"
    assert 0 < by["as built"][t90] < by["x2"][t90] < 1180  # twice the structure's capacity: reached later
    # and it stays further behind the hot start for longer (it may not join it before the end: NaN)
    join = "bulk oil within 5 K of the hot start [s]"
    assert 0 < by["as built"][join] < 1180 and not by["x2"][join] <= by["as built"][join]
    c90 = "coolant at 90 degC [s]"  # the coolant too, and before the oil (it leads the oil, Section 5.5)
    assert 0 < by["as built"][c90] < by["x2"][c90] and by["as built"][c90] < by["as built"][t90]
    assert by["x2"]["cold-start penalty [%]"] > by["as built"]["cold-start penalty [%]"]
    # the QC1C2 heat is linear in C1 (Eq. 3.5-3.6); the fuel changes a little with the friction, so about 0.8x
    gas = "gas-side heat, cold start [% of fuel energy]"
    assert by["C1 x0.8"][gas] == pytest.approx(0.8 * by["as built"][gas], rel=0.02)
    # a stable hot start: the fully warm fuel hardly moves with the structure's capacity (< 0.1 %)
    assert by["x2"]["hot-start fuel [g]"] == pytest.approx(by["as built"]["hot-start fuel [g]"], rel=1e-3)


def _film_rig(m, R, cp=2000.0, fmep=10.0):
    # a bearing film fed from and drained to an oil volume, tied through R to metal; both so large that they
    # stay at the start temperature: the film's balance P = m cp (T_f - T_0) + (T_f - T_0) / R (Eq. 5.17)
    from thermograph.graph import EngineGraph
    g = EngineGraph("film_rig", displacement="V_d")
    g.input("N")
    g.parameter("V_d", 0.002, "m^3", "swept volume")
    g.fluid("sump", 1e12, cp, "oil")
    g.solid("metal", 1e12, "bearings")
    g.film("bearing_film", cp, "oil")
    g.flow("feed", "sump", "bearing_film", m)
    g.flow("drain", "bearing_film", "sump", m)
    g.resistance("film_to_metal", "bearing_film", "metal", R)
    g.friction("main", fmep, "crankshaft", "bearing_film", viscosity_node="bearing_film")
    return g


@pytest.mark.parametrize("m, R", [(0.05, 0.01), (0.02, 0.01), (0.05, 0.035)])
def test_film_heat_to_oil_is_the_share_of_equation_5_17(m, R):
    from thermograph.studies.warm_up_friction import film_heat_to_oil
    g = _film_rig(m, R)
    ctx = StudyContext(g)
    d = ctx.run(ctx.compile(), "fixed:3000:0:120", 330.0)
    # with inlet oil and metal at the same temperature the oil carries m cp / (m cp + 1 / R) of the friction heat
    # (the energies are the solver's integrals: a few 1e-9 relative here, so 1e-7)
    share = 100.0 * m * 2000.0 / (m * 2000.0 + 1.0 / R)
    assert film_heat_to_oil(d, 0.0, 120.0) == pytest.approx(share, rel=1e-7)
    assert film_heat_to_oil(d, 60.0, 120.0) == pytest.approx(share, rel=1e-7)


def test_valvetrain_structure_ratio_of_a_stream_between_head_metal_and_sump():
    from thermograph.graph import EngineGraph
    from thermograph.studies.oil_heat_sources import valvetrain_structure_ratio
    m, cp, hA, T_in, T_h, fmep, Vd, N = 0.02, 2000.0, 50.0, 330.0, 360.0, 4.0, 0.002, 3000.0
    g = EngineGraph("valvetrain_rig", displacement="V_d")
    g.input("N")
    g.parameter("V_d", Vd, "m^3", "swept volume")
    # capacities large enough to hold their temperatures (about 1e-5 K drift in 60 s, 4e-7 of the ratio), small
    # enough for the audit's rounding (C T is 3e12 J)
    g.fluid("sump", 1e10, cp, "oil")
    g.solid("head", 1e10, "head")
    g.stream("valvetrain", cp, group="oil")
    g.flow("feed", "sump", "valvetrain", m)
    g.flow("drain", "valvetrain", "sump", m)
    g.convection("head_oil", "head", "valvetrain", area=1.0, h=hA)
    g.friction("cams", fmep, "valvetrain", "valvetrain")
    ctx = StudyContext(g)
    d = ctx.run(ctx.compile(), "fixed:3000:0:60", {"sump": T_in, "head": T_h})
    # well-mixed stream (outlet temperature): m cp (T_o - T_in) = hA (T_h - T_o) + P
    P = fmep * 1e3 * Vd * N / 120
    T_o = (m * cp * T_in + hA * T_h + P) / (m * cp + hA)
    assert valvetrain_structure_ratio(d) == pytest.approx(hA * (T_h - T_o) / P, rel=1e-6)



def test_viper_hot_vs_cold_warm_up_times_are_the_run_summarys(viper_ctx):
    # two implementations of the first crossing (the study's and summary.json's) on the same cold run; in the
    # first 600 s the coolant reaches 90 degC (about 340 s) and the sump oil does not (about 660 s)
    from thermograph.report.summary import warm_up
    from thermograph.studies import hot_vs_cold
    r = hot_vs_cold.study(viper_ctx)
    cold = viper_ctx.run(viper_ctx.study_model(), "anedc", "cold")
    w = warm_up(cold.result, ["sump", "coolant"])["nodes"]
    assert w["sump"]["reached_s"]["90"] is None and w["coolant"]["reached_s"]["90"] is not None
    v = r.value("time for the bulk oil to reach 90 degC")
    assert v is None or np.isnan(v)
    assert r.value("time for the coolant to reach 90 degC") == pytest.approx(w["coolant"]["reached_s"]["90"],
                                                                             abs=1e-9)


def test_time_to_join_hot_of_two_first_order_warm_ups():
    # hot start held at 380 K, cold start T(t) = 380 - 80 exp(-t/300) K: the lag 80 exp(-t/300) falls to 5 K at
    # t = 300 ln 16 = 831.8 s; sampled every 2 s the linear interpolation of an exponential is within 0.1 s
    from thermograph.studies.hot_vs_cold import time_to_join_hot

    class Run:
        def __init__(self, time, T):
            self.time, self._T = time, T

        def series(self, name):
            assert name == "T:sump"
            return self._T

    t = np.arange(0.0, 1181.0, 2.0)
    hot = Run(t[::5], np.full(t[::5].size, 380.0))  # a coarser grid: interpolated onto the cold run's
    cold = Run(t, 380.0 - 80.0 * np.exp(-t / 300.0))
    assert time_to_join_hot(cold, hot, "sump") == pytest.approx(300 * np.log(16), abs=0.1)
    assert time_to_join_hot(cold, hot, "sump", within=2.0) == pytest.approx(300 * np.log(40), abs=0.1)
    assert np.isnan(time_to_join_hot(cold, hot, "sump", within=0.1))  # 80 exp(-1180/300) = 1.6 K at the end
    assert time_to_join_hot(cold, hot, "sump", within=100.0) == 0.0  # never that far behind
    # a cold run that overshoots the hot one after falling behind counts as joined where the lag last passed 5 K
    over = Run(t, 380.0 - 80.0 * np.exp(-t / 300.0) + np.where(t > 900, 10.0, 0.0))
    assert time_to_join_hot(over, hot, "sump") == pytest.approx(300 * np.log(16), abs=0.1)


def test_fuel_by_part_splits_the_cycle_at_the_eudc():
    # fuel f(t) = 1 + t/1180 g/s over the aNEDC's 1180 s, sampled at 7 s (780 s is not a sample): the urban part
    # is 780 + 780^2/2360 g and the extra-urban part 400 + (1180^2 - 780^2)/2360 g; the trapezoidal rule is exact
    # on a straight line, so the split is too
    from thermograph.engine.cycles import get_cycle
    from thermograph.studies.hot_vs_cold import fuel_by_part

    class Run:
        time = np.append(np.arange(0.0, 1180.0, 7.0), 1180.0)

        def series(self, name):
            assert name == "fuel"
            return 1 + self.time / 1180.0

    cycle = get_cycle("anedc")
    urban, extra = fuel_by_part(Run(), cycle)
    assert urban == pytest.approx(780 + 780 ** 2 / 2360, rel=1e-12)
    assert extra == pytest.approx(400 + (1180 ** 2 - 780 ** 2) / 2360, rel=1e-12)
    short = Run()
    short.time = np.arange(0.0, 900.0, 7.0)  # stops inside the EUDC: no split
    assert fuel_by_part(short, cycle) is None
    assert fuel_by_part(Run(), get_cycle("fixed:2000:30:1180")) is None  # no EUDC phase
