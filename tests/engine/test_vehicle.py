"""Vehicle model: road load, driveline, converter, standing and overrun points.

Reference values are hand calculations from the constants of VIPER_XF, written
out in the comments so that a changed constant fails the test visibly.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from thermograph.engine.vehicle import VIPER_XF, converter_engine_speed, engine_operating_points
from thermograph.errors import ThermographError

V120 = 120.0 / 3.6  # EUDC top speed [m/s]


def test_road_load_terms_by_hand():
    # F0 = crr m g = 0.010 * 1810 kg * 9.80665 m/s2 = 177.50 N
    assert VIPER_XF.f0 == pytest.approx(177.500, rel=1e-5)
    # F2 = rho cd A / 2 = 0.5 * 1.204 * 0.29 * 2.30 = 0.401534 N s2/m2
    assert VIPER_XF.f2 == pytest.approx(0.401534, rel=1e-5)


def test_tractive_power_at_120_kmh_cruise_by_hand():
    # F = 177.50 + 0.401534 * 33.333^2 = 177.50 + 446.15 = 623.65 N; P = F v = 20 788 W
    power = VIPER_XF.tractive_force(V120, 0.0) * V120
    assert power == pytest.approx(20788.0, rel=5e-4)


def test_acceleration_adds_effective_mass_times_a():
    # 1 m/s2 at 50 km/h adds 1.03 * 1810 kg = 1864.3 N to the road load
    v = 50 / 3.6
    extra = VIPER_XF.tractive_force(v, 1.0) - VIPER_XF.tractive_force(v, 0.0)
    assert extra == pytest.approx(1864.3, rel=1e-4)


def test_engine_point_at_120_kmh_in_top_gear_by_hand():
    # 8th gear 0.667 x final drive 2.80 = 1.8676; wheel 33.333/0.329 = 101.317 rad/s
    # -> engine 189.22 rad/s = 1806.9 rpm (below the thesis's 2000 rpm, Section 4.5).
    # Torque: 623.65 N * 0.329 m / (1.8676 * 0.92) = 119.41 N m, plus accessories
    # 950 W / 189.22 rad/s = 5.02 N m -> 124.43 N m.
    ops = engine_operating_points(VIPER_XF, [0.0, 1.0, 2.0], [V120] * 3)
    assert ops["gear"][1] == 8
    assert ops["locked"][1] == 1
    assert ops["N"][1] == pytest.approx(1806.9, abs=0.5)
    assert ops["torque"][1] == pytest.approx(124.43, abs=0.05)


def test_standing_in_drive_is_the_thesis_loaded_idle():
    # Thesis Section 6.4.1: idle periods carry a 30 N m load (gearbox + FEAD).
    ops = engine_operating_points(VIPER_XF, [0.0, 1.0, 2.0], [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(ops["N"], [750.0] * 3)
    np.testing.assert_array_equal(ops["torque"], [30.0] * 3)
    np.testing.assert_array_equal(ops["gear"], [0, 0, 0])


def test_overrun_gives_zero_brake_torque_and_a_flag():
    # -1 m/s2 from 70 km/h: F = 1864.3 * -1 + road load (~329 N) < 0 -> the wheels drive the engine
    v = np.array([70.0, 66.4, 62.8]) / 3.6
    ops = engine_operating_points(VIPER_XF, [0.0, 1.0, 2.0], v)
    assert ops["overrun"][1] == 1
    assert ops["torque"][1] == 0.0
    assert ops["torque_demand"][1] < 0
    assert ops["N"][1] >= VIPER_XF.overrun_min_rpm


def test_converter_at_stall_by_hand():
    # At stall (turbine at rest) TR = 1.8: 180 N m at the turbine needs T_p = 100 N m,
    # so N_p = K sqrt(T_p) = 130 * 10 = 1300 rpm.
    n_p, t_p = converter_engine_speed(VIPER_XF, np.array([0.0]), np.array([180.0]))
    assert n_p[0] == pytest.approx(1300.0, rel=1e-6)
    assert t_p[0] == pytest.approx(100.0, rel=1e-6)


def test_converter_above_coupling_point_transmits_torque_one_to_one():
    # Above the coupling point TR = 1 and K rises: T_p = (N_p/K)^2 (1-SR)/(1-SR_c) = T_t.
    n_t, t_t = 1500.0, 40.0
    n_p, t_p = converter_engine_speed(VIPER_XF, np.array([n_t]), np.array([t_t]))
    sr = n_t / n_p[0]
    assert sr > VIPER_XF.converter_coupling_ratio
    assert t_p[0] == pytest.approx(t_t, rel=1e-6)
    assert (n_p[0] / 130.0) ** 2 * (1 - sr) / (1 - 0.85) == pytest.approx(t_t, rel=1e-6)


def test_top_speed_stays_below_2000_rpm_only_for_short_axles():
    # The final drive is the constraint the thesis fixes (Section 4.5): at 120 km/h in 8th
    # N = 101.317 rad/s * 0.667 * i_fd * 60/(2 pi) = 645.3 * i_fd rpm, so i_fd < 3.10.
    assert 645.3 * VIPER_XF.final_drive < 2000
    steep = replace(VIPER_XF, final_drive=3.31)
    ops = engine_operating_points(steep, [0.0, 1.0, 2.0], [V120] * 3)
    assert ops["N"][1] == pytest.approx(645.3 * 3.31, rel=1e-3)
    assert ops["N"][1] > 2000


def test_arrays_must_match_and_speed_be_non_negative():
    with pytest.raises(ThermographError, match="same length"):
        engine_operating_points(VIPER_XF, [0.0, 1.0], [0.0])
    with pytest.raises(ThermographError, match="speed must be finite and >= 0"):
        engine_operating_points(VIPER_XF, [0.0, 1.0], [0.0, -1.0])


def test_invalid_vehicle_names_every_problem():
    with pytest.raises(ThermographError, match=r"test_mass must be a positive number.*driveline_efficiency"):
        replace(VIPER_XF, test_mass=-1.0, driveline_efficiency=1.5)
    with pytest.raises(ThermographError, match="gear_ratios must be positive and falling"):
        replace(VIPER_XF, gear_ratios=(1.0, 2.0))


def test_sources_document_every_chosen_constant():
    # Every estimate must say where it comes from (house rule: state constants and sources).
    for key in ("test_mass", "crr", "cd", "frontal_area", "wheel_radius", "gear_ratios", "final_drive",
                "driveline_efficiency", "idle_rpm", "idle_torque", "accessory_power", "converter",
                "shift_rule", "full_load"):
        assert VIPER_XF.sources.get(key), key
    assert math.isclose(VIPER_XF.idle_torque, 30.0)


# ------------------------------------------------------------------------------- a workbook's own vehicle
def test_workbook_vehicle_keys_replace_their_fields_and_scale_the_shift_rules_full_load():
    from thermograph.engine.vehicle import vehicle_from_operating
    assert vehicle_from_operating({"cycle": "anedc", "max_torque_Nm": 340}) is None  # no vehicle_* key: the XF
    v = vehicle_from_operating({"vehicle_mass_kg": 1250, "vehicle_gear_ratios": "4.2; 2.4; 1.6; 1.2; 0.95",
                                "vehicle_wheel_radius_m": "0.31", "max_torque_Nm": 170})
    assert v.test_mass == 1250.0 and v.gear_ratios == (4.2, 2.4, 1.6, 1.2, 0.95) and v.wheel_radius == 0.31
    assert v.crr == VIPER_XF.crr and v.final_drive == VIPER_XF.final_drive  # the rest is the XF's
    # the XF's 150 / 200 / 340 N m curve x 170/340 for a 170 N m engine
    assert v.full_load_torque == pytest.approx((75.0, 100.0, 170.0))
    assert "Operating vehicle_mass_kg" in v.sources["test_mass"]
    assert vehicle_from_operating({"vehicle_cd": "=0.29"}).cd == 0.29  # a formula of numbers, as Excel shows it
    with pytest.raises(ThermographError, match=r"Operating vehicle_wheel_radius_m.*0.15-1 m, found 310"):
        vehicle_from_operating({"vehicle_wheel_radius_m": 310})  # mm typed


@pytest.mark.parametrize("name", ["nedc", "anedc", "anedc-stop-start"])
def test_the_xfs_own_values_through_the_workbook_path_give_the_shipped_cycles(name):
    # the shipped aNEDC files were generated for VIPER_XF: recomputing them for a copy of it must give them back
    from thermograph.engine.cycles import get_cycle
    shipped, again = get_cycle(name), get_cycle(name, vehicle=replace(VIPER_XF, name="a copy"))
    np.testing.assert_array_equal(shipped.time, again.time)
    for col in ("N", "torque"):
        np.testing.assert_allclose(again.columns[col], shipped.columns[col], rtol=0, atol=1e-9)


def test_more_rolling_resistance_adds_its_force_at_the_wheels_by_hand():
    # Where both cars are in the same gear with the converter locked and in traction, the engine speed is the
    # same and the brake torque differs by dF r / (i_g i_fd eta), dF = dcrr m g: the road load reaches the engine
    # through the driveline and nothing else changes (the accessory torque P_acc / omega is the same).
    from thermograph.engine.thesis_cycles import nedc_speed_trace
    trace = nedc_speed_trace()
    v = trace.columns["speed_auto_kmh"] / 3.6
    heavy = replace(VIPER_XF, name="crr 0.013", crr=0.013)
    a, b = (engine_operating_points(car, trace.time, v) for car in (VIPER_XF, heavy))
    # in traction: the tyres push (a coasting car whose accessories keep the brake torque positive has the
    # driveline efficiency the other way, F r eta / i)
    same = ((a["gear"] == b["gear"]) & (a["gear"] > 0) & (a["locked"] == 1) & (b["locked"] == 1)
            & (a["tractive_power"] > 0) & (b["tractive_power"] > 0) & (v > 1.0))
    assert same.sum() > 300  # most of the cycle's driving
    i = np.asarray(VIPER_XF.gear_ratios)[a["gear"][same].astype(int) - 1] * VIPER_XF.final_drive
    dF = 0.003 * VIPER_XF.test_mass * 9.80665  # 53.25 N
    expected = dF * VIPER_XF.wheel_radius / (i * VIPER_XF.driveline_efficiency)
    np.testing.assert_allclose(b["N"][same], a["N"][same], rtol=1e-12)
    np.testing.assert_allclose(b["torque"][same] - a["torque"][same], expected, rtol=1e-9)
    # and the workbook path computes the NEDC with that car (its schedule keeps torque to 0.01 N m)
    from thermograph.engine.cycles import get_cycle
    np.testing.assert_allclose(get_cycle("nedc", vehicle=heavy).columns["torque"], b["torque_demand"], atol=0.005)


def test_the_engines_rated_torque_shapes_the_shift_rule_with_vehicle_rows_or_without():
    # the full-load curve is the engine's: a 170 N m engine in the XF gets the XF with the curve x0.5, so typing
    # the XF's own mass changes nothing (the same car, the same cycle)
    from thermograph.engine.cycles import get_cycle
    from thermograph.engine.vehicle import vehicle_from_operating
    alone = vehicle_from_operating({"max_torque_Nm": 170})
    typed = vehicle_from_operating({"max_torque_Nm": 170, "vehicle_mass_kg": VIPER_XF.test_mass})
    assert alone.full_load_torque == pytest.approx((75.0, 100.0, 170.0)) == typed.full_load_torque
    np.testing.assert_array_equal(get_cycle("anedc", vehicle=alone).columns["torque"],
                                  get_cycle("anedc", vehicle=typed).columns["torque"])
    # the shift rule then keeps the demand within the engine's full load where the XF's trace did not
    assert get_cycle("anedc").columns["torque"].max() > 200.0
    assert get_cycle("anedc", vehicle=alone).columns["torque"].max() <= 170.0


def test_another_cars_anedc_keeps_its_own_engine_speeds():
    # "never reaches 2000rpm" (Section 4.5) is the VIPER's car's: a small car's NEDC needs more at 120 km/h, and
    # its aNEDC keeps it (smoothing and rate limits only)
    from thermograph.engine.cycles import get_cycle
    small = replace(VIPER_XF, name="short-geared", gear_ratios=(3.58, 2.02, 1.35, 1.03, 0.76), final_drive=4.06,
                    wheel_radius=0.29)
    base, dyno = get_cycle("nedc", vehicle=small), get_cycle("anedc", vehicle=small)
    assert base.columns["N"].max() > 3000.0
    assert dyno.columns["N"].max() == pytest.approx(base.columns["N"].max(), rel=0.02)
    assert get_cycle("anedc").columns["N"].max() < 2000.0  # the shipped XF trace
