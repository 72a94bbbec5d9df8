"""Benchmarks of thermograph: one command, a printed table and a JSON file.

    python benchmarks/run.py [--quick] [--repeat 3] [--only CASE ...] [--json benchmarks/results.json]

Cases (medians of ``--repeat`` runs where cheap):

- compile of the VIPER engine, cold (empty cache) and warm (cached);
- one aNEDC from a cold start, and a 1500 s fixed-speed warm-up (2000 rev/min, 30 N m), with the
  cost of one right-hand-side evaluation;
- the hand-written NumPy reference (``reference_numpy.py``) on both: temperatures against
  thermograph's, and the ratio thermograph / reference per evaluation and per cycle;
- batches of N = 1, 10, 100, 1000 VIPER variants (h_ambient and eps_cooler varied +-20 %)
  over the aNEDC in one vectorised system (``thermograph.simulate.batch``);
- the multi-cylinder VIPER and synthetic conduction networks of 100, 500 and 2000 states:
  cost per evaluation against the number of states.

Every case runs in a fresh process; its peak memory is that process's resident high-water mark
(``resource.getrusage``). BLAS runs single-threaded in the children (``OPENBLAS_NUM_THREADS=1``):
on this shared 2-core machine, OpenBLAS threads spinning against other work made the batch's small
matrix-vector products 5x slower (29.8 s against 5.6 s for 100 variants over 150 s, 2026-12-13).
The load average is recorded before and after, because other work shares the cores.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = {}


def case(fn):
    CASES[fn.__name__] = fn
    return fn


def _viper(cylinders="single"):
    from thermograph.engine.viper import viper_engine
    return viper_engine(cylinders=cylinders)


def _schedule(spec):
    from thermograph.engine.cycles import get_cycle
    from thermograph.simulate import Schedule
    sched = Schedule.from_cycle(get_cycle(spec))
    sched.signals["T_amb"] = 298.15
    return sched


def _rhs_us(m, n=300):
    import numpy as np
    z = np.concatenate([np.full(m.n, 330.0), np.zeros(m.q)])
    u, s = m.input_nominal, m.switch_initial
    best = float("inf")
    for _ in range(5):
        t = time.perf_counter()
        for _ in range(n):
            m.rhs(0.0, z, u, s)
        best = min(best, (time.perf_counter() - t) / n)
    return 1e6 * best


@case
def compile_viper_cold(repeat):
    from thermograph.compile import compile_graph
    g = _viper()
    t = time.perf_counter()
    m = compile_graph(g, use_cache=False)
    return {"seconds": time.perf_counter() - t, "states": m.n, "algebraic": m.m, "integrals": m.q,
            **{f"{k}_s": v for k, v in m.info.timings.items() if k != "size_ops"}}


@case
def compile_viper_warm(repeat):
    from thermograph.compile import compile_graph
    g = _viper()
    compile_graph(g)
    compile_graph(g)
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        compile_graph(g)
        times.append(time.perf_counter() - t)
    return {"seconds": statistics.median(times)}


def _run_cycle(spec, repeat, **kw):
    from thermograph.compile import compile_graph
    from thermograph.simulate import simulate
    m = compile_graph(_viper())
    sched = _schedule(spec)
    times, nfev = [], 0
    for _ in range(repeat):
        t = time.perf_counter()
        r = simulate(m, sched, start=298.15, **kw)
        times.append(time.perf_counter() - t)
        nfev = r.stats.nfev
    return {"seconds": statistics.median(times), "nfev": nfev, "njev": r.stats.njev, "steps": r.stats.nsteps,
            "method": r.stats.method, "closure": r.audit.closure_relative, "rhs_us": _rhs_us(m)}


@case
def anedc_viper(repeat):
    return _run_cycle("anedc", repeat)


@case
def anedc_viper_bdf(repeat):
    # scipy's BDF at its default tolerances, for comparison with the default stepper
    return _run_cycle("anedc", repeat, method="BDF")


@case
def warmup_1500s_viper(repeat):
    return _run_cycle("fixed:2000:30:1500", repeat)


@case
def reference_warmup(repeat):
    sys.path.insert(0, HERE)
    import reference_numpy
    return reference_numpy.check("fixed:2000:30:1500", quiet=True)


@case
def reference_anedc(repeat):
    sys.path.insert(0, HERE)
    import reference_numpy
    return reference_numpy.check("anedc", quiet=True)


def _batch(B, repeat, tolerance="rms", audit=True):
    import numpy as np
    from thermograph.compile import compile_graph
    from thermograph.simulate.batch import simulate_batch
    m = compile_graph(_viper())
    rng = np.random.default_rng(0)
    vals = {"h_ambient": m.parameter("h_ambient") * rng.uniform(0.8, 1.2, B),
            "eps_cooler": m.parameter("eps_cooler") * rng.uniform(0.8, 1.2, B)}
    t = time.perf_counter()
    res = simulate_batch(m, vals, _schedule("anedc"), start=298.15, tolerance=tolerance, audit=audit)
    wall = time.perf_counter() - t
    return {"seconds": wall, "per_variant_s": wall / B, "steps": res.stats["steps"], "nfev": res.stats["nfev"],
            "njev": res.stats["njev"], "nlu": res.stats["nlu"], "closure_max": float(res.closure_relative.max()),
            "tolerance": tolerance, "audit": audit}


@case
def batch_1(repeat):
    return _batch(1, repeat)


@case
def batch_10(repeat):
    return _batch(10, repeat)


@case
def batch_100(repeat):
    return _batch(100, repeat)


@case
def batch_100_each(repeat):
    return _batch(100, repeat, "each")


@case
def batch_1000(repeat):
    return _batch(1000, repeat)


@case
def batch_1000_noaudit(repeat):
    return _batch(1000, repeat, audit=False)


@case
def sweep_1000_local(repeat):
    # the same 1000 variants as batch_1000, as 4 tasks of 250 on a 2-worker LocalCluster (processes)
    import numpy as np
    from thermograph.compile import compile_graph
    from thermograph.simulate.sweep import sweep
    m = compile_graph(_viper())
    vary = {"h_ambient": m.parameter("h_ambient") * np.linspace(0.8, 1.2, 40),
            "eps_cooler": m.parameter("eps_cooler") * np.linspace(0.8, 1.2, 25)}
    t = time.perf_counter()
    res = sweep(m, vary, _schedule("anedc"), start=298.15, scheduler="local", n_workers=2, chunk=250)
    wall = time.perf_counter() - t
    return {"seconds": wall, "per_variant_s": wall / len(res.variants), "tasks": res.stats["tasks"],
            "task_wall_s": res.stats["task_wall_s"], "closure_max": float(res.closure_relative.max())}


@case
def multi_cylinder(repeat):
    from thermograph.compile import compile_graph
    from thermograph.simulate import simulate
    g = _viper("multi")
    t = time.perf_counter()
    m = compile_graph(g, use_cache=False)
    tc = time.perf_counter() - t
    t = time.perf_counter()
    r = simulate(m, _schedule("anedc"), start=298.15)
    run = time.perf_counter() - t
    return {"seconds": run, "compile_s": tc, "states": m.n, "nfev": r.stats.nfev, "rhs_us": _rhs_us(m),
            "per_eval_us": 1e6 * run / max(r.stats.nfev, 1)}


def _grid(n):
    import numpy as np
    import sympy as sp
    from thermograph.graph import EngineGraph
    g = EngineGraph(f"grid{n}")
    g.boundary("amb", 293.15)
    w = int(np.sqrt(n))
    for i in range(n):
        g.solid(f"e{i}", 1000.0 + i)
    for i in range(n):
        if (i + 1) % w and i + 1 < n:
            g.conduction(f"kx{i}", f"e{i}", f"e{i + 1}", area=0.01, dx=0.02, k_a=100.0)
        if i + w < n:
            g.conduction(f"ky{i}", f"e{i}", f"e{i + w}", area=0.01, dx=0.02, k_a=100.0)
        if i % 7 == 0:
            g.convection(f"air{i}", f"e{i}", "amb", area=0.01, h=10.0)
    g.source("heat", 500.0 * sp.exp(-(sp.Symbol("T_e0", real=True) - 300) / 100), "e0")
    return g


def _synthetic(n, repeat):
    from thermograph.compile import compile_graph
    from thermograph.simulate import simulate
    g = _grid(n)
    t = time.perf_counter()
    m = compile_graph(g, use_cache=False)
    tc = time.perf_counter() - t
    times, steps = [], 0
    for _ in range(repeat):
        t = time.perf_counter()
        r = simulate(m, None, 1000.0, start=293.15, output_dt=10.0)
        times.append(time.perf_counter() - t)
        steps = r.stats.nfev
    run = statistics.median(times)
    return {"seconds": run, "compile_s": tc, "states": m.n, "integrals": m.q, "nfev": steps, "njev": r.stats.njev,
            "per_eval_us": 1e6 * run / max(steps, 1), "rhs_us": _rhs_us(m, 50)}


@case
def synthetic_100(repeat):
    return _synthetic(100, repeat)


@case
def synthetic_500(repeat):
    return _synthetic(500, repeat)


@case
def synthetic_2000(repeat):
    return _synthetic(2000, repeat)


SLOW = ("synthetic_2000", "batch_1000", "batch_1000_noaudit", "batch_100_each", "sweep_1000_local", "multi_cylinder")


def _child(name, repeat, cache):
    """Run one case in a fresh process; returns its dict with peak RSS [MiB]."""
    code = ("import json, resource, sys; sys.path.insert(0, %r); import run as b; "
            "out = b.CASES[%r](%d); out['peak_MiB'] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024; "
            "print('RESULT' + json.dumps(out))") % (HERE, name, repeat)
    env = dict(os.environ, THERMOGRAPH_CACHE=cache, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    for line in p.stdout.splitlines():
        if line.startswith("RESULT"):
            return json.loads(line[6:])
    return {"error": (p.stderr.strip().splitlines() or ["failed"])[-1]}


def _g(r, name, key, fmt="{:.3g}", unit=""):
    v = r.get(name, {}).get(key)
    if v is None:
        return "n/a" if name in r else "not run"
    return (fmt.format(v) if isinstance(v, (int, float)) else str(v)) + unit


def _ratio(r, a, b):
    x, y = r.get(a[0], {}).get(a[1]), r.get(b[0], {}).get(b[1])
    return f"{x / y:.2f}" if isinstance(x, (int, float)) and isinstance(y, (int, float)) and y else "n/a"


def table(res: dict) -> str:
    """The results as the markdown table of benchmarks/README.md (goals of issue 8 beside them)."""
    r = res["results"]
    rows = [
        ("VIPER compile, cold (empty cache)", _g(r, "compile_viper_cold", "seconds", unit=" s")
         + f" (equations {_g(r, 'compile_viper_cold', 'equations_s', unit=' s')}, "
           f"code generation {_g(r, 'compile_viper_cold', 'codegen_s', unit=' s')})", "3 s"),
        ("VIPER compile, warm (cached)", _g(r, "compile_viper_warm", "seconds", unit=" s"), "0.3 s"),
        ("VIPER aNEDC from cold (1180 s)", _g(r, "anedc_viper", "seconds", unit=" s")
         + f" ({_g(r, 'anedc_viper', 'method', '{}')}), {_g(r, 'anedc_viper', 'steps', '{}')} steps, "
           f"{_g(r, 'anedc_viper', 'nfev', '{}')} RHS evaluations, "
           f"{_g(r, 'anedc_viper', 'rhs_us', '{:.0f}')} us per RHS", "0.3 s"),
        ("the same with scipy's BDF (rtol = atol = 1e-6)", _g(r, "anedc_viper_bdf", "seconds", unit=" s")
         + f", {_g(r, 'anedc_viper_bdf', 'nfev', '{}')} RHS evaluations", ""),
        ("VIPER 1500 s warm-up, 2000 rev/min 30 N m", _g(r, "warmup_1500s_viper", "seconds", unit=" s")
         + f", {_g(r, 'warmup_1500s_viper', 'nfev', '{}')} evaluations", ""),
        ("NumPy reference vs thermograph, RHS at one state", "max relative difference "
         + _g(r, "reference_anedc", "rhs_rel_dev", "{:.1e}"), "same equations"),
        ("NumPy reference vs thermograph, temperatures", "max abs dT "
         + _g(r, "reference_warmup", "max_dT_K", "{:.1e}", " K") + " (warm-up), "
         + _g(r, "reference_anedc", "max_dT_K", "{:.3f}", " K") + " (aNEDC), both BDF rtol 1e-6", ""),
        ("ratio thermograph / reference, per RHS evaluation",
         _g(r, "reference_anedc", "rhs_ratio", "{:.2f}")
         + f" ({_g(r, 'reference_anedc', 'rhs_us_thermograph', '{:.0f}')}"
         f" vs {_g(r, 'reference_anedc', 'rhs_us_reference', '{:.0f}')} us)", "(reported; the goal is per cycle)"),
        ("ratio thermograph / reference, per aNEDC, both with scipy's BDF",
         _g(r, "reference_anedc", "cycle_ratio", "{:.2f}") + f" ({_g(r, 'reference_anedc', 'cycle_s_thermograph')}"
         f" vs {_g(r, 'reference_anedc', 'cycle_s_reference')} s)", "<= 1.5"),
        ("ratio thermograph / reference, per aNEDC, both on thermograph's default stepper",
         _g(r, "reference_anedc", "cycle_ratio_default", "{:.2f}")
         + f" ({_g(r, 'reference_anedc', 'cycle_s_thermograph_default')}"
         f" vs {_g(r, 'reference_anedc', 'cycle_s_reference_default')} s; temperatures within "
         f"{_g(r, 'reference_anedc', 'max_dT_K_default', '{:.1e}')} K)", "<= 1.5"),
        ("ratio thermograph (its default stepper) / reference (BDF), per aNEDC",
         _ratio(r, ("anedc_viper", "seconds"), ("reference_anedc", "cycle_s_reference")), ""),
    ]
    for B in (1, 10, 100, 1000):
        name = f"batch_{B}"
        rows.append((f"batch of {B} variant(s) over the aNEDC (with energy audit)",
                     _g(r, name, "seconds", unit=" s") + f", {_g(r, name, 'per_variant_s', unit=' s')} per variant, "
                     f"{_g(r, name, 'steps', '{}')} steps", "1000 in 30 s" if B == 1000 else ""))
    rows.append(("batch of 1000, temperatures only (audit=False)", _g(r, "batch_1000_noaudit", "seconds", unit=" s")
                 + f", {_g(r, 'batch_1000_noaudit', 'per_variant_s', unit=' s')} per variant", "1000 in 30 s"))
    rows.append(("sweep of the same 1000 on a 2-worker Dask LocalCluster (4 tasks of 250)",
                 _g(r, "sweep_1000_local", "seconds", unit=" s")
                 + f", {_g(r, 'sweep_1000_local', 'per_variant_s', unit=' s')}"
                 " per variant", "(a sweep of batches; the goal is one batch)"))
    rows.append(("batch of 100, every variant within tolerance (tolerance='each')",
                 _g(r, "batch_100_each", "seconds", unit=" s") + f", {_g(r, 'batch_100_each', 'steps', '{}')} steps",
                 ""))
    mc = r.get("multi_cylinder", {})
    rows.append((f"multi-cylinder VIPER ({_g(r, 'multi_cylinder', 'states', '{}')} states), aNEDC from cold",
                 _g(r, "multi_cylinder", "seconds", unit=" s") + f", {_g(r, 'multi_cylinder', 'nfev', '{}')} "
                 f"evaluations, {_g(r, 'multi_cylinder', 'rhs_us', '{:.0f}')} us per RHS; compile "
                 f"{_g(r, 'multi_cylinder', 'compile_s', unit=' s')}"
                 if "error" not in mc else "not run: " + mc["error"], ""))
    for n in (100, 500, 2000):
        name = f"synthetic_{n}"
        rows.append((f"synthetic {n}-state network, 1000 s", _g(r, name, "seconds", unit=" s")
                     + f"; {_g(r, name, 'rhs_us', '{:.0f}')} us per RHS, {_g(r, name, 'per_eval_us', '{:.0f}')} us "
                     f"per evaluation incl. solver; compile {_g(r, name, 'compile_s', unit=' s')}",
                     "linear growth" if n == 2000 else ""))
    peaks = [f"{k} {v['peak_MiB']:.0f}" for k, v in r.items() if "peak_MiB" in v]
    rows.append(("peak memory [MiB]", ", ".join(peaks), ""))
    out = ["| case | measured | goal |", "|---|---|---|"] + [f"| {a} | {b} | {c} |" for a, b, c in rows]
    return "\n".join(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="skip the slow cases (" + ", ".join(SLOW) + ")")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only", nargs="*", help="run only these cases")
    ap.add_argument("--json", default=os.path.join(HERE, "results.json"))
    ap.add_argument("--table", metavar="JSON", help="only print the markdown table of an earlier results file")
    args = ap.parse_args(argv)
    if args.table:
        with open(args.table) as fh:
            print(table(json.load(fh)))
        return 0
    names = [n for n in CASES if not (args.quick and n in SLOW) and (not args.only or n in args.only)]
    results = {}
    load0 = os.getloadavg()
    with tempfile.TemporaryDirectory() as cache:  # cold compile means an empty cache, shared by the warm cases
        for name in names:
            results[name] = _child(name, args.repeat, cache)
            print(f"{name:24s} " + "  ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                                               for k, v in results[name].items()), flush=True)
    load1 = os.getloadavg()
    print(f"load average (1, 5, 15 min) before {load0}, after {load1}")
    doc = {"results": results, "loadavg_before": load0, "loadavg_after": load1, "repeat": args.repeat,
           "date_utc": time.strftime("%Y-%m-%d %H:%M", time.gmtime())}
    with open(args.json, "w") as fh:
        json.dump(doc, fh, indent=2)
    print(table(doc))
    return 0


if __name__ == "__main__":
    sys.exit(main())
