"""Malformed workbooks: every error names the sheet and cell and says what was expected."""

from __future__ import annotations

import copy
import re
import zipfile

import openpyxl
import pytest

from thermograph.errors import ExpressionError, ThermographError, WorkbookError
from thermograph.sheets import workbook
from thermograph.sheets.workbook import read_workbook

BASE = {
    "Parameters": [["name", "value", "unit"], ["C_m", 1000, "J/K"], ["R_wall", "=C_m/10000", "K/W"]],
    "Nodes": [["name", "kind", "capacity [J/K]", "temperature [K]"],
              ["m1", "solid", "=C_m", None], ["air", "boundary", None, 300]],
    "Links": [["name", "kind", "a", "b", "R [K/W]", "area [m^2]", "h"],
              ["r", "resistance", "m1", "air", "=R_wall"]],
    "Sources": [["name", "power [W]", "to"], ["s", 100, "m1"]],
    "Inputs": [["name", "unit", "nominal"], ["T_amb", "K", 298.15]],
}


def make(tmp_path, edit=None, name="bad.xlsx", merge=None):
    sheets = copy.deepcopy(BASE)
    if edit:
        edit(sheets)
    wb = openpyxl.Workbook()
    wb.remove(wb.active)
    for sheet, rows in sheets.items():
        ws = wb.create_sheet(sheet)
        for r in rows:
            ws.append(r)
    if merge:
        wb[merge[0]].merge_cells(merge[1])
    path = tmp_path / name
    wb.save(path)
    return path


def test_base_workbook_is_valid(tmp_path):
    g = read_workbook(make(tmp_path))
    assert set(g.nodes) == {"m1", "air"} and "T_amb" in g.inputs


def test_a_cascade_names_the_typed_value_it_may_follow_from_first(tmp_path):
    # a bore typed in mm into an m cell: every area and capacity built on it goes negative, the cause first
    def edit(s):
        s["Parameters"] += [["BORE", 87.5, "m"], ["A", "=0.1-BORE", "m^2"]]
        s["Nodes"][1][2] = "=C_m*(0.1-BORE)"
        s["Links"] += [[f"c{i}", "convection", "m1", "air", None, "=A", 10] for i in range(3)]
    with pytest.raises(WorkbookError) as info:
        read_workbook(make(tmp_path, edit))
    lines = str(info.value).splitlines()
    assert lines[0].endswith("problems in workbook bad.xlsx:")
    assert lines[1] == ("  - Parameters!B4: BORE = 87.5 m: no engine has 3 m or more here; 0.0875 m for 87.5 mm? "
                        "The problems below may follow from it")


def test_a_choice_in_another_case_is_the_same_choice(tmp_path):
    # Excel users write "Solid"; the kinds are lower case as the drop-downs give them
    g = read_workbook(make(tmp_path, _set("Nodes", 1, 1, "Solid ")))
    assert g.nodes["m1"].kind == "solid"


def _set(sheet, r, c, v):
    def edit(s):
        rows = s[sheet]
        while len(rows) <= r:
            rows.append([])
        while len(rows[r]) <= c:
            rows[r].append(None)
        rows[r][c] = v
    return edit


CASES = [
    # (id, edit, exception, regex the message must match)
    ("missing sheet", lambda s: s.pop("Nodes"), WorkbookError, r"^Nodes: missing sheet 'Nodes'"),
    ("missing column", lambda s: [r.pop(1) for r in s["Nodes"]], WorkbookError,
     r"^Nodes!1: missing column\(s\) kind"),
    ("unknown column", _set("Links", 0, 7, "colour"), WorkbookError, r"Links!H1: unknown column 'colour'"),
    ("unknown node", _set("Links", 1, 3, "airr"), WorkbookError, r"^Links!D2: unknown node 'airr' \(did you mean air"),
    ("unknown parameter", _set("Links", 1, 4, "=R_wal*2"), ExpressionError, r"^Links!E2.*R_wal"),
    ("duplicate parameter", lambda s: s["Parameters"].append(["c_M", 2]), WorkbookError,
     r"^Parameters!A4: duplicate name 'c_M' \(also Parameters!A2; names are case-insensitive"),
    ("Excel-reserved name", lambda s: s["Parameters"].append(["R", 2]), WorkbookError,
     r"^Parameters!A4: 'R' is not a valid name: R is reserved by Excel"),
    ("duplicate node", lambda s: s["Nodes"].append(["m1", "solid", 5]), WorkbookError,
     r"^Nodes!A4: duplicate node name 'm1'"),
    ("negative area", lambda s: s["Links"].append(["cv", "convection", "m1", "air", None, -0.1, 10]),
     WorkbookError, r"^Links!F3: expected a positive value, found -0.1"),
    ("zero capacity", _set("Nodes", 1, 2, 0), WorkbookError, r"^Nodes!C2: expected a positive value, found 0"),
    ("non-numeric number cell", _set("Inputs", 1, 2, "warm"), WorkbookError,
     r"^Inputs!C2: expected a number \(units belong in the header\), found 'warm'"),
    ("unit in a number cell", _set("Inputs", 1, 2, "298 K"), WorkbookError, r"^Inputs!C2: expected a number"),
    ("unit in a formula cell", _set("Links", 1, 4, "0.05 K/W"), ExpressionError, r"^Links!E2"),
    ("formula syntax", _set("Parameters", 2, 1, "=C_m/*2"), ExpressionError, r"^Parameters!B3"),
    ("circular parameters", lambda s: s["Parameters"].extend([["X", "=Y+1"], ["Y", "=X*2"]]), WorkbookError,
     r"^Parameters!A[45]: circular parameter definition"),
    ("bad node kind", _set("Nodes", 1, 1, "metal"), WorkbookError,
     r"^Nodes!B2: expected one of solid, fluid, stream, film, boundary, found 'metal'"),
    ("bad link kind", _set("Links", 1, 1, "radiation"), WorkbookError, r"^Links!B2: expected one of conduction"),
    ("fractions", lambda s: s["Nodes"].append(["m2", "solid", 10]) or s["Sources"].__setitem__(
        1, ["s", 100, "m1: 0.5; m2: 0.4"]), WorkbookError, r"Sources!C2: fractions sum to 0.9, expected 1"),
    ("bad name", _set("Parameters", 1, 0, "2C"), WorkbookError, r"Parameters!A2: '2C' is not a valid name"),
    ("cell-like name", _set("Parameters", 1, 0, "AB12"), WorkbookError, r"Parameters!A2: 'AB12' .*cell reference"),
    ("huge formula", _set("Parameters", 2, 1, "=" + "+".join(["C_m"] * 3000)), ExpressionError, r"^Parameters!B3"),
    ("empty required cell", lambda s: s["Sources"].__setitem__(1, ["s", None, "m1"]), WorkbookError,
     r"^Sources!B2: expected a number or a formula, found an empty cell"),
    ("unknown material", lambda s: s["Nodes"].__setitem__(0, s["Nodes"][0] + ["material"]) or
     s["Nodes"][1].append("unobtainium"), WorkbookError, r"^Nodes!E2: unknown material 'unobtainium'"),
    ("graph problem mapped to its row", lambda s: s["Nodes"].append(["lonely", "solid", 10]), WorkbookError,
     r"^Nodes!A4: node lonely has no path"),
    ("displacement not a parameter", lambda s: s.update(Operating=[["key", "value"], ["displacement", "V_x"]]),
     WorkbookError, r"^Operating!B2: displacement must name a parameter"),
    ("fluid without cp", lambda s: s["Nodes"].append(["oil", "fluid", 10]) or s["Links"].append(
        ["r2", "resistance", "oil", "air", 1]), WorkbookError, r"^Nodes!A4: fluid node oil needs a cp"),
    ("renamed sheet", lambda s: s.__setitem__("Sources ", s.pop("Sources")), WorkbookError,
     r"Sources : sheet 'Sources ' is not read: did you mean 'Sources'\?"),
    ("misspelt Operating key", lambda s: s.update(Operating=[["key", "value"], ["ambiant_degC", 30]]),
     WorkbookError, r"^Operating!A2: unknown Operating key 'ambiant_degC'; did you mean 'ambient_degC'\?"),
    ("rated speed not a number", lambda s: s.update(Operating=[["key", "value"], ["max_speed_rpm", "fast"]]),
     WorkbookError, r"^Operating!B2: expected the highest engine speed in rev/min \(a number > 0\), found 'fast'"),
    ("vehicle wheel radius in mm", lambda s: s.update(Operating=[["key", "value"], ["vehicle_wheel_radius_m", 310]]),
     WorkbookError, r"^Operating!B2: expected the vehicle's dynamic rolling radius of the driven tyres in 0.15-1 m, "
                    r"found 310"),
    ("vehicle accessory power in kW", lambda s: s.update(Operating=[["key", "value"],
                                                                    ["vehicle_accessory_power_W", 0.95]]),
     WorkbookError, r"^Operating!B2: expected the vehicle's accessory .* in W, found 0.95: 0.95 kW is 950 W"),
    ("vehicle name blank", lambda s: s.update(Operating=[["key", "value"], ["vehicle_name", "   "]]),
     WorkbookError, r"^Operating!B2: the cell is empty: expected what the vehicle is"),
    ("vehicle formula naming a parameter", lambda s: s.update(Operating=[["key", "value"], ["vehicle_cd", "=BORE"]]),
     WorkbookError, r"^Operating!B2: a formula in the Operating sheet may hold numbers only"),
    ("vehicle gear ratios rising", lambda s: s.update(Operating=[["key", "value"],
                                                                 ["vehicle_gear_ratios", "3.1; 1.9; 2.4"]]),
     WorkbookError, r"^Operating!B2: expected the gearbox ratios .*falling from first gear, separated by ';', "
                    r"found '3.1; 1.9; 2.4'"),
    ("negative friction", lambda s: s.update(
        Parameters=s["Parameters"] + [["V_d", 0.002]], Operating=[["key", "value"], ["displacement", "V_d"]],
        Friction=[["name", "group", "fmep [kPa]", "heat_to"], ["neg", "auxiliary", -20, "m1"]]),
     WorkbookError, r"^Friction!C2: friction neg: fmep \[kPa\] must be positive, found -20 at the nominal point "
                    r"\(inputs at their nominal values\)$"),
    # the formula's cell, and the formula as written: LN and 298.15, not sympy's log and 5963/20
    ("friction not finite at the check points", lambda s: s.update(
        Parameters=s["Parameters"] + [["V_d", 0.002]], Operating=[["key", "value"], ["displacement", "V_d"]],
        Friction=[["name", "group", "fmep [kPa]", "heat_to"], ["cold_log", "auxiliary", "=5*LN(T_m1-298.15)", "m1"]]),
     WorkbookError, r"^Friction!C2: friction cold_log: fmep \[kPa\] = 5\*LN\(T_m1-298.15\) does not evaluate to a "
                    r"finite real number"),
    ("signal named time_s", lambda s: s.update(Signals=[["name", "expression"], ["time_s", "=C_m"]]),
     WorkbookError, r"^Signals!A2: signal 'time_s': that is the time column of every output file"),
    ("capacity and mass both", lambda s: s["Nodes"][0].append("mass") or s["Nodes"][1].append(20),
     WorkbookError, r"^Nodes!E2: node m1 has a capacity and a mass: give one"),
    ("header in another unit", _set("Links", 0, 5, "area [cm^2]"), WorkbookError,
     r"^Links!F1: column 'area' is read in m\^2, the header says cm\^2: convert the values"),
    ("parameter in mm", lambda s: s["Parameters"].append(["BORE", 87.5, "mm"]), WorkbookError,
     r"^Parameters!C4: unit 'mm': thermograph takes every value as written, in SI units; write the value in m "
     r"\(x 0.001\)"),
    ("viscosity node the formula does not read", lambda s: s.update(
        Parameters=s["Parameters"] + [["V_d", 0.002]], Operating=[["key", "value"], ["displacement", "V_d"]],
        Friction=[["name", "group", "fmep [kPa]", "heat_to", "viscosity_node"],
                  ["brg", "crankshaft", "=2*(400-T_m1)/100", "m1", "air"]]),
     WorkbookError, r"^Friction!A2.*friction brg: its viscosity_node is air, but its FMEP reads T_m1"),
    ("node names differing in case", lambda s: s["Nodes"].append(["M1", "solid", 10]), WorkbookError,
     r"^Nodes!A4: node names 'M1' and 'm1' \(Nodes!A2\) differ only in case"),
    ("unknown node in a split", lambda s: s["Sources"].__setitem__(1, ["s", 100, "m1: 0.5; m11: 0.5"]),
     WorkbookError, r"^Sources!C2: unknown node 'm11' in 'm1: 0.5; m11: 0.5': every name before a ':' must be a row "
                    r"of Nodes \(did you mean m1\?\)"),
    ("boundary temperature in degC", _set("Nodes", 2, 3, 25), WorkbookError,
     r"^Nodes!A3: node air: temperature 25 K lies outside the physical bounds of a run, 150-1500 K; temperatures "
     r"are in K: did you mean 25 degC, 298.15 K\?"),
    ("built-in name FMEP_total", lambda s: s["Parameters"].append(["FMEP_total", 2]), WorkbookError,
     r"'FMEP_total' is a built-in name"),
]


@pytest.mark.parametrize("edit, exc, pattern", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_malformed(tmp_path, edit, exc, pattern):
    path = make(tmp_path, edit)
    with pytest.raises(exc) as info:
        read_workbook(path)
    assert re.search(pattern, str(info.value), re.S), str(info.value)


def test_a_unit_spelt_another_way_is_the_same_unit(tmp_path):
    def edit(s):
        s["Links"][0][4], s["Links"][0][5] = "R [K / W]", "area [m2]"
    assert "r" in read_workbook(make(tmp_path, edit)).links


def test_every_problem_reported_at_once(tmp_path):
    def edit(s):
        s["Nodes"][1][1] = "metal"
        s["Links"][1][3] = "nowhere"
        s["Inputs"][1][2] = "hot"
    with pytest.raises(WorkbookError, match=r"3 problems") as info:
        read_workbook(make(tmp_path, edit))
    for loc in ("Nodes!B2", "Links!D2", "Inputs!C2"):
        assert loc in str(info.value)


def test_merged_header_cells(tmp_path):
    with pytest.raises(WorkbookError, match=r"^Links!A1:B1: merged header cells"):
        read_workbook(make(tmp_path, merge=("Links", "A1:B1")))


def test_an_encrypted_workbook_says_so(tmp_path):
    # Excel's password protection writes an OLE2 compound file (its 8-byte signature), not a zip archive
    path = tmp_path / "locked.xlsx"
    path.write_bytes(b"\xd0\xcf\x11\xe0\xa1\xb1\x1a\xe1" + bytes(504))
    with pytest.raises(WorkbookError, match=r"locked\.xlsx: a password-protected \(encrypted\) workbook"):
        read_workbook(path)


def test_merged_cells_in_a_computed_column(tmp_path):
    # two node rows sharing one merged capacity cell: Excel gives the second row nothing, so must thermograph
    def edit(s):
        s["Nodes"].append(["m2", "solid", 10])
        s["Links"].append(["r2", "resistance", "m2", "air", 1])
    with pytest.raises(WorkbookError, match=r"Nodes!C2:C3: merged cells over column 'capacity': each row needs its "
                                            r"own value there"):
        read_workbook(make(tmp_path, edit, merge=("Nodes", "C2:C3")))
    # a merge over a word column and a computed one is refused too, naming the computed one
    with pytest.raises(WorkbookError, match=r"Nodes!B2:C2: merged cells over column 'capacity'"):
        read_workbook(make(tmp_path, edit, merge=("Nodes", "B2:C2")))


def test_merged_word_cells_read_as_the_sheet_shows_them(tmp_path):
    # one kind cell over two node rows: both rows show "solid", and both read so
    def edit(s):
        s["Nodes"][0].append("description")
        s["Nodes"].insert(2, ["m2", None, 10])
        s["Links"].append(["r2", "resistance", "m2", "air", 1])
    g = read_workbook(make(tmp_path, edit, merge=("Nodes", "B2:B3")))
    assert g.nodes["m2"].kind == "solid" and g.nodes["m1"].kind == "solid"

    # a description written wide over the columns beside it (outside the sheet's columns): read as written
    def wide(s):
        s["Sources"][0].append("description")
        s["Sources"][1] += ["heater on the block", None, None]
    g = read_workbook(make(tmp_path, wide, merge=("Sources", "D2:F2")))
    assert g.sources["s"].description == "heater on the block"

    # a description over two rows and two of the sheet's text columns: each row gets it once, in the first
    def both(s):
        s["Parameters"][0] += ["description", "origin"]
        s["Parameters"][1] += ["block mass", None]
        s["Parameters"][2] += [None, "estimate"]
    g = read_workbook(make(tmp_path, both, merge=("Parameters", "D2:E3")))
    assert [(p.description, p.origin) for p in (g.parameters["C_m"], g.parameters["R_wall"])] == \
        [("block mass", ""), ("block mass", "")]


def test_writer_refuses_names_a_workbook_cannot_hold(tmp_path):
    g = read_workbook(make(tmp_path))
    g.parameter("r_WALL", 1.0)
    with pytest.raises(WorkbookError, match=r"'R_wall' and 'r_WALL' differ only in case"):
        workbook.write_workbook(g, tmp_path / "out.xlsx")
    assert not (tmp_path / "out.xlsx").exists()


def test_corrupt_file(tmp_path):
    path = tmp_path / "junk.xlsx"
    path.write_bytes(b"PK\x03\x04 this is not a workbook" * 10)
    with pytest.raises(WorkbookError, match=r"junk.xlsx: not a readable .xlsx workbook"):
        read_workbook(path)


def test_truncated_file(tmp_path):
    good = make(tmp_path).read_bytes()
    path = tmp_path / "half.xlsx"
    path.write_bytes(good[: len(good) // 2])
    with pytest.raises(WorkbookError, match=r"half.xlsx: not a readable"):
        read_workbook(path)


def test_zip_but_not_a_workbook(tmp_path):
    path = tmp_path / "plain.xlsx"
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("hello.txt", "hello")
    with pytest.raises(WorkbookError, match=r"plain.xlsx: the workbook cannot be opened"):
        read_workbook(path)


def test_zip_bomb_ratio(tmp_path):
    # 4 MiB of zeros deflate about 1000:1, above the 200:1 limit for members over 1 MiB
    path = tmp_path / "bomb.xlsx"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("xl/worksheets/sheet1.xml", b"\0" * (4 * 2**20))
    with pytest.raises(WorkbookError, match=r"bomb.xlsx: member xl/worksheets/sheet1.xml compresses \d+:1"):
        read_workbook(path)


def test_zip_bomb_total_size(tmp_path, monkeypatch):
    path = make(tmp_path)
    monkeypatch.setattr(workbook, "MAX_UNCOMPRESSED", 1000)  # the real file unpacks to more than 1000 bytes
    with pytest.raises(WorkbookError, match=r"bad.xlsx: the workbook unpacks to \d+ bytes, more than the limit of 1000"):
        read_workbook(path)


def test_missing_file(tmp_path):
    with pytest.raises(WorkbookError, match=r"nothere.xlsx: no such workbook"):
        read_workbook(tmp_path / "nothere.xlsx")


def test_errors_are_thermograph_errors(tmp_path):
    with pytest.raises(ThermographError):
        read_workbook(make(tmp_path, _set("Nodes", 1, 1, "metal")))
