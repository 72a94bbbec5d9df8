"""Bad measurement files: every error names the file and the line and/or column, through the reader and the CLI.

The reader is thermograph/validate/measurements.py; .xlsx files pass the zip checks of the engine
reader (sheets.workbook.check_archive) before openpyxl.
"""

import re
import zipfile

import pytest

from corpus_builders import assert_user_error, run_cli
from thermograph.errors import MeasurementError
from thermograph.validate.measurements import read_measurements

KNOWN = {"T:coolant", "T:sump", "N", "torque", "T_amb", "fuel", "FMEP:total"}


def _text(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _bytes(tmp_path, name, data):
    p = tmp_path / name
    p.write_bytes(data)
    return p


CASES = [
    # (id, file name, content (str: UTF-8 text, bytes: as is), regex after the file name)
    ("non-monotonic times", "m.csv", "time_s,T:coolant\n0,20\n2,21\n1,22\n",
     r" line 4: time 1 s is less than the previous row's 2 s: times must increase strictly"),
    ("duplicate times", "m.csv", "time_s,T:coolant\n0,20\n1,21\n1,22\n",
     r" line 4: time 1 s repeats the previous row's 1 s"),
    ("NaN-only column", "m.csv", "time_s,T:sump\n0,NaN\n1,\n2,nan\n",
     r": the file has no measured signals"),  # the empty column is dropped (a note), and nothing is left
    ("unknown signal name", "m.csv", "time_s,T:coolnt\n0,1\n1,2\n",
     r" line 1, column B \(T:coolnt\): unknown signal 'T:coolnt'; did you mean T:coolant\?"),
    ("semicolons and commas", "m.csv", "time_s;T:coolant\n0;20,5\n1;21,5,3\n",
     r" line 3, column B \(T:\w+\): '21,5,3' is not a number"),
    ("NUL bytes", "m.csv", b"time_s,T:coolant\n0,20\x00\x00\n1,21\n", r": the file is not text \(it holds NUL bytes\)"),
    ("empty file", "m.csv", "", r": no header row: the first non-comment line must name the columns"),
    ("only comments", "m.csv", "# cycle: anedc\n# start: cold\n", r": no header row"),
    ("header without data", "m.csv", "time_s,T:coolant\n", r": needs at least 2 data rows, found 0"),
    ("no time column", "m.csv", "T:coolant,T:sump\n20,21\n21,22\n", r" line 1: no time column: name one of time_s"),
    ("one signal twice", "m.csv", "time_s,T:coolant,coolant_temp\n0,1,2\n1,2,3\n",
     r" line 1, column C \(coolant_temp\): 'coolant_temp' and 'T:coolant' are both the signal T:coolant"),
    ("empty time cell", "m.csv", "time_s,T:coolant\n0,1\n,2\n", r" line 3, column A \(time_s\): empty time cell"),
    ("infinite value", "m.csv", "time_s,T:coolant\n0,inf\n1,2\n", r" line 2, column B \(T:coolant\): 'inf' is "
                                                                  r"infinite"),
    ("unknown unit", "m.csv", "time_s,T:coolant [furlong]\n0,1\n1,2\n",
     r" line 1, column B \(T:coolant \[furlong\]\): unknown unit 'furlong' for T:coolant"),
    ("ragged row", "m.csv", "time_s,T:coolant\n0,20\n1,21,5\n", r" line 3: row has 3 fields"),
    ("non-numeric cell", "m.csv", "time_s,T:coolant\n0,20\n1,2o.5\n",
     r" line 3, column B \(T:coolant\): '2o.5' is not a number"),
    ("binary junk", "m.csv", bytes(range(256)) * 4, r": the file is not text \(it holds NUL bytes\)"),
    ("corrupt xlsx", "m.xlsx", b"PK\x03\x04 not really a zip" * 8, r": not a readable \.xlsx workbook"),
    ("empty xlsx", "m.xlsx", b"", r": not a readable \.xlsx workbook"),
]


def _write(tmp_path, name, content):
    return _text(tmp_path, name, content) if isinstance(content, str) else _bytes(tmp_path, name, content)


@pytest.mark.parametrize("name, content, pattern", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_measurement_file(tmp_path, name, content, pattern):
    path = _write(tmp_path, name, content)
    with pytest.raises(MeasurementError) as info:
        read_measurements(path, KNOWN)
    assert re.match(re.escape(str(path)) + pattern, str(info.value)), str(info.value)


@pytest.mark.parametrize("encoding", ["utf-16", "utf-32", "latin-1", "cp1252"])
def test_other_encodings_read_as_the_utf8_file(tmp_path, encoding):
    # Excel's "Unicode text" (UTF-16 with a byte-order mark) and an older logger's Windows-1252 degree sign
    text = "time_s,T:coolant [\u00b0C]\n0,20\n1,21\n"
    m = read_measurements(_bytes(tmp_path, "m.csv", text.encode(encoding)), KNOWN)
    assert list(m.signals["T:coolant"]) == [293.15, 294.15]


def test_missing_measurement_file(tmp_path):
    with pytest.raises(MeasurementError, match=r"nothere.csv: no such measurement file"):
        read_measurements(tmp_path / "nothere.csv", KNOWN)


@pytest.mark.parametrize("case", ["non-monotonic times", "semicolons and commas", "NUL bytes", "empty file"])
def test_bad_measurement_file_through_the_cli(tmp_path, capsys, case):
    # against the small corpus engine (compiles in a blink), whose nodes are m1, m2, sump, gallery
    from corpus_builders import workbook
    _, name, content, pattern = next(c for c in CASES if c[0] == case)
    content = content.replace("T:coolant", "T:sump") if isinstance(content, str) else content
    path = _write(tmp_path, name, content)
    out = tmp_path / "out"
    code, err = run_cli(["compare", str(workbook(tmp_path)), "--measurements", str(path), "--out", str(out),
                         "--quiet"], capsys)
    assert_user_error(code, err, "^" + re.escape(str(path)) + pattern)
    assert not out.exists() or not any(out.iterdir())  # nothing written


def test_measurement_xlsx_zip_bomb_is_refused_before_inflating(tmp_path, monkeypatch):
    # [Content_Types].xml of 32 MiB of zeros (about 32 KiB deflated, 1000:1): openpyxl reads it whole
    path = tmp_path / "bomb.xlsx"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        with z.open("[Content_Types].xml", "w") as fh:
            block = bytes(2**24)
            for _ in range(2):
                fh.write(block)
    opened = []
    real_open = zipfile.ZipFile.open

    def spy(self, name, *args, **kwargs):
        opened.append(getattr(name, "filename", name))
        return real_open(self, name, *args, **kwargs)
    monkeypatch.setattr(zipfile.ZipFile, "open", spy)
    with pytest.raises(MeasurementError, match=r"bomb.xlsx: .*zip bomb"):
        read_measurements(path, KNOWN)
    assert opened == []  # refused from the zip directory alone


def test_the_archive_check_speaks_the_measurement_reader_s_error(tmp_path):
    from thermograph.sheets.workbook import check_archive
    path = tmp_path / "bomb.xlsx"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("[Content_Types].xml", bytes(8 * 2**20))  # 8 MiB of zeros: about 1000:1, over the 200:1 limit
    with pytest.raises(MeasurementError, match=r"bomb.xlsx: member \[Content_Types\].xml compresses \d+:1"):
        check_archive(path, MeasurementError)


def test_compare_reads_a_volumetric_fuel_meter_with_its_density(tmp_path, capsys):
    from pathlib import Path
    viper = Path(__file__).parents[2] / "engines" / "viper.xlsx"  # the corpus engine has no fuel model
    path = _text(tmp_path, "m.csv", "time_s,T:sump,fuel [l/h]\n" +
                 "".join(f"{t},{20 + t / 10:.2f},3.6\n" for t in range(0, 120, 10)))
    out = tmp_path / "out"
    base = ["compare", str(viper), "--measurements", str(path), "--out", str(out), "--quiet",
            "--cycle", "fixed:2000:30:120", "--start", "20"]
    code, err = run_cli(base, capsys)
    assert_user_error(code, err, "^" + re.escape(str(path)) + r" line 1, column C \(fuel \[l/h\]\): 'l/h' is a "
                                                             r"volume flow.*--fuel-density KG_PER_L")
    assert not out.exists() or not any(out.iterdir())
    import json
    bias = {}
    for density in ("0.745", "0.8"):
        code, err = run_cli(base + ["--fuel-density", density], capsys)
        assert code == 0, err
        bias[density] = json.loads((out / "comparison.json").read_text())["errors"]["fuel"]["overall"]["bias"]
    # 3.6 l/h is 1 ml/s: the denser fuel is 0.055 g/s more measured, so the model's bias falls by that
    assert bias["0.745"] - bias["0.8"] == pytest.approx(0.055, abs=1e-9)
