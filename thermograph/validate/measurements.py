"""Measurement files: test-bed signals in thermograph's names, irregularly sampled, with gaps.

A measurement file is a CSV (or the first sheet of an ``.xlsx``) with ``#`` comment
lines first, one header row, then one row per sample. Its columns are thermograph
signal names in the units of ``timeseries.csv`` (``T:<node>`` in degC, ``FMEP:<term or
group>`` in kPa, ``fuel`` in g/s, ``N`` in rev/min, ``torque`` in N m, ``T_amb`` in
degC), any subset of them, sampled at any times (strictly increasing) with empty or
``NaN`` cells where a channel has no value. Outside names that test beds commonly use
are mapped to thermograph's names by :data:`VARIABLE_MAP` (like pvlib's ``iotools``),
and a unit in the header (``T_oil_sump [K]``, ``FMEP (bar)``, ``fuel_kg_h``) is
converted. Comment lines ``# cycle: anedc``, ``# start: cold|hot|DEGC``,
``# ambient_degC: 25`` and ``# phases: LABEL START END; ...`` say how the test was run
when the file does not carry the inputs itself.

Test-bed exports are read as they come: semicolon-separated with decimal commas
(a German or French Excel), tab-separated, Windows-1252 text, a second header row
of units, clock times (``09:12:05``, counted from the first row), ``time_ms``.
What no engine signal reads is refused with its line and column (missing-value
codes such as -999, temperatures outside 150-1500 K, negative fuel flow or speed,
times before 0 s, a logger restart, milliseconds under a seconds header, kelvin
under no unit), and what is only doubtful becomes a note (``Measurements.notes``:
a temperature held exactly for 5 minutes, speed noise at standstill read as 0, a
hot test cell that may be degF, a speed that may be rad/s, dropped columns).

Inside, every value is in the unit of the model's observable of the same name:
temperatures ``T:*`` and ``T_amb`` in K, other signals as the engine declares them.
"""

from __future__ import annotations

import csv
import difflib
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from thermograph.engine.cycles import split_header_unit, time_factor
from thermograph.errors import MeasurementError
from thermograph.graph.validation import T_MAX, T_MIN
from thermograph.files import atomic_write_text
from thermograph.sheets.workbook import check_archive

KELVIN = 273.15
TIME_NAMES = ("time_s", "time", "t", "t_s", "time_sec", "seconds")
#: Time columns named with their unit, and that unit.
TIME_WITH_UNIT = {"time_ms": "ms", "t_ms": "ms", "time_min": "min", "time_h": "h"}
INPUT_NAMES = ("N", "torque", "T_amb")

#: Outside (test-bed) names -> canonical thermograph names; keys are compared in lower case.
VARIABLE_MAP = {
    "speed_rpm": "N", "rpm": "N", "engine_speed": "N", "engine_speed_rpm": "N", "n_rpm": "N", "n": "N",
    "torque_nm": "torque", "brake_torque": "torque", "brake_torque_nm": "torque", "torque": "torque",
    "t_amb": "T_amb", "ambient": "T_amb", "ambient_temp": "T_amb", "t_ambient": "T_amb", "cell_temp": "T_amb",
    "coolant": "T:coolant", "coolant_temp": "T:coolant", "t_coolant": "T:coolant", "coolant_out": "T:coolant",
    "t_coolant_out": "T:coolant", "ect": "T:coolant",
    "sump": "T:sump", "oil_sump": "T:sump", "t_oil_sump": "T:sump", "sump_oil": "T:sump", "t_sump": "T:sump",
    "oil_sump_temp": "T:sump", "t_oil": "T:sump",
    "gallery": "T:main_gallery", "main_gallery": "T:main_gallery", "t_gallery": "T:main_gallery",
    "t_oil_gallery": "T:main_gallery", "oil_gallery": "T:main_gallery",
    "liner": "T:liner_mid", "liner_mid": "T:liner_mid", "t_liner": "T:liner_mid", "t_liner_mid": "T:liner_mid",
    "fmep": "FMEP:total", "fmep_total": "FMEP:total", "friction_mep": "FMEP:total",
    "fuel": "fuel", "fuel_flow": "fuel", "fuel_g_s": "fuel", "fuel_rate": "fuel", "mdot_fuel": "fuel",
    "exhaust_temp": "T_exhaust", "t_exh": "T_exhaust", "t_exhaust": "T_exhaust",
    "speed": "N", "oil_gallery_temp": "T:main_gallery",
}
#: Where a canonical name has engine-specific spellings, the alternatives tried in order.
ALTERNATIVES = {"T:main_gallery": ("T:main_gallery", "T:gallery"), "T:sump": ("T:sump", "T:oil_sump"),
                "T:liner_mid": ("T:liner_mid", "T:liner")}

# unit -> (kind, factor, offset): internal = value * factor + offset
_UNITS = {
    "degc": ("temperature", 1.0, KELVIN), "c": ("temperature", 1.0, KELVIN), "k": ("temperature", 1.0, 0.0),
    "celsius": ("temperature", 1.0, KELVIN), "\u2103": ("temperature", 1.0, KELVIN),
    "degf": ("temperature", 5.0 / 9.0, KELVIN - 160.0 / 9.0), "f": ("temperature", 5.0 / 9.0, KELVIN - 160.0 / 9.0),
    "kpa": ("pressure", 1.0, 0.0), "bar": ("pressure", 100.0, 0.0), "pa": ("pressure", 1e-3, 0.0),
    "mpa": ("pressure", 1e3, 0.0),
    "g/s": ("massflow", 1.0, 0.0), "gps": ("massflow", 1.0, 0.0), "g_s": ("massflow", 1.0, 0.0),
    "kg/h": ("massflow", 1000.0 / 3600.0, 0.0), "kg_h": ("massflow", 1000.0 / 3600.0, 0.0),
    "kgh": ("massflow", 1000.0 / 3600.0, 0.0), "kg/s": ("massflow", 1000.0, 0.0), "mg/s": ("massflow", 1e-3, 0.0),
    "rpm": ("speed", 1.0, 0.0), "rev/min": ("speed", 1.0, 0.0), "1/min": ("speed", 1.0, 0.0),
    "min-1": ("speed", 1.0, 0.0), "min^-1": ("speed", 1.0, 0.0), "rad/s": ("speed", 60.0 / (2.0 * math.pi), 0.0),
    "nm": ("torque", 1.0, 0.0),
    "n m": ("torque", 1.0, 0.0), "n.m": ("torque", 1.0, 0.0), "s": ("time", 1.0, 0.0),
}
#: Volume flows a volumetric fuel meter logs, in l/s per unit; read as g/s through the fuel's density.
_VOLUME_FLOW = {"l/h": 1.0 / 3600.0, "l_h": 1.0 / 3600.0, "lph": 1.0 / 3600.0, "l/min": 1.0 / 60.0,
                "ml/min": 1e-3 / 60.0, "ml/s": 1e-3, "cm3/min": 1e-3 / 60.0, "cc/min": 1e-3 / 60.0}
#: The densities a fuel can have [kg/l]: LPG about 0.51 to heavy diesel 0.86 at 15 degC (EN 228, EN 590).
FUEL_DENSITY_RANGE = (0.45, 1.0)
_SUFFIX_UNITS = {"_degc": "degC", "_k": "K", "_kpa": "kPa", "_bar": "bar", "_g_s": "g/s", "_gps": "g/s",
                 "_kg_h": "kg/h", "_kgh": "kg/h", "_rpm": "rpm", "_nm": "N m"}
_META = re.compile(r"^(cycle|start|ambient_degc|phases|name)\s*:\s*(.*)$", re.IGNORECASE)
_MISSING = {"", "nan", "na", "n/a", "-", "--", "---", "null", "none", "#n/a", "#nv", "#div/0!", "#value!", "#num!"}
#: Exact values loggers write for "no value"; no engine signal takes them.
SENTINELS = (-99999.0, -9999.0, -999.0, 9999.0, 99999.0)
#: Measured engine speeds above this below zero are sensor noise at standstill, read as 0 [rev/min].
SPEED_NOISE_RPM = 50.0
#: A channel that holds one value exactly for this long is flagged (a stuck sensor or a held value) [s].
STUCK_S = 300.0


def _kind(name: str) -> str:
    """The physical kind of a canonical signal (decides unit conversions)."""
    if name.startswith("T:") or name == "T_amb" or name.startswith("T_"):
        return "temperature"
    if name.startswith("FMEP:") or name == "PMEP":
        return "pressure"
    if name == "fuel":
        return "massflow"
    return {"N": "speed", "torque": "torque"}.get(name, "other")


def _default_unit(name: str) -> str:
    """Unit of a signal in files (``timeseries.csv``) when the header names none."""
    k = _kind(name)
    if k == "temperature":
        return "K" if name.endswith("_K") else "degC"
    return {"pressure": "kPa", "massflow": "g/s", "speed": "rpm", "torque": "N m"}.get(k, "")


@dataclass
class Measurements:
    """Measured signals on their own (irregular) time base.

    Attributes
    ----------
    time
        Sample times, strictly increasing. [s]
    signals
        Canonical signal name -> values at ``time`` (NaN where not measured), in the
        model's units: temperatures [K], FMEP [kPa], fuel [g/s].
    inputs
        ``N`` [rev/min], ``torque`` [N m], ``T_amb`` [K] where the file carries them
        (NaN gaps filled by linear interpolation).
    meta
        ``cycle``, ``start``, ``ambient_K``, ``phases`` [(label, start [s], end [s])] read from comments.
    headers
        Canonical name -> the header as written (for messages).
    source
        The file read (or a label for generated data).
    notes
        What the reader did or doubts and the user should know (columns ignored, speeds
        clamped, a channel that holds one value): compare and diagnose print them as warnings.
    """

    time: np.ndarray
    signals: dict[str, np.ndarray]
    inputs: dict[str, np.ndarray] = field(default_factory=dict)
    meta: dict = field(default_factory=dict)
    headers: dict[str, str] = field(default_factory=dict)
    source: str = ""
    notes: list[str] = field(default_factory=list)

    @property
    def t_end(self) -> float:
        """Last sample time. [s]"""
        return float(self.time[-1])

    def valid(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Times [s] and values of one signal where it was measured (NaN dropped)."""
        y = self.signals[name]
        ok = np.isfinite(y)
        return self.time[ok], y[ok]

    def to_csv(self, path) -> Path:
        """Write in the file format read by :func:`read_measurements` (temperatures in degC)."""
        path = Path(path)
        lines = [f"# thermograph measurements: {self.source or path.stem}"]
        for key in ("cycle", "start"):
            if self.meta.get(key) is not None:
                lines.append(f"# {key}: {self.meta[key]}")
        if self.meta.get("ambient_K") is not None:
            lines.append(f"# ambient_degC: {self.meta['ambient_K'] - KELVIN:.6g}")
        if self.meta.get("phases"):
            lines.append("# phases: " + "; ".join(f"{a} {b:g} {c:g}" for a, b, c in self.meta["phases"]))
        cols = list(self.inputs) + list(self.signals)
        lines.append(",".join(["time_s"] + cols))
        data = [self.time] + [self.inputs[c] for c in self.inputs] + [self.signals[c] for c in self.signals]
        offs = [0.0] + [KELVIN if _kind(c) == "temperature" and not c.startswith("T_exh") else 0.0 for c in cols]
        for i in range(len(self.time)):
            cells = []
            for col, off in zip(data, offs):
                v = col[i]
                cells.append("" if not math.isfinite(v) else f"{v - off:.8g}")
            lines.append(",".join(cells))
        return atomic_write_text(path, "\n".join(lines) + "\n")


# ----------------------------------------------------------------------------------------- names
def _split_unit(header: str) -> tuple[str, str | None]:
    """(name, unit) of a header: ``name [unit]``, ``name (unit)`` or a unit suffix such as ``_degC``."""
    name, unit = split_header_unit(header)
    if unit is not None:
        return name, unit
    low = header.lower()
    for suf, unit in _SUFFIX_UNITS.items():
        if low.endswith(suf) and len(header) > len(suf) + 1:
            return header[: -len(suf)], unit
    return header.strip(), None


def _spellings(base: str) -> list[str]:
    out = [base]
    tidy = re.sub(r"\s*:\s*", ":", base.strip())  # "T: sump" -> "T:sump"
    tidy = re.sub(r"\s+", "_", tidy)               # "Engine Speed" -> "Engine_Speed"
    if tidy != base:
        out.append(tidy)
    low = tidy.lower()
    if low in VARIABLE_MAP:
        out.append(VARIABLE_MAP[low])
    if tidy.startswith("T_") and tidy != "T_amb":
        out.append("T:" + tidy[2:])
    if low.startswith("fmep_"):
        out.append("FMEP:" + tidy[5:])
    if low.startswith("fmep:"):
        out.append("FMEP:" + tidy[5:])
    expanded = []
    for c in out:
        expanded += [x for x in ALTERNATIVES.get(c, (c,)) if x not in expanded]
    return expanded


def _plausible(name: str) -> bool:
    return name in INPUT_NAMES or name.startswith(("T:", "FMEP:", "Q:", "P:", "mdot:")) or name in (
        "fuel", "T_exhaust", "PMEP")


def canonical(header: str, known=None) -> tuple[str | None, str | None]:
    """(canonical name, unit written in the header) of one column header.

    With ``known`` (the names a model offers) the name must be one of them; an
    unknown name gives (None, unit). Without it, only :data:`VARIABLE_MAP` and the
    ``T_<node>`` -> ``T:<node>`` rule are applied.
    """
    if known is not None and header.strip() in known:
        return header.strip(), None
    split = _split_unit(header)
    tries = [split] if split[1] is None else [split, (header.strip(), None)]
    for base, unit in tries:
        for c in _spellings(base):
            if (c in known) if known is not None else _plausible(c):
                return c, unit
    if known is not None:  # T:Coolant: node names are one name in any case (the workbook refuses twins)
        folded = {k.lower(): k for k in known}
        for base, unit in tries:
            for c in _spellings(base):
                if c.lower() in folded:
                    return folded[c.lower()], unit
    if known is None:
        return _spellings(split[0])[-1], split[1]
    return None, split[1]


def suggest(name: str, known) -> list[str]:
    """Close names among ``known`` (for 'did you mean')."""
    base, _ = _split_unit(name)
    pool = sorted(set(known))
    out = difflib.get_close_matches(base, pool, n=3, cutoff=0.55)
    if not out:
        low = base.lower().replace("t_", "").replace("t:", "")
        out = [k for k in pool if low and low in k.lower()][:3]
    return out


def _converter(name: str, unit: str | None, where: str, fuel_density: float | None = None):
    kind = _kind(name)
    unit = unit or _default_unit(name)
    if not unit or kind == "other":
        return lambda x: x
    key = unit.strip().lower().replace("°", "deg").replace("degrees ", "deg").replace("deg ", "deg")
    if kind == "massflow" and key.replace("litre", "l").replace("liter", "l") in _VOLUME_FLOW:
        # a volumetric meter: the model's fuel is a mass flow, and only the fuel's density converts it
        if fuel_density is None:
            raise MeasurementError(f"{unit!r} is a volume flow; the model's fuel is a mass flow [g/s]: give the "
                                   f"fuel's density with --fuel-density KG_PER_L (EN 228 petrol 0.720-0.775, "
                                   f"EN 590 diesel 0.820-0.845 kg/l at 15 degC)", where)
        per_s = _VOLUME_FLOW[key.replace("litre", "l").replace("liter", "l")]
        return lambda x: x * per_s * fuel_density * 1000.0
    if key not in _UNITS:
        volume = f", or a volume flow ({', '.join(_VOLUME_FLOW)}) with --fuel-density" if kind == "massflow" else ""
        raise MeasurementError(f"unknown unit {unit!r} for {name}; known units: "
                               f"{', '.join(sorted({k for k, v in _UNITS.items() if v[0] == kind}))}{volume}", where)
    ukind, factor, offset = _UNITS[key]
    if ukind != kind:
        raise MeasurementError(f"unit {unit!r} is a {ukind} unit but {name} is a {kind}", where)
    if kind == "temperature" and not (name.startswith("T:") or name == "T_amb"):
        offset -= KELVIN  # a named temperature signal (T_exhaust) is declared in degC by the engine
    return lambda x: x * factor + offset


def _col_letter(i: int) -> str:
    s = ""
    i += 1
    while i:
        i, r = divmod(i - 1, 26)
        s = chr(65 + r) + s
    return s


# ----------------------------------------------------------------------------------------- reading
def _rows_csv(path: Path, notes: list | None = None):
    """Lines of a CSV as (line number, comment or None, cells or None).

    Comma-separated by default; a header with semicolons and no commas is read as a semicolon-separated file
    with decimal commas (a German or French Excel export), one with tabs and no commas as tab-separated. A file
    that is not UTF-8 is read as UTF-16 or UTF-32 when it starts with their byte-order mark, else as Windows-1252 (a degree
    sign in a header from an older logger), with a note."""
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise MeasurementError(f"cannot read the measurement file: {exc.strerror or exc}", str(path)) from None
    wide = "utf-32" if raw[:4] in (b"\xff\xfe\x00\x00", b"\x00\x00\xfe\xff") else \
        "utf-16" if raw[:2] in (b"\xff\xfe", b"\xfe\xff") else None  # a byte-order mark (Excel's "Unicode text")
    if wide:
        try:
            raw = raw.decode(wide).encode("utf-8")
        except UnicodeDecodeError:
            raise MeasurementError(f"the file starts as {wide.upper()} text but is not; save it as CSV (UTF-8)",
                                   str(path)) from None
    elif b"\x00" in raw:
        raise MeasurementError("the file is not text (it holds NUL bytes); save it as CSV (UTF-8)", str(path))
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        try:
            text = raw.decode("cp1252")
        except UnicodeDecodeError:
            raise MeasurementError("the file is neither UTF-8 nor Windows-1252 text; save it as CSV (UTF-8)",
                                   str(path)) from None
        if notes is not None:
            notes.append(f"{path} is not UTF-8: read as Windows-1252 text")
    delimiter, decimal_comma = ",", False
    for raw_line in text.splitlines():
        line = raw_line.strip()
        if line and not line.startswith("#"):
            if "," not in line and ";" in line:
                delimiter, decimal_comma = ";", True
            elif "," not in line and "\t" in line:
                delimiter = "\t"
            break
    for lineno, line in enumerate(text.splitlines(), start=1):
        if line.strip().startswith("#"):
            yield lineno, line.strip(), None
        elif line.strip():
            cells = [c.strip() for c in next(csv.reader([line], delimiter=delimiter))]
            if decimal_comma:  # 1,5 -> 1.5; a thousands point before it (1.998,1) is not guessed at
                cells = [c.replace(",", ".") if re.fullmatch(r"-?\d*,\d+([eE][-+]?\d+)?", c) else c for c in cells]
            yield lineno, None, cells


def _open_xlsx(path: Path):
    """(sheet name, rows) of a measurement workbook: the sheet ``Measurements`` if it has one, else its first;
    rows as :func:`_rows_csv` yields them. The workbook is opened once and closed when the rows are read."""
    # the zip directory and inflated sizes are checked before openpyxl, which inflates whole members
    check_archive(path, MeasurementError)
    try:
        import openpyxl
        wb = openpyxl.load_workbook(path, read_only=True, data_only=True)
    except Exception as exc:  # openpyxl raises many kinds for a broken file
        raise MeasurementError(f"cannot read the workbook: {exc}", str(path)) from None
    ws = wb["Measurements"] if "Measurements" in wb.sheetnames else wb[wb.sheetnames[0]]

    def rows():
        for lineno, row in enumerate(ws.iter_rows(values_only=True), start=1):
            cells = ["" if v is None else (v if isinstance(v, (int, float)) else str(v).strip()) for v in row]
            while cells and cells[-1] == "":
                cells.pop()
            if not cells:
                continue
            first = str(cells[0])
            if first.startswith("#"):
                yield lineno, " ".join(str(c) for c in cells if c != ""), None
            else:
                yield lineno, None, cells
        wb.close()
    return ws.title, rows()


def read_measurements(path, known=None, ignore_unknown: bool = False,
                      fuel_density: float | None = None) -> Measurements:
    """Read a measurement file (CSV or xlsx).

    Parameters
    ----------
    path
        The file; ``.xlsx`` reads the sheet ``Measurements`` or else the first sheet.
    known
        Optional collection of signal names the model offers (observables and
        inputs): with it every column must resolve to one of them.
    ignore_unknown
        Drop columns that are no signal of the model (a test bed's other channels), with a note,
        instead of refusing them.
    fuel_density
        The fuel's density [kg/l] that converts a volumetric meter's fuel column (``fuel [l/h]``,
        ``ml/min``) to the model's g/s; without it such a column is refused.

    Raises
    ------
    MeasurementError
        Naming the file, line and column: no time column, unknown signal names
        (with close suggestions), non-numeric cells, unknown units, repeated or
        decreasing times, times before 0 s, a signal that is never measured,
        missing-value codes (-999, 9999 ...), temperatures outside 150-1500 K,
        negative fuel flow or speed, temperatures or times in another unit than
        the header says (kelvin under degC, milliseconds under seconds).
    """
    path = Path(path)
    if fuel_density is not None and not FUEL_DENSITY_RANGE[0] <= fuel_density <= FUEL_DENSITY_RANGE[1]:
        raise MeasurementError(f"fuel density {fuel_density:g} kg/l: a fuel has {FUEL_DENSITY_RANGE[0]:g}-"
                               f"{FUEL_DENSITY_RANGE[1]:g} kg/l (kg/m^3 given? 745 kg/m^3 is 0.745)")
    if not path.exists():
        raise MeasurementError("no such measurement file", str(path))
    xlsx = path.suffix.lower() in (".xlsx", ".xlsm")
    where = str(path)
    notes: list[str] = []
    if xlsx:  # name the sheet read in every message (a Measurements sheet, else the first)
        sheet, rows = _open_xlsx(path)
        where = f"{path} (sheet {sheet!r})"
    else:
        rows = _rows_csv(path, notes)
    meta: dict = {}
    header = None
    header_line = 0
    data_rows = []
    for lineno, comment, cells in rows:
        if comment is not None:
            if header is None:
                body = comment.lstrip("#").strip()
                m = _META.match(body)
                if m:
                    _meta(meta, m.group(1).lower(), m.group(2).strip(), f"{where} line {lineno}")
            continue
        if header is None:
            header = [str(c).strip() for c in cells]
            header_line = lineno
            if len(header) == 1 and any(s in header[0] for s in (";", "\t")):
                raise MeasurementError("the header is a single column: the file looks semicolon- or "
                                       "tab-separated; save it as comma-separated CSV", f"{where} line {lineno}")
            continue
        data_rows.append((lineno, cells))
    if header is None:
        raise MeasurementError("no header row: the first non-comment line must name the columns, "
                               "e.g. time_s,T:coolant,T:sump", where)
    if data_rows and _is_unit_row(data_rows[0][1]):  # a second header row of units, as loggers write
        unit_line, units = data_rows.pop(0)
        units = list(units) + [""] * len(header)
        for i, h in enumerate(header):
            u = str(units[i]).strip().strip("[]()").strip()
            if h and u and u != "-" and _split_unit(h)[1] is None:
                header[i] = f"{h} [{u}]"
        notes.append(f"{where} line {unit_line}: read as the columns' units")
    for i, h in enumerate(header):  # time_ms: the unit in the name
        if h.lower() in TIME_WITH_UNIT:
            header[i] = f"time [{TIME_WITH_UNIT[h.lower()]}]"
    tcol = [i for i, h in enumerate(header) if h.lower() in TIME_NAMES or _split_unit(h)[0].lower() in TIME_NAMES]
    if not tcol:
        raise MeasurementError(f"no time column: name one of {', '.join(TIME_NAMES)} [s]; found "
                               f"{', '.join(header)}", f"{where} line {header_line}")
    tcol = tcol[0]
    names, convs = {}, {}
    problems = []
    for i, h in enumerate(header):
        if i == tcol or not h or h.lower() in ("phase", "comment", "note"):
            continue
        name, unit = canonical(h, known)
        cell = f"{where} line {header_line}, column {_col_letter(i)} ({h})"
        if name is None and ignore_unknown:
            notes.append(f"{cell}: not a signal of the model, ignored")
            continue
        if name is None:
            close = suggest(h, known)
            problems.append(f"{cell}: unknown signal {h!r}" + (f"; did you mean {', '.join(close)}?" if close else
                            "; signals are T:<node> (degC), FMEP:<term or group> (kPa), fuel (g/s), N, torque")
                            + " (--ignore-unknown drops the columns that are no signal of the model)")
            continue
        if name in names.values():
            other = [header[j] for j, n in names.items() if n == name][0]
            problems.append(f"{cell}: {h!r} and {other!r} are both the signal {name}")
            continue
        names[i] = name
        convs[i] = _converter(name, unit, cell, fuel_density)
    if problems:
        raise MeasurementError(problems[0] if len(problems) == 1 else
                               f"{len(problems)} problems in the header:\n" + "\n".join(f"  - {p}" for p in problems))
    if len(data_rows) < 2:
        raise MeasurementError(f"needs at least 2 data rows, found {len(data_rows)}", where)
    t = np.empty(len(data_rows))
    vals = {i: np.full(len(data_rows), np.nan) for i in names}
    clock = bool(data_rows) and tcol < len(data_rows[0][1]) and _CLOCK.match(str(data_rows[0][1][tcol]).strip())
    for r, (lineno, cells) in enumerate(data_rows):
        if len(cells) > len(header):
            raise MeasurementError(f"row has {len(cells)} fields but the header has {len(header)} (a decimal "
                                   f"comma? use '.' for decimals and ',' between columns)", f"{where} line {lineno}")
        cells = list(cells) + [""] * (len(header) - len(cells))
        at = f"{where} line {lineno}, column {_col_letter(tcol)} ({header[tcol]})"
        t[r] = _clock_seconds(cells[tcol], at) if clock else _number(cells[tcol], at, allow_missing=False)
        for i in names:
            vals[i][r] = _number(cells[i], f"{where} line {lineno}, column {_col_letter(i)} ({header[i]})")
    if clock:  # clock times: the test starts at the first row; a day passes where the clock goes back 12 h
        t = t + 86400.0 * np.concatenate([[0], np.cumsum(np.diff(t) < -43200.0)])
        notes.append(f"{header[tcol]}: clock times, counted from the first row ({data_rows[0][1][tcol]}) as 0 s")
        t = t - t[0]
    t_unit = _split_unit(header[tcol])[1] if header[tcol].lower() not in TIME_NAMES else None
    t = t * time_factor(t_unit, f"{where} line {header_line}, column {_col_letter(tcol)} ({header[tcol]})",
                        header[tcol])
    if t[0] < 0:  # pre-trigger logging: the rows before the test would be run as its start
        raise MeasurementError(f"the first sample is at {t[0]:g} s: times count from the start of the test at 0 s; "
                               f"delete the rows before 0 s (logged before the test began) or, if the test began "
                               f"with the first row, add {-t[0]:g} s to the time column",
                               f"{where} line {data_rows[0][0]}")
    if len(t) > 1 and t[0] > max(10.0, 2.0 * float(np.median(np.diff(t)))):
        # the model starts at 0 s; a late first sample would be compared with the wrong part of the run
        raise MeasurementError(f"the first sample is at {t[0]:g} s: the model runs from the start of the test at "
                               f"0 s, so the times must too. If the file is the start of a test, subtract {t[0]:g} s "
                               f"from the time column; a record that begins part-way through a test or a cycle "
                               f"cannot be compared (the state of the engine at its first sample is not known: "
                               f"log from the start, with speed and torque, or give --start for a soaked engine)",
                               f"{where} line {data_rows[0][0]}")
    for r in range(1, len(t)):
        if t[r] <= t[r - 1]:
            at = f"{where} line {data_rows[r][0]}"
            if t[r] < 0.5 * t[r - 1] and t[r] <= t[1] + 1.0:  # back to the first times: a second record
                raise MeasurementError(f"time restarts at {t[r]:g} s after {t[r - 1]:g} s (a logger restart?): the "
                                       f"file holds two records; split it, or add {t[r - 1]:g} s to the second "
                                       f"record's times if it continues the first (sorting would interleave them)", at)
            kind = "repeats" if t[r] == t[r - 1] else "is less than"
            raise MeasurementError(f"time {t[r]:g} s {kind} the previous row's {t[r - 1]:g} s: times must increase "
                                   f"strictly (remove duplicates, sort the rows)", at)
    _check_time_unit(t, t_unit, f"{where}, column {_col_letter(tcol)} ({header[tcol]})")
    signals, inputs, headers = {}, {}, {}
    for i, name in names.items():
        v = convs[i](vals[i])
        headers[name] = header[i]
        if not np.any(np.isfinite(v)):  # a channel the test did not log: dropped, as a gap of the whole test
            notes.append(f"{where}, column {_col_letter(i)} ({header[i]}) has no values: ignored")
            continue
        v = _plausible_values(name, vals[i], v, header[i], lambda r: f"{where} line {data_rows[r][0]}, column "
                                                                   f"{_col_letter(i)} ({header[i]})",
                              lambda r: cells_text(data_rows[r][1], i), notes)
        stuck = _held(t, v) if name.startswith("T:") else None
        if stuck is not None:
            a, b = stuck
            notes.append(f"{header[i]} reads {cells_text(data_rows[a][1], i)} exactly from {t[a]:g} s to {t[b]:g} s "
                         f"({t[b] - t[a]:g} s, {b - a + 1} samples): a stuck sensor or a held value? leave those "
                         f"cells empty if so (a diagnosis would take the hold for physics)")
        if name in INPUT_NAMES:
            ok = np.isfinite(v)
            if ok.sum() < 2:
                raise MeasurementError(f"input {header[i]!r} needs at least 2 values", f"{where}, column "
                                       f"{_col_letter(i)}")
            inputs[name] = np.interp(t, t[ok], v[ok])
        else:
            signals[name] = v
    if not signals:
        raise MeasurementError("the file has no measured signals (only time and inputs); add columns such as "
                               "T:coolant, T:sump, FMEP:total", where)
    _check_temperature_unit(signals, headers, where)
    notes.extend(_unit_doubts(inputs, headers))
    if "T_amb" in inputs and "ambient_K" not in meta:
        meta["ambient_K"] = float(inputs["T_amb"][0])
    return Measurements(t - 0.0, signals, inputs, meta, headers, where, notes)


def _plausible_values(name, raw, v, header, at, text, notes) -> np.ndarray:
    """``v`` (converted) checked for what no engine signal reads: missing-value codes, temperatures outside the
    run's 150-1500 K, negative fuel flow or speed; small negative speeds (noise at standstill) read as 0."""
    codes = np.flatnonzero(np.isin(raw, SENTINELS))
    if len(codes):
        r = int(codes[0])
        raise MeasurementError(f"{text(r)} in column {header!r} looks like a missing-value code; leave the cell "
                               f"empty or NaN", at(r))
    if name.startswith("T:") or name == "T_amb":
        out = np.flatnonzero((v < T_MIN) | (v > T_MAX))
        if len(out):
            r = int(out[0])
            raise MeasurementError(f"{text(r)} in column {header!r} is {v[r] - KELVIN:.6g} degC, outside any engine "
                                   f"temperature ({T_MIN - KELVIN:g} to {T_MAX - KELVIN:g} degC): an open "
                                   f"thermocouple, a missing-value code or a unit slip? leave the cell empty or NaN",
                                   at(r))
    elif name == "fuel":
        out = np.flatnonzero(v < -0.05)  # a flow meter's zero drifts by a few mg/s at cut-off, not more
        if len(out):
            r = int(out[0])
            raise MeasurementError(f"{text(r)} in column {header!r} is a negative fuel flow ({v[r]:g} g/s); leave "
                                   f"the cell empty or NaN if it has no value", at(r))
    elif name == "N":
        out = np.flatnonzero(v < -SPEED_NOISE_RPM)
        if len(out):
            r = int(out[0])
            raise MeasurementError(f"{text(r)} in column {header!r} is a negative engine speed ({v[r]:g} rev/min)",
                                   at(r))
        small = np.flatnonzero(v < 0)
        if len(small):
            notes.append(f"{header}: {len(small)} samples from {v[small].min():g} to 0 rev/min (sensor noise at "
                         f"standstill) read as 0 rev/min")
            v = np.where(v < 0, 0.0, v)
    return v


def _held(t, v, resolution: float = 0.05) -> tuple[int, int] | None:
    """First and last sample of the longest stretch where ``v`` repeats one value exactly, if it lasts
    :data:`STUCK_S` or more and 30 samples, on a channel that elsewhere moves in steps finer than ``resolution``
    (a live sensor's noise changes its last digit; a logger rounding to 1 K holds a steady coolant for minutes);
    else None."""
    ok = np.flatnonzero(np.isfinite(v))
    if ok.size < 30:
        return None
    x = v[ok]
    steps = np.abs(np.diff(x))
    if not np.any((steps > 0) & (steps < resolution)):
        return None
    starts = np.flatnonzero(np.r_[True, x[1:] != x[:-1]])
    ends = np.r_[starts[1:] - 1, x.size - 1]
    spans = t[ok][ends] - t[ok][starts]
    k = int(np.argmax(spans))
    if spans[k] >= STUCK_S and ends[k] - starts[k] + 1 >= 30:
        return int(ok[starts[k]]), int(ok[ends[k]])
    return None


def _check_time_unit(t, unit, where) -> None:
    """Milliseconds under a seconds header: a warm-up logged every 1000 "s" over 500 h."""
    if unit is None and t.size > 2:
        step = float(np.median(np.diff(t)))
        if step >= 100.0 and t[-1] > 2.0e5:
            raise MeasurementError(f"samples every {step:g} s over {t[-1] / 3600:.0f} h: milliseconds? name the "
                                   f"unit in the header (time [ms]) or give seconds", where)


def _check_temperature_unit(signals, headers, where) -> None:
    """Kelvin under a degC header: every temperature channel starting above 200 degC is no engine's test."""
    temps = [n for n in signals if n.startswith("T:")]
    firsts = []
    for n in temps:
        y = signals[n][np.isfinite(signals[n])]
        if y.size:
            firsts.append(y[0])
    unitless = all(_split_unit(headers[n])[1] is None for n in temps)
    if temps and unitless and firsts and min(firsts) > KELVIN + 200.0:
        raise MeasurementError(f"every temperature starts above 200 degC ({', '.join(temps)}; lowest "
                               f"{min(firsts) - KELVIN:.4g} degC): read as degC, the header giving no unit; in "
                               f"kelvin? name the unit, e.g. {temps[0]} [K]", where)


_CLOCK = re.compile(r"^(\d{4}-\d{2}-\d{2}[ T])?\d{1,2}:\d{2}(:\d{2}(\.\d+)?)?$")


def _clock_seconds(cell, where) -> float:
    """Seconds of a clock time ``hh:mm[:ss[.f]]``, or of a date and time (``2024-05-03 09:12:05``)."""
    text = str(cell).strip()
    m = _CLOCK.match(text)
    if not m:
        raise MeasurementError(f"{text!r} is not a clock time like the first row's (hh:mm:ss)", where)
    day = 0.0
    if m.group(1):
        import datetime as _dt
        day = _dt.date.fromisoformat(m.group(1)[:10]).toordinal() * 86400.0
        text = text[11:]
    parts = [float(x) for x in text.split(":")]
    return day + parts[0] * 3600.0 + parts[1] * 60.0 + (parts[2] if len(parts) > 2 else 0.0)


def _is_unit_row(cells) -> bool:
    """A row of units under the header (``s, rpm, N m, degC``): no cell a number, at least one a short word."""
    words = [str(c).strip() for c in cells if str(c).strip()]
    if not words:
        return False
    for w in words:
        if w.lower() in _MISSING or _CLOCK.match(w):
            return False
        try:
            float(w.replace(",", "."))
            return False
        except ValueError:
            pass
    return any(len(w.strip("[]()")) <= 10 for w in words)


def _unit_doubts(inputs, headers) -> list[str]:
    """Readable values in an unlikely unit, where the header gives none: degF as degC, rad/s as rev/min."""
    out = []
    if "T_amb" in inputs and _split_unit(headers["T_amb"])[1] is None and inputs["T_amb"][0] > KELVIN + 55.0:
        out.append(f"{headers['T_amb']} starts at {inputs['T_amb'][0] - KELVIN:.4g} degC, a test cell hotter than "
                   f"any climate chamber: in degF? name the unit, e.g. {headers['T_amb']} [degF]")
    if "N" in inputs and "torque" in inputs and _split_unit(headers["N"])[1] is None:
        running = inputs["N"][(inputs["N"] > 0) & (inputs["torque"] > 0)]
        if running.size > 10 and float(np.median(running)) < 400.0:
            out.append(f"{headers['N']} runs at {np.median(running):.4g} rev/min (median while loaded), below any "
                       f"idle: in rad/s? name the unit, e.g. {headers['N']} [rad/s]")
    return out


def cells_text(cells, i) -> str:
    """Cell ``i`` of a data row as the user wrote it (rows may be shorter than the header)."""
    return repr(cells[i]) if i < len(cells) else "''"


def _number(cell, where, allow_missing=True) -> float:
    if isinstance(cell, (int, float)) and not isinstance(cell, bool):
        x = float(cell)
    else:
        text = str(cell).strip()
        if text.lower() in _MISSING:
            if allow_missing:
                return math.nan
            raise MeasurementError("empty time cell: every row needs a time", where)
        try:
            x = float(text)
        except ValueError:
            hint = " (a decimal comma? use '.')" if re.fullmatch(r"-?\d+,\d+", text) else ""
            raise MeasurementError(f"{text!r} is not a number{hint}", where) from None
    if math.isinf(x):
        raise MeasurementError(f"{cell!r} is infinite", where)
    if not allow_missing and math.isnan(x):
        raise MeasurementError("empty time cell: every row needs a time", where)
    return x


def _meta(meta: dict, key: str, value: str, where: str) -> None:
    if key == "cycle":
        meta["cycle"] = value
    elif key == "start":
        meta["start"] = value
    elif key == "ambient_degc":
        try:
            meta["ambient_K"] = float(value) + KELVIN
        except ValueError:
            raise MeasurementError(f"ambient_degC {value!r} is not a number", where) from None
    elif key == "phases":
        phases = []
        for part in filter(None, (p.strip() for p in value.split(";"))):
            bits = part.split()
            try:
                phases.append((" ".join(bits[:-2]), float(bits[-2]), float(bits[-1])))
            except (ValueError, IndexError):
                raise MeasurementError(f"phase {part!r} is not 'LABEL START END' (seconds)", where) from None
        meta["phases"] = phases
    elif key == "name":
        meta["name"] = value


def known_signals(model) -> set[str]:
    """Names a compiled model offers to measurements: observables (no capacities) and its inputs."""
    out = {k for k in model.observable_names if not k.startswith(("C:", "H:"))}
    return out | set(INPUT_NAMES)


__all__ = ["Measurements", "read_measurements", "VARIABLE_MAP", "canonical", "suggest", "known_signals"]
