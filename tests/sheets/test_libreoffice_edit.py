"""An engineer edits the shipped VIPER workbook in LibreOffice, saves it, and thermograph follows.

LibreOffice opens ``engines/viper.xlsx`` and saves it in its flat XML form (``.fods``); the
bore cell is changed there, as typing a new value would change it; LibreOffice then
recalculates and saves the workbook as ``.xlsx`` again. The file thermograph reads is
therefore one written by LibreOffice, not by openpyxl.
"""

import math
import os
import re
import shutil
import subprocess

import openpyxl
import pytest

from thermograph.graph.parameters import resolve
from thermograph.sheets.workbook import read_workbook

pytestmark = pytest.mark.office

SHIPPED = os.path.join(os.path.dirname(__file__), "..", "..", "engines", "viper.xlsx")


def _soffice(tmp_path, *args):
    if shutil.which("soffice") is None:
        msg = "soffice is not installed (apt-get install libreoffice-calc)"
        if os.environ.get("THERMOGRAPH_REQUIRE_TOOLS") == "1":
            pytest.fail(msg)
        pytest.skip(msg)
    subprocess.run(["soffice", "--headless", "--norestore", f"-env:UserInstallation=file://{tmp_path}/profile",
                    *args], check=True, capture_output=True, timeout=180)


def test_bore_edited_and_saved_by_libreoffice_changes_what_thermograph_computes(tmp_path):
    src = tmp_path / "viper.xlsx"
    shutil.copyfile(SHIPPED, src)
    _soffice(tmp_path, "--convert-to", "fods", "--outdir", str(tmp_path), str(src))
    fods = tmp_path / "viper.fods"
    text = fods.read_text(encoding="utf-8")
    # the bore is the only cell holding 0.0875 (Parameters!B2); replace its value and its shown text
    cell = re.compile(r'office:value="0\.0875"(.*?)<text:p>0\.0875</text:p>', re.S)
    assert len(cell.findall(text)) == 1
    fods.write_text(cell.sub(r'office:value="0.09"\1<text:p>0.09</text:p>', text), encoding="utf-8")
    _soffice(tmp_path, "--convert-to", "xlsx:Calc MS Excel 2007 XML", "--outdir", str(tmp_path / "out"), str(fods))
    edited = tmp_path / "out" / "viper.xlsx"

    before = resolve(read_workbook(src).parameters)
    after = resolve(read_workbook(edited).parameters)
    assert before["BORE"] == 0.0875 and after["BORE"] == 0.09
    # swept volume by hand: 4 cylinders x pi/4 x 0.09^2 m^2 x stroke (unchanged, 83.1 mm) = 2.11464e-3 m^3
    assert after["STROKE"] == before["STROKE"] == 0.0831
    assert math.isclose(after["V_SWEPT"], 4 * math.pi / 4 * 0.09 ** 2 * 0.0831, rel_tol=1e-12)
    # and LibreOffice, recalculating through the defined names, stored the same number in the cell
    ws = openpyxl.load_workbook(edited, data_only=True)["Parameters"]
    office = {r[0]: r[1] for r in ws.iter_rows(min_row=2, max_col=2, values_only=True)}
    assert math.isclose(office["V_SWEPT"], after["V_SWEPT"], rel_tol=1e-12)
    # everything that depends on the bore moved, nothing else did
    moved = {k for k in before if not math.isclose(before[k], after[k], rel_tol=1e-12, abs_tol=0.0)}
    assert {"BORE", "V_SWEPT"} <= moved
    assert "STROKE" not in moved and "OIL_VOL" not in moved


def test_libreoffice_computes_parameter_formulas_like_thermograph(tmp_path):
    from thermograph.sheets.template import new_workbook
    path = new_workbook(tmp_path / "t.xlsx")
    _soffice(tmp_path, "--convert-to", "xlsx:Calc MS Excel 2007 XML", "--outdir", str(tmp_path / "out"), str(path))
    ws = openpyxl.load_workbook(tmp_path / "out" / "t.xlsx", data_only=True)["Parameters"]
    office = {r[0]: r[1] for r in ws.iter_rows(min_row=2, max_col=2, values_only=True)}
    ours = resolve(read_workbook(path).parameters)
    # V_d = 4 pi BORE^2/4 STROKE = 1.99638e-3 m^3 by hand; LibreOffice evaluates it through the defined names
    assert math.isclose(office["V_d"], 4 * math.pi * 0.0875 ** 2 / 4 * 0.083, rel_tol=1e-14)
    assert math.isclose(office["V_d"], ours["V_d"], rel_tol=1e-14)
