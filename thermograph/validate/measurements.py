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
from thermograph.files import atomic_write_text
from thermograph.sheets.workbook import check_archive

KELVIN = 273.15
TIME_NAMES = ("time_s", "time", "t", "t_s", "time_sec", "seconds")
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
}
#: Where a canonical name has engine-specific spellings, the alternatives tried in order.
ALTERNATIVES = {"T:main_gallery": ("T:main_gallery", "T:gallery"), "T:sump": ("T:sump", "T:oil_sump"),
                "T:liner_mid": ("T:liner_mid", "T:liner")}

# unit -> (kind, factor, offset): internal = value * factor + offset
_UNITS = {
    "degc": ("temperature", 1.0, KELVIN), "c": ("temperature", 1.0, KELVIN), "k": ("temperature", 1.0, 0.0),
    "kpa": ("pressure", 1.0, 0.0), "bar": ("pressure", 100.0, 0.0), "pa": ("pressure", 1e-3, 0.0),
    "mpa": ("pressure", 1e3, 0.0),
    "g/s": ("massflow", 1.0, 0.0), "gps": ("massflow", 1.0, 0.0), "g_s": ("massflow", 1.0, 0.0),
    "kg/h": ("massflow", 1000.0 / 3600.0, 0.0), "kg_h": ("massflow", 1000.0 / 3600.0, 0.0),
    "kgh": ("massflow", 1000.0 / 3600.0, 0.0), "kg/s": ("massflow", 1000.0, 0.0), "mg/s": ("massflow", 1e-3, 0.0),
    "rpm": ("speed", 1.0, 0.0), "rev/min": ("speed", 1.0, 0.0), "nm": ("torque", 1.0, 0.0),
    "n m": ("torque", 1.0, 0.0), "n.m": ("torque", 1.0, 0.0), "s": ("time", 1.0, 0.0),
}
_SUFFIX_UNITS = {"_degc": "degC", "_k": "K", "_kpa": "kPa", "_bar": "bar", "_g_s": "g/s", "_gps": "g/s",
                 "_kg_h": "kg/h", "_kgh": "kg/h", "_rpm": "rpm", "_nm": "N m"}
_META = re.compile(r"^(cycle|start|ambient_degc|phases|name)\s*:\s*(.*)$", re.IGNORECASE)
_MISSING = {"", "nan", "na", "n/a", "-", "null", "none", "#n/a"}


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
    """

    time: np.ndarray
    signals: dict[str, np.ndarray]
    inputs: dict[str, np.ndarray] = field(default_factory=dict)
    meta: dict = field(default_factory=dict)
    headers: dict[str, str] = field(default_factory=dict)
    source: str = ""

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
    low = base.lower()
    if low in VARIABLE_MAP:
        out.append(VARIABLE_MAP[low])
    if base.startswith("T_") and base != "T_amb":
        out.append("T:" + base[2:])
    if low.startswith("fmep_"):
        out.append("FMEP:" + base[5:])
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


def _converter(name: str, unit: str | None, where: str):
    kind = _kind(name)
    unit = unit or _default_unit(name)
    if not unit or kind == "other":
        return lambda x: x
    key = unit.strip().lower().replace("°", "deg").replace("degrees c", "degc")
    if key not in _UNITS:
        raise MeasurementError(f"unknown unit {unit!r} for {name}; known units: "
                               f"{', '.join(sorted({k for k, v in _UNITS.items() if v[0] == kind}))}", where)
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
def _rows_csv(path: Path):
    try:
        text = path.read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise MeasurementError(f"cannot read the measurement file: {exc.strerror or exc}", str(path)) from None
    except UnicodeDecodeError:
        raise MeasurementError("the file is not UTF-8 text; save it as CSV (UTF-8)", str(path)) from None
    for lineno, raw in enumerate(text.splitlines(), start=1):
        if raw.strip().startswith("#"):
            yield lineno, raw.strip(), None
        elif raw.strip():
            yield lineno, None, [c.strip() for c in next(csv.reader([raw]))]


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


def read_measurements(path, known=None) -> Measurements:
    """Read a measurement file (CSV or xlsx).

    Parameters
    ----------
    path
        The file; ``.xlsx`` reads the sheet ``Measurements`` or else the first sheet.
    known
        Optional collection of signal names the model offers (observables and
        inputs): with it every column must resolve to one of them.

    Raises
    ------
    MeasurementError
        Naming the file, line and column: no time column, unknown signal names
        (with close suggestions), non-numeric cells, unknown units, repeated or
        decreasing times, a signal that is never measured.
    """
    path = Path(path)
    if not path.exists():
        raise MeasurementError("no such measurement file", str(path))
    xlsx = path.suffix.lower() in (".xlsx", ".xlsm")
    where = str(path)
    if xlsx:  # name the sheet read in every message (a Measurements sheet, else the first)
        sheet, rows = _open_xlsx(path)
        where = f"{path} (sheet {sheet!r})"
    else:
        rows = _rows_csv(path)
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
        if name is None:
            close = suggest(h, known)
            problems.append(f"{cell}: unknown signal {h!r}" + (f"; did you mean {', '.join(close)}?" if close else
                            "; signals are T:<node> (degC), FMEP:<term or group> (kPa), fuel (g/s), N, torque"))
            continue
        if name in names.values():
            other = [header[j] for j, n in names.items() if n == name][0]
            problems.append(f"{cell}: {h!r} and {other!r} are both the signal {name}")
            continue
        names[i] = name
        convs[i] = _converter(name, unit, cell)
    if problems:
        raise MeasurementError(problems[0] if len(problems) == 1 else
                               f"{len(problems)} problems in the header:\n" + "\n".join(f"  - {p}" for p in problems))
    if len(data_rows) < 2:
        raise MeasurementError(f"needs at least 2 data rows, found {len(data_rows)}", where)
    t = np.empty(len(data_rows))
    vals = {i: np.full(len(data_rows), np.nan) for i in names}
    for r, (lineno, cells) in enumerate(data_rows):
        if len(cells) > len(header):
            raise MeasurementError(f"row has {len(cells)} fields but the header has {len(header)} (a decimal "
                                   f"comma? use '.' for decimals and ',' between columns)", f"{where} line {lineno}")
        cells = list(cells) + [""] * (len(header) - len(cells))
        t[r] = _number(cells[tcol], f"{where} line {lineno}, column {_col_letter(tcol)} ({header[tcol]})",
                       allow_missing=False)
        for i in names:
            vals[i][r] = _number(cells[i], f"{where} line {lineno}, column {_col_letter(i)} ({header[i]})")
    t_unit = _split_unit(header[tcol])[1] if header[tcol].lower() not in TIME_NAMES else None
    t = t * time_factor(t_unit, f"{where} line {header_line}, column {_col_letter(tcol)} ({header[tcol]})",
                        header[tcol])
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
            kind = "repeats" if t[r] == t[r - 1] else "is less than"
            raise MeasurementError(f"time {t[r]:g} s {kind} the previous row's {t[r - 1]:g} s: times must increase "
                                   f"strictly (remove duplicates, sort the rows)", f"{where} line {data_rows[r][0]}")
    signals, inputs, headers = {}, {}, {}
    for i, name in names.items():
        v = convs[i](vals[i])
        headers[name] = header[i]
        if not np.any(np.isfinite(v)):
            raise MeasurementError(f"column {header[i]!r} has no values", f"{where}, column {_col_letter(i)}")
        below = np.flatnonzero(v <= 0.0) if name.startswith("T:") or name == "T_amb" else ()
        if len(below):  # kelvin inside: at or below absolute zero is a missing-value code or a unit slip
            r = int(below[0])
            raise MeasurementError(f"{cells_text(data_rows[r][1], i)} in column {header[i]!r} is at or below "
                                   f"absolute zero ({v[r] - 273.15:g} degC); a missing-value code such as -999? "
                                   f"leave the cell empty or NaN", f"{where} line {data_rows[r][0]}, column "
                                                                   f"{_col_letter(i)}")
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
    if "T_amb" in inputs and "ambient_K" not in meta:
        meta["ambient_K"] = float(inputs["T_amb"][0])
    return Measurements(t - 0.0, signals, inputs, meta, headers, where)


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
