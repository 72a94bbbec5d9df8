"""Warnings for a signal in degC read where thermograph computes in kelvins (thermograph.sheets.unit_checks).

T_<node>, T_amb and the Nodes temperature column are in K; the VIPER's T_exhaust signal is in degC, as its
measurements are. A boundary at =T_exhaust is 273.15 K too cold and still looks like a temperature."""

import openpyxl
import sympy as sp

from thermograph.graph import EngineGraph
from thermograph.sheets.unit_checks import celsius_read_as_kelvin
from thermograph.sheets.workbook import read_workbook

EX = sp.Symbol("T_ex", real=True)
T_OIL = sp.Symbol("T_oil", real=True)


def _graph(boundary_T, Q=None, source=None):
    g = EngineGraph("units")
    g.input("T_amb")
    g.signal("T_ex", 700.0 + 0 * sp.Symbol("T_amb", real=True), "degC")
    g.solid("oil", 1000.0)
    g.boundary("gas", boundary_T)
    g.parameter("UA", 3.0, "W/K")
    g.heat("hx", "gas", "oil", Q if Q is not None else sp.Symbol("UA", real=True) * (sp.Symbol("T_gas", real=True)
                                                                                     - T_OIL))
    if source is not None:
        g.source("extra", source, "oil")
    return g


def test_a_degc_signal_as_a_temperature_is_warned_about():
    assert celsius_read_as_kelvin(_graph(EX), {}) == [
        "node gas: node gas, temperature reads T_ex, a signal in degC, where temperatures are in K: write "
        "(T_ex + 273.15)"]
    assert celsius_read_as_kelvin(_graph(EX + sp.Rational(5463, 20)), {}) == []


def test_a_difference_with_a_kelvin_temperature_needs_the_offset():
    ua = sp.Symbol("UA", real=True)
    bad = celsius_read_as_kelvin(_graph(EX + sp.Rational(5463, 20), Q=ua * (EX - T_OIL)), {"link hx": "Links!A3"})
    assert bad == ["Links!A3: link hx, Q reads T_ex, a signal in degC, where temperatures are in K: write "
                   "(T_ex + 273.15)"]
    for fine in (ua * (EX + sp.Rational(5463, 20) - T_OIL), 2 * ua * (EX + sp.Rational(5463, 20)) - ua * T_OIL):
        assert celsius_read_as_kelvin(_graph(EX + sp.Rational(5463, 20), Q=fine), {}) == [], fine


def test_a_degc_signal_with_nothing_in_kelvin_is_left_alone():
    # a correlation over degC (a factor of T_ex/1000) mixes no units
    g = _graph(EX + sp.Rational(5463, 20), source=100 * EX / 1000)
    assert celsius_read_as_kelvin(g, {}) == []


def test_the_reader_names_the_cell(tmp_path):
    from thermograph.sheets.workbook import write_workbook
    path = write_workbook(_graph(EX), tmp_path / "units.xlsx")
    warnings = read_workbook(path).metadata["warnings"]
    ws = openpyxl.load_workbook(path)["Nodes"]
    row = next(c.row for c in ws["A"] if c.value == "gas")
    assert any(w.startswith(f"Nodes!A{row}: node gas, temperature reads T_ex, a signal in degC (Signals!A")
               for w in warnings), warnings
