"""Diagnosis sweep: how often the hidden effect is found, by effect size over noise (not a CI test).

For each library effect and each target effect size (0.5 to 10 times the noise,
``synthetic.effect_size``), the hidden effect's parameter deviation from null is
scaled to that size, synthetic measurements are drawn with several seeds, and the
diagnosis (base engine and measurements only) is asked what is missing. Printed:
top-1 rate (the truth ranked first and significant), top-3 rate (the truth among
the first three), and the false-alarm rate on pure noise.

    python benchmarks/diagnosis_sweep.py                 # demo engine, aNEDC, 5 seeds
    python benchmarks/diagnosis_sweep.py --cycle fixed:2000:30:1500 --seeds 3 --sizes 1,3,10
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "validate"))

from thermograph.engine.demo import demo_engine  # noqa: E402
from thermograph.validate.diagnose import diagnose  # noqa: E402
from thermograph.validate import effects as effects_module  # noqa: E402
from thermograph.validate.effects import EffectParameter  # noqa: E402
from thermograph.validate.synthetic import Case, effect_size, synthesize, truth_run  # noqa: E402
from validate_cases import FRICTION, LIBRARY_CASES, TEMPERATURES  # noqa: E402


#: every effect parameter by name (an effect may use another parameter on another engine: the turbo's
#: conductance where the engine has an exhaust temperature, its share of gas-side heat where it has not)
PARAMETERS = {v.name: v for v in vars(effects_module).values() if isinstance(v, EffectParameter)}


def scaled(key, ref_values, fraction):
    """Parameter values at ``fraction`` of the reference deviation from null (shape parameters kept)."""
    out = {}
    for name, v in ref_values.items():
        p = PARAMETERS[name]
        if p.is_shape:
            out[name] = v
        else:
            out[name] = float(np.clip(p.null + fraction * (v - p.null), p.lower, p.upper))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cycle", default="anedc")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--sizes", default="0.5,1,2,3,5,10")
    ap.add_argument("--effects", default="")
    ap.add_argument("--null-seeds", type=int, default=10)
    args = ap.parse_args(argv)
    os.environ.setdefault("THERMOGRAPH_CACHE", tempfile.mkdtemp(prefix="thermograph-sweep-"))
    g = demo_engine()
    sizes = [float(s) for s in args.sizes.split(",")]
    chosen = [c for c in LIBRARY_CASES if not args.effects or c[0] in args.effects.split(",")]
    base, cyc = truth_run(g, Case(None, None, args.cycle))
    t0 = time.time()
    rows = []
    for key, ref, signals, _ in chosen:
        ref_truth, _ = truth_run(g, Case(key, ref, args.cycle))
        s_ref = effect_size(ref_truth, base, signals)
        for target in sizes:
            # the size is not linear in the parameter: two secant steps on the fraction of the reference deviation
            f0, s0 = 0.0, 0.0
            frac = target / s_ref
            for _ in range(3):
                vals = scaled(key, ref, frac)
                tr = truth_run(g, Case(key, vals, args.cycle))
                actual = effect_size(tr[0], base, signals)
                if abs(actual - target) <= 0.1 * target or actual == s0:
                    break
                f0, s0, frac = frac, actual, frac + (target - actual) * (frac - f0) / (actual - s0)
                frac = max(frac, 1e-3)
            top1 = top3 = 0
            for seed in range(args.seeds):
                m = synthesize(g, Case(key, vals, args.cycle, signals, seed), tr)
                d = diagnose(g, m, separate=False)
                top1 += d.significant and d.order[0] == key
                top3 += key in d.order[:3] and d.scores[key].passes
            rows.append((key, target, actual, top1 / args.seeds, top3 / args.seeds))
            print(f"{key:22s} size {target:5.1f} (actual {actual:5.2f}): top-1 {top1}/{args.seeds}, "
                  f"top-3 {top3}/{args.seeds}   [{time.time() - t0:.0f} s]", file=sys.stderr, flush=True)
    alarms = 0
    for seed in range(args.null_seeds):
        m = synthesize(g, Case(None, None, args.cycle, TEMPERATURES + FRICTION[:1], seed), (base, cyc))
        alarms += diagnose(g, m, separate=False).significant
    print(f"\nDiagnosis sweep: demo engine, {args.cycle}, {args.seeds} seeds per cell, "
          f"{time.time() - t0:.0f} s\n")
    print("| effect | " + " | ".join(f"{s:g}x" for s in sizes) + " |")
    print("|---|" + "---|" * len(sizes))
    for key, *_ in chosen:
        cells = []
        for s in sizes:
            r = next(x for x in rows if x[0] == key and x[1] == s)
            # a cell whose size the parameter bounds do not reach shows the size reached
            at = "" if abs(r[2] - s) <= 0.25 * s else f" (at {r[2]:.1f}x)"
            cells.append(f"{100 * r[3]:.0f} / {100 * r[4]:.0f}{at}")
        print(f"| {key} | " + " | ".join(cells) + " |")
    tot1 = {s: np.mean([r[3] for r in rows if r[1] == s]) for s in sizes}
    tot3 = {s: np.mean([r[4] for r in rows if r[1] == s]) for s in sizes}
    print("| **all** | " + " | ".join(f"{100 * tot1[s]:.0f} / {100 * tot3[s]:.0f}" for s in sizes) + " |")
    print(f"\nCells: top-1 % / top-3 % (size = RMS of the effect where it acts over the noise). "
          f"False alarms on pure noise: {alarms} of {args.null_seeds}.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
