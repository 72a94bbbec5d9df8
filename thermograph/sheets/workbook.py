"""Engine workbooks <-> engine graphs (DESIGN.md, "The workbook contract").

:func:`read_workbook` checks every sheet against :data:`thermograph.sheets.schema.SHEETS`,
parses every formula safely (never eval), builds an
:class:`~thermograph.graph.EngineGraph`, validates it and reports every problem
at once, each with its sheet and cell (``Links!E7``). :func:`write_workbook`
(:mod:`thermograph.sheets.workbook_writer`, re-exported here) writes a graph back
(read -> write -> read gives the same fingerprint).
"""

from __future__ import annotations

import difflib
import math
import re
import zipfile
import zlib
from pathlib import Path

import sympy as sp

from thermograph.errors import ExpressionError, GraphError, WorkbookError
from thermograph.graph import EngineGraph
from thermograph.graph.model import FRICTION_TOTAL, STANDARD_INPUTS, valid_name
from thermograph.sheets import schema
from thermograph.sheets.formula import NameTable, name_problem, parse_formula
from thermograph.sheets.formula_syntax import NOT_SI
from thermograph.sheets.unit_checks import celsius_read_as_kelvin
from thermograph.sheets.functions import REGISTRY
from thermograph.sheets.schema import EXCEL_RESERVED as _EXCEL_RESERVED
from thermograph.sheets.schema import MAX_ROWS
from thermograph.sheets.workbook_writer import build_workbook, save_atomic, write_workbook

#: Limits checked in the zip directory before openpyxl opens the file.
MAX_UNCOMPRESSED = 200 * 2**20  # [bytes] all members together
MAX_RATIO = 200  # uncompressed / compressed size of a large member
_ITEM = re.compile(r"\b(node|link|flow|source|friction|parameter|signal|event|switch|input) '?([A-Za-z_]\w*)'?")


class _Problems:
    """Collects (location, message) pairs; raises once."""

    def __init__(self, path):
        self.path = path
        self.items: list[tuple[str, str]] = []
        self.single: ExpressionError | None = None
        #: Typed values that a cascade of problems may follow from, listed first when there are several.
        self.suspects: list[tuple[str, str]] = []

    def add(self, location: str, message: str):
        self.items.append((location, message))

    def expression(self, exc: ExpressionError):
        self.items.append((exc.location or "", exc.message))
        self.single = exc

    def raise_if_any(self):
        if not self.items:
            return
        if len(self.items) > 2 and self.suspects:
            self.items = self.suspects + self.items
            self.suspects = []
        if len(self.items) == 1:
            if self.single is not None:
                raise self.single
            loc, msg = self.items[0]
            raise WorkbookError(msg, loc)
        text = f"{len(self.items)} problems in workbook {Path(self.path).name}:\n" + "\n".join(
            f"  - {loc}: {msg}" for loc, msg in self.items)
        raise WorkbookError(text, self.items[0][0])


def check_archive(path, error=WorkbookError) -> None:
    """Refuse an .xlsx that is not a sound zip archive or that would inflate beyond the limits.

    Checked from the zip directory (:data:`MAX_UNCOMPRESSED` in all, :data:`MAX_RATIO` for a
    member over 1 MiB), then every member is inflated in 1 MiB chunks, which stops at the size
    the directory declares; nothing is held in memory. Any reader of user .xlsx files should call
    this before openpyxl (which inflates whole members).

    Parameters
    ----------
    path
        The file.
    error
        The ThermographError subclass to raise (WorkbookError; a measurement reader passes MeasurementError).
    """
    path = Path(path)
    try:
        with zipfile.ZipFile(path) as z:
            infos = z.infolist()
    except (zipfile.BadZipFile, OSError, EOFError, ValueError) as exc:
        try:
            with open(path, "rb") as f:
                ole = f.read(8) == b"\xd0\xcf\x11\xe0\xa1\xb1\x1a\xe1"
        except OSError:
            ole = False
        if ole:  # Office wraps a password-protected .xlsx (and an old .xls) in an OLE2 compound file
            raise error("a password-protected (encrypted) workbook or an old-format .xls: save it without a "
                        "password as .xlsx", str(path)) from None
        raise error(f"not a readable .xlsx workbook (a zip archive): {exc}", str(path)) from None
    total = sum(i.file_size for i in infos)
    if total > MAX_UNCOMPRESSED:
        raise error(f"the workbook unpacks to {total} bytes, more than the limit of "
                    f"{MAX_UNCOMPRESSED} (a zip bomb?)", str(path))
    for i in infos:
        if i.file_size > 2**20 and i.file_size > MAX_RATIO * max(i.compress_size, 1):
            raise error(f"member {i.filename} compresses {i.file_size // max(i.compress_size, 1)}:1, "
                        f"more than {MAX_RATIO}:1 (a zip bomb?)", str(path))
    # The directory may lie about sizes, and zipfile's read() of a whole member inflates all of its data
    # whatever the directory says. Inflating each member here in bounded chunks stops at the declared size
    # (zipfile then checks the CRC), so nothing is ever inflated beyond the limits checked above.
    try:
        with zipfile.ZipFile(path) as z:
            for i in infos:
                with z.open(i) as fh:
                    while fh.read(2**20):
                        pass
    except (zipfile.BadZipFile, OSError, EOFError, ValueError, NotImplementedError, zlib.error) as exc:
        raise error(f"not a readable .xlsx workbook: a member is damaged or is larger than the zip "
                    f"directory says ({type(exc).__name__}: {exc})", str(path)) from None


def _empty(v) -> bool:
    return v is None or (isinstance(v, str) and not v.strip())


class _Sheet:
    """One sheet's rows as {column: (value, cell reference)} after checking the header."""

    def __init__(self, ws, spec: schema.Sheet, problems: _Problems):
        self.spec = spec
        self.rows: list[dict[str, tuple[object, str]]] = []
        self.row_of: dict[str, int] = {}
        letters = {}
        merged = list(ws.merged_cells.ranges)
        for rng in merged:
            if rng.min_row <= 1:
                problems.add(f"{spec.name}!{rng.coord}", "merged header cells: the header row needs one "
                                                        "column name per cell")
                return
        if ws.max_row > MAX_ROWS:
            problems.add(f"{spec.name}", f"{ws.max_row} rows, more than the limit of {MAX_ROWS}")
            return
        rows = ws.iter_rows()
        header = next(rows, ())
        known = {c.name.lower(): c for c in spec.columns}
        for cell in header:
            if _empty(cell.value):
                continue
            key = schema.header_key(cell.value)
            if key not in known:
                problems.add(f"{spec.name}!{cell.coordinate}", f"unknown column {cell.value!r}; expected one of "
                                                              f"{', '.join(c.name for c in spec.columns)}")
            elif known[key].name in letters:
                problems.add(f"{spec.name}!{cell.coordinate}", f"column {known[key].name!r} appears twice")
            else:
                letters[known[key].name] = cell.column_letter
                written, wanted = schema.header_unit(cell.value), known[key].unit
                if written is not None and wanted and schema.same_unit(written, wanted) is False:
                    problems.add(f"{spec.name}!{cell.coordinate}",
                                 f"column {known[key].name!r} is read in {wanted}, the header says {written}: "
                                 f"convert the values and write [{wanted}] (thermograph does not convert units)")
        missing = [c.name for c in spec.columns if c.required and c.name not in letters]
        if missing:
            problems.add(f"{spec.name}!1", f"missing column(s) {', '.join(missing)} in the header row")
            return
        idx = {name: None for name in letters}
        for cell in header:
            if not _empty(cell.value) and schema.header_key(cell.value) in known:
                idx[known[schema.header_key(cell.value)].name] = cell.column - 1
        fill = self._merged_values(ws, merged, idx, problems)
        for r, row in enumerate(rows, start=2):
            values = {}
            for name, i in idx.items():
                v = fill.get((r, i + 1), row[i].value if i < len(row) else None)
                if isinstance(v, str):
                    v = v.strip()
                values[name] = (None if _empty(v) else v, f"{spec.name}!{letters[name]}{r}")
            if all(v is None for v, _ in values.values()):
                continue
            self.rows.append(values)


    def _merged_values(self, ws, merged, idx, problems) -> dict[tuple[int, int], object]:
        """What merged data cells read as: {(row, column): value}, as the sheet shows them.

        A merged range keeps its value in its first cell only, and openpyxl reads the cells it
        covers as empty. Over rows, in a column of words (text, kinds), the value is shown on
        every row and is read so ("block" as the group of six nodes; a description over several
        columns). A column Excel computes with or that names an item keeps one value per cell:
        there a merge is an error, since Excel would give the covered rows nothing.
        """
        kind_at = {i + 1: self.spec.column(name) for name, i in idx.items()}
        fill = {}
        for rng in merged:
            cols = [kind_at[c] for c in range(rng.min_col, rng.max_col + 1) if c in kind_at]
            if any(c.kind not in ("text", "enum") for c in cols):
                bad = next(c.name for c in cols if c.kind not in ("text", "enum"))
                problems.add(f"{self.spec.name}!{rng.coord}", f"merged cells over column {bad!r}: each row needs "
                                                             f"its own value there; unmerge them and fill every cell")
                continue
            if not cols:
                continue  # outside the sheet's columns: layout only
            # the value goes to the range's first sheet column on each row it covers; over columns it is
            # one text shown wide, not a value for each of them
            first = min(c for c in range(rng.min_col, rng.max_col + 1) if c in kind_at)
            value = ws.cell(rng.min_row, rng.min_col).value
            for r in range(rng.min_row, rng.max_row + 1):
                fill[(r, first)] = value
                for c in range(rng.min_col, rng.max_col + 1):
                    if c in kind_at and c != first:
                        fill[(r, c)] = None
        return fill


#: The keys of the Operating sheet (the command line's defaults and the engine's name and swept volume).
OPERATING_KEYS = ("cycle", "start", "ambient_degC", "hot_start", "engine", "displacement", "max_speed_rpm",
                  "max_torque_Nm", "structural", *schema.VEHICLE_KEYS)


class _Reader:
    def __init__(self, path: Path):
        self.path = path
        self.problems = _Problems(path)
        self.cells: dict[str, str] = {}  # "node liner_mid" -> "Nodes!A3"
        self.warnings: list[str] = []  # what reads but will not do what the cell suggests
        self.fields: dict = {}  # (name cell, column) -> (cell, text as written, expression) of item formulas

    # ---------------------------------------------------------------- cells
    def text(self, row, col) -> str:
        v, _ = row.get(col, (None, ""))
        return "" if v is None else str(v)

    def name(self, row, col, what: str, formula_name: bool = True) -> str | None:
        """A name cell; names used in formulas (parameters ...) must also not look like cells."""
        v, loc = row[col]
        if v is None:
            self.problems.add(loc, f"expected the {what}'s name, found an empty cell")
            return None
        if not isinstance(v, str):
            problem = "expected a name, found a number"
        elif formula_name:
            problem = name_problem(v) or (f"{v} is reserved by Excel (row/column reference), it cannot "
                                          "be a defined name" if v.lower() in _EXCEL_RESERVED else None)
        else:  # nodes and terms: T_<node> is what formulas use
            problem = None if valid_name(v) else \
                "names are ASCII letters, digits and underscores, starting with a letter or '_'"
        if problem:
            self.problems.add(loc, f"{v!r} is not a valid name: {problem}")
            return None
        return v

    def number(self, row, col) -> float | None:
        v, loc = row.get(col, (None, ""))
        if v is None:
            return None
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            try:
                return float(str(v))
            except ValueError:
                self.problems.add(loc, f"expected a number (units belong in the header), found {v!r}")
                return None
        return float(v)

    def formula(self, row, col, required=False, positive=False):
        v, loc = row.get(col, (None, ""))
        if v is None:
            if required:
                self.problems.add(loc, "expected a number or a formula, found an empty cell")
            return None
        e = self.parse(v, loc, positive)
        if e is not None and "name" in row:  # a graph problem with this field names this cell and its text
            self.fields[(row["name"][1], col)] = (loc, v, e)
        return e

    def parse(self, v, loc, positive=False):
        try:
            e = parse_formula(v, names=self.names, functions=REGISTRY, location=loc)
        except ExpressionError as exc:
            self.problems.expression(exc)
            return None
        if positive:
            val = self._value(e)
            if val is not None and val <= 0:
                self.problems.add(loc, f"expected a positive value, found {val:g}")
        return e

    def _value(self, e) -> float | None:
        """The number of a parsed expression (sympy, never text) over numbers and parameters, or None."""
        try:
            val = e.xreplace(self.param_symbols_values)
            return float(val) if val.is_Number else None
        except (TypeError, ValueError):
            return None

    def enum(self, row, col, values, required=False) -> str | None:
        v, loc = row.get(col, (None, ""))
        if v is None:
            if required:
                self.problems.add(loc, f"expected one of {', '.join(values)}, found an empty cell")
            return None
        s = str(int(v)) if isinstance(v, (int, float)) and float(v).is_integer() else str(v)
        if s not in values:
            same = [x for x in values if x.lower() == s.strip().lower()]  # "Solid", "solid ": as a name would be
            if same:
                return same[0]
            self.problems.add(loc, f"expected one of {', '.join(values)}, found {v!r}")
            return None
        return s

    def node(self, row, col, required=True) -> str | None:
        v, loc = row.get(col, (None, ""))
        if v is None:
            if required:
                self.problems.add(loc, "expected the name of a node, found an empty cell")
            return None
        if str(v) not in self.node_names:
            import difflib
            close = difflib.get_close_matches(str(v), list(self.node_names), n=3)
            self.problems.add(loc, f"unknown node {v!r}" + (f" (did you mean {', '.join(close)}?)" if close else ""))
            return None
        return str(v)

    def shares(self, row, col, required=True) -> dict | None:
        v, loc = row.get(col, (None, ""))
        if v is None:
            if required:
                self.problems.add(loc, "expected a node or 'node: fraction; node: fraction', found an empty cell")
            return None if required else {}
        out = {}
        parts = [p for p in str(v).split(";") if p.strip()]
        for part in parts:
            node, _, frac = part.partition(":")
            node = node.strip()
            if node not in self.node_names:
                close = difflib.get_close_matches(node, sorted(self.node_names), n=2, cutoff=0.6)
                self.problems.add(loc, f"unknown node {node!r} in {v!r}: every name before a ':' must be a row of "
                                       f"Nodes" + (f" (did you mean {' or '.join(close)}?)" if close else ""))
                return None
            if node in out:
                self.problems.add(loc, f"node {node!r} appears twice in {v!r}")
                return None
            if not frac.strip():
                if len(parts) > 1:
                    self.problems.add(loc, f"node {node!r} has no fraction in {v!r}")
                    return None
                out[node] = sp.Integer(1)
                continue
            e = self.parse(frac.strip(), loc)
            if e is None:
                return None
            out[node] = e
        vals = [self._value(e) for e in out.values()]
        if out and all(x is not None for x in vals) and abs(sum(vals) - 1) > 1e-9:
            self.problems.add(loc, f"fractions sum to {sum(vals):.6g}, expected 1")
        return out

    # ---------------------------------------------------------------- workbook
    def read(self) -> EngineGraph:
        import openpyxl
        check_archive(self.path)
        try:
            wb = openpyxl.load_workbook(self.path, read_only=False, data_only=False, keep_links=False)
        except Exception as exc:  # openpyxl raises many types for a damaged file
            raise WorkbookError(f"the workbook cannot be opened: {type(exc).__name__}: {exc}",
                                str(self.path)) from None
        try:
            return self._read(wb)
        finally:
            wb.close()

    def _read(self, wb) -> EngineGraph:
        P = self.problems
        sheets: dict[str, _Sheet] = {}
        known = [spec.name for spec in schema.SHEETS] + list(schema.IGNORED)
        for name in wb.sheetnames:  # a renamed or misspelt sheet would be skipped with its rows
            if name in known:
                continue
            close = [k for k in known if k.lower() == name.strip().lower()] or \
                difflib.get_close_matches(name, known, n=1, cutoff=0.75)
            if close and close[0] not in wb.sheetnames:
                P.add(name, f"sheet {name!r} is not read: did you mean {close[0]!r}? (sheet names are exact; "
                            f"other sheets of your own are kept but ignored)")
        for spec in schema.SHEETS:
            if spec.name not in wb.sheetnames:
                if spec.required:
                    P.add(spec.name, f"missing sheet {spec.name!r} (the workbook has {', '.join(wb.sheetnames)})")
                continue
            sheets[spec.name] = _Sheet(wb[spec.name], spec, P)
        P.raise_if_any()

        def rows(name):
            return sheets[name].rows if name in sheets else []

        # names first, so formulas may use what is declared further down
        seen: dict[str, str] = {}

        def declare(row, col, what, label):
            n = self.name(row, col, what)
            if n is None:
                return None
            if n.lower() in seen:
                P.add(row[col][1], f"duplicate name {n!r} (also {seen[n.lower()]}; names are "
                                   "case-insensitive, as Excel's defined names)")
                return None
            seen[n.lower()] = row[col][1]
            self.cells[f"{label} {n}"] = row[col][1]
            return n

        op, key_cells = {}, {}
        for row in rows("Operating"):
            k = self.name(row, "key", "key")
            if k is not None:
                op[k] = row["value"][0]
                self.cells[f"operating {k}"] = row["value"][1]
                key_cells[k] = row["key"][1]
        self._check_operating(op)
        for k in op:
            if k not in OPERATING_KEYS:
                close = difflib.get_close_matches(k, OPERATING_KEYS, n=1, cutoff=0.6) or \
                    [c for c in OPERATING_KEYS if c.lower() == k.lower()]
                P.add(key_cells[k],
                      f"unknown Operating key {k!r}" + (f"; did you mean {close[0]!r}?" if close else
                                                        f"; the keys are {', '.join(OPERATING_KEYS)}"))
        params, oil_params, oil_name = [], [], None
        for row in rows("Parameters"):
            n = declare(row, "name", "parameter", "parameter")
            if n:
                params.append((n, row))
        for row in rows("Oil"):
            if str(row["key"][0]).lower() == "name":
                oil_name = self.text(row, "value")
                continue
            n = declare(row, "key", "parameter", "parameter")
            if n:
                params.append((n, row))
                oil_params.append(n)
        inputs = []
        for row in rows("Inputs"):
            n = declare(row, "name", "input", "input")
            if n:
                inputs.append((n, row))
        switches, events = [], []
        for row in rows("Events"):
            kind = self.enum(row, "type", schema.EVENT_TYPES, required=True)
            n = declare(row, "name", kind or "event", kind or "event")
            if n and kind == "switch":
                switches.append((n, row))
            elif n and kind == "event":
                events.append((n, row))
        signals = []
        for row in rows("Signals"):
            n = declare(row, "name", "signal", "signal")
            if n:
                signals.append((n, row))
        nodes = []
        for row in rows("Nodes"):
            n = self.name(row, "name", "node", formula_name=False)
            if n is None:
                continue
            if f"node {n}" in self.cells:
                P.add(row["name"][1], f"duplicate node name {n!r} (also {self.cells['node ' + n]})")
                continue
            twin = next((m for m, _ in nodes if m.lower() == n.lower()), None)
            if twin is not None:  # T_Block and T_block would be one name in a formula (Excel names ignore case)
                P.add(row["name"][1], f"node names {n!r} and {twin!r} ({self.cells['node ' + twin]}) differ only in "
                                      f"case; formulas do not tell T_{n} from T_{twin}: rename one")
                continue
            self.cells[f"node {n}"] = row["name"][1]
            nodes.append((n, row))
        self.node_names = {n for n, _ in nodes}
        term_names: dict[str, str] = {}
        for sheet, label in (("Links", "link"), ("Flows", "flow"), ("Sources", "source"), ("Friction", "friction")):
            for row in rows(sheet):
                n = self.name(row, "name", label, formula_name=False)
                if n and n in term_names:
                    P.add(row["name"][1], f"duplicate name {n!r} (also {term_names[n]})")
                elif n:
                    term_names[n] = row["name"][1]
                    self.cells[f"{label} {n}"] = row["name"][1]

        sym = {}
        for n in [*(p for p, _ in params), *(i for i, _ in inputs), *(s for s, _ in switches),
                  *(s for s, _ in signals), *STANDARD_INPUTS, "t", FRICTION_TOTAL]:
            sym.setdefault(n, sp.Symbol(n, real=True))
        for n in self.node_names:
            sym.setdefault(f"T_{n}", sp.Symbol(f"T_{n}", real=True))
        self.names = NameTable(sym)
        self.param_symbols_values = {}

        g = EngineGraph(str(op.get("engine") or Path(self.path).stem))
        for n, row in params:
            col = "value"
            e = self.formula(row, col, required=True)
            unit = self.text(row, "unit")
            si = NOT_SI.get(unit.strip().replace(" ", "").lower()) if unit else None
            if si is not None:  # the value would be taken as SI: 87.5 "mm" as a bore of 87.5 m
                how = "degC + 273.15" if si[0] == "K" else f"x {si[1]:g}"
                P.add(row["unit"][1], f"unit {unit!r}: thermograph takes every value as written, in SI units; "
                                      f"write the value in {si[0]} ({how}) and the unit {si[0]}")
                continue
            if e is not None:
                unit_col = "unit"
                g.parameter(n, e, self.text(row, unit_col), self.text(row, "description"),
                            self.text(row, "origin"))
        if P.items:
            P.raise_if_any()
        try:
            from thermograph.graph.parameters import resolve
            self.param_symbols_values = {sp.Symbol(k, real=True): sp.Float(v)
                                         for k, v in resolve(g.parameters).items()}
        except GraphError as exc:
            loc = self._locate(exc.location or "", exc.message)
            raise WorkbookError(exc.message, loc) from None
        self._check_structural(op, g, {n: row for n, row in params})
        for n, row in params:
            hint = _implausible_base(n, g)
            if hint:
                P.suspects.append((row["value"][1], hint))

        materials, mat_rows = {}, {}
        for row in rows("Materials"):
            n = self.name(row, "name", "material", formula_name=False)
            if n is None:
                continue
            if n in materials:
                P.add(row["name"][1], f"duplicate material {n!r}")
                continue
            materials[n] = {c: self.formula(row, c, positive=True) for c in ("density", "cp", "k")}
            mat_rows[n] = {c: row[c][0] for c in ("density", "cp", "k", "description") if c in row}

        for n, row in inputs:
            g.input(n, self.text(row, "unit"), self.text(row, "description"), self.number(row, "nominal"))
        for n, row in switches:
            g.switch(n, self.number(row, "initial") or 0.0, self.text(row, "description"))
        for n, row in events:
            cond = self.formula(row, "condition", required=True)
            assign = self._assign(row, {s for s, _ in switches})
            d = self.enum(row, "direction", schema.DIRECTIONS) or "0"
            if cond is not None and assign is not None:
                g.event(n, cond, assign, int(d))

        node_material = {}
        for n, row in nodes:
            kind = self.enum(row, "kind", schema.BY_NAME["Nodes"].column("kind").values, required=True)
            mat_name = self.text(row, "material")
            mat = {}
            if mat_name:
                if mat_name not in materials:
                    P.add(row["material"][1], f"unknown material {mat_name!r}; expected a row of Materials "
                                              f"({', '.join(materials) or 'none'})")
                else:
                    mat = materials[mat_name]
                    node_material[n] = mat
            cp = self.formula(row, "cp", positive=True)
            cp = cp if cp is not None else mat.get("cp")
            group, desc = self.text(row, "group"), self.text(row, "description")
            if kind in ("solid", "fluid"):
                cap = self.formula(row, "capacity", positive=True)
                mass = self.formula(row, "mass", positive=True)
                vol = self.formula(row, "volume", positive=True)
                given = [c for c, v in (("capacity", cap), ("mass", mass), ("volume", vol)) if v is not None]
                if len(given) > 1:  # one of them would be silently ignored: editing it would change nothing
                    P.add(row[given[1]][1], f"node {n} has a {' and a '.join(given)}: give one (the capacity "
                                            f"[J/K], or the mass [kg] or the volume [m^3] with a cp or material)")
                    continue
                if cap is None and mass is not None and cp is not None:
                    cap = mass * cp
                elif cap is None and vol is not None and cp is not None and mat.get("density") is not None:
                    cap = vol * mat["density"] * cp
                if cap is None:
                    P.add(row["name"][1], f"{kind} node {n} needs a capacity [J/K], or a mass [kg] and a cp, "
                                          "or a volume [m^3] and a material with density and cp")
                    continue
                if kind == "solid":
                    g.solid(n, cap, group, desc)
                elif cp is None:
                    P.add(row["name"][1], f"fluid node {n} needs a cp [J/(kg K)] (cp cell or material)")
                else:
                    g.fluid(n, cap, cp, group, desc)
            elif kind in ("stream", "film"):
                given = [c for c in ("capacity", "mass", "volume") if c in row and not _empty(row[c][0])]
                if given:  # quasi-steady: a value there would change nothing when edited
                    self.warnings.append(f"{row[given[0]][1]}: a {kind} node holds no heat (its balance is "
                                         f"quasi-steady), so node {n}'s {given[0]} is not used; make it a fluid "
                                         f"node to give it a heat capacity")
                if cp is None:
                    P.add(row["name"][1], f"{kind} node {n} needs a cp [J/(kg K)] (cp cell or material)")
                    continue
                if kind == "stream":
                    ft = self.enum(row, "film_temperature", schema.FILM_TEMPERATURES) or "outlet"
                    g.stream(n, cp, ft, group, desc)
                else:
                    g.film(n, cp, group, desc)
            elif kind == "boundary":
                T = self.formula(row, "temperature", required=True, positive=True)
                if T is not None:
                    g.boundary(n, T, group, desc)
            init = self.formula(row, "initial", positive=True)
            if init is not None:
                g.set_initial(n, init)
        if node_material or mat_rows:
            g.metadata["materials"] = mat_rows
            g.metadata["node_materials"] = {n: self.text(r, "material") for n, r in nodes if self.text(r, "material")}

        link_cols = ("area", "dx", "dx_a", "dx_b", "k_a", "k_b", "h", "R", "Q", "effectiveness",
                     "mdot_a", "mdot_b", "cp_b")
        positive = {"area", "dx", "dx_a", "dx_b", "k_a", "k_b", "R"}
        for row in rows("Links"):
            n = row["name"][0]
            kind = self.enum(row, "kind", schema.BY_NAME["Links"].column("kind").values, required=True)
            a, b = self.node(row, "a"), self.node(row, "b")
            vals = {c: self.formula(row, c, positive=c in positive) for c in link_cols if c in row}
            if kind == "conduction":
                for side, end in (("k_a", a), ("k_b", b)):
                    if vals.get(side) is None and end in node_material:
                        vals[side] = node_material[end].get("k")
                if vals.get("k_b") is None:
                    vals["k_b"] = vals.get("k_a")
            if None in (kind, a, b) or not isinstance(n, str) or not valid_name(n):
                continue
            vals = {k: v for k, v in vals.items() if v is not None}
            g._link(n, kind, a, b, self.text(row, "group"), self.text(row, "description"), **vals)
        for row in rows("Flows"):
            a, b = self.node(row, "from"), self.node(row, "to")
            m = self.formula(row, "mdot", required=True)
            if None not in (a, b, m) and valid_name(str(row["name"][0])):
                g.flow(row["name"][0], a, b, m, self.text(row, "description"))
        for row in rows("Sources"):
            pw = self.formula(row, "power", required=True)
            to = self.shares(row, "to")
            if pw is not None and to is not None and valid_name(str(row["name"][0])):
                g.source(row["name"][0], pw, to, self.text(row, "group"), self.text(row, "description"))
        for row in rows("Friction"):
            grp = self.enum(row, "group", schema.BY_NAME["Friction"].column("group").values, required=True)
            fm = self.formula(row, "fmep", required=True)
            to = self.shares(row, "heat_to", required=False)
            vn = self.node(row, "viscosity_node", required=False)
            if None not in (grp, fm, to) and valid_name(str(row["name"][0])):
                g.friction(row["name"][0], fm, grp, to, vn, self.text(row, "regime"),
                           self.text(row, "description"))
        for n, row in signals:
            e = self.formula(row, "expression", required=True)
            if e is not None:
                g.signal(n, e, self.text(row, "unit"))

        # standard inputs used by a formula are declared automatically
        used = set()
        for _, e in g.expressions():
            used |= {s.name for s in e.free_symbols}
        if g.frictions:
            used.add("N")  # friction power fmep V_d N / 120
        for n in STANDARD_INPUTS:
            if n in used and n not in g.inputs:
                g.input(n)

        disp = op.get("displacement")
        if disp is not None:
            if str(disp) not in g.parameters:
                P.add(self._op_cell(sheets, "displacement"),
                      f"displacement must name a parameter (the swept volume [m^3]), found {disp!r}")
            else:
                g.displacement = str(disp)
        elif g.frictions:
            P.add("Operating", "friction terms need the swept volume: add a row 'displacement | <parameter name>'")
        g.metadata["operating"] = {k: v for k, v in op.items()}
        if oil_params or oil_name is not None:
            g.metadata["oil_parameters"] = oil_params
            g.metadata["oil"] = oil_name
        P.raise_if_any()
        try:
            g.validate()
        except GraphError as exc:
            for problem in exc.problems:
                P.add(*self._field(self._locate("", problem), problem))
            P.raise_if_any()
        g.metadata["cells"] = dict(self.cells)
        g.metadata["warnings"] = self.warnings + _switching_on_temperature(g, self.cells) + \
            celsius_read_as_kelvin(g, self.cells) + _defined_name_problems(wb, params)
        return g

    def _check_operating(self, op: dict):
        """The Operating values the command line uses: start, ambient_degC, hot_start (cycle names are the
        engine layer's; the command line names this sheet's cell when one is unknown)."""
        def number(v) -> bool:
            if isinstance(v, bool):
                return False
            try:
                return math.isfinite(float(v))
            except (TypeError, ValueError):
                return False
        where = lambda k: self.cells[f"operating {k}"]  # noqa: E731
        if "ambient_degC" in op and not number(op["ambient_degC"]):
            self.problems.add(where("ambient_degC"), f"expected the ambient temperature in degC (a number), "
                                                     f"found {op['ambient_degC']!r}")
        if "start" in op and str(op["start"]) not in ("cold", "hot") and not number(op["start"]):
            self.problems.add(where("start"), f"expected cold, hot or a start temperature in degC, "
                                              f"found {op['start']!r}")
        for key, what in (("max_speed_rpm", "the highest engine speed in rev/min"),
                          ("max_torque_Nm", "the full-load brake torque in N m")):
            if key in op and not (number(op[key]) and float(op[key]) > 0):
                self.problems.add(where(key), f"expected {what} (a number > 0), found {op[key]!r}")
        for key in schema.VEHICLE_KEYS:
            if key in op:
                try:
                    schema.vehicle_value(key, op[key])
                except ValueError as exc:
                    self.problems.add(where(key), str(exc))
        if "hot_start" in op:
            parts = str(op["hot_start"]).split(":")
            if len(parts) != 3 or parts[0] != "fixed" or not all(number(x) for x in parts[1:]):
                self.problems.add(where("hot_start"), f"expected the hot-start point as fixed:RPM:NM (e.g. "
                                                      f"fixed:2000:30), found {op['hot_start']!r}")

    def _check_structural(self, op: dict, g: EngineGraph, rows: dict):
        """Operating ``structural``: parameters the rows were generated for (``NUM_CYL=4; NUM_BEARINGS=5``)."""
        if "structural" not in op:
            return
        where = self.cells["operating structural"]
        for item in str(op["structural"]).split(";"):
            name, sep, text = item.partition("=")
            name = name.strip()
            try:
                want = float(text)
            except ValueError:
                want = None
            if not sep or want is None or name not in g.parameters:
                self.problems.add(where, f"expected NAME=VALUE; ... naming parameters (e.g. NUM_CYL=4; "
                                         f"NUM_BEARINGS=5), found {item.strip()!r}")
                continue
            have = float(self.param_symbols_values[sp.Symbol(name, real=True)])
            if have != want:
                self.problems.add(rows[name]["value"][1] if name in rows else where,
                                  f"{name} = {have:g}, but the rows of this workbook were generated for {name} = "
                                  f"{want:g} ({where}: one set of elements per cylinder or bearing); generate the "
                                  f"engine again with it (thermograph generate PATH --cylinders multi --set "
                                  f"{name}={have:g} ...)")
        self.problems.raise_if_any()

    def _op_cell(self, sheets, key):
        for row in sheets["Operating"].rows:
            if row["key"][0] == key:
                return row["value"][1]
        return "Operating"

    #: Words of a graph problem that name a column other than by its header (``node x: heat capacity [J/K]``).
    _FIELD_WORDS = {"specific heat": "cp", "heat capacity": "capacity", "start temperature": "initial"}

    def _field(self, cell: str, problem: str) -> tuple[str, str]:
        """A graph problem about one formula of a row: the formula's own cell, and its text as written instead of
        sympy's rendering (``5*LN(T_sump-298.15)``, not ``5*log(T_sump - 5963/20)``)."""
        m = _ITEM.search(problem)
        if m is None:
            return cell, problem
        rest = problem[m.end():].lstrip(":, ")
        head = re.split(r"\s*(?:=|:| must| does| uses| lies)", rest, maxsplit=1)[0]
        words = re.sub(r"\[.*?\]", "", head).strip().lower()
        column = self._FIELD_WORDS.get(words, words)
        hit = self.fields.get((cell, column))
        if hit is None:
            return cell, problem
        loc, text, expr = hit
        written = str(text).strip().lstrip("=") if isinstance(text, str) else f"{text!r}"
        return loc, problem.replace(f"= {expr} ", f"= {written} ").replace(f"({expr})", f"({written})")

    def _locate(self, location: str, message: str) -> str:
        """The cell of the item a graph problem names (``link x`` -> ``Links!A5``)."""
        for text in (location, message):
            for m in _ITEM.finditer(text or ""):
                cell = self.cells.get(f"{m.group(1)} {m.group(2)}")
                if cell:
                    return cell
        return Path(self.path).name

    def _assign(self, row, switches) -> dict | None:
        v, loc = row.get("assign", (None, ""))
        if v is None:
            self.problems.add(loc, "expected 'switch: value; switch: value', found an empty cell")
            return None
        out = {}
        for part in str(v).split(";"):
            if not part.strip():
                continue
            name, _, val = part.partition(":")
            name = name.strip()
            if name not in switches:
                self.problems.add(loc, f"unknown switch {name!r} in {v!r}; declare it as a row of type switch")
                return None
            try:
                out[name] = float(val)
            except ValueError:
                self.problems.add(loc, f"expected a number after '{name}:', found {val.strip()!r}")
                return None
        return out


#: Typed SI values at or beyond these are no engine's (a length of 71.9 m is a bore in mm): unit -> (limit, slip).
_IMPLAUSIBLE_SI = {"m": (3.0, 1e-3, "mm"), "m^2": (10.0, 1e-6, "mm^2"), "m^3": (0.1, 1e-6, "cm^3")}


def _implausible_base(name: str, g: EngineGraph) -> str | None:
    """A sentence for a number typed in a Parameters row that no engine has in its unit, else None."""
    p = g.parameters.get(name)
    rule = _IMPLAUSIBLE_SI.get((p.unit or "").strip()) if p is not None else None
    if rule is None or not p.value.is_Number or float(p.value) < rule[0]:
        return None
    v, (limit, factor, slip) = float(p.value), rule
    return (f"{name} = {v:g} {p.unit}: no engine has {limit:g} {p.unit} or more here; {v * factor:g} {p.unit} for "
            f"{v:g} {slip}? The problems below may follow from it")


def _switching_on_temperature(g: EngineGraph, cells: dict) -> list[str]:
    """Expressions that jump where a temperature crosses a value (an IF on T_coolant).

    A jump in a derivative makes an implicit stepper shrink its steps at every crossing and chatter
    about it (a thermostat as IF(T_coolant > T_open, UA, 2): 21000 steps for the aNEDC's 735)."""
    temps = {n.T for n in g.nodes.values()}
    out = []
    for label, expr in g.expressions():
        if not isinstance(expr, sp.Basic) or not expr.has(sp.Piecewise):
            continue
        conds = set().union(*(c.free_symbols for p in expr.atoms(sp.Piecewise) for _, c in p.args))
        hot = sorted(s.name for s in conds & temps)
        if hot:
            item = label.split(",")[0]
            out.append(f"{cells.get(item, item)}: {label} switches with IF() on {', '.join(hot)}: the solver shrinks "
                       f"its steps at each crossing and may chatter; a ramp (MIN/MAX over a few K) or an Events row "
                       f"and a switch change it smoothly or once")
    return out


def _defined_name_problems(wb, params) -> list[str]:
    """Parameter rows whose Excel defined name is missing or refers to another cell.

    thermograph reads a parameter from its row; Excel evaluates a formula's name through the workbook's defined
    names. A row typed in Excel without adding its name gives #NAME? there, and rows sorted or moved after the
    names were made leave each name on another row's value: Excel then shows other numbers than thermograph
    computes, silently. Returns one warning per such row, naming its cells."""
    names = {k.lower(): dn for k, dn in wb.defined_names.items()}
    out, unnamed, moved = [], [], []
    for n, row in params:
        cell = row["value"][1]  # "Parameters!B7"
        sheet, ref = cell.split("!")
        dn = names.get(n.lower())
        if dn is None:
            unnamed.append((n, cell, sheet, ref))
            continue
        try:
            dest = [(ws, r.replace("$", "")) for ws, r in dn.destinations]
        except Exception:  # a name that is a formula or a constant, not a cell
            dest = []
        if dest != [(sheet, ref)]:
            where = ", ".join(f"{ws}!{r}" for ws, r in dest) or repr(dn.attr_text)
            moved.append((cell, n, where))
            out.append(f"{cell}: the defined name {n} refers to {where}, not to this row's value: Excel computes the "
                       f"formulas that use {n} from there and thermograph from this row (rows sorted or moved after "
                       f"the names were made?); point the name at {cell} in Excel's Name Manager")
    if len(moved) > 3:  # one row moved shifts every name below it: one line, the first rows and the remedy
        (cell, n, where), rest = moved[0], ", ".join(m[1] for m in moved[1:4])
        out = [f"{cell}: {len(moved)} defined names refer to other cells than their rows' values ({n} refers to "
               f"{where}; also {rest} ...): Excel computes the formulas that use them from there and thermograph from "
               f"the rows (rows sorted or moved after the names were made?); delete those names, select the name "
               f"and value columns and use Formulas > Create from Selection > Left column"]
    if len(unnamed) > 3:  # a workbook made without names: one line, and the way to make them all at once
        first = ", ".join(u[0] for u in unnamed[:5]) + (" ..." if len(unnamed) > 5 else "")
        out.insert(0, f"{unnamed[0][1]}: {len(unnamed)} parameter rows have no defined name ({first}): Excel gives "
                      f"#NAME? in formulas that use them; select the name and value columns and use Formulas > "
                      f"Create from Selection > Left column")
    else:
        for n, cell, sheet, ref in unnamed:
            absolute = "$" + re.sub(r"(\d+)", r"$\1", ref)  # B7 -> $B$7
            out.append(f"{cell}: parameter {n} has no defined name: Excel gives #NAME? in formulas that use it; add "
                       f"it in Excel's Name Manager ({n} = '{sheet}'!{absolute})")
    return out


def read_workbook(path) -> EngineGraph:
    """Read an engine workbook into a validated engine graph.

    Parameters
    ----------
    path
        The ``.xlsx`` file. Its zip directory is checked first (sizes, ratios); openpyxl then
        loads it into memory (not ``read_only`` mode, which has no merged-cell information) and
        it is never saved, so the file is not modified.

    Returns
    -------
    EngineGraph
        With ``metadata["operating"]`` (Operating sheet), ``metadata["cells"]``
        (item -> defining cell) and, if present, materials and oil records.

    Raises
    ------
    WorkbookError
        Listing every problem found, each with its sheet and cell.
    ExpressionError
        If the only problem is one formula (the message points at the character).
    """
    path = Path(path)
    if not path.is_file():
        raise WorkbookError("no such workbook", str(path))
    return _Reader(path).read()


__all__ = ["read_workbook", "check_archive", "write_workbook", "build_workbook", "save_atomic", "OPERATING_KEYS",
           "MAX_ROWS", "MAX_UNCOMPRESSED", "MAX_RATIO"]  # the writer's names re-exported: one import for both ways
