"""No lost data: every writer goes through a temporary file and a rename, inputs are never overwritten,
``new`` and ``diagnose --apply`` refuse to overwrite without ``--force``, and Ctrl-C leaves no half-written files.
"""

import builtins
import json
import os
import signal
import subprocess
import sys

import pytest

from corpus_builders import assert_user_error, run_cli, workbook
from thermograph.errors import ThermographError, WorkbookError

OLD = b"the previous, complete file\n"
CYCLE = "fixed:1500:40:60"


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """A short run of the corpus engine and its summary (what ``thermograph run`` writes)."""
    from thermograph.cli import _schedule, load_graph
    from thermograph.compile import compile_graph
    from thermograph.report.summary import engine_summary
    from thermograph.simulate import simulate
    g = load_graph(str(workbook(tmp_path_factory.mktemp("engine"))))
    model = compile_graph(g)
    cycle, sched, T0 = _schedule(model, CYCLE, "20")
    result = simulate(model, sched, start=T0)
    return g, result, engine_summary(result, cycle=cycle, start="20")


def _writers(run):
    from thermograph.report.excel import write_audit
    from thermograph.report.files import write_json
    from thermograph.report.html import write_run_report
    from thermograph.sheets.template import new_workbook
    from thermograph.sheets.workbook import write_workbook
    from thermograph.validate.report import atomic_write
    from thermograph.validate.report import write_json as write_validate_json
    g, result, summary = run
    return {
        "timeseries.csv": lambda p: result.to_csv(p),
        "summary.json": lambda p: write_json(p, summary),
        "report.html": lambda p: write_run_report(p, result, summary),
        "audit.xlsx": lambda p: write_audit(p, result, summary),
        "diagnosis.json": lambda p: write_validate_json(p, {"verdict": "x"}),
        "diagnosis.html": lambda p: atomic_write(p, "<p>x</p>"),
        "patched.xlsx": lambda p: write_workbook(g, p, force=True),
        "new.xlsx": lambda p: new_workbook(p, force=True),
    }


WRITERS = ["timeseries.csv", "summary.json", "report.html", "audit.xlsx", "diagnosis.json", "diagnosis.html",
           "patched.xlsx", "new.xlsx"]


@pytest.mark.parametrize("name", WRITERS)
def test_an_interrupted_writer_keeps_the_previous_file(tmp_path, monkeypatch, run, name):
    target = tmp_path / name
    target.write_bytes(OLD)
    opened = []
    real_open = builtins.open

    def spy_open(file, mode="r", *args, **kwargs):
        if any(c in mode for c in "wax+"):
            opened.append(os.path.abspath(file))
        return real_open(file, mode, *args, **kwargs)

    def interrupted(src, dst):
        raise KeyboardInterrupt  # Ctrl-C at the last moment, just before the rename
    monkeypatch.setattr(builtins, "open", spy_open)
    monkeypatch.setattr(os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        _writers(run)[name](target)
    assert target.read_bytes() == OLD  # the previous file, complete
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]  # the temporary file is gone
    assert str(target) not in opened  # the target itself was never opened for writing


@pytest.mark.parametrize("name", WRITERS)
def test_a_writer_replaces_the_file_whole(tmp_path, run, name):
    target = tmp_path / name
    target.write_bytes(OLD)
    _writers(run)[name](target)
    assert target.read_bytes() != OLD and target.stat().st_size > 0
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]


def test_measurement_writer_is_atomic(tmp_path, monkeypatch):
    import numpy as np
    from thermograph.validate.measurements import Measurements
    m = Measurements(np.array([0.0, 1.0]), {"T:coolant": np.array([293.15, 294.15])})
    target = tmp_path / "m.csv"
    target.write_bytes(OLD)
    monkeypatch.setattr(os, "replace", lambda a, b: (_ for _ in ()).throw(KeyboardInterrupt))
    real = type(target).write_text

    def interrupted_write(self, *args, **kwargs):
        real(self, "time_s,T:coo")  # a half-written file, then Ctrl-C
        raise KeyboardInterrupt
    monkeypatch.setattr(type(target), "write_text", interrupted_write)
    with pytest.raises(KeyboardInterrupt):
        m.to_csv(target)
    assert target.read_bytes() == OLD


def test_new_refuses_to_overwrite_without_force(tmp_path, capsys):
    path = tmp_path / "mine.xlsx"
    path.write_bytes(OLD)
    code, err = run_cli(["new", str(path)], capsys)
    assert_user_error(code, err, r"mine.xlsx: the file exists; pass --force to overwrite it")
    assert path.read_bytes() == OLD
    assert run_cli(["new", str(path), "--force"], capsys)[0] == 0
    import openpyxl
    assert "Nodes" in openpyxl.load_workbook(path).sheetnames


def test_run_outputs_are_a_set_an_interrupted_run_keeps_the_previous_set(tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    engine = workbook(tmp_path)
    assert run_cli(["run", str(engine), "--cycle", CYCLE, "--start", "20", "--out", str(out), "--quiet"], capsys)[0] == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert sorted(before) == ["audit.xlsx", "report.html", "summary.json", "timeseries.csv"]
    assert json.loads(before["summary.json"])["guard"]["ok"] is True

    import thermograph.report.excel as excel

    def ctrl_c(*args, **kwargs):
        raise KeyboardInterrupt  # after timeseries.csv, summary.json and report.html of the new run are written
    monkeypatch.setattr(excel, "write_audit", ctrl_c)
    code, err = run_cli(["run", str(engine), "--cycle", "fixed:2000:60:30", "--start", "20", "--out", str(out),
                         "--quiet"], capsys)
    assert code == 130 and err == "thermograph: interrupted\n"
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before  # not a mix of two runs


# The child of the Ctrl-C test: thermograph's own command line, with the rename of each finished output into the
# staging area held until the signal comes, so that the signal lands while outputs are being written (a file
# written, the others not, none renamed) however loaded the machine is.
_HELD_AT_STAGING = """
import os, sys, time
real = os.replace
def held(src, dst):
    real(src, dst)
    if ".staged" in os.fspath(dst):
        print("staged " + os.path.basename(os.fspath(dst)), file=sys.stderr, flush=True)
        time.sleep(60)
os.replace = held
from thermograph.cli import main
sys.exit(main(sys.argv[1:]))
"""


def test_ctrl_c_during_a_run(tmp_path):
    # a subprocess and a real SIGINT while the outputs are being written: the folder keeps the previous run's set
    engine = workbook(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    for name in ("timeseries.csv", "summary.json", "report.html", "audit.xlsx"):
        (out / name).write_bytes(OLD)

    def as_from_a_shell():  # Ctrl-C as a terminal gives it: the test runner's own SIGINT state not inherited
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    proc = subprocess.Popen([sys.executable, "-c", _HELD_AT_STAGING, "run", str(engine), "--cycle",
                             "fixed:1500:40:2000", "--start", "20", "--out", str(out)],
                            stderr=subprocess.PIPE, text=True, cwd=tmp_path, preexec_fn=as_from_a_shell)
    lines = []
    try:
        for line in proc.stderr:
            lines.append(line)
            if line.startswith("staged "):
                proc.send_signal(signal.SIGINT)
                break
        rest = proc.stderr.read()
        code = proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert any(x.startswith("staged ") for x in lines), lines + [rest]  # the signal came while writing
    assert code == 130, lines + [rest]
    assert rest == "thermograph: interrupted\n"  # one line, no traceback
    assert sorted(p.name for p in out.iterdir()) == ["audit.xlsx", "report.html", "summary.json", "timeseries.csv"]
    assert all((out / n).read_bytes() == OLD for n in ("timeseries.csv", "summary.json", "report.html", "audit.xlsx"))


def test_ctrl_c_while_simulating_writes_nothing(tmp_path, capsys, monkeypatch):
    import thermograph.simulate as sim

    def ctrl_c(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(sim, "simulate", ctrl_c)
    out = tmp_path / "out"
    code, err = run_cli(["run", str(workbook(tmp_path)), "--cycle", CYCLE, "--out", str(out), "--quiet"], capsys)
    assert code == 130 and err == "thermograph: interrupted\n"
    assert not out.exists() or list(out.iterdir()) == []


def test_diagnose_passes_force_and_the_scheduler_through(tmp_path, capsys, monkeypatch):
    import thermograph.validate.commands as commands
    calls = []

    def record(graph, source, measurements, out, apply=None, cycle=None, start=None, quiet=False, force=False,
               scheduler=None, n_workers=2, ignore_unknown=False, fuel_density=None):
        calls.append((force, scheduler, n_workers))
        return 0
    monkeypatch.setattr(commands, "run_diagnose", record)
    engine = str(workbook(tmp_path))
    base = ["diagnose", engine, "--measurements", "m.csv", "--apply", "1"]
    for extra in (["--force"], [], ["--serial"], ["--scheduler", "tcp://10.0.0.1:8786", "--workers", "3"]):
        assert run_cli(base + extra, capsys)[0] == 0
    # a local Dask cluster by default (issue 8), --serial for none, an address for an existing one
    assert calls == [(True, "local", 2), (False, "local", 2), (False, "serial", 2), (False, "tcp://10.0.0.1:8786", 3)]


def test_the_patched_workbook_never_overwrites(tmp_path, run):
    from thermograph.validate.commands import _patched_path
    from thermograph.validate.report import write_patched_workbook
    g = run[0]
    existing = tmp_path / "engine_with_candidate_1.xlsx"
    existing.write_bytes(OLD)
    with pytest.raises(WorkbookError, match=r"engine_with_candidate_1.xlsx: the file exists; pass force=True "
                                            r"\(--force\) to overwrite it"):
        write_patched_workbook(g, existing)
    assert existing.read_bytes() == OLD
    # the input itself, reached through a link in the output folder, is refused whatever --force says
    src = tmp_path / "engine.xlsx"
    src.write_bytes(OLD)
    out = tmp_path / "out"
    out.mkdir()
    (out / "engine_with_candidate_2.xlsx").symlink_to(src)
    with pytest.raises(ThermographError, match=r"the patched workbook would overwrite the input"):
        _patched_path(str(src), out, 2)
    assert src.read_bytes() == OLD


def test_outputs_the_file_system_refuses_are_user_errors(tmp_path, capsys):
    a_file = tmp_path / "afile"
    a_file.write_bytes(OLD)
    code, err = run_cli(["run", str(workbook(tmp_path)), "--cycle", CYCLE, "--out", str(a_file), "--quiet"], capsys)
    assert_user_error(code, err, r"afile: --out names a file; it must be a folder")
    assert a_file.read_bytes() == OLD
    code, err = run_cli(["new", str(tmp_path / "nodir" / "x.xlsx")], capsys)
    assert_user_error(code, err, r"nodir: no such folder to write the workbook into")


def test_any_os_error_is_a_message_not_a_traceback(tmp_path, capsys, monkeypatch):
    import thermograph.sheets.template as template

    def disk_full(path, force=False):
        raise OSError(28, "No space left on device", str(path))
    monkeypatch.setattr(template, "new_workbook", disk_full)
    code, err = run_cli(["new", str(tmp_path / "x.xlsx")], capsys)
    assert_user_error(code, err, r"x.xlsx: No space left on device$")
