"""The Excel audit workbook: sheets, units, frozen headers, charts, the numbers of summary.json, the template."""

import json
import shutil
import zipfile

import pandas as pd
import pytest
from openpyxl import load_workbook

from conftest import FORMULA, HOSTILE
from thermograph.report.tables import resolve

SHEETS = ("Summary", "EnergyAudit", "FrictionDistribution", "Timeseries", "Equations")
#: openpyxl writes numbers with 16 significant digits ("%.16g"), so a value read back differs from the
#: double in summary.json by at most half a unit in the 16th digit.
REL = 1e-15


@pytest.fixture(scope="module")
def workbook(cli_outputs):
    return load_workbook(cli_outputs / "audit.xlsx")


def _keyed(ws, key_col, value_col, header_row=1):
    """(key, value) of every row of a sheet that has a JSON pointer in ``key_col``."""
    out = []
    for row in ws.iter_rows(min_row=header_row + 1, values_only=True):
        key = row[key_col] if len(row) > key_col else None
        if isinstance(key, str) and key.startswith("/"):
            out.append((key, row[value_col]))
    return out


def test_sheets_frozen_headers_and_charts(workbook):
    assert set(SHEETS) <= set(workbook.sheetnames) and "_charts" not in workbook.sheetnames
    for name in SHEETS:
        assert workbook[name].freeze_panes, name
    charts = {name: len(workbook[name]._charts) for name in SHEETS}
    assert charts["Summary"] == 3 and charts["EnergyAudit"] == 1 and charts["FrictionDistribution"] == 3


def test_timeseries_has_units_in_headers_and_the_csv_numbers(workbook, cli_outputs):
    ws = workbook["Timeseries"]
    headers = [c.value for c in ws[1]]
    assert headers[:1] == ["time [s]"]
    assert {"T:coolant [degC]", "T:sump [degC]", "FMEP:total [kPa]", "P:main_bearings [W]", "N [rev/min]",
            "torque [N m]", "T_amb [degC]"} <= set(headers)
    assert all(h.endswith("]") for h in headers), [h for h in headers if not h.endswith("]")]
    csv = pd.read_csv(cli_outputs / "timeseries.csv")
    rows = list(ws.iter_rows(min_row=2, values_only=True))
    assert len(rows) == len(csv) == 301
    col = {h: i for i, h in enumerate(headers)}
    for name in ("T:sump", "FMEP:total", "N"):
        h = next(x for x in headers if x.split(" [")[0] == name)
        got = [r[col[h]] for r in rows]
        assert got == pytest.approx(csv[name].tolist(), rel=1e-9)  # the CSV keeps 10 digits
    assert ws["B2"].number_format == "0.000"


def test_audit_numbers_are_the_numbers_of_summary_json(workbook, cli_outputs):
    summary = json.loads((cli_outputs / "summary.json").read_text())
    pairs = _keyed(workbook["EnergyAudit"], key_col=6, value_col=4)
    pairs += _keyed(workbook["Summary"], key_col=3, value_col=1, header_row=4)
    fd = workbook["FrictionDistribution"]
    pairs += _keyed(fd, key_col=5, value_col=1) + _keyed(fd, key_col=6, value_col=3)
    keys = {k for k, _ in pairs}
    assert {"/energy/brake", "/energy/friction", "/groups/oil/storage", "/groups/block/closure",
            "/oil_heat_sources/in", "/film_heat/generated", "/friction/groups/crankshaft/work_kJ",
            "/final/FMEP_kPa/total"} <= keys
    assert len(pairs) > 60
    for key, value in pairs:
        expected = resolve(summary, key)
        if expected is None:
            assert value is None, key
        elif isinstance(expected, bool):
            assert value == expected, key
        else:
            assert value == pytest.approx(expected, rel=REL, abs=0), key
    assert workbook["EnergyAudit"]["E3"].number_format == "0.0"


def test_sheets_print_whole_and_wrapped_headers_have_room(workbook):
    # LibreOffice keeps a saved row's height: a header wrapped on two lines was drawn over the first data row, and
    # portrait pages split the Summary's columns and charts (audit R4, R7)
    fd = workbook["FrictionDistribution"]
    header = next(r for r in range(1, fd.max_row + 1) if fd.cell(r, 1).value == "friction term")
    assert fd.row_dimensions[1].height >= 30 and fd.row_dimensions[header].height >= 30  # "share of FMEP [%]"
    for name in ("Summary", "EnergyAudit", "FrictionDistribution", "WarmUp"):
        ps = workbook[name].page_setup
        assert (ps.orientation, ps.fitToWidth) == ("landscape", 1), name
        assert workbook[name].sheet_properties.pageSetUpPr.fitToPage, name
    assert workbook["Summary"].page_setup.fitToHeight == 1


def test_summary_rows_have_their_units_number_format(workbook):
    # audit R5: 'solver wall time [s] 0.423923553000009', 'closure ... 5.95735544392779E-15' in General format
    ws = workbook["Summary"]
    formats = {ws.cell(r, 1).value: ws.cell(r, 2).number_format for r in range(5, ws.max_row + 1) if ws.cell(r, 1).value}
    assert formats["closure relative to the throughput"] == "0.00E+00"
    assert formats["solver wall time [s]"] == "0.000" and formats["throughput [kJ]"] == "0.0"
    assert formats["right-hand side evaluations"] == "General"


def test_line_charts_have_the_pages_order_and_colours(workbook, cli_summary):
    # audit R6: the workbook's key temperatures came in the CSV's column order and Excel's colours
    from thermograph.report.plots import GROUP_COLOURS, palette
    charts = {ch.title.tx.rich.p[0].r[0].t: ch for ch in workbook["Summary"]._charts}
    ts = workbook["Timeseries"]
    header = {c.column_letter: c.value for c in ts[1]}

    def series(chart):
        return [(header[s.tx.strRef.f.split("!")[1].rstrip("1").lstrip("$").replace("$", "")],
                 s.graphicalProperties.line.solidFill.srgbClr) for s in chart.series]
    keys = cli_summary["key_nodes"]
    temps = series(charts["Key temperatures"])
    assert [h.split(" [")[0] for h, _ in temps] == [f"T:{n}" for n in keys]
    assert ["#" + c.lower() for _, c in temps] == list(palette(keys).values())
    friction = series(charts["Friction by group"])
    assert ["#" + c.lower() for _, c in friction] == [GROUP_COLOURS[h.split(" [")[0][5:]] for h, _ in friction]


def test_equations_sheet_lists_every_term(workbook):
    rows = list(workbook["Equations"].iter_rows(min_row=2, values_only=True))
    nodes = {r[0] for r in rows}
    assert {"liner_mid", "coolant", "sump", "gallery", "bearing_film"} <= nodes
    film = [r for r in rows if r[0] == "bearing_film"]
    assert {"Q:film_to_block", "Q:film_to_crank", "H:bearing_feed", "H:bearing_drain", "P:main_bearings"} <= {
        r[3] for r in film}
    params = {r[0]: r[1] for r in workbook["Parameters"].iter_rows(min_row=2, values_only=True)}
    assert params["R_film"] == pytest.approx(0.0035)  # 0.035 K/W per bearing, 10 paths (demo.py)


def test_workbook_text_stays_text(hostile_run, tmp_path):
    from thermograph.report.excel import write_audit
    result, summary = hostile_run
    path = write_audit(tmp_path / "audit.xlsx", result, summary)
    wb = load_workbook(path)
    found = {}
    for ws in wb.worksheets:
        for row in ws.iter_rows():
            for c in row:
                if c.value in (FORMULA, HOSTILE):
                    found.setdefault(c.value, []).append(c.data_type)
    assert set(found) == {FORMULA, HOSTILE}
    assert set(sum(found.values(), [])) == {"s"}
    with zipfile.ZipFile(path) as z:  # the default template has no formulas: no cell may hold one
        for name in z.namelist():
            if name.startswith("xl/worksheets/sheet"):
                assert "<f>" not in z.read(name).decode(), name


def test_an_edited_template_changes_the_output(hostile_run, tmp_path):
    from thermograph.report.excel import template_path, write_audit
    result, summary = hostile_run
    edited = tmp_path / "edited.xlsx"
    shutil.copy(template_path(), edited)
    wb = load_workbook(edited)
    wb["Summary"]["A1"] = "Edited report for {{ s.engine }}"
    wb["EnergyAudit"]["E1"] = "Energie [kJ]"
    wb["EnergyAudit"]["E6"].number_format = "0.000"  # the body row of the loop's else branch
    ws = wb.create_sheet("Extra")
    ws["A1"] = "{{ s.energy.brake }}"
    wb.save(edited)
    out = write_audit(tmp_path / "out.xlsx", result, summary, template=edited)
    got = load_workbook(out)
    assert got["Summary"]["A1"].value == f"Edited report for {HOSTILE}"
    assert got["EnergyAudit"]["E1"].value == "Energie [kJ]"
    assert got["EnergyAudit"]["E3"].number_format == "0.000"
    assert got["Extra"]["A1"].value == pytest.approx(summary["energy"]["brake"], rel=REL)
    default = load_workbook(write_audit(tmp_path / "default.xlsx", result, summary))
    assert default["Summary"]["A1"].value == f"thermograph run: {HOSTILE}" and "Extra" not in default.sheetnames


def test_warm_up_sheet_holds_the_summary_milestones(workbook, cli_outputs):
    summary = json.loads((cli_outputs / "summary.json").read_text())
    w = summary["warm_up"]
    rows = list(workbook["WarmUp"].iter_rows(min_row=2, values_only=True))
    assert list(rows[0][3:3 + len(w["thresholds_degC"])]) == [f"{x:g} degC [s]" for x in w["thresholds_degC"]]
    body = {r[0]: r for r in rows[1:] if r[0]}
    assert list(body) == list(w["nodes"])
    for node, doc in w["nodes"].items():
        r = body[node]
        assert r[1] == pytest.approx(doc["start_degC"], rel=REL) and r[2] == pytest.approx(doc["peak_degC"], rel=REL)
        for got, want in zip(r[3:], doc["reached_s"].values()):
            assert got == (None if want is None else pytest.approx(want, rel=REL, abs=1e-300)), node


def test_a_long_run_keeps_every_kth_sample_in_the_workbook():
    # 9000 s at 1 Hz is 9001 samples: the workbook keeps every 3rd (ceil(9001 / 4000)) and the last, all of
    # them the run's own samples; timeseries.csv keeps every one
    import numpy as np
    from thermograph.compile import compile_graph
    from thermograph.engine.cycles import get_cycle
    from thermograph.engine.demo import demo_engine
    from thermograph.report.excel import MAX_TIMESERIES_ROWS, timeseries_table
    from thermograph.simulate import Schedule, simulate
    r = simulate(compile_graph(demo_engine()), Schedule.from_cycle(get_cycle("fixed:1500:40:9000")), start=293.15)
    ts = timeseries_table(r)
    t = [row[0] for row in ts["rows"]]
    assert len(r.time) == 9001 and ts["every"] == 3 and len(t) <= MAX_TIMESERIES_ROWS
    assert t[0] == 0.0 and t[-1] == 9000.0 and np.allclose(np.diff(t[:-1]), 3.0)
    i = ts["columns"].index("T:sump")
    k = int(np.searchsorted(r.time, 4500.0))
    assert ts["rows"][1500][i] == pytest.approx(r.observables["T:sump"][k] - 273.15, abs=1e-9)
