"""Builders of the bad-input corpus: a small valid engine workbook, edited one cell at a time in tmp_path.

The base engine has every sheet the reader knows a case for: parameters with a formula, a material, a
solid with a capacity, a solid with a volume and a material, a sump (fluid), a gallery (stream) fed by a
pump loop, a boundary, four links, a source split between two nodes and a friction term.
Rows are lists in header order; row 0 is the header, so ``rows[r]`` sits on sheet row ``r + 1``.
"""

from __future__ import annotations

import copy
import re

import openpyxl

from thermograph.cli import main

BASE = {
    "Parameters": [["name", "value", "unit", "description"],
                   ["C_m", 1000, "J/K", "capacity of m1"],              # B2
                   ["R_wall", "=C_m/10000", "K/W", "wall resistance"],  # B3
                   ["cp_oil", 2000, "J/(kg K)", "oil"],                 # B4
                   ["m_dot", 0.05, "kg/s", "pump flow"],                # B5
                   ["V_d", 0.002, "m^3", "swept volume"]],              # B6
    "Materials": [["name", "density [kg/m^3]", "cp [J/(kg K)]", "k [W/(m K)]"], ["steel", 7800, 460, 50]],
    "Nodes": [["name", "kind", "material", "volume [m^3]", "capacity [J/K]", "cp", "temperature [K]"],
              ["m1", "solid", None, None, "=C_m", None, None],          # row 2
              ["m2", "solid", "steel", 0.001, None, None, None],        # row 3
              ["sump", "fluid", None, None, 10000, "=cp_oil", None],    # row 4
              ["gallery", "stream", None, None, None, "=cp_oil", None],  # row 5
              ["air", "boundary", None, None, None, None, 300]],        # row 6
    "Links": [["name", "kind", "a", "b", "R [K/W]", "area [m^2]", "h", "dx [m]", "k_a"],
              ["r1", "resistance", "m1", "air", "=R_wall"],                           # row 2
              ["c12", "conduction", "m1", "m2", None, 0.01, None, 0.05, 50],          # row 3
              ["cv", "convection", "gallery", "m2", None, 0.02, 500],                 # row 4
              ["r_sump", "resistance", "sump", "air", 0.5]],                          # row 5
    "Flows": [["name", "from", "to", "mdot [kg/s]"], ["pump", "sump", "gallery", "=m_dot"],
              ["back", "gallery", "sump", "=m_dot"]],
    "Sources": [["name", "power [W]", "to"], ["s", 100, "m1: 0.5; m2: 0.5"]],
    "Friction": [["name", "group", "fmep [kPa]", "heat_to", "viscosity_node"],
                 ["fr", "crankshaft", 10, "m1: 0.7; sump: 0.3", "sump"]],
    "Inputs": [["name", "unit", "nominal"], ["T_amb", "K", 298.15], ["N", "rev/min", 1500]],
    "Operating": [["key", "value"], ["engine", "corpus"], ["displacement", "V_d"]],
}


def workbook(tmp_path, edit=None, name="engine.xlsx"):
    """Write the base workbook, changed by ``edit(sheets)``, to ``tmp_path / name``."""
    sheets = copy.deepcopy(BASE)
    if edit:
        edit(sheets)
    wb = openpyxl.Workbook()
    wb.remove(wb.active)
    for sheet, rows in sheets.items():
        ws = wb.create_sheet(sheet)
        for r in rows:
            ws.append(r)
        for row in ws.iter_rows():
            for cell in row:  # text cells stay text: openpyxl would otherwise store '=...' as a formula
                if isinstance(cell.value, str) and not cell.value.startswith("="):
                    cell.data_type = "s"
    if "Parameters" in wb.sheetnames:  # as a tidy workbook has them: one defined name per parameter row
        from openpyxl.workbook.defined_name import DefinedName
        for r, (n, *_) in enumerate(wb["Parameters"].iter_rows(min_row=2, values_only=True), start=2):
            if isinstance(n, str) and n.isidentifier():
                wb.defined_names[n] = DefinedName(n, attr_text=f"'Parameters'!$B${r}")
    path = tmp_path / name
    wb.save(path)
    return path


def cell(sheet, row, col, value):
    """An edit setting ``sheet`` row ``row`` (sheet numbering, header = 1), column index ``col`` (A = 0)."""
    def edit(s):
        rows = s[sheet]
        while len(rows) < row:
            rows.append([])
        r = rows[row - 1]
        while len(r) <= col:
            r.append(None)
        r[col] = value
    return edit


def add_row(sheet, *values):
    return lambda s: s[sheet].append(list(values))


def both(*edits):
    def edit(s):
        for e in edits:
            e(s)
    return edit


def run_cli(argv, capsys):
    """``thermograph ARGV`` in process: (exit code, stderr)."""
    code = main(argv)
    return code, capsys.readouterr().err


def assert_user_error(code, err, pattern):
    """Exit code 2, one message starting ``thermograph: error: `` that matches ``pattern``, no traceback."""
    assert code == 2, err
    assert err.startswith("thermograph: error: "), err
    assert "Traceback" not in err
    body = err[len("thermograph: error: "):]
    assert re.search(pattern, body, re.S), body
