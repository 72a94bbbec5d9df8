"""Reports escape user text: HTML autoescapes it, Excel cells hold it as text (never a formula).

The user's strings come from the workbook, as a user writes them: the engine name (Operating), node, link,
parameter and friction descriptions, each set to markup or to a formula.
"""

import re
import zipfile

import openpyxl

from corpus_builders import both, cell, run_cli, workbook

XSS = '<script>alert("x")</script>'
FORMULA = '=HYPERLINK("http://example.invalid","click")'


def _descriptions(s):
    s["Operating"][1][1] = "engine" + XSS
    s["Parameters"][1][3] = FORMULA
    s["Parameters"][2][3] = XSS
    for sheet in ("Nodes", "Links", "Friction"):
        s[sheet][0].append("description")
        for row in s[sheet][1:]:
            row.extend([None] * (len(s[sheet][0]) - 1 - len(row)))
            row.append(FORMULA if sheet == "Friction" else XSS + " " + FORMULA)


def _run(tmp_path, capsys, edit=_descriptions):
    out = tmp_path / "out"
    code, err = run_cli(["run", str(workbook(tmp_path, edit)), "--cycle", "fixed:1500:40:60", "--start", "20",
                         "--out", str(out), "--quiet"], capsys)
    assert code == 0, err
    return out


def test_reports_escape_user_text(tmp_path, capsys):
    out = _run(tmp_path, capsys)
    html = (out / "report.html").read_text(encoding="utf-8")
    assert "<script" not in html.lower()  # the page runs no script, and none of the user's
    assert "&lt;script&gt;alert(&#34;x&#34;)&lt;/script&gt;" in html  # the user's text, shown as text
    assert 'HYPERLINK(&#34;http' in html
    # audit.xlsx: no formula cell holds the user's text; it is there as a string
    with zipfile.ZipFile(out / "audit.xlsx") as z:
        xml = {n: z.read(n).decode("utf-8") for n in z.namelist() if n.startswith("xl/")}
    assert not any(re.search(r"<f>[^<]*HYPERLINK", t) for t in xml.values())
    wb = openpyxl.load_workbook(out / "audit.xlsx")
    found = [c for ws in wb.worksheets for row in ws.iter_rows() for c in row
             if isinstance(c.value, str) and "HYPERLINK" in c.value]
    assert found and all(c.data_type == "s" for c in found)
    assert any(c.value == FORMULA for c in found)  # the friction description, verbatim


def test_the_workbook_writer_keeps_user_formulas_as_text(tmp_path):
    from thermograph.sheets.workbook import read_workbook, write_workbook
    g = read_workbook(workbook(tmp_path, both(_descriptions, cell("Parameters", 1, 4, "origin"),
                                              cell("Parameters", 2, 4, FORMULA))))
    path = write_workbook(g, tmp_path / "copy.xlsx")
    with zipfile.ZipFile(path) as z:
        sheets = [z.read(n).decode("utf-8") for n in z.namelist() if n.startswith("xl/worksheets/")]
    assert not any(re.search(r"<f>[^<]*HYPERLINK", t) for t in sheets)
    # and it reads back as the same text
    g2 = read_workbook(path)
    assert g2.parameters["C_m"].description == FORMULA and g2.parameters["C_m"].origin == FORMULA
    assert g2.frictions["fr"].description == FORMULA and g2.name == "engine" + XSS
