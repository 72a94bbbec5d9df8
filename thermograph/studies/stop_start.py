"""Study ``stop-start``: aNEDC fuel with and without stop-start (Section 6.4.1).

Definitions: the aNEDC and the aNEDC with 12 engine-off stops of 15 s where the
vehicle stands (cycle ``anedc-stop-start``), both from cold. Fuel saving is
``(fuel - fuel_stop_start) / fuel`` [%]; brake, friction and pumping work are
compared as in Figure 6.15.
"""

from __future__ import annotations

from thermograph.studies.friction_fuel import brake_and_pumping_J
from thermograph.studies.plotting import cumulative_lines, time_lines
from thermograph.studies.runner import StudyResult, Timer, percent, require_fuel, thesis_row
from thermograph.studies.transforms import bulk_oil_node

NAME = "stop-start"
KELVIN = 273.15


def _row(q, v, u):
    return thesis_row(NAME, q, v, u)


def study(ctx) -> StudyResult:
    clock = Timer()
    require_fuel(ctx.graph, NAME)
    model = ctx.study_model()  # the study engine at its neutral knobs is the engine as built
    std = ctx.run(model, "anedc", "cold", label="aNEDC")
    ss = ctx.run(model, "anedc-stop-start", "cold", label="aNEDC stop-start")
    saving = percent(std.fuel_g - ss.fuel_g, std.fuel_g)
    (b0, p0), (b1, p1) = brake_and_pumping_J(std), brake_and_pumping_J(ss)
    f0, f1 = std.friction_total_J, ss.friction_total_J
    rows = [_row("fuel, aNEDC", std.fuel_g, "g"), _row("fuel, stop-start", ss.fuel_g, "g"),
            _row("fuel saving of stop-start", saving, "%")]
    table = (["work", "aNEDC [kJ]", "stop-start [kJ]", "change [kJ]"],
             [["brake", b0 / 1e3, b1 / 1e3, (b1 - b0) / 1e3], ["pumping", p0 / 1e3, p1 / 1e3, (p1 - p0) / 1e3],
              ["friction", f0 / 1e3, f1 / 1e3, (f1 - f0) / 1e3]])
    parts = {"brake": b0 - b1, "pumping": p0 - p1, "friction": f0 - f1}
    biggest = max(parts, key=parts.get)
    verdict = (f"Stop-start saves {saving:.1f} % of the aNEDC fuel ({std.fuel_g:.0f} g -> {ss.fuel_g:.0f} g; thesis "
               f"5 %). Most of the saving is {biggest} work ({parts[biggest] / 1e3:.0f} kJ less); friction work "
               f"changes by {(f1 - f0) / 1e3:+.0f} kJ.")
    sump = f"T:{bulk_oil_node(ctx.graph)}"
    plots = {"fuel": cumulative_lines(std.time, {"aNEDC": std.series("fuel")}, "cumulative fuel [g]",
                                      "fuel with and without stop-start (Fig. 6.14)",
                                      extra={"stop-start": (ss.time, ss.series("fuel"))}),
             "sump_oil": time_lines(std.time, {"aNEDC": std.series(sump) - KELVIN}, "sump oil [degC]",
                                    "bulk oil temperature (Fig. 6.16)",
                                    extra={"stop-start": (ss.time, ss.series(sump) - KELVIN)})}
    return StudyResult(NAME, "Stop-start", rows, verdict, table, plots,
                       definitions=[__doc__.split("Definitions: ")[1].strip()], seconds=clock())
