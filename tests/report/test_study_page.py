"""The study page's tables: fixed decimals per unit and column, no negative zero, wide tables scroll in a box
(audit S2, S4)."""

import re

from thermograph.report.study_page import UNIT_DECIMALS, detail_cells, fixed, render
from thermograph.studies.runner import StudyResult, row


def test_a_column_keeps_its_decimals_and_never_shows_minus_zero():
    cols = ["fuel [g]", "change [kJ]", "ratio"]
    table = [[736.7, -0.01, 1.0], [734.0, 1.26, 0.4903], [733.25, float("nan"), 2.5]]
    text = detail_cells(cols, table)
    assert [r[0] for r in text] == ["736.7", "734.0", "733.2"]  # one decimal for g, 734 keeps its .0
    assert [r[1] for r in text] == ["0.0", "1.3", "—"]          # -0.01 kJ is not '-0.0'
    ratios = [r[2] for r in text]                                 # no unit: the column's largest value decides
    assert len({len(x.split(".")[1]) for x in ratios}) == 1 and ratios[1].startswith("0.49")
    assert fixed(-0.0, 2) == "0.00" and fixed(None, 1) == "—"


def test_results_in_their_units_decimals_and_wide_tables_scroll():
    r = StudyResult("oil-heating", "test", [row("fuel benefit of 1 kW into the sump", 0.5, "%", 1.0)], "v",
                    ([f"c{i} [kJ]" for i in range(12)], [[float(i) for i in range(12)]]), {})
    page = render(r, svgs={})
    d = UNIT_DECIMALS["%"]
    assert f"<td>{0.5:.{d}f}</td><td>%</td><td>{1.0:.{d}f}</td>" in page
    assert page.count('<div class="scroll"><table>') == 2 and re.search(r"\.scroll \{[^}]*overflow-x: auto", page)
    assert re.search(r"body \{[^}]*padding: 0 1\.2em", page)  # a margin at 800 px, where max-width no longer does


def test_a_reference_line_is_named_and_no_marker_is_cut(monkeypatch):
    # audit S3: the oil-heating benefit plot drew a dashed 1 % line with no name, and the top marker half cut
    from thermograph.report import study_plots
    axes = []
    real = study_plots.rp.to_svg
    monkeypatch.setattr(study_plots.rp, "to_svg", lambda fig: axes.append(fig.axes[0]) or real(fig))
    svg = study_plots.xy_lines({"a": ([0, 1, 2], [0.0, 0.5, 1.2])}, "x", "y", markers=True, hline=1.0,
                               hline_label="1 % of fuel")
    assert "1 % of fuel" in svg
    lo, hi = axes[0].get_ylim()
    assert hi >= 1.2 + 0.08 * 1.2 - 1e-9 and lo <= -0.08 * 1.2 + 1e-9  # 8 % of the range beyond each end
