"""Fuzzing the readers: whatever a cell or a measurement file holds, the answer is a result or an error of the
documented family (ThermographError), never another exception and never a hang.

Bounded for CI: a fixed number of examples, derandomised (the same examples every run) unless
THERMOGRAPH_FUZZ_RANDOM is set, and a deadline per example. THERMOGRAPH_FUZZ_EXAMPLES scales them.
"""

import os
import tempfile
from datetime import timedelta
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from openpyxl.utils.exceptions import IllegalCharacterError

from corpus_builders import cell, workbook
from thermograph.errors import ThermographError
from thermograph.sheets.workbook import read_workbook
from thermograph.validate.measurements import read_measurements

EXAMPLES = int(os.environ.get("THERMOGRAPH_FUZZ_EXAMPLES", "150"))
DERANDOMIZE = not os.environ.get("THERMOGRAPH_FUZZ_RANDOM")
KNOWN = {"T:coolant", "T:sump", "N", "torque", "T_amb", "fuel", "FMEP:total"}

# pieces of measurement files: headers, separators, numbers, gaps, comments, units, stray characters
_PIECES = st.sampled_from(["time_s", "T:coolant", "T:sump", "coolant_temp", "N", "torque", "fuel_kg_h", "FMEP (bar)",
                           "T_amb [K]", "T:nosuch", ",", ",", ",", ";", "\t", "\n", "\n", "\r\n", "0", "1", "2.5",
                           "-3", "1e400", "nan", "NaN", "inf", "", " ", "#", "# cycle: anedc", "# start: hot",
                           "# ambient_degC: x", "# phases: a 0 1; b", "\"", "'", "\ufeff", "\x00", "é", "°C", "[", "]"])
_FILES = st.lists(_PIECES, max_size=60).map("".join)


@settings(max_examples=EXAMPLES, deadline=timedelta(seconds=1), derandomize=DERANDOMIZE,
          suppress_health_check=[HealthCheck.too_slow])
@given(text=_FILES, raw=st.booleans(), data=st.binary(max_size=64))
def test_measurement_reader_answers_in_the_family(text, raw, data):
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "m.csv"
        p.write_bytes(data + text.encode("utf-8") if raw else text.encode("utf-8"))
        try:
            m = read_measurements(p, KNOWN)
        except ThermographError as exc:
            assert exc.location or "m.csv" in str(exc), str(exc)  # the file (and line) it is about
        else:  # what is read keeps the documented shape: strictly increasing times, one value per time
            assert np.all(np.diff(m.time) > 0) and all(len(v) == len(m.time) for v in m.signals.values())


# what users type into cells: numbers, formulas, names, shares, units, junk
_CELL = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**20, 10**20), st.booleans(), st.none(),
    st.lists(st.sampled_from(["=", "C_m", "R_wall", "m1", "m2", "air", "T_m1", "T_air", "N", "0.5", "1e-3", "-",
                              "+", "*", "/", "^", "(", ")", ",", ":", ";", "%", "<", ">", "=", "SQRT(", "IF(", "MAX(",
                              "PI()", "EXP(", " ", "kg", "__", ".", "'", "\"", "#REF!", "A1"]), max_size=25)
    .map("".join),
    st.text(max_size=30))
# (sheet, row, column) cells of the base workbook across the column kinds: formula, number, name, node, shares, enum
_WHERE = st.sampled_from([("Parameters", 3, 1), ("Parameters", 2, 0), ("Nodes", 2, 4), ("Nodes", 2, 1),
                          ("Nodes", 3, 3), ("Links", 2, 4), ("Links", 3, 3), ("Flows", 2, 3), ("Sources", 2, 2),
                          ("Friction", 2, 3), ("Friction", 2, 1), ("Inputs", 2, 2), ("Operating", 3, 1)])


# a workbook is written and read per example (about 0.25 s): fewer examples than the formula fuzz
@settings(max_examples=max(EXAMPLES // 6, 10), deadline=timedelta(seconds=3), derandomize=DERANDOMIZE,
          suppress_health_check=[HealthCheck.too_slow])
@given(where=_WHERE, value=_CELL)
def test_workbook_reader_answers_in_the_family(where, value):
    sheet, row, col = where
    if isinstance(value, str) and value.startswith("=") and len(value) == 1:
        value = "=="  # openpyxl cannot store a lone '=' formula; keep the example meaningful
    with tempfile.TemporaryDirectory() as d:
        try:
            path = workbook(Path(d), cell(sheet, row, col, value))
        except (ValueError, TypeError, IllegalCharacterError):  # openpyxl refuses to store the value itself
            return
        try:
            g = read_workbook(path)
        except ThermographError as exc:
            # a bad cell is named: the error says where (a sheet and cell, or the row's item), not only what
            assert exc.location or "!" in str(exc), str(exc)
        else:
            g.validate()  # what the reader accepts is a graph the compiler may take
