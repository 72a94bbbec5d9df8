"""The CVH-style variant: the older PROMETS oil circuit and the bulk-oil friction model (thesis Section 3.7, 3.9, 5.3).

Same structure, gas side, coolant and fuel sub-models as :mod:`thermograph.engine.viper`; what differs is only
graph rows, which is the point (two circuits are two graphs, not two code paths):

- no piston cooling jets; pistons splash-lubricated in series after the bearings, with the 50 W/(m^2 K)
  underside term of Section 3.7;
- the gallery runs in the crankcase walls (it loses heat to the lagging crankcase metal, Section 5.3) and the
  head feed leaves the main oil flow before that gallery, at the pump outlet (Section 5.3: "the feed to the
  head leaves the main oil flow before the main gallery in the CVH engine"), so the head oil misses the
  gallery's heat exchange;
- the oil cooler is the last node before the sump, effectiveness 0.4 (Section 3.7, Eq. 3.21);
- bearings heat their oil with a fixed 20 % of their friction (Eq. 3.19), the rest goes to the structure,
  half to the shell and half to the journal; both meet the bearing oil across the film resistance of Eq. 5.17
  (0.035 K/W per bearing), as the oil runs between them;
- friction: the legacy bulk-oil model (Eq. 3.27-3.32): the original PNH constants (Table 4.1 "Original"),
  1 + 1000/N, auxiliary Eq. 3.30, and the whole total scaled by (mu_bulk/mu_0)^0.24 at the sump oil
  temperature. The ring gas-loading term of Eq. 3.28 needs the intake pressure, which the fuel loop computes
  from the friction itself; it is left out here, as the local model does ([26]).
"""

from __future__ import annotations

import inspect

import sympy as sp

from thermograph.engine.viper import (RATED_RANGE, S, T, add_cam_bearings, add_combustion, add_cooling,
                                     add_friction_constants, add_oil, add_oil_supply, visc_factor)
from thermograph.graph import EngineGraph
from thermograph.physics import friction as fr
from thermograph.physics.registry import call


def add_cvh_oil_circuit(g: EngineGraph, L) -> None:
    """The CVH circuit (Figure 5.1): sump -> pump -> crankcase gallery -> bearings -> pistons -> mist -> cooler.

    The head feed branches at the pump outlet, before the crankcase gallery (Section 5.3), and runs head
    gallery -> valvetrain -> sump; the gallery (Eq. 3.17-3.18) carries only the block's flow m_main + m_be.

    The bearing oil (a stream, Eq. 3.19) exchanges heat with the bearing shell and with the journal, each
    through ``R_film_metal / NUM_BEARINGS`` [K/W] (0.035 K/W per bearing, Eq. 5.17). Section 3.7 has the
    oil take a fixed 20 % of the bearing friction and says nothing of metal-to-oil exchange at the
    bearings; Section 5.6 has the film's heat "distributed equally around the bearing to the two
    elements", shell and journal. With a link to the shell only, the journal, given 40 % of the bearing
    friction (add_bulk_friction), reached the oil only through the crankshaft and its mist, and ran
    13.5 K above the bearing oil (116.0 vs 102.5 degC at the end of a 2000 rev/min, 30 N m warm-up from
    20 degC); the oil runs between the two surfaces, so both get the link.
    """
    P, sig = g.parameter, g.signal
    cp, rho = S("cp_oil"), S("rho_oil")
    _, _, m_main, m_be, m_head = add_oil_supply(g)
    P("h_piston_splash", 50.0, "W/(m^2 K)", "splash oil on the piston underside", "thesis Section 3.7")
    P("eps_cooler", 0.4, "", "oil cooler effectiveness of the CVH model", "thesis Section 3.7")
    m_block = sig("m_block", m_main + m_be, "kg/s")
    m_total = sig("m_pump", m_block + m_head, "kg/s")

    g.fluid("sump", S("OIL_VOL") * rho * cp, cp, "oil", "sump oil, well mixed")
    for name, mean, desc in (("pump", False, "oil pump outlet"),
                             ("crankcase_gallery", True, "gallery cast in the crankcase wall"),
                             ("bearings", False, "main and big-end bearing oil (Eq. 3.19)"),
                             ("piston_splash", False, "oil thrown on the pistons after the bearings"),
                             ("crankcase_mist", False, "crankcase oil mist"),
                             ("oil_cooler_out", False, "oil cooler outlet, last node before the sump"),
                             ("head_gallery", True, "head gallery"), ("valvetrain", False, "valvetrain oil")):
        g.stream(name, cp, film_temperature="mean" if mean else "outlet", group="oil", description=desc)
    g.flow("suction", "sump", "pump", m_total)
    g.flow("to_gallery", "pump", "crankcase_gallery", m_block)
    g.flow("bearing_feed", "crankcase_gallery", "bearings", m_block)
    g.flow("to_pistons", "bearings", "piston_splash", m_block)
    g.flow("to_mist", "piston_splash", "crankcase_mist", m_block)
    g.flow("to_cooler", "crankcase_mist", "oil_cooler_out", m_block)
    g.flow("block_return", "oil_cooler_out", "sump", m_block)
    g.flow("head_feed", "pump", "head_gallery", m_head)  # before the gallery (Section 5.3)
    g.flow("to_valvetrain", "head_gallery", "valvetrain", m_head)
    g.flow("head_drain", "valvetrain", "sump", m_head)
    Dm, Lm = L.lengths["main_gallery_diameter"], L.lengths["main_gallery_length"]
    Dh, Lh = L.lengths["head_gallery_diameter"], L.lengths["head_gallery_length"]
    g.convection("gallery_wall", L.nodes["cvh_gallery_wall"], "crankcase_gallery", area=sp.pi * Dm * Lm,
                 h=S("Nu_gallery") * S("k_oil") / Dm, group="oil")
    g.convection("head_gallery_wall", L.nodes["head_gallery_wall"], "head_gallery",
                 area=L.lengths["head_gallery_count"] * sp.pi * Dh * Lh, h=S("Nu_gallery") * S("k_oil") / Dh,
                 group="oil")
    for node, area in L.surfaces["valvetrain"]:
        g.convection(f"valvetrain_oil_{node}", node, "valvetrain", area=area, h=S("h_valvetrain"), group="oil")
    for node, area in L.surfaces["piston_underside"]:
        g.convection(f"piston_splash_{node}", node, "piston_splash", area=area, h=S("h_piston_splash"), group="oil")
    for node, area in L.surfaces["crankcase_mist"]:
        g.convection(f"mist_{node}", node, "crankcase_mist", area=area, h=S("h_mist"), group="oil")
    for node, area in L.surfaces["sump_oil"]:
        g.convection(f"sump_oil_{node}", "sump", node, area=area, h=S("h_oil_pan"), group="oil")
    # shells and journals exchange heat with the bearing oil at the film resistance (no film model in the CVH
    # circuit: the oil takes its fixed 20 % of the friction, Eq. 3.19, and meets both surfaces it runs between)
    P("R_film_metal", 0.035, "K/W", "oil-to-shell and oil-to-journal resistance per bearing", "thesis Eq. 5.17")
    g.resistance("bearing_oil_shell", "bearings", L.nodes["bearing_shell"], S("R_film_metal") / S("NUM_BEARINGS"),
                 group="oil")
    g.resistance("bearing_oil_journal", "bearings", L.nodes["journal"], S("R_film_metal") / S("NUM_BEARINGS"),
                 group="oil")
    g.exchanger("oil_cooler", "oil_cooler_out", "coolant", S("eps_cooler"), mdot_b=S("m_coolant_cooler_flow"),
                group="oil")


def add_bulk_friction(g: EngineGraph, L) -> None:
    """Legacy bulk-oil friction (Eq. 3.27-3.32): original constants, (mu/mu_0)^0.24 at the sump oil."""
    P = g.parameter
    N = S("N")
    P("N_friction_min", 300.0, "rev/min", "lowest speed at which the correlations are evaluated", "choice")
    add_cam_bearings(g)  # NUM_CAMS (NUM_CYL + 1): 10 on this VIPER (DOHC) head, 5 for an SOHC head
    P("frac_friction_to_oil", 0.2, "", "share of friction heat dissipated into the oil", "thesis Section 3.9")
    P("n_bulk", 0.24, "", "bulk viscosity index", "thesis Eq. 3.32")
    Nf = sp.Max(N, S("N_friction_min"))
    B, St, nc, nb, nv = S("BORE"), S("STROKE"), S("NUM_CYL"), S("NUM_BEARINGS"), S("NUM_VALVES")
    bulk = visc_factor(T("sump"), S("n_bulk"))
    o = add_friction_constants(g, fr.ORIGINAL, "thesis Table 4.1, original (the bulk-oil model's)")
    defaults = inspect.signature(fr.auxiliary_pnh_fmep).parameters  # Eq. 3.30's coefficients, written there once
    aux = [P(f"{k}_auxiliary", defaults[k].default, unit, f"PNH auxiliary FMEP coefficient {k} of Eq. 3.30",
             "thesis Eq. 3.30 (PNH)") for k, unit in (("a", "kPa"), ("b", "kPa min/rev"), ("c", "kPa (min/rev)^2"))]
    to_oil = S("frac_friction_to_oil")
    liner = {L.nodes["liner_mid"]: (1 - to_oil) * sp.Rational(3, 5), L.nodes["liner_top"]: (1 - to_oil) / 5,
             L.nodes["liner_bottom"]: (1 - to_oil) / 5, "piston_splash": to_oil}
    bearings = {"bearings": to_oil, L.nodes["bearing_shell"]: (1 - to_oil) / 2, L.nodes["journal"]: (1 - to_oil) / 2}
    head = {"valvetrain": to_oil, L.nodes["cam_carrier"]: 1 - to_oil}
    terms = [
        ("crank_seals", "crankshaft", call("crankshaft_seal_fmep", S("BRG_DIA"), B, St, nc, o["C_cs"]),
         {L.nodes["crankcase_lower"]: 1}),
        ("main_bearings", "crankshaft", call("crankshaft_main_bearing_fmep", Nf, S("BRG_DIA"), S("BRG_LEN"), nb, B,
                                             St, nc, o["C_cb"]), bearings),
        ("turbulent_dissipation", "crankshaft", call("crankshaft_turbulent_dissipation_fmep", Nf, S("BRG_DIA"), nb, nc,
                                                     o["C_td"]), bearings),
        ("piston_skirt", "reciprocating", call("piston_skirt_fmep", Nf, B, St, o["C_ps"]), liner),
        ("piston_rings", "reciprocating", call("piston_ring_fmep", Nf, B, o["C_pr"], 1000), liner),
        ("big_ends", "reciprocating", call("big_end_bearing_fmep", Nf, S("CRANKPIN_DIA"), S("CRANKPIN_LEN"), nc, B,
                                           St, nc, o["C_be"]), bearings),
        ("cam_seals", "valvetrain", call("camshaft_seal_fmep", o["C_vs"]), head),
        ("cam_bearings", "valvetrain", call("cam_bearing_fmep", Nf, S("N_cam_bearings"), B, St, nc, o["C_vb"]), head),
        ("flat_follower", "valvetrain", call("flat_follower_fmep", Nf, nv, St, nc, o["C_ff"], 1000), head),
        ("oscillating_hydrodynamic", "valvetrain", call("oscillating_hydrodynamic_fmep", Nf, S("MAX_VALVE_LIFT"), nv,
                                                        B, St, nc, o["C_oh"]), head),
        ("oscillating_mixed", "valvetrain", call("oscillating_mixed_fmep", Nf, S("MAX_VALVE_LIFT"), nv, St, nc,
                                                 o["C_om"], 1000), head),
        ("auxiliary", "auxiliary", call("auxiliary_pnh_fmep", Nf, *aux), {"coolant": sp.Rational(1, 3), "pump":
                                                                     sp.Rational(2, 3)}),
    ]
    for name, group, fmep, heat_to in terms:
        g.friction(name, fmep * bulk, group, heat_to, viscosity_node="sump", regime="bulk oil (Eq. 3.32)")


def cvh_engine(dims=None) -> EngineGraph:
    """The VIPER structure with the CVH-style circuit and bulk-oil friction (before it becomes engines/cvh.xlsx)."""
    from thermograph.engine.dimensions import VIPER_DIMENSIONS
    from thermograph.engine.progen import build_structure
    g = EngineGraph("VIPER structure, CVH oil circuit, bulk-oil friction")
    for name in ("N", "torque", "T_amb"):
        g.input(name)
    g.input("P_oil_heater", "W", "supplementary heat into the sump oil", 0.0)
    L = build_structure(g, dims or VIPER_DIMENSIONS)
    if "NUM_VALVES" not in g.parameters:
        g.parameter("NUM_VALVES", (S("NUM_IN_VALVE") + S("NUM_EX_VALVE")) * S("NUM_CYL"), "", "valves")
    add_oil(g)
    add_cvh_oil_circuit(g, L)
    add_cooling(g, L)
    add_bulk_friction(g, L)
    add_combustion(g, L)
    g.source("oil_heater", S("P_oil_heater"), "sump", "oil", "supplementary sump heater")
    g.metadata["operating"] = {"cycle": "anedc", "start": "cold", "ambient_degC": 25.0, "hot_start": "fixed:2000:30",
                               **RATED_RANGE}  # the same engine with the older oil circuit
    return g
