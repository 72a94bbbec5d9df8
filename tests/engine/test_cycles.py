"""Drive cycles: the NEDC trace, derived engine schedules, CSV format and errors.

Reference values: the NEDC distances in shared/reference/README (from the
regulation's breakpoints), hand calculations from the breakpoints, and the
thesis's statements (Section 4.5: never 2000 rpm; Section 6.4.1: 30 N m idle,
12 stops of 15 s; Section 4.8: a 60 K coolant plunge).
"""

import math
from pathlib import Path

import numpy as np
import pytest

from thermograph.engine import cycles
from thermograph.engine.cycles import (DriveCycle, anedc, cycle_statistics, fixed, get_cycle, nedc,
                                       nedc_speed_trace, parse_fixed, standing_periods, stop_start)
from thermograph.errors import MeasurementError, ThermographError

DATA = Path(cycles.__file__).parent / "data"
IDLE_POWER = 30.0 * 750.0 * 2 * math.pi / 60  # 30 N m at 750 rpm = 2356.2 W


def _km(cycle, column, a=None, b=None):
    t = cycle.time
    m = np.ones(t.size, bool) if a is None else (t >= a) & (t <= b)
    return np.trapezoid(cycle.columns[column][m], t[m]) / 3.6 / 1000.0  # km/h * s -> km


# -- the NEDC speed trace ------------------------------------------------------

def test_nedc_trace_distances_match_the_regulation():
    # shared/reference/README: one ECE-15 = 1.018 km, EUDC = 6.955 km, whole cycle 11.03 km, 0-1180 s.
    trace = nedc_speed_trace()
    assert trace.duration == 1180.0
    assert _km(trace, "speed_manual_kmh") == pytest.approx(11.03, abs=0.005)
    for label, a, b in trace.phases[:4]:
        assert _km(trace, "speed_manual_kmh", a, b) == pytest.approx(1.018, abs=0.0005), label
    assert _km(trace, "speed_manual_kmh", 780, 1180) == pytest.approx(6.955, abs=0.0005)
    assert trace.columns["speed_manual_kmh"].max() == pytest.approx(120.0)


def test_nedc_automatic_profile_distance_by_hand():
    # Automatic profile: straight-line launches 0-15 km/h in 4 s, 0-32 in 12 s, 0-50 in 26 s
    # (ECE) and 0-70 in 41 s (EUDC). ECE area, km/h*s: 30 + 120 + 40 + 192 + 768 + 183 + 650
    # + 600 + 340 + 525 + 172.5 = 3620.5 -> 1.005694 km. EUDC: the manual 0-70 launch covers
    # 1582.5 km/h*s, the straight line 35 * 41 = 1435, so 6.955 km - 147.5/3600 km.
    trace = nedc_speed_trace()
    assert _km(trace, "speed_auto_kmh", 0, 195) == pytest.approx(3620.5 / 3600, abs=2e-6)
    assert _km(trace, "speed_auto_kmh", 780, 1180) == pytest.approx(6.954861 - 147.5 / 3600, abs=2e-6)


def test_nedc_phases():
    phases = nedc().phases
    assert [p[0] for p in phases] == ["UDC1", "UDC2", "UDC3", "UDC4", "EUDC"]
    assert [p[2] - p[1] for p in phases] == [195.0] * 4 + [400.0]
    assert nedc().phase_at(800.0) == "EUDC" and nedc().phase_at(1180.0) == "EUDC"


# -- the engine schedules ---------------------------------------------------------

@pytest.mark.parametrize("name", ["nedc", "anedc", "anedc-stop-start"])
def test_engine_speed_never_reaches_2000_rpm(name):
    # Thesis Section 4.5: the VIPER engine "never reaches 2000rpm through the cycle".
    c = get_cycle(name)
    assert c.duration == 1180.0
    assert c.columns["N"].max() < 2000.0
    # negative only where the wheels would drive the engine (the nedc's overrun); the aNEDC's dynamometer absorbs
    fired = c.columns["overrun"] == 0 if "overrun" in c else np.ones(c.time.size, bool)
    assert c.columns["torque"][fired].min() >= 0.0


@pytest.mark.parametrize("name", ["nedc", "anedc"])
def test_loaded_idle_of_30_nm_while_standing(name):
    # Thesis Section 6.4.1: idle periods with a 30 N m load (gearbox + FEAD).
    c = get_cycle(name)
    stand = c.columns["speed"] == 0
    inner = stand & np.roll(stand, 1) & np.roll(stand, -1)  # away from launch/stop ramps
    assert inner.sum() > 200
    np.testing.assert_array_equal(c.columns["torque"][inner], 30.0)
    np.testing.assert_array_equal(c.columns["N"][inner], 750.0)


def test_nedc_idle_time_by_hand():
    # Standing time per ECE-15: 11 + 21 + 21 + 7 s = 60 s; EUDC: 20 + 20 s -> 4 * 60 + 40 = 280 s.
    assert cycle_statistics(nedc())["idle_s"] == pytest.approx(280.0, abs=0.1)


def test_nedc_overrun_is_flagged_with_the_negative_demand():
    # the engine model, not the cycle, knows the motoring torque: the cycle passes the driveline's demand
    c = nedc()
    over = c.columns["overrun"] == 1
    assert over.any()
    assert np.all(c.columns["torque"][over] < 0)
    assert np.all(c.columns["torque"][~over] >= 0)
    # only while the car decelerates
    assert np.all(np.gradient(c.columns["speed"], c.time)[over] < 0)


def test_anedc_follows_dynamometer_rate_limits():
    c = anedc()
    dn = np.abs(np.diff(c.columns["N"]))
    dt = np.abs(np.diff(c.columns["torque"]))
    assert dn.max() <= cycles.ANEDC_SPEED_RATE + 0.1  # rounding to 0.1 rpm
    assert dt.max() <= cycles.ANEDC_TORQUE_RATE + 0.01
    # the vehicle-derived schedule has faster steps (gear shifts), which is why it is smoothed
    assert np.abs(np.diff(nedc().columns["N"])).max() > cycles.ANEDC_SPEED_RATE


def test_anedc_keeps_the_cycle_work():
    # Thesis Section 1.1: the aNEDC has "comparable fuel consumption ... to those of the NEDC".
    # The smoothing preserves each signal's integral, so the brake work stays within 1 %.
    a = cycle_statistics(anedc())["positive_brake_work_MJ"]
    n = cycle_statistics(nedc())["positive_brake_work_MJ"]
    assert a == pytest.approx(n, rel=0.01)


@pytest.mark.parametrize("name", sorted(cycles.SHIPPED))
def test_shipped_file_equals_its_generator(name):
    filename, build = cycles.SHIPPED[name]
    path = DATA / filename
    assert path.exists(), f"{path} missing: run python -m thermograph.engine.cycles"
    shipped = DriveCycle.from_csv(path)
    generated = build()
    assert shipped.name == generated.name == name
    assert shipped.phases == generated.phases
    assert shipped.provenance == generated.provenance
    assert dict(shipped.interpolation) == dict(generated.interpolation)
    np.testing.assert_array_equal(shipped.time, generated.time)
    assert shipped.names == generated.names
    for key in generated.names:
        # files carry 10 significant digits; the generators round to 0.1 rpm, 0.01 N m, 1 mK
        np.testing.assert_allclose(shipped.columns[key], generated.columns[key], rtol=1e-9, atol=1e-9,
                                   err_msg=key)


def test_shipped_files_state_their_provenance():
    for filename, _ in cycles.SHIPPED.values():
        text = (DATA / filename).read_text()
        assert "thesis Section" in text and "Generated by thermograph.engine.cycles" in text
    assert (DATA / "nedc_1hz.csv").read_text().startswith("# NEDC")
    assert "CO2MPAS" in (DATA / "nedc_1hz.csv").read_text()


# -- stop-start ----------------------------------------------------------------------

def _off_periods(c):
    on = c.columns["engine_on"]
    starts = np.flatnonzero((on[1:] == 0) & (on[:-1] == 1)) + 1
    ends = np.flatnonzero((on[1:] == 1) & (on[:-1] == 0)) + 1
    return [(c.time[a], c.time[b]) for a, b in zip(starts, ends)]


def test_stop_start_has_twelve_stops_of_fifteen_seconds():
    # Thesis Section 6.4.1: "A total of 12 stops, of 15 second duration".
    c = get_cycle("anedc-stop-start")
    periods = _off_periods(c)
    assert len(periods) == 12
    assert all(b - a == 15.0 for a, b in periods)
    assert cycle_statistics(c)["engine_off_s"] == pytest.approx(12 * 15.0, abs=0.1)
    off = c.columns["engine_on"] == 0
    np.testing.assert_array_equal(c.columns["N"][off], 0.0)
    np.testing.assert_array_equal(c.columns["torque"][off], 0.0)
    # only where the vehicle stands
    for a, b in periods:
        assert np.all(c.value("speed", np.arange(a, b + 1.0)) == 0.0)


def test_stop_start_uses_the_twelve_stops_within_the_drive():
    # 14 standstills: the first (0-11 s, start of test) and the last (1160-1180 s) are not stops.
    stands = standing_periods(anedc())
    assert len(stands) == 14
    assert stands[0] == (0.0, 11.0) and stands[-1] == (1160.0, 1180.0)


def test_stop_start_removes_the_loaded_idle_work_by_hand():
    # Each stop replaces 16 s of idle power P0 (the second before, 15 s off) by two 1 s ramps
    # where N and torque both fall (or rise) linearly: integral P0/3 each -> 16 - 2/3 = 46/3 s.
    removed = (cycle_statistics(anedc())["positive_brake_work_MJ"]
               - cycle_statistics(stop_start())["positive_brake_work_MJ"])
    assert removed * 1e6 == pytest.approx(12 * 46 / 3 * IDLE_POWER, rel=0.005)


# -- coolant plunge ------------------------------------------------------------------

def test_plunge_imposes_a_60_K_drop_on_the_warm_engine():
    # Thesis Section 4.8: cold water "plunged the temperature of coolant in the engine by 60 degC".
    c = get_cycle("plunge")
    temp = c.columns["T_coolant_imposed"]  # K inside
    assert temp[0] == pytest.approx(363.15)  # fully warm 90 degC (thesis Section 3: fully warm 90 degC)
    assert temp.max() - temp.min() == pytest.approx(60.0, abs=1e-6)
    t_min = c.time[np.argmin(temp)]
    assert t_min == cycles.PLUNGE_START_S + cycles.PLUNGE_DROP_S  # fast: within 15 s
    # exponential recovery: one time constant later, 60/e = 22.07 K below warm
    t1 = t_min + cycles.PLUNGE_RECOVERY_TAU_S
    assert 363.15 - c.value("T_coolant_imposed", t1) == pytest.approx(60 / math.e, abs=1e-3)
    assert np.all(c.columns["N"] == 1500.0) and np.all(c.columns["torque"] == 60.0)


def test_plunge_file_is_in_degC():
    text = (DATA / "plunge.csv").read_text()
    assert "T_coolant_imposed [degC]" in text
    assert "\n0,1500,60,1,90\n" in text
    assert "SYNTHETIC" in text


# -- fixed and the registry -------------------------------------------------------------

def test_fixed_cycle():
    c = parse_fixed("fixed:2000:30:2400")
    assert c.name == "fixed:2000:30:2400"
    assert c.value("N", 1234.5) == 2000.0 and c.value("torque", 0.0) == 30.0
    assert c.duration == 2400.0 and c.engine_on(10.0) == 1.0
    # 2000 rpm * 2 pi / 60 * 30 N m * 2400 s = 15.080 MJ
    assert cycle_statistics(c)["brake_work_MJ"] == pytest.approx(15.0796, rel=1e-4)


@pytest.mark.parametrize("spec, match", [
    ("fixed:2000:30", r"expected fixed:RPM:NM:SECONDS.*got 2 fields"),
    ("fixed:abc:30:10", r"a field is not a number"),
    ("fixed:-5:30:10", r"must be > 0.*expected fixed"),
    ("fixed:2000:30:0", r"must be > 0"),
    ("fixed:2000:nan:10", r"finite number"),
])
def test_fixed_spec_errors(spec, match):
    with pytest.raises(ThermographError, match=match):
        get_cycle(spec)


def test_get_cycle_names_and_errors(tmp_path):
    for name in cycles.CYCLE_NAMES:
        assert get_cycle(name).name == name
    assert get_cycle("ANEDC").name == "anedc"
    c = fixed(1500, 60, 100)
    assert get_cycle(c) is c
    path = c.to_csv(tmp_path / "mine.csv")
    assert get_cycle(str(path)).value("N", 50.0) == 1500.0
    with pytest.raises(ThermographError, match=r"unknown cycle; known cycles are nedc, anedc"):
        get_cycle("wltp")
    with pytest.raises(ThermographError, match=r"no such cycle file"):
        get_cycle(str(tmp_path / "missing.csv"))


# -- the data object -----------------------------------------------------------------

def _sample_cycle():
    t = [0.0, 1.0, 2.5, 4.0]
    return DriveCycle("demo", t, {
        "N": [750.0, 1000.0, 1500.0, 0.0],
        "torque": [30.0, -5.0, 80.0, 0.0],
        "engine_on": [1, 1, 1, 0],
        "speed": [0.0, 2.0, 5.0, 0.0],
        "T_coolant_imposed": [363.15, 350.0, 303.15, 310.0],
        "custom": [1.0, 2.0, 3.0, 4.0],
    }, phases=[("a", 0.0, 2.5), ("b", 2.5, 4.0)], provenance="line one\nline two",
        interpolation={"custom": "previous"})


def test_value_linear_and_previous_vectorised():
    c = _sample_cycle()
    assert c.value("N", 0.5) == 875.0
    np.testing.assert_allclose(c.value("N", np.array([0.0, 1.75, 4.0])), [750.0, 1250.0, 0.0])
    assert c.value("engine_on", 3.99) == 1.0 and c.value("engine_on", 4.0) == 0.0
    np.testing.assert_array_equal(c.value("custom", [0.9, 1.0, 3.0]), [1.0, 2.0, 3.0])
    assert c.value("N", np.zeros((2, 3))).shape == (2, 3)
    assert c.phase_at(2.5) == "b" and c.phase_at(0.0) == "a"


def test_value_errors_name_the_problem():
    c = _sample_cycle()
    with pytest.raises(ThermographError, match=r"outside the cycle's 0-4 s"):
        c.value("N", 4.5)
    with pytest.raises(ThermographError, match=r"no column 'oil'; columns are N, torque"):
        c.value("oil", 1.0)


def test_csv_round_trip(tmp_path):
    c = _sample_cycle()
    path = c.to_csv(tmp_path / "demo.csv")
    text = path.read_text()
    assert "time_s,N,torque,engine_on,speed_kmh,T_coolant_imposed,custom" in text
    assert "\n2.5,1500,80,1,18,30,3\n" in text  # 5 m/s = 18 km/h; 303.15 K = 30 degC
    back = DriveCycle.from_csv(path)
    assert back.name == "demo" and back.phases == c.phases and back.provenance == c.provenance
    assert dict(back.interpolation) == dict(c.interpolation)
    np.testing.assert_array_equal(back.time, c.time)
    for key in c.names:
        np.testing.assert_allclose(back.columns[key], c.columns[key], rtol=1e-12, err_msg=key)


def test_user_csv_with_aliases_and_phase_column(tmp_path):
    path = tmp_path / "bench.csv"
    path.write_text("time,N_rpm,torque_Nm,T_oil_K,phase\n0,1000,50,300,warm\n10,1200,60,310,warm\n"
                    "20,1400,70,320,hot\n30,1400,70,330,hot\n")
    c = DriveCycle.from_csv(path)
    assert c.name == "bench"
    assert c.value("N", 5.0) == 1100.0 and c.value("torque", 30.0) == 70.0
    assert c.value("T_oil", 0.0) == 300.0  # a _K column stays in kelvin
    assert c.phases == (("warm", 0.0, 20.0), ("hot", 20.0, 30.0))


def test_usecols_ignores_other_columns_and_their_gaps(tmp_path):
    path = tmp_path / "meas.csv"
    path.write_text("time_s,N,torque,T:oil_sump\n0,1500,60,20\n1,1500,60,\n2,1500,60,21\n")
    with pytest.raises(MeasurementError, match=r"meas\.csv line 3: empty cell in column 'T:oil_sump'"):
        DriveCycle.from_csv(path)
    c = DriveCycle.from_csv(path, usecols=("N", "torque"))
    assert c.names == ("N", "torque")


def test_csv_temperature_in_degC_is_kelvin_inside(tmp_path):
    path = tmp_path / "trace.csv"
    path.write_text("time_s,N,torque,T_coolant_imposed\n0,1500,60,90\n1,1500,60,30\n")
    assert DriveCycle.from_csv(path).value("T_coolant_imposed", 1.0) == pytest.approx(303.15)


def test_csv_headers_may_carry_their_units(tmp_path):
    # the units the missing-column message asks for, and minutes on the time axis (60 s each)
    path = tmp_path / "units.csv"
    path.write_text("time [min],N [rev/min],torque [N m],speed [km/h],T_oil [degC]\n0,1000,50,36,20\n"
                    "2,1200,60,72,30\n")
    c = DriveCycle.from_csv(path)
    assert c.t_end == 120.0 and c.value("N", 60.0) == 1100.0 and c.value("torque", 120.0) == 60.0
    assert c.value("speed", 0.0) == pytest.approx(10.0)  # 36 km/h = 10 m/s
    assert c.value("T_oil", 0.0) == pytest.approx(293.15)
    path.write_text("time_s [s],N [rpm],torque [Nm]\n0,1000,50\n1,1000,50\n")
    assert DriveCycle.from_csv(path).t_end == 1.0


# -- bad CSV files: every error names the file and the line ------------------------------

@pytest.mark.parametrize("body, match", [
    ("time_s,N,torque\n0,800,30\n1,900,30\n1,950,30\n",
     r"bad\.csv line 4: time_s 1 repeats the previous row's 1"),
    ("time_s,N,torque\n0,800,30\n2,900,30\n1,950,30\n",
     r"bad\.csv line 4: time_s 1 is less than the previous row's 2"),
    ("time_s,N\n0,800\n1,900\n",
     r"bad\.csv line 1: missing column\(s\) 'torque'; found time_s, N"),
    ("# a comment\ntime_s,N,torque\n0,800,30\n1,nan,30\n",
     r"bad\.csv line 4: 'nan' in column 'N' is not a finite number"),
    ("time_s,N,torque\n0,800,30\n1,,30\n",
     r"bad\.csv line 3: empty cell in column 'N'"),
    ("time_s,N,torque\n0,800,30\n1,fast,30\n",
     r"bad\.csv line 3: 'fast' in column 'N' is not a number"),
    ("time_s;N;torque\n0;800;30\n1;900;30\n",
     r"bad\.csv line 1: the header is one column .* semicolon-separated"),
    ("time_s,N,torque\n0,800,30\n1,900,30,5\n",
     r"bad\.csv line 3: row has 4 fields but the header has 3 \(a decimal comma"),
    ("time_s,N,torque\n0,800,30\n1,-900,30\n",
     r"bad\.csv line 3: engine speed N = -900 rpm is negative"),
    ("time_s,N,torque,engine_on\n0,800,30,1\n1,900,30,2\n",
     r"bad\.csv line 3: engine_on = 2 must be 0 or 1"),
    ("0,800,30\n1,900,30\n",
     r"bad\.csv line 1: no header row"),
    ("time_s,N,torque\n0,800,30\n",
     r"bad\.csv: needs at least 2 data rows, found 1"),
    ("# phases: UDC1 zero 195\ntime_s,N,torque\n0,800,30\n1,900,30\n",
     r"bad\.csv line 1: phase 'UDC1 zero 195' is not 'LABEL START END'"),
    ("time_s,N,rpm,torque\n0,800,800,30\n1,900,900,30\n",
     r"bad\.csv line 1: columns 'N' appear more than once"),
    ("time_s,N,torque\n3600,800,30\n3660,900,30\n",
     r"bad\.csv line 2: the first time is 3600 s: a drive cycle starts at 0 s"),
    ("time [days],N,torque\n0,800,30\n1,900,30\n",
     r"bad\.csv line 1: time column 'time \[days\]': unit 'days' is not a time unit"),
    ("time_s,N,torque [kN m]\n0,800,30\n1,900,30\n",
     r"bad\.csv line 1: column 'torque \[kN m\]': unit 'kN m' is not one of"),
    ("time_s,N,T_oil [degF]\n0,800,30\n1,900,30\n",
     r"bad\.csv line 1: column 'T_oil \[degF\]': unit 'degF'; a temperature is in degC or K"),
])
def test_bad_csv_errors_name_file_and_line(tmp_path, body, match):
    path = tmp_path / "bad.csv"
    path.write_text(body)
    with pytest.raises(MeasurementError, match=match):
        DriveCycle.from_csv(path)


def test_missing_file_is_a_measurement_error(tmp_path):
    with pytest.raises(MeasurementError, match=r"nope\.csv: cannot read the cycle file"):
        DriveCycle.from_csv(tmp_path / "nope.csv")


def test_constructor_rejects_bad_inputs():
    with pytest.raises(ThermographError, match=r"time must increase strictly; sample 2"):
        DriveCycle("x", [0, 1, 1], {"N": [1, 1, 1]})
    with pytest.raises(ThermographError, match=r"column 'torque' has 2 values for 3 times"):
        DriveCycle("x", [0, 1, 2], {"torque": [1, 1]})
    with pytest.raises(ThermographError, match=r"phase 'late' \(5-9 s\) must lie in 0-2 s"):
        DriveCycle("x", [0, 1, 2], {"N": [1, 1, 1]}, phases=[("late", 5, 9)])
    with pytest.raises(ThermographError, match=r"interpolation of 'N' must be one of"):
        DriveCycle("x", [0, 1], {"N": [1, 1]}, interpolation={"N": "cubic"})


def test_arrays_are_read_only():
    c = fixed(1000, 10, 5)
    with pytest.raises(ValueError):
        c.columns["N"][0] = 5.0


def test_torque_at_standstill_is_warned_about():
    # N = 0 with 100 N m: a trace whose torque is shifted against its speed; the stops of the aNEDC carry none
    from thermograph.engine.cycles import DriveCycle, beyond_rated, get_cycle
    c = DriveCycle("slip", np.array([0.0, 10.0, 20.0, 30.0]),
                   {"N": np.array([0.0, 0.0, 1500.0, 1500.0]), "torque": np.array([0.0, 100.0, 100.0, 50.0])})
    (line,) = beyond_rated(c, 6500, 340)
    assert line.startswith("the cycle asks for torque up to 100 N m at N = 0 for 10 s from t = 10 s: a stopped engine")
    assert beyond_rated(get_cycle("anedc"), 6500, 340) == []
