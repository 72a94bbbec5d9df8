"""A small shipped example engine: a single-cylinder lumped warm-up model.

This is a teaching example of every node kind, not the VIPER engine (that one
is the workbook ``engines/viper.xlsx``). Its structure follows PROMETS in
miniature: liner, piston, head, block and main bearing metal; well-mixed
coolant with a wax thermostat opening from 90 degC and a radiator;
sump oil, a gallery stream (Eq. 3.17-3.18), a main bearing film solved by
Newton's method (Eq. 5.16-5.17); friction terms whose viscosity follows the
local temperature (Vogel, Ford 913c oil, Eq. 4.12 / Table 4.4); gas-side heat
as a fixed share of the fuel power; ambient losses at 10 W/(m^2 K) (Section 3.8).
All values are round engineering estimates for a 0.5 l cylinder of a 2.0 l I4,
documented where they are declared.
"""

from __future__ import annotations

import sympy as sp

from thermograph.graph import EngineGraph
from thermograph.physics import oil

R = dict(real=True)


def demo_engine() -> EngineGraph:
    """The demonstration engine graph (four cylinders lumped as one, 2.0 l)."""
    g = EngineGraph("demo_i4", displacement="V_d")
    N, torque, T_amb = g.input("N"), g.input("torque"), g.input("T_amb")
    P = g.parameter
    P("V_d", 0.001999, "m^3", "swept volume of the engine", "Ford 2.0 EcoBoost public data")
    cp_oil = P("cp_oil", 2000.0, "J/(kg K)", "oil specific heat", "mineral/synthetic oil near 60 degC")
    cp_cool = P("cp_coolant", 3500.0, "J/(kg K)", "50/50 glycol-water specific heat", "CoolProp MEG-50 at 60 degC")
    m_oil = P("m_oil", 4.5, "kg", "sump oil mass (about 5 l)")
    m_cool = P("m_coolant", 6.0, "kg", "coolant mass in the engine and heater loop")
    T_open = P("T_thermostat", 363.15, "K", "thermostat opening temperature (90 degC)")
    eta_gas = P("gas_share", 0.30, "", "share of fuel power rejected to the cylinder and ports as heat")
    h_amb = P("h_ambient", 10.0, "W/(m^2 K)", "ambient heat transfer coefficient", "thesis Section 3.8")
    mu0 = P("mu_ref", float(oil.vogel(363.15)), "Pa s", "oil viscosity at the fully warm 90 degC (Ford 913c)")

    # metal elements [J/K]: mass x specific heat (aluminium 900, cast iron 460, steel 460)
    g.solid("liner_mid", P("C_liner", 4 * 1.2 * 460.0, "J/K", "four cast-in iron liners, 1.2 kg each"), "block")
    g.solid("piston", P("C_piston", 4 * 0.45 * 900.0, "J/K", "four aluminium pistons"), "piston")
    g.solid("head", P("C_head", 14.0 * 900.0, "J/K", "aluminium head, 14 kg"), "head")
    g.solid("block", P("C_block", 22.0 * 900.0, "J/K", "aluminium block, 22 kg"), "block")
    g.solid("crankshaft", P("C_crank", 12.0 * 460.0, "J/K", "steel crankshaft, 12 kg"), "bearings")
    g.fluid("coolant", m_cool * cp_cool, cp_cool, "coolant")
    g.fluid("sump", m_oil * cp_oil, cp_oil, "oil")
    g.stream("gallery", cp_oil, film_temperature="mean", group="oil")
    g.film("bearing_film", cp_oil, "oil")
    g.boundary("ambient", T_amb)

    # oil circuit: pump flow rising with speed (fixed displacement, relief above 3000 rpm)
    m_pump = sp.Min(0.06 * N / 3000, 0.06) + 0.002
    g.flow("pump", "sump", "gallery", m_pump)
    g.flow("bearing_feed", "gallery", "bearing_film", m_pump)
    g.flow("bearing_drain", "bearing_film", "sump", m_pump)
    g.convection("gallery_wall", "block", "gallery", area=P("A_gallery", 0.012, "m^2"), h=300.0)
    g.resistance("film_to_block", "bearing_film", "block", P("R_film", 0.035 / 10, "K/W",
                                                              "0.035 K/W per bearing (Eq. 5.17), 10 paths"))
    g.resistance("film_to_crank", "bearing_film", "crankshaft", 0.035 / 5)
    g.convection("mist_liner", "liner_mid", "sump", area=0.08, h=50.0)     # crankcase mist, Eq. 3.20
    g.convection("mist_crank", "crankshaft", "sump", area=0.25, h=50.0)
    g.convection("mist_piston", "piston", "sump", area=0.02, h=300.0)

    # structure and coolant
    g.conduction("liner_block", "liner_mid", "block", area=0.06, dx=0.01, k_a=54.0, k_b=160.0)
    g.resistance("piston_liner", "piston", "liner_mid", 0.01)
    g.conduction("head_block", "head", "block", area=0.03, dx=0.04, k_a=160.0, k_b=160.0)
    g.conduction("crank_block", "crankshaft", "block", area=0.01, dx=0.05, k_a=40.0, k_b=160.0)
    h_cool = 1500.0 * (N / 2000) ** sp.Rational(4, 5)  # forced convection ~ Re^0.8 (Eq. 3.11)
    g.convection("jacket_liner", "liner_mid", "coolant", area=0.15, h=h_cool)
    g.convection("jacket_head", "head", "coolant", area=0.20, h=h_cool)
    g.convection("jacket_block", "block", "coolant", area=0.10, h=h_cool / 2)
    g.convection("sump_air", "sump", "ambient", area=0.15, h=h_amb)
    g.convection("block_air", "block", "ambient", area=0.5, h=h_amb)
    g.convection("head_air", "head", "ambient", area=0.25, h=h_amb)

    # a wax thermostat opens progressively over 10 K above its opening temperature
    T_c = sp.Symbol("T_coolant", **R)
    opening = sp.Min(sp.Max((T_c - T_open) / 10, 0), 1)
    g.heat("radiator", "coolant", "ambient", opening * P("UA_radiator", 600.0, "W/K") * (T_c - T_amb))

    # heat from the working gas: a share of the fuel power, fuel power ~ indicated power / 0.30
    brake = 2 * sp.pi * N / 60 * torque
    fuel_power = sp.Max(brake, 0) / 0.30 + 600.0 * N / 750
    g.source("gas_heat", eta_gas * fuel_power, {"liner_mid": 0.25, "piston": 0.2, "head": 0.55}, "gas")

    # friction with local-temperature viscosity ratios (Eq. 4.5, 4.7, 4.9)
    def mu_ratio(node, n):
        return (oil.vogel(sp.Symbol(f"T_{node}", **R)) / mu0) ** n

    g.friction("piston_assembly", (25.0 + 0.004 * N) * mu_ratio("liner_mid", sp.Rational(1, 2)),
               "reciprocating", "liner_mid", viscosity_node="liner_mid", regime="hydrodynamic")
    g.friction("main_bearings", 0.004 * N * mu_ratio("bearing_film", 1), "crankshaft", "bearing_film",
               viscosity_node="bearing_film", regime="hydrodynamic")
    g.friction("valvetrain", 8.0 + 8.0 * mu_ratio("head", 1), "valvetrain", {"head": 0.8, "sump": 0.2},
               viscosity_node="head", regime="boundary/mixed")
    g.friction("oil_pump", 8.0 + 0.004 * N * mu_ratio("sump", sp.Rational(3, 5)), "auxiliary", "sump",
               viscosity_node="sump")
    return g
