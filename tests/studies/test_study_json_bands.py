"""study.json rows and the study page carry the band of thermograph.studies.thesis.REFERENCE and whether the row
is inside it (audit S1); the DESIGN.md row keys stay."""

import json

from thermograph.report.study_page import write_study
from thermograph.studies.runner import StudyResult, row
from thermograph.studies.thesis import REFERENCE

STUDY = "hot-vs-cold"
BANDED = "cold-start penalty"        # (3.5, 5.5) in REFERENCE
UNBANDED = "friction work, cold start"  # a thesis figure without a band


def _result(penalty):
    rows = [row(BANDED, penalty, "%", 4.5), row(UNBANDED, 1304.0, "kJ", 1370.0), row("hot-start fuel", None, "kg")]
    return StudyResult(STUDY, "test", rows, "verdict", (["a [kJ]"], [[1.0]]), {})


def test_rows_carry_the_band_and_whether_they_are_inside(tmp_path):
    lo, hi = REFERENCE[(STUDY, BANDED)][1]
    for value, inside in ((0.5 * (lo + hi), True), (lo - 1.0, False), (hi + 1.0, False)):
        write_study(_result(value), tmp_path)
        rows = {r["quantity"]: r for r in json.loads((tmp_path / "study.json").read_text())["rows"]}
        assert all({"quantity", "value", "unit", "thesis", "band", "in_band"} <= set(r) for r in rows.values())
        assert rows[BANDED]["band"] == [lo, hi] and rows[BANDED]["in_band"] is inside
        assert rows[UNBANDED]["band"] is None and rows[UNBANDED]["in_band"] is None
        # a banded figure the study could not produce misses its band (as reports/thesis_comparison.py counts it)
        assert rows["hot-start fuel"]["band"] is not None and rows["hot-start fuel"]["in_band"] is False
        page = (tmp_path / "study.html").read_text()
        assert "<th>band</th><th>within band</th>" in page
        assert f'{lo:.2f} to {hi:.2f}</td><td class="{"ok" if inside else "bad"}">{"yes" if inside else "no"}' in page


def test_an_open_band_is_shown_as_a_bound(tmp_path):
    q = "power for 1 % lowered by decoupling the mist"  # (0.0, None)
    assert REFERENCE[("oil-heating", q)][1] == (0.0, None)
    r = StudyResult("oil-heating", "test", [row(q, -20.0, "W", 650.0)], "verdict")
    write_study(r, tmp_path)
    doc = json.loads((tmp_path / "study.json").read_text())
    assert doc["rows"][0]["band"] == [0.0, None] and doc["rows"][0]["in_band"] is False
    assert '≥ 0</td><td class="bad">no' in (tmp_path / "study.html").read_text()
