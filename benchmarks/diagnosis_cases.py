"""The "Done means" cases of the diagnosis, measured seed by seed (not a CI test).

The slow tests (``tests/validate/test_diagnose_full.py``, ``test_diagnose_viper.py``)
assert the rates; this script prints them, with every seed's outcome, so that a
miss says by how much. The cases are the tests' own (imported, not copied):

- library effects at >= 3x the noise: how often the truth is ranked first (and
  significant), and how often after ``--apply 1`` every affected signal (error
  before above 1.5x its noise floor) is within 1.5x its noise floor;
- effects outside the library: the first node of the localisation and its region,
  whether a generic heat candidate passes, and the error of the worst signal after
  applying it over the error before;
- pure noise: how often nothing significant is reported;
- the confusable pair (demo engine): how often it is reported as ambiguous with a
  separating experiment.

    python benchmarks/diagnosis_cases.py --engine demo --seeds 10
    python benchmarks/diagnosis_cases.py --engine viper --seeds 5 --only turbo_oil_heat,noise
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "validate"))

from thermograph.validate.diagnose import apply_candidate, diagnose  # noqa: E402


def _cases(engine: str):
    """(library cases, outside cases, noise signals, engine(), meas(...), size(...)) of the tests."""
    if engine == "viper":
        import test_diagnose_viper as v

        def size(key, values, signals, cycle):
            return v.effect_size(v.truth(key, v._k(values), cycle)[0], v.truth(None, None, cycle)[0], signals)
        return v.CASES, v.OUTSIDE, v.TEMPERATURES + ("FMEP:total", "fuel"), v.engine, v.meas, size
    import validate_cases as c
    return (c.LIBRARY_CASES, c.OUTSIDE_CASES, c.TEMPERATURES + ("FMEP:total",), c.engine, c.measurements,
            c.size)


def _affected(d):
    cmp = d.comparison
    return [s for s in cmp.signals if cmp.overall[s]["rmse"] > 1.5 * cmp.noise[s]]


def library_case(engine, meas, key, values, signals, cycle, seeds):
    rows = []
    for seed in seeds:
        d = diagnose(engine(), meas(key, values, signals, cycle, seed), separate=False)
        row = {"seed": seed, "significant": bool(d.significant), "top3": list(d.order[:3]),
               "first": bool(d.significant and d.order[0] == key)}
        if row["first"]:
            a = apply_candidate(d, 1)
            ratios = {s: a.after[s]["overall"]["rmse"] / d.comparison.noise[s] for s in _affected(d)}
            row["after_over_noise"] = ratios
            row["within"] = all(r <= 1.5 for r in ratios.values())
            row["theta"] = [float(x) for x in d.fits[key].theta]
        rows.append(row)
    return rows


def outside_case(engine, meas, key, value, signals, cycle, seeds):
    rows = []
    for seed in seeds:
        d = diagnose(engine(), meas(key, value, signals, cycle, seed), separate=False)
        loc = d.localisation["nodes"][0]
        row = {"seed": seed, "node": loc["node"], "region": loc["region"], "top3": list(d.order[:3])}
        generic = [k for k in d.order if k.startswith("generic_heat") and d.scores[k].passes]
        row["generic"] = generic[0] if generic else None
        if generic:
            a = apply_candidate(d, d.order.index(generic[0]) + 1)
            worst = max(d.comparison.signals, key=lambda s: d.comparison.overall[s]["rmse_over_noise"])
            row["worst"] = worst
            row["after_over_before"] = a.after[worst]["overall"]["rmse"] / d.comparison.overall[worst]["rmse"]
        rows.append(row)
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--engine", choices=("demo", "viper"), default="demo")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--outside-seeds", type=int, default=3)
    ap.add_argument("--only", default="", help="comma-separated effect keys, 'noise', 'confusable'")
    ap.add_argument("--json", default="", help="also write every seed's outcome here")
    args = ap.parse_args(argv)
    os.environ.setdefault("THERMOGRAPH_CACHE", tempfile.mkdtemp(prefix="thermograph-cases-"))
    only = set(args.only.split(",")) - {""}
    lib, outside, noise_signals, engine, meas, size = _cases(args.engine)
    seeds = range(args.seeds)
    out, t0 = [], time.time()

    def log(msg):
        print(f"{msg}   [{time.time() - t0:.0f} s]", file=sys.stderr, flush=True)

    for key, values, signals, cycles in lib:
        if only and key not in only:
            continue
        for cycle in cycles:
            s = size(key, values, signals, cycle)
            rows = library_case(engine, meas, key, values, signals, cycle, seeds)
            first = sum(r["first"] for r in rows)
            within = sum(r.get("within", False) for r in rows)
            out.append({"kind": "library", "key": key, "cycle": cycle, "size": s, "first": first,
                        "within": within, "n": len(rows), "rows": rows})
            log(f"{key} {cycle} (size {s:.1f}x): first {first}/{len(rows)}, within 1.5x after apply "
                f"{within}/{first}; misses: {[(r['seed'], r['top3']) for r in rows if not r['first']]}")
    for key, value, signals, region in outside:
        if only and key not in only:
            continue
        cycle = "anedc"
        rows = outside_case(engine, meas, key, value, signals, cycle, range(args.outside_seeds))
        ok_region = sum(r["region"] == region for r in rows)
        halved = sum(r.get("after_over_before", 1.0) <= 0.5 for r in rows)
        out.append({"kind": "outside", "key": key, "cycle": cycle, "size": size(key, value, signals, cycle),
                    "region": region, "right_region": ok_region, "halved": halved, "n": len(rows), "rows": rows})
        log(f"{key}: region {region} in {ok_region}/{len(rows)}, generic halves the error in {halved}/{len(rows)}; "
            + "; ".join(f"{r['node']} {r.get('generic')} {r.get('after_over_before', float('nan')):.2f}"
                        for r in rows))
    if not only or "noise" in only:
        cycles = ("anedc",) if args.engine == "viper" else ("anedc", "fixed:2000:30:1500")
        for cycle in cycles:
            rows = []
            for seed in seeds:
                d = diagnose(engine(), meas(None, None, noise_signals, cycle, seed), separate=False)
                rows.append({"seed": seed, "significant": bool(d.significant), "top3": list(d.order[:3])})
            quiet = sum(not r["significant"] for r in rows)
            out.append({"kind": "noise", "cycle": cycle, "quiet": quiet, "n": len(rows), "rows": rows})
            log(f"pure noise {cycle}: nothing significant in {quiet}/{len(rows)}; alarms: "
                f"{[(r['seed'], r['top3'][:1]) for r in rows if r['significant']]}")
    if args.engine == "demo" and (not only or "confusable" in only):
        rows = []
        for seed in range(args.outside_seeds):
            d = diagnose(engine(), meas("piston_viscosity", {"w_piston_bulk": 0.7}, ("FMEP:total",),
                                        "fixed:2000:30:1500", seed))
            pair = {d.order[0]} | {k for k, _ in d.ambiguous}
            rows.append({"seed": seed, "pair": sorted(pair), "separating": d.separating is not None})
        hits = sum(r["pair"] == ["flooded_head", "piston_viscosity"] and r["separating"] for r in rows)
        out.append({"kind": "confusable", "hits": hits, "n": len(rows), "rows": rows})
        log(f"confusable pair ambiguous with a separating experiment: {hits}/{len(rows)}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1)
    print(f"\nDiagnosis cases: {args.engine} engine, {args.seeds} seeds, {time.time() - t0:.0f} s\n")
    for r in out:
        if r["kind"] == "library":
            print(f"- {r['key']} on {r['cycle']} ({r['size']:.1f}x noise): ranked first {r['first']}/{r['n']}, "
                  f"within 1.5x noise after --apply {r['within']}/{r['first']}")
        elif r["kind"] == "outside":
            print(f"- {r['key']} ({r['size']:.1f}x noise): region {r['region']} named {r['right_region']}/{r['n']}, "
                  f"generic candidate halves the error {r['halved']}/{r['n']}")
        elif r["kind"] == "noise":
            print(f"- pure noise on {r['cycle']}: nothing significant {r['quiet']}/{r['n']}")
        else:
            print(f"- confusable pair ambiguous: {r['hits']}/{r['n']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
