"""What ``thermograph compare`` and ``thermograph diagnose`` do, for the command line (which holds no logic)."""

from __future__ import annotations

import sys
from pathlib import Path

from thermograph.compile import compile_graph
from thermograph.errors import ThermographError
from thermograph.validate.compare import compare
from thermograph.validate.measurements import known_signals, read_measurements
from thermograph.validate.report import (comparison_document, diagnosis_document, prediction_misses, write_html,
                                        write_json)


def _say(quiet: bool, text: str) -> None:
    if not quiet:
        print(f"thermograph: {text}", file=sys.stderr)


def _table(doc_errors: dict) -> str:
    lines = [f"  {'signal':24s} {'RMSE':>9s} {'bias':>9s} {'noise':>8s} {'RMSE/noise':>10s}"]
    for s, e in doc_errors.items():
        o = e["overall"]

        def f(v, w=9):
            return f"{v:{w}.3g}" if v is not None else " " * (w - 1) + "-"
        lines.append(f"  {s + ' [' + e['unit'] + ']':24s} {f(o['rmse'])} {f(o['bias'])} {f(o['noise_floor'], 8)} "
                     f"{f(o['rmse_over_noise'], 10)}")
    return "\n".join(lines)


def run_compare(graph, measurements, out, cycle=None, start=None, quiet=False, source=None,
                ignore_unknown=False, fuel_density=None) -> int:
    """``thermograph compare``: run the model on the measured test; write comparison.json and comparison.html.

    ``source`` is the workbook's path (with the measurement and cycle files, never overwritten by an output)."""
    from thermograph.files import refuse_overwriting_inputs
    refuse_overwriting_inputs(out, ("comparison.json", "comparison.html", "timeseries.csv"),
                              [source, measurements, cycle])
    model = compile_graph(graph)
    meas = read_measurements(measurements, known_signals(model), ignore_unknown=ignore_unknown,
                             fuel_density=fuel_density)
    cmp = compare(model, meas, cycle=cycle, start=start)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    doc = comparison_document(cmp)
    r = doc["run"]
    _say(quiet, f"the model ran on {r['inputs']} from a {r['start']} start, test cell at {r['ambient_degC']:g} degC")
    doc["warnings"] = meas.notes + _measured_beyond_rated(graph, meas) + doc["warnings"]
    for w in doc["warnings"]:
        print(f"thermograph: warning: {w}", file=sys.stderr)
    write_json(out / "comparison.json", doc)
    write_html(out / "comparison.html", doc, cmp, f"thermograph compare: {graph.name}")
    cmp.result.to_csv(out / "timeseries.csv")
    if not quiet:
        print(_table(doc["errors"]))
    _say(quiet, f"outputs in {out}/ (comparison.json, comparison.html, timeseries.csv)")
    return 0


def _measured_beyond_rated(graph, meas) -> list[str]:
    """Where measured speed and torque leave the workbook's rated range (Operating max_speed_rpm, max_torque_Nm)."""
    from thermograph.engine.cycles import DriveCycle, beyond_rated
    op = graph.metadata.get("operating", {})
    cols = {k: meas.inputs[k] for k in ("N", "torque") if k in meas.inputs}
    if not cols or meas.time.size < 2:
        return []
    return beyond_rated(DriveCycle("measured", meas.time, cols), op.get("max_speed_rpm"), op.get("max_torque_Nm"),
                        subject="the measured test has")


def _patched_path(source: str, out: Path, n: int, force: bool = False) -> Path:
    """Where ``--apply n`` writes its workbook: never the input; an existing one only with ``force``."""
    stem = Path(source).stem if source != "demo" else "demo"
    path = out / f"{stem}_with_candidate_{n}.xlsx"
    if source != "demo" and path.resolve() == Path(source).resolve():
        raise ThermographError("the patched workbook would overwrite the input; choose another --out",
                               location=str(path))
    if path.exists() and not force:
        raise ThermographError("the patched workbook exists; pass --force to overwrite it or choose another --out",
                               location=str(path))
    return path


def run_diagnose(graph, source: str, measurements, out, apply=None, cycle=None, start=None, quiet=False,
                 force=False, scheduler=None, n_workers=2, ignore_unknown=False,
                 fuel_density=None) -> int:
    """``thermograph diagnose``: compare, localise, discover; with ``apply`` add candidate N and re-run.

    ``force`` lets ``--apply`` replace an earlier patched workbook in ``out`` (never the input);
    ``scheduler`` and ``n_workers`` say where the fits' batches run (see
    :func:`~thermograph.validate.diagnose.diagnose`).
    """
    from thermograph.validate.diagnose import apply_candidate, diagnose
    from thermograph.validate.effects import combined
    from thermograph.files import refuse_overwriting_inputs
    out = Path(out)
    # checked before the diagnosis (a minute on VIPER), not after it
    refuse_overwriting_inputs(out, ("diagnosis.json", "diagnosis.html"), [source, measurements, cycle])
    path = _patched_path(source, out, apply, force) if apply is not None else None
    # the engine with every candidate effect at null: the diagnosis compiles the same graph (a cache hit then)
    model = compile_graph(combined(graph)[0])
    meas = read_measurements(measurements, known_signals(model), ignore_unknown=ignore_unknown,
                             fuel_density=fuel_density)
    where = {None: "", "serial": "", "local": f" on a local Dask cluster of {n_workers} workers"}.get(
        scheduler, f" on the Dask cluster at {scheduler}")
    _say(quiet, f"diagnosing {graph.name} against {meas.source} ({', '.join(meas.signals)}){where} ...")
    d = diagnose(graph, meas, cycle=cycle, start=start, scheduler=scheduler, n_workers=n_workers)
    out.mkdir(parents=True, exist_ok=True)
    applied, after_cmp = None, None
    if apply is not None:
        if path.exists():  # force (checked above): the earlier patched workbook goes
            path.unlink()
        applied = apply_candidate(d, apply, path)
        after_cmp = applied.comparison
    doc = diagnosis_document(d, applied)
    doc["warnings"] = meas.notes + _measured_beyond_rated(graph, meas) + doc["warnings"]
    if applied is not None:
        doc["applied"]["prediction_misses"] = prediction_misses(doc, d, apply)
    write_json(out / "diagnosis.json", doc)
    write_html(out / "diagnosis.html", doc, d.comparison, f"thermograph diagnose: {graph.name}", diagnosis=d,
               after_cmp=after_cmp)
    if not quiet:
        print(_table(doc["errors_before"]))
    for w in doc["warnings"]:  # before the verdict: a start that does not match the test is no missing effect
        # what the reader did with the file is said as it is; a mismatch of the test is one the candidates fit too
        tail = "" if w in meas.notes else "; the candidates below fit that misfit too"
        print(f"thermograph: warning: {w}{tail}", file=sys.stderr)
    if not quiet:
        print(f"verdict: {d.verdict}")
        for c in doc["candidates"][:5]:
            pars = ", ".join(f"{p['name']} = {p['value']:.4g}" + (" [at its bound]" if p["at_bound"] else "")
                             for p in c["parameters"])
            print(f"  {c['rank']}. {'PASS' if c['passes'] else '    '} {c['effect']} ({pars}); "
                  f"gain {c['criteria']['ic_gain']:.1f}")
        if applied is not None:
            print(f"applied candidate {apply}: {applied.title}")
            for r in doc["applied"]["errors"]:
                print(f"  {r['signal']:24s} RMSE {r['rmse_before']:.3g} -> {r['rmse_after']:.3g} "
                      f"(noise floor {r['noise_floor']:.3g})")
            misses = doc["applied"]["prediction_misses"]
            if misses:
                print(f"  the re-run of the patched engine differs from the fit's prediction: {', '.join(misses)}; "
                      f"the verdict's RMSEs are predictions, these are the engine's", file=sys.stderr)
            if applied.workbook is None:
                print("  (workbook writing is not available in this version: the rows are in diagnosis.json)")
    _say(quiet, f"outputs in {out}/ (diagnosis.json, diagnosis.html"
                + (f", {Path(applied.workbook).name}" if applied is not None and applied.workbook else "") + ")")
    return 0


__all__ = ["run_compare", "run_diagnose"]
