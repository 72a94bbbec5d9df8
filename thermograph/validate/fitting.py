"""Fitting candidates to the measurements: bounded least squares from several starts, with intervals.

A candidate (a library effect, a sensor model, a generic heat or friction term)
has a few parameters with physical bounds; its outputs for any parameter values
come from the batched twin (:mod:`thermograph.validate.batch`) or, for sensor
models, from transforming the base outputs. The objective is the weighted sum of
squares ``chi2 = sum ((measured - model) sqrt(count) / sigma)^2`` over every
measured signal and bin.

Every candidate is first *screened* linearly (the sensitivities of the null model
give a bounded linear least-squares estimate), then the promising ones are
*refined* by a bounded Levenberg-Marquardt iteration on the true (batched)
outputs, from several starts (the linear estimate, a larger value, other values
of the shape parameters), all candidates and starts advancing together in one
batched run per iteration. Confidence intervals come from the final Jacobian,
inflated for autocorrelated residuals (``n / n_eff``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import lsq_linear

from thermograph.validate import metrics
from thermograph.validate.batch import Variant
from thermograph.validate.effects import Effect, EffectParameter, Patch, resolve_roles

#: Levenberg-Marquardt iterations and convergence test (relative change of chi2).
MAX_ITER = 3
#: Convergence: chi2 falls by less than this (a change of 0.2 in chi2 is far below any significance).
CHI2_ATOL = 0.2
#: Candidates refined beyond the linear screening: the best ones and any within this share of the best.
REFINE_TOP = 4
REFINE_SHARE = 0.25
#: Pruning during refinement: a start this much worse than its candidate's best, a candidate below this share
#: of the leading gain, stop early (they keep their best values so far).
PRUNE_CHI2 = 10.0
PRUNE_SHARE = 0.8
Z95 = 1.959964


class Candidate:
    """A hypothesis with bounded parameters whose outputs can be evaluated.

    Subclasses give :meth:`variant` (a batched-twin column for values ``theta``)
    or :meth:`transform` (outputs from the base outputs, for sensor models), and
    :meth:`patch` (the workbook rows of the fitted candidate).
    """

    key: str = ""
    title: str = ""
    kind: str = "library"
    description: str = ""
    params: tuple[EffectParameter, ...] = ()
    nodes: tuple[str, ...] = ()
    signals: tuple[str, ...] = ()
    phases: tuple[str, ...] = ()
    reference: str = ""
    uses_batch: bool = True

    def null(self) -> np.ndarray:
        return np.array([p.null for p in self.params], dtype=float)

    def lower(self) -> np.ndarray:
        return np.array([p.lower for p in self.params], dtype=float)

    def upper(self) -> np.ndarray:
        return np.array([p.upper for p in self.params], dtype=float)

    def screening_point(self) -> np.ndarray:
        """Where the linear screening linearises: amplitudes at null, shape parameters at nominal."""
        return np.array([p.nominal if p.is_shape else p.null for p in self.params], dtype=float)

    def steps(self) -> np.ndarray:
        return np.array([p.fd_step() for p in self.params], dtype=float)

    def variant(self, theta) -> Variant:
        raise NotImplementedError

    def transform(self, theta, base: dict) -> dict:
        raise NotImplementedError

    def patch(self, graph, values: dict, notes: dict | None = None) -> Patch:
        raise NotImplementedError

    def extra_starts(self, theta_lin) -> list[np.ndarray]:
        """Further starting points of the refinement (shape parameters elsewhere, a larger amplitude)."""
        lo, hi = self.lower(), self.upper()
        starts = []
        null = self.null()
        big = null + 2.0 * (theta_lin - null)
        starts.append(np.clip(big, lo, hi))
        for j, p in enumerate(self.params):
            if p.is_shape:
                for frac in (0.15, 0.7):
                    th = theta_lin.copy()
                    th[j] = lo[j] + frac * (hi[j] - lo[j])
                    starts.append(th)
        return starts

    def describe(self) -> dict:
        return {"key": self.key, "effect": self.title, "kind": self.kind, "nodes": list(self.nodes),
                "declared_signals": list(self.signals), "declared_phases": list(self.phases),
                "reference": self.reference, "description": self.description}


class LibraryCandidate(Candidate):
    """A library effect, evaluated through its parameters in the combined graph."""

    def __init__(self, eff: Effect, graph, params=None):
        self.effect = eff
        self.key = eff.key
        self.title = eff.title
        self.kind = "library"
        self.description = eff.description
        self.params = tuple(params) if params is not None else eff.parameters
        roles = resolve_roles(graph)
        self.nodes = tuple(n for n in eff.nodes(roles) if n)
        self.signals = eff.signals
        self.phases = eff.phases
        self.reference = eff.reference

    def variant(self, theta) -> Variant:
        return Variant({p.name: float(v) for p, v in zip(self.params, theta)}, label=self.key)

    def patch(self, graph, values, notes=None) -> Patch:
        return self.effect.build(graph, resolve_roles(graph)).with_values(values, notes)


@dataclass
class Fit:
    """A fitted candidate."""

    candidate: Candidate
    theta: np.ndarray
    chi2: float
    residual: np.ndarray          # weighted, stacked (M,)
    outputs: dict                 # name -> (T,) model outputs at theta
    jacobian: np.ndarray | None   # d(weighted model)/d(theta), (M, p)
    ci: np.ndarray | None = None  # (p, 2)
    starts: int = 1
    refined: bool = False
    at_bound: list = field(default_factory=list)
    n_eff: float = 0.0
    rho: dict = field(default_factory=dict)

    def values(self) -> dict:
        return {p.name: float(v) for p, v in zip(self.candidate.params, self.theta)}


class Evaluator:
    """Outputs and weighted residuals of candidates at parameter values, batched."""

    def __init__(self, batch, data):
        self.batch = batch
        self.data = data
        self.base = batch.base
        self.r0 = data.residual(self.base)
        self.mask = data.mask()
        self.calls = 0

    def outputs(self, items: list[tuple[Candidate, np.ndarray]]) -> list[dict]:
        """Model outputs ``{signal: (T,)}`` for each (candidate, theta)."""
        out: list = [None] * len(items)
        cols, where = [], []
        for i, (c, th) in enumerate(items):
            if c.uses_batch:
                cols.append(c.variant(th))
                where.append(i)
            else:
                out[i] = c.transform(th, self.base)
        if cols:
            self.calls += 1
            res = self.batch.run(cols)
            for j, i in enumerate(where):
                out[i] = {s: res[s][j] for s in self.batch.outputs}
        return out

    def residuals(self, items) -> tuple[np.ndarray, list[dict]]:
        outs = self.outputs(items)
        R = np.stack([self.data.residual(o) for o in outs]) if outs else np.zeros((0, self.r0.size))
        return R, outs


def _chi2(r) -> float:
    return float(r @ r)


def linear_fit(G, r, lo, hi):
    """Bounded linear least squares ``min |r - G d|`` with ``lo <= d <= hi``; returns (d, chi2)."""
    if G.shape[1] == 0:
        return np.zeros(0), _chi2(r)
    scale = np.sqrt(np.sum(G * G, axis=0))
    scale[scale == 0] = 1.0
    lo_s, hi_s = lo * scale, hi * scale
    same = hi_s - lo_s <= 0
    hi_s = np.where(same, lo_s + 1e-12, hi_s)
    sol = lsq_linear(G / scale, r, bounds=(lo_s, hi_s), method="bvls")
    d = sol.x / scale
    res = r - G @ d
    return d, _chi2(res)


def screen_items(cands: list[Candidate]):
    """The columns of the linear screening: (items [(candidate, theta)], index {key: {param: item}}).

    The screening point reproduces the base model (amplitudes null), so only the
    perturbed columns are integrated; shape parameters do nothing there and are skipped.
    """
    items, index = [], {}
    for c in cands:
        th0 = c.screening_point()
        index[c.key] = {}
        for j, p in enumerate(c.params):
            if p.is_shape:  # nothing to see while the amplitudes are null (nested): held at nominal
                continue
            th = th0.copy()
            th[j] += c.steps()[j] if th0[j] + c.steps()[j] <= c.upper()[j] else -c.steps()[j]
            index[c.key][j] = len(items)
            items.append((c, th))
    return items, index


def screen_collect(cands, items, index, R, r0) -> dict[str, tuple[np.ndarray, float, np.ndarray]]:
    """Linear screening results from the residuals ``R`` of the screening columns (see :func:`screen`)."""
    out = {}
    for c in cands:
        th0 = c.screening_point()
        G = np.zeros((r0.size, len(c.params)))
        for j, i in index[c.key].items():
            d = items[i][1][j] - th0[j]
            G[:, j] = (r0 - R[i]) / d
        active = np.array([np.any(G[:, j]) for j in range(len(c.params))])
        d = np.zeros(len(c.params))
        if active.any():
            dd, _ = linear_fit(G[:, active], r0, (c.lower() - th0)[active], (c.upper() - th0)[active])
            d[active] = dd
        th = np.clip(th0 + d, c.lower(), c.upper())
        out[c.key] = (th, _chi2(r0 - G @ (th - th0)), G)
    return out


def screen(cands: list[Candidate], ev: Evaluator) -> dict[str, tuple[np.ndarray, float, np.ndarray]]:
    """Linear screening: for each candidate (theta_lin, chi2_lin, G at the screening point)."""
    items, index = screen_items(cands)
    R, _ = ev.residuals(items)
    return screen_collect(cands, items, index, R, ev.r0)


def refine(cands: list[Candidate], starts: dict[str, list[np.ndarray]], ev: Evaluator,
           max_iter: int = MAX_ITER) -> dict[str, Fit]:
    """Bounded Levenberg-Marquardt from every start of every candidate, batched; the best start wins."""
    states = []
    chi_base = _chi2(ev.r0)
    for c in cands:
        for th in starts[c.key]:
            states.append({"c": c, "theta": np.clip(np.asarray(th, float), c.lower(), c.upper()), "lam": 1e-3,
                           "best": None, "G": None, "done": False, "prev": None})
    for it in range(max_iter + 1):
        active = [s for s in states if not s["done"]]
        if not active:
            break
        items, offs = [], []
        for s in active:
            c, th = s["c"], s["theta"]
            offs.append(len(items))
            items.append((c, th))
            for j in range(len(c.params)):
                step = c.steps()[j]
                t2 = th.copy()
                t2[j] += step if th[j] + step <= c.upper()[j] else -step
                items.append((c, t2))
        R, outs = ev.residuals(items)
        for s, o in zip(active, offs):
            c, th = s["c"], s["theta"]
            r = R[o]
            chi2 = _chi2(r)
            G = np.zeros((r.size, len(c.params)))
            for j in range(len(c.params)):
                d = items[o + 1 + j][1][j] - th[j]
                G[:, j] = (r - R[o + 1 + j]) / d
            best = s["best"]
            if best is None or chi2 <= best["chi2"]:
                conv = best is not None and best["chi2"] - chi2 <= CHI2_ATOL
                s["best"] = {"theta": th.copy(), "chi2": chi2, "r": r, "out": outs[o], "G": G}
                s["lam"] = max(s["lam"] / 3.0, 1e-7)
                if conv or it == max_iter:
                    s["done"] = True
                    continue
            else:
                s["lam"] *= 4.0
                if s["lam"] > 1e4 or it == max_iter:
                    s["done"] = True
                    continue
            b = s["best"]
            Gb, rb, tb = b["G"], b["r"], b["theta"]
            D = np.sqrt(np.maximum(np.sum(Gb * Gb, axis=0), 1e-300))
            A = np.vstack([Gb, np.sqrt(s["lam"]) * np.diag(D)])
            y = np.concatenate([rb, np.zeros(len(c.params))])
            d, _ = linear_fit(A, y, c.lower() - tb, c.upper() - tb)
            new = np.clip(tb + d, c.lower(), c.upper())
            span = c.upper() - c.lower()
            if np.all(np.abs(new - tb) <= 1e-6 * span):
                s["done"] = True
                continue
            s["theta"] = new
        if it >= 1:
            _prune(states, chi_base)
    fits: dict[str, Fit] = {}
    for s in states:
        c, b = s["c"], s["best"]
        if b is None:
            continue
        cur = fits.get(c.key)
        if cur is None or b["chi2"] < cur.chi2:
            n_starts = cur.starts + 1 if cur else 1
            fits[c.key] = Fit(c, b["theta"], b["chi2"], b["r"], b["out"], b["G"], starts=n_starts, refined=True)
        else:
            cur.starts += 1
    for f in fits.values():
        _finish(f, ev)
    return fits


def _prune(states, chi_base) -> None:
    """Stop refining what cannot matter: starts worse than their candidate's best by more than
    :data:`PRUNE_CHI2`, and candidates whose gain is below :data:`PRUNE_SHARE` of the leader's."""
    done = [s for s in states if s["best"] is not None]
    if not done:
        return
    lead = max(chi_base - s["best"]["chi2"] for s in done)
    best_of: dict[str, float] = {}
    for s in done:
        k = s["c"].key
        best_of[k] = min(best_of.get(k, np.inf), s["best"]["chi2"])
    for s in done:
        if s["done"]:
            continue
        gain = chi_base - s["best"]["chi2"]
        if s["best"]["chi2"] > best_of[s["c"].key] + PRUNE_CHI2 or (lead > 0 and gain < PRUNE_SHARE * lead):
            s["done"] = True


def _rho_by_signal(r, data) -> dict[str, float]:
    out = {}
    for s in data.signals:
        rows = data.rows_of(s)
        rr = r[rows][data.count[s] > 0]
        out[s] = metrics.autocorrelation(rr)
    return out


def effective_n(r, data) -> tuple[float, dict]:
    """Effective sample size of a stacked residual: per signal ``n (1 - rho) / (1 + rho)``, summed."""
    rho = _rho_by_signal(r, data)
    n = sum(metrics.effective_size(int((data.count[s] > 0).sum()), rho[s]) for s in data.signals)
    return n, rho


def _finish(fit: Fit, ev: Evaluator) -> None:
    """Intervals (inflated for autocorrelation) and at-bound flags."""
    c = fit.candidate
    fit.n_eff, fit.rho = effective_n(fit.residual, ev.data)
    n = int(ev.mask.sum())
    G = fit.jacobian
    lo, hi = c.lower(), c.upper()
    span = hi - lo
    fit.at_bound = [p.name for p, v, a, b, s in zip(c.params, fit.theta, lo, hi, span)
                    if min(v - a, b - v) <= 1e-3 * s and v != p.null]
    if G is None or not np.any(G):
        fit.ci = None
        return
    s2 = max(fit.chi2 / max(n - len(c.params), 1), 1.0)
    infl = n / max(fit.n_eff, 1.0)
    JtJ = G.T @ G
    try:
        cov = np.linalg.pinv(JtJ) * s2 * infl
    except np.linalg.LinAlgError:
        fit.ci = None
        return
    sd = np.sqrt(np.maximum(np.diag(cov), 0.0))
    fit.ci = np.stack([np.maximum(fit.theta - Z95 * sd, lo), np.minimum(fit.theta + Z95 * sd, hi)], axis=1)


def linear_fits(cands, screened, ev: Evaluator) -> dict[str, Fit]:
    """Fits from the linear screening alone (for candidates not worth refining): outputs are linearised."""
    fits = {}
    for c in cands:
        th, chi2, G = screened[c.key]
        th0 = c.screening_point()
        r = ev.r0 - G @ (th - th0)
        fit = Fit(c, th, chi2, r, None, G, refined=False)
        _finish(fit, ev)
        fits[c.key] = fit
    return fits


def fit_all(cands: list[Candidate], ev: Evaluator, screened=None) -> dict[str, Fit]:
    """Screen every candidate linearly, refine the promising ones from several starts; one Fit per candidate."""
    screened = dict(screened or {})
    missing = [c for c in cands if c.key not in screened]
    if missing:
        screened.update(screen(missing, ev))
    chi0 = _chi2(ev.r0)
    gains = {c.key: chi0 - screened[c.key][1] for c in cands if c.key in screened}
    order = sorted(gains, key=lambda k: -gains[k])
    best = gains[order[0]] if order else 0.0
    pick = set(order[:REFINE_TOP]) | {k for k in order if gains[k] >= REFINE_SHARE * best and gains[k] > 0}
    to_refine = [c for c in cands if c.key in pick or not c.uses_batch]
    starts = {}
    for c in to_refine:
        th = screened[c.key][0]
        starts[c.key] = [th] + (c.extra_starts(th) if c.uses_batch else c.starts())
    fits = refine(to_refine, starts, ev)
    rest = [c for c in cands if c.key not in fits and c.key in screened]
    fits.update(linear_fits(rest, screened, ev))
    return fits


__all__ = ["Candidate", "LibraryCandidate", "Fit", "Evaluator", "screen", "screen_items", "screen_collect", "refine", "fit_all", "linear_fit",
           "effective_n", "linear_fits"]
