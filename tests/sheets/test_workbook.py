"""Workbook <-> graph round trips, edits by openpyxl, and the template."""

from __future__ import annotations

import math

import numpy as np
import openpyxl
import pytest
import sympy as sp

from thermograph.compile import compile_graph
from thermograph.engine.demo import demo_engine
from thermograph.errors import WorkbookError
from thermograph.graph import EngineGraph
from thermograph.physics import registry
from thermograph.sheets.workbook import read_workbook, write_workbook


def _state(model, T=330.0):
    z = np.concatenate([np.full(model.n, T) + np.arange(model.n), np.zeros(model.q)])
    u = np.array([{"N": 2500.0, "torque": 60.0, "T_amb": 290.0}.get(n, 1.0) for n in model.inputs])
    s = np.asarray(model.switch_initial, dtype=float)
    return z, u, s


@pytest.fixture(scope="module")
def demo_book(tmp_path_factory):
    path = tmp_path_factory.mktemp("wb") / "demo.xlsx"
    write_workbook(demo_engine(), path)
    return path


@pytest.fixture(scope="module")
def demo_models(demo_book):
    return compile_graph(demo_engine(), use_cache=False), compile_graph(read_workbook(demo_book), use_cache=False)


def test_demo_round_trip_same_equations(demo_models):
    # the demo holds sympy Floats; the workbook gives back exact Rationals of the same doubles,
    # so the compiled right-hand sides agree to rounding
    orig, back = demo_models
    assert orig.states == back.states and orig.inputs == back.inputs
    z, u, s = _state(orig)
    ra, rb = orig.rhs(0.0, z, u, s), back.rhs(0.0, z[: back.n + back.q], u, s)
    np.testing.assert_allclose(rb[: back.n], ra[: orig.n], rtol=1e-10, atol=1e-12)
    # energy integrals by name; the demo's float fractions 0.25 + 0.2 + 0.55 miss 1 by one ulp,
    # which makes a (zero) 'gas_heat@boundary' integral that the exact workbook fractions do not need
    qa = dict(zip(orig.quadrature_names, ra[orig.n:]))
    qb = dict(zip(back.quadrature_names, rb[back.n:]))
    assert set(qa) - set(qb) <= {"gas_heat@boundary"} and abs(qa.get("gas_heat@boundary", 0.0)) < 1e-9
    for k, v in qb.items():
        assert math.isclose(v, qa[k], rel_tol=1e-10, abs_tol=1e-9), k


def test_read_write_read_same_fingerprint(demo_book, tmp_path):
    g1 = read_workbook(demo_book)
    write_workbook(g1, tmp_path / "again.xlsx")
    g2 = read_workbook(tmp_path / "again.xlsx")
    assert g1.fingerprint() == g2.fingerprint()
    assert g2.displacement == "V_d" and g2.name == "demo_i4"
    assert [p.value for p in g1.parameters.values()] == [p.value for p in g2.parameters.values()]


def test_reading_leaves_the_file_unchanged(demo_book):
    before = demo_book.read_bytes()
    read_workbook(demo_book)
    assert demo_book.read_bytes() == before


def test_write_refuses_to_overwrite(demo_book):
    with pytest.raises(WorkbookError, match="exists; pass force=True"):
        write_workbook(demo_engine(), demo_book)


def _bore_graph():
    g = EngineGraph("bore", displacement="V_d")
    P = g.parameter
    P("BORE", 0.0875, "m")
    P("STROKE", 0.083, "m")
    P("A_piston", sp.pi * sp.Symbol("BORE", real=True) ** 2 / 4, "m^2")
    P("V_d", 4 * sp.Symbol("A_piston", real=True) * sp.Symbol("STROKE", real=True), "m^3")
    g.solid("piston", 1620)
    g.boundary("ambient", g.input("T_amb"))
    g.convection("crown", "piston", "ambient", area=sp.Symbol("A_piston", real=True), h=10)
    g.switch("open", 0.0, "a two-state switch")
    g.event("opens", sp.Symbol("T_piston", real=True) - 360, {"open": 1.0}, direction=1)
    g.signal("crown_heat", 10 * sp.Symbol("A_piston", real=True) * (sp.Symbol("T_piston", real=True) - 300), "W")
    return g


def test_parameter_formulas_are_excel_formulas_over_defined_names(tmp_path):
    path = write_workbook(_bore_graph(), tmp_path / "bore.xlsx")
    wb = openpyxl.load_workbook(path)
    ws = wb["Parameters"]
    assert ws["B4"].value == "=PI()*BORE^2/4"
    assert ws["B4"].data_type == "f"  # Excel computes it
    assert wb.defined_names["BORE"].attr_text == "'Parameters'!$B$2"
    # a link expression over a node temperature is not computable by Excel: text
    assert wb["Events"]["D3"].data_type == "s"


def test_defined_names_off_their_rows_are_warned_about(tmp_path):
    # Excel evaluates BORE through its defined name, thermograph reads the row: rows sorted after the names were
    # made, or a row typed without a name, make Excel show other numbers than thermograph computes
    path = write_workbook(_bore_graph(), tmp_path / "bore.xlsx")
    assert read_workbook(path).metadata["warnings"] == []
    wb = openpyxl.load_workbook(path)
    ws = wb["Parameters"]
    for c in "ABCDE":  # swap the BORE and STROKE rows, as a sort would; the names stay on B2 and B3
        ws[f"{c}2"].value, ws[f"{c}3"].value = ws[f"{c}3"].value, ws[f"{c}2"].value
    del wb.defined_names["A_piston"]
    wb.save(path)
    warnings = read_workbook(path).metadata["warnings"]
    assert warnings == [
        "Parameters!B2: the defined name STROKE refers to Parameters!B3, not to this row's value: Excel computes "
        "the formulas that use STROKE from there and thermograph from this row (rows sorted or moved after the "
        "names were made?); point the name at Parameters!B2 in Excel's Name Manager",
        "Parameters!B3: the defined name BORE refers to Parameters!B2, not to this row's value: Excel computes "
        "the formulas that use BORE from there and thermograph from this row (rows sorted or moved after the names "
        "were made?); point the name at Parameters!B3 in Excel's Name Manager",
        "Parameters!B4: parameter A_piston has no defined name: Excel gives #NAME? in formulas that use it; add it "
        "in Excel's Name Manager (A_piston = 'Parameters'!$B$4)"]
    # thermograph's values follow the rows
    from thermograph.graph.parameters import resolve
    assert resolve(read_workbook(path).parameters)["BORE"] == pytest.approx(0.0875)


def test_a_moved_row_that_shifts_many_names_is_one_warning(tmp_path):
    # one row cut and pasted at the end shifts every name below it by a row: 50 warnings would say the same
    g = EngineGraph("many")
    for i in range(8):
        g.parameter(f"len_{i}", float(i + 1), "m")
    path = write_workbook(g, tmp_path / "many.xlsx")
    wb = openpyxl.load_workbook(path)
    ws = wb["Parameters"]
    first = [c.value for c in ws[2]]
    ws.delete_rows(2)
    ws.append(first)
    wb.save(path)
    warnings = read_workbook(path).metadata["warnings"]
    assert len(warnings) == 1, warnings
    assert warnings[0].startswith("Parameters!B2: 8 defined names refer to other cells than their rows' values "
                                  "(len_1 refers to Parameters!B3; also len_2, len_3, len_4 ...)")
    assert "Create from Selection" in warnings[0]


def test_editing_bore_changes_derived_quantities(tmp_path):
    path = write_workbook(_bore_graph(), tmp_path / "bore.xlsx")
    wb = openpyxl.load_workbook(path)
    wb["Parameters"]["B2"].value = 0.1
    wb.save(path)
    g = read_workbook(path)
    from thermograph.graph.parameters import resolve
    vals = resolve(g.parameters)
    # hand calculation: A = pi 0.1^2 / 4, V_d = 4 A 0.083
    assert math.isclose(vals["A_piston"], math.pi * 0.01 / 4, rel_tol=1e-14)
    assert math.isclose(vals["V_d"], 4 * math.pi * 0.01 / 4 * 0.083, rel_tol=1e-14)
    model = compile_graph(g, use_cache=False)
    assert math.isclose(model.parameter("A_piston"), math.pi * 0.01 / 4, rel_tol=1e-14)


def test_events_switches_signals_round_trip(tmp_path):
    g = _bore_graph()
    g1 = read_workbook(write_workbook(g, tmp_path / "a.xlsx"))
    assert g1.fingerprint() == g.fingerprint()
    assert g1.events["opens"].assign == {"open": 1.0} and g1.events["opens"].direction == 1
    assert g1.switches["open"].description == "a two-state switch"
    assert g1.signals["crown_heat"][1] == "W"


def test_adding_a_link_row_adds_its_heat(tmp_path):
    g = _bore_graph()
    path = write_workbook(g, tmp_path / "b.xlsx")
    base = compile_graph(read_workbook(path), use_cache=False)
    wb = openpyxl.load_workbook(path)
    ws = wb["Links"]
    header = [c.value for c in ws[1]]
    row = {"name": "skirt", "kind": "resistance", "a": "piston", "b": "ambient", "R [K/W]": 0.5}
    ws.append([row.get(h) for h in header])
    wb.save(path)
    more = compile_graph(read_workbook(path), use_cache=False)
    z, u, s = _state(base)
    d = more.rhs(0.0, z, u, s)[0] - base.rhs(0.0, z, u, s)[0]
    # hand calculation: Q = (T_piston - T_amb)/R = (330 - 290)/0.5 = 80 W, over C = 1620 J/K
    assert math.isclose(d, -80.0 / 1620.0, rel_tol=1e-12)


def test_adding_source_and_friction_rows(tmp_path):
    g = _bore_graph()
    path = write_workbook(g, tmp_path / "c.xlsx")
    base = compile_graph(read_workbook(path), use_cache=False)
    wb = openpyxl.load_workbook(path)
    for sheet, row in (("Sources", {"name": "heater", "power [W]": "=162", "to": "piston"}),
                       ("Friction", {"name": "rings", "group": "reciprocating", "fmep [kPa]": 10,
                                     "heat_to": "piston: 1"})):
        ws = wb[sheet]
        ws.append([row.get(c.value) for c in ws[1]])
    wb.save(path)
    more = compile_graph(read_workbook(path), use_cache=False)
    z, u, s = _state(base)
    assert "N" in more.inputs  # friction power uses N: declared automatically
    u2 = np.array([{"N": 2500.0, "T_amb": 290.0}.get(n, 1.0) for n in more.inputs])
    d = more.rhs(0.0, z, u2, s)[0] - base.rhs(0.0, z, u, s)[0]
    V_d = 4 * math.pi * 0.0875 ** 2 / 4 * 0.083
    # hand calculation: 162 W heater + friction 10 kPa * 1e3 * V_d * 2500/120 [W], over 1620 J/K
    assert math.isclose(d, (162 + 10e3 * V_d * 2500 / 120) / 1620, rel_tol=1e-12)


def test_materials_mass_volume_and_conduction_k(tmp_path):
    path = tmp_path / "m.xlsx"
    wb = openpyxl.Workbook()
    wb.remove(wb.active)
    data = {
        "Parameters": [["name", "value"], ["m_head", 14], ["V_blk", "=0.002*2"]],
        "Materials": [["name", "density [kg/m^3]", "cp [J/(kg K)]", "k [W/(m K)]"],
                      ["aluminium", 2700, 900, 160], ["iron", 7200, 460, 54]],
        "Nodes": [["name", "kind", "material", "volume", "mass", "capacity", "cp"],
                  ["head", "solid", "aluminium", None, "=m_head"],
                  ["block", "solid", "iron", "=V_blk", None, None],
                  ["liner", "solid", "iron", None, None, 3000]],
        "Links": [["name", "kind", "a", "b", "area", "dx"], ["hb", "conduction", "head", "block", 0.01, 0.02],
                  ["lb", "conduction", "liner", "block", 0.01, 0.02]],
    }
    for name, rows in data.items():
        ws = wb.create_sheet(name)
        for r in rows:
            ws.append(r)
    wb.save(path)
    g = read_workbook(path)
    m_head, V_blk = sp.Symbol("m_head", real=True), sp.Symbol("V_blk", real=True)
    assert g.nodes["head"].capacity == 900 * m_head           # mass x material cp
    assert g.nodes["block"].capacity == 7200 * 460 * V_blk    # volume x density x cp
    assert g.nodes["liner"].capacity == 3000                  # a capacity as given
    assert g.links["hb"].params["k_a"] == 160 and g.links["hb"].params["k_b"] == 54
    # materials are written back and read again to the same graph
    g2 = read_workbook(write_workbook(g, tmp_path / "m2.xlsx"))
    assert g2.fingerprint() == g.fingerprint()
    assert g2.metadata["materials"]["iron"]["k"] == 54


def test_correlation_calls_round_trip(tmp_path):
    g = EngineGraph("corr", displacement="V_d")
    g.parameter("V_d", 0.002, "m^3")
    g.input("N")
    for k, v in (("oil_A", 6.9e-5), ("oil_B", 979.0), ("oil_C", 158.15)):
        g.parameter(k, v)
    g.solid("liner", 2000)
    g.boundary("air", 300)
    T = sp.Symbol("T_liner", real=True)
    A, B, C = (sp.Symbol(n, real=True) for n in ("oil_A", "oil_B", "oil_C"))
    g.friction("piston", 20 * registry.call("vogel", T, A, B, C) / registry.call("vogel", 363.15, A, B, C),
               "reciprocating", "liner", viscosity_node="liner")
    g.resistance("r", "liner", "air", 0.1)
    g.metadata["oil_parameters"] = ["oil_A", "oil_B", "oil_C"]
    g.metadata["oil"] = "Ford 913c"
    path = write_workbook(g, tmp_path / "corr.xlsx")
    assert "vogel(T_liner,oil_A,oil_B,oil_C)" in openpyxl.load_workbook(path)["Friction"]["C2"].value
    g1 = read_workbook(path)
    assert g1.metadata["oil"] == "Ford 913c" and "oil_B" in g1.parameters
    g2 = read_workbook(write_workbook(g1, tmp_path / "corr2.xlsx"))
    assert g1.fingerprint() == g2.fingerprint()
    assert g1.frictions["piston"].fmep.atoms(sp.core.function.AppliedUndef)


def test_description_starting_with_equals_stays_text(tmp_path):
    g = _bore_graph()
    g.parameter("x", 1, description="=HYPERLINK(\"evil\")")
    path = write_workbook(g, tmp_path / "t.xlsx")
    cell = openpyxl.load_workbook(path)["Parameters"]["D6"]
    assert cell.data_type == "s" and cell.value.startswith("=HYPERLINK")
    assert read_workbook(path).parameters["x"].description == "=HYPERLINK(\"evil\")"


def test_template_reads_back_and_documents_itself(tmp_path):
    from thermograph.sheets import schema
    from thermograph.sheets.functions import REGISTRY
    from thermograph.sheets.template import new_workbook
    path = new_workbook(tmp_path / "new.xlsx")
    g = read_workbook(path)
    # one example row per sheet; the block's capacity comes from mass 20 kg x aluminium cp 900 J/(kg K)
    assert g.nodes["block"].capacity == 18000
    assert g.displacement == "V_d" and g.metadata["operating"]["cycle"] == "anedc"
    assert g.switches and g.events and g.signals and g.flows and g.frictions and g.sources
    wb = openpyxl.load_workbook(path)
    for spec in schema.SHEETS:
        ws = wb[spec.name]
        assert ws.max_row >= 2, spec.name
        assert all(c.comment is not None for c in ws[1] if c.value), spec.name
    formulas = {dv.formula1 for dv in wb["Nodes"].data_validations.dataValidation}
    assert '"solid,fluid,stream,film,boundary"' in formulas and "Materials!$A$2:$A$500" in formulas
    assert any("crankshaft" in dv.formula1 for dv in wb["Friction"].data_validations.dataValidation)
    listed = {wb["Functions"].cell(row=r, column=1).value for r in range(2, wb["Functions"].max_row + 1)}
    assert {"vogel", "SQRT"} <= listed and len(listed) == len(REGISTRY)
    with pytest.raises(WorkbookError, match="exists; pass --force"):
        new_workbook(path)
    new_workbook(path, force=True)


def test_a_capacity_on_a_stream_node_is_warned_about(tmp_path):
    # a stream's balance is quasi-steady (no heat held): a mass typed there would change nothing when edited
    from thermograph.sheets.template import new_workbook
    path = new_workbook(tmp_path / "new.xlsx")
    assert read_workbook(path).metadata["warnings"] == []  # the template itself reads cleanly
    wb = openpyxl.load_workbook(path)
    ws = wb["Nodes"]
    head = [c.value for c in ws[1]]
    row = next(r for r in range(2, ws.max_row + 1) if ws.cell(r, head.index("kind") + 1).value == "stream")
    col = next(i for i, h in enumerate(head, start=1) if str(h).startswith("mass"))
    ws.cell(row, col).value = 3.0
    wb.save(path)
    name = ws.cell(row, head.index("name") + 1).value
    cell = f"Nodes!{openpyxl.utils.get_column_letter(col)}{row}"
    assert read_workbook(path).metadata["warnings"] == [
        f"{cell}: a stream node holds no heat (its balance is quasi-steady), so node {name}'s mass is not used; "
        f"make it a fluid node to give it a heat capacity"]


def test_an_if_on_a_temperature_is_warned_about(tmp_path):
    # a thermostat written as IF(T_piston > 360, 50, 10) jumps at 360 K: the implicit stepper chatters there
    g = _bore_graph()
    T = sp.Symbol("T_piston", real=True)
    g.convection("jumpy", "piston", "ambient", area=0.01, h=sp.Piecewise((50.0, T > 360), (10.0, True)))
    path = write_workbook(g, tmp_path / "jumpy.xlsx")
    (warning,) = read_workbook(path).metadata["warnings"]
    assert warning.startswith("Links!A3: link jumpy, h switches with IF() on T_piston: the solver shrinks its steps")
    # a ramp over a few K is smooth: no warning
    g = _bore_graph()
    g.convection("ramp", "piston", "ambient", area=0.01, h=10.0 + 40.0 * sp.Min(sp.Max((T - 355) / 10, 0), 1))
    assert read_workbook(write_workbook(g, tmp_path / "ramp.xlsx")).metadata["warnings"] == []


def test_cli_new(tmp_path, capsys):
    from thermograph.cli import main
    path = tmp_path / "cli.xlsx"
    assert main(["new", str(path)]) == 0 and "wrote" in capsys.readouterr().out
    assert main(["new", str(path)]) == 2
    assert "exists; pass --force" in capsys.readouterr().err
    assert main(["new", str(path), "--force"]) == 0
    assert read_workbook(path).name == "my_engine"


def test_a_friction_row_added_to_the_viper_workbook_moves_its_fuel(tmp_path):
    # VIPER's fuel reads FMEP_total, the built-in sum of every Friction row: a row added in the workbook must
    # raise the fuel (before, the Signals sheet held a written-out sum and the fuel ignored the new row)
    import shutil
    from pathlib import Path
    path = tmp_path / "viper_more.xlsx"
    shutil.copy(Path(__file__).resolve().parents[2] / "engines" / "viper.xlsx", path)
    base = compile_graph(read_workbook(path))
    wb = openpyxl.load_workbook(path)
    ws = wb["Friction"]
    row = {"name": "extra_fric", "group": "crankshaft", "fmep [kPa]": 20, "heat_to": "sump", "regime": "boundary"}
    ws.append([row.get(c.value) for c in ws[1]])
    wb.save(path)
    more = compile_graph(read_workbook(path))
    inputs = {"N": 2000.0, "torque": 30.0, "T_amb": 298.15}

    def signals(m):
        x = np.full(m.n, 350.0)
        u = np.array([inputs.get(n, m.graph.inputs[n].nominal) for n in m.inputs])
        return m.observe(0.0, x, u, np.asarray(m.switch_initial, float))

    a, b = signals(base), signals(more)
    assert float(b["FMEP_engine"] - a["FMEP_engine"]) == pytest.approx(20.0, rel=1e-12)
    assert float(b["FMEP:total"]) == pytest.approx(float(b["FMEP_engine"]), rel=1e-12)
    # the fuel closes the indicated work (Eq. 6.1): m_f eta_c eta_gi Q_LHV = (BMEP + FMEP + PMEP) V_d N / 120
    p = {k: more.parameter(k) for k in ("eta_c", "eta_gi", "Q_LHV")}
    p["V_d"] = more.parameter(more.graph.displacement)  # 1.999e-3 m^3
    for s in (a, b):
        indicated = (float(s["BMEP"]) + 1e3 * float(s["FMEP_engine"]) + float(s["PMEP_Pa"])) * p["V_d"] * 2000 / 120
        assert float(s["m_fuel"]) * p["eta_c"] * p["eta_gi"] * p["Q_LHV"] == pytest.approx(indicated, rel=1e-4)
    # so 20 kPa more friction at 2000 rev/min, 666 W of work, costs 666 / (0.98 * 0.30 * 44 MJ/kg) = 51.5 mg/s of
    # fuel, less the little the pumping loss falls with more air: between 0.9x and 1.0x of that
    extra = 20e3 * p["V_d"] * 2000 / 120 / (p["eta_c"] * p["eta_gi"] * p["Q_LHV"])
    assert 0.9 * extra < float(b["m_fuel"] - a["m_fuel"]) <= 1.0 * extra


def test_fmep_total_is_built_in_and_reserved(tmp_path):
    from thermograph.errors import GraphError
    g = demo_engine()
    fuel = g.signal("fmep_kw", sp.Symbol("FMEP_total", real=True) * 2, "kPa")
    model = compile_graph(g, use_cache=False)
    x = np.full(model.n, 340.0)
    u = np.array([{"N": 2500.0, "torque": 60.0, "T_amb": 290.0}.get(n, 1.0) for n in model.inputs])
    o = model.observe(0.0, x, u, np.asarray(model.switch_initial, float))
    assert float(o["fmep_kw"]) == pytest.approx(2 * float(o["FMEP:total"]), rel=1e-12)
    assert str(fuel) == "fmep_kw"
    # a workbook that defines the name itself, or a friction term that reads it, is refused
    clash = demo_engine()
    clash.parameter("FMEP_total", 1.0, "kPa")
    with pytest.raises(GraphError, match="built-in name"):
        clash.validate()
    loop = demo_engine()
    loop.friction("self_ref", sp.Symbol("FMEP_total", real=True) * 0.1, "auxiliary", next(iter(loop.nodes)))
    with pytest.raises(GraphError, match="cannot use FMEP_total"):
        loop.validate()
