"""Measurement files: names, units, irregular sampling, gaps, and errors that name file, line and column."""

import numpy as np
import pytest

from thermograph.errors import MeasurementError
from thermograph.validate.measurements import Measurements, canonical, read_measurements

KNOWN = {"T:coolant", "T:sump", "T:gallery", "T:liner_mid", "FMEP:total", "FMEP:valvetrain", "N", "torque",
         "T_amb", "fuel"}


def write(tmp_path, text, name="m.csv"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_irregular_sampling_gaps_units_and_aliases(tmp_path):
    p = write(tmp_path, "# cycle: anedc\n# start: cold\n# ambient_degC: 20\n"
                        "time_s,coolant_temp,T_oil_sump [K],FMEP (bar),fuel_kg_h,speed_rpm\n"
                        "0,20,293.15,1.5,1.8,750\n"
                        "0.7,,293.65,NaN,,760\n"
                        "2.9,21,294.15,1.4,3.6,800\n")
    m = read_measurements(p, KNOWN)
    assert list(m.time) == [0.0, 0.7, 2.9]
    # coolant in degC -> K; the gap stays NaN
    assert m.signals["T:coolant"][0] == pytest.approx(293.15)
    assert np.isnan(m.signals["T:coolant"][1])
    # header unit [K] is taken as is
    assert m.signals["T:sump"][1] == pytest.approx(293.65)
    # 1.5 bar = 150 kPa; 1.8 kg/h = 0.5 g/s (1800 g / 3600 s)
    assert m.signals["FMEP:total"][0] == pytest.approx(150.0)
    assert m.signals["fuel"][0] == pytest.approx(0.5)
    assert m.inputs["N"][1] == 760
    assert m.meta["cycle"] == "anedc" and m.meta["ambient_K"] == pytest.approx(293.15)
    t, y = m.valid("T:coolant")
    assert list(t) == [0.0, 2.9]


def test_time_units_convert_and_a_late_start_is_refused(tmp_path):
    p = write(tmp_path, "time [ms],T:coolant\n0,20\n500,21\n1500,22\n")
    assert list(read_measurements(p, KNOWN).time) == [0.0, 0.5, 1.5]
    p = write(tmp_path, "time (min),T:coolant\n0,20\n1,21\n")
    assert list(read_measurements(p, KNOWN).time) == [0.0, 60.0]
    p = write(tmp_path, "time [fortnights],T:coolant\n0,20\n1,21\n")
    with pytest.raises(MeasurementError, match=r"m\.csv line 1, column A \(time \[fortnights\]\): time column"):
        read_measurements(p, KNOWN)
    # a log that starts at 100 s would be compared with the wrong part of the run (the model starts at 0 s)
    p = write(tmp_path, "time_s,T:coolant\n100,20\n101,21\n102,22\n")
    with pytest.raises(MeasurementError, match=r"m\.csv line 2: the first sample is at 100 s: the model runs from "
                                               r"the start of the test at 0 s.*part-way through"):
        read_measurements(p, KNOWN)
    p = write(tmp_path, "time_s,T:coolant\n1,20\n2,21\n3,22\n")  # a 1 Hz log from its first second: fine
    assert read_measurements(p, KNOWN).time[0] == 1.0


@pytest.mark.parametrize("text, message", [
    # missing-value codes, open thermocouples, impossible fuel and speed: refused with the cell, not taken as data
    ("time_s,T:coolant\n0,20\n1,-999\n2,22\n", r"m\.csv line 3, column B \(T:coolant\): '-999' in column "
     r"'T:coolant' looks like a missing-value code"),
    ("time_s,T:coolant,fuel\n0,20,1\n1,21,9999\n2,22,1\n", r"line 3, column C \(fuel\): '9999' .*missing-value code"),
    ("time_s,T:coolant\n0,20\n1,1372\n2,22\n", r"line 3, column B \(T:coolant\): '1372' in column 'T:coolant' is "
     r"1372 degC, outside any engine temperature \(-123.15 to 1226.85 degC\): an open thermocouple"),
    ("time_s,T:coolant\n0,20\n1,-270\n2,22\n", r"line 3, column B \(T:coolant\): '-270' .* is -270 degC, outside"),
    ("time_s,T:coolant,fuel\n0,20,1\n1,21,-0.5\n2,22,1\n", r"line 3, column C \(fuel\): '-0.5' .* negative fuel flow"),
    ("time_s,N,T:coolant\n0,0,20\n1,-120,21\n2,0,22\n", r"line 3, column B \(N\): '-120' .* negative engine speed"),
    # pre-trigger rows, a logger restart, milliseconds under a seconds header, kelvin under no unit
    ("time_s,T:coolant\n-60,20\n-59,20\n0,21\n", r"line 2: the first sample is at -60 s: times count from the start "
     r"of the test at 0 s; delete the rows before 0 s"),
    ("time_s,T:coolant\n0,20\n1,21\n900,60\n0,20\n1,21\n", r"line 5: time restarts at 0 s after 900 s \(a logger "
     r"restart\?\): the file holds two records; split it"),
    ("time_s,T:coolant\n" + "".join(f"{1000 * i},{20 + i / 10}\n" for i in range(400)),
     r"column A \(time_s\): samples every 1000 s over 111 h: milliseconds\? name the unit"),
    ("time_s,T:coolant,T:sump\n0,293.1,293.2\n1,293.5,293.3\n", r"every temperature starts above 200 degC "
     r"\(T:coolant, T:sump; lowest 293.1 degC\).*in kelvin\? name the unit, e\.g\. T:coolant \[K\]"),
])
def test_implausible_values_are_refused_with_the_cell(tmp_path, text, message):
    with pytest.raises(MeasurementError, match=message):
        read_measurements(write(tmp_path, text), KNOWN)


def test_standstill_speed_noise_reads_as_zero(tmp_path):
    m = read_measurements(write(tmp_path, "time_s,N,T:coolant\n0,-3.9,20\n1,2.1,21\n2,750,22\n"), KNOWN)
    assert list(m.inputs["N"]) == [0.0, 2.1, 750.0]
    assert m.notes == ["N: 1 samples from -3.9 to 0 rev/min (sensor noise at standstill) read as 0 rev/min"]


def test_a_held_temperature_is_flagged_and_a_coarse_logger_is_not(tmp_path):
    rng = np.random.default_rng(0)
    t = np.arange(0.0, 900.0)
    live = 20 + 60 * (1 - np.exp(-t / 300)) + rng.normal(0, 0.3, t.size)
    stuck = live.copy()
    stuck[400:] = stuck[400]  # the sensor freezes at 400 s
    text = "time_s,T:coolant\n" + "".join(f"{a:g},{b:.4f}\n" for a, b in zip(t, stuck))
    (note,) = read_measurements(write(tmp_path, text), KNOWN).notes
    assert note.startswith(f"T:coolant reads '{stuck[400]:.4f}' exactly from 400 s to 899 s (499 s, 500 samples): "
                           f"a stuck sensor")
    # a logger rounding to 1 K holds a steady coolant for minutes: that is its resolution, not a fault
    text = "time_s,T:coolant\n" + "".join(f"{a:g},{round(b):d}\n" for a, b in zip(t, np.minimum(live, 70)))
    assert read_measurements(write(tmp_path, text), KNOWN).notes == []


def test_test_bed_exports_read_as_their_comma_separated_twin(tmp_path):
    base = read_measurements(write(tmp_path, "time_s,N,T:coolant\n0,750.5,20.25\n1,800,21.5\n"), KNOWN)
    variants = {
        "semicolon, decimal comma": ("time_s;N;T:coolant\n0;750,5;20,25\n1;800;21,5\n", "utf-8"),
        "tab-separated": ("time_s\tN\tT:coolant\n0\t750.5\t20.25\n1\t800\t21.5\n", "utf-8"),
        "Windows-1252 degree sign": ("time_s,N,T:coolant [\u00b0C]\n0,750.5,20.25\n1,800,21.5\n", "cp1252"),
        "a row of units": ("time_s,N,T:coolant\ns,rpm,degF\n0,750.5,68.45\n1,800,70.7\n", "utf-8"),
        "clock times": ("time,N,T:coolant\n09:12:05,750.5,20.25\n09:12:06,800,21.5\n", "utf-8"),
        "rad/s and the case of a name": ("time_s,N [rad/s],T:Coolant\n0,78.5921762,20.25\n1,83.7758041,21.5\n", "utf-8"),
    }
    for label, (text, encoding) in variants.items():
        p = tmp_path / "v.csv"
        p.write_bytes(text.encode(encoding))
        m = read_measurements(p, KNOWN)
        np.testing.assert_allclose(m.time, base.time, err_msg=label)
        np.testing.assert_allclose(m.inputs["N"], base.inputs["N"], rtol=1e-6, err_msg=label)
        np.testing.assert_allclose(m.signals["T:coolant"], base.signals["T:coolant"], atol=1e-9, err_msg=label)


def test_other_channels_are_dropped_only_when_asked(tmp_path):
    p = write(tmp_path, "time_s,T:coolant,lambda,p_boost [bar]\n0,20,1.0,1.1\n1,21,1.0,1.2\n")
    with pytest.raises(MeasurementError, match=r"unknown signal 'lambda'.*--ignore-unknown"):
        read_measurements(p, KNOWN)
    m = read_measurements(p, KNOWN, ignore_unknown=True)
    assert list(m.signals) == ["T:coolant"] and len(m.notes) == 2 and "lambda): not a signal" in m.notes[0]


def test_an_empty_channel_is_dropped_with_a_note(tmp_path):
    m = read_measurements(write(tmp_path, "time_s,T:coolant,T:sump\n0,20,\n1,21,\n"), KNOWN)
    assert list(m.signals) == ["T:coolant"] and m.notes[0].endswith("column C (T:sump) has no values: ignored")


def test_unlikely_units_without_a_unit_in_the_header_are_doubted(tmp_path):
    rows = "".join(f"{i},{209.4},30,68,{20 + i}\n" for i in range(20))
    m = read_measurements(write(tmp_path, "time_s,N,torque,T_amb,T:coolant\n" + rows), KNOWN)
    assert m.notes == ["T_amb starts at 68 degC, a test cell hotter than any climate chamber: in degF? name the "
                       "unit, e.g. T_amb [degF]",
                       "N runs at 209.4 rev/min (median while loaded), below any idle: in rad/s? name the unit, "
                       "e.g. N [rad/s]"]


def test_canonical_names():
    assert canonical("T_coolant_degC") == ("T:coolant", "degC")
    assert canonical("gallery", KNOWN) == ("T:gallery", None)     # engine spelling found among alternatives
    assert canonical("T:sump", KNOWN) == ("T:sump", None)
    assert canonical("oil_pressure", KNOWN) == (None, None)


def test_unknown_signal_suggests_close_names(tmp_path):
    p = write(tmp_path, "time_s,T:coolnt,T:sump\n0,1,2\n1,2,3\n")
    with pytest.raises(MeasurementError, match=r"line 1, column B \(T:coolnt\).*did you mean T:coolant"):
        read_measurements(p, KNOWN)


def test_non_numeric_cell_names_line_and_column(tmp_path):
    p = write(tmp_path, "time_s,T:coolant\n0,20\n1,21,5\n")
    with pytest.raises(MeasurementError, match=r"line 3: row has 3 fields"):
        read_measurements(p, KNOWN)
    p = write(tmp_path, "time_s,T:coolant\n0,20\n1,2o.5\n")
    with pytest.raises(MeasurementError, match=r"line 3, column B \(T:coolant\): '2o.5' is not a number"):
        read_measurements(p, KNOWN)
    p = write(tmp_path, "time_s,T:coolant\n0,20\n1,20,5\n")
    with pytest.raises(MeasurementError, match="decimal comma"):
        read_measurements(p, KNOWN)


def test_time_must_increase(tmp_path):
    p = write(tmp_path, "time_s,T:coolant\n0,20\n5,21\n5,22\n")
    with pytest.raises(MeasurementError, match=r"line 4: time 5 s repeats"):
        read_measurements(p, KNOWN)
    p = write(tmp_path, "# note\ntime_s,T:coolant\n0,20\n5,21\n3,22\n")
    with pytest.raises(MeasurementError, match=r"line 5: time 3 s is less than"):
        read_measurements(p, KNOWN)


@pytest.mark.parametrize("text, pattern", [
    ("t_x,T:coolant\n0,1\n1,2\n", "no time column"),
    ("time_s,T:coolant [degR]\n0,1\n1,2\n", "unknown unit 'degR'"),
    ("time_s,FMEP:total [K]\n0,1\n1,2\n", "temperature unit but FMEP:total is a pressure"),
    ("time_s,N,torque\n0,1,2\n1,2,3\n", "no measured signals"),
    ("time_s,T:coolant\n0,\n1,\n", "no measured signals"),  # the empty channel dropped, nothing left
    ("time_s,T:coolant,T_coolant\n0,1,1\n1,2,2\n", "are both the signal T:coolant"),
    ("time_s,T:coolant\n0,1\n", "at least 2 data rows"),
    ("# only a comment\n", "no header row"),
])
def test_malformed_files(tmp_path, text, pattern):
    with pytest.raises(MeasurementError, match=pattern):
        read_measurements(write(tmp_path, text), KNOWN)


def test_missing_file(tmp_path):
    with pytest.raises(MeasurementError, match="no such measurement file"):
        read_measurements(tmp_path / "absent.csv")


def test_xlsx_and_round_trip(tmp_path):
    import openpyxl  # a dependency of thermograph
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Measurements"
    ws.append(["# cycle: fixed:2000:30:600"])
    ws.append(["time_s", "T:coolant", "FMEP:total"])
    ws.append([0, 25.0, 120.0])
    ws.append([1.5, None, 118.0])
    ws.append([3.0, "26", "x"])
    path = tmp_path / "m.xlsx"
    wb.save(path)
    with pytest.raises(MeasurementError, match=r"line 5, column C \(FMEP:total\): 'x' is not a number"):
        read_measurements(path, KNOWN)
    ws.cell(row=5, column=3, value=117.0)
    wb.save(path)
    m = read_measurements(path, KNOWN)
    assert m.meta["cycle"] == "fixed:2000:30:600"
    assert m.signals["T:coolant"][2] == pytest.approx(299.15)
    assert np.isnan(m.signals["T:coolant"][1])
    # writing and reading back keeps every value (temperatures go out in degC)
    back = read_measurements(m.to_csv(tmp_path / "back.csv"), KNOWN)
    assert np.allclose(back.signals["T:coolant"], m.signals["T:coolant"], equal_nan=True)
    assert np.allclose(back.signals["FMEP:total"], m.signals["FMEP:total"])


def test_measurements_object():
    m = Measurements(np.array([0.0, 1.0, 2.0]), {"T:sump": np.array([300.0, np.nan, 302.0])})
    assert m.t_end == 2.0
    t, y = m.valid("T:sump")
    assert list(t) == [0.0, 2.0] and list(y) == [300.0, 302.0]


def test_xlsx_messages_name_the_sheet_read(tmp_path):
    import openpyxl
    wb = openpyxl.Workbook()
    wb.active.title = "info"
    wb.active.append(["made by", "the test bed"])
    wb.create_sheet("data").append(["time_s", "T:coolant"])
    wb.save(tmp_path / "bed.xlsx")
    with pytest.raises(MeasurementError, match=r"bed\.xlsx \(sheet 'info'\) line 1: no time column"):
        read_measurements(tmp_path / "bed.xlsx", KNOWN)


def test_a_cycle_beside_measured_inputs_is_refused(tmp_path):
    # the file's N and torque drive the model: a --cycle as well would be silently ignored
    from thermograph.engine.demo import demo_engine
    from thermograph.validate.compare import setup_for
    p = write(tmp_path, "time_s,N,torque,T:coolant\n0,1500,40,20\n60,1500,40,30\n120,1500,40,40\n")
    m = read_measurements(p, KNOWN)
    with pytest.raises(MeasurementError, match=r"the file's N and torque columns drive the model, so the cycle "
                                               r"'anedc' would be ignored"):
        setup_for(m, demo_engine(), cycle="anedc")
    assert setup_for(m, demo_engine()).cycle == "measured inputs"


def test_compare_warns_where_measured_torque_leaves_the_rated_range(tmp_path, capsys):
    # VIPER's Operating sheet rates 340 N m (177 kW version); a test bed that logs 420 N m for 58 s is beyond it
    from thermograph.cli import main
    rows = ["time_s,N,torque,T:sump"] + [f"{t},2000,{420 if t > 60 else 30},{25 + 0.05 * t}" for t in range(120)]
    (tmp_path / "m.csv").write_text("\n".join(rows) + "\n")
    assert main(["compare", "viper", "--measurements", str(tmp_path / "m.csv"), "--out", str(tmp_path / "c")]) == 0
    assert "the measured test has torque up to 420 N m, beyond the engine's rated 340 N m" in capsys.readouterr().err


def test_a_volumetric_fuel_meter_reads_through_the_fuels_density(tmp_path):
    p = write(tmp_path, "time_s,T:coolant,fuel [l/h]\n0,20,3.6\n1,21,7.2\n")
    # without a density there is no mass flow: refused, naming the column and the option
    with pytest.raises(MeasurementError, match=r"m\.csv line 1, column C \(fuel \[l/h\]\): 'l/h' is a volume flow; "
                                               r"the model's fuel is a mass flow \[g/s\]: give the fuel's density "
                                               r"with --fuel-density"):
        read_measurements(p, KNOWN)
    # 3.6 l/h = 1 ml/s; at 0.745 kg/l that is 0.745 g/s
    m = read_measurements(p, KNOWN, fuel_density=0.745)
    assert list(m.signals["fuel"]) == pytest.approx([0.745, 1.49])
    # 45 ml/min = 0.75 ml/s, 0.6 g/s at 0.8 kg/l
    p = write(tmp_path, "time_s,fuel (ml/min)\n0,45\n1,45\n")
    assert read_measurements(p, KNOWN, fuel_density=0.8).signals["fuel"][0] == pytest.approx(0.6)
    # a density in kg/m^3 is a factor 1000 out
    with pytest.raises(MeasurementError, match=r"fuel density 745 kg/l: a fuel has 0\.45-1 kg/l \(kg/m\^3 given\?"):
        read_measurements(p, KNOWN, fuel_density=745.0)
    # a mass flow column does not need (or use) the density
    p = write(tmp_path, "time_s,fuel_kg_h\n0,1.8\n1,1.8\n")
    assert read_measurements(p, KNOWN, fuel_density=0.745).signals["fuel"][0] == pytest.approx(0.5)
