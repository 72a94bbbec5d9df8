"""Error metrics and the noise floor estimate."""

import numpy as np
import pytest

from thermograph.validate import metrics


def test_hand_values():
    y = np.array([1.0, 2.0, 3.0, np.nan])
    m = np.array([1.0, 3.0, 5.0, 7.0])
    # errors 0, 1, 2 (the NaN sample is ignored): RMSE sqrt(5/3), bias 1, max 2
    assert metrics.rmse(y, m) == pytest.approx(np.sqrt(5 / 3))
    assert metrics.bias(y, m) == pytest.approx(1.0)
    assert metrics.max_error(y, m) == pytest.approx(2.0)
    # SS_res = 5, SS_tot = 2 -> R2 = 1 - 5/2
    assert metrics.r2(y, m) == pytest.approx(-1.5)
    assert np.isnan(metrics.r2([2.0, 2.0], [2.0, 2.0]))


def test_noise_floor_white_noise_unbiased():
    # 40 seeds of unit white noise on a warm-up curve: the mean estimate is 1 within 2 %
    # (standard error of a MAD-based sigma from 1200 samples ~ 0.03/sqrt(40) ~ 0.005)
    t = np.arange(1200.0)
    y = 80 * (1 - np.exp(-t / 300))
    est = [metrics.noise_floor(y + np.random.default_rng(s).normal(size=t.size), y) for s in range(40)]
    assert np.mean(est) == pytest.approx(1.0, abs=0.02)


def test_noise_floor_ignores_slow_misfit_and_scaled_fast_misfit():
    rng = np.random.default_rng(1)
    t = np.arange(1200.0)
    model = 30 + 10 * np.sin(t / 7.0)        # fast model structure (like FMEP following speed)
    noise = 2.0 * rng.normal(size=t.size)
    slow = 5 * (1 - np.exp(-t / 200))       # a slow systematic misfit
    measured = 1.1 * model + slow + noise   # and a missing 10 % factor
    assert metrics.noise_floor(measured, model) == pytest.approx(2.0, rel=0.1)
    # the rms error is far above: the floor is not the error
    assert metrics.rmse(measured, model) > 3.0


def test_noise_floor_correlated_noise():
    # AR(1) with rho = 0.3 (the synthetic thermocouples): the window of 31 samples sees nearly all of it
    rng = np.random.default_rng(2)
    w = rng.normal(size=5000)
    e = np.empty_like(w)
    e[0] = w[0]
    for i in range(1, w.size):
        e[i] = 0.3 * e[i - 1] + np.sqrt(1 - 0.09) * w[i]
    assert metrics.noise_floor(e) == pytest.approx(1.0, rel=0.08)


def test_noise_floor_window_in_seconds_for_a_logger_interpolating_a_slower_sensor():
    # a 1 Hz thermocouple of unit white noise logged at 10 Hz by linear interpolation: between two
    # readings a and b the logged noise is (1 - u) a + u b, whose mean square over u in [0, 1] is
    # 1/3 + 1/3 = 2/3, so the per-sample RMS noise is sqrt(2/3) = 0.816
    rng = np.random.default_rng(3)
    t1 = np.arange(0.0, 1800.0)
    t10 = np.arange(0.0, 1799.0, 0.1)
    curve = 300 + 60 * (1 - np.exp(-t10 / 400))
    measured = curve + np.interp(t10, t1, rng.normal(size=t1.size))
    assert metrics.samples_in(metrics.NOISE_WINDOW_S, t10) == 311
    assert metrics.noise_floor(measured, curve, time=t10) == pytest.approx(np.sqrt(2 / 3), rel=0.1)
    # a window of 31 samples (3.1 s) follows the interpolated noise and sees a third of it
    assert metrics.noise_floor(measured, curve, window=31) < 0.4
    # at 1 Hz the window in seconds is the 31 samples it always was
    assert metrics.samples_in(metrics.NOISE_WINDOW_S, t1) == metrics.NOISE_WINDOW


def test_effective_size_and_autocorrelation():
    assert metrics.effective_size(100, 0.0) == 100
    assert metrics.effective_size(100, 0.5) == pytest.approx(100 / 3)
    assert metrics.effective_size(10, 0.99) >= 1.0
    x = np.sin(np.arange(200) / 20.0)
    assert metrics.autocorrelation(x) > 0.9
    assert abs(metrics.autocorrelation(np.random.default_rng(0).normal(size=2000))) < 0.1


def test_phase_and_stage_masks():
    t = np.array([0.0, 100.0, 195.0, 300.0, 390.0])
    m = metrics.phase_masks(t, [("UDC1", 0, 195), ("UDC2", 195, 390)])
    assert list(m["UDC1"]) == [True, True, False, False, False]
    assert list(m["UDC2"]) == [False, False, True, True, True]   # the last phase is closed
    s = metrics.stage_masks(np.array([300.0, 330.0, 360.0]))
    assert [k for k, v in s.items() if v[0]] == ["cold"] and s["warming"][1] and s["warm"][2]


def test_table_rmse_over_noise():
    tab = metrics.table([1.0, 2.0], [2.0, 3.0], floor=0.5)
    assert tab["rmse"] == 1.0 and tab["rmse_over_noise"] == 2.0 and tab["n"] == 2


def test_noise_floor_of_noise_that_grows_with_the_reading():
    # fuel flow with 3 % noise between 0.1 and 1.5 g/s: the floor is the RMS noise (what an RMSE of pure
    # noise equals), 0.03 x RMS(fuel), not the median sample's
    rng = np.random.default_rng(5)
    t = np.arange(3000.0)
    fuel = 0.8 + 0.7 * np.sin(t / 40.0)
    y = fuel * (1 + 0.03 * rng.normal(size=t.size))
    expected = 0.03 * np.sqrt(np.mean(fuel ** 2))
    assert metrics.noise_floor(y, fuel) == pytest.approx(expected, rel=0.08)
    assert metrics.rmse(y, fuel) == pytest.approx(expected, rel=0.08)


def test_warm_up_times_of_a_late_model_against_noisy_measurements():
    # first-order warm-up T = 20 + 80 (1 - exp(-t/300)) degC measured at 1 Hz with 0.3 K noise; the model is the same
    # curve 40 s late. Each level L is reached at t* = -300 ln(1 - (L - 20)/80) (40 degC: 86 s ... 90 degC: 624 s)
    rng = np.random.default_rng(4)
    t = np.arange(0.0, 1501.0)
    curve = lambda s: 293.15 + 80.0 * (1.0 - np.exp(-np.maximum(s, 0.0) / 300.0))  # noqa: E731
    w = metrics.warm_up_times(t, curve(t) + rng.normal(0.0, 0.3, t.size), curve(t - 40.0))
    assert list(w) == ["40", "60", "80", "90"]
    for level, v in w.items():
        t_star = -300.0 * np.log(1.0 - (float(level) - 20.0) / 80.0)
        assert v["measured"] == pytest.approx(t_star, abs=5.0), level   # the smoothed measurement, noise < 5 s
        assert v["model"] == pytest.approx(t_star + 40.0, abs=1e-3), level  # linear interpolation of 1 s samples
        assert v["difference"] == pytest.approx(40.0, abs=5.0), level
    # a measurement that starts above 60 degC lists only the levels it passes from below; a model that never gets
    # there has no time
    w = metrics.warm_up_times(t, curve(t + 400.0), np.full(t.size, 300.0))
    assert list(w) == ["80", "90"] and w["90"]["model"] is None and w["90"]["difference"] is None
