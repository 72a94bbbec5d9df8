"""Engines of the study tests: the demo engine with a fuel signal; the shipped VIPER workbook's path."""

from pathlib import Path

import sympy as sp

from thermograph.engine.demo import demo_engine

#: Efficiency and heating value of the demo's fuel signal: the thesis's eta_gi 0.30 (Section 6.3) and a
#: gasoline lower heating value of 44 MJ/kg (Section 3.10), with eta_c = 1.
ETA, LHV = 0.30, 44e6
VIPER = Path(__file__).resolve().parents[2] / "engines" / "viper.xlsx"


def demo_with_fuel():
    """The demo engine plus ``FMEP_engine`` (sum of its friction terms), ``fuel`` = (brake + friction) / (eta LHV)
    and an oil cooler.

    Fuel is then linear in friction work with the known slope 1 / (eta LHV) [g/J] (Eq. 6.8 with fixed efficiencies
    and brake work), the analytic check of the friction-fuel study.
    """
    g = demo_engine()
    N, tq, Vd = sp.Symbol("N", real=True), sp.Symbol("torque", real=True), sp.Symbol("V_d", real=True)
    fm = g.signal("FMEP_engine", sp.Add(*[fr.fmep for fr in g.frictions.values()]), "kPa")
    P = 2 * sp.pi * N / 60 * sp.Max(tq, 0) + fm * 1000 * Vd * N / 120
    g.signal("fuel", P / (ETA * LHV) * 1000, "g/s")
    # an oil-coolant exchanger on the gallery stream (effectiveness 0.2 as VIPER's, Section 5.5; 0.05 kg/s coolant),
    # so that the cooler-effectiveness study has its part on the demo too
    eps = g.parameter("eps_cooler", 0.2, "", "oil cooler effectiveness", "thesis Section 5.5")
    g.exchanger("oil_cooler", "gallery", "coolant", eps, mdot_b=0.05, group="oil")
    return g


