"""Compare, localise, discover: the diagnosis of a model against measurements, and applying its answer.

:func:`diagnose` holds an engine graph against a measured test and returns a
:class:`Diagnosis`: the errors before, where the model fails, every candidate
(library effects, sensor models, the generic heat and friction terms found by
sparse regression) fitted and scored, the ranking, ambiguities with the
experiment that would separate them, and a one-line verdict that may well be
"nothing significant is missing". :func:`apply_candidate` adds a ranked
candidate to the engine as ordinary rows, re-runs it and reports the errors
before and after, signal by signal. The diagnosis sees the base engine and the
measurements only.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from thermograph.compile import compile_graph
from thermograph.engine.vehicle import vehicle_of
from thermograph.errors import ThermographError
from thermograph.validate import localise, ranking
from thermograph.validate.batch import BLOCK, Batch
from thermograph.validate.compare import Comparison, compare, metrics_document, setup_for
from thermograph.validate.discovery import (GenericFriction, GenericHeat, friction_drivers, friction_heat_shares,
                                            friction_power_series, heat_drivers, stepwise)
from thermograph.validate.effects import combined
from thermograph.validate.fitting import (Evaluator, LibraryCandidate, fit_all, linear_fit, screen, screen_collect,
                                          screen_items)
from thermograph.validate.measurements import Measurements
from thermograph.validate.roles import resolve_roles
from thermograph.validate.sensors import sensor_candidates

KELVIN = 273.15
#: Experiments tried to separate two ambiguous candidates (besides measuring more signals).
SEPARATING = ("fixed:1500:20:1800", "fixed:3000:80:1800", "anedc@0", "hot:anedc")
#: Noise assumed for signals not measured yet (thermocouple, FMEP, fuel share).
ASSUMED_NOISE = {"T": 1.0, "FMEP": 10.0, "fuel": 0.03}
#: "Beyond the noise" for the verdict: RMSE over noise floor overall, or in one phase or stage.
MISFIT_OVERALL, MISFIT_CELL = 1.3, 2.0
#: Engines with more state nodes than this get the full generic driver set only at the most likely nodes.
NODE_SHORTLIST = 8


@dataclass
class Diagnosis:
    """Everything :func:`diagnose` found (see :func:`document` for its JSON form)."""

    graph: object
    comparison: Comparison
    data: object
    fits: dict
    scores: dict
    order: list
    localisation: dict
    ambiguous: list
    separating: dict | None
    significant: bool
    verdict: str
    summary: list
    skipped: dict
    after: dict = field(default_factory=dict)
    timings: dict = field(default_factory=dict)

    def candidate(self, n: int):
        """The ``n``-th ranked fit (1-based)."""
        if not 1 <= n <= len(self.order):
            raise ThermographError(f"there is no candidate {n}: the diagnosis ranked {len(self.order)} "
                                   f"(1 to {len(self.order)})")
        return self.fits[self.order[n - 1]]


def _after_metrics(cmp: Comparison, fit) -> dict:
    """Errors of a fitted candidate at the measurement samples (its batched outputs interpolated)."""
    from thermograph.validate import metrics
    out = {}
    grid = cmp.setup.grid
    for s in cmp.signals:
        m = np.interp(cmp.measurements.time, grid, fit.outputs[s]) if fit.outputs is not None else None
        if m is None:
            continue
        m[cmp.measurements.time > grid[-1] + 1e-9] = np.nan
        out[s] = metrics.table(cmp.measurements.signals[s], m, cmp.noise[s])
    return out


def _discover(model, power_of_fmep, ev, data, screened_singles, singles, has_fmep):
    """Sparse regression per node (and for friction) on the single-driver screening columns."""
    r = resolve_roles(model.graph)
    node_scores = []
    best_heat = None
    for node, cands in singles["heat"].items():
        G = np.stack([screened_singles[c.key][2][:, 0] for c in cands], axis=1)
        lo = np.array([c.lower()[0] for c in cands])
        hi = np.array([c.upper()[0] for c in cands])
        chosen, theta, ic = stepwise(G, ev.r0, lo, hi, data)
        region = r.region(model.graph, node)
        node_scores.append({"node": node, "region": region, "ic_gain": float(ic),
                            "drivers": [cands[j].drivers[0].label for j in chosen],
                            "theta": [float(x) for x in theta]})
        if chosen and (best_heat is None or ic > best_heat[2]):
            best_heat = (node, [cands[j].drivers[0] for j in chosen], ic, region)
    node_scores.sort(key=lambda d: -d["ic_gain"])
    out = []
    if best_heat is not None and best_heat[2] > 0:
        node, drivers = best_heat[0], best_heat[1]
        cols = [c for c in singles["heat"][node] if c.drivers[0] in drivers]
        out.append((GenericHeat(node, drivers, best_heat[3]), cols))
    fric = None
    if has_fmep:
        best = None
        for dest, cands in singles["friction"].items():
            if not cands:
                continue
            G = np.stack([screened_singles[c.key][2][:, 0] for c in cands], axis=1)
            lo = np.array([c.lower()[0] for c in cands])
            hi = np.array([c.upper()[0] for c in cands])
            chosen, theta, ic = stepwise(G, ev.r0, lo, hi, data)
            if chosen and (best is None or ic > best[2]):
                best = (dest, chosen, ic, theta, cands)
        if best is not None:
            dest, chosen, ic, theta, cands = best
            fric = {"ic_gain": float(ic), "drivers": [cands[j].drivers[0].label for j in chosen],
                    "theta": [float(x) for x in theta], "heat_to": dest}
            if ic > 0:
                out.append((GenericFriction([cands[j].drivers[0] for j in chosen], cands[0].shares, power_of_fmep),
                            [cands[j] for j in chosen]))
    return out, node_scores, fric


def diagnose(graph, meas: Measurements, cycle=None, start=None, effects=None, generic: bool = True,
             sensors: bool = True, separate: bool = True, calibration: bool = True, scheduler: str | None = None,
             n_workers: int = 2, chunk: int | None = None) -> Diagnosis:
    """Hold ``graph`` against ``meas``: compare, localise, discover (see the module docstring).

    Parameters
    ----------
    graph
        The base engine graph (from its workbook).
    meas
        The measurements.
    cycle, start
        How the test was run when the file does not say (see :func:`~thermograph.validate.compare.setup_for`).
    effects
        Library effects to consider (default all).
    generic, sensors, calibration
        Include the generic candidates, the sensor models, the calibration test.
    separate
        Simulate the experiments that would separate ambiguous candidates.
    scheduler, n_workers
        ``None``/``"serial"``: every batch in this process; ``"local"``: a Dask
        LocalCluster of ``n_workers`` processes; an address: an existing Dask cluster.
        The fits' batches are cut into chunks of columns that run as tasks.
    chunk
        Columns per chunk (default 256 serial, 64 on a cluster so that a fit's few
        hundred columns make several tasks). The chunks are part of what is computed
        (a chord iteration converges per chunk): a serial run with the same ``chunk``
        gives the same numbers as a distributed one.
    """
    client = cluster = None
    if scheduler not in (None, "serial"):
        from thermograph.simulate.sweep import dask_client
        client, cluster = dask_client(scheduler, n_workers)
    try:
        return _diagnose(graph, meas, cycle, start, effects, generic, sensors, separate, calibration, client,
                         chunk or (DASK_CHUNK if client is not None else BLOCK))
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()


#: Columns per task when the batches run on a Dask cluster.
DASK_CHUNK = 64


def _diagnose(graph, meas, cycle, start, effects, generic, sensors, separate, calibration, client, chunk):
    import time
    tm = {}
    t0 = time.perf_counter()
    sup, used, skipped = combined(graph, effects)
    model = compile_graph(sup)
    tm["compile_s"] = time.perf_counter() - t0
    setup = setup_for(meas, graph, cycle, start)
    cmp = compare(model, meas, setup=setup)
    data = cmp.data()
    tm["compare_s"] = time.perf_counter() - t0 - tm["compile_s"]
    nulls = {p.name: p.null for _, params in used for p in params}
    run = cmp.result
    power_of_fmep = friction_power_series(model, run)
    lib = [LibraryCandidate(e, graph, params) for e, params in used]
    cands_sensor = sensor_candidates(data.signals, setup.h) if sensors else []
    effect_params = {p.name for _, params in used for p in params}
    cals = localise.calibration_candidates(model, exclude=effect_params) if calibration else []
    singles = {"heat": {}, "friction": {}}
    if generic and any(s.startswith("FMEP:") for s in data.signals):
        r = resolve_roles(graph)
        for label, shares in (("as the model's friction", friction_heat_shares(model)),
                              ("into the sump oil", {r.sump: 1.0} if r.sump else None)):
            if shares:
                singles["friction"][label] = [GenericFriction([d], shares, power_of_fmep)
                                              for d in friction_drivers(model, run, nulls)]
    probes = {}
    shortlist = generic and len(model.states) > NODE_SHORTLIST
    if shortlist:  # a constant heat at every state node: the full generic driver sets go where it explains most
        probes = {nd: GenericHeat(nd, [d for d in heat_drivers(model, run, nd, nulls) if d.label == "constant"], "")
                  for nd in model.states}
    elif generic:
        for node in model.states:
            singles["heat"][node] = [GenericHeat(node, [d], "") for d in heat_drivers(model, run, node, nulls)]
    # the first batch run integrates the base (for the defect correction) and every screening column that does
    # not depend on a screening result
    first = (lib + list(probes.values()) + [c for v in singles["heat"].values() for c in v]
             + [c for v in singles["friction"].values() for c in v] + cals)
    items, index = screen_items(first)
    batch = Batch(model, setup.schedule, setup.grid, setup.start, data.signals, setup.hot_inputs,
                  reference=run, extra=[c.variant(th) for c, th in items], chunk=chunk, executor=client)
    ev = Evaluator(batch, data)
    R = np.stack([data.residual({s: batch.extra_outputs[s][j] for s in data.signals}) for j in range(len(items))]) \
        if items else np.zeros((0, ev.r0.size))
    screened = screen_collect(first, items, index, R, ev.r0)
    tm["batch_setup_s"] = time.perf_counter() - t0 - sum(tm.values())
    chi0 = float(ev.r0 @ ev.r0)
    n = int(data.mask().sum())
    if shortlist:
        nodes = sorted(model.states, key=lambda nd: screened[probes[nd].key][1])[:NODE_SHORTLIST]
        # a measured node is always searched: its thermocouple (and its nodal energy residual) sees the heat there
        # first, while a constant heat probe may favour an unmeasured neighbour (the oil pan for the sump oil)
        nodes += [s[2:] for s in data.signals if s.startswith("T:") and s[2:] in model.states and s[2:] not in nodes]
        for node in nodes:
            singles["heat"][node] = [GenericHeat(node, [d], "") for d in heat_drivers(model, run, node, nulls)]
        screened.update(screen([c for v in singles["heat"].values() for c in v], ev))
    tm["screen_s"] = time.perf_counter() - t0 - sum(tm.values())

    gen, node_scores, fric = _discover(model, power_of_fmep, ev, data, screened, singles,
                                       any(s.startswith("FMEP:") for s in data.signals)) if generic else ([], [], None)
    for gc, cols in gen:  # their linear screening from the single-driver columns
        G = np.stack([screened[c.key][2][:, 0] for c in cols], axis=1)
        th, chi = linear_fit(G, ev.r0, gc.lower(), gc.upper())
        screened[gc.key] = (th, chi, G)
    cands = lib + cands_sensor + [gc for gc, _ in gen]
    fits = fit_all(cands, ev, screened)
    tm["fit_s"] = time.perf_counter() - t0 - sum(tm.values())
    n_eff = ranking.common_n_eff(fits, ev.r0, data)
    scores = {k: ranking.score(f, ev.r0, data, chi0, n_eff) for k, f in fits.items()}
    order = ranking.rank(fits, scores)
    amb = ranking.ambiguous_with(order, fits, scores, ev.r0)
    tm["rank_s"] = time.perf_counter() - t0 - sum(tm.values())

    loc = {"error_map": localise.error_map(cmp), "trends": localise.driver_trends(cmp, data, batch.base),
           "nodal": {k: {kk: vv for kk, vv in v.items() if kk != "series"} for k, v in
                     localise.nodal_residuals(cmp, data).items()},
           "nodes": node_scores, "friction": fric}
    n_eff0 = _n_eff(ev.r0, data)
    if calibration:
        loc["calibration"] = localise.calibration_test(cals, screened, ev.r0, n, n_eff0)
    loc["excess"] = {"chi2": chi0, "n": n, "n_eff": n_eff0}
    significant = bool(order) and scores[order[0]].passes
    sep = None
    if significant and amb and separate:
        sep = separating_experiment(graph, fits[order[0]], fits[amb[0][0]], setup, data)
    tm["localise_s"] = time.perf_counter() - t0 - sum(tm.values())
    after = {k: _after_metrics(cmp, fits[k]) for k in order[:5] if fits[k].outputs is not None}
    diag = Diagnosis(graph, cmp, data, fits, scores, order, loc, amb, sep, significant, "", [], skipped, after, tm)
    diag.verdict, diag.summary = words(diag)
    return diag


def _n_eff(r0, data):
    from thermograph.validate.fitting import effective_n
    return effective_n(r0, data)[0]


# ------------------------------------------------------------------------------------------------ experiments
def _experiment_schedule(spec: str, ambient: float, vehicle=None):
    from thermograph.engine.cycles import get_cycle
    from thermograph.simulate import Schedule
    start = "cold"
    T_amb = ambient
    name = spec
    if spec.startswith("hot:"):
        start, name = "hot", spec[4:]
    if "@" in name:
        name, deg = name.split("@")
        T_amb = float(deg) + KELVIN
    cyc = get_cycle(name, vehicle=vehicle)
    sched = Schedule.from_cycle(cyc)
    sched.signals["T_amb"] = T_amb
    return sched, cyc.t_end, start if start == "hot" else T_amb


def separating_experiment(graph, fit_a, fit_b, setup, data) -> dict:
    """Which test tells two fitted candidates apart: an extra signal on this test, or another test.

    Both candidates are applied with their fitted values and simulated; the
    separation of a signal is the RMS of the difference of their predictions over
    the noise a test bed would have on it (:data:`ASSUMED_NOISE`).
    """
    from thermograph.simulate import simulate
    models = []
    for fit in (fit_a, fit_b):
        c = fit.candidate
        if c.kind == "sensor":
            models.append(None)
            continue
        g = c.patch(graph, fit.values()).apply(graph)
        models.append(compile_graph(g))

    def noise_of(name, v):
        if name.startswith("T:"):
            return ASSUMED_NOISE["T"]
        if name.startswith("FMEP:"):
            return ASSUMED_NOISE["FMEP"]
        if name == "fuel":
            return ASSUMED_NOISE["fuel"] * max(float(np.mean(np.abs(v))), 1e-9)
        return None

    def separation(ra, rb):
        best = {}
        for name, va in ra.items():
            if name not in rb:
                continue
            sig = noise_of(name, va)
            if sig is None:
                continue
            if name.startswith("T:") and name[2:] in graph.nodes and graph.nodes[name[2:]].kind == "boundary":
                continue
            best[name] = float(np.sqrt(np.mean((va - rb[name]) ** 2)) / sig)
        return best

    tests = []
    if all(m is not None for m in models):
        specs = [("this test, more signals", setup.schedule, setup.t_end, setup.start)]
        for spec in SEPARATING:
            sched, t_end, st = _experiment_schedule(spec, setup.ambient, vehicle_of(graph))
            specs.append((spec, sched, t_end, st))
        for label, sched, t_end, st in specs:
            try:
                runs = [simulate(m, sched, t_end, start=st, output_dt=5.0, rtol=1e-6, atol=1e-6,
                                 hot_inputs=setup.hot_inputs) for m in models]
            except ThermographError:
                continue
            sep = separation(runs[0].observables, runs[1].observables)
            if label == "this test, more signals":
                sep = {k: v for k, v in sep.items() if k not in data.signals}
            if sep:
                top = max(sep, key=sep.get)
                tests.append({"experiment": label, "signal": top, "separation": sep[top]})
    else:
        tests.append({"experiment": "check the sensor: a calibration bath or a second thermocouple beside it",
                      "signal": (fit_a if fit_a.candidate.kind == "sensor" else fit_b).candidate.signals[0],
                      "separation": None})
    tests.sort(key=lambda d: -(d["separation"] or 0))
    return {"between": [fit_a.candidate.key, fit_b.candidate.key], "tests": tests,
            "best": tests[0] if tests else None}


# ------------------------------------------------------------------------------------------------ words
def _fmt_values(fit) -> str:
    parts = []
    for p, v in zip(fit.candidate.params, fit.theta):
        parts.append(f"{p.name} = {v:.3g}{(' ' + p.unit) if p.unit else ''}")
    return ", ".join(parts)


def words(d: Diagnosis) -> tuple[str, list[str]]:
    """The verdict line and a few sentences an engineer reads quickly."""
    cmp, loc = d.comparison, d.localisation
    lines = []
    worst = max(cmp.signals, key=lambda s: cmp.overall[s]["rmse_over_noise"] if np.isfinite(
        cmp.overall[s]["rmse_over_noise"]) else -1)
    for s in cmp.signals:
        o = cmp.overall[s]
        lines.append(f"{s}: RMSE {o['rmse']:.3g} {cmp.units.get(s, '')} against a noise floor of "
                     f"{o['noise_floor']:.3g} ({o['rmse_over_noise']:.1f}x), bias {o['bias']:+.3g}.")
    emap = loc["error_map"]
    cells = [(row["signal"], col, v) for row in emap["rows"] for col, v in zip(emap["columns"], row["cells"])
             if v is not None]
    if cells:
        s, col, v = max(cells, key=lambda x: x[2])
        lines.append(f"Largest misfit: {s} in {col} ({v:.1f}x the noise).")
    tr = loc["trends"].get(worst)
    if tr:
        best = tr["drivers"][tr["best"]]
        way = "falls" if best["direction"] > 0 else "rises"  # direction is of measured - model
        lines.append(f"The residual of {worst} (model - measured) {way} with {tr['best']} "
                     f"({100 * best['eta2']:.0f} % of its variance).")
    if loc.get("nodes"):
        top = loc["nodes"][0]
        if top["ic_gain"] > ranking.IC_MIN:
            lines.append(f"Heat balance: the residual points to node {top['node']} ({top['region']}), "
                         f"heat roughly in proportion to {' and '.join(top['drivers'])}.")
    nod = loc.get("nodal") or {}
    if nod:
        k = max(nod, key=lambda x: nod[x]["z"] if np.isfinite(nod[x]["z"]) else -1)
        if nod[k]["z"] >= 2:
            lines.append(f"Energy residual of the measured nodes: {k} misses {nod[k]['mean']:+.0f} W on average "
                         f"(C dT/dt of the measurement minus the modelled flows; as a temperature error "
                         f"{nod[k]['equivalent_K']:+.1f} K, {nod[k]['z']:.1f}x its sensor noise).")
        else:
            lines.append("Energy residuals of the measured nodes close within their sensors' noise.")
    cal = loc.get("calibration")
    if cal and cal["kind"] != "none":
        moved = ", ".join(f"{p['name']} {100 * p['change_relative']:+.0f} %" for p in cal["parameters"][:3])
        if cal["kind"] == "calibration":
            lines.append(f"Calibration problem: re-tuning existing parameters within 25 % ({moved}) removes "
                         f"{100 * cal['share']:.0f} % of the excess error.")
        elif cal["share"] >= 0.5:
            lines.append(f"Structural problem: re-tuning every existing parameter within 25 % ({moved}) absorbs "
                         f"{100 * cal['share']:.0f} % of the excess error but leaves a significant misfit; "
                         f"something is missing.")
        else:
            lines.append(f"Structural problem: re-tuning every existing parameter within 25 % removes only "
                         f"{100 * cal['share']:.0f} % of the excess error; something is missing.")
    if d.significant:
        top = d.fits[d.order[0]]
        sc = d.scores[d.order[0]]
        after = d.after.get(d.order[0], {})
        falls = [f"{s} {cmp.overall[s]['rmse']:.3g} -> {after[s]['rmse']:.3g}" for s in cmp.signals if s in after]
        verdict = (f"Most likely missing: {top.candidate.title} ({_fmt_values(top)}); "
                   f"predicted RMSE {', '.join(falls)}.")
        if top.at_bound:  # the data ask for more of the effect than its range allows
            verdict += (f" {', '.join(top.at_bound)} {'is' if len(top.at_bound) == 1 else 'are'} at the bound of "
                        f"the effect's range: it explains part of the misfit at most, which may have another cause.")
        worse = [f"{s} {cmp.overall[s]['rmse']:.3g} -> {after[s]['rmse']:.3g}" for s in cmp.signals
                 if s in after and after[s]["rmse"] > 1.1 * cmp.overall[s]["rmse"]
                 and after[s]["rmse"] > 1.5 * cmp.noise.get(s, 0.0)]
        if worse:
            verdict += f" It makes {', '.join(worse)} worse."
        if d.ambiguous:
            other = d.fits[d.ambiguous[0][0]].candidate.title
            verdict += f" Ambiguous with {other}"
            if d.separating and d.separating.get("best"):
                b = d.separating["best"]
                verdict += f": {b['experiment']} separates them (signal {b['signal']})."
            else:
                verdict += "."
        lines.append(f"Candidate 1 passes every criterion: information gain {sc.ic_gain:.0f}, held-out "
                     f"{100 * sc.held_out_share:.0f} % of the excess error, permutation p = {sc.p_perm:.3f}.")
    else:
        # beyond the noise: an error clearly above its floor overall or in a phase (the floor is estimated from
        # the same data, so a few per cent of excess chi2 mean nothing)
        over = max([cmp.overall[s]["rmse_over_noise"] for s in cmp.signals
                    if np.isfinite(cmp.overall[s]["rmse_over_noise"])] or [0.0])
        cell = max([c[2] for c in cells] or [0.0])
        if over < MISFIT_OVERALL and cell < MISFIT_CELL:
            verdict = "Nothing significant is missing: the model agrees with the measurements within the noise."
        else:
            verdict = ("Nothing explains this: the model misses the measurements beyond the noise, but no "
                       "candidate passes the criteria" + (f" (largest misfit {worst})." if worst else "."))
    return verdict, lines


# ------------------------------------------------------------------------------------------------ apply
@dataclass
class Applied:
    """A candidate added to the engine and re-run: the graph, the comparison after, errors before and after."""

    graph: object
    rows: list
    before: dict
    after: dict
    comparison: Comparison
    workbook: object = None
    key: str = ""
    title: str = ""


def apply_candidate(d: Diagnosis, n: int, workbook_path=None) -> Applied:
    """Add ranked candidate ``n`` (1-based) to the engine as rows, re-run, and compare before and after.

    With ``workbook_path`` the patched engine is written there (never over the
    input) and read back, and the re-run is of the workbook as read.
    """
    fit = d.candidate(n)
    c = fit.candidate
    notes = {}
    if fit.ci is not None:
        for p, (a, b) in zip(c.params, fit.ci):
            notes[p.name] = f"fitted by thermograph diagnose, 95 % interval {a:.4g} to {b:.4g}"
    patch = c.patch(d.graph, fit.values(), notes)
    g = patch.apply(d.graph)
    wb = None
    if workbook_path is not None:
        from thermograph.validate.report import write_patched_workbook
        wb = write_patched_workbook(g, workbook_path)
        if wb is not None:
            from thermograph.sheets.workbook import read_workbook
            g = read_workbook(wb)
    model = compile_graph(g)
    meas = d.comparison.measurements
    alias = {}
    if c.kind == "sensor":
        alias = {c.signals[0]: f"sensor_{c.node}"}
    after = _compare_aliased(model, meas, d.comparison.setup, d.comparison.noise, alias)
    before = metrics_document(d.comparison)
    return Applied(g, patch.describe(), before, metrics_document(after), after, wb, c.key, c.title)


def _compare_aliased(model, meas, setup, floors, alias) -> Comparison:
    if not alias:
        return compare(model, meas, setup=setup, floors=floors)
    from thermograph.validate.compare import evaluate
    from thermograph.simulate import simulate
    from thermograph.validate.compare import ATOL, METHOD, RTOL
    res = simulate(model, setup.schedule, setup.t_end, start=setup.start, t_eval=setup.grid, rtol=RTOL, atol=ATOL,
                   method=METHOD, hot_inputs=setup.hot_inputs)
    obs = res.observables
    for s, a in alias.items():
        obs[s] = obs[a]
    return evaluate(meas, setup, res, list(meas.signals), floors, model.graph)


__all__ = ["Diagnosis", "diagnose", "apply_candidate", "Applied", "separating_experiment", "words"]
