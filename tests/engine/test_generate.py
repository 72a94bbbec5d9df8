"""thermograph generate: a new engine from its main dimensions on a shipped circuit."""

import math

import pytest

from thermograph.cli import main
from thermograph.engine.generate import dimensions_with, generate, swept_volume
from thermograph.errors import ThermographError
from thermograph.graph.parameters import resolve
from thermograph.sheets.workbook import read_workbook


def test_a_generated_engine_has_its_own_name_rated_range_and_cooling_size(tmp_path, capsys):
    # a 1.0 l I3 (bore 71.9, stroke 82 mm): pi/4 0.0719^2 0.082 3 = 0.999 l
    path = tmp_path / "i3.xlsx"
    assert main(["generate", str(path), "--set", "BORE=0.0719", "--set", "STROKE=0.082", "--set", "NUM_CYL=3"]) == 0
    out = capsys.readouterr().out
    g = read_workbook(path)
    v = resolve(g.parameters)
    vd = math.pi / 4 * 0.0719 ** 2 * 0.082 * 3
    assert v["V_SWEPT"] == pytest.approx(vd, rel=1e-12)
    assert g.name == "1.0 l 3-cylinder (generated like viper)" and "VIPER" not in g.name
    op = g.metadata["operating"]
    # full load at the VIPER's BMEP (340 N m from 1.9988 l) and its mean piston speed (6500 rev/min, 83.1 mm)
    assert op["max_torque_Nm"] == pytest.approx(340 * vd / 1.9988e-3, rel=1e-3)
    assert op["max_speed_rpm"] == pytest.approx(6500 * 0.0831 / 0.082, abs=0.5)
    # radiator and oil-cooler coolant flow scaled with the swept volume from the VIPER's 1200 W/K, 0.08 kg/s
    ratio = vd / swept_volume(dimensions_with({})[0])
    assert v["UA_radiator"] == pytest.approx(1200 * ratio) and v["m_coolant_cooler"] == pytest.approx(0.08 * ratio)
    assert v["NUM_BEARINGS"] == 4 and "NUM_BEARINGS = 4 (NUM_CYL + 1" in out
    assert v["M_METAL"] < 53.0  # lighter than the 2.0 l VIPER's 53.0 kg structure


def test_generate_keeps_the_viper_when_nothing_changes():
    from thermograph.engine.viper import viper_engine
    g, notes = generate("viper")
    v = resolve(g.parameters)
    # the same structure as the shipped engine's, whose mass engines/README.md states as 53.0 kg (issue 4)
    assert v["M_METAL"] == pytest.approx(resolve(viper_engine().parameters)["M_METAL"], rel=1e-12)
    assert v["UA_radiator"] == pytest.approx(1200.0) and v["M_METAL"] == pytest.approx(53.0, abs=0.05)
    assert g.metadata["operating"]["max_torque_Nm"] == pytest.approx(340.0, abs=0.1)


@pytest.mark.parametrize("args, message", [
    (["--set", "BOREE=0.07"], r"--set: unknown dimension 'BOREE' \(did you mean BORE"),
    (["--set", "BORE=71.9"], r"--set: BORE = 71.9 m: no engine dimension is 3 m or more; lengths are in m \(did you "
                             r"mean 0.0719 m, 71.9 mm\?\)"),
    (["--like", "cvh", "--cylinders", "multi"], r"--cylinders: the cvh circuit has one representative cylinder"),
    (["--set", "VALVE_ANGLE=40"], r"VALVE_ANGLE = 40 rad: an included angle"),
])
def test_generate_names_what_is_wrong(tmp_path, capsys, args, message):
    assert main(["generate", str(tmp_path / "x.xlsx"), *args]) == 2
    import re
    assert re.search(message, capsys.readouterr().err)
    assert not (tmp_path / "x.xlsx").exists()


def test_generate_refuses_a_malformed_assignment(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["generate", str(tmp_path / "x.xlsx"), "--set", "BORE"])
    assert "expected NAME=VALUE with a number in SI units" in capsys.readouterr().err


def test_dimensions_with_rejects_unknown_names():
    with pytest.raises(ThermographError, match="unknown dimension 'stroke_mm'"):
        dimensions_with({"stroke_mm": 82.0})


def test_a_multi_cylinder_workbook_refuses_an_edited_cylinder_count(tmp_path, capsys):
    # multi mode has one set of liner/piston/head elements per cylinder: NUM_CYL = 4 on a 3-cylinder layout
    # would scale the shared masses and not the per-cylinder ones (an engine of no cylinder count)
    import openpyxl
    path = tmp_path / "i3m.xlsx"
    assert main(["generate", str(path), "--cylinders", "multi", "--set", "NUM_CYL=3"]) == 0
    g = read_workbook(path)
    assert g.metadata["operating"]["structural"] == "NUM_CYL=3; NUM_BEARINGS=4"
    assert {f"liner_mid_c{i}" for i in (1, 2, 3)} <= set(g.nodes)
    wb = openpyxl.load_workbook(path)
    ws = wb["Parameters"]
    row = next(r for r in range(2, ws.max_row + 1) if ws.cell(r, 1).value == "NUM_CYL")
    ws.cell(row, 2).value = 4
    wb.save(path)
    with pytest.raises(ThermographError) as err:
        read_workbook(path)
    assert err.value.location == f"Parameters!B{row}"
    assert "NUM_CYL = 4, but the rows of this workbook were generated for NUM_CYL = 3" in err.value.message


def test_counts_and_lengths_follow_the_dimensions_and_keep_the_vipers_values():
    # the VIPER: 4 jets (one per piston, thesis Section 5.2), 2 camshafts x 5 bearings, 380 mm main gallery
    # (thesis Section 2.4.2), 400 mm head galleries and 4.5 l of oil, exactly as before they became formulas
    v = resolve(generate("viper")[0].parameters)
    assert (v["NUM_JETS"], v["N_cam_bearings"]) == (4, 10)
    assert (v["MAIN_GAL_LEN"], v["HEAD_GAL_LEN"], v["OIL_VOL"]) == pytest.approx((0.38, 0.40, 4.5e-3), rel=1e-15)
    # an I3: block (3 + 1/2) x 96 mm = 336 mm, so galleries x 336/432; 2 x (3 + 1) cam bearings; swept volume
    # and oil x 3/4
    g, notes = generate("viper", {"NUM_CYL": 3})
    v = resolve(g.parameters)
    assert v["BLOCK_LEN"] == pytest.approx(0.336, rel=1e-12)
    assert (v["NUM_JETS"], v["N_cam_bearings"]) == (3, 8)
    assert v["MAIN_GAL_LEN"] == pytest.approx(0.38 * 336 / 432, rel=1e-12)
    assert v["HEAD_GAL_LEN"] == pytest.approx(0.40 * 336 / 432, rel=1e-12)
    assert v["OIL_VOL"] == pytest.approx(4.5e-3 * 0.75, rel=1e-12)
    assert any(n.startswith("OIL_VOL = 3.375 l") for n in notes)
    # they are formula rows: the workbook shows the formula, an edit of the count moves them
    assert str(g.parameters["NUM_JETS"].value) == "NUM_CYL"
    assert resolve(g.with_parameters(NUM_CYL=2).parameters)["NUM_JETS"] == 2
    # SOHC (VT_CONFIG 1, one camshaft): NUM_CYL + 1 = 5 bearings on an I4
    assert resolve(generate("viper", {"VT_CONFIG": 1})[0].parameters)["N_cam_bearings"] == 5
    # a measured gallery length given in the dimensions is kept as a number
    assert resolve(generate("viper", {"NUM_CYL": 3, "MAIN_GAL_LEN": 0.31})[0].parameters)["MAIN_GAL_LEN"] == 0.31


def test_the_bearing_film_description_does_not_count_five_bearings():
    for cyl in (3, 6):
        g, _ = generate("viper", {"NUM_CYL": cyl})
        assert "five" not in g.nodes["bearing_film"].description
        assert "NUM_BEARINGS bearings' films lumped" in g.nodes["bearing_film"].description


def test_oil_that_does_not_fit_the_pan_is_refused(tmp_path, capsys):
    # I3 pan: BLOCK_LEN 0.336 x CC_WIDTH (0.0831 + 0.0875) x PAN_DEPTH 1.5 x 0.0875 = 7.52 l < 20 l
    assert main(["generate", str(tmp_path / "x.xlsx"), "--set", "NUM_CYL=3", "--set", "OIL_VOL=0.02"]) == 2
    err = capsys.readouterr().err
    assert "OIL_VOL = 20 l does not fit the oil pan" in err and "= 7.52 l" in err
    assert not (tmp_path / "x.xlsx").exists()
    # 7 l fits (oil depth 0.122 m in a 0.131 m pan)
    assert main(["generate", str(tmp_path / "y.xlsx"), "--set", "NUM_CYL=3", "--set", "OIL_VOL=0.007"]) == 0


def test_a_new_bore_lists_the_viper_sizes_it_keeps():
    # valves, spacing, crank and rod follow the bore and stroke in a real engine; generate keeps the VIPER's
    # unless set, and says which (a 71.9 mm bore with the VIPER's 35 mm intake valves had not been mentioned)
    from thermograph.engine.generate import generate
    _, notes = generate("viper", {"BORE": 0.0719, "STROKE": 0.082, "NUM_CYL": 3, "IN_VALVE_DIA": 0.028})
    kept = next(n for n in notes if n.startswith("kept the VIPER's "))
    assert "EX_VALVE_DIA 30 mm" in kept and "BORE_SPACE 96 mm" in kept and "CON_ROD 155 mm" in kept
    assert "IN_VALVE_DIA" not in kept  # set, so not kept
    _, same_bore = generate("viper", {"NUM_CYL": 3})
    assert not any(n.startswith("kept the VIPER's ") for n in same_bore)


def test_an_engine_outside_the_passenger_car_range_is_told_its_correlations_are_extrapolated():
    from thermograph.engine.generate import correlation_range_note, dimensions_with
    # a 2.1 l-per-cylinder, 130 mm bore layout (diesel-like): both outside 0.25-0.75 l and 65-100 mm
    big, _ = dimensions_with({"BORE": 0.130, "STROKE": 0.160, "NUM_CYL": 6, "COOL_LEN": 0.18, "BORE_SPACE": 0.15,
                              "CON_ROD": 0.26, "BRG_DIA": 0.1, "PISTON_DEPTH": 0.12})
    note = correlation_range_note(big)
    assert note.startswith("outside the engines the correlations were fitted on: swept volume per cylinder 2.12 l "
                           "(passenger-car gasoline engines: about 0.25-0.75 l); bore 130 mm")
    # the VIPER (0.50 l, 87.5 mm) and a 1.0 l I3 (0.33 l, 71.9 mm) are inside
    assert correlation_range_note(dimensions_with({})[0]) is None
    assert correlation_range_note(dimensions_with({"BORE": 0.0719, "STROKE": 0.082, "NUM_CYL": 3})[0]) is None
