"""Where the model fails: error maps, residual trends against drivers, nodal energy residuals, calibration or structure.

- :func:`error_map`: signal x phase (and warm-up stage) map of RMSE over the noise floor.
- :func:`driver_trends`: each signal's residual binned against the drivers (speed,
  load, oil and coolant temperatures and their difference); the driver whose bins
  explain most of the residual's variance names the trend.
- :func:`nodal_residuals`: for a measured state node, the heat [W] its balance
  misses: ``C dT/dt`` of the smoothed measurement minus the modelled flows,
  evaluated from the compiled equations with the measured temperatures put in
  place of the modelled ones. It puts the error on a node, not only on a sensor.
  A node tied tightly to its neighbours (a liner between piston and coolant)
  shows large watts for a small temperature error, so each residual is also
  given as the temperature error that would close it (mean W over the node's
  conductance ``-C df/dT``) and over the sensor's noise floor (``z``).
- :func:`calibration_test`: does the residual lie in the span of the existing
  parameters' sensitivities (re-tuning every one within +-25 % removes it: a
  calibration problem) or outside (structural: something is missing)?
"""

from __future__ import annotations

import math

import numpy as np
from scipy.signal import savgol_filter

from thermograph.validate.batch import Variant
from thermograph.validate.effects import EffectParameter
from thermograph.validate.fitting import Candidate, linear_fit

#: Smoothing window of measured temperatures for their derivative [s].
SMOOTH_S = 61.0
TREND_BINS = 6
#: A residual counts as calibration when re-tuning removes this share of its excess over the noise.
CALIBRATION_SHARE = 0.9
#: A chi2 excess below this share of the sample count is noise (the floors are estimated to a few per cent).
NOISE_EXCESS = 0.1
#: Relative range of the re-tuning, +-25 %: a typical uncertainty of lumped-model constants (capacities,
#: areas, coefficients) before calibration.
CAL_LO, CAL_HI = -0.25, 0.25


def error_map(cmp) -> dict:
    """``{"columns": [phase and stage labels], "rows": [{"signal", "cells": [rmse/noise or None]}]}``."""
    cols = [p[0] for p in cmp.setup.phases]
    stages = []
    for s in cmp.signals:
        stages += [k for k in cmp.by_stage[s] if k not in stages]
    labels = cols + [f"stage: {k}" for k in stages]
    rows = []
    for s in cmp.signals:
        cells = []
        for c in cols:
            t = cmp.by_phase[s].get(c)
            cells.append(None if t is None or not np.isfinite(t["rmse_over_noise"]) else float(t["rmse_over_noise"]))
        for c in stages:
            t = cmp.by_stage[s].get(c)
            cells.append(None if t is None or not np.isfinite(t["rmse_over_noise"]) else float(t["rmse_over_noise"]))
        rows.append({"signal": s, "overall": cmp.overall[s]["rmse_over_noise"], "cells": cells})
    return {"columns": labels, "rows": rows}


def _drivers(cmp, data) -> dict[str, np.ndarray]:
    res = cmp.result
    obs = res.observables
    model = res.model
    out = {}
    for name in ("N", "torque"):
        if name in model.inputs:
            out[name] = res.U[model.inputs.index(name)]
    meas = {s: data.value[s] for s in data.signals}

    def temp(node):
        key = f"T:{node}"
        if key in meas and np.isfinite(meas[key]).sum() > 10:
            v = meas[key]
            ok = np.isfinite(v)
            return np.interp(data.grid, data.grid[ok], v[ok])
        return obs.get(key)

    from thermograph.validate.roles import resolve_roles
    r = resolve_roles(model.graph)
    Ts = temp(r.sump) if r.sump else None
    Tc = temp(r.coolant) if r.coolant else None
    if Ts is not None:
        out[f"T_{r.sump} [K]"] = Ts
    if Tc is not None:
        out[f"T_{r.coolant} [K]"] = Tc
    if Ts is not None and Tc is not None:
        out[f"T_{r.sump} - T_{r.coolant} [K]"] = Ts - Tc
    return out


def driver_trends(cmp, data, base_outputs) -> dict:
    """For each signal: binned mean residual against each driver and the driver that explains most.

    The explained share is the between-bin variance of the bin means over the
    residual variance (eta^2); its sign says whether the residual rises with the driver.
    """
    drivers = _drivers(cmp, data)
    out = {}
    for s in data.signals:
        ok = data.count[s] > 0
        r = (data.value[s] - base_outputs[s])[ok]
        if r.size < 3 * TREND_BINS:
            continue
        tot = float(np.sum((r - r.mean()) ** 2))
        rows = {}
        for name, d in drivers.items():
            x = np.asarray(d)[ok]
            edges = np.unique(np.quantile(x, np.linspace(0, 1, TREND_BINS + 1)))
            if edges.size < 3:
                continue
            idx = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, edges.size - 2)
            means, centres, counts = [], [], []
            for b in range(edges.size - 1):
                sel = idx == b
                if sel.any():
                    means.append(float(r[sel].mean()))
                    centres.append(float(x[sel].mean()))
                    counts.append(int(sel.sum()))
            means, counts = np.array(means), np.array(counts)
            eta2 = float(np.sum(counts * (means - r.mean()) ** 2) / tot) if tot > 0 else 0.0
            slope = float(np.sign(np.corrcoef(x, r)[0, 1])) if np.std(x) > 0 and np.std(r) > 0 else 0.0
            rows[name] = {"centres": centres, "means": means.tolist(), "eta2": eta2, "direction": slope}
        if rows:
            best = max(rows, key=lambda k: rows[k]["eta2"])
            out[s] = {"drivers": rows, "best": best}
    return out


def nodal_residuals(cmp, data) -> dict:
    """Heat missing at each measured state node [W]: ``C dT/dt`` (smoothed measurement) minus the modelled flows.

    Returns ``{node: {"series": W on the grid, "mean": W, "rms": W, "phases": {label: mean W}}}``.
    """
    res = cmp.result
    model = res.model
    grid = data.grid
    h = float(grid[1] - grid[0])
    X = np.array(res.T, dtype=float)
    measured = []
    for s in data.signals:
        node = s[2:] if s.startswith("T:") else None
        if node in model.states:
            v = data.value[s]
            ok = np.isfinite(v)
            if ok.sum() < 20:
                continue
            w = int(SMOOTH_S / h) | 1
            w = min(w, (ok.sum() // 2) * 2 - 1)
            y = np.interp(grid, grid[ok], v[ok])
            X[model.states.index(node)] = savgol_filter(y, w, 2)
            measured.append((node, savgol_filter(y, w, 2, deriv=1, delta=h)))
    if not measured:
        return {}
    z = np.vstack([X, np.zeros((model.q, grid.size))])
    f = model.rhs(res.time, z, res.U, res.S)[: model.n]
    C = model.capacities()
    out = {}
    from thermograph.validate.metrics import phase_masks
    masks = phase_masks(grid, cmp.setup.phases)
    k_mid = grid.size // 2
    J = model.jacobian(res.time[k_mid], z[:, k_mid], res.U[:, k_mid], res.S[:, k_mid], sparse=False)
    for node, dT in measured:
        i = model.states.index(node)
        R = C[i] * (dT - f[i])
        G = max(-C[i] * float(J[i, i]), 1e-9)   # W/K: how strongly the node is tied to its neighbours
        sigma = cmp.noise.get(f"T:{node}", float("nan"))
        equiv = float(R.mean()) / G
        out[node] = {"series": R, "mean": float(R.mean()), "rms": float(np.sqrt(np.mean(R * R))),
                     "conductance": G, "equivalent_K": equiv,
                     "z": abs(equiv) / sigma if sigma and np.isfinite(sigma) else float("nan"),
                     "phases": {k: float(R[m].mean()) for k, m in masks.items() if m.any()}}
    return out


def _at_most_one(name: str, unit: str, description: str) -> bool:
    """An efficiency or effectiveness (eta_c, eps_cooler): a dimensionless ratio that cannot pass 1."""
    words = description.lower()
    return unit in ("", "-") and (name.startswith(("eta_", "eps_")) or "efficiency" in words
                                  or "effectiveness" in words)


class CalibrationParameter(Candidate):
    """One existing base parameter re-tuned within +-25 % of its value (for the calibration test), an efficiency
    or effectiveness no higher than 1 (eta_c 0.98 would otherwise be tried at 1.225)."""

    def __init__(self, name: str, value: float, capped: bool = False):
        self.key = f"calibrate:{name}"
        self.title = f"re-tune {name}"
        self.kind = "calibration"
        self.name = name
        self.value = value
        span = abs(value)
        upper = value + CAL_HI * span
        if capped and 0 < value <= 1:
            upper = min(upper, 1.0)
        self.params = (EffectParameter(name, value, value + CAL_LO * span, upper, "",
                                       f"existing parameter {name}", step=1e-3 * span),)

    def variant(self, theta):
        return Variant({self.name: float(theta[0])}, label=self.key)


def calibration_candidates(model, exclude=()) -> list[CalibrationParameter]:
    """A calibration pseudo-candidate for every non-zero base parameter (not the effects', the displacement, counts)."""
    out = []
    skip = set(exclude) | {model.graph.displacement}
    for name in model.base_parameters:
        if name in skip:
            continue
        v = model.parameter(name)
        if v != 0 and math.isfinite(v) and not (float(v).is_integer() and abs(v) < 100):  # counts are not tuned
            p = model.graph.parameters.get(name)
            out.append(CalibrationParameter(name, v, p is not None and _at_most_one(name, p.unit, p.description)))
    return out


def calibration_test(cals, screened, r0, n: int, n_eff: float | None = None) -> dict:
    """Bounded linear re-tuning of every existing parameter together against the base residual.

    Returns the share of the excess chi2 (over the noise expectation ``n``) it
    removes, whether what remains is still significant, the verdict and the
    parameters that would move most. ``calibration``: re-tuning removes at least
    :data:`CALIBRATION_SHARE` of the excess and leaves a residual consistent with
    the noise (excess below three standard deviations of chi2 on the effective
    sample size); ``structural``: it does not; ``none``: there is no excess to explain.
    """
    n_eff = float(n if n_eff is None else n_eff)
    cols, lo, hi, names, vals = [], [], [], [], []
    for c in cals:
        if c.key not in screened:
            continue
        G = screened[c.key][2][:, 0]
        if not np.any(G):
            continue
        cols.append(G)
        lo.append(c.lower()[0] - c.value)
        hi.append(c.upper()[0] - c.value)
        names.append(c.name)
        vals.append(c.value)
    chi0 = float(r0 @ r0)
    excess = chi0 - n
    f = n_eff / max(n, 1)
    # chi2 excess that is still noise: three standard deviations of chi2 on the effective sample size, and at
    # least NOISE_EXCESS of n (the noise floors are estimated from the same data, to a few per cent)
    limit = max(3.0 * math.sqrt(2.0 * max(n_eff, 1.0)) / max(f, 1e-12), NOISE_EXCESS * n)
    if not cols:
        return {"kind": "none" if excess <= limit else "structural", "share": 0.0, "chi2_before": chi0,
                "chi2_after": chi0, "remaining_significant": excess > limit, "parameters": []}
    G = np.stack(cols, axis=1)
    d, chi = linear_fit(G, r0, np.array(lo), np.array(hi))
    share = (chi0 - chi) / excess if excess > 0 else 0.0
    contrib = np.abs(G * d).sum(axis=0)
    top = np.argsort(-contrib)[:5]
    params = [{"name": names[j], "value": vals[j], "change_relative": float(d[j] / vals[j])}
              for j in top if abs(d[j]) > 0]
    remaining = chi - n > limit
    if excess <= limit:
        kind = "none"
    else:
        kind = "calibration" if share >= CALIBRATION_SHARE and not remaining else "structural"
    return {"kind": kind, "share": float(share), "chi2_before": chi0, "chi2_after": float(chi),
            "remaining_significant": bool(remaining), "parameters": params}


__all__ = ["error_map", "driver_trends", "nodal_residuals", "calibration_test", "calibration_candidates",
           "CalibrationParameter"]
