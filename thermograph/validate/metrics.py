"""Error metrics of a model against measurements, and the measurement noise floor.

Every metric takes measured values and model values at the same sample times
(NaN where a sample is missing, ignored). The noise floor of a channel is
estimated from the data, not assumed: the model residual is high-pass filtered
(a local quadratic Savitzky-Golay smoother over a 31 s window removes the
slow, systematic part of the misfit) and the robust spread of what remains is the
per-sample noise. See :func:`noise_floor`.
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import median_filter
from scipy.signal import savgol_filter

from thermograph.simulate.crossing import first_crossing

#: Span of the high-pass window of the noise floor [s]: short against warm-up time scales (minutes) and
#: long against sensor noise correlation (a few s, also a logger interpolating a slower sensor).
NOISE_WINDOW_S = 31.0
#: Samples in that window at one sample a second (odd), used when no sample times are given.
NOISE_WINDOW = int(NOISE_WINDOW_S)
#: Consistency factor of the median absolute deviation for a normal distribution.
MAD_TO_SIGMA = 1.4826
#: Spikes beyond this many robust deviations are clipped before the RMS of the noise.
CLIP = 5.0
#: Span of the running median of the local robust deviation [s] (101 samples at 1 Hz).
LOCAL_S = 101.0
LOCAL = int(LOCAL_S)
#: Warm-up stages by coolant temperature [K]: below 50 degC cold, 50-80 degC warming, above warm.
STAGES = (("cold", -np.inf, 323.15), ("warming", 323.15, 353.15), ("warm", 353.15, np.inf))


def _pair(measured, model):
    y = np.asarray(measured, dtype=float)
    m = np.asarray(model, dtype=float)
    ok = np.isfinite(y) & np.isfinite(m)
    return y[ok], m[ok]


def rmse(measured, model) -> float:
    """Root mean square of ``model - measured`` [unit of the signal]; NaN without samples."""
    y, m = _pair(measured, model)
    return float(np.sqrt(np.mean((m - y) ** 2))) if y.size else float("nan")


def bias(measured, model) -> float:
    """Mean of ``model - measured`` (positive: the model reads high) [unit of the signal]."""
    y, m = _pair(measured, model)
    return float(np.mean(m - y)) if y.size else float("nan")


def max_error(measured, model) -> float:
    """Largest ``|model - measured|`` [unit of the signal]."""
    y, m = _pair(measured, model)
    return float(np.max(np.abs(m - y))) if y.size else float("nan")


def r2(measured, model) -> float:
    """Coefficient of determination ``1 - SS_res / SS_tot`` of the model for the measurement [-].

    NaN when the measurement does not vary (SS_tot = 0) or has fewer than 2 samples.
    """
    y, m = _pair(measured, model)
    if y.size < 2:
        return float("nan")
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    if ss_tot == 0.0:
        return float("nan")
    return 1.0 - float(np.sum((y - m) ** 2)) / ss_tot


def highpass(x, window: int = NOISE_WINDOW) -> tuple[np.ndarray, float]:
    """High-pass part of a sequence: ``x`` minus its local quadratic smooth, and the variance factor.

    Returns ``(hp, factor)`` where, for white noise of variance s^2, ``E[hp^2] = factor s^2``
    (``factor = 1 - h0``, h0 the smoother's central weight).
    """
    x = np.asarray(x, dtype=float)
    w = min(window, x.size - (1 - x.size % 2))
    if w < 5:
        return x - x.mean(), 1.0 - 1.0 / max(x.size, 1)
    smooth = savgol_filter(x, w, 2, mode="interp")
    h0 = savgol_filter(np.eye(1, w, w // 2).ravel(), w, 2, mode="constant")[w // 2]
    return x - smooth, 1.0 - float(h0)


def samples_in(seconds: float, time=None, default: int = NOISE_WINDOW) -> int:
    """Odd number of samples spanning ``seconds`` [s] at the median spacing of ``time`` [s] (``default``
    without times). A window counted in samples would shrink with the logging rate: at 10 Hz, 31 samples
    are 3.1 s, within which a logger interpolating a 1 Hz sensor makes the noise look smooth."""
    if time is None:
        return default
    t = np.asarray(time, dtype=float)
    dt = np.diff(t[np.isfinite(t)])
    dt = dt[dt > 0]
    if not dt.size:
        return default
    n = int(round(seconds / float(np.median(dt))))
    return max(5, n + 1 - n % 2)


def noise_floor(measured, model=None, window: int | None = None, time=None) -> float:
    """Per-sample measurement noise [unit of the signal], estimated from the residual.

    Parameters
    ----------
    measured
        Measured values in sample order (NaN gaps are skipped).
    model
        Model values at the same samples (None: the measurement alone is filtered).
    window
        High-pass window in samples (odd); by default :data:`NOISE_WINDOW_S` seconds of ``time``
        (:data:`NOISE_WINDOW` samples without ``time``).
    time
        Sample times [s], which set the windows' lengths in samples.

    Notes
    -----
    The residual ``r = measured - model`` is split by a local quadratic smoother
    (Savitzky and Golay 1964) over ``window`` samples (31 s); the systematic misfit is slow
    and stays in the smooth part. What the model predicts fast (FMEP following
    speed steps) can leave a scaled copy of its own high-pass part in the residual
    when a multiplicative effect is missing: that copy is regressed out first.
    The spread is the RMS of the high-pass residual with spikes beyond five local
    robust deviations (1.4826 x a running median of the absolute deviation over
    101 s) clipped, corrected
    by the smoother's variance factor ``1 - h0``: the RMS noise an RMSE is held
    against, also when the noise grows with the reading (fuel flow). For white
    noise the estimate is unbiased; for noise correlated over fewer samples than
    the window it is nearly so (unlike first differences, which see only the
    uncorrelated part).
    """
    y = np.asarray(measured, dtype=float)
    m = np.zeros_like(y) if model is None else np.asarray(model, dtype=float)
    ok = np.isfinite(y) & np.isfinite(m)
    if ok.sum() < 3:
        return float("nan")
    t = None if time is None else np.asarray(time, dtype=float)[ok]
    window = samples_in(NOISE_WINDOW_S, t) if window is None else window
    local_n = samples_in(LOCAL_S, t, LOCAL)
    r, fac = highpass(y[ok] - m[ok], window)
    if model is not None:
        hm, _ = highpass(m[ok], window)
        d = float(hm @ hm)
        if d > 0:
            r = r - (r @ hm) / d * hm
    r = r - np.median(r)
    # RMS of what remains with spikes clipped at CLIP local robust deviations (a running median of |r| over
    # LOCAL_S seconds): for Gaussian noise the same as the MAD estimate, and for noise that grows with the
    # reading (fuel flow, a few % of it) the RMS noise that an RMSE is held against
    local = MAD_TO_SIGMA * median_filter(np.abs(r), size=min(local_n, r.size), mode="nearest")
    floor = MAD_TO_SIGMA * float(np.median(np.abs(r)))
    lim = CLIP * np.maximum(local, 0.1 * floor)
    if not np.any(lim > 0):
        return float(np.sqrt(np.mean(r * r) / fac))
    rc = np.clip(r, -lim, lim)
    return float(np.sqrt(np.mean(rc * rc) / fac))


def autocorrelation(r) -> float:
    """Lag-1 autocorrelation of a residual sequence (NaN skipped; 0 for fewer than 3 samples) [-]."""
    r = np.asarray(r, dtype=float)
    r = r[np.isfinite(r)]
    if r.size < 3:
        return 0.0
    r = r - r.mean()
    d = float(r @ r)
    return float(np.clip((r[1:] @ r[:-1]) / d, -0.99, 0.99)) if d > 0 else 0.0


def effective_size(n: int, rho: float) -> float:
    """Effective number of independent samples of an AR(1) residual: ``n (1 - rho) / (1 + rho)``, >= 1."""
    rho = max(float(rho), 0.0)
    return float(max(1.0, n * (1.0 - rho) / (1.0 + rho)))


def table(measured, model, floor: float | None = None) -> dict:
    """The metrics of one signal as a dict: n, rmse, bias, max_error, r2, noise_floor, rmse_over_noise."""
    y, m = _pair(measured, model)
    floor = noise_floor(measured, model) if floor is None else floor
    e = rmse(y, m)
    return {"n": int(y.size), "rmse": e, "bias": bias(y, m), "max_error": max_error(y, m), "r2": r2(y, m),
            "noise_floor": floor, "rmse_over_noise": e / floor if floor and np.isfinite(floor) and floor > 0
            else float("nan")}


KELVIN = 273.15
#: Warm-up milestones compared between model and measurement [K] (40-90 degC; 90 degC is the thesis's
#: fully warm oil, Section 3.9).
WARM_UP_K = tuple(KELVIN + c for c in (40.0, 60.0, 80.0, 90.0))


def warm_up_times(time, measured, model, levels=WARM_UP_K, window: int | None = None) -> dict:
    """When the model and the measurement first reach each temperature level [K], and model minus measured [s].

    The measurement is smoothed first (the quadratic Savitzky-Golay smoother of :func:`highpass`), so that
    sensor noise does not cross a level early. Only levels the measurement passes during the test, from
    below, are listed: ``{"40": {"measured": t, "model": t or None, "difference": t_model - t_measured or
    None}, ...}`` with keys in degC.
    """
    t = np.asarray(time, dtype=float)
    y, m = np.asarray(measured, dtype=float), np.asarray(model, dtype=float)
    ok = np.isfinite(y)
    if ok.sum() < 5:
        return {}
    window = samples_in(NOISE_WINDOW_S, t[ok]) if window is None else window
    ys = y[ok] - highpass(y[ok], window)[0]
    out = {}
    for level in levels:
        if not ys[0] < level <= ys.max():
            continue
        tm, tx = first_crossing(t, m, level), first_crossing(t[ok], ys, level)
        out[f"{level - KELVIN:g}"] = {"measured": tx, "model": tm,
                                      "difference": None if tm is None else tm - tx}
    return out


def phase_masks(time, phases) -> dict[str, np.ndarray]:
    """Boolean masks of ``time`` [s] for each (label, start [s], end [s]); the last phase is closed."""
    t = np.asarray(time, dtype=float)
    out = {}
    for i, (label, a, b) in enumerate(phases):
        last = i == len(phases) - 1
        out[label] = (t >= a) & ((t <= b) if last else (t < b))
    return out


def stage_masks(T_reference) -> dict[str, np.ndarray]:
    """Warm-up stage masks from a reference temperature [K] (coolant): see :data:`STAGES`."""
    T = np.asarray(T_reference, dtype=float)
    return {label: (T >= lo) & (T < hi) for label, lo, hi in STAGES}


__all__ = ["rmse", "bias", "max_error", "r2", "noise_floor", "highpass", "autocorrelation", "effective_size",
           "table", "phase_masks", "stage_masks", "STAGES"]
