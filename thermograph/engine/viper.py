"""The VIPER engine: the 2.0 l I4 GTDI of the thesis, assembled on the PROGEN-like structure.

The structure (metal elements, conduction paths, surfaces) comes from
:func:`thermograph.engine.progen.build_structure`; this module adds what the
thesis's sub-models put on it (Chapter 3-6):

- oil (Ford 913c, Vogel, Table 4.4) and the VIPER oil circuit of Sections 5.2-5.3:
  sump -> pump -> filter/cooler (effectiveness 0.2, Eq. 5.15) -> front gallery ->
  main gallery beside the coolant jacket (Eq. 3.17-3.18) -> the main bearing films
  (Eq. 5.16-5.17; one lumped film in single mode, one per bearing fed 1/NUM_BEARINGS of
  the oil in multi mode) -> big ends (Eq. 3.19); piston cooling jets from the main gallery in
  parallel (Eq. 5.7-5.11); head feed from mid-gallery -> head galleries -> camshafts
  and splash-lubricated valvetrain -> sump; crankcase mist at 50 W/(m^2 K) to liner
  and crankcase walls (Eq. 3.20) -> sump (Eq. 5.1); flows split by the Martin
  (Eq. 5.2-5.5), Mian (Eq. 5.6) and Lichtarowicz (Eq. 5.9-5.10) correlations;
- the local-temperature friction model (Eq. 4.5, 4.7, 4.9, 4.10, Table 4.1): piston
  terms at the mid-stroke liner, bearings at the bearing film, valvetrain at the mean
  of intake and exhaust head metal, pumps at the sump oil; piston heat to the liner,
  bearing heat into the film, 20 % of valvetrain heat to the oil;
- gas-side heat QC1C2 (Eq. 3.4-3.7) to the combustion chamber and exhaust ports;
- coolant: forced convection (Eq. 3.11) and nucleate boiling (Eq. 3.12-3.16), a wax
  thermostat and radiator; ambient losses at 10 W/(m^2 K) (Section 3.8);
- fuel (Eq. 3.33-3.38, eta_gi 0.30), pumping (Eq. 6.1-6.6), exhaust (Eq. 3.22-3.26).

Every choice that the thesis leaves open is a named parameter with its origin,
so it appears as a row of the workbook.
"""

from __future__ import annotations

import re

import sympy as sp

from thermograph.errors import GraphError
from thermograph.graph import EngineGraph
from thermograph.graph.model import FRICTION_TOTAL
from thermograph.physics import coolant as coolant_props
from thermograph.physics import oil as oil_props
from thermograph.physics.friction import PUMPS, REVISED
from thermograph.physics.registry import call

R = dict(real=True)
KELVIN = 273.15


def S(name: str) -> sp.Symbol:
    return sp.Symbol(name, **R)


def T(node: str) -> sp.Symbol:
    return sp.Symbol(f"T_{node}", **R)


def _each(L, role: str) -> list[str]:
    """The structure's node(s) for ``role``: one in single mode, one per cylinder (``_c1`` ..) or main
    bearing (``_b1`` ..) in multi mode (Section 3.3)."""
    if role in L.nodes:
        return [L.nodes[role]]
    found = [L.nodes[k] for k in sorted(L.nodes) if re.fullmatch(rf"{re.escape(role)}_[cb]\d+", k)]
    if not found:
        raise GraphError(f"the structure has no element {role!r}", location=f"structure {role}")
    return found


def _cylinders(L) -> list[str]:
    """The cylinders' element suffixes: ``[""]`` for the representative cylinder (single mode), else ``["_c1",
    ...]``, one per cylinder (multi mode, Section 3.3)."""
    return [n[len("liner_mid"):] for n in _each(L, "liner_mid")]


def _spread(L, shares: dict) -> dict:
    """Heat destinations ``{role: share}`` spread evenly over each role's elements."""
    out = {}
    for role, share in shares.items():
        nodes = _each(L, role)
        for n in nodes:
            out[n] = out.get(n, 0) + (share if len(nodes) == 1 else share / len(nodes))
    return out


def bearing_films(L) -> list[str]:
    """The main bearing film nodes: ``["bearing_film"]`` (all bearings lumped: single mode, Eq. 5.16-5.17) or
    ``bearing_film_b1`` .. one per main bearing when the structure has one assembly per bearing (multi mode)."""
    n = len(_each(L, "journal"))
    return ["bearing_film"] if n == 1 else [f"bearing_film_b{j}" for j in range(1, n + 1)]


def _area_sum(surfaces) -> sp.Expr:
    return sp.Add(*[a for _, a in surfaces])


def _shares_by_potential(sig, name: str, surfaces, T_ga) -> dict:
    """Shares of a QC1C2 heat (Eq. 3.4-3.6) among its surfaces: area x own driving potential T_g,a - T_i.

    Eq. 3.4 fixes the total against the coolant temperature; how the elements share it the thesis does
    not say. Shared this way each element sees one gas-side coefficient, the total over sum A_i (T_g,a -
    T_i), so a hot element takes less, as convection would, and none is driven above T_g,a. By area
    alone the heat into a valve does not fall as the valve heats, and the exhaust valves passed
    1000 degC on the aNEDC and 1500 K at full load. While the elements are near one temperature (a cold
    start) the shares are the area shares.

    ``surfaces`` are (node, area [m^2]) pairs, ``T_ga`` the effective gas temperature of Eq. 3.7 [K];
    returns node -> share [-], summing to 1 (weights A_i (T_g,a - T_i) in [K m^2]).
    """
    weights = {node: a * (T_ga - T(node)) for node, a in surfaces}
    total = sig(f"{name}_area_potential", sp.Add(*weights.values()), "K m^2")
    return {node: w / total for node, w in weights.items()}


# ---------------------------------------------------------------------------------------------------- oil
def add_oil(g: EngineGraph, oil=oil_props.FORD_913C, T_props: float = 353.15) -> None:
    """Oil constants: Vogel A, B, C (Table 4.4) and constant rho, cp, k at ``T_props`` [K].

    One cp for the whole circuit keeps the enthalpy carried by every flow
    consistent (energy is conserved exactly around the loop); the properties are
    taken at 80 degC, mid-range of a warm-up (Cragoe's correlation, physics.oil).
    """
    P = g.parameter
    P("oil_A", oil.A, "Pa s", f"Vogel A of {oil.name}", "thesis Table 4.4")
    P("oil_B", oil.B, "K", f"Vogel B of {oil.name}", "thesis Table 4.4")
    P("oil_C", oil.C, "K", f"Vogel C of {oil.name} (Table 4.4 gives degC)", "thesis Table 4.4")
    P("T_ref_friction", oil_props.T_REF_FULLY_WARM, "K", "fully warm reference of the viscosity ratios (90 degC)",
      "thesis Section 3.9")
    # The friction constants hold the absolute viscosity of the oil they were fitted with (Section 4.5), so the
    # ratios are taken against that oil at 90 degC: another oil in the Oil rows changes the friction level too.
    cal = oil_props.FORD_913C
    why = "the oil the friction constants are calibrated with: the VIPER's factory fill (thesis Sections 4.5, 4.9)"
    P("cal_oil_A", cal.A, "Pa s", f"Vogel A of {cal.name}, {why}", "thesis Table 4.4")
    P("cal_oil_B", cal.B, "K", f"Vogel B of {cal.name}, {why}", "thesis Table 4.4")
    P("cal_oil_C", cal.C, "K", f"Vogel C of {cal.name} (Table 4.4 gives degC), {why}", "thesis Table 4.4")
    P("mu_ref_friction", S("cal_oil_A") * sp.exp(S("cal_oil_B") / (S("T_ref_friction") - S("cal_oil_C"))), "Pa s",
      "viscosity of the calibration oil at the fully warm reference (Vogel, Eq. 4.12): the friction terms scale "
      "with (mu/mu_ref_friction)^n of the workbook's oil", "thesis Eq. 4.1, 4.12")
    P("rho_oil", float(oil_props.density(T_props)), "kg/m^3", "oil density at 80 degC", "ASTM D1250 correction")
    P("cp_oil", float(oil_props.specific_heat(T_props)), "J/(kg K)", "oil specific heat at 80 degC", "Cragoe 1929")
    P("k_oil", float(oil_props.conductivity(T_props)), "W/(m K)", "oil conductivity at 80 degC", "Cragoe 1929")


def mu_oil(Tk) -> sp.Expr:
    """Dynamic viscosity of the workbook's oil at ``Tk`` (Vogel, Eq. 4.12) [Pa s]."""
    return call("vogel", Tk, S("oil_A"), S("oil_B"), S("oil_C"))


def visc_factor(Tk, n) -> sp.Expr:
    """``(mu(T)/mu_ref)^n`` (Eq. 4.1 in 4.5, 4.7, 4.9, 4.10): the workbook's oil at ``Tk`` against the calibration
    oil at the fully warm reference (``mu_ref_friction``).

    With the calibration oil in the Oil rows (the shipped engines) this is the thesis's ratio of one oil,
    ``exp(n B (1/(T - C) - 1/(T_ref - C)))``; a thinner oil gives lower friction at every temperature, as the
    thesis expects of low-viscosity oils (Section 4.9), instead of only another temperature dependence."""
    return call("viscosity_ratio_factor", mu_oil(Tk), S("mu_ref_friction"), n)


# ---------------------------------------------------------------------------------------------------- friction
#: Table 4.1's friction constants (thesis nomenclature): the units the correlations take them in, and their term.
FRICTION_CONSTANTS = {
    "C_cs": ("kPa m^2", "crankshaft seal term, Eq. 4.5"),
    "C_cb": ("kPa min/(rev m)", "crankshaft main bearing term, Eq. 4.5"),
    "C_td": ("kPa (min/(rev m))^2", "crankshaft turbulent dissipation term, Eq. 4.5"),
    "C_ps": ("kPa s", "piston skirt term, Eq. 4.7"),
    "C_pr": ("kPa m^2", "piston ring term, Eq. 4.7"),
    "C_be": ("kPa min/(rev m)", "big-end bearing term, Eq. 4.7"),
    "C_vs": ("kPa", "camshaft seal term, Eq. 4.9"),
    "C_vb": ("kPa m^3 min/rev", "camshaft bearing term, Eq. 4.9"),
    "C_ff": ("kPa m", "flat follower term, Eq. 4.9"),
    "C_oh": ("kPa (mm min/rev)^0.5", "oscillating hydrodynamic term, Eq. 4.9 (PNH's mm units)"),
    "C_om": ("kPa", "oscillating mixed term, Eq. 4.9"),
}
#: Eq. 4.10's pump coefficients (Table 4.1 pump table): alpha [kPa], beta [kPa min/rev], gamma [kPa (min/rev)^2].
PUMP_UNITS = {"alpha": "kPa", "beta": "kPa min/rev", "gamma": "kPa (min/rev)^2"}


def add_friction_constants(g: EngineGraph, table: dict, origin: str) -> dict[str, sp.Symbol]:
    """Table 4.1's friction constants as workbook rows (``C_ps`` ...), so that an engineer calibrating friction
    against a teardown or a motored test edits a row (the thesis scales them to its own test bed, Section 7.1)
    and a sweep or the diagnosis's re-tune can move them. Returns name -> symbol."""
    for name, (unit, term) in FRICTION_CONSTANTS.items():
        g.parameter(name, table[name], unit, f"friction constant of the {term}", origin)
    return {name: S(name) for name in FRICTION_CONSTANTS}


def add_pump_constants(g: EngineGraph) -> dict[str, tuple[sp.Symbol, sp.Symbol, sp.Symbol]]:
    """Eq. 4.10's coefficients of the coolant, oil and fuel pumps as rows (``alpha_oil_pump`` ...), from the
    Table 4.1 pump table (:data:`thermograph.physics.friction.PUMPS`). Returns pump -> (alpha, beta, gamma)."""
    out = {}
    for pump, c in PUMPS.items():
        for k, unit in PUMP_UNITS.items():
            g.parameter(f"{k}_{pump}", c[k], unit, f"{pump.replace('_', ' ')} FMEP coefficient {k} of Eq. 4.10",
                        "thesis Table 4.1 (pump table)")
        out[pump] = tuple(S(f"{k}_{pump}") for k in PUMP_UNITS)
    return out


def add_cam_bearings(g: EngineGraph) -> sp.Symbol:
    """``N_cam_bearings``, the camshaft bearing count n_b of the C_vb term (Eq. 3.29, 4.9), as a formula.

    An inline engine's camshaft runs in one bearing beside each cylinder and one at each end, NUM_CYL + 1
    per camshaft; ``NUM_CAMS`` (2 for DOHC, VT_CONFIG = 4; else 1: the structure's template) camshafts give
    NUM_CAMS (NUM_CYL + 1): 10 for the VIPER (DOHC I4, two camshafts of five bearings), 5 for an SOHC I4
    such as the Ford CVH. [-]
    """
    return g.parameter("N_cam_bearings", S("NUM_CAMS") * (S("NUM_CYL") + 1), "",
                       "camshaft bearings: NUM_CAMS camshafts of NUM_CYL + 1 bearings each (one beside each "
                       "cylinder and one at each end; 10 for the DOHC I4 VIPER)", "inline engine layout")


def add_local_friction(g: EngineGraph, L, valvetrain_oil_node: str, big_end_node: str, pump_node: str,
                       films: list[str] | None = None) -> None:
    """The local-temperature friction model (Chapter 4), one row per term of physics.friction.FRICTION_TERMS.

    ``films`` are the main bearing film nodes: ``["bearing_film"]`` (all bearings lumped, single mode) or one
    per bearing (multi mode). With one per bearing the main-bearing term is a row per bearing
    (``main_bearings_b1`` ..), each 1/NUM_BEARINGS of Eq. 4.5's C_cb term (linear in n_b) at its own film's
    viscosity and heating its own film; the turbulent dissipation (no viscosity) is shared evenly among the
    films; the big ends, fed through the crank drillings from every main bearing, take their viscosity at
    the films' mean temperature.

    With one set of elements per cylinder (multi mode) the piston skirt and ring terms, and the valvetrain's
    two hydrodynamic terms, are a row per cylinder (``piston_skirt_c1`` ..): each 1/NUM_CYL of the engine's
    FMEP at that cylinder's own mid-stroke liner (or intake and exhaust head metal), the piston rows heating
    that cylinder's liner alone. An outboard cylinder, cooler, then rubs more, as the outboard bearings do; a
    viscosity taken at the cylinders' mean temperature would miss that (the ratio is convex in T).
    """
    P = g.parameter
    N = S("N")
    P("N_friction_min", 300.0, "rev/min", "lowest speed at which the friction correlations are evaluated; the power "
      "is FMEP x N, so it vanishes when the engine stops", "choice: keeps 1 + 500/N finite")
    Nf = sp.Max(N, S("N_friction_min"))
    B, St, nc = S("BORE"), S("STROKE"), S("NUM_CYL")
    add_cam_bearings(g)
    P("frac_valvetrain_to_oil", 0.2, "", "share of valvetrain friction heat that goes to the oil", "thesis Section 4.2.3")
    nb, nv = S("NUM_BEARINGS"), S("NUM_VALVES")
    vt_oil = S("frac_valvetrain_to_oil")
    vt_heat = {valvetrain_oil_node: vt_oil, **_spread(L, {"cam_carrier": 1 - vt_oil})}
    films = films or ["bearing_film"]
    film, Ts = films[0], T("sump")
    T_film = T(film) if len(films) == 1 else sp.Add(*[T(f) for f in films]) / len(films)
    to_films = {f: (1 if len(films) == 1 else sp.Rational(1, len(films))) for f in films}
    cylinders = _cylinders(L)
    C = add_friction_constants(g, REVISED, "thesis Table 4.1, revised (C_ps and C_pr swapped back to their terms: "
                                           "physics/friction/constants.py)")
    pump = add_pump_constants(g)

    def per_cylinder(name, group, fmep, at, heat, regime):
        """One row, or one per cylinder with 1/NUM_CYL of the FMEP each, at the cylinder's own temperature."""
        share = 1 if len(cylinders) == 1 else 1 / nc
        rows = []
        for sfx in cylinders:
            visc, vnode = at(sfx)
            rows.append((name + sfx, group, fmep * share * visc, vnode, heat(sfx), regime))
        return rows

    def at_liner(sfx):
        return visc_factor(T(f"liner_mid{sfx}"), sp.Rational(1, 2)), f"liner_mid{sfx}"

    def at_head(sfx):
        T_head = (T(f"head_intake{sfx}") + T(f"head_exhaust{sfx}")) / 2
        return visc_factor(T_head, 1), f"head_intake{sfx}"

    def liner(sfx):
        return {f"liner_top{sfx}": sp.Rational(1, 5), f"liner_mid{sfx}": sp.Rational(3, 5),
                f"liner_bottom{sfx}": sp.Rational(1, 5)}

    terms = [
        ("crank_seals", "crankshaft", call("crankshaft_seal_fmep", S("BRG_DIA"), B, St, nc, C["C_cs"]), None,
         _spread(L, {"crankcase_lower": 1}), "boundary"),
        *[(name, "crankshaft", call("crankshaft_main_bearing_fmep", Nf, S("BRG_DIA"), S("BRG_LEN"), nb, B, St, nc,
                                    C["C_cb"]) * share * visc_factor(T(f), 1), f, {f: 1}, "hydrodynamic")
          for name, f, share in ([("main_bearings", film, 1)] if len(films) == 1 else
                                 [(f"main_bearings_b{j}", f, 1 / nb) for j, f in enumerate(films, start=1)])],
        ("turbulent_dissipation", "crankshaft", call("crankshaft_turbulent_dissipation_fmep", Nf, S("BRG_DIA"), nb, nc,
                                                     C["C_td"]), None, to_films, "turbulent"),
        *per_cylinder("piston_skirt", "reciprocating", call("piston_skirt_fmep", Nf, B, St, C["C_ps"]), at_liner,
                      liner, "hydrodynamic"),
        *per_cylinder("piston_rings", "reciprocating", call("piston_ring_fmep", Nf, B, C["C_pr"]), at_liner, liner,
                      "hydrodynamic"),
        ("big_ends", "reciprocating", call("big_end_bearing_fmep", Nf, S("CRANKPIN_DIA"), S("CRANKPIN_LEN"), nc, B, St, nc,
                                           C["C_be"]) * visc_factor(T_film, 1), film, {big_end_node: 1}, "hydrodynamic"),
        ("cam_seals", "valvetrain", call("camshaft_seal_fmep", C["C_vs"]), None, vt_heat, "boundary"),
        *per_cylinder("cam_bearings", "valvetrain", call("cam_bearing_fmep", Nf, S("N_cam_bearings"), B, St, nc,
                                                         C["C_vb"]), at_head, lambda sfx: vt_heat, "hydrodynamic"),
        ("flat_follower", "valvetrain", call("flat_follower_fmep", Nf, nv, St, nc, C["C_ff"]), None, vt_heat, "mixed"),
        *per_cylinder("oscillating_hydrodynamic", "valvetrain", call("oscillating_hydrodynamic_fmep", Nf,
                      S("MAX_VALVE_LIFT"), nv, B, St, nc, C["C_oh"]), at_head, lambda sfx: vt_heat, "hydrodynamic"),
        ("oscillating_mixed", "valvetrain", call("oscillating_mixed_fmep", Nf, S("MAX_VALVE_LIFT"), nv, St, nc,
                                                 C["C_om"]), None, vt_heat, "mixed"),
        ("coolant_pump", "auxiliary", call("coolant_pump_fmep", Nf, *pump["coolant_pump"]), None, {"coolant": 1},
         "drive"),
        ("oil_pump", "auxiliary", call("oil_pump_fmep", Nf, visc_factor(Ts, sp.Rational(3, 5)), *pump["oil_pump"]),
         "sump", {pump_node: 1}, "drive"),
        ("fuel_pump", "auxiliary", call("fuel_pump_fmep", Nf, visc_factor(Ts, sp.Rational(1, 2)), *pump["fuel_pump"]),
         "sump", {}, "drive"),
    ]
    for name, group, fmep, vnode, heat_to, regime in terms:
        g.friction(name, fmep, group, heat_to, viscosity_node=vnode, regime=regime)


# ---------------------------------------------------------------------------------------------------- oil circuit
def add_oil_supply(g: EngineGraph):
    """Pump pressure and the bearing and head flows that every circuit shares (Section 5.4).

    Returns the symbols of the gallery pressure, the flow viscosity and the main-bearing, big-end and head
    mass flows. Flows are split at the sump oil viscosity, so every stream stays linear in its own temperature.
    """
    P, sig = g.parameter, g.signal
    N, rho = S("N"), S("rho_oil")
    P("P_gallery_relief", 4.0e5, "Pa", "main gallery pressure above the crankcase once the relief valve regulates",
      "thesis Fig. 5.8 (4 bar)")
    P("N_relief", 1500.0, "rev/min", "engine speed at which the pump reaches the relief pressure", "estimate")
    P("P_amb", 1.013e5, "Pa", "ambient pressure")
    P("m_oil_min", 1e-4, "kg/s", "drain flow kept when the pump stops (quasi-steady streams stay defined)", "choice")
    P("clearance_main", 30e-6, "m", "main bearing radial clearance", "thesis Section 5.4")
    P("clearance_big_end", 20e-6, "m", "big-end radial clearance", "estimate (physics tests)")
    P("Q_head_ref", 3.0 / 60000, "m^3/s", "head feed flow at the relief pressure (3 l/min)", "estimate")
    P("Nu_gallery", 8.0, "", "Nusselt number of the pressurised galleries (developing laminar flow)", "estimate")
    P("h_mist", 50.0, "W/(m^2 K)", "crankcase mist heat transfer coefficient", "thesis Eq. 3.20")
    # calibrated: the valvetrain oil takes 3.70x its friction heat from the structure over the cold aNEDC,
    # thesis Section 4.2.3 "3-4 times" (300 W/(m^2 K), the first estimate, gave 6.8x; 100 gave 3.75x with a
    # constant coolant flow through the oil cooler and 4.30x once that flow went with speed)
    P("h_valvetrain", 80.0, "W/(m^2 K)", "splash-lubricated valvetrain to oil",
      "calibrated: thesis Section 4.2.3, structure heat 3-4x the friction heat into the valvetrain oil")
    P("h_oil_pan", 100.0, "W/(m^2 K)", "sump oil to oil pan wall (splashing, natural convection)", "estimate")
    P("m_coolant_cooler", 0.08, "kg/s", "coolant flow through the oil cooler at N_coolant_ref", "estimate")
    # the mechanical coolant pump's flow goes with speed, in the cooler as in the jacket (add_cooling)
    sig("m_coolant_cooler_flow", S("m_coolant_cooler") * N / S("N_coolant_ref"), "kg/s")
    P_gal = sig("P_gallery", S("P_gallery_relief") * sp.Min(1, N / S("N_relief")), "Pa")
    mu_flow = sig("mu_oil_flow", mu_oil(T("sump")), "Pa s")
    m_min = S("m_oil_min")
    m_main = sig("m_main_bearings", rho * S("NUM_BEARINGS") * call("main_bearing_flow", N, P_gal, mu_flow,
                                                                   S("BRG_DIA"), S("BRG_LEN"), S("clearance_main"))
                 + m_min, "kg/s")
    m_be = sig("m_big_ends", rho * S("NUM_CYL") * call("mian_big_end_flow", P_gal, mu_flow, S("CRANKPIN_DIA"),
                                                       S("CRANKPIN_LEN"), S("clearance_big_end")) + m_min, "kg/s")
    m_head = sig("m_head", rho * S("Q_head_ref") * sp.sqrt(P_gal / S("P_gallery_relief")) + m_min, "kg/s")
    return P_gal, mu_flow, m_main, m_be, m_head


def add_viper_oil_circuit(g: EngineGraph, L) -> dict:
    """The VIPER circuit of Sections 5.2-5.4; returns the names the friction model heats."""
    P = g.parameter
    cp, rho = S("cp_oil"), S("rho_oil")
    P_gal, mu_flow, m_main, m_be, m_head = add_oil_supply(g)
    P("NUM_JETS", S("NUM_CYL"), "", "piston cooling jets: one per cylinder", "thesis Section 5.2 (one jet per "
      "piston, four on the VIPER)")
    P("d_jet", 0.002, "m", "jet orifice diameter", "thesis Table 5.2")
    P("l_jet", 0.05, "m", "jet length", "thesis Table 5.2")
    P("eps_cooler", 0.2, "", "oil filter cooler effectiveness", "thesis Section 5.5")
    P("R_film_metal", 0.035, "K/W", "film-to-shell and film-to-journal resistance per bearing", "thesis Eq. 5.17")
    sig, m_min, nb = g.signal, S("m_oil_min"), S("NUM_BEARINGS")
    m_jet = sig("m_jets", rho * S("NUM_JETS") * call("jet_volume_flow", P_gal, rho, mu_flow, S("d_jet"), S("l_jet"))
                * call("jet_opening_factor", P_gal + S("P_amb")) + m_min, "kg/s")
    m_total = sig("m_pump", m_main + m_be + m_jet + m_head, "kg/s")

    g.fluid("sump", S("OIL_VOL") * rho * cp, cp, "oil", "sump oil, well mixed (Eq. 5.1)")
    for name, desc in (("pump", "oil pump outlet"), ("filter_cooler", "oil filter and oil-coolant exchanger outlet"),
                       ("front_gallery", "front gallery in the block"), ("main_gallery", "main gallery beside the "
                       "coolant jacket"), ("big_end_oil", "big-end bearing oil films between the con-rod eyes and "
                       "the crankpins"), ("jets", "piston cooling jet oil"),
                       ("crankcase_mist", "crankcase oil mist returning to the sump"),
                       ("head_gallery", "two head galleries"), ("valvetrain", "camshafts and valvetrain oil")):
        mean = name in ("front_gallery", "main_gallery", "head_gallery", "jets")
        g.stream(name, cp, film_temperature="mean" if mean else "outlet", group="oil", description=desc)
    films = bearing_films(L)
    if len(films) == 1:
        g.film("bearing_film", cp, "oil", "main bearing oil films, the NUM_BEARINGS bearings' films lumped in one "
               "(Eq. 5.16-5.17)")
    for j, film in enumerate(films if len(films) > 1 else [], start=1):
        g.film(film, cp, "oil", f"oil film of main bearing {j}, fed 1/NUM_BEARINGS of the main-bearing and big-end "
               f"oil (Eq. 5.16-5.17)")

    g.flow("suction", "sump", "pump", m_total)
    g.flow("to_cooler", "pump", "filter_cooler", m_total)
    g.flow("to_front_gallery", "filter_cooler", "front_gallery", m_total)
    g.flow("to_main_gallery", "front_gallery", "main_gallery", m_total)
    if len(films) == 1:
        g.flow("main_bearing_feed", "main_gallery", "bearing_film", m_main + m_be)
        g.flow("crank_drillings", "bearing_film", "big_end_oil", m_be)
        g.flow("main_bearing_drain", "bearing_film", "crankcase_mist", m_main)
    else:  # multi mode: five feeds from the main gallery (Section 5.2), each bearing its share
        for j, film in enumerate(films, start=1):
            g.flow(f"main_bearing_feed_b{j}", "main_gallery", film, (m_main + m_be) / nb)
            g.flow(f"crank_drillings_b{j}", film, "big_end_oil", m_be / nb)
            g.flow(f"main_bearing_drain_b{j}", film, "crankcase_mist", m_main / nb)
    g.flow("big_end_drain", "big_end_oil", "crankcase_mist", m_be)
    g.flow("jet_feed", "main_gallery", "jets", m_jet)
    g.flow("jet_drain", "jets", "crankcase_mist", m_jet)
    g.flow("mist_return", "crankcase_mist", "sump", m_main + m_be + m_jet)
    g.flow("head_feed", "main_gallery", "head_gallery", m_head)
    g.flow("to_valvetrain", "head_gallery", "valvetrain", m_head)
    g.flow("head_drain", "valvetrain", "sump", m_head)

    def gallery_h(D):
        return S("Nu_gallery") * S("k_oil") / D

    Dm, Lm = L.lengths["main_gallery_diameter"], L.lengths["main_gallery_length"]
    Dh, Lh = L.lengths["head_gallery_diameter"], L.lengths["head_gallery_length"]
    P("FRONT_GAL_LEN", 0.10, "m", "front gallery from the filter to the main gallery", "estimate")
    g.convection("front_gallery_wall", L.nodes["crankcase_upper"], "front_gallery", area=sp.pi * Dm * S("FRONT_GAL_LEN"),
                 h=gallery_h(Dm), group="oil")
    g.convection("main_gallery_wall", L.nodes["main_gallery_wall"], "main_gallery", area=sp.pi * Dm * Lm,
                 h=gallery_h(Dm), group="oil")
    g.convection("head_gallery_wall", L.nodes["head_gallery_wall"], "head_gallery",
                 area=L.lengths["head_gallery_count"] * sp.pi * Dh * Lh, h=gallery_h(Dh), group="oil")
    for node, area in L.surfaces["valvetrain"]:
        g.convection(f"valvetrain_oil_{node}", node, "valvetrain", area=area, h=S("h_valvetrain"), group="oil")
    for node, area in L.surfaces["crankcase_mist"]:
        g.convection(f"mist_{node}", node, "crankcase_mist", area=area, h=S("h_mist"), group="oil")
    for node, area in L.surfaces["sump_oil"]:
        g.convection(f"sump_oil_{node}", "sump", node, area=area, h=S("h_oil_pan"), group="oil")
    if L.surfaces.get("timing_case"):  # multi mode: the front end bulkhead's outer faces (progen _Builder.bearing)
        P("h_chain_case", S("h_mist") / 2, "W/(m^2 K)", "front end bulkhead to the timing cover across the "
          "oil-splashed chain case: two mist films in series (Eq. 3.20), 1/(1/h_mist + 1/h_mist)", "thesis Eq. 3.20")
        for node, area in L.surfaces["timing_case"]:
            g.convection(f"chain_case_{node}", node, L.nodes["timing_cover"], area=area, h=S("h_chain_case"),
                         group="structure")
    for role, name in (("bearing_shell", "film_to_shell"), ("journal", "film_to_journal")):
        metal = _each(L, role)  # one lumped element, or one per main bearing (multi mode), each with its film
        for n, film in zip(metal, films):
            g.resistance(name if len(metal) == 1 else f"{name}_{n}", film, n,
                         S("R_film_metal") / nb * len(metal), group="oil")
    g.exchanger("oil_cooler", "filter_cooler", "coolant", S("eps_cooler"), mdot_b=S("m_coolant_cooler_flow"),
                group="oil")

    # piston cooling jets on the piston underside (Easter et al., Eq. 5.11), properties at the gallery oil
    mu_j = sig("mu_oil_jets", mu_oil(T("main_gallery")), "Pa s")
    v_jet = sig("v_jet", call("jet_velocity", m_jet / rho / S("NUM_JETS"), S("d_jet")), "m/s")
    Re_j = sig("Re_jet", call("jet_reynolds", rho, v_jet, mu_j, S("d_jet")), "")
    h_jet = sig("h_jet", call("h_easter", S("k_oil"), S("d_jet"), L.lengths["jet_distance"], Re_j,
                                S("cp_oil") * mu_j / S("k_oil")), "W/(m^2 K)")
    for node, area in L.surfaces["piston_underside"]:
        g.convection(f"jet_cooling_{node}", node, "jets", area=area, h=h_jet, group="oil")
    return {"valvetrain": "valvetrain", "big_ends": "big_end_oil", "pump": "pump", "films": films}


# ---------------------------------------------------------------------------------------------------- coolant
def add_cooling(g: EngineGraph, L) -> None:
    """Coolant mass, jacket convection with nucleate boiling, thermostat and radiator, ambient losses."""
    P = g.parameter
    N, Tc, Ta = S("N"), T("coolant"), S("T_amb")
    P("rho_coolant", float(coolant_props.density(353.15)), "kg/m^3", "50/50 glycol-water at 80 degC",
      "CoolProp MEG-50 fit (physics.coolant)")
    P("cp_coolant", float(coolant_props.specific_heat(353.15)), "J/(kg K)", "50/50 glycol-water at 80 degC",
      "CoolProp MEG-50 fit (physics.coolant)")
    P("N_coolant_ref", 3000.0, "rev/min", "speed at which the coolant pump's flows are given (proportional to "
      "speed): jacket velocity and oil cooler flow", "choice")
    P("v_coolant_ref", 1.0, "m/s", "jacket coolant velocity at N_coolant_ref (pump flow proportional to speed)",
      "estimate")
    P("h_coolant_min", 300.0, "W/(m^2 K)", "floor of the jacket heat transfer coefficient (slow flow)", "estimate")
    P("p_coolant", 1.5e5, "Pa", "coolant system pressure (absolute) for the saturation temperature", "estimate")
    P("T_thermostat", 363.15, "K", "thermostat start-to-open temperature (90 degC)", "estimate")
    P("dT_thermostat", 10.0, "K", "temperature rise from start-to-open to fully open", "wax thermostat")
    # sized as radiators are, for the rated-power coolant heat (89 kW at 5500 rev/min, 250 N m) at 100 degC
    # coolant and 25 degC air; 800 W/K let the coolant pass its 119 degC saturation at full load
    P("UA_radiator", 1200.0, "W/K", "radiator conductance to ambient, thermostat fully open",
      "estimate: rejects the rated-power coolant heat at 100 degC coolant, 25 degC air")
    P("h_ambient", 10.0, "W/(m^2 K)", "heat transfer coefficient to ambient", "thesis Section 3.8")
    g.fluid("coolant", L.volumes["coolant"] * S("rho_coolant") * S("cp_coolant"), S("cp_coolant"), "coolant",
            "engine coolant (block, head, auxiliaries), well mixed")
    g.boundary("ambient", Ta, "ambient", "test cell air")

    sig = g.signal
    rho_c = sig("rho_coolant_T", call("coolant_density", Tc), "kg/m^3")
    mu_c = sig("mu_coolant", call("coolant_viscosity", Tc), "Pa s")
    k_c = sig("k_coolant", call("coolant_conductivity", Tc), "W/(m K)")
    cp_c = sig("cp_coolant_T", call("coolant_specific_heat", Tc), "J/(kg K)")
    D = L.lengths["coolant_hydraulic_diameter"]
    Re = sig("Re_coolant", rho_c * S("v_coolant_ref") * N / S("N_coolant_ref") * D / mu_c, "")
    h_conv = sig("h_coolant_conv", sp.Max(call("h_dittus_boelter", Re, cp_c * mu_c / k_c, k_c, D),
                                          S("h_coolant_min")), "W/(m^2 K)")
    T_sat = P("T_sat_coolant", call("coolant_saturation_temperature", S("p_coolant")), "K",
              "coolant saturation temperature at the system pressure", "physics.coolant (Raoult)")
    h_fg = P("h_fg_coolant", call("coolant_latent_heat", T_sat), "J/kg", "latent heat at saturation")
    rho_v = P("rho_v_coolant", call("coolant_vapour_density", T_sat, S("p_coolant")), "kg/m^3", "vapour density")
    sigma = P("sigma_coolant", call("coolant_surface_tension", T_sat), "N/m", "surface tension at saturation")
    for kind in ("coolant_block", "coolant_head"):
        for node, area in L.surfaces[kind]:
            Tw = T(node)
            dTe = call("wall_superheat", Tw, T_sat)
            dPe = call("saturation_pressure_difference", dTe, T_sat, h_fg, rho_v, rho_c)
            h_nb = call("h_nucleate_boiling", k_c, cp_c, rho_c, sigma, mu_c, h_fg, rho_v, dTe, dPe, Re)
            g.heat(f"jacket_{node}", node, "coolant", area * call("coolant_heat_flux", h_conv, h_nb, Tw, Tc, T_sat),
                   group="coolant")
    opening = sp.Min(sp.Max((Tc - S("T_thermostat")) / S("dT_thermostat"), 0), 1)
    g.heat("radiator", "coolant", "ambient", opening * S("UA_radiator") * (Tc - Ta), group="coolant")
    for node, area in L.surfaces["ambient"]:
        g.convection(f"ambient_{node}", node, "ambient", area=area, h=S("h_ambient"), group="ambient")
    for node, area in L.surfaces["sump_pan"]:
        g.convection(f"ambient_{node}", node, "ambient", area=area, h=S("h_ambient"), group="ambient")


# ---------------------------------------------------------------------------------------------------- combustion
def add_combustion(g: EngineGraph, L) -> None:
    """Fuel and pumping (Eq. 3.33-3.37, 6.1-6.6), gas-side heat QC1C2 (Eq. 3.4-3.7), exhaust (Eq. 3.22-3.26)."""
    P = g.parameter
    N, torque, Ta = S("N"), S("torque"), S("T_amb")
    P("eta_gi", 0.30, "", "gross indicated efficiency over the aNEDC", "thesis Section 6.3")
    P("eta_c", 0.98, "", "combustion efficiency (stoichiometric)", "thesis Eq. 3.38")
    P("Q_LHV", 44e6, "J/kg", "lower heating value of gasoline", "thesis Section 3.10")
    P("phi", 1.0, "", "fuel-air equivalence ratio", "stoichiometric GTDI")
    P("C1_qc1c2", 0.55, "", "QC1C2 constant C1", "chosen (physics.gas_side)")
    P("C2_qc1c2", 2.0, "", "QC1C2 port constant C2", "chosen (physics.gas_side)")
    P("spark_retard", 0.0, "deg", "spark retard from MBT", "thesis Eq. 3.10")
    P("m_gas_min", 1e-6, "kg/s", "floor of the cylinder gas flow in the Reynolds number (engine stopped, fuel cut "
      "off); below it the gas-side heat falls in proportion to the burning gas flow", "choice")
    Vd, nc, B = S(g.displacement), S("NUM_CYL"), S("BORE")
    sig = g.signal
    Nf = sp.Max(N, S("N_friction_min"))
    # the driveline's demand, negative in overrun; the fuel loop runs at zero load for a negative demand
    demand = sig("BMEP_demand", call("brake_mean_effective_pressure", torque, Vd), "Pa")
    bmep = sp.Max(demand, 0)
    # the built-in sum of every Friction row, so that a row added or changed in the workbook moves the fuel
    fmep = sig("FMEP_engine", S(FRICTION_TOTAL), "kPa")
    running = N / Nf  # 1 above the friction floor speed, falls to 0 as the engine stops
    # the fuel -> air -> PMEP -> fuel loop: three Newton steps, each its own named quantity (small expressions)
    effs = (S("eta_c"), S("eta_gi"), S("Q_LHV"))
    m_k = sig("m_fuel_0", call("fuel_flow_first_guess", bmep, fmep * 1000, 0, Nf, Vd, *effs), "kg/s")
    for k in (1, 2, 3):
        m_k = sig(f"m_fuel_{k}", call("fuel_newton_step", m_k, bmep, fmep * 1000, 0, Nf, Vd, Ta, S("P_amb"), S("phi"),
                                      *effs), "kg/s")
    # overrun: less fuel below zero load, none below minus the motoring MEP (fuel cut-off)
    m_f = sig("m_fuel", call("overrun_fuel_flow", m_k, demand, Nf, Vd, *effs) * running, "kg/s")
    pmep = sig("PMEP_Pa", call("pmep_of_fuel", m_k, Vd, Nf, Ta, S("P_amb"), S("phi")) * running, "Pa")
    # what the engine delivers: the demand, or its motoring torque when motored (the brakes take the rest)
    delivered = sig("BMEP", call("delivered_bmep", demand, fmep * 1000, 0, pmep), "Pa")
    sig("torque_brake", delivered * Vd / (4 * sp.pi), "N m")
    # the fired cylinders' air: gas-side heat falls away with the fuel in overrun
    m_air = sig("m_air", call("air_mass_flow", m_f, S("phi")), "kg/s")
    # the air through the engine: at a negative demand the throttle stays where it is at zero load
    m_exh = sig("m_exhaust", call("air_mass_flow", sp.Max(m_k, 0), S("phi")) * running + m_f, "kg/s")
    T_ga = sig("T_gas_effective", call("effective_gas_temperature", S("phi"), Ta), "K")
    m_gas = (m_air + m_f) / nc
    Re_g = sig("Re_gas", call("gas_reynolds", sp.Max(m_gas, S("m_gas_min")), B, call("gas_viscosity", T_ga)), "")
    # below the floor flow of the Reynolds number (fuel cut off in overrun) the heat falls with the burning gas
    burning = sp.Min(m_gas / S("m_gas_min"), 1)
    k_g = call("gas_conductivity", T_ga)
    Tc = T("coolant")
    spark = call("spark_retard_factor", S("spark_retard"))
    cyl, port = L.surfaces["gas_cylinder"], L.surfaces["exhaust_port"]
    A_cyl, A_pt = _area_sum(cyl), _area_sum(port)
    # no combustion, no gas-side heat: with the engine stopped (N = 0) QC1C2 would still give the heat of its
    # floor gas flow, and the exhaust balance a temperature far below absolute zero
    Q_cyl = sig("Q_gas_cylinder", nc * spark * call("q_cylinder", A_cyl / nc, k_g, B, T_ga, Tc, Re_g, S("C1_qc1c2"))
                * running * burning, "W")
    Q_pt = sig("Q_gas_port", nc * spark * call("q_port", A_pt / nc, k_g, B, T_ga, Tc, Re_g, S("C1_qc1c2"),
                                               S("C2_qc1c2")) * running * burning, "W")
    g.source("gas_cylinder", Q_cyl, _shares_by_potential(sig, "gas_cylinder", cyl, T_ga), "gas",
             "gas-side heat to the combustion chamber (Eq. 3.5), shared by effective area x (T_g,a - T_element)")
    g.source("gas_exhaust_port", Q_pt, _shares_by_potential(sig, "gas_exhaust_port", port, T_ga), "gas",
             "gas-side heat to the exhaust ports (Eq. 3.6), shared by area x (T_g,a - T_element)")
    brake = sig("brake_power", delivered * Vd * N / 120, "W")
    P_f = fmep * 1000 * Vd * N / 120
    H_r = call("combustion_heat_release", m_f, S("eta_c"), S("Q_LHV"))
    # Eq. 3.22 with inlet enthalpies at ambient; Q_amb is counted by the structure nodes, not here
    H_ex = sig("exhaust_power", H_r - brake - P_f - Q_cyl - Q_pt, "W")
    sig("fuel", m_f * 1000, "g/s")
    sig("fuel_power", m_f * S("Q_LHV"), "W")
    sig("pumping_power", pmep * Vd * N / 120, "W")
    sig("PMEP", pmep / 1000, "kPa")
    sig("T_exhaust", call("exhaust_temperature", H_ex, sp.Max(m_exh, S("m_gas_min")), Ta) - KELVIN, "degC")


#: The engine's rated range, for the run's warnings (Operating sheet): 340 N m full-load torque of the 177 kW
#: version (shared/reference/README); 6500 rev/min, an estimate of the 2.0 l EcoBoost's rev limit (not published
#: in the reference). Beyond them the friction, pumping and cooling correlations are extrapolated.
RATED_RANGE = {"max_speed_rpm": 6500.0, "max_torque_Nm": 340.0}


def viper_engine(dims=None, cylinders: str = "single") -> EngineGraph:
    """The VIPER engine graph (Chapters 3-6), before it is written to ``engines/viper.xlsx``."""
    from thermograph.engine.dimensions import VIPER_DIMENSIONS
    from thermograph.engine.progen import build_structure
    g = EngineGraph("VIPER 2.0 l I4 GTDI")
    for name in ("N", "torque", "T_amb"):
        g.input(name)
    g.input("P_oil_heater", "W", "supplementary heat into the sump oil (oil-heating study)", 0.0)
    L = build_structure(g, dims or VIPER_DIMENSIONS, cylinders=cylinders, big_end_film="big_end_oil")
    if "NUM_VALVES" not in g.parameters:
        g.parameter("NUM_VALVES", (S("NUM_IN_VALVE") + S("NUM_EX_VALVE")) * S("NUM_CYL"), "", "valves")
    add_oil(g)
    names = add_viper_oil_circuit(g, L)
    add_cooling(g, L)
    add_local_friction(g, L, names["valvetrain"], names["big_ends"], names["pump"], names["films"])
    add_combustion(g, L)
    g.source("oil_heater", S("P_oil_heater"), "sump", "oil", "supplementary sump heater (oil-heating study)")
    g.metadata["operating"] = {"cycle": "anedc", "start": "cold", "ambient_degC": 25.0,
                               "hot_start": "fixed:2000:30", **RATED_RANGE}
    if cylinders == "multi":  # the rows hold one set of elements per cylinder and bearing
        d = dims or VIPER_DIMENSIONS
        g.metadata["operating"]["structural"] = f"NUM_CYL={d.num_cyl}; NUM_BEARINGS={d.num_bearings}"
    return g
