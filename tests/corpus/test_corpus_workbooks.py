"""Bad engine workbooks through the command line: exit code 2, one message that starts at the cell.

Every case edits one thing in the valid base workbook of ``corpus_builders`` and runs
``thermograph equations WORKBOOK`` (read, validate and compile, no simulation), which must
answer with ``thermograph: error: <Sheet!Cell>: <what was found, what was expected>``.
The cell in each pattern is where the edit was made (rows count from the header = 1).
"""

import pytest

from corpus_builders import add_row, assert_user_error, both, cell, run_cli, workbook


def _drop_column(sheet, name):
    def edit(s):
        i = s[sheet][0].index(name)
        for r in s[sheet]:
            if len(r) > i:
                r.pop(i)
    return edit


def _pop_sheet(name):
    return lambda s: s.pop(name)


# An algebraic loop that cannot be ordered: two streams feed each other with no fluid state between them, and
# the heat transfer coefficient of the link between them depends on their temperatures (not linear).
_LOOP = both(
    add_row("Nodes", "s1", "stream", None, None, None, "=cp_oil"),    # row 7
    add_row("Nodes", "s2", "stream", None, None, None, "=cp_oil"),    # row 8
    add_row("Flows", "f12", "s1", "s2", 0.01), add_row("Flows", "f21", "s2", "s1", 0.01),
    add_row("Links", "hx", "convection", "s1", "m2", None, 0.01, "=0.1*T_s1*T_s2"))

CASES = [
    # --- missing sheet or column
    ("missing sheet Nodes", _pop_sheet("Nodes"), r"^Nodes: missing sheet 'Nodes' \(the workbook has Parameters"),
    ("missing sheet Parameters", _pop_sheet("Parameters"), r"^Parameters: missing sheet 'Parameters'"),
    ("missing column kind", _drop_column("Nodes", "kind"), r"^Nodes!1: missing column\(s\) kind in the header row"),
    ("missing column b", _drop_column("Links", "b"), r"^Links!1: missing column\(s\) b in the header row"),
    ("missing column mdot", _drop_column("Flows", "mdot [kg/s]"), r"^Flows!1: missing column\(s\) mdot"),
    ("unknown column", cell("Links", 1, 9, "colour"), r"^Links!J1: unknown column 'colour'; expected one of name"),
    ("column twice", cell("Flows", 1, 4, "MDOT"), r"^Flows!E1: column 'mdot' appears twice"),
    # --- unknown node or parameter in a link, flow, source or friction term
    ("unknown node in a link", cell("Links", 2, 3, "aír"), r"^Links!D2: unknown node 'aír' \(did you mean air"),
    ("unknown node in a flow", cell("Flows", 2, 2, "galery"), r"^Flows!C2: unknown node 'galery' \(did you mean "
                                                               r"gallery"),
    ("unknown node in a source", cell("Sources", 2, 2, "m1: 0.5; m3: 0.5"),
     r"^Sources!C2: unknown node 'm3' in 'm1: 0.5; m3: 0.5'"),
    ("unknown node in friction heat", cell("Friction", 2, 3, "m1: 0.7; sumpf: 0.3"), r"^Friction!D2: unknown node "
                                                                                     r"'sumpf'"),
    ("unknown viscosity node", cell("Friction", 2, 4, "oil"), r"^Friction!E2: unknown node 'oil'"),
    ("unknown parameter in a link", cell("Links", 2, 4, "=R_wal*2"), r"^Links!E2, character 2: .*R_wal"),
    ("unknown parameter in a flow", cell("Flows", 2, 3, "=m_dto"), r"^Flows!D2, character 2: .*m_dto"),
    ("unknown parameter in a source", cell("Sources", 2, 1, "=P_gas*2"), r"^Sources!B2, character 2: .*P_gas"),
    ("unknown parameter in a friction term", cell("Friction", 2, 2, "=fmep_crank"), r"^Friction!C2, character 2: "
                                                                                   r".*fmep_crank"),
    ("unknown node temperature in a term", cell("Links", 4, 6, "=10*T_galery"), r"^Links!G4, character 5: .*T_galery"),
    # --- duplicates
    ("duplicate parameter", add_row("Parameters", "c_M", 2), r"^Parameters!A7: duplicate name 'c_M' \(also "
                                                             r"Parameters!A2"),
    ("duplicate node", add_row("Nodes", "m2", "solid", None, None, 5), r"^Nodes!A7: duplicate node name 'm2' \(also "
                                                                       r"Nodes!A3\)"),
    ("duplicate link", add_row("Links", "r1", "resistance", "m2", "air", 1), r"^Links!A6: duplicate name 'r1' \(also "
                                                                             r"Links!A2\)"),
    ("link and flow share a name", add_row("Flows", "cv", "sump", "gallery", 0.0), r"^Flows!A4: duplicate name 'cv' "
                                                                                   r"\(also Links!A4\)"),
    ("duplicate material", add_row("Materials", "steel", 1, 1, 1), r"^Materials!A3: duplicate material 'steel'"),
    # --- zero or negative volume, area, capacity, resistance
    ("zero volume", cell("Nodes", 3, 3, 0), r"^Nodes!D3: expected a positive value, found 0"),
    ("negative area", cell("Links", 3, 5, -0.01), r"^Links!F3: expected a positive value, found -0.01"),
    ("zero capacity", cell("Nodes", 2, 4, 0), r"^Nodes!E2: expected a positive value, found 0"),
    ("negative capacity formula", cell("Nodes", 2, 4, "=-C_m"), r"^Nodes!E2: expected a positive value, found -1000"),
    ("zero resistance", cell("Links", 5, 4, 0), r"^Links!E5: expected a positive value, found 0"),
    ("negative density", cell("Materials", 2, 1, -7800), r"^Materials!B2: expected a positive value, found -7800"),
    ("negative boundary temperature", cell("Nodes", 6, 6, -20), r"^Nodes!G6: expected a positive value, found -20"),
    ("negative flows", both(cell("Flows", 2, 3, -0.05), cell("Flows", 3, 3, -0.05)),  # conserved, but negative
     r"^Flows!A2: 2 problems in workbook engine.xlsx:\n  - Flows!A2: flow pump: mass flow \[kg/s\] must be "
     r"positive, found -0.05 .*\n  - Flows!A3: flow back: mass flow"),
    # --- non-numeric cells, units in the wrong column
    ("text in a number cell", cell("Inputs", 2, 2, "warm"), r"^Inputs!C2: expected a number \(units belong in the "
                                                            r"header\), found 'warm'"),
    ("unit in a number cell", cell("Inputs", 2, 2, "298.15 K"), r"^Inputs!C2: expected a number \(units belong in "
                                                                r"the header\), found '298.15 K'"),
    ("unit in a formula cell", cell("Links", 3, 7, "0.05 m"), r"^Links!H3, character 6: a cell holds a number or a "
                                                             r"formula without a unit .*: write 0.05"),
    ("value and unit swapped", cell("Parameters", 5, 1, "kg/s"), r"^Parameters!B5, character 1: .*kg/s"),
    ("text in a capacity cell", cell("Nodes", 4, 4, "ten thousand"), r"^Nodes!E4, character 5: .*ten thousand"),
    ("a name that is a number", cell("Nodes", 3, 0, 12), r"^Nodes!A3: 12 is not a valid name: expected a name, "
                                                         r"found a number"),
    ("bad node kind", cell("Nodes", 2, 1, "metal"), r"^Nodes!B2: expected one of solid, fluid, stream, film, "
                                                    r"boundary, found 'metal'"),
    ("bad friction group", cell("Friction", 2, 1, "pistons"), r"^Friction!B2: expected one of crankshaft"),
    ("empty required cell", cell("Sources", 2, 1, None), r"^Sources!B2: expected a number or a formula, found an "
                                                         r"empty cell"),
    # --- formulas
    ("formula syntax error", cell("Parameters", 3, 1, "=C_m/*10000"), r"^Parameters!B3, character 6: expected a "
                                                                       r"number, a name, a function call or '\('"),
    ("unbalanced parenthesis", cell("Parameters", 3, 1, "=(C_m/10000"), r"^Parameters!B3, character 12: expected "
                                                                         r"'\)' to close"),
    ("cell reference", cell("Links", 2, 4, "=B3*2"), r"^Links!E2, character 2: .*B3"),
    ("circular parameters", both(add_row("Parameters", "X", "=Y+1"), add_row("Parameters", "Y", "=X*2")),
     r"^Parameters!A[78]: circular parameter definition: [XY] -> [XY] -> [XY]"),
    ("parameter defined by itself", add_row("Parameters", "Z", "=Z+1"), r"^Parameters!A7: circular parameter "
                                                                         r"definition: Z -> Z"),
    ("parameter over a temperature", cell("Parameters", 3, 1, "=T_m1/10000"), r"^Parameters!A3: parameter R_wall "
                                                                               r"uses T_m1"),
    # --- the graph: loops, connectivity, conservation, fractions
    ("algebraic loop that cannot be ordered", _LOOP, r"^Nodes!A7 \(node s1\): algebraic loop among s1, s2: their "
                                                     r"balances depend on each other and are not linear"),
    ("disconnected node", add_row("Nodes", "lonely", "solid", None, None, 10), r"^Nodes!A7: node lonely has no "
                                                                               r"path"),
    # both ends of the pump loop lose balance: 0.05 kg/s in, 0.04 out of the gallery, the reverse at the sump
    ("mass flow not conserved at a stream", cell("Flows", 3, 3, 0.04),
     r"^Nodes!A4: 2 problems .*\n  - Nodes!A5: node gallery: mass flow is not conserved: in pump - out back = "
     r"0.01 kg/s at the nominal point"),
    ("stream with no inflow", both(add_row("Nodes", "dead", "stream", None, None, None, 2000),
                                   add_row("Links", "cd", "convection", "dead", "m1", None, 0.01, 10)),
     r"^Nodes!A7: node dead is a stream but no flow enters it"),
    ("source fractions not summing to one", cell("Sources", 2, 2, "m1: 0.5; m2: 0.4"), r"^Sources!C2: fractions sum "
                                                                                       r"to 0.9, expected 1"),
    ("friction fractions not summing to one", cell("Friction", 2, 3, "m1: 0.7; sump: 0.7"),
     r"^Friction!D2: fractions sum to 1.4, expected 1"),
    ("link to itself", cell("Links", 2, 3, "m1"), r"^Links!A2: link r1 connects node m1 to itself"),
    ("displacement not a parameter", cell("Operating", 3, 1, "V_swept"), r"^Operating!B3: displacement must name a "
                                                                          r"parameter"),
    # --- the Operating sheet the command line runs by
    ("start that is not a start", add_row("Operating", "start", "warm"), r"^Operating!B4: expected cold, hot or a "
                                                                          r"start temperature in degC, found 'warm'"),
    ("ambient that is not a number", add_row("Operating", "ambient_degC", "25 degC"),
     r"^Operating!B4: expected the ambient temperature in degC \(a number\), found '25 degC'"),
    ("hot-start point malformed", add_row("Operating", "hot_start", "2000 rpm, 30 Nm"),
     r"^Operating!B4: expected the hot-start point as fixed:RPM:NM"),
    ("unknown material", cell("Nodes", 3, 2, "unobtainium"), r"^Nodes!C3: 2 problems .*\n  - Nodes!C3: unknown "
                                                             r"material 'unobtainium'; expected a row of Materials "
                                                             r"\(steel\)"),
]


@pytest.mark.parametrize("edit, pattern", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_workbook(tmp_path, capsys, edit, pattern):
    path = workbook(tmp_path, edit)
    code, err = run_cli(["equations", str(path)], capsys)
    assert_user_error(code, err, pattern)


def test_the_base_workbook_is_valid(tmp_path, capsys):
    code, err = run_cli(["equations", str(workbook(tmp_path)), "--node", "gallery"], capsys)
    assert code == 0, err


def test_every_problem_is_reported_at_once(tmp_path, capsys):
    edit = both(cell("Nodes", 2, 1, "metal"), cell("Links", 2, 3, "nowhere"), cell("Inputs", 2, 2, "hot"))
    code, err = run_cli(["equations", str(workbook(tmp_path, edit))], capsys)
    # in the order the reader meets them (Inputs before Nodes before Links)
    assert_user_error(code, err, r"^Inputs!C2: 3 problems in workbook engine.xlsx:\n  - Inputs!C2: .*\n  - Nodes!B2: "
                                 r".*\n  - Links!D2: ")


def test_debug_shows_the_traceback(tmp_path):
    from thermograph.cli import main
    from thermograph.errors import WorkbookError
    with pytest.raises(WorkbookError, match=r"^Nodes!B2: expected one of"):
        main(["--debug", "equations", str(workbook(tmp_path, cell("Nodes", 2, 1, "metal")))])


def test_an_unknown_cycle_in_the_workbook_names_its_cell(tmp_path, capsys):
    path = workbook(tmp_path, add_row("Operating", "cycle", "nedc2"))
    code, err = run_cli(["run", str(path), "--out", str(tmp_path / "out"), "--quiet"], capsys)
    assert_user_error(code, err, r"^Operating!B4 \(cycle 'nedc2'\): unknown cycle; known cycles are nedc")
    # the same name given as --cycle is the user's argument, not a cell
    code, err = run_cli(["run", str(path), "--cycle", "nedc2", "--out", str(tmp_path / "out"), "--quiet"], capsys)
    assert_user_error(code, err, r"^cycle 'nedc2': unknown cycle")


def test_a_start_below_the_physical_bounds_is_refused(tmp_path, capsys):
    # -400 degC is below absolute zero; the guard's lower bound is 150 K = -123.15 degC
    code, err = run_cli(["run", str(workbook(tmp_path)), "--start", "-400", "--out", str(tmp_path / "out")], capsys)
    assert_user_error(code, err, r"^the start or ambient temperature -400 degC lies outside the physical bounds of a "
                                 r"run, -123.15 to 1226.85 degC")
