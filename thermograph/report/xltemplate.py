"""Excel workbooks from template workbooks whose cells carry Jinja expressions (rendered over openpyxl).

An engineer restyles or extends a report in Excel itself: fonts, fills,
number formats, column widths, frozen panes and the header text of the
template are kept; cells are filled from the context. Conventions:

- A cell ``{{ expr }}`` (nothing else in it) takes the *value* of ``expr``: a
  number stays a number (with the cell's number format), None leaves the cell
  empty, a list or tuple *spills* to the right, one value per column, each
  with the cell's style.
- A cell with text around expressions (``Engine {{ s.engine }}``) or with
  ``{% %}`` tags is rendered as text.
- A row whose first non-empty cell is ``{% for x in expr %}`` (and nothing else
  in that row) starts a block of rows repeated for each item, up to a row
  ``{% endfor %}``; ``{% if expr %}`` / ``{% else %}`` / ``{% endif %}`` rows keep or
  drop rows. Blocks nest. Directive rows are removed from the output.
- Text from the context is always written as text: a name starting with
  ``=`` never becomes a formula. A template cell starting with ``=`` is the
  template author's formula and is copied as it is (not adjusted to moved
  rows: keep formulas above the first loop or refer to whole columns).
- A sheet whose name starts with ``_`` is configuration: ``_charts`` lists
  native Excel charts to build from the rendered data (:func:`add_charts`),
  then such sheets are removed.
- Merged cells are kept above the first directive row only; conditional
  formats, data validations and Excel tables are not moved with rows.
"""

from __future__ import annotations

import math
import re
from copy import copy
from dataclasses import dataclass, field
from numbers import Number
from pathlib import Path

import jinja2
from openpyxl import load_workbook
from openpyxl.cell.cell import ILLEGAL_CHARACTERS_RE
from openpyxl.utils import get_column_letter

from thermograph.errors import WorkbookError

_DIRECTIVE = re.compile(r"^\s*\{%-?\s*(for|endfor|if|elif|else|endif)\b(.*?)-?%\}\s*$", re.S)
_EXPR_ONLY = re.compile(r"^\s*\{\{(.*?)\}\}\s*$", re.S)
_FOR = re.compile(r"^\s*([A-Za-z_][\w]*(?:\s*,\s*[A-Za-z_][\w]*)*)\s+in\s+(.+?)\s*$", re.S)
MAX_TEXT = 32767  # Excel's limit of characters in a cell


@dataclass
class _Row:
    src: int                      # template row number
    cells: list                   # (column, value, style)
    height: float | None = None


@dataclass
class _For:
    src: int
    targets: list[str]
    expr: str
    body: list = field(default_factory=list)


@dataclass
class _If:
    src: int
    branches: list = field(default_factory=list)   # [(condition or None for else, body)]


class _Loop:
    """The ``loop`` variable inside a for block (index from 1, index0, first, last, length)."""

    def __init__(self, i, n):
        self.index0, self.index, self.length = i, i + 1, n
        self.first, self.last = i == 0, i == n - 1


class Renderer:
    """Renders template workbooks with one Jinja environment (expressions compiled once)."""

    def __init__(self, env: jinja2.Environment | None = None):
        self.env = env or jinja2.Environment(undefined=jinja2.StrictUndefined, autoescape=False)
        self._expr: dict[str, object] = {}
        self._text: dict[str, jinja2.Template] = {}

    # ------------------------------------------------------------------ evaluation
    def _where(self, ws, row, col=None):
        return f"{ws.title}!{get_column_letter(col)}{row}" if col else f"{ws.title}!row {row}"

    def value(self, text: str, ctx: dict, where: str):
        """The value of a template cell's text in ``ctx``."""
        try:
            m = _EXPR_ONLY.match(text)
            if m and "{{" not in m.group(1) and "{%" not in text:
                fn = self._expr.get(m.group(1))
                if fn is None:
                    fn = self._expr[m.group(1)] = self.env.compile_expression(m.group(1), undefined_to_none=False)
                return fn(**ctx)
            if "{{" in text or "{%" in text:
                tpl = self._text.get(text)
                if tpl is None:
                    tpl = self._text[text] = self.env.from_string(text)
                return tpl.render(**ctx)
        except jinja2.TemplateError as exc:
            raise WorkbookError(f"template expression {text!r} failed: {exc}", location=where) from None
        return text

    # ------------------------------------------------------------------ parsing
    def _parse(self, ws) -> tuple[list, int | None]:
        rows: dict[int, _Row] = {r: _Row(r, []) for r in range(1, ws.max_row + 1)}  # empty rows stay
        for row in ws.iter_rows():
            for c in row:
                if c.value is not None or c.has_style:
                    r = rows.setdefault(c.row, _Row(c.row, []))
                    r.cells.append((c.column, c.value, copy(c._style)))
        for r, dim in ws.row_dimensions.items():
            if r in rows and dim.height is not None:
                rows[r].height = dim.height
        root: list = []
        stack: list = [root]
        opened: list = []
        first_directive = None
        for rnum in sorted(rows):
            row = rows[rnum]
            texts = [(col, v) for col, v, _ in row.cells if v is not None and v != ""]
            d = _DIRECTIVE.match(texts[0][1]) if texts and isinstance(texts[0][1], str) else None
            if not d:
                stack[-1].append(row)
                continue
            if len(texts) > 1:
                raise WorkbookError("a row with a {% ... %} directive must hold nothing else",
                                    location=self._where(ws, rnum, texts[1][0]))
            first_directive = first_directive or rnum
            kind, arg = d.group(1), d.group(2).strip()
            where = self._where(ws, rnum, texts[0][0])
            if kind == "for":
                m = _FOR.match(arg)
                if not m:
                    raise WorkbookError(f"expected '{{% for NAME in EXPRESSION %}}', found {texts[0][1]!r}",
                                        location=where)
                block = _For(rnum, [t.strip() for t in m.group(1).split(",")], m.group(2))
                stack[-1].append(block)
                stack.append(block.body)
                opened.append(block)
            elif kind == "if":
                block = _If(rnum, [(arg, [])])
                stack[-1].append(block)
                stack.append(block.branches[0][1])
                opened.append(block)
            elif kind in ("elif", "else"):
                if not opened or not isinstance(opened[-1], _If):
                    raise WorkbookError(f"{{% {kind} %}} without an open {{% if %}}", location=where)
                stack.pop()
                opened[-1].branches.append((arg if kind == "elif" else None, []))
                stack.append(opened[-1].branches[-1][1])
            else:
                want = _For if kind == "endfor" else _If
                if not opened or not isinstance(opened[-1], want):
                    raise WorkbookError(f"{{% {kind} %}} does not close an open block", location=where)
                opened.pop()
                stack.pop()
        if opened:
            raise WorkbookError("block not closed (no {% endfor %} or {% endif %} row after it)",
                                location=self._where(ws, opened[-1].src))
        return root, first_directive

    # ------------------------------------------------------------------ output
    @staticmethod
    def _put(cell, v, style):
        cell._style = copy(style)
        if v is None or isinstance(v, bool):
            cell.value = v
        elif isinstance(v, Number):
            f = float(v)
            cell.value = (int(v) if isinstance(v, int) else f) if math.isfinite(f) else None
        else:
            text = ILLEGAL_CHARACTERS_RE.sub("", str(v))
            if len(text) > MAX_TEXT:
                text = text[: MAX_TEXT - 1] + "…"
            cell.value = text
            cell.data_type = "s"  # text, never a formula, whatever it starts with

    def _emit(self, ws, items, ctx, out_row) -> int:
        for item in items:
            if isinstance(item, _Row):
                for col, v, style in item.cells:
                    where = self._where(ws, item.src, col)
                    if isinstance(v, str) and v.startswith("="):
                        c = ws.cell(out_row, col)
                        c._style = copy(style)
                        c.value = v  # the template author's formula
                        continue
                    val = self.value(v, ctx, where) if isinstance(v, str) else v
                    if isinstance(val, (list, tuple)):
                        for j, x in enumerate(val):
                            self._put(ws.cell(out_row, col + j), x, style)
                    else:
                        self._put(ws.cell(out_row, col), val, style)
                if item.height is not None:
                    ws.row_dimensions[out_row].height = item.height
                out_row += 1
            elif isinstance(item, _For):
                seq = self.value("{{ " + item.expr + " }}", ctx, self._where(ws, item.src))
                if seq is None:
                    seq = []
                try:
                    seq = list(seq)
                except TypeError:
                    raise WorkbookError(f"{item.expr!r} is not a sequence to loop over",
                                        location=self._where(ws, item.src)) from None
                for i, x in enumerate(seq):
                    inner = dict(ctx)
                    if len(item.targets) == 1:
                        inner[item.targets[0]] = x
                    else:
                        for name, part in zip(item.targets, x, strict=True):
                            inner[name] = part
                    inner["loop"] = _Loop(i, len(seq))
                    out_row = self._emit(ws, item.body, inner, out_row)
            else:
                for cond, body in item.branches:
                    if cond is None or self.value("{{ " + cond + " }}", ctx, self._where(ws, item.src)):
                        out_row = self._emit(ws, body, ctx, out_row)
                        break
        return out_row

    def render_sheet(self, ws, ctx: dict) -> None:
        """Render one worksheet in place."""
        items, first = self._parse(ws)
        keep = [m for m in ws.merged_cells.ranges if first is None or m.max_row < first]
        for m in list(ws.merged_cells.ranges):
            ws.unmerge_cells(str(m))
        if ws.max_row:
            ws.delete_rows(1, ws.max_row)
        for r in list(ws.row_dimensions):
            ws.row_dimensions[r].height = None
        self._emit(ws, items, ctx, 1)
        for m in keep:
            ws.merge_cells(str(m))
        if ws.auto_filter.ref:  # a filter over the template's table grows with it
            first_cell = ws.auto_filter.ref.split(":")[0]
            ws.auto_filter.ref = f"{first_cell}:{get_column_letter(ws.max_column)}{ws.max_row}"

    def render(self, template, ctx: dict):
        """Render a template workbook (path) with ``ctx``; returns the openpyxl workbook (not saved)."""
        path = Path(template)
        if not path.exists():
            raise WorkbookError("template workbook not found", location=str(path))
        wb = load_workbook(path)
        for ws in wb.worksheets:
            self.render_sheet(ws, ctx)
        if "_charts" in wb.sheetnames:
            add_charts(wb, wb["_charts"])
        for ws in [w for w in wb.worksheets if w.title.startswith("_")]:
            wb.remove(ws)
        return wb


# ---------------------------------------------------------------------- charts
CHART_COLUMNS = ("sheet", "anchor", "type", "title", "data", "x", "y", "x_title", "y_title", "width_cm",
                 "height_cm", "colours")
CHART_TYPES = ("scatter", "line", "bar", "col", "bar_stacked", "col_stacked", "pie", "doughnut")


def header_matches(header, pattern: str) -> bool:
    """A header matches a pattern equal to it, or with ``*`` and ``?`` as wildcards (brackets are literal)."""
    h = str(header)
    if h == pattern:
        return True
    rx = "".join(".*" if ch == "*" else "." if ch == "?" else re.escape(ch) for ch in pattern)
    return re.fullmatch(rx, h) is not None


def _table(ws, x_header: str, patterns: list[str], where: str):
    """The first table whose header row has ``x_header`` and a column matching one of ``patterns``:
    (header row, {header: column}, x column, last data row, y columns)."""
    for row in ws.iter_rows(min_row=1, max_row=ws.max_row):
        for c in row:
            if c.value != x_header:
                continue
            headers = {cell.value: cell.column for cell in row if cell.value is not None}
            # the series in the order the patterns give them (the key nodes' order, as the HTML page plots them)
            ycols = list(dict.fromkeys(col for p in patterns for h, col in headers.items()
                                       if col != c.column and header_matches(h, p)))
            if not ycols:
                continue
            last = c.row
            while ws.cell(last + 1, c.column).value is not None:
                last += 1
            return c.row, c.column, last, ycols
    return None


def add_charts(wb, spec_ws) -> int:
    """Build the native charts listed in the (rendered) ``_charts`` sheet; returns how many.

    One chart per row under a header row naming :data:`CHART_COLUMNS`: the
    ``sheet`` and ``anchor`` cell where it goes, its ``type`` (one of
    :data:`CHART_TYPES`), ``title``, the ``data`` sheet, the header of the ``x``
    (or category) column, ``y`` as comma-separated header patterns (``T:*``),
    axis titles, the size [cm] and optional ``colours`` (comma-separated ``#rrggbb``, one per series in the
    order of ``y``: the HTML page's colours). A row whose ``y`` matches nothing adds no chart.
    """
    from openpyxl.chart import BarChart, DoughnutChart, LineChart, PieChart, Reference, ScatterChart, Series
    rows = list(spec_ws.iter_rows(values_only=True))
    if not rows:
        return 0
    head = [str(h).strip() if h is not None else "" for h in rows[0]]
    missing = [c for c in ("sheet", "anchor", "type", "data", "x", "y") if c not in head]
    if missing:
        raise WorkbookError(f"the _charts sheet needs the columns {', '.join(missing)} in its first row",
                            location="_charts!1")
    n = 0
    for i, raw in enumerate(rows[1:], start=2):
        spec = {h: v for h, v in zip(head, raw) if h}
        if not spec.get("type"):
            continue
        where = f"_charts!row {i}"
        kind = str(spec["type"]).strip()
        if kind not in CHART_TYPES:
            raise WorkbookError(f"unknown chart type {kind!r}: expected one of {', '.join(CHART_TYPES)}",
                                location=where)
        for key in ("sheet", "data"):
            if spec[key] not in wb.sheetnames:
                raise WorkbookError(f"no sheet named {spec[key]!r}", location=where)
        ws = wb[spec["data"]]
        patterns = [p.strip() for p in str(spec.get("y") or "").split(",") if p.strip()]
        found = _table(ws, spec["x"], patterns, where)
        if found is None or found[2] <= found[0]:  # nothing to plot (no such columns, or no rows)
            continue
        header_row, xcol, last, ycols = found
        cats = Reference(ws, min_col=xcol, min_row=header_row + 1, max_row=last)
        if kind in ("scatter", "line"):
            ch = ScatterChart()
            for col in ycols:
                s = Series(Reference(ws, min_col=col, min_row=header_row, max_row=last), cats,
                           title_from_data=True)
                s.marker.symbol = "none"
                s.smooth = False
                ch.series.append(s)
            x0, x1 = ws.cell(header_row + 1, xcol).value, ws.cell(last, xcol).value
            if isinstance(x0, Number) and isinstance(x1, Number) and x1 > x0:
                ch.x_axis.scaling.min, ch.x_axis.scaling.max = x0, x1
        elif kind in ("pie", "doughnut"):
            ch = PieChart() if kind == "pie" else DoughnutChart()
            ch.add_data(Reference(ws, min_col=ycols[0], min_row=header_row, max_row=last), titles_from_data=True)
            ch.set_categories(cats)
        else:
            ch = BarChart() if kind.startswith(("bar", "col")) else LineChart()
            ch.type = "bar" if kind.startswith("bar") else "col"
            if kind.endswith("stacked"):
                ch.grouping = "stacked"
                ch.overlap = 100
            for col in ycols:
                ch.add_data(Reference(ws, min_col=col, min_row=header_row, max_row=last), titles_from_data=True)
            ch.set_categories(cats)
        colours = [c.strip().lstrip("#") for c in str(spec.get("colours") or "").split(",") if c.strip()]
        if kind not in ("pie", "doughnut"):
            for series, colour in zip(ch.series, colours):
                if re.fullmatch(r"[0-9A-Fa-f]{6}", colour):
                    if kind in ("scatter", "line"):
                        series.graphicalProperties.line.solidFill = colour
                    else:
                        series.graphicalProperties.solidFill = colour
        if spec.get("title"):
            ch.title = str(spec["title"])
        if hasattr(ch, "x_axis") and kind not in ("pie", "doughnut"):
            ch.x_axis.title = str(spec["x_title"]) if spec.get("x_title") else None
            ch.y_axis.title = str(spec["y_title"]) if spec.get("y_title") else None
            ch.x_axis.delete = False  # openpyxl hides the axes of new charts otherwise
            ch.y_axis.delete = False
            ch.x_axis.number_format = ch.y_axis.number_format = "General"  # not the data cells' format
            if kind.startswith(("bar", "col")):
                ch.x_axis.tickLblPos = "low"  # category labels clear of bars that go negative
                ch.x_axis.tickLblSkip = 1  # every bar named (LibreOffice otherwise labels every other one)
        ch.width = float(spec.get("width_cm") or 16)
        ch.height = float(spec.get("height_cm") or 8)
        wb[spec["sheet"]].add_chart(ch, str(spec["anchor"]))
        n += 1
    return n


def render_workbook(template, ctx: dict, path=None, env: jinja2.Environment | None = None):
    """Render ``template`` (a path) with ``ctx``; save to ``path`` atomically if given; return the workbook."""
    wb = Renderer(env).render(template, ctx)
    if path is not None:
        from thermograph.report.files import atomic_save_workbook
        atomic_save_workbook(wb, path)
    return wb
