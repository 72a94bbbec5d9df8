"""Runs side by side: differences by hand, quantities one run lacks, the HTML page and the workbook."""

import copy

import pytest
from openpyxl import load_workbook

from conftest import HOSTILE
from thermograph.errors import ThermographError
from thermograph.report.compare import comparison, write_comparison_html, write_comparison_workbook


def _row(table, key):
    return next(r for r in table["rows"] if r["key"] == key)


def test_differences_to_the_reference(cli_summary):
    other = copy.deepcopy(cli_summary)
    other["energy"]["friction"] = cli_summary["energy"]["friction"] * 0.8
    other["final"]["T_degC"]["sump"] = cli_summary["final"]["T_degC"]["sump"] + 5.0
    table = comparison([cli_summary, other], ["base", "variant"])
    fr = _row(table, "/energy/friction")
    assert fr["values"] == [cli_summary["energy"]["friction"], other["energy"]["friction"]]
    assert fr["delta"][0] == 0.0
    assert fr["delta"][1] == pytest.approx(-0.2 * cli_summary["energy"]["friction"], rel=1e-12)
    assert fr["delta_percent"][1] == pytest.approx(-20.0, rel=1e-12)
    assert _row(table, "/final/T_degC/sump")["delta"][1] == pytest.approx(5.0, rel=1e-12)
    # the warm-up milestone at 90 degC, one row per key node that reaches it in some run, labelled with the node
    base90 = {n: d["reached_s"]["90"] for n, d in cli_summary["warm_up"]["nodes"].items()}
    other["warm_up"]["nodes"]["sump"]["reached_s"]["90"] = 250.0
    table = comparison([cli_summary, other], ["base", "variant"])
    sump90 = _row(table, "/warm_up/nodes/sump/reached_s/90")
    assert sump90["section"] == "time to 90 degC" and sump90["quantity"] == "sump"
    assert sump90["values"] == [base90["sump"], 250.0]
    rows90 = {r["quantity"] for r in table["rows"] if r["section"] == "time to 90 degC"}
    assert rows90 == {n for n, t in base90.items() if t is not None} | {"sump"}
    # against the second run instead
    assert comparison([cli_summary, other], ["base", "variant"], reference=1)["reference"] == "variant"


def test_a_run_with_fewer_quantities_has_gaps(cli_summary):
    measured = {"engine": "test bench", "duration_s": 300.0, "final": {"T_degC": {"sump": 80.0, "oil_in": 79.0}}}
    table = comparison([cli_summary, measured], ["model", "measured"])
    assert _row(table, "/final/T_degC/sump")["values"][1] == 80.0
    assert _row(table, "/final/T_degC/oil_in")["values"] == [None, 79.0]   # only the measurement has it
    brake = _row(table, "/energy/brake")
    assert brake["values"][1] is None and brake["delta"][1] is None and brake["texts"][1] == "—"


@pytest.mark.parametrize("args, message", [
    (([{}],), r"needs two or more runs, got 1"),
    (([{}, {}], ["a"]), r"1 labels for 2 runs"),
    (([{}, {}], ["a", "a"]), r"must differ"),
    (([{}, {}], None, 2), r"reference run 2 does not exist"),
])
def test_user_errors(args, message):
    with pytest.raises(ThermographError, match=message):
        comparison(*args)


def test_page_and_workbook(cli_summary, hostile_run, tmp_path):
    result, hostile = hostile_run
    frames = {"demo": None, HOSTILE: result.frame()}
    page = write_comparison_html(tmp_path / "c.html", [cli_summary, hostile], ["demo", HOSTILE], frames,
                                 signals=["T:hot", "FMEP:total"]).read_text()
    assert "<script" not in page and "&lt;script&gt;" in page
    assert 'data-key="/energy/brake"' in page and page.count("<svg") == 2
    path = write_comparison_workbook(tmp_path / "c.xlsx", [cli_summary, hostile], ["demo", HOSTILE])
    wb = load_workbook(path)
    ws = wb["Comparison"]
    header = [c.value for c in ws[3]]
    assert header[:6] == ["section", "quantity", "unit", "key", "demo", HOSTILE]
    brake = next(r for r in ws.iter_rows(min_row=4, values_only=True) if r[3] == "/energy/brake")
    assert brake[4] == pytest.approx(cli_summary["energy"]["brake"], rel=1e-15)
    assert brake[5] == pytest.approx(hostile["energy"]["brake"], rel=1e-15)
    assert len(wb["Energies"]._charts) == 1


def test_each_run_keeps_its_colour_on_every_panel_and_frames_must_be_a_mapping(cli_summary):
    import re

    import numpy as np
    from thermograph.report.compare import render_comparison
    t = np.arange(5.0)
    frames = {"a": {"time_s": t, "T:x": t, "T:y": t}, "b": {"time_s": t, "T:y": t + 1},
              "c": {"time_s": t, "T:x": t + 2, "T:y": t + 2}}
    html = render_comparison([cli_summary] * 3, ["a", "b", "c"], frames, signals=["T:x", "T:y"])
    panels = html.split("<svg")[1:]
    assert len(panels) == 2
    # run c is drawn in the same colour on the panel that lacks run b as on the one that has it: the palette's
    # third colour (plots.palette over a, b, c); b's second colour only where b is
    from thermograph.report.plots import palette
    col = palette(["a", "b", "c"])
    strokes = [set(re.findall(r"stroke: ?(#[0-9a-f]{6})", p)) for p in panels]
    assert col["c"] in strokes[0] and col["c"] in strokes[1]
    assert col["b"] not in strokes[0] and col["b"] in strokes[1]
    with pytest.raises(ThermographError, match="a dict"):
        render_comparison([cli_summary] * 3, ["a", "b", "c"], list(frames.values()), signals=["T:x"])
    # a relative closure has no percent difference (it is round-off); the run-level keys read as names
    table = comparison([cli_summary, cli_summary], ["a", "b"])
    assert _row(table, "/energy/closure_relative")["delta_percent"] == [None, None]
    assert _row(table, "/duration_s")["quantity"] == "duration"
    # a hot start reaches 90 degC at 0 s: no "-100 %" against the cold start's time
    hot = copy.deepcopy(cli_summary)
    node = next(n for n, d in cli_summary["warm_up"]["nodes"].items() if d["reached_s"]["90"])
    hot["warm_up"]["nodes"][node]["reached_s"]["90"] = 0.0
    t90 = _row(comparison([cli_summary, hot], ["cold", "hot"]), f"/warm_up/nodes/{node}/reached_s/90")
    assert t90["delta_percent"] == [None, None]


def test_no_per_cent_of_celsius_or_across_a_sign_change_and_no_time_from_a_start_above_90(cli_summary):
    cold, hot = copy.deepcopy(cli_summary), copy.deepcopy(cli_summary)
    node = next(n for n, d in cold["warm_up"]["nodes"].items() if d["reached_s"]["90"])
    hot["warm_up"]["nodes"][node]["reached_s"]["90"] = 0.0  # already above 90 degC at the start
    term = next(iter(cold["oil_heat_sources"]["terms"]))
    cold["oil_heat_sources"]["terms"][term], hot["oil_heat_sources"]["terms"][term] = 41.2, -449.6
    cold["energy"]["storage"], hot["energy"]["storage"] = 100.0, 100.0 - 5.44e-4
    sump = cold["final"]["T_degC"]["sump"]
    hot["final"]["T_degC"]["sump"] = sump + 2.7
    table = comparison([cold, hot], ["cold", "hot"])
    t90 = _row(table, f"/warm_up/nodes/{node}/reached_s/90")
    assert t90["texts"][1] == "at the start" and t90["delta"][1] is None and t90["delta_texts"][1] == "—"
    T = _row(table, "/final/T_degC/sump")
    assert T["delta"][1] == pytest.approx(2.7) and T["delta_percent"] == [None, None]  # a K difference, no %
    oil = _row(table, f"/oil_heat_sources/terms/{term}")
    assert oil["delta"][1] == pytest.approx(-490.8) and oil["delta_percent"][1] is None
    # fixed decimals of the unit down the column: a small difference does not switch to 1e-4 notation
    st = _row(table, "/energy/storage")
    assert st["delta_texts"] == ["0.0", "0.0"] and _row(table, "/energy/friction")["delta_texts"][1] == "0.0"
    from thermograph.report.compare import render_comparison
    page = render_comparison([cold, hot], ["cold", "hot"])
    assert "e-04" not in page and ">at the start<" in page and "-490.8" in page and "-1192" not in page
