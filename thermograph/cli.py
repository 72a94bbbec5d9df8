"""The ``thermograph`` command line (DESIGN.md: the contract users and scripts rely on).

No logic lives here: it parses arguments, calls the layers, writes files, and
turns every :class:`~thermograph.errors.ThermographError` into a
one-paragraph message with exit code 2 (``--debug`` shows the traceback).
"""

from __future__ import annotations

import argparse
import os
import re
import sys
from pathlib import Path

from thermograph.errors import ThermographError

KELVIN = 273.15
#: Longest run [s]: outputs are 1 s samples of every signal (8 h took 583 MB; 1e7 s was killed at 24 GB).
MAX_RUN_S = 5.0e5
DEFAULT_AMBIENT_DEGC = 25.0
AMBIENT_HELP = ("test cell temperature in degC for the whole run (default: the --start soak temperature, else the "
                "Operating sheet's ambient_degC); with --start, an engine restarted warmer or colder than the cell")
#: Defining cells of the items of the workbook loaded last ("node s1" -> "Nodes!A7"), so that an error found
#: later (compiling, e.g. an algebraic loop at "node s1") still names the cell.
_CELLS: dict[str, str] = {}
_ITEM_LOCATION = re.compile(r"^(node|link|flow|source|friction|parameter|signal|event|switch|input) \w+$")


WORKBOOK_HELP = "engine workbook (.xlsx), or a shipped engine by name: viper, cvh, demo"


def load_graph(source: str):
    """An engine graph from a workbook path or the name of a shipped engine (``viper``, ``cvh``, ``demo``)."""
    from thermograph.engine.sources import load_engine
    graph = load_engine(source)
    _CELLS.update(graph.metadata.get("cells", {}))  # where each Operating item sits, for error messages
    for line in graph.metadata.get("warnings", []):  # the workbook reads, but not as Excel shows it
        print(f"thermograph: warning: {line}", file=sys.stderr)
    return graph


def _schedule(model, cycle_spec: str, start: str, ambient_degC: float = DEFAULT_AMBIENT_DEGC,
              cycle_cell: str | None = None, cell_degC: float | None = None):
    """The cycle, its schedule and the start. A start in degC is a soak: the test cell at that temperature too,
    unless ``cell_degC`` (--ambient) sets the cell apart (a warm engine restarted in a 25 degC cell)."""
    from thermograph.engine.cycles import get_cycle
    from thermograph.engine.vehicle import vehicle_of
    from thermograph.simulate import Schedule
    from thermograph.simulate.results import T_MAX, T_MIN
    try:
        cycle = get_cycle(cycle_spec, vehicle=vehicle_of(model.graph))
    except ThermographError as exc:
        if cycle_cell is None:  # --cycle: the message names the cycle
            raise
        raise ThermographError(exc.message, location=f"{cycle_cell} ({exc.location})" if exc.location
                               else cycle_cell) from None
    sched = Schedule.from_cycle(cycle)
    if start in ("cold", "hot"):
        T_start, T_amb = start, float(ambient_degC) + KELVIN
    else:
        try:
            T_amb = float(start) + KELVIN
        except ValueError:
            raise ThermographError(f"--start must be cold, hot or a temperature in degC, not {start!r}") from None
        T_start = T_amb
    if cell_degC is not None:
        T_amb = float(cell_degC) + KELVIN
    for T in (T_amb, T_start):
        if isinstance(T, float) and not T_MIN <= T <= T_MAX:  # the run would break the physical bounds at t = 0
            raise ThermographError(f"the start or ambient temperature {T - KELVIN:g} degC lies outside the physical "
                                   f"bounds of a run, {T_MIN - KELVIN:g} to {T_MAX - KELVIN:g} degC")
    if "T_amb" in model.inputs and "T_amb" not in sched.signals:
        sched.signals["T_amb"] = T_amb
    return cycle, sched, T_start


def _with_cycle_boundaries(graph, cycle_spec: str, cycle_cell: str | None):
    """The graph with the boundaries a cycle imposes: a ``T_coolant_imposed`` column (the ``plunge``) holds the bulk
    coolant to its trace (:func:`thermograph.studies.transforms.with_imposed_coolant`, as the bulk-vs-local study
    does). Returns the graph and the name of the imposed column, or None."""
    from thermograph.engine.cycles import get_cycle
    from thermograph.engine.vehicle import vehicle_of
    from thermograph.studies.transforms import with_imposed_coolant
    try:
        cycle = get_cycle(cycle_spec, vehicle=vehicle_of(graph))
    except ThermographError:
        return graph, None  # _schedule reports it with its cell
    if "T_coolant_imposed" not in cycle:
        return graph, None
    try:
        return with_imposed_coolant(graph), "T_coolant_imposed"
    except ThermographError as exc:
        where = cycle_cell or f"cycle {cycle_spec}"
        raise ThermographError(f"the cycle imposes the coolant temperature (T_coolant_imposed), but {exc.message}",
                               location=where) from None


def _before_the_run(args, model, cycle, sched, op, T_start, imposed) -> list[str]:
    """Refuse a run too long for the memory; say what the run will not do as the user may think: the cycle
    beyond the rated range (a warning, --quiet or not; returned for the summary's notes), nodes a soak does not
    reach, a coolant held to the cycle's trace."""
    if cycle.duration > MAX_RUN_S:  # 1 s outputs of every signal: refused before it fills the memory
        gb = cycle.duration * (len(model.observable_names) + model.n) * 8 * 3 / 1e9
        raise ThermographError(f"a run of {cycle.duration:g} s writes a 1 s sample of every signal (about {gb:.0f} GB "
                               f"in memory); runs are limited to {MAX_RUN_S:g} s ({MAX_RUN_S / 3600:.0f} h)",
                               location=cycle.name)
    from thermograph.engine.cycles import beyond_rated
    rated = beyond_rated(cycle, op.get("max_speed_rpm"), op.get("max_torque_Nm"))
    for line in rated:
        print(f"thermograph: warning: {line}", file=sys.stderr)
    if args.quiet:
        return rated
    if T_start != "hot":
        own = model.initial_overrides(sched.matrix(model.inputs, model.input_nominal, 0.0), model.switch_initial)
        if own:
            print("thermograph: nodes with their own start temperature (Nodes 'initial'), not the soak: "
                  + ", ".join(f"{k} {v - KELVIN:.1f} degC" for k, v in own.items()), file=sys.stderr)
    if imposed:
        print(f"thermograph: the cycle imposes the coolant temperature ({imposed}): the coolant follows it"
              + ("; starting fully warm at the cycle's first point (--start to change)" if not args.start else ""),
              file=sys.stderr)
    return rated


def get_cycle_point(spec: str) -> dict:
    """Inputs of a conditioning point ``fixed:RPM:NM`` (the fully warm state of a hot start)."""
    parts = str(spec).split(":")
    try:
        if parts[0] != "fixed" or len(parts) < 3:
            raise ValueError
        return {"N": float(parts[1]), "torque": float(parts[2])}
    except ValueError:
        raise ThermographError(f"a hot-start point is fixed:RPM:NM, not {spec!r}", location="Operating") from None


def cmd_run(args) -> int:
    from thermograph.compile import compile_graph
    from thermograph.report.excel import write_audit
    from thermograph.report.files import write_json
    from thermograph.report.html import run_documents, write_run_report
    from thermograph.report.summary import engine_summary
    from thermograph.simulate import simulate
    graph = load_graph(args.workbook)
    op = graph.metadata.get("operating", {})
    cycle_spec = args.cycle or op.get("cycle", "anedc")
    start = args.start or str(op.get("start", "cold"))
    graph, imposed = _with_cycle_boundaries(graph, cycle_spec, None if args.cycle else _CELLS.get("operating cycle"))
    if imposed and not args.start:
        start = "hot"  # a coolant plunge is a test of the fully warm engine (thesis Section 4.8)
    model = compile_graph(graph)
    cycle, sched, T_start = _schedule(model, cycle_spec, start, op.get("ambient_degC", DEFAULT_AMBIENT_DEGC),
                                      cycle_cell=None if args.cycle else _CELLS.get("operating cycle"),
                                      cell_degC=args.ambient)
    rated = _before_the_run(args, model, cycle, sched, op, T_start, imposed)
    if not args.quiet:
        print(f"thermograph: {graph.name}: {model.n} states, {len(model.algebraic_nodes)} algebraic nodes "
              f"({'cached' if model.info.cached else 'compiled'} in {model.info.seconds:.2f} s); "
              f"running {cycle.name} from {start}{'' if start in ('cold', 'hot') else ' degC'} ...", file=sys.stderr)
    out = _out_folder(args.out, ("timeseries.csv", "summary.json", "report.html", "audit.xlsx"),
                      (args.workbook, cycle_spec))
    from thermograph.errors import SimulationError
    hot = None
    if T_start == "hot" and imposed:
        hot = {}  # fully warm at the cycle's own first inputs, the warm coolant of its trace included
    elif T_start == "hot" and op.get("hot_start"):
        point = get_cycle_point(op["hot_start"])
        hot = {k: v for k, v in point.items() if k in model.inputs}
    from thermograph.report.progress import ProgressBar
    bar = None if args.quiet else ProgressBar(f"{graph.name} {cycle.name}")
    try:
        result = simulate(model, sched, start=T_start, hot_inputs=hot, progress=bar, method=args.method,
                          rtol=args.rtol, atol=args.atol)
    except SimulationError as exc:
        if exc.partial is not None:
            exc.partial.to_csv(out / "timeseries.csv")
            from thermograph.report.summary import fuel_loop_note
            why = fuel_loop_note(exc.partial.time, exc.partial.observables)  # a load beyond the fuel model
            raise ThermographError(f"{exc} (results up to that time are in {out / 'timeseries.csv'})"
                                   + (f". {why}" if why else "")) from None
        raise
    finally:
        if bar is not None:
            bar.close()
    summary = engine_summary(result, cycle=cycle, start=start)
    summary["guard"] = result.guard.as_dict()  # closure and physical bounds (thermograph.simulate.guard)
    summary["notes"] = [f"{line[0].upper()}{line[1:]}." for line in rated] + summary.get("notes", [])
    from thermograph.report.files import staged_outputs
    with staged_outputs(out) as stage:  # all four files or (Ctrl-C, error) the previous run's four
        result.to_csv(stage("timeseries.csv"))
        write_json(stage("summary.json"), summary)
        documents = run_documents(result)  # the page and the workbook show the same equations: made once
        write_run_report(stage("report.html"), result, summary, documents)
        write_audit(stage("audit.xlsx"), result, summary, equations=documents[1])
    for line in summary.get("cautions", []):  # --quiet or not: the numbers are less sure than they look
        print(f"thermograph: warning: {line}", file=sys.stderr)
    if not args.quiet:
        e = summary["energy"]
        print(f"thermograph: {summary['duration_s']:.0f} s in {result.stats.wall_s:.2f} s wall; energy closure "
              f"{e['closure_relative']:.2e} ({'closes' if e['closes'] else 'DOES NOT CLOSE'}); friction "
              f"{e['friction']:.1f} kJ; outputs in {out}/", file=sys.stderr)
        warm = _warm_up_line(summary)
        if warm:
            print(f"thermograph: {warm}", file=sys.stderr)
        if e.get("motoring"):
            print(f"thermograph: motored (negative brake torque) for part of the run: fuel cut off for "
                  f"{summary.get('fuel_cut_s') or 0:.0f} s, {e['motoring']:.1f} kJ from the wheels"
                  + (f", {e['vehicle_brakes']:.1f} kJ beyond the engine's drag to the vehicle's brakes"
                     if e.get("vehicle_brakes") else ""), file=sys.stderr)
    for b in summary["guard"]["bounds"]:  # a failed run says why, --quiet or not
        print(f"thermograph: physical bound violated: {b}", file=sys.stderr)
    return 0 if summary["guard"]["ok"] else 1


def _positive_int(text: str) -> int:
    """An argparse type: a whole number >= 1 (candidates are ranked from 1), checked before anything runs."""
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"expected a candidate rank 1, 2, ..., found {text!r}")
    return n


def _out_folder(out: str, names, inputs) -> Path:
    """The output folder, created; refused if it names a file, is empty, or an output would replace an input."""
    from thermograph.files import refuse_overwriting_inputs
    if not str(out).strip():
        raise ThermographError("--out is empty; name an output folder (created if missing)")
    path = Path(out)
    if path.exists() and not path.is_dir():
        raise ThermographError("--out names a file; it must be a folder (created if missing)", location=str(path))
    refuse_overwriting_inputs(path, names, [str(p) for p in inputs if p])
    missing = [p for p in (path, *path.parents) if not p.exists()]
    path.mkdir(parents=True, exist_ok=True)
    _CREATED.extend(missing)  # innermost first: removed again if the command fails before writing in them
    return path


#: Output folders the running command made (innermost first), for :func:`_remove_empty_created`.
_CREATED: list[Path] = []


def _remove_empty_created() -> None:
    """A failed or interrupted command leaves no empty output folder it made itself."""
    for p in _CREATED:
        try:
            p.rmdir()  # only if empty
        except OSError:
            break  # not empty (or not ours any more): neither are its parents to remove
    _CREATED.clear()


def _warm_up_line(summary) -> str:
    """When the first two key nodes (the coolant and the sump oil on the shipped engines) reach 90 degC."""
    nodes = (summary.get("warm_up") or {}).get("nodes", {})
    parts = []
    for name in list(nodes)[:2]:
        t = nodes[name]["reached_s"].get("90")
        parts.append(f"{name} {'not reached' if t is None else 'from the start' if t == 0 else f'after {t:.0f} s'}")
    return "90 degC: " + ", ".join(parts) if parts else ""


def cmd_equations(args) -> int:
    from thermograph.compile import balance_text, compile_graph
    from thermograph.compile.inspect import term_names, term_text
    for flag, value in (("--node", args.node), ("--term", args.term)):
        if value is not None and not value.strip():  # an empty name would print every balance
            raise ThermographError(f"{flag} needs a name; without {flag} every node's balance is printed")
    if args.node and args.term:
        raise ThermographError("--node prints a node's balance, --term one term; give one of them")
    model = compile_graph(load_graph(args.workbook))
    if args.expand and not args.term:
        raise ThermographError("--expand expands one term's correlations: give --term NAME")
    if args.term:
        text = term_text(model.system, args.term, args.format, expand=args.expand)
    else:
        terms = term_names(model.system)
        if args.node and args.node not in model.graph.nodes and args.node in terms:
            raise ThermographError(f"{args.node!r} is a {terms[args.node]}, not a node: "
                                   f"--term {args.node} prints it", location=f"node {args.node}")
        nodes = [args.node] if args.node else list(model.states + model.algebraic_nodes)
        text = "\n\n".join(balance_text(model.system, n, args.format) for n in nodes)
        also = terms.get(args.node) if args.node else None
        if also:  # the piston skirt is a node and a friction term
            text += f"\n{'%' if args.format == 'latex' else ''}  ({args.node} is also a {also}: --term {args.node})"
    try:
        print(text)
        sys.stdout.flush()
    except BrokenPipeError:  # `thermograph equations ... | head`: the reader has what it wanted
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    return 0


def cmd_compare(args) -> int:
    from thermograph.validate.commands import run_compare
    return run_compare(load_graph(args.workbook), args.measurements, args.out, args.cycle, args.start, args.quiet,
                       source=args.workbook, ignore_unknown=args.ignore_unknown, fuel_density=args.fuel_density)


def cmd_diagnose(args) -> int:
    from thermograph.validate.commands import run_diagnose
    if args.force and args.apply is None:
        raise ThermographError("--force overwrites the patched workbook of --apply; without --apply there is none")
    # --force overwrites an existing patched workbook (never the input: run_diagnose refuses that)
    return run_diagnose(load_graph(args.workbook), args.workbook, args.measurements, args.out, args.apply,
                        args.cycle, args.start, args.quiet, force=args.force,
                        scheduler=_scheduler(args), n_workers=args.workers,
                        ignore_unknown=args.ignore_unknown, fuel_density=args.fuel_density)


def cmd_new(args) -> int:
    from thermograph.sheets.template import new_workbook
    if Path(args.path).suffix.lower() != ".xlsx":  # run and equations read .xlsx only
        raise ThermographError("an engine workbook is an .xlsx file; name it so (e.g. my_engine.xlsx)",
                               location=str(args.path))
    if not Path(args.path).resolve().parent.is_dir():
        raise ThermographError("no such folder to write the workbook into", location=str(Path(args.path).parent))
    print(f"wrote {new_workbook(args.path, force=args.force)}")
    return 0


def _assignment(text: str) -> tuple[str, float]:
    """An argparse type: ``NAME=VALUE`` with a number in SI units (``BORE=0.0719``)."""
    name, sep, value = text.partition("=")
    try:
        if not sep or not name.strip():
            raise ValueError
        return name.strip(), float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE with a number in SI units (BORE=0.0719), "
                                         f"found {text!r}") from None


def cmd_generate(args) -> int:
    from thermograph.engine.generate import generate
    from thermograph.sheets.workbook import write_workbook
    if Path(args.path).suffix.lower() != ".xlsx":
        raise ThermographError("an engine workbook is an .xlsx file; name it so (e.g. my_engine.xlsx)",
                               location=str(args.path))
    graph, notes = generate(args.like, dict(args.set or []), name=args.name, cylinders=args.cylinders,
                            max_speed_rpm=args.max_speed, max_torque_Nm=args.max_torque)
    path = write_workbook(graph, args.path, force=args.force)
    from thermograph.graph.parameters import resolve
    values = resolve(graph.parameters)
    print(f"wrote {path}: {graph.name}, {values['V_SWEPT'] * 1e3:.3f} l swept, {values['M_METAL']:.1f} kg of "
          f"metal, {len(graph.nodes)} nodes")
    for line in notes:
        print(f"  {line}")
    return 0


def cmd_study(args) -> int:
    from thermograph.studies.registry import run_study
    graph = load_graph(args.workbook)
    say = None if args.quiet else (lambda text: print(f"thermograph: study run: {text}", file=sys.stderr))
    import time
    t0 = time.perf_counter()
    from thermograph.report.study_page import write_study
    results = run_study(args.name, graph, Path(args.out), progress=say, writer=write_study)
    results = results if isinstance(results, list) else [results]
    for r in results:
        print(f"{r.name}: {r.verdict}")
    if not args.quiet:
        print(f"thermograph: {len(results)} {'study' if len(results) == 1 else 'studies'} in "
              f"{time.perf_counter() - t0:.0f} s; outputs in {args.out}/", file=sys.stderr)
    return 0


def cmd_sweep(args) -> int:
    import csv
    import io
    import json
    from thermograph.compile import compile_graph
    from thermograph.simulate.sweep import held_numbers, parse_varies, sweep, validate_values
    graph = load_graph(args.workbook)
    op = graph.metadata.get("operating", {})
    start = args.start or str(op.get("start", "cold"))
    model = compile_graph(graph)
    cycle, sched, T_start = _schedule(model, args.cycle or op.get("cycle", "anedc"), start,
                                      op.get("ambient_degC", DEFAULT_AMBIENT_DEGC),
                                      cycle_cell=None if args.cycle else _CELLS.get("operating cycle"),
                                      cell_degC=args.ambient)
    if T_start == "hot":
        raise ThermographError("a sweep starts cold or from a temperature in degC (--start), not hot")
    vary = parse_varies(args.vary)
    validate_values(graph, vary)
    held = held_numbers(graph, vary)
    scheduler = _scheduler(args)
    if not args.quiet:
        if held:
            print(f"thermograph: the sweep varies {', '.join(vary)}; the workbook holds these as numbers, the same in "
                  f"every variant: {'; '.join(held)} (thermograph generate --set NAME=VALUE sizes them with it)",
                  file=sys.stderr)
        n = 1
        for v in vary.values():
            n *= len(v)
        print(f"thermograph: sweeping {n} variants of {graph.name} over {cycle.name} "
              f"({'local Dask cluster' if scheduler == 'local' else scheduler}) ...", file=sys.stderr)
    out = _out_folder(args.out, ("sweep.csv", "sweep.json"), (args.workbook, args.cycle or op.get("cycle")))
    res = sweep(model, vary, sched, start=T_start, scheduler=scheduler, n_workers=args.workers)
    from thermograph.report.files import atomic_write_text, staged_outputs
    from thermograph.simulate.guard import enforce_variants
    problems = enforce_variants(res.closure_relative, res.peak, res.final, res.states, res.variants)
    rows = res.rows()
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
    w.writeheader()
    w.writerows(rows)
    units = {k: graph.parameters[k].unit for k in vary}
    units.update({k: "degC" for k in rows[0] if k.startswith(("T_end:", "T_max:"))})
    units.update({k: "s" for k in rows[0] if k.startswith("t_90degC:")})
    units.update({"fuel_g": "g", "friction_kJ": "kJ", "closure_relative": "-"})
    doc = {"engine": graph.name, "cycle": cycle.name, "start": start, "scheduler": res.scheduler,
           "vary": {k: v.tolist() for k, v in vary.items()}, "units": {k: units[k] for k in rows[0] if k in units},
           "stats": res.stats, "held": held,
           "guard": {"ok": not problems, "problems": problems}, "variants": rows}
    with staged_outputs(out) as stage:  # both files or (Ctrl-C, error) the previous sweep's
        atomic_write_text(stage("sweep.csv"), buf.getvalue())
        atomic_write_text(stage("sweep.json"), json.dumps(doc, indent=1, default=float))
    for problem in problems:  # a failed sweep says why, --quiet or not
        print(f"thermograph: {problem}", file=sys.stderr)
    if not args.quiet:
        print(f"thermograph: {len(rows)} variants in {res.stats['wall_s']:.1f} s; worst energy closure "
              f"{res.closure_relative.max():.1e}; outputs in {out}/", file=sys.stderr)
    return 1 if problems else 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="thermograph", description="Engine thermal and friction models from a graph.")
    p.add_argument("--debug", action="store_true", help="show tracebacks of errors")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="simulate an engine over a cycle and write timeseries, summary and reports")
    r.add_argument("workbook", help=WORKBOOK_HELP)
    r.add_argument("--cycle", help="anedc, nedc, anedc-stop-start, plunge, fixed:RPM:NM:SECONDS or FILE.csv")
    r.add_argument("--start", help="cold, hot or a start temperature in degC (a soak: the test cell and every node "
                                   "without its own Nodes 'initial' at that temperature, the cell unless --ambient; "
                                   "default: the workbook's Operating sheet)")
    r.add_argument("--ambient", type=float, metavar="DEGC",
                   help=AMBIENT_HELP)
    r.add_argument("--out", default="out", help="output folder (default ./out)")
    r.add_argument("--quiet", action="store_true", help="print nothing but errors")
    r.add_argument("--method", default=RUN_METHODS[0], choices=RUN_METHODS,
                   help=f"integrator (default {RUN_METHODS[0]}; scipy's {', '.join(RUN_METHODS[1:])} to cross-check)")
    r.add_argument("--rtol", type=_positive(float), help="relative tolerance (default 1e-5, scipy's methods 1e-6)")
    r.add_argument("--atol", type=_positive(float),
                   help="absolute tolerance in K (default 1e-3, scipy's methods 1e-6)")
    r.set_defaults(func=cmd_run)
    n = sub.add_parser("new", help="write a documented template engine workbook")
    n.add_argument("path", help="workbook to create (.xlsx)")
    n.add_argument("--force", action="store_true", help="overwrite an existing file")
    n.set_defaults(func=cmd_new)
    gen = sub.add_parser("generate", help="write a new engine's workbook from its main dimensions (Tables 3.1-3.2) "
                                          "on a shipped engine's circuit")
    gen.add_argument("path", help="workbook to create (.xlsx)")
    gen.add_argument("--like", default="viper", choices=("viper", "cvh"),
                     help="the shipped engine whose oil circuit, friction and combustion rows it takes (default viper)")
    gen.add_argument("--set", action="append", type=_assignment, metavar="NAME=VALUE",
                     help="a Table 3.1-3.2 variable by its PROMETS name, in SI units (BORE=0.0719, NUM_CYL=3); "
                          "repeat; the rest are the VIPER's")
    gen.add_argument("--name", help="the engine's name (default: swept volume and cylinder count)")
    gen.add_argument("--cylinders", default="single", choices=("single", "multi"),
                     help="one representative cylinder (default) or one set of elements per cylinder")
    gen.add_argument("--max-speed", type=float, metavar="RPM", help="rated speed limit [rev/min] (default: the "
                     "VIPER's mean piston speed)")
    gen.add_argument("--max-torque", type=float, metavar="NM", help="full-load torque [N m] (default: the VIPER's "
                     "full-load BMEP)")
    gen.add_argument("--force", action="store_true", help="overwrite an existing file")
    gen.set_defaults(func=cmd_generate)
    st = sub.add_parser("study", help="run one of the thesis's studies (or all) and write tables, plots and a page")
    st.add_argument("name", help="hot-vs-cold, friction-fuel, oil-heating, cooler-effectiveness, local-temperature, "
                    "ancillary-pumps, stop-start, oil-heat-sources, bulk-vs-local, warm-up-friction or all")
    st.add_argument("workbook", help=WORKBOOK_HELP)
    st.add_argument("--out", default="out", help="output folder (default ./out; 'all' writes one folder per study)")
    st.add_argument("--quiet", action="store_true", help="print nothing but the verdicts and errors")
    st.set_defaults(func=cmd_study)
    sw = sub.add_parser("sweep", help="run every combination of some parameters' values (vectorised batches, "
                        "fanned out with Dask)")
    sw.add_argument("workbook", help=WORKBOOK_HELP)
    sw.add_argument("--vary", action="append", required=True, metavar="NAME=START:STOP:COUNT",
                    help="a base parameter and its evenly spaced values (repeat for a grid)")
    _dask_options(sw)
    sw.add_argument("--cycle", help="as for run (default: the workbook's)")
    sw.add_argument("--start", help="cold or a start temperature in degC, every node and the test cell at it "
                                    "(default: the workbook's)")
    sw.add_argument("--ambient", type=float, metavar="DEGC", help=AMBIENT_HELP)
    sw.add_argument("--out", default="out", help="output folder for sweep.csv and sweep.json (default ./out)")
    sw.add_argument("--quiet", action="store_true", help="print nothing but errors")
    sw.set_defaults(func=cmd_sweep)
    e = sub.add_parser("equations", help="print node energy balances exactly as compiled")
    e.add_argument("workbook", help=WORKBOOK_HELP)
    e.add_argument("--node", help="one node's balance (default: every node's)")
    e.add_argument("--term", help="one friction term, link, source, flow or signal by name (P:piston_skirt, "
                                  "m_fuel): its expression and what it uses")
    e.add_argument("--expand", action="store_true", help="with --term: also the expression with its correlation "
                                                          "calls expanded (the correlations' constants, as compiled)")
    e.add_argument("--format", choices=("text", "latex"), default="text",
                   help="plain text (default) or LaTeX, the terms' labels in %% comments")
    e.set_defaults(func=cmd_equations)
    for name, func, text in (("compare", cmd_compare, "hold the model against measurements: errors, noise floors, "
                              "residual plots"),
                             ("diagnose", cmd_diagnose, "compare, find where the model fails and which effect "
                              "is missing; --apply N adds candidate N")):
        c = sub.add_parser(name, help=text)
        c.add_argument("workbook", help=WORKBOOK_HELP)
        c.add_argument("--measurements", required=True, help="measurement file (.csv or .xlsx)")
        c.add_argument("--out", default="out", help="output folder (default ./out)")
        c.add_argument("--cycle", help="cycle of the test when the file has no N and torque columns")
        c.add_argument("--start", help="cold, hot or a start temperature in degC of every node; the test cell "
                                       "stays at the file's ambient (default: the file's start, else cold)")
        c.add_argument("--quiet", action="store_true", help="print nothing but errors")
        c.add_argument("--ignore-unknown", action="store_true", help="drop the file's columns that are no signal "
                       "of the model (a test bed's other channels) instead of refusing them")
        c.add_argument("--fuel-density", type=float, metavar="KG_PER_L", help="the fuel's density, to read a "
                       "volumetric meter's fuel column (fuel [l/h], ml/min) as the model's mass flow")
        if name == "diagnose":
            c.add_argument("--apply", type=_positive_int, metavar="N", help="add ranked candidate N (1, 2, ...) to "
                           "a new workbook and re-run")
            c.add_argument("--force", action="store_true", help="with --apply: overwrite an existing patched "
                           "workbook in --out (never the input workbook)")
            _dask_options(c)
        c.set_defaults(func=func)
    return p


#: ``simulate``'s methods, written out so that building the parser does not import scipy (0.4 s for
#: every command); tests/cli checks them against thermograph.simulate.run.METHODS.
RUN_METHODS = ("ROS34PW2", "BDF", "Radau", "LSODA")


def _scheduler(args) -> str | None:
    """Where the batches run: --serial, --scheduler ADDRESS, else a local Dask cluster, or (Dask not installed,
    an install without the [dask] extra) here, one batch after the other, with a note saying so."""
    if args.serial:
        return "serial"
    if args.scheduler:
        return args.scheduler  # asked for: an error if Dask is missing
    import importlib.util
    if importlib.util.find_spec("distributed") is None:
        if not args.quiet:
            print("thermograph: Dask is not installed (pip install 'thermograph[dask]' for a local cluster): "
                  "running the batches here, one after the other", file=sys.stderr)
        return "serial"
    return "local"


def _positive(kind):
    """An argparse type: a number of ``kind`` above 0 (a tolerance, a count of workers), else argparse's exit 2."""
    def parse(text: str):
        try:
            x = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {'a whole number' if kind is int else 'a number'}, "
                                             f"got {text!r}") from None
        if not x > 0:
            raise argparse.ArgumentTypeError(f"must be above 0, got {text!r}")
        return x
    return parse


def _dask_options(p) -> None:
    """Where the batches run: the options ``sweep`` and ``diagnose`` share."""
    p.add_argument("--scheduler", help="address of an existing Dask scheduler (default: a local cluster)")
    p.add_argument("--serial", action="store_true", help="no Dask: run the batches one after the other here")
    p.add_argument("--workers", type=_positive(int), default=2, help="workers of the local cluster (default 2)")


def _with_cell(exc: ThermographError) -> str:
    """The error's text, its location prefixed with the workbook cell of the item it names (if known)."""
    loc = exc.location or ""
    if _ITEM_LOCATION.match(loc) and loc in _CELLS:
        return f"{_CELLS[loc]} ({loc}): {exc.message}"
    return str(exc)


def main(argv=None) -> int:
    _CELLS.clear()
    _CREATED.clear()
    parser = build_parser()
    args = parser.parse_args(argv)
    done = False
    try:
        code = args.func(args)
        done = True
        return code
    except ThermographError as exc:
        if args.debug:
            raise
        print(f"thermograph: error: {_with_cell(exc)}", file=sys.stderr)
        return 2
    except OSError as exc:  # a file or folder that cannot be read or written: the user's to fix, not a bug
        if args.debug:
            raise
        where = exc.filename if exc.filename is not None else ""
        print(f"thermograph: error: {where}{': ' if where else ''}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("thermograph: interrupted", file=sys.stderr)
        return 130
    finally:
        if not done:
            _remove_empty_created()
        _CREATED.clear()


if __name__ == "__main__":
    sys.exit(main())
