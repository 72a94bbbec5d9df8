"""The HTML report: sections, the same numbers as summary.json, self-contained, workbook text escaped."""

import json
import re
from html.parser import HTMLParser

import pytest

from conftest import FORMULA, HOSTILE
from thermograph.report.tables import fmt, resolve

SECTIONS = {"results": "Results", "summary": "Run summary", "fuel": "Fuel energy utilisation", "audit": "Energy audit of every node group",
            "friction": "Friction distribution", "friction-time": "Friction against time",
            "temperatures": "Key temperatures", "oil": "Oil heat sources", "bearings": "Main bearing heat destinations",
            "graph": "Model graph", "equations": "Equations as compiled"}


class _Cells(HTMLParser):
    """Collects number cells (data-key), element ids, h2 texts and every URL-carrying attribute."""

    def __init__(self):
        super().__init__()
        self.cells, self.ids, self.h2, self.urls, self.tags = [], set(), [], [], set()
        self.text = ""
        self._cell = None
        self._h2 = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.add(tag)
        if "id" in a:
            self.ids.add(a["id"])
        for k in ("src", "href", "xlink:href", "action", "poster"):
            if k in a:
                self.urls.append(a[k])
        for v in a.values():
            self.urls += re.findall(r"url\(([^)]*)\)", v or "")
        if tag == "td" and "data-key" in a:
            self._cell = [a["data-key"], a.get("data-unit", ""), a["data-value"], ""]
        if tag == "h2":
            self._h2 = ""

    def handle_data(self, data):
        self.text += data
        if self._cell is not None:
            self._cell[3] += data
        if self._h2 is not None:
            self._h2 += data

    def handle_endtag(self, tag):
        if tag == "td" and self._cell is not None:
            self.cells.append(tuple(self._cell))
            self._cell = None
        if tag == "h2" and self._h2 is not None:
            self.h2.append(self._h2.strip())
            self._h2 = None


def parse(html: str) -> _Cells:
    p = _Cells()
    p.feed(html)
    return p


@pytest.fixture(scope="module")
def page(cli_outputs):
    return (cli_outputs / "report.html").read_text()


def test_sections_are_there(page):
    p = parse(page)
    for sid, title in SECTIONS.items():
        assert sid in p.ids, sid
        assert title in p.h2, title
    assert "closes to better than 1e-6" in page


def test_numbers_are_the_numbers_of_summary_json(page, cli_outputs):
    summary = json.loads((cli_outputs / "summary.json").read_text())
    cells = parse(page).cells
    assert len(cells) > 80
    keys = {k for k, *_ in cells}
    for must in ("/energy/brake", "/energy/friction", "/energy/coolant", "/groups/oil/storage",
                 "/friction/terms/main_bearings/work_kJ", "/final/T_degC/sump", "/film_heat/generated",
                 "/oil_heat_sources/in", "/energy/closure_relative"):
        assert must in keys, must
    for key, unit, value, text in cells:
        expected = resolve(summary, key)
        if expected is None:
            assert value == "" and text == "—", key
            continue
        assert float(value) == expected, key       # the exact value, as JSON has it
        assert text == fmt(expected, unit), key     # and the text shown is that value formatted


def test_page_is_self_contained(page):
    p = parse(page)
    assert all(u.startswith(("#", "data:")) for u in p.urls), [u for u in p.urls if not u.startswith("#")][:5]
    assert "script" not in p.tags and "link" not in p.tags and "iframe" not in p.tags
    assert "default-src 'none'" in page  # the Content-Security-Policy: nothing may be loaded
    assert page.count("<svg") >= 8 and page.count("<math") >= 9


def test_equations_with_parameter_values(page):
    # bearing_film's balance uses R_film = 0.035 K/W / 10 paths = 0.0035 K/W (demo.py) and is solved by Newton
    m = re.search(r'<details id="eq-bearing_film".*?</details>\s*</details>', page, re.S)
    assert m, "no equation section for bearing_film"
    sec = m.group(0)
    assert "<math" in sec and "P:main_bearings" in sec and "Newton" in sec
    assert re.search(r"<code>R_film</code></td><td class=\"num\">0.0035</td><td>K/W</td>", sec)


def test_a_film_balance_shows_its_flows_net_and_the_definitions_it_uses(page):
    # the film is algebraic: its terms sum to zero over the run, so the flows' net row is minus the other terms
    sec = re.search(r'<details id="eq-bearing_film".*?</details>\s*</details>', page, re.S).group(0)
    rows = dict(re.findall(r"<tr><td><code>([A-Za-z]+:\w+)</code></td><td class=\"expr\">.*?</td>"
                           r"<td class=\"num\">(-?[\d.]+)</td></tr>", sec, re.S))
    net = float(re.search(r"the flows \(H:\) together.*?<td class=\"num\">(-?[\d.]+)</td>", sec, re.S).group(1))
    others = sum(float(v) for k, v in rows.items() if not k.startswith("H:"))
    assert any(k.startswith("H:") for k in rows) and net == pytest.approx(-others, abs=0.15)  # 0.1 kJ rounding
    # the friction term's FMEP is defined under the balance, and a share of it heats the film
    assert "<code>FMEP:main_bearings</code>" in sec and "its heat: bearing_film" in sec


@pytest.fixture(scope="module")
def hostile_page(hostile_report):
    return hostile_report.read_text()


def test_workbook_text_is_escaped(hostile_page):
    assert "<script" not in hostile_page          # not in the page, nor in the SVG text of the plots
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in hostile_page
    assert "Run of &lt;script&gt;" in hostile_page  # the engine name in the heading
    assert FORMULA.replace('"', "&#34;") in hostile_page
    text = parse(hostile_page).text  # what a reader sees: the markup as text
    assert f"Run of {HOSTILE}" in text and f"{HOSTILE} first mass" in text and FORMULA in text


def test_sections_without_their_quantities_say_so(hostile_page):
    assert "no node group named <code>oil</code>" in hostile_page
    assert "This engine has no film nodes" in hostile_page
    assert "no fuel model" in hostile_page


def test_a_long_run_also_shows_its_warm_up_on_its_own_time_axis(tmp_path):
    # 2 h at a fixed point: the key-temperature plot spans 7200 s, the warm-up its first few per cent; the page
    # adds the first 30 minutes (html.WARM_UP_ZOOM_S); a 600 s run does not need it
    from thermograph.cli import main
    for seconds, want in ((7200, 1), (600, 0)):
        out = tmp_path / str(seconds)
        assert main(["run", "demo", "--cycle", f"fixed:1500:40:{seconds}", "--out", str(out), "--quiet"]) == 0
        assert (out / "report.html").read_text().count("where a long run's warm-up happens") == want


def _section(html: str, sid: str) -> str:
    return re.search(rf'<section id="{sid}".*?</section>', html, re.S).group(0)


def test_results_come_first_and_hold_the_headline_numbers(page, cli_summary):
    p = parse(page)
    assert p.h2[0] == "Results" and p.h2[1] == "Run summary"  # solver statistics after the results
    res = _section(page, "results")
    keys = {k for k, *_ in parse(res).cells}
    assert {"/friction_kJ/total", "/friction_kJ/rubbing", "/final/FMEP_kPa/total", "/final/FMEP_kPa/rubbing",
            "/energy/closure_relative"} <= keys
    assert "/solver/nfev" not in keys and "right-hand side evaluations" not in res
    # the first two key nodes' 90 degC milestones, as `run` prints them: a time, or words where there is none
    for n, doc in list(cli_summary["warm_up"]["nodes"].items())[:2]:
        t = doc["reached_s"]["90"]
        if t:
            assert f"/warm_up/nodes/{n}/reached_s/90" in keys
        else:
            assert f"{n} reaches 90 degC [s]</td><td class=\"num\">{'at the start' if t == 0 else 'not in the run'}" in res
    assert "No cautions" in res


def test_results_show_the_cautions_and_a_milestone_reached_at_the_start(hostile_run):
    import copy
    from thermograph.report.html import render_run
    result, summary = hostile_run
    s = copy.deepcopy(summary)
    s["cautions"] = ["the rubbing surfaces started as cold as -30 degC"]
    first = next(iter(s["warm_up"]["nodes"]))
    s["warm_up"]["nodes"][first]["reached_s"]["90"] = 0.0
    res = _section(render_run(result, s, figures=False), "results")
    assert "the rubbing surfaces started as cold as -30 degC" in res and "No cautions" not in res
    assert f"{first} reaches 90 degC [s]</td><td class=\"num\">at the start</td>" in res


def test_a_single_phase_is_no_band_over_the_plots(page, cli_summary):
    # the demo ran one fixed point: its one phase spans the run, and neither shading nor label says anything
    (label, *_), = cli_summary["phases"]
    assert f">{label}<" not in page
