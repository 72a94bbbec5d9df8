"""The drive-cycle data object and its CSV file format.

A :class:`DriveCycle` is what the engine model is driven with: engine speed
``N`` [rev/min], brake torque ``torque`` [N m] and optional further signals
(``engine_on`` 0/1, an imposed coolant temperature ``T_coolant_imposed`` [K],
the vehicle ``speed`` [m/s] the schedule stands for, ...), each sampled on one
time base and interpolated ``"linear"`` or ``"previous"`` (sample-and-hold).

File format (``from_csv`` / ``to_csv``): comma-separated, ``#`` comment lines
first, then one header row and one row per sample. Columns: ``time_s`` [s],
``N`` [rev/min], ``torque`` [N m], and any others; ``speed_kmh`` [km/h] is read as
``speed`` [m/s]; a column whose name starts with ``T_`` or ``T:`` is a
temperature in degC (K inside) unless its name ends in ``_K``. An optional
``phase`` column labels samples (a phase runs from its first sample to the
first sample of the next). Comment lines of the form ``# name: ...``,
``# phases: LABEL START END; ...`` and ``# interpolation: COLUMN previous; ...``
are read as metadata; the other comment lines are the provenance.
"""

from __future__ import annotations

import csv
import math
import re
from pathlib import Path
from types import MappingProxyType

import numpy as np

from thermograph.errors import MeasurementError, ThermographError

INTERPOLATIONS = ("linear", "previous")
#: Columns that are held between samples unless stated otherwise.
HELD_COLUMNS = frozenset({"engine_on", "gear", "overrun", "locked"})
KELVIN = 273.15

_TIME_ALIASES = ("time_s", "time", "t", "t_s")
_N_ALIASES = ("n", "n_rpm", "speed_rpm", "rpm", "engine_speed_rpm")
_TORQUE_ALIASES = ("torque", "torque_nm", "brake_torque_nm", "torque_n_m")
_FORMAT_LINE = "thermograph drive cycle"


# ---------------------------------------------------------------------------
# The data object
# ---------------------------------------------------------------------------

class DriveCycle:
    """An operating-input schedule: signals on one time base.

    Parameters
    ----------
    name
        Name of the cycle (``"anedc"``, ``"fixed:2000:30:2400"``, a file stem).
    time
        Sample times, strictly increasing, at least two. [s]
    columns
        Signal name -> values at ``time``. SI inside except ``N`` [rev/min]:
        ``torque`` [N m], ``speed`` [m/s], temperatures [K], flags 0/1.
    phases
        ``(label, t_start, t_end)`` in time order, not overlapping. [s]
    provenance
        Where the schedule comes from (free text, kept in files).
    interpolation
        Column -> ``"linear"`` or ``"previous"``. Default ``"linear"``, except
        ``"previous"`` for ``engine_on``, ``gear``, ``overrun`` and ``locked``.

    Notes
    -----
    Arrays are copied and made read-only, so a cycle can be shared safely.
    Values outside ``[t_start, t_end]`` are not extrapolated: :meth:`value`
    raises.
    """

    def __init__(self, name: str, time, columns: dict, phases=(), provenance: str = "",
                 interpolation: dict | None = None):
        where = f"cycle {name!r}"
        t = np.array(time, dtype=float)
        if t.ndim != 1 or t.size < 2:
            raise ThermographError(f"time must be a 1-D sequence of at least 2 samples, got shape {t.shape}",
                                   where)
        if not np.all(np.isfinite(t)):
            raise ThermographError("time contains NaN or infinite values", where)
        steps = np.diff(t)
        if np.any(steps <= 0):
            i = int(np.argmax(steps <= 0)) + 1
            raise ThermographError(f"time must increase strictly; sample {i} ({t[i]!r} s) does not "
                                   f"follow {t[i - 1]!r} s", where)
        t.setflags(write=False)
        cols = {}
        for key, values in dict(columns).items():
            if not isinstance(key, str) or not key or any(c in key for c in ",\n\r\"#"):
                raise ThermographError(f"column name {key!r} is not a plain name", where)
            y = np.array(values, dtype=float)
            if y.shape != t.shape:
                raise ThermographError(f"column {key!r} has {y.size} values for {t.size} times", where)
            if not np.all(np.isfinite(y)):
                i = int(np.argmax(~np.isfinite(y)))
                raise ThermographError(f"column {key!r} is NaN or infinite at t = {t[i]!r} s", where)
            y.setflags(write=False)
            cols[key] = y
        interp = {k: ("previous" if k in HELD_COLUMNS else "linear") for k in cols}
        for key, mode in dict(interpolation or {}).items():
            if key not in cols:
                raise ThermographError(f"interpolation given for unknown column {key!r}", where)
            if mode not in INTERPOLATIONS:
                raise ThermographError(f"interpolation of {key!r} must be one of {INTERPOLATIONS}, got {mode!r}",
                                       where)
            interp[key] = mode
        if "N" in cols and np.any(cols["N"] < 0):
            raise ThermographError("engine speed N must be >= 0 rpm", where)
        if "engine_on" in cols and not np.all(np.isin(cols["engine_on"], (0.0, 1.0))):
            raise ThermographError("engine_on must be 0 or 1", where)
        checked = []
        tol = 1e-9 * max(1.0, abs(t[-1]))
        last_end = -math.inf
        for item in phases:
            try:
                label, start, end = item
                start, end = float(start), float(end)
            except (TypeError, ValueError):
                raise ThermographError(f"phase {item!r} is not (label, t_start, t_end)", where) from None
            if not (start < end and start >= t[0] - tol and end <= t[-1] + tol and start >= last_end - tol):
                raise ThermographError(f"phase {label!r} ({start:g}-{end:g} s) must lie in "
                                       f"{t[0]:g}-{t[-1]:g} s, start before it ends and after the "
                                       f"previous phase", where)
            last_end = end
            checked.append((str(label), start, end))
        self.name = str(name)
        self.time = t
        self._columns = cols
        self.columns = MappingProxyType(cols)
        self.interpolation = MappingProxyType(interp)
        self.phases = tuple(checked)
        self.provenance = str(provenance).strip()

    # -- basic properties ----------------------------------------------------

    @property
    def t_start(self) -> float:
        """First sample time. [s]"""
        return float(self.time[0])

    @property
    def t_end(self) -> float:
        """Last sample time. [s]"""
        return float(self.time[-1])

    @property
    def duration(self) -> float:
        """``t_end - t_start``. [s]"""
        return self.t_end - self.t_start

    @property
    def names(self) -> tuple[str, ...]:
        """Column names, in order."""
        return tuple(self._columns)

    def __contains__(self, name) -> bool:
        return name in self._columns

    def __repr__(self) -> str:
        return (f"DriveCycle({self.name!r}, {self.time.size} samples, {self.t_start:g}-{self.t_end:g} s, "
                f"columns={list(self._columns)})")

    # -- lookup ----------------------------------------------------------------

    def value(self, name: str, t):
        """Signal ``name`` at time(s) ``t``, interpolated as declared.

        Parameters
        ----------
        name
            Column name (``"N"``, ``"torque"``, ...).
        t
            Time, scalar or array, within ``[t_start, t_end]``. [s]

        Returns
        -------
        float for a scalar ``t``, else an array of the shape of ``t``; in the
        column's internal unit (``N`` [rev/min], ``torque`` [N m], temperatures [K]).
        """
        try:
            y = self._columns[name]
        except KeyError:
            raise ThermographError(f"no column {name!r}; columns are {', '.join(self._columns) or 'none'}",
                                   f"cycle {self.name!r}") from None
        tt = np.asarray(t, dtype=float)
        tol = 1e-9 * max(1.0, abs(self.t_end))
        if tt.size and (np.nanmin(tt) < self.t_start - tol or np.nanmax(tt) > self.t_end + tol
                        or np.any(np.isnan(tt))):
            raise ThermographError(f"time {t!r} s is outside the cycle's {self.t_start:g}-{self.t_end:g} s "
                                   f"(values are not extrapolated; use a longer cycle)", f"cycle {self.name!r}")
        if self.interpolation[name] == "linear":
            out = np.interp(tt, self.time, y)
        else:
            idx = np.clip(np.searchsorted(self.time, tt, side="right") - 1, 0, self.time.size - 1)
            out = y[idx]
        return float(out) if np.ndim(out) == 0 else out

    def values(self, t) -> dict:
        """Every column at time(s) ``t`` (see :meth:`value`)."""
        return {k: self.value(k, t) for k in self._columns}

    def engine_on(self, t):
        """1 where the engine runs: the ``engine_on`` column, else ``N > 0``. [-]"""
        if "engine_on" in self._columns:
            return self.value("engine_on", t)
        n = self.value("N", t)
        return float(n > 0) if np.ndim(n) == 0 else (n > 0).astype(float)

    def phase_at(self, t) -> str | None:
        """Label of the phase containing ``t`` [s] (phases are half-open, the last one closed), or None."""
        t = float(t)
        for i, (label, start, end) in enumerate(self.phases):
            if start <= t < end or (i == len(self.phases) - 1 and t == end):
                return label
        return None

    # -- derived cycles ------------------------------------------------------

    def replace(self, **changes) -> "DriveCycle":
        """A copy with some of ``name, time, columns, phases, provenance, interpolation`` replaced."""
        args = dict(name=self.name, time=self.time, columns=dict(self._columns), phases=self.phases,
                    provenance=self.provenance, interpolation=dict(self.interpolation))
        if "columns" in changes and "interpolation" not in changes:
            args["interpolation"] = {k: v for k, v in self.interpolation.items() if k in changes["columns"]}
        args.update(changes)
        return DriveCycle(**args)

    def with_column(self, name: str, values, interpolation: str | None = None) -> "DriveCycle":
        """A copy with column ``name`` added or replaced (values on this cycle's time base)."""
        cols = dict(self._columns)
        cols[name] = values
        interp = dict(self.interpolation)
        interp.pop(name, None)
        if interpolation is not None:
            interp[name] = interpolation
        return self.replace(columns=cols, interpolation=interp)

    # -- files -----------------------------------------------------------------

    @classmethod
    def from_csv(cls, path, name: str | None = None, required=("N", "torque"),
                 usecols=None) -> "DriveCycle":
        """Read a cycle from a CSV file (format in the module docstring).

        Parameters
        ----------
        path
            The file.
        name
            Cycle name; default the file's ``# name:`` line, else its stem.
        required
            Columns (internal names) that must be present.
        usecols
            If given, only these columns (internal names) are read, the others
            ignored with whatever they hold (e.g. a measurement file's gappy
            temperature columns when only ``N`` and ``torque`` drive a run).

        Raises
        ------
        MeasurementError
            With the file and line: missing columns, a wrong delimiter, ragged
            rows, empty or non-numeric cells, NaN, duplicate or decreasing
            times, negative engine speed, ``engine_on`` other than 0/1.
        """
        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8-sig")
        except OSError as exc:
            raise MeasurementError(f"cannot read the cycle file: {exc.strerror or exc}", str(path)) from None
        except UnicodeDecodeError:
            raise MeasurementError("the file is not UTF-8 text; save it as CSV (UTF-8)", str(path)) from None
        keep = None if usecols is None else set(usecols) | set(required)
        return _parse_cycle_text(text, str(path), name or None, tuple(required), default_name=path.stem,
                                 keep=keep)

    def to_csv_text(self) -> str:
        """The cycle in the CSV format that :meth:`from_csv` reads (units in the module docstring)."""
        lines = [f"# {_FORMAT_LINE}: {self.name}", f"# name: {self.name}"]
        if self.phases:
            lines.append("# phases: " + "; ".join(f"{label} {_fmt(a)} {_fmt(b)}" for label, a, b in self.phases))
        non_default = {k: v for k, v in self.interpolation.items()
                       if v != ("previous" if k in HELD_COLUMNS else "linear")}
        held = {k: v for k, v in self.interpolation.items() if v == "previous"}
        if held or non_default:
            lines.append("# interpolation: " + "; ".join(f"{k} {v}" for k, v in {**held, **non_default}.items()))
        headers, converters = ["time_s"], [lambda x: x]
        units = ["time_s [s]"]
        for key in self._columns:
            header, to_file, unit = _file_column(key)
            headers.append(header)
            converters.append(to_file)
            units.append(f"{header} [{unit}]" if unit else header)
        lines.append("# units: " + ", ".join(units))
        for line in self.provenance.splitlines():
            lines.append(("# " + line).rstrip())
        lines.append(",".join(headers))
        data = [self.time] + list(self._columns.values())
        for i in range(self.time.size):
            lines.append(",".join(_fmt(conv(col[i])) for conv, col in zip(converters, data)))
        return "\n".join(lines) + "\n"

    def to_csv(self, path) -> Path:
        """Write :meth:`to_csv_text` to ``path``; returns the path."""
        path = Path(path)
        path.write_text(self.to_csv_text(), encoding="utf-8", newline="\n")
        return path


def _fmt(x: float) -> str:
    # 10 significant digits: exact for the rounded values the generators ship,
    # and free of binary noise such as 89.99999999999997 from K -> degC.
    text = f"{float(x):.10g}"
    return "0" if text == "-0" else text


def _is_temperature(name: str) -> bool:
    return name.startswith("T_") or name.startswith("T:")


def _file_column(key: str):
    """(header, internal -> file converter, unit label) for writing column ``key``."""
    if key == "N":
        return "N", (lambda x: x), "rpm"
    if key == "torque":
        return "torque", (lambda x: x), "N m"
    if key == "speed":
        return "speed_kmh", (lambda x: x * 3.6), "km/h"
    if key in HELD_COLUMNS:
        return key, (lambda x: x), "0/1" if key != "gear" else "-"
    if _is_temperature(key):
        return key, (lambda x: x - KELVIN), "degC"
    return key, (lambda x: x), ""


#: Units a file's time column may carry in its header, ``time [ms]``: factor to seconds.
TIME_UNITS = {"s": 1.0, "sec": 1.0, "ms": 1e-3, "min": 60.0, "h": 3600.0}
_HEADER_UNIT = re.compile(r"^(.*?)\s*[\[(]\s*([^\])]+?)\s*[\])]\s*$")
#: Units accepted in a drive cycle's headers, per internal column (factor to the internal unit; None: as is).
_COLUMN_UNITS = {
    "time_s": TIME_UNITS,
    "N": {"rpm": None, "rev/min": None, "1/min": None, "min^-1": None, "min-1": None},
    "torque": {"n m": None, "nm": None, "n.m": None, "n*m": None, "n·m": None},
    "speed": {"km/h": 1 / 3.6, "kmh": 1 / 3.6, "kph": 1 / 3.6, "m/s": None},
}


def split_header_unit(header: str) -> tuple[str, str | None]:
    """(name, unit) of a header written ``name [unit]`` or ``name (unit)``; unit None without one."""
    m = _HEADER_UNIT.match(header.strip())
    return (m.group(1).strip(), m.group(2).strip()) if m else (header.strip(), None)


def time_factor(unit: str | None, where: str, header: str) -> float:
    """Seconds per unit of a time column's header unit (``s`` without one); an error naming the cell otherwise."""
    if unit is None:
        return 1.0
    k = TIME_UNITS.get(unit.strip().lower())
    if k is None:
        raise MeasurementError(f"time column {header!r}: unit {unit!r} is not a time unit; use one of "
                               f"{', '.join(TIME_UNITS)}", where)
    return k


def _with_unit(header: str, where: str):
    """(internal name, converter) of a header that may carry a unit in brackets, the unit checked."""
    base, unit = split_header_unit(header)
    if unit is None:
        return ("time_s", None) if header.lower() in _TIME_ALIASES else _internal_column(header)
    if base.lower() in _TIME_ALIASES:
        k = time_factor(unit, where, header)
        return "time_s", (None if k == 1.0 else (lambda x, k=k: x * k))
    if _is_temperature(base):
        u = unit.replace("°", "deg").lower()
        if u in ("degc", "c"):
            return base, lambda x: x + KELVIN
        if u == "k":
            return base, None
        raise MeasurementError(f"column {header!r}: unit {unit!r}; a temperature is in degC or K", where)
    key, conv = _internal_column(base)
    table = _COLUMN_UNITS.get(key)
    if table is None:
        return key, conv  # a column of its own: its unit is the user's
    u = unit.lower().replace("\u00a0", " ").strip()  # a no-break space from a spreadsheet export
    spelt = next((x for x in (u, u.replace(" ", "")) if x in table), None)
    if spelt is None:
        raise MeasurementError(f"column {header!r}: unit {unit!r} is not one of {', '.join(table)}", where)
    k = table[spelt]
    if k is None or conv is not None:  # as is, or the name already says its unit (speed_kmh)
        return key, conv
    return key, (lambda x, k=k: x * k)


def _internal_column(header: str):
    """(internal name, file -> internal converter) for a header read from a file."""
    low = header.lower()
    if low in _N_ALIASES:
        return "N", None
    if low in _TORQUE_ALIASES:
        return "torque", None
    if low in ("speed_kmh", "speed_km_h", "v_kmh"):
        return "speed", lambda x: x / 3.6
    if low in ("speed_ms", "speed_m_s", "v_ms"):
        return "speed", None
    if _is_temperature(header):
        if header.endswith("_K"):
            return header[:-2], None
        base = header[:-5] if header.endswith("_degC") else header
        return base, lambda x: x + KELVIN
    return header, None


# ---------------------------------------------------------------------------
# CSV parsing with errors that name file and line
# ---------------------------------------------------------------------------

_META = re.compile(r"^(name|phases|interpolation|units)\s*:\s*(.*)$")


def _parse_cycle_text(text: str, where: str, name, required, default_name: str, keep=None) -> DriveCycle:
    meta_name, meta_phases, meta_interp, provenance = None, None, {}, []
    header, header_line, rows = None, None, []
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("#"):
            if header is not None:
                continue  # a comment among the data rows is ignored
            body = line[1:]
            body = (body[1:] if body.startswith(" ") else body).rstrip()  # keep the text's indentation
            m = _META.match(body.strip())
            if m:
                key, value = m.group(1), m.group(2).strip()
                if key == "name":
                    meta_name = value
                elif key == "phases":
                    meta_phases = _parse_phases(value, f"{where} line {lineno}")
                elif key == "interpolation":
                    meta_interp = _parse_interpolation(value, f"{where} line {lineno}")
            elif not body.lower().startswith(_FORMAT_LINE):
                provenance.append(body)
            continue
        fields = next(csv.reader([line]))
        if header is None:
            header, header_line = _check_header(fields, line, f"{where} line {lineno}"), lineno
            continue
        if len(fields) != len(header):
            hint = (" (a decimal comma? use '.' for decimals and ',' between columns)"
                    if len(fields) > len(header) else "")
            raise MeasurementError(f"row has {len(fields)} fields but the header has {len(header)}{hint}",
                                   f"{where} line {lineno}")
        rows.append((lineno, fields))
    if header is None:
        raise MeasurementError("no header row: the first non-comment line must name the columns, "
                               "e.g. time_s,N,torque", where)

    # Map headers to internal names; check the required ones before reading numbers.
    mapped = []
    for h in header:
        mapped.append(_with_unit(h, f"{where} line {header_line}"))
    names = [m[0] for m in mapped]
    dup = sorted({n for n in names if names.count(n) > 1 and (keep is None or n in keep or n == "time_s")})
    if dup:
        raise MeasurementError(f"columns {', '.join(repr(d) for d in dup)} appear more than once "
                               f"(after unit aliases: header {', '.join(header)})", f"{where} line {header_line}")
    missing = [c for c in ("time_s",) + tuple(required) if c not in names]
    if missing:
        raise MeasurementError(
            f"missing column(s) {', '.join(repr(m) for m in missing)}; found {', '.join(header)}. "
            f"A drive cycle needs time_s [s], N [rpm] and torque [N m]", f"{where} line {header_line}")
    if len(rows) < 2:
        raise MeasurementError(f"needs at least 2 data rows, found {len(rows)}", where)

    phase_col = names.index("phase") if "phase" in names else None
    skip = {i for i, n in enumerate(names) if keep is not None and n not in keep and n != "time_s"}
    skip.discard(phase_col)
    data = {n: np.empty(len(rows)) for i, n in enumerate(names) if i != phase_col and i not in skip}
    labels = []
    for r, (lineno, fields) in enumerate(rows):
        for i, (cell, (key, _)) in enumerate(zip(fields, mapped)):
            cell = cell.strip()
            if i == phase_col:
                labels.append(cell)
                continue
            if i in skip:
                continue
            if not cell:
                raise MeasurementError(f"empty cell in column {header[i]!r}", f"{where} line {lineno}")
            try:
                x = float(cell)
            except ValueError:
                raise MeasurementError(f"{cell!r} in column {header[i]!r} is not a number",
                                       f"{where} line {lineno}") from None
            if not math.isfinite(x):
                raise MeasurementError(f"{cell!r} in column {header[i]!r} is not a finite number "
                                       f"(NaN and inf are not allowed; fill or remove the row)",
                                       f"{where} line {lineno}")
            data[key][r] = x

    t = data.pop("time_s")
    t_conv = dict(mapped).get("time_s")
    if t_conv is not None:
        t = t_conv(t)
    if t[0] != 0.0:
        raise MeasurementError(f"the first time is {_fmt(t[0])} s: a drive cycle starts at 0 s (subtract "
                               f"{_fmt(t[0])} s from the time column, or add a row at 0 s)", f"{where} line {rows[0][0]}")
    for r in range(1, t.size):
        if t[r] <= t[r - 1]:
            kind = "repeats" if t[r] == t[r - 1] else "is less than"
            raise MeasurementError(f"time_s {_fmt(t[r])} {kind} the previous row's {_fmt(t[r - 1])}: times must "
                                   f"increase strictly (remove duplicates, sort the rows)",
                                   f"{where} line {rows[r][0]}")
    if "N" in data and np.any(data["N"] < 0):
        r = int(np.argmax(data["N"] < 0))
        raise MeasurementError(f"engine speed N = {_fmt(data['N'][r])} rpm is negative", f"{where} line {rows[r][0]}")
    if "engine_on" in data and not np.all(np.isin(data["engine_on"], (0.0, 1.0))):
        r = int(np.argmax(~np.isin(data["engine_on"], (0.0, 1.0))))
        raise MeasurementError(f"engine_on = {_fmt(data['engine_on'][r])} must be 0 or 1", f"{where} line {rows[r][0]}")
    for key, conv in mapped:
        if conv is not None and key in data and key != "time_s":
            data[key] = conv(data[key])

    phases = meta_phases or ()
    if phase_col is not None:
        phases = []
        for r, label in enumerate(labels):
            if r == 0 or label != labels[r - 1]:
                if phases:
                    phases[-1][2] = t[r]
                phases.append([label, t[r], t[-1]])
        phases = [tuple(p) for p in phases if p[0]]
    try:
        return DriveCycle(name or meta_name or default_name, t, data, phases=phases,
                          provenance="\n".join(provenance), interpolation=meta_interp)
    except MeasurementError:
        raise
    except ThermographError as exc:
        raise MeasurementError(exc.message, where) from None


def _check_header(fields, line, where):
    names = [f.strip() for f in fields]
    if len(names) == 1:
        for sep, label in ((";", "semicolon"), ("\t", "tab"), ("|", "'|'")):
            if sep in line:
                raise MeasurementError(f"the header is one column {line!r}: the file looks {label}-separated; "
                                       f"thermograph reads comma-separated files (save as 'CSV, comma "
                                       f"delimited')", where)
    if all(_is_number(n) for n in names):
        raise MeasurementError("no header row: the first non-comment line must name the columns, "
                               "e.g. time_s,N,torque", where)
    if any(not n for n in names):
        raise MeasurementError(f"empty column name in the header {line!r}", where)
    return names


def _is_number(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def _parse_phases(value, where):
    phases = []
    for part in filter(None, (p.strip() for p in value.split(";"))):
        bits = part.split()
        try:
            label, start, end = " ".join(bits[:-2]), float(bits[-2]), float(bits[-1])
        except (ValueError, IndexError):
            raise MeasurementError(f"phase {part!r} is not 'LABEL START END' (seconds), "
                                   f"e.g. '# phases: UDC1 0 195; EUDC 780 1180'", where) from None
        if not label:
            raise MeasurementError(f"phase {part!r} has no label", where)
        phases.append((label, start, end))
    return phases


def _parse_interpolation(value, where):
    out = {}
    for part in filter(None, (p.strip() for p in value.split(";"))):
        bits = part.split()
        if len(bits) != 2 or bits[1] not in INTERPOLATIONS:
            raise MeasurementError(f"interpolation {part!r} is not 'COLUMN linear|previous'", where)
        key = _internal_column(bits[0])[0]
        out[key] = bits[1]
    return out
