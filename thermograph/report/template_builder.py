"""Builds the default Excel templates ``templates/audit_template.xlsx`` and ``compare_template.xlsx``.

The template workbook is the source of truth once it exists: engineers restyle
and extend it in Excel (conventions in :mod:`thermograph.report.xltemplate`,
context in :func:`thermograph.report.excel.workbook_context`). This builder
only recreates the default, and refuses to overwrite an existing file unless
``--force`` is given::

    python -m thermograph.report.template_builder [--force] [FOLDER]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from openpyxl import Workbook
from openpyxl.styles import Alignment, Border, Font, PatternFill, Side

HEADER_FILL = PatternFill("solid", fgColor="DDE3EA")
HEADER_FONT = Font(bold=True)
HEADER_BORDER = Border(bottom=Side(style="thin", color="7F8C99"))
TITLE_FONT = Font(bold=True, size=14)
KJ, PCT, KPA, DEGC, TIME = "0.0", "0.0", "0.00", "0.0", "0.0"


#: Height of one line of the 11 pt header font [points], and Excel's default column width [characters].
LINE_PT, DEFAULT_WIDTH = 15.0, 8.43


def _header(ws, row, names, widths=None):
    for col, name in enumerate(names, start=1):
        c = ws.cell(row, col, name)
        c.font, c.fill, c.border = HEADER_FONT, HEADER_FILL, HEADER_BORDER
        c.alignment = Alignment(wrap_text=True, vertical="top")
    for col, w in enumerate(widths or (), start=1):
        ws.column_dimensions[chr(64 + col)].width = w
    # the row as high as its longest wrapped header: LibreOffice does not grow a row for wrapped text in a saved
    # file and drew the second line over the first data row
    lines = 1
    for col, name in enumerate(names, start=1):
        if isinstance(name, str) and "{{" not in name:
            width = ws.column_dimensions[chr(64 + col)].width or DEFAULT_WIDTH
            words, n, used = name.split(), 1, 0
            for word in words:  # greedy wrap on spaces, as both programs do
                if used and used + 1 + len(word) > width * 1.1:  # bold text runs about 10 % wider
                    n, used = n + 1, len(word)
                else:
                    used += len(word) + (1 if used else 0)
            lines = max(lines, n)
    if lines > 1:
        ws.row_dimensions[row].height = LINE_PT * lines


def _print_setup(ws, pages_tall=0):
    """Landscape, one page wide and ``pages_tall`` long (0: as long as it needs): a sheet printed or exported to
    PDF keeps its columns and charts whole (the default portrait pages split the Summary's charts and columns over
    five pages)."""
    ws.page_setup.orientation = "landscape"
    ws.page_setup.fitToWidth, ws.page_setup.fitToHeight = 1, pages_tall
    ws.sheet_properties.pageSetUpPr.fitToPage = True


def _row(ws, row, cells, formats=None):
    for col, value in enumerate(cells, start=1):
        c = ws.cell(row, col, value)
        if formats and col <= len(formats) and formats[col - 1]:
            c.number_format = formats[col - 1]


def build(path) -> Path:
    """Write the default audit template to ``path``."""
    wb = Workbook()

    ws = wb.active
    ws.title = "Summary"
    ws["A1"] = "thermograph run: {{ s.engine }}"
    ws["A1"].font = TITLE_FONT
    ws["A2"] = ("Cycle {{ s.get('cycle', '-') }}, start {{ s.get('start', '-') }}, {{ s.duration_s }} s; energy "
                "closure {{ '%.2e'|format(s.energy.closure_relative) }} of the throughput: "
                "{{ 'closes to better than 1e-6' if s.energy.closes else 'DOES NOT CLOSE to 1e-6' }}")
    _header(ws, 4, ["item", "value", "unit", "key"], [44, 22, 10, 36])
    # one row per number format, chosen by r.format: closures in scientific notation, kJ and g to 0.1, times
    # to 1 ms, counts and text as they are (a 15-digit float in General format read as noise)
    cells = ["{{ r.label }}", "{{ r.value }}", "{{ r.unit }}", "{{ r.key }}"]
    ws["A5"] = "{% for r in run %}"
    ws["A6"] = "{% if r.format == 'sci' %}"
    _row(ws, 7, cells, [None, "0.00E+00"])
    ws["A8"] = "{% elif r.format == 'one' %}"
    _row(ws, 9, cells, [None, "0.0"])
    ws["A10"] = "{% elif r.format == 'three' %}"
    _row(ws, 11, cells, [None, "0.000"])
    ws["A12"] = "{% else %}"
    _row(ws, 13, cells)
    ws["A14"] = "{% endif %}"
    ws["A15"] = "{% endfor %}"
    _row(ws, 16, [None])
    _header(ws, 17, ["quantity", "energy [kJ]", "unit", "key"])
    ws["A18"] = "{% for r in energy %}"
    _row(ws, 19, ["{{ r.label }}", "{{ r.value }}", "kJ", "{{ r.key }}"], [None, KJ])
    ws["A20"] = "{% endfor %}"
    _row(ws, 21, [None])
    ws["A22"] = "notes"
    ws["A22"].font = HEADER_FONT
    ws["A23"] = "{% for note in notes %}"
    ws["A24"] = "{{ note }}"
    ws["A25"] = "{% endfor %}"
    ws.freeze_panes = "A5"

    ea = wb.create_sheet("EnergyAudit")
    _header(ea, 1, ["section", "group", "kind", "term", "energy [kJ]", "share [%]", "key"],
            [14, 16, 12, 40, 14, 10, 48])
    ea["A2"] = "{% for r in audit %}"
    ea["A3"] = "{% if r.kind == 'closure' %}"  # closures are tiny: scientific format
    cells = ["{{ r.section }}", "{{ r.group }}", "{{ r.kind }}", "{{ r.term }}", "{{ r.value }}", "{{ r.share }}",
             "{{ r.key }}"]
    _row(ea, 4, cells, [None, None, None, None, "0.00E+00", PCT])
    ea["A5"] = "{% else %}"
    _row(ea, 6, cells, [None, None, None, None, KJ, PCT])
    ea["A7"] = "{% endif %}"
    ea["A8"] = "{% endfor %}"
    _row(ea, 9, [None])
    ea["A10"] = "Balance of each node group over the run [kJ]: in = sources + friction + net exchange; closure = in - stored"
    ea["A10"].font = HEADER_FONT
    _header(ea, 11, ["node group", "nodes", "sources [kJ]", "friction [kJ]", "from other groups [kJ]",
                     "to other groups [kJ]", "net in [kJ]", "stored [kJ]", "closure [kJ]", "exact"])
    ea["A12"] = "{% for r in group_balance %}"
    _row(ea, 13, ["{{ r.group }}", "{{ r.nodes }}", "{{ r.sources_total.value }}", "{{ r.friction_total.value }}",
                  "{{ r.exchange_in.value }}", "{{ r.exchange_out.value }}", "{{ r['in'].value }}",
                  "{{ r.storage.value }}", "{{ r.closure.value }}", "{{ r.exact }}"],
         [None, None, KJ, KJ, KJ, KJ, KJ, KJ, "0.00E+00"])
    ea["A14"] = "{% endfor %}"
    ea.freeze_panes = "A2"
    ea.auto_filter.ref = "A1:G1"

    fd = wb.create_sheet("FrictionDistribution")
    _header(fd, 1, ["group", "FMEP at the end [kPa]", "share of FMEP [%]", "work over the run [kJ]",
                    "share of work [%]", "key FMEP", "key work"], [22, 14, 12, 14, 12, 40, 40])
    fd["A2"] = "{% for r in friction_groups %}"
    _row(fd, 3, ["{{ r.group }}", "{{ r.fmep.value }}", "{{ r.fmep_share.value if r.fmep_share else None }}",
                 "{{ r.work.value }}", "{{ r.work_share.value if r.work_share else None }}", "{{ r.fmep.key }}",
                 "{{ r.work.key }}"], [None, KPA, PCT, KJ, PCT])
    fd["A4"] = "{% endfor %}"
    _row(fd, 5, [None])
    fd["A6"] = "rubbing (crankshaft + reciprocating + valvetrain) and total"
    fd["A6"].font = HEADER_FONT
    fd["A7"] = "{% for r in friction_totals %}"
    _row(fd, 8, ["{{ r.group }}", "{{ r.fmep.value }}", None, "{{ r.work.value }}", None, "{{ r.fmep.key }}",
                 "{{ r.work.key }}"], [None, KPA, None, KJ])
    fd["A9"] = "{% endfor %}"
    _row(fd, 10, [None])
    _header(fd, 11, ["friction term", "FMEP at the end [kPa]", "share of FMEP [%]", "work over the run [kJ]",
                     "share of work [%]", "group", "viscosity node", "regime", "description"])
    fd["A12"] = "{% for r in friction_terms %}"
    _row(fd, 13, ["{{ r.term }}", "{{ r.fmep.value }}", "{{ r.fmep_share.value }}", "{{ r.work.value }}",
                  "{{ r.work_share.value }}", "{{ r.group }}", "{{ r.viscosity_node }}", "{{ r.regime }}",
                  "{{ r.description }}"], [None, KPA, PCT, KJ, PCT])
    fd["A14"] = "{% endfor %}"
    fd.freeze_panes = "A2"

    wu = wb.create_sheet("WarmUp")
    wu["A1"] = ("Time from the start at which each key node first reaches each temperature [s], interpolated "
                "between output samples (0: at or above it from the start; empty: not reached)")
    wu["A1"].font = HEADER_FONT
    _header(wu, 2, ["node", "start [degC]", "peak [degC]", "{{ warm_up_headers }}"], [18, 12, 12, 14])
    wu["A3"] = "{% for r in warm_up %}"
    _row(wu, 4, ["{{ r.node }}", "{{ r.start }}", "{{ r.peak }}", "{{ r.reached }}"], [None, DEGC, DEGC, TIME])
    wu["A5"] = "{% endfor %}"
    wu.freeze_panes = "B3"

    ts = wb.create_sheet("Timeseries")
    ts["A1"] = "{{ timeseries.headers }}"
    ts["A1"].font, ts["A1"].fill, ts["A1"].border = HEADER_FONT, HEADER_FILL, HEADER_BORDER
    ts["A1"].alignment = Alignment(wrap_text=True, vertical="top")
    ts["A2"] = "{% for r in timeseries.rows %}"
    ts["A3"] = "{{ r }}"
    ts["A3"].number_format = "0.000"
    ts["A4"] = "{% endfor %}"
    ts.freeze_panes = "B2"
    ts.row_dimensions[1].height = 42

    eq = wb.create_sheet("Equations")
    _header(eq, 1, ["node", "kind", "group", "term", "expression [W] as compiled", "energy over the run [kJ]"],
            [16, 9, 12, 24, 110, 14])
    eq["A2"] = "{% for r in equations %}"
    _row(eq, 3, ["{{ r.node }}", "{{ r.kind }}", "{{ r.group }}", "{{ r.term }}", "{{ r.expression }}",
                 "{{ r.energy_kJ }}"], [None, None, None, None, None, KJ])
    eq["A4"] = "{% endfor %}"
    eq.freeze_panes = "A2"

    pa = wb.create_sheet("Parameters")
    _header(pa, 1, ["parameter", "value", "unit", "formula", "description", "origin"], [22, 14, 12, 30, 50, 40])
    pa["A2"] = "{% for p in parameters %}"
    _row(pa, 3, ["{{ p.name }}", "{{ p.value }}", "{{ p.unit }}", "{{ p.formula }}", "{{ p.description }}",
                 "{{ p.origin }}"], [None, "0.000000E+00"])
    pa["A4"] = "{% endfor %}"
    pa.freeze_panes = "A2"

    ch = wb.create_sheet("_charts")
    cols = ["sheet", "anchor", "type", "title", "data", "x", "y", "x_title", "y_title", "width_cm", "height_cm",
            "colours"]
    _header(ch, 1, cols, [18, 8, 12, 30, 18, 16, 60, 14, 20, 10, 10, 40])
    # the line charts in the HTML page's order and colours (the key nodes', the friction groups')
    charts = [
        ["Summary", "F4", "scatter", "Key temperatures", "Timeseries", "time [s]",
         "{{ key_temperature_headers|join(',') }}", "time [s]", "temperature [degC]", 18, 9,
         "{{ key_temperature_colours|join(',') }}"],
        ["Summary", "F23", "scatter", "Friction by group", "Timeseries", "time [s]",
         "{{ fmep_group_headers|join(',') }}", "time [s]", "FMEP [kPa]", 18, 9, "{{ fmep_group_colours|join(',') }}"],
        # horizontal bars tall enough for a two-line label each: LibreOffice drops every other label otherwise
        ["Summary", "F42", "bar", "Energies over the run", "Summary", "quantity", "energy [kJ]", None, "kJ", 18, 15],
        ["EnergyAudit", "I2", "bar_stacked", "Heat into each node group (negative: out to other groups)",
         "EnergyAudit", "node group", "sources [kJ],friction [kJ],from other groups [kJ],to other groups [kJ]",
         None, "kJ", 18, 10],
        ["FrictionDistribution", "K2", "pie", "FMEP at the end by group", "FrictionDistribution", "group",
         "FMEP at the end [kPa]", None, None, 12, 8],
        ["FrictionDistribution", "K19", "pie", "Friction work over the run by group", "FrictionDistribution",
         "group", "work over the run [kJ]", None, None, 12, 8],
        ["FrictionDistribution", "K36", "bar", "FMEP at the end by term", "FrictionDistribution", "friction term",
         "FMEP at the end [kPa]", None, "kPa", 16, 16],
    ]
    for r, row in enumerate(charts, start=2):
        _row(ch, r, row)
    _print_setup(ws, pages_tall=1)  # the Summary and its three charts on one page
    for sheet in (ea, fd, wu):
        _print_setup(sheet)
    path = Path(path)
    wb.save(path)
    return path


def build_compare(path) -> Path:
    """Write the default comparison template to ``path``."""
    wb = Workbook()
    ws = wb.active
    ws.title = "Comparison"
    ws["A1"] = "thermograph comparison: {{ labels|join(', ') }} (differences to {{ c.reference }})"
    ws["A1"].font = TITLE_FONT
    _header(ws, 3, ["section", "quantity", "unit", "key", "{{ labels + delta_headers }}"], [18, 30, 9, 40, 14])
    ws["A4"] = "{% for r in c.rows %}"
    _row(ws, 5, ["{{ r.section }}", "{{ r.quantity }}", "{{ r.unit }}", "{{ r.key }}",
                 "{{ r['values'] + r.delta }}"], [None, None, None, None, "0.000"])
    ws["A6"] = "{% endfor %}"
    ws.freeze_panes = "E4"
    en = wb.create_sheet("Energies")
    _header(en, 1, ["quantity", "{{ labels }}"], [24, 14])
    en["A2"] = "{% for r in energies %}"
    _row(en, 3, ["{{ r.quantity }}", "{{ r['values'] }}"], [None, "0.0"])
    en["A4"] = "{% endfor %}"
    en.freeze_panes = "B2"
    ch = wb.create_sheet("_charts")
    _header(ch, 1, ["sheet", "anchor", "type", "title", "data", "x", "y", "x_title", "y_title", "width_cm",
                    "height_cm"])
    _row(ch, 2, ["Energies", "J2", "col", "Energies over the run by run", "Energies", "quantity", "*", None, "kJ",
                 18, 9])
    path = Path(path)
    wb.save(path)
    return path


BUILDERS = {"audit_template.xlsx": build, "compare_template.xlsx": build_compare}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("folder", nargs="?", default=str(Path(__file__).resolve().parents[2] / "templates"),
                   help="where to write the default templates (default: the repository's templates/)")
    p.add_argument("--force", action="store_true", help="overwrite existing templates")
    args = p.parse_args(argv)
    code = 0
    for name, builder in BUILDERS.items():
        target = Path(args.folder) / name
        if target.exists() and not args.force:
            print(f"{target} exists (it may hold edits made in Excel); use --force to overwrite", file=sys.stderr)
            code = 1
            continue
        print(builder(target))
    return code


if __name__ == "__main__":
    sys.exit(main())
