"""Broken workbook files: empty, corrupt, truncated, not a workbook, zip bombs, huge formulas.

Each answers with exit code 2 and a message naming the file (or the cell), in bounded time and
memory: a zip bomb is refused from its zip directory, before anything is inflated.
"""

import struct
import time
import zipfile
import zlib

import pytest

from corpus_builders import assert_user_error, cell, run_cli, workbook
from thermograph.errors import WorkbookError
from thermograph.sheets import workbook as wbmod
from thermograph.sheets.formula_syntax import MAX_LENGTH
from thermograph.sheets.workbook import read_workbook


def _run(path, capsys):
    return run_cli(["equations", str(path)], capsys)


def test_empty_file(tmp_path, capsys):
    path = tmp_path / "empty.xlsx"
    path.write_bytes(b"")
    code, err = _run(path, capsys)
    assert_user_error(code, err, r"^\S*empty.xlsx: not a readable .xlsx workbook \(a zip archive\)")


def test_text_file_named_xlsx(tmp_path, capsys):
    path = tmp_path / "notes.xlsx"
    path.write_text("name,value\nC_m,1000\n", encoding="utf-8")
    code, err = _run(path, capsys)
    assert_user_error(code, err, r"^\S*notes.xlsx: not a readable .xlsx workbook")


def test_corrupt_file(tmp_path, capsys):
    good = workbook(tmp_path).read_bytes()
    path = tmp_path / "corrupt.xlsx"
    # flip bytes in the middle of the compressed members: the directory is intact, the data is not
    middle = len(good) // 3
    path.write_bytes(good[:middle] + bytes(b ^ 0x5A for b in good[middle:middle + 200]) + good[middle + 200:])
    code, err = _run(path, capsys)
    assert_user_error(code, err, r"^\S*corrupt.xlsx: (the workbook cannot be opened|not a readable)")


def test_truncated_file(tmp_path, capsys):
    good = workbook(tmp_path).read_bytes()
    path = tmp_path / "truncated.xlsx"
    path.write_bytes(good[: int(len(good) * 0.9)])  # the zip directory is at the end: it is cut off
    code, err = _run(path, capsys)
    assert_user_error(code, err, r"^\S*truncated.xlsx: not a readable .xlsx workbook")


def test_zip_that_is_not_a_workbook(tmp_path, capsys):
    path = tmp_path / "archive.xlsx"
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("readme.txt", "hello")
    code, err = _run(path, capsys)
    assert_user_error(code, err, r"^\S*archive.xlsx: the workbook cannot be opened")


def test_a_folder_named_xlsx(tmp_path, capsys):
    (tmp_path / "folder.xlsx").mkdir()
    code, err = _run(tmp_path / "folder.xlsx", capsys)
    assert_user_error(code, err, r"^\S*folder.xlsx: no such workbook")


def _deflated_zeros(n_bytes: int, chunk: int = 16 * 2**20) -> tuple[bytes, int]:
    """Raw deflate of ``n_bytes`` zeros, made in chunks (never holding them all), and their CRC-32."""
    comp = zlib.compressobj(9, zlib.DEFLATED, -15)
    zero = bytes(chunk)
    parts, crc, left = [], 0, n_bytes
    while left:
        block = zero[: min(chunk, left)]
        parts.append(comp.compress(block))
        crc = zlib.crc32(block, crc)
        left -= len(block)
    parts.append(comp.flush())
    return b"".join(parts), crc


def _zip_with_member(path, name: str, data: bytes, crc: int, declared_size: int):
    """A one-member zip written by hand, whose directory declares ``declared_size`` uncompressed bytes."""
    fname = name.encode()
    local = struct.pack("<4s5H3L2H", b"PK\x03\x04", 20, 0, 8, 0, 0, crc, len(data), declared_size, len(fname), 0)
    central = struct.pack("<4s6H3L5H2L", b"PK\x01\x02", 20, 20, 0, 8, 0, 0, crc, len(data), declared_size,
                          len(fname), 0, 0, 0, 0, 0, 0)
    offset_cd = len(local) + len(fname) + len(data)
    end = struct.pack("<4s4H2LH", b"PK\x05\x06", 0, 0, 1, 1, len(central) + len(fname), offset_cd, 0)
    path.write_bytes(local + fname + data + central + fname + end)


@pytest.fixture(scope="module")
def zeros_256mib():
    # 256 MiB of zeros deflate to about 256 KiB (1030:1): a small file that inflates hugely
    return _deflated_zeros(2**28)


def test_zip_bomb_is_refused_before_inflating(tmp_path, capsys, monkeypatch, zeros_256mib):
    data, crc = zeros_256mib
    path = tmp_path / "bomb.xlsx"
    _zip_with_member(path, "xl/worksheets/sheet1.xml", data, crc, 2**28)
    assert path.stat().st_size < 2**20

    def no_inflating(*args, **kwargs):
        raise AssertionError("the reader inflated a member of a zip bomb")
    monkeypatch.setattr(zipfile.ZipFile, "open", no_inflating)  # reading any member goes through ZipFile.open
    code, err = _run(path, capsys)
    # 2**28 bytes is above the 200 MiB limit of all members together
    assert_user_error(code, err, r"^\S*bomb.xlsx: the workbook unpacks to 268435456 bytes, more than the limit of "
                                 r"209715200 \(a zip bomb\?\)")


def test_zip_bomb_by_ratio(tmp_path, capsys):
    # 8 MiB of zeros in a small workbook: under the total limit, but a member over 1 MiB compressing ~1000:1 > 200:1
    data, crc = _deflated_zeros(8 * 2**20)
    path = tmp_path / "ratio.xlsx"
    _zip_with_member(path, "xl/worksheets/sheet1.xml", data, crc, 8 * 2**20)
    code, err = _run(path, capsys)
    assert_user_error(code, err, r"^\S*ratio.xlsx: member xl/worksheets/sheet1.xml compresses \d{3,}:1, more than "
                                 r"200:1 \(a zip bomb\?\)")


def test_zip_bomb_that_lies_about_its_size(tmp_path, capsys, zeros_256mib):
    # The directory says 1000 bytes; the data inflates to 256 MiB. zipfile's read() of a whole member inflates all
    # of it whatever the directory says (found by this case: 2.2 s and 256 MiB of memory; a larger bomb exhausts
    # memory). The reader now inflates members in bounded chunks first: zipfile stops at the declared size and
    # its CRC check fails before more than one chunk (1 MiB) is produced.
    import tracemalloc
    data, crc = zeros_256mib
    path = tmp_path / "liar.xlsx"
    _zip_with_member(path, "[Content_Types].xml", data, crc, 1000)
    tracemalloc.start()
    try:
        code, err = _run(path, capsys)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert_user_error(code, err, r"^\S*liar.xlsx: not a readable .xlsx workbook: a member is damaged or is larger "
                                 r"than the zip directory says \(BadZipFile: Bad CRC-32 for file '\[Content_Types\]")
    assert peak < 32 * 2**20, peak  # a few chunks at most, never the 256 MiB


def test_formula_longer_than_excel_allows(tmp_path, capsys):
    huge = "=" + "+".join(["C_m"] * (MAX_LENGTH // 4 + 10))
    code, err = _run(workbook(tmp_path, cell("Parameters", 3, 1, huge)), capsys)
    assert_user_error(code, err, rf"^Parameters!B3, character {MAX_LENGTH + 1}: the formula is {len(huge)} "
                                 rf"characters long; Excel's limit is {MAX_LENGTH}")


def test_huge_formula_within_the_limits_gives_the_right_value(tmp_path):
    # 880 terms C_m/1500 (7919 characters, under Excel's 8192): the sum is 880/1500 C_m exactly
    terms = "+".join(["C_m/1500"] * 880)
    assert len(terms) < MAX_LENGTH
    t0 = time.perf_counter()
    g = read_workbook(workbook(tmp_path, cell("Parameters", 3, 1, "=(" + terms + ")*1.5/10000")))
    from thermograph.graph.parameters import resolve
    assert resolve(g.parameters)["R_wall"] == pytest.approx(880 * 1000 / 1500 * 1.5 / 10000, rel=1e-12)
    assert time.perf_counter() - t0 < 30.0  # hang guard


def test_deeply_nested_formula_is_refused_with_its_cell(tmp_path, capsys):
    deep = "=" + "(" * 200 + "C_m" + ")" * 200
    code, err = _run(workbook(tmp_path, cell("Parameters", 3, 1, deep)), capsys)
    assert_user_error(code, err, r"^Parameters!B3, character \d+: more than 64 nested")


def test_too_many_rows(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(wbmod, "MAX_ROWS", 5)  # the base Parameters and Nodes sheets have 6 rows
    code, err = _run(workbook(tmp_path), capsys)
    assert_user_error(code, err, r"^Parameters: 2 problems .*\n  - Parameters: 6 rows, more than the limit of 5\n"
                                 r"  - Nodes: 6 rows")


def test_read_workbook_raises_the_family(tmp_path):
    path = tmp_path / "empty.xlsx"
    path.write_bytes(b"")
    with pytest.raises(WorkbookError, match=r"empty.xlsx: not a readable"):
        read_workbook(path)
