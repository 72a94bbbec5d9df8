"""The HTML report in headless Chromium: no console errors, no network requests, sections and numbers in the
DOM, equations and plots rendered, workbook text shown as text. The checks are shown to catch a bad page."""

import json

import pytest

from conftest import HOSTILE, require
from test_html import SECTIONS, parse
from thermograph.report.tables import resolve

pytestmark = pytest.mark.browser

PROBES = {
    "scripts": "document.scripts.length",
    "svgs": "document.querySelectorAll('svg').length",
    "math_width": "document.querySelector('#equations details[open] math').getBoundingClientRect().width",
    "math_height": "document.querySelector('#equations details[open] math').getBoundingClientRect().height",
    "sections": "[...document.querySelectorAll('section[id] > h2')].map(h => h.textContent)",
    "page_height": "document.documentElement.scrollHeight",
}


@pytest.fixture(scope="module")
def browser():
    require("chromium", "chromium")
    from thermograph.report.browser import Chromium
    with Chromium() as b:
        yield b


def test_report_in_chromium(browser, cli_outputs, tmp_path):
    page = cli_outputs / "report.html"
    shot = tmp_path / "report.png"
    rep, dom = browser.open(page, screenshot=shot, probes=PROBES)
    assert rep.errors == []
    assert browser.other_requests(rep, page) == []
    assert rep.title == "thermograph run: demo_i4"
    assert rep.probes["scripts"] == 0
    assert rep.probes["svgs"] >= 9
    assert rep.probes["sections"] == list(SECTIONS.values())
    # MathML is laid out (a box of real size), not left as unknown inline text of zero height
    assert rep.probes["math_width"] > 100 and rep.probes["math_height"] > 10
    # the numbers the browser holds are those of summary.json
    summary = json.loads((cli_outputs / "summary.json").read_text())
    cells = parse(dom).cells
    assert len(cells) > 80
    for key, unit, value, text in cells:
        expected = resolve(summary, key)
        assert (value == "" if expected is None else float(value) == expected), key
    png = shot.read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 50_000
    assert int.from_bytes(png[20:24], "big") == rep.probes["page_height"]  # the whole page was captured


def test_workbook_text_renders_as_text(browser, hostile_report):
    page = hostile_report
    rep, dom = browser.open(page, probes={"scripts": "document.scripts.length",
                                          "h1": "document.querySelector('h1').textContent",
                                          "text": "document.body.textContent"})
    assert rep.errors == [] and browser.other_requests(rep, page) == []
    assert rep.probes["scripts"] == 0
    assert rep.probes["h1"] == f"Run of {HOSTILE}"
    assert rep.probes["text"].count(HOSTILE) >= 5  # engine, group and descriptions: shown, not run


def test_the_checks_catch_a_bad_page(browser, tmp_path):
    """A page that requests something and logs an error: both are seen (the tests above can fail)."""
    bad = tmp_path / "bad.html"
    bad.write_text('<!DOCTYPE html><html><head><title>bad</title></head><body>'
                   '<img src="http://127.0.0.1:9/x.png"><script>console.error("boom")</script></body></html>')
    rep, _ = browser.open(bad, probes={"scripts": "document.scripts.length"})
    assert any("boom" in e for e in rep.errors)
    assert browser.other_requests(rep, bad) == ["http://127.0.0.1:9/x.png"]
    assert rep.probes["scripts"] == 1


#: Opens every details box, then the page's width: a wide table or equation must scroll in its own box.
OPEN_ALL_WIDTH = ("(() => { document.querySelectorAll('details').forEach(d => d.open = true);"
                  " return document.documentElement.scrollWidth; })()")


@pytest.fixture(scope="module")
def viper_page(tmp_path_factory):
    """The shipped VIPER's report over a minute at a fixed point: its parameter tables and balances are wide."""
    from pathlib import Path

    from thermograph.cli import main
    out = tmp_path_factory.mktemp("viper")
    workbook = Path(__file__).resolve().parents[2] / "engines" / "viper.xlsx"
    assert main(["run", str(workbook), "--cycle", "fixed:2000:30:60", "--out", str(out), "--quiet"]) == 0
    return out / "report.html"


def test_at_800_px_nothing_widens_the_page(browser, viper_page):
    page = viper_page
    rep, _ = browser.open(page, width=800, probes={"closed": "document.documentElement.scrollWidth",
                                                  "open": OPEN_ALL_WIDTH})
    assert rep.errors == []
    assert rep.probes["closed"] <= 800 and rep.probes["open"] <= 800, rep.probes


def _sizes(selector: str, measure: str) -> str:
    """A probe: the ``measure`` (width, height) of every element ``selector`` picks that is drawn, ascending, and the
    page's text size [px], with every folded section opened first."""
    return ("(() => { document.querySelectorAll('details').forEach(d => d.open = true); "
            f"const v = [...document.querySelectorAll('{selector}')].map(e => e.getBoundingClientRect().{measure})"
            ".filter(x => x > 0).sort((a, b) => a - b); return [v, parseFloat(getComputedStyle(document.body)"
            ".fontSize)]; })()")


def test_folded_sections_print_open(browser, viper_page):
    # audit R13: a printed report had every collapsed section (39 of 40 node balances) as a one-line box
    content = ("(() => { const d = [...document.querySelectorAll('details:not([open])')]; "
               "return d.length && d.every(x => [...x.children].some(c => c.tagName !== 'SUMMARY' && "
               "c.checkVisibility())) ? d.length : 0; })()")
    screen, _ = browser.open(viper_page, probes={"shown": content})
    paper, _ = browser.open(viper_page, probes={"shown": content}, media="print")
    assert screen.probes["shown"] == 0  # folded on screen ...
    assert paper.probes["shown"] > 10  # ... and every one of them open on paper
    # on a 700 px page the equations squeezed the name column to a letter a line (26 px): names keep 12em
    paper, _ = browser.open(viper_page, width=700, probes={"names": _sizes("details td:first-child", "width")},
                            media="print")
    widths, font = paper.probes["names"]
    assert len(widths) > 100 and widths[0] >= 10 * font, (widths[:5], font)


def test_fraction_parts_are_drawn_at_a_readable_size(browser, viper_page):
    # audit R19: the conduction terms' nested denominators were about 6 px (script size) at 1280 px; the median
    # denominator was half the text size, now four fifths of it or more
    rep, _ = browser.open(viper_page, probes={"frac": _sizes("mfrac > :last-child", "height")})
    heights, text = rep.probes["frac"]
    assert len(heights) > 50 and heights[len(heights) // 2] >= 0.75 * text, (len(heights), text)


def test_node_names_in_the_model_graph_do_not_overlap(browser, viper_page):
    # audit R18: head_intake and head_exhaust were drawn as one word, outer_plate_intake ran into jets
    probe = ("(() => { const t = [...document.querySelectorAll('#graph svg text')].map(e => e.getBoundingClientRect())"
             ".filter(r => r.width > 0); let n = 0; for (let a = 0; a < t.length; a++) for (let b = a + 1; "
             "b < t.length; b++) { const A = t[a], B = t[b]; if (A.left < B.right - 1 && B.left < A.right - 1 && "
             "A.top < B.bottom - 1 && B.top < A.bottom - 1) n++; } return [t.length, n]; })()")
    rep, _ = browser.open(viper_page, probes={"graph": probe})
    names, overlaps = rep.probes["graph"]
    assert names > 40 and overlaps == 0, rep.probes
