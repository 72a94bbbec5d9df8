"""Regenerate the example reports of the shipped engine in ``reports/`` (one command)::

    python -m thermograph.report.examples [--out reports]

Runs the shipped VIPER engine over the aNEDC from a cold start at 25 degC
(the main job of the README) and from a hot start (fully warm at its Operating
sheet's conditioning point, 2000 rev/min and 30 N m), and writes for each run
``report.html``, ``audit.xlsx`` and ``summary.json``, a comparison of the
two (``compare_cold_hot.html`` / ``.xlsx``), and, when Chromium is
installed, screenshots of the report pages (``report-top.png``,
``report.png``) so a newcomer can look before installing. Solver wall times
in the outputs change from one regeneration to the next; nothing else does.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

KELVIN = 273.15
AMBIENT_DEGC = 25.0


def _run(graph, start: str):
    from thermograph.compile import compile_graph
    from thermograph.engine.cycles import get_cycle
    from thermograph.simulate import Schedule, simulate
    from thermograph.report.summary import engine_summary
    model = compile_graph(graph)
    cycle = get_cycle("anedc")
    sched = Schedule.from_cycle(cycle)
    sched.signals["T_amb"] = AMBIENT_DEGC + KELVIN
    hot = None
    point = graph.metadata.get("operating", {}).get("hot_start")
    if start == "hot" and point:
        _, rpm, nm = str(point).split(":")[:3]
        hot = {"N": float(rpm), "torque": float(nm)}
    result = simulate(model, sched, start=start, hot_inputs=hot)
    summary = engine_summary(result, cycle=cycle, start=start)
    summary["guard"] = result.guard.as_dict()  # as thermograph run writes it
    return result, summary


def regenerate(out, screenshots: bool = True, log=print) -> list[Path]:
    """Write the example reports into ``out``; returns the files written."""
    from thermograph.engine.viper import viper_engine
    from thermograph.report.compare import write_comparison_html, write_comparison_workbook
    from thermograph.report.excel import write_audit
    from thermograph.report.files import atomic_write_text, write_json
    from thermograph.report.html import write_run_report
    out = Path(out)
    written: list[Path] = []
    runs = {}
    for start in ("cold", "hot"):
        folder = out / f"viper-anedc-{start}"
        folder.mkdir(parents=True, exist_ok=True)
        result, summary = _run(viper_engine(), start)
        runs[start] = (result, summary)
        written += [write_json(folder / "summary.json", summary),
                    write_run_report(folder / "report.html", result, summary),
                    write_audit(folder / "audit.xlsx", result, summary)]
        log(f"{folder}: {summary['duration_s']:.0f} s, closure {summary['energy']['closure_relative']:.1e}")
    summaries = [runs[k][1] for k in ("cold", "hot")]
    frames = {f"{k} start": runs[k][0].frame() for k in ("cold", "hot")}
    labels = list(frames)
    written.append(write_comparison_html(out / "compare_cold_hot.html", summaries, labels, frames,
                                         title="VIPER over the aNEDC: cold against hot start"))
    written.append(write_comparison_workbook(out / "compare_cold_hot.xlsx", summaries, labels))
    if screenshots:
        written += _screenshots(out, log)
    readme = out / "README.md"
    atomic_write_text(readme, _README)
    written.append(readme)
    return written


def _screenshots(out: Path, log) -> list[Path]:
    from thermograph.report.browser import Chromium, chromium_path
    if chromium_path() is None:
        log("chromium not installed: no screenshots (apt-get install chromium)")
        return []
    shots = []
    with Chromium() as browser:
        page = out / "viper-anedc-cold" / "report.html"
        for name, full in (("report-top.png", False), ("report.png", True)):
            rep, _ = browser.open(page, width=1280, height=1500, screenshot=page.parent / name, full_page=full)
            if rep.errors or browser.other_requests(rep, page):
                raise RuntimeError(f"{page}: console errors {rep.errors} or requests "
                                   f"{browser.other_requests(rep, page)}")
            shots.append(page.parent / name)
    return shots


_README = """# Example reports

What `thermograph run viper` writes, for the shipped VIPER engine (the 2.0 l I4 GTDI of
the thesis, with the one calibration of `engines/README.md`) over the aNEDC from 25 degC:

- [`viper-anedc-cold/report.html`](viper-anedc-cold/report.html): the HTML report of a cold
  start (open it from disk; it loads nothing). A look without opening it:
  [`report-top.png`](viper-anedc-cold/report-top.png), the whole page
  [`report.png`](viper-anedc-cold/report.png).
- [`viper-anedc-cold/audit.xlsx`](viper-anedc-cold/audit.xlsx): the Excel audit workbook
  (Summary, EnergyAudit, FrictionDistribution, WarmUp, Timeseries, Equations, Parameters, native
  charts).
- [`viper-anedc-cold/summary.json`](viper-anedc-cold/summary.json): the numbers both reports show.
- `viper-anedc-hot/`: the same from a hot start (fully warm at 2000 rev/min, 30 N m).
- [`compare_cold_hot.html`](compare_cold_hot.html) and `compare_cold_hot.xlsx`: the two runs
  side by side.

Regenerate all of them with

    python -m thermograph.report.examples --out reports

(screenshots need Chromium: `apt-get install chromium`). `timeseries.csv` is not kept here
(its temperatures, friction and signal columns are in the Timeseries sheet of `audit.xlsx`, at most
4000 rows); `thermograph run viper --out DIR`
writes it.
"""


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description="Regenerate the example reports of the shipped engine.")
    p.add_argument("--out", default="reports", help="output folder (default ./reports)")
    p.add_argument("--no-screenshots", action="store_true", help="skip the Chromium screenshots")
    args = p.parse_args(argv)
    for path in regenerate(args.out, screenshots=not args.no_screenshots,
                           log=lambda m: print(f"thermograph: {m}", file=sys.stderr)):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
