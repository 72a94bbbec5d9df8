"""The VIPER model hand-written in NumPy and ``math``: a reference for thermograph's compiler, in results and speed.

    python benchmarks/reference_numpy.py [anedc fixed:2000:30:1500]   # checks against thermograph, prints timings
    python benchmarks/reference_numpy.py --lambdified anedc           # the first (lambdified) reference instead
    python benchmarks/reference_numpy.py --tight anedc                # also both at rtol 1e-9: the solver's error

What an engineer writes by hand for speed, independently of ``thermograph.compile``:

- one dense product ``dT/dt = M z`` for everything linear (Eq. 3.1, 5.1): ``z`` holds
  the 30 state temperatures, the ambient, the temperatures the fixed links see at the
  oil streams and the film (the mean of inlet and outlet where Eq. 3.18 says so), and
  the values of the non-linear terms (jacket fluxes, the gas-side heat and each chamber
  and port element's temperature-dependent share of it, friction powers, cooler,
  radiator, the oil enthalpy flows into and out of the sump). ``M`` holds the fixed
  conductances (Eq. 3.3), the friction fractions and ``1/C``; it is
  built once from the resolved graph, and its extra rows give the 106 energy
  integrals of thermograph's audit when ``audit=True``;
- the non-linear terms as plain ``math`` on floats in one function: oil viscosity
  (Vogel, Eq. 4.12), the gallery pressure and the bearing, big-end, jet and head
  flows (Eq. 5.2-5.10), the oil streams in flow order (Eq. 3.17-3.20, closed forms),
  the bearing film by Newton's method with its analytic slope (Eq. 5.16-5.17), the
  big-end oil between the con-rod eyes and the crankpins, the
  effectiveness-NTU cooler (Eq. 5.15), the jet coefficient (Eq. 5.11-5.12), the
  coolant properties, Dittus-Boelter and Chen's nucleate boiling (Eq. 3.11-3.16),
  the PNH friction terms with their viscosity factors (Eq. 4.5-4.10, Table 4.1), the
  fuel/pumping loop (Eq. 3.35-3.37, 6.4-6.6; three Newton steps as the workbook says)
  and the gas-side heat (Eq. 3.4-3.10, Shayler et al.), shared by area x (T_g,a - T_element);
- parameter-only groups (bearing flow coefficients, FMEP coefficients, the gas
  temperature and its properties at the ambient) computed once, not per call.

Numbers come from the resolved graph of ``engines/viper.xlsx`` and the constant
tables of ``thermograph.physics`` (Table 4.1 coefficients, Table 4.4 ...); the
formulas are written here. The graph's expressions are fingerprinted: if the
workbook's equations change, the reference refuses to run instead of computing
another model. Only the 30 temperatures are states unless ``audit=True``; the fuel
flow enters only through the gas-side heat and PMEP not at all (it heats no node).
"""

from __future__ import annotations

import bisect
import hashlib
import inspect
import math
import os
import sys
import time
from pathlib import Path

import numpy as np
import sympy as sp
from scipy.integrate import BDF

from thermograph.errors import ThermographError
from thermograph.graph import parameters as parammod
from thermograph.physics import bearings, coolant, friction, gas_side, jets, pumping
from thermograph.physics.friction import constants as friction_constants

ROOT = Path(__file__).resolve().parents[1]
BAR = 1e5  # Pa


def _default(fn, name):
    """The default of argument ``name`` of a physics function (a correlation constant)."""
    return inspect.signature(fn).parameters[name].default


def _fingerprint(expr) -> str:
    return hashlib.sha1(str(expr).encode()).hexdigest()[:10]


#: The equations this file is written for: element -> fingerprint of its expression in engines/viper.xlsx.
EXPECTED = {
    "topology": "08ea70fc67", "signal:P_gallery": "43d42821f9",
    "signal:mu_oil_flow": "6c10ebb643", "signal:m_main_bearings": "9111044469",
    "signal:m_big_ends": "c51a650735", "signal:m_head": "d2ed7a939f",
    "signal:m_jets": "2d671dec1f", "signal:m_pump": "55b83d78c4",
    "signal:m_coolant_cooler_flow": "d07f778ed1",
    "signal:mu_oil_jets": "8b97d5c84d", "signal:v_jet": "af6235020b",
    "signal:Re_jet": "84dfc439a5", "signal:h_jet": "f5fed8a98f",
    "signal:rho_coolant_T": "42a8cb0a2b", "signal:mu_coolant": "afa4f6a3e9",
    "signal:k_coolant": "945edd9256", "signal:cp_coolant_T": "4de49989ca",
    "signal:Re_coolant": "3595f3f714", "signal:h_coolant_conv": "a3449b2715",
    "signal:BMEP_demand": "2af47e0257", "signal:FMEP_engine": "6bea9a54d8",
    "signal:m_fuel_0": "7ef147d367", "signal:m_fuel_1": "57c4e9a5a4",
    "signal:m_fuel_2": "ff622277dd", "signal:m_fuel_3": "ce62d7e5b3",
    "signal:m_fuel": "c3fd95a2e5", "signal:PMEP_Pa": "c44943d422",
    "signal:BMEP": "67945d541e", "signal:torque_brake": "29d149e4bd", "signal:m_exhaust": "83640e1857",
    "signal:m_air": "4a7022a78c", "signal:T_gas_effective": "59e77a1a1a",
    "signal:Re_gas": "dcb3ddc647", "signal:Q_gas_cylinder": "a9b0e09dc1",
    "signal:Q_gas_port": "660d26e0a5", "signal:brake_power": "9be1df2da6",
    "signal:gas_cylinder_area_potential": "52c121d175", "signal:gas_exhaust_port_area_potential": "880c17b2f7",
    "signal:exhaust_power": "76d89d466b", "signal:fuel": "b6fc37c675",
    "signal:fuel_power": "91c9157db2", "signal:pumping_power": "f317ddf238",
    "signal:PMEP": "63c02f5579", "signal:T_exhaust": "4349838a39",
    "flow:suction": "73ff973cf2", "flow:to_cooler": "3c327566b3",
    "flow:to_front_gallery": "e515e8a9df", "flow:to_main_gallery": "6120b78657",
    "flow:main_bearing_feed": "f9dfe92622", "flow:crank_drillings": "1c3f074c04",
    "flow:main_bearing_drain": "65a96fb228", "flow:big_end_drain": "82e004dc93",
    "flow:jet_feed": "d185e1a9cd", "flow:jet_drain": "3b9a391875",
    "flow:mist_return": "09e0cb9788", "flow:head_feed": "13cc2542ba",
    "flow:to_valvetrain": "bd5db49411", "flow:head_drain": "4d5440e36b",
    "source:gas_cylinder": "1fed2aea8c", "source:gas_exhaust_port": "02e820610c",
    "source:oil_heater": "9173942e27", "friction:crank_seals": "6acd97f841",
    "friction:main_bearings": "4bf9c67e02", "friction:turbulent_dissipation": "093dcd3462",
    "friction:piston_skirt": "9644c4e9fc", "friction:piston_rings": "83322e49cb",
    "friction:big_ends": "a8ba307186", "friction:cam_seals": "448db0d0ad",
    "friction:cam_bearings": "fe921af129", "friction:flat_follower": "62f0456a0a",
    "friction:oscillating_hydrodynamic": "d076902996", "friction:oscillating_mixed": "ca70ab5061",
    "friction:coolant_pump": "5f666fbf2e", "friction:oil_pump": "e7bfc3ff1a",
    "friction:fuel_pump": "d54103b312", "link:oil_cooler": "e2ceb8979f",
    "link:jet_cooling_piston_crown": "283e201532", "link:jacket_liner_top": "617b2b2d82",
    "link:jacket_liner_mid": "7bc38f4727", "link:jacket_liner_bottom": "1f9f2290b7",
    "link:jacket_jacket_wall": "fd97805dcd", "link:jacket_block_deck": "1a5e98ca43",
    "link:jacket_head_deck": "a156b09ed1", "link:jacket_head_intake": "bb505ee360",
    "link:jacket_head_exhaust": "863659d82d", "link:radiator": "e890e1429c",
    "displacement": "4691dbd10b",
}


class Reference:
    """The hand-written VIPER right-hand side (states only, or with the energy integrals).

    Parameters
    ----------
    graph
        The engine graph of ``engines/viper.xlsx`` (structure and equations checked).
    audit
        Append the 106 energy integrals of thermograph's audit [W] to the derivatives.
    """

    def __init__(self, graph, audit: bool = False):
        self.g = g = graph
        self.audit = audit
        _check_structure(g)
        self.p = p = parammod.resolve(g.parameters)
        self.psub = {sp.Symbol(k, real=True): sp.Float(v) for k, v in p.items()}
        self.states = [n.name for n in g.state_nodes()]
        self.inputs = list(g.inputs)
        self.n = len(self.states)
        self.C = np.array([self.num(n.capacity) for n in g.state_nodes()])
        self._linear_map()
        self.rhs = self._build()

    def num(self, expr) -> float:
        """Value of a parameter expression of the graph [SI]."""
        e = sp.sympify(expr).xreplace(self.psub)
        if e.free_symbols:
            raise ThermographError(f"{expr} is not a parameter expression")
        return float(e)

    # ------------------------------------------------------------------ the linear map M z
    def _linear_map(self):
        g, n = self.g, self.n
        si = {s: i for i, s in enumerate(self.states)}
        # z = [states, T_amb, temperatures the fixed links see at streams/film, values of the non-linear terms]
        seen = ["T_amb", "seen:front_gallery", "seen:main_gallery", "seen:head_gallery", "T:valvetrain",
                "T:crankcase_mist", "T:bearing_film", "T:big_end_oil"]
        self.frictions_heating = [fr.name for fr in g.frictions.values() if fr.heat_to]
        terms = (["Q:jet_cooling_piston_crown"] + [f"Q:jacket_{w}" for w in _WALLS]
                 + ["Q:radiator", "Q:oil_cooler", "Q:gas_cylinder", "Q:gas_exhaust_port", "Q:oil_heater"]
                 + [f"Q:{src}>{k}" for src in _GAS for k in g.sources[src].to]
                 + [f"P:{k}" for k in self.frictions_heating] + ["H:suction", "H:mist_return", "H:head_drain"])
        names = list(self.states) + seen + terms
        col = {k: i for i, k in enumerate(names)}
        self.z_names = names

        def see(node):
            kind = g.nodes[node].kind
            if kind in ("solid", "fluid"):
                return col[node]
            if kind == "boundary":
                return col["T_amb"]
            return col[("seen:" if g.nodes[node].film_temperature == "mean" and kind == "stream" else "T:") + node]

        rows = np.zeros((n, len(names)))     # heat into each state node [W]
        quad, qnames = [], []                 # energy integrals in thermograph's order (links, sources, frictions)

        def put(node, vec, sign):
            if node in si:
                rows[si[node]] += sign * vec

        for lk in g.links.values():
            vec = np.zeros(len(names))
            G = self._fixed_conductance(lk)
            if G is None:
                vec[col[f"Q:{lk.name}"]] = 1.0
            else:
                vec[see(lk.a)] += G
                vec[see(lk.b)] -= G
            put(lk.a, vec, -1.0)
            put(lk.b, vec, +1.0)
            quad.append(vec)
            qnames.append(lk.name)
        for f in g.flows.values():
            if f.a in si or f.b in si:
                vec = np.zeros(len(names))
                vec[col[f"H:{f.name}"]] = 1.0
                put(f.a, vec, -1.0)
                put(f.b, vec, +1.0)
        for s in g.sources.values():
            vec = np.zeros(len(names))
            vec[col[f"Q:{s.name}"]] = 1.0
            if s.name in _GAS:  # shares that depend on the temperatures: one column per element
                rest = vec.copy()
                for node in s.to:
                    share = np.zeros(len(names))
                    share[col[f"Q:{s.name}>{node}"]] = 1.0
                    put(node, share, 1.0)
                    rest -= share
                quad += [vec, rest]   # the source's power, and what its shares leave outside (rounding: ~0)
                qnames += [s.name, f"{s.name}@boundary"]
                continue
            for node, frac in s.to.items():
                put(node, vec, self.num(frac))
            quad.append(vec)
            qnames.append(s.name)
            # as thermograph: unless the fractions inside add up to 1 as written, the rest has its own integral
            inside_sym = sp.Add(*[fr for nd, fr in s.to.items() if g.nodes[nd].kind != "boundary"])
            if inside_sym != 1:
                quad.append(self.num(sp.simplify(1 - inside_sym)) * vec)   # area fractions: exactly 0
                qnames.append(f"{s.name}@boundary")
        for fr in g.frictions.values():
            if not fr.heat_to:
                continue
            vec = np.zeros(len(names))
            vec[col[f"P:{fr.name}"]] = 1.0
            inside = 0.0
            for node, frac in fr.heat_to.items():
                put(node, vec, self.num(frac))
                inside += self.num(frac) if g.nodes[node].kind != "boundary" else 0.0
            quad.append(inside * vec)
            qnames.append(fr.name)
        self.quadrature_names = qnames
        # every temperature enters as a difference (links), so the temperature columns of each row add up to
        # zero: z carries temperatures relative to the ambient, which makes a uniform state exactly at rest
        self.n_temperatures = n + len(seen)
        allq = np.array(quad)
        for A in (rows, allq):
            scale = np.abs(A[:, : self.n_temperatures]).sum(axis=1) + 1e-300
            if np.any(np.abs(A[:, : self.n_temperatures].sum(axis=1)) > 1e-12 * scale):
                raise ThermographError("a temperature enters the reference's linear map other than as a difference")
        M = rows / self.C[:, None]
        self.M = np.vstack([M, allq]) if self.audit else M
        self.M = np.ascontiguousarray(self.M)
        self.nz = len(names)

    def _fixed_conductance(self, lk):
        """Constant conductance of a link [W/K] (Eq. 3.3), or None for a link with a variable heat flow."""
        P = lk.params
        if lk.kind == "conduction":
            dxa, dxb = P.get("dx_a", P["dx"] / 2), P.get("dx_b", P["dx"] / 2)
            G = P["area"] / (dxa / P["k_a"] + dxb / P["k_b"])
        elif lk.kind == "convection":
            G = P["h"] * P["area"]
        elif lk.kind == "resistance":
            G = 1 / P["R"]
        else:
            return None
        G = sp.sympify(G).xreplace(self.psub)
        return None if G.free_symbols else float(G)

    # ------------------------------------------------------------------ the non-linear terms, by hand
    def _build(self):
        """The right-hand side ``rhs(t, x, u)`` as a closure over the model's constants."""
        g, p, num = self.g, self.p, self.num
        si = {s: i for i, s in enumerate(self.states)}
        n, nz, M = self.n, self.nz, self.M
        i_sump, i_cool, i_cu, i_gr, i_cc = si["sump"], si["coolant"], si["crankcase_upper"], si["gallery_rail"], \
            si["cam_carrier"]
        i_shell, i_jour, i_pc, i_lm, i_hi, i_he = si["bearing_shell"], si["journal"], si["piston_crown"], \
            si["liner_mid"], si["head_intake"], si["head_exhaust"]
        links = g.links
        # --- oil (Table 4.4 Vogel constants of the workbook) and the oil circuit
        A_v, B_v, C_v = p["oil_A"], p["oil_B"], p["oil_C"]
        # the friction factors (mu/mu_ref)^n = exp(n B (1/(T - C) - inv0)): the workbook's oil against the calibration
        # oil at 90 degC (mu_ref_friction); with the calibration oil in the workbook inv0 = 1/(T_ref - C)
        inv0 = math.log(p["mu_ref_friction"] / A_v) / B_v
        cp_o, rho_o, k_o = p["cp_oil"], p["rho_oil"], p["k_oil"]
        m_min = p["m_oil_min"]
        P_rel, N_rel, P_amb = p["P_gallery_relief"], p["N_relief"], p["P_amb"]
        # main bearings, Martin (Eq. 5.2-5.5, Table 5.1 groove, eccentricity and attitude angle)
        D, L, Cl = p["BRG_DIA"], p["BRG_LEN"], p["clearance_main"]
        a_g = _default(bearings.main_bearing_flow, "a")
        eps = _default(bearings.main_bearing_flow, "eps")
        att = _default(bearings.main_bearing_flow, "attitude_angle")
        ph1, ph2 = -math.pi / 2 - att, math.pi / 2 - att

        def F(ph):  # antiderivative of (1 + eps cos phi)^3
            s = math.sin(ph)
            return ph + 3 * eps * s + eps ** 2 * (1.5 * ph + 0.75 * math.sin(2 * ph)) + eps ** 3 * (s - s ** 3 / 3)

        f1 = (1 + eps * math.cos(ph1)) ** 3 + (1 + eps * math.cos(ph2)) ** 3
        f2 = F(ph2) - F(ph1)
        nb, ncyl = p["NUM_BEARINGS"], p["NUM_CYL"]
        k_mb_N = nb * rho_o * math.pi / 60 * D * eps * Cl * L * (1 - 0.22 * (L / D) ** 1.9 * eps ** 0.02)
        k_mb_P = nb * rho_o * ((1.23 - 0.25 * a_g / L) / (6 * (L / a_g - 1) ** (1 / 3)) * f1
                               + (D / L) / (6 * (1 - a_g / L)) * f2) * Cl ** 3
        # big ends, Mian (Eq. 5.6); head feed scaled with the square root of the gallery pressure
        Dbe, Lbe, Cbe = p["CRANKPIN_DIA"], p["CRANKPIN_LEN"], p["clearance_big_end"]
        k_be = ncyl * rho_o * 0.675 * Cbe ** 3 * (Dbe / Lbe + 0.4) ** 1.75
        k_head = p["Q_head_ref"] * rho_o
        # piston jets (Eq. 5.7-5.12, Table 5.2-5.4)
        n_jets, d_j, l_j = p["NUM_JETS"], p["d_jet"], p["l_jet"]
        P_open, P_width = _default(jets.jet_opening_factor, "P_open"), _default(jets.jet_opening_factor, "width")
        lod = l_j / d_j
        inv_cdu = 1 / (0.827 - 0.0085 * lod)
        A_o = math.pi * d_j ** 2 / 4
        ew, ex, ey, ez = (_default(jets.h_easter, k) for k in "WXYZ")
        k_h_jet = k_o / d_j * ew * (p["JET_Z"] / d_j) ** ex
        A_jet = num(links["jet_cooling_piston_crown"].params["area"])
        # the oil streams' fixed conductances (gallery walls: Nusselt number of the workbook)
        G_fg = self._fixed_conductance(links["front_gallery_wall"])
        G_mg = self._fixed_conductance(links["main_gallery_wall"])
        G_hg = self._fixed_conductance(links["head_gallery_wall"])
        G_vt = self._fixed_conductance(links["valvetrain_oil_cam_carrier"])
        mist = [(self._fixed_conductance(lk), si[lk.a]) for lk in links.values() if lk.b == "crankcase_mist"]
        G_mist = sum(G for G, _ in mist)
        G_film = self._fixed_conductance(links["film_to_shell"])
        G_film2 = self._fixed_conductance(links["film_to_journal"])
        G_be_rod = self._fixed_conductance(links["con_rods_to_big_end_film"])
        G_be_pin = self._fixed_conductance(links["crankpins_to_big_end_film"])
        i_rod, i_crank = si["con_rods"], si["crankshaft"]
        eps_oc = num(links["oil_cooler"].params["effectiveness"])
        # coolant side: the pump's flow, proportional to speed (m_coolant_cooler at N_coolant_ref)
        N_cref = p["N_coolant_ref"]
        k_cool_oc = p["m_coolant_cooler"] / N_cref * p["cp_coolant"]
        # --- coolant: properties (coolant module fits), forced convection, Chen boiling, radiator
        rho_c, k_c, cp_c, mu_c = coolant._RHO, coolant._K, coolant._CP, coolant._MU_VTF
        T_zero = coolant.T_ZERO_C
        D_h, v_ref, h_min = p["D_COOL_HYD"], p["v_coolant_ref"], p["h_coolant_min"]
        T_sat, sigma, h_fg, rho_v = p["T_sat_coolant"], p["sigma_coolant"], p["h_fg_coolant"], p["rho_v_coolant"]
        fz_const = 0.00122 / (sigma ** 0.5 * h_fg ** 0.24 * rho_v ** 0.24)
        walls = [(p[f"A_coolant_{w}"], si[w]) for w in _WALLS]
        UA, T_th, dT_th = p["UA_radiator"], p["T_thermostat"], p["dT_thermostat"]
        # --- friction: PNH terms (Table 4.1 revised coefficients of thermograph.physics.friction)
        R = friction.REVISED
        B, S, Vd = p["BORE"], p["STROKE"], p["V_SWEPT"]
        Nmin = p["N_friction_min"]
        N0 = _default(friction.piston_ring_fmep, "N_0")
        bss = B ** 2 * S * ncyl
        f_cs = R["C_cs"] * D / bss
        f_mb = R["C_cb"] * D ** 3 * L * nb / bss                       # x Nf x viscosity factor (film)
        f_td = R["C_td"] * D ** 2 * nb / ncyl                          # x Nf^2
        f_ps = R["C_ps"] * 2 * S / 60 / B                              # x Nf x factor^(1/2) (liner_mid)
        f_pr = R["C_pr"] / B ** 2                                      # x (1 + N0/Nf) x factor^(1/2)
        f_be = R["C_be"] * Dbe ** 3 * Lbe * ncyl / bss                 # x Nf x factor (film)
        f_vs = R["C_vs"]
        f_cb = R["C_vb"] * p["N_cam_bearings"] / bss                   # x Nf x factor (head)
        nv, Lv = p["NUM_VALVES"], p["MAX_VALVE_LIFT"]
        f_ff = R["C_ff"] * nv / (S * ncyl)                             # x (1 + N0/Nf)
        mm = friction_constants._MM  # C_oh is in PNH's mm units
        f_oh = R["C_oh"] * (Lv * mm) ** 1.5 * nv / (B * mm * S * mm * ncyl)   # x sqrt(Nf) x factor (head)
        f_om = R["C_om"] * Lv * nv / (S * ncyl)                        # x (1 + N0/Nf)
        pumps = [[_default(fn, k) for k in ("alpha", "beta", "gamma")]
                 for fn in (friction.coolant_pump_fmep, friction.oil_pump_fmep, friction.fuel_pump_fmep)]
        (a_cp, b_cp, g_cp), (a_op, b_op, g_op), (a_fp, b_fp, g_fp) = pumps
        frac_vt = num(g.frictions["cam_bearings"].heat_to["valvetrain"])
        # --- fuel and pumping (Eq. 3.35-3.37, 6.4-6.6) and the gas side (Eq. 3.4-3.10)
        eta_c, eta_gi, Q_LHV, phi = p["eta_c"], p["eta_gi"], p["Q_LHV"], p["phi"]
        eta_v = _default(pumping.fuel_newton_step, "eta_v")
        afr = _default(pumping.fuel_newton_step, "AFR_s") / phi
        R_air = _default(pumping.intake_manifold_pressure, "R")
        ea, eb, ec = pumping.EQ_6_5
        n_fuel_steps = sum(1 for k in g.signals if k.startswith("m_fuel_")) - 1
        # gas-side shares: area x (T_g,a - T_element) over their sum (engine.viper._shares_by_potential)
        gas_areas = [[(p[f"{pre}{k}"], si[k]) for k in g.sources[src].to]
                     for src, pre in zip(_GAS, ("A_gas_", "A_exhport_"))]
        A_cyl, A_port = (sum(a for a, _ in areas) for areas in gas_areas)
        C1, C2, m_gas_min = p["C1_qc1c2"], p["C2_qc1c2"], p["m_gas_min"]
        srf = 1.0 + 0.0002 * p["spark_retard"] ** 2
        tga = [_default(gas_side.effective_gas_temperature, k) for k in ("a", "b", "c", "d", "slope")]
        mu0, Tg0, S_mu = (_default(gas_side.gas_viscosity, k) for k in ("mu0", "T0", "S"))
        k0, S_k = _default(gas_side.gas_conductivity, "k0"), _default(gas_side.gas_conductivity, "S")
        gas_cache = {}

        def gas_at(T_amb):
            """Effective gas temperature (Eq. 3.7) and its gas-side factors, once per ambient temperature."""
            a, b, c, d, slope = tga
            T_ga = 1.0 / (a - b * phi + c * phi ** 2 - d * phi ** 3) + slope * (T_amb - 300.0)
            mu_g = mu0 * (T_ga / Tg0) ** 1.5 * (Tg0 + S_mu) / (T_ga + S_mu)
            k_g = k0 * (T_ga / Tg0) ** 1.5 * (Tg0 + S_k) / (T_ga + S_k)
            out = (T_ga, 4.0 / (math.pi * B * mu_g), C1 * A_cyl * k_g / B * srf, C1 * C2 * A_port * k_g / B * srf)
            if len(gas_cache) > 64:  # an ambient that varies along the schedule: keep the cache small
                gas_cache.clear()
            gas_cache[T_amb] = out
            return out

        z = np.empty(nz)
        z_T = z[:n]
        exp, sqrt, tanh, log10, atan = math.exp, math.sqrt, math.tanh, math.log10, math.atan

        def rhs(t, x, u):
            """dT/dt [K/s] (and the energy integrals' powers [W] with audit) at one state.

            ``x``: the 30 temperatures [K]; ``u``: N [rev/min], torque [N m], T_amb [K],
            P_oil_heater [W] (a list, or an array).
            """
            x = np.asarray(x, dtype=float)
            T = x.tolist()
            N, torque, T_amb, P_heater = u if type(u) is list else np.asarray(u, dtype=float).tolist()
            Nf = N if N > Nmin else Nmin
            T_sump, T_cool = T[i_sump], T[i_cool]
            # oil flows (Sec. 5.4-5.8): gallery pressure, viscosity of the sump oil
            P_gal = P_rel * (N / N_rel if N < N_rel else 1.0)
            mu = A_v * exp(B_v / (T_sump - C_v))
            m_mb = k_mb_N * N + k_mb_P * P_gal / mu + m_min
            m_be = k_be * P_gal / mu + m_min
            m_hd = k_head * sqrt(P_gal / P_rel) + m_min
            if P_gal > 0.0:
                Re_h = d_j * rho_o / mu * sqrt(2.0 * P_gal / rho_o)
                C_d = 1.0 / (inv_cdu + 20.0 / Re_h * (1.0 + 2.25 * lod)
                             - 0.005 * lod / (1.0 + 7.5 * log10(0.00015 * Re_h) ** 2))
                m_jt = (n_jets * rho_o * 0.5 * (1.0 + tanh((P_amb + P_gal - P_open) / P_width))
                        * C_d * A_o * sqrt(2.0 * P_gal / rho_o) + m_min)
            else:  # engine stopped: no pressure, no jet flow (C_d -> 0 as Re_h -> 0)
                m_jt = m_min
            m_pump = m_be + m_hd + m_jt + m_mb
            # friction (Eq. 4.5-4.10): viscosity factors exp(n B (1/(T-C) - inv0)) at the local temperatures
            Pfac = 1000.0 * Vd * N / 120.0              # W per kPa of FMEP
            bn = 1.0 + N0 / Nf
            vf_lm = exp(0.5 * B_v * (1.0 / (T[i_lm] - C_v) - inv0))
            vf_hd = exp(B_v * (1.0 / (0.5 * T[i_he] + 0.5 * T[i_hi] - C_v) - inv0))
            e_s = B_v * (1.0 / (T_sump - C_v) - inv0)
            P_cs = f_cs * Pfac
            fm_liner = (f_ps * Nf + f_pr * bn) * vf_lm     # skirt + rings
            fm_cam = [f_vs, f_cb * Nf * vf_hd, f_ff * bn, f_oh * sqrt(Nf) * vf_hd, f_om * bn]
            fm_cp = a_cp + b_cp * Nf + g_cp * Nf * Nf
            fm_op = a_op + (b_op * Nf + g_op * Nf * Nf) * exp(0.6 * e_s)
            fm_fp = a_fp + (b_fp * Nf + g_fp * Nf * Nf) * exp(0.5 * e_s)
            fm_td = f_td * Nf * Nf
            # the oil streams in flow order (Eq. 3.17-3.19): pump, filter/cooler, front and main gallery
            Cp_pump = m_pump * cp_o
            T_pump = T_sump + fm_op * Pfac / Cp_pump
            C_cool_oc = k_cool_oc * N
            Q_oc = eps_oc * (Cp_pump if Cp_pump < C_cool_oc else C_cool_oc) * (T_pump - T_cool)   # Eq. 5.15
            T_fc = T_pump - Q_oc / Cp_pump
            T_fg = (Cp_pump * T_fc + G_fg * (T[i_cu] - 0.5 * T_fc)) / (Cp_pump + 0.5 * G_fg)
            T_mg = (Cp_pump * T_fg + G_mg * (T[i_gr] - 0.5 * T_fg)) / (Cp_pump + 0.5 * G_mg)
            # bearing film (Eq. 5.16-5.17): main-bearing friction heat at its own temperature, Newton's method
            C_f = (m_be + m_mb) * cp_o
            G_sum = G_film + G_film2
            q_ext = C_f * T_mg + G_film * T[i_shell] + G_film2 * T[i_jour] + fm_td * Pfac
            k_f = f_mb * Nf * Pfac
            T_f = T_mg
            for _ in range(50):
                c = 1.0 / (T_f - C_v)
                P_mb = k_f * exp(B_v * (c - inv0))
                r = q_ext - (C_f + G_sum) * T_f + P_mb
                dr = -(C_f + G_sum) - P_mb * B_v * c * c
                step = r / dr
                step = 50.0 if step > 50.0 else -50.0 if step < -50.0 else step
                T_f -= step
                if abs(step) < 1e-9:
                    break
            else:
                raise ThermographError(f"the bearing film balance did not converge at t = {t:.3f} s")
            vf_f = exp(B_v * (1.0 / (T_f - C_v) - inv0))
            P_mb = k_f * vf_f
            P_be = f_be * Nf * vf_f * Pfac
            C_be = m_be * cp_o
            T_beo = (C_be * T_f + G_be_rod * T[i_rod] + G_be_pin * T[i_crank] + P_be) / (C_be + G_be_rod + G_be_pin)
            # jets: Easter's coefficient (Eq. 5.11) at the main-gallery oil viscosity
            mu_j = A_v * exp(B_v / (T_mg - C_v))
            Re_j = rho_o * (m_jt / (n_jets * rho_o) / A_o) * d_j / mu_j
            G_j = k_h_jet * Re_j ** ey * (cp_o * mu_j / k_o) ** ez * A_jet
            Cj = m_jt * cp_o
            T_j = (Cj * T_mg + G_j * (T[i_pc] - 0.5 * T_mg)) / (Cj + 0.5 * G_j)
            q_jet = G_j * (T[i_pc] - 0.5 * (T_mg + T_j))
            # crankcase mist: the drains mixed with the walls' convection (outlet temperature)
            sGT = 0.0
            for G, i in mist:
                sGT += G * T[i]
            m_mist = m_be + m_jt + m_mb
            T_cm = (cp_o * (m_be * T_beo + m_mb * T_f + m_jt * T_j) + sGT) / (m_mist * cp_o + G_mist)
            # head gallery and valvetrain (its share of the valvetrain friction)
            Ch = m_hd * cp_o
            T_hg = (Ch * T_mg + G_hg * (T[i_cc] - 0.5 * T_mg)) / (Ch + 0.5 * G_hg)
            P_cam = [f * Pfac for f in fm_cam]
            T_vt = (Ch * T_hg + G_vt * T[i_cc] + frac_vt * sum(P_cam)) / (Ch + G_vt)
            # coolant side: properties at T_coolant, Dittus-Boelter with a floor, Chen's boiling above saturation
            tc = T_cool - T_zero
            rho_l = rho_c[0] + rho_c[1] * tc + rho_c[2] * tc ** 2
            k_l = k_c[0] + k_c[1] * tc + k_c[2] * tc ** 2
            cp_l = cp_c[0] + cp_c[1] * tc + cp_c[2] * tc ** 2
            mu_l = exp(mu_c[0] + mu_c[1] / (T_cool - mu_c[2]))
            Re_c = D_h * N * rho_l * v_ref / (N_cref * mu_l)
            h_db = 0.023 * Re_c ** 0.8 * (cp_l * mu_l / k_l) ** 0.4 * k_l / D_h
            h_c = h_db if h_db > h_min else h_min
            jackets = []
            K_nb = None
            for A, i in walls:
                Tw = T[i]
                q = h_c * (Tw - T_cool)
                dT = Tw - T_sat
                if dT > 0.0:
                    if K_nb is None:
                        K_nb = (fz_const * k_l ** 0.79 * cp_l ** 0.45 * rho_l ** 0.49 / mu_l ** 0.29
                                * (0.9622 - 0.5822 * atan(Re_c / 6.18e4)))
                        c_dp = h_fg / (T_sat * (1.0 / rho_v - 1.0 / rho_l))
                    q += K_nb * dT ** 0.24 * (c_dp * dT) ** 0.75 * dT
                jackets.append(A * q)
            op = (T_cool - T_th) / dT_th
            Q_rad = UA * (T_cool - T_amb) * (0.0 if op < 0.0 else 1.0 if op > 1.0 else op)
            # fuel/pumping loop: fixed Newton steps on m_f = k (BMEP + FMEP + PMEP(m_f)) (Eq. 3.37, 6.4-6.6)
            FMEP = (f_cs + fm_liner + f_mb * Nf * vf_f + fm_td + f_be * Nf * vf_f + sum(fm_cam) + fm_cp + fm_op
                    + fm_fp)
            base = 4.0 * math.pi * (torque if torque > 0.0 else 0.0) / Vd + 1000.0 * FMEP
            kf = Vd * Nf / 120.0 / (Q_LHV * eta_c * eta_gi)
            vol = Vd * Nf / 120.0 * eta_v
            m_f = kf * (base + 0.2 * BAR)
            for _ in range(n_fuel_steps):
                m_a = m_f * afr
                P_man = m_a / vol * R_air * T_amb
                m_ex = m_a + m_f
                P_ex = (ea * m_ex * m_ex + eb * m_ex + ec) * BAR
                pmep = (0.3 * (P_ex - P_man) / BAR + 0.03 * P_amb / P_man + 0.2) * BAR
                dP_man = P_man / m_f
                slope = (0.3 * ((2.0 * ea * m_ex + eb) * BAR * (m_ex / m_f) - dP_man)
                         - 0.03 * P_amb * BAR / P_man ** 2 * dP_man)
                m_f = m_f - (m_f - kf * (base + pmep)) / (1.0 - kf * slope)
            # overrun: fuel falls with a negative demand at the zero-load throttle, cut off below the motoring MEP
            m_f += kf * 4.0 * math.pi * (torque if torque < 0.0 else 0.0) / Vd
            m_fuel = N * (m_f if m_f > 0.0 else 0.0) / Nf
            # gas-side heat (Eq. 3.5-3.6), driven by T_ga - T_coolant
            T_ga, k_Re, k_cyl, k_port = gas_cache.get(T_amb) or gas_at(T_amb)
            m_g = m_fuel * (afr + 1.0) / ncyl
            Re_g = k_Re * (m_g if m_g > m_gas_min else m_gas_min)
            # none with the engine stopped; below the floor flow (fuel cut off) in proportion to the burning gas
            drive = (T_ga - T_cool) * Re_g ** 0.7 * N / Nf * (m_g / m_gas_min if m_g < m_gas_min else 1.0)
            Q_cyl, Q_port = k_cyl * drive, k_port * drive
            shares = []
            for Q_src, areas in zip((Q_cyl, Q_port), gas_areas):
                w = [a * (T_ga - T[i]) for a, i in areas]
                f = Q_src / sum(w)
                shares += [f * wi for wi in w]
            # everything linear: one product (columns in the order of z_names, temperatures relative to T_amb)
            np.subtract(x, T_amb, out=z_T)
            z[n:] = [0.0, 0.5 * (T_fc + T_fg) - T_amb, 0.5 * (T_fg + T_mg) - T_amb, 0.5 * (T_mg + T_hg) - T_amb,
                     T_vt - T_amb, T_cm - T_amb, T_f - T_amb, T_beo - T_amb, q_jet, *jackets, Q_rad, Q_oc,
                     Q_cyl, Q_port, P_heater, *shares,
                     P_cs, P_mb, fm_td * Pfac, f_ps * Nf * vf_lm * Pfac, f_pr * bn * vf_lm * Pfac, P_be, *P_cam,
                     fm_cp * Pfac, fm_op * Pfac,
                     Cp_pump * T_sump, m_mist * cp_o * T_cm, Ch * T_vt]
            return M @ z

        return rhs


_GAS = ("gas_cylinder", "gas_exhaust_port")

_WALLS = ["liner_top", "liner_mid", "liner_bottom", "jacket_wall", "block_deck", "head_deck", "head_intake",
          "head_exhaust"]


_FRICTIONS_HEATING = ["crank_seals", "main_bearings", "turbulent_dissipation", "piston_skirt", "piston_rings",
                      "big_ends", "cam_seals", "cam_bearings", "flat_follower", "oscillating_hydrodynamic",
                      "oscillating_mixed", "coolant_pump", "oil_pump"]


def _elements(g) -> dict[str, str]:
    """Fingerprints of the graph's equations: topology, signals, flows, sources, friction terms, variable links."""
    out = {"topology": _fingerprint(sorted((n.name, n.kind, n.film_temperature) for n in g.nodes.values())
                                    + sorted((lk.name, lk.kind, lk.a, lk.b) for lk in g.links.values()))}
    for k, (e, _) in g.signals.items():
        out[f"signal:{k}"] = _fingerprint(e)
    for f in g.flows.values():
        out[f"flow:{f.name}"] = _fingerprint((f.a, f.b, f.mdot))
    for s in g.sources.values():
        out[f"source:{s.name}"] = _fingerprint((s.power, sorted(s.to.items())))
    for fr in g.frictions.values():
        out[f"friction:{fr.name}"] = _fingerprint((fr.fmep, sorted(fr.heat_to.items())))
    for lk in g.links.values():
        if lk.kind in ("heat", "exchanger") or lk.name == "jet_cooling_piston_crown":
            out[f"link:{lk.name}"] = _fingerprint(sorted(lk.params.items()))
    out["displacement"] = _fingerprint(g.displacement)
    return out


def _check_structure(g):
    """Refuse a graph whose equations are not the VIPER equations written here."""
    have = _elements(g)
    changed = sorted(k for k in set(have) | set(EXPECTED) if have.get(k) != EXPECTED.get(k))
    if changed:
        raise ThermographError(f"the hand-written reference is the VIPER model of engines/viper.xlsx; this graph "
                               f"differs in {', '.join(changed[:8])}{' ...' if len(changed) > 8 else ''}: update "
                               f"the reference (and EXPECTED) by hand")
    if [fr.name for fr in g.frictions.values() if fr.heat_to] != _FRICTIONS_HEATING:
        raise ThermographError("the friction terms are not in the order the reference writes their powers")


# ---------------------------------------------------------------------- inputs, integration, the check
class Inputs:
    """The schedule's inputs at one time as a list of floats [input units].

    Linear interpolation by hand, as ``np.interp`` (held at the ends), one bisection
    per time grid shared by several inputs (speed and torque of a drive cycle); a
    step series (``"previous"``) holds the last sample; a function of time falls back
    to the schedule's own evaluation.
    """

    def __init__(self, schedule, names, nominal):
        from thermograph.simulate.inputs import Series
        self.schedule, self.names, self.nominal = schedule, list(names), np.asarray(nominal, dtype=float)
        self.const = [float(v) for v in self.nominal]
        self.grids = []        # (times, kind, [(input index, values)])
        self.fallback = False
        for i, name in enumerate(self.names):
            sig = schedule.signals.get(name, float(self.nominal[i]))
            if isinstance(sig, (int, float, np.floating)):
                self.const[i] = float(sig)
            elif isinstance(sig, Series):
                ts = sig.time.tolist()
                for grid in self.grids:
                    if grid[0] == ts and grid[1] == sig.kind:
                        grid[2].append((i, sig.values.tolist()))
                        break
                else:
                    self.grids.append((ts, sig.kind, [(i, sig.values.tolist())]))
            else:
                self.fallback = True

    def __call__(self, t):
        if self.fallback:
            return self.schedule.matrix(self.names, self.nominal, t).tolist()
        out = self.const.copy()
        for ts, kind, cols in self.grids:
            j = bisect.bisect_right(ts, t) - 1
            if j < 0:
                for i, vs in cols:
                    out[i] = vs[0]
            elif j >= len(ts) - 1 or kind == "previous":
                for i, vs in cols:
                    out[i] = vs[j]
            else:
                w = (t - ts[j]) / (ts[j + 1] - ts[j])
                for i, vs in cols:
                    out[i] = vs[j] + (vs[j + 1] - vs[j]) * w
        return out


def run(ref, schedule, t_end, x0, rtol=1e-6, atol=1e-6, t_eval=None, method="BDF"):
    """Integrate the reference with scipy's BDF from temperatures ``x0`` [K]; temperatures at ``t_eval`` [s].

    ``method="ROS34PW2"``: thermograph's own stepper instead (``thermograph.simulate.rosenbrock``,
    the same knots of the inputs and the same tolerances as thermograph's default run), for a
    like-for-like comparison with thermograph's default.

    As thermograph's ``simulate``: one BDF segment between the schedule's breakpoints,
    the energy integrals (with ``ref.audit``) with ``atol`` times 1e3 J. The Jacobian
    is forward differences over the temperature columns (step 1e-7 max(|T|, 1 K)),
    one evaluation per state; the energy integrals do not feed back (zero columns).
    Returns the temperatures (n, len(t_eval)) [K] and the solver's counts: ``nfev``
    (evaluations by BDF), ``njev`` (Jacobians), ``nfev_jacobian`` (evaluations inside
    them), ``steps``.
    """
    n = ref.n
    q = len(ref.quadrature_names) if ref.audit else 0
    inputs = Inputs(schedule, ref.inputs, [ref.g.inputs[i].nominal for i in ref.inputs])
    rhs = ref.rhs
    fun = lambda t, z: rhs(t, z[:n], inputs(t))  # noqa: E731
    stats = {"nfev": 0, "njev": 0, "nfev_jacobian": 0, "steps": 0}

    def jac(t, z):
        u = inputs(t)
        x = np.array(z[:n], dtype=float)
        f0 = rhs(t, x, u)
        J = np.zeros((n + q, n + q))
        for j in range(n):
            h = 1e-7 * max(abs(x[j]), 1.0)
            xj = x[j]
            x[j] = xj + h
            J[:, j] = (rhs(t, x, u) - f0) / h
            x[j] = xj
        stats["nfev_jacobian"] += n + 1
        return J

    t_eval = np.asarray(t_eval if t_eval is not None else [t_end], dtype=float)
    if method == "ROS34PW2":
        return _run_rosenbrock(fun, jac, schedule, ref, t_end, x0, n, q, rtol, atol, t_eval, stats)
    atol_vec = atol * np.concatenate([np.ones(n), np.full(q, 1e3)])
    stops = np.concatenate([[0.0], schedule.breakpoints(ref.inputs, 0.0, t_end), [t_end]])
    z = np.concatenate([np.asarray(x0, dtype=float), np.zeros(q)])
    out, i = [], 0
    if t_eval[0] == 0.0:
        out.append(z[:n, None].copy())
        i = 1
    for t0, t1 in zip(stops[:-1], stops[1:]):
        sol = BDF(fun, t0, z, t1, rtol=rtol, atol=atol_vec, jac=jac)
        while sol.status == "running":
            sol.step()
            stats["steps"] += 1
            if sol.status == "failed":
                raise ThermographError(f"the reference run failed at t = {sol.t:.3f} s")
            j = i
            while j < len(t_eval) and t_eval[j] <= sol.t:
                j += 1
            if j > i:
                out.append(np.atleast_2d(sol.dense_output()(t_eval[i:j])).reshape(n + q, -1)[:n])
                i = j
        stats["nfev"] += sol.nfev
        stats["njev"] += sol.njev
        z = sol.y
    return np.concatenate(out, axis=1), stats


def _run_rosenbrock(fun, jac, schedule, ref, t_end, x0, n, q, rtol, atol, t_eval, stats):
    from thermograph.simulate import rosenbrock
    from thermograph.simulate.results import SolverStats
    from thermograph.simulate.run import integral_atol
    track = schedule.track(ref.inputs, [ref.g.inputs[i].nominal for i in ref.inputs], 0.0, t_end)
    atol_vec = np.concatenate([np.full(n, atol), np.full(q, integral_atol(atol))])
    z = np.concatenate([np.asarray(x0, dtype=float), np.zeros(q)])
    out = [z[:n, None].copy()] if t_eval[0] == 0.0 else []
    st = SolverStats(method=rosenbrock.METHOD, rtol=rtol, atol=atol)
    rosenbrock.integrate(fun, jac, 0.0, t_end, z, rosenbrock.Dense(n), rtol, atol_vec, np.inf,
                         t_eval[t_eval > 0.0], [], st, lambda tt, Z: out.append(Z[:n]), knots=track.interior())
    stats.update(nfev=st.nfev, njev=st.njev, steps=st.nsteps)
    return np.concatenate(out, axis=1), stats


#: The states of the RHS check [K]: node temperature (spread +-7.5 K when warm), coolant, hot walls.
#: Cold start; mid-warm (thermostat shut); fully warm (thermostat opening, 363-373 K in the workbook, and three
#: walls above the coolant's saturation, 392.3 K, so that Chen's boiling term is active); hot (radiator fully open).
CHECK_STATES = {"cold": (298.15, 298.15, None), "mid-warm": (335.0, 333.0, None),
                "fully warm": (370.0, 368.0, 405.0), "hot": (390.0, 380.0, 415.0)}
#: Operating points of the RHS check: speed [rev/min] and torque [N m] (overrun: a negative demand, part-fuelled;
#: motored: below the motoring torque, fuel cut off).
CHECK_POINTS = {"idle": (750.0, 0.0), "2000 rev/min": (2000.0, 30.0), "overrun": (1500.0, -20.0), "motored": (1500.0, -60.0),
                "stopped": (0.0, 0.0)}


def _states(model):
    """Temperature vectors [K] of the RHS check (seeded, so every run checks the same states)."""
    rng = np.random.default_rng(8)
    out = {}
    for name, (T, T_cool, T_wall) in CHECK_STATES.items():
        x = np.full(model.n, T)
        if name != "cold":
            x = x + 15.0 * (rng.random(model.n) - 0.5)
        x[model.states.index("coolant")] = T_cool
        if T_wall is not None:
            for w in ("liner_top", "head_deck", "head_exhaust"):
                x[model.states.index(w)] = T_wall
        out[name] = x
    return out


def rhs_agreement(model, ref) -> dict:
    """Largest relative difference of ``ref.rhs`` from ``model.rhs`` over the check states and points.

    Relative per component, with a floor of 1e-6 (K/s for temperatures, W for the
    energy integrals) for components that vanish. Returns ``T`` and ``E`` (the
    largest for temperatures and energy integrals), ``T_abs`` [K/s] and ``E_abs`` [W]
    (the largest absolute differences), ``worst`` and ``worst_E`` (state, operating
    point, component of the largest relative differences).
    """
    u0 = np.array(model.input_nominal, dtype=float)
    out = {"T": 0.0, "E": 0.0, "T_abs": 0.0, "E_abs": 0.0, "worst": "", "worst_E": ""}
    for sname, x in _states(model).items():
        for pname, (N, tq) in CHECK_POINTS.items():
            u = u0.copy()
            u[model.inputs.index("N")], u[model.inputs.index("torque")] = N, tq
            with np.errstate(all="ignore"):  # stopped: NumPy's correlations divide by the zero gallery pressure
                d_tg = model.rhs(300.0, np.concatenate([x, np.zeros(model.q)]), u, model.switch_initial)
                d_ref = np.asarray(ref.rhs(300.0, x, u))
            k = len(d_ref)
            diff = np.abs(d_tg[:k] - d_ref)
            rel = diff / np.maximum(np.abs(d_tg[:k]), 1e-6)
            out["T_abs"] = max(out["T_abs"], float(diff[: model.n].max()))
            if rel[: model.n].max() >= out["T"]:
                out["T"] = float(rel[: model.n].max())
                out["worst"] = f"{sname}, {pname}, {model.states[int(rel[: model.n].argmax())]}"
            if k > model.n:
                out["E_abs"] = max(out["E_abs"], float(diff[model.n:].max()))
                if rel[model.n:].max() >= out["E"]:
                    out["E"] = float(rel[model.n:].max())
                    out["worst_E"] = f"{sname}, {pname}, {model.quadrature_names[int(rel[model.n:].argmax())]}"
    return out


def _median_us(f, calls=200, rounds=15):
    """Median over ``rounds`` of the mean time of ``calls`` calls [us]."""
    per = []
    for _ in range(rounds):
        t = time.perf_counter()
        for _ in range(calls):
            f()
        per.append((time.perf_counter() - t) / calls)
    return 1e6 * float(np.median(per))


def check(spec="fixed:2000:30:1500", rtol=1e-6, quiet=False, lambdified=False, repeat=3, tight=False) -> dict:
    """Thermograph against the reference: RHS at six states, temperatures over ``spec``, timings.

    Per-RHS times are medians of many calls at the same warm state in this process,
    thermograph's ``model.rhs`` (30 temperatures and 106 energy integrals) against the
    reference with the same energy integrals (``audit``) and with the temperatures
    only. Per-cycle times: ``thermograph.simulate.run.simulate(..., start="cold",
    method="BDF")`` against :func:`run` of the reference with the energy integrals
    (the same ODE system and tolerances) and without, medians of ``repeat`` runs taken
    in turn. Temperatures are compared at 10 s intervals. ``lambdified`` uses the first
    reference (``reference_lambdified.py``, temperatures only) instead. ``tight`` also
    runs both at rtol = atol = 1e-9 (K): their difference there, and how far each
    ``rtol`` run is from thermograph's tight one (the solver's own error).
    """
    from thermograph.compile import compile_graph
    from thermograph.engine.cycles import get_cycle
    from thermograph.sheets.workbook import read_workbook
    from thermograph.simulate import Schedule
    from thermograph.simulate.run import simulate
    g = read_workbook(ROOT / "engines" / "viper.xlsx")
    t0 = time.perf_counter()
    if lambdified:
        from reference_lambdified import LambdifiedReference
        ref = ref_t = LambdifiedReference(g)
        ref.n, ref.audit = len(ref.states), False
    else:
        ref = Reference(g, audit=True)
        ref_t = Reference(g, audit=False)
    setup = time.perf_counter() - t0
    m = compile_graph(g)
    if list(m.states) != list(ref.states) or (ref.audit and list(m.quadrature_names) != ref.quadrature_names):
        raise ThermographError("the reference's states or energy integrals differ from thermograph's")
    sched = Schedule.from_cycle(get_cycle(spec))
    sched.signals["T_amb"] = 298.15
    agree = rhs_agreement(m, ref)
    # per-RHS timings at one warm state, interleaved so that both see the same load
    load0 = os.getloadavg()
    x = _states(m)["mid-warm"]
    u = sched.matrix(m.inputs, m.input_nominal, 300.0)
    z, ul, s0 = np.concatenate([x, np.zeros(m.q)]), u.tolist(), m.switch_initial
    times = {"tg": [], "ref": [], "reft": []}
    calls = 20 if lambdified else 200
    for _ in range(5):
        times["tg"].append(_median_us(lambda: m.rhs(300.0, z, u, s0), 200, 3))
        times["ref"].append(_median_us(lambda: ref.rhs(300.0, x, ul), calls, 3))
        times["reft"].append(_median_us(lambda: ref_t.rhs(300.0, x, ul), calls, 3))
    tg_us, ref_us, reft_us = (float(np.median(times[k])) for k in ("tg", "ref", "reft"))
    # whole cycles from cold, the same BDF and tolerances
    t_end = float(sched.duration)
    t_eval = np.arange(0.0, t_end + 0.5, 10.0)
    x0 = np.full(m.n, 298.15)
    walls = {"tg": [], "ref": [], "reft": []}
    for _ in range(max(1, repeat)):
        t = time.perf_counter()
        r = simulate(m, sched, t_end, start="cold", method="BDF", rtol=rtol, atol=rtol, t_eval=t_eval)
        walls["tg"].append(time.perf_counter() - t)
        t = time.perf_counter()
        Tref, st_ref = run(ref, sched, t_end, x0, rtol=rtol, atol=rtol, t_eval=t_eval)
        walls["ref"].append(time.perf_counter() - t)
        if lambdified:
            Tref_t, st_t = Tref, st_ref
            walls["reft"].append(walls["ref"][-1])
            continue
        t = time.perf_counter()
        Tref_t, st_t = run(ref_t, sched, t_end, x0, rtol=rtol, atol=rtol, t_eval=t_eval)
        walls["reft"].append(time.perf_counter() - t)
    tg_cycle, ref_cycle, reft_cycle = (float(np.median(walls[k])) for k in ("tg", "ref", "reft"))
    # like for like with thermograph's default: both on its Rosenbrock-W stepper at its default tolerances
    ros = {"tg": [], "ref": []}
    if not lambdified:
        for _ in range(max(1, repeat)):
            t = time.perf_counter()
            r_ros = simulate(m, sched, t_end, start="cold", t_eval=t_eval)
            ros["tg"].append(time.perf_counter() - t)
            t = time.perf_counter()
            T_ros, _ = run(ref, sched, t_end, x0, rtol=r_ros.stats.rtol, atol=r_ros.stats.atol, t_eval=t_eval,
                           method="ROS34PW2")
            ros["ref"].append(time.perf_counter() - t)
        extra_ros = {"cycle_s_thermograph_default": float(np.median(ros["tg"])),
                     "cycle_s_reference_default": float(np.median(ros["ref"])),
                     "cycle_ratio_default": float(np.median(ros["tg"]) / np.median(ros["ref"])),
                     "max_dT_K_default": float(np.max(np.abs(T_ros - r_ros.T)))}
    else:
        extra_ros = {}
    load1 = os.getloadavg()
    extra = {}
    if tight:
        r9 = simulate(m, sched, t_end, start="cold", method="BDF", rtol=1e-9, atol=1e-9, t_eval=t_eval)
        T9, _ = run(ref, sched, t_end, x0, rtol=1e-9, atol=1e-9, t_eval=t_eval)
        extra = {"max_dT_K_tight": float(np.max(np.abs(T9 - r9.T))),
                 "error_K_thermograph": float(np.max(np.abs(r.T - r9.T))),
                 "error_K_reference": float(np.max(np.abs(Tref - r9.T)))}
    out = {"cycle": spec, "reference": "lambdified" if lambdified else "hand-written",
           "rhs_rel_dev": agree["T"], "rhs_rel_dev_E": agree["E"],
           "rhs_worst": agree["worst"], "rhs_worst_E": agree["worst_E"], "rhs_abs_dev_T": agree["T_abs"],
           "rhs_abs_dev_E": agree["E_abs"],
           "max_dT_K": float(np.max(np.abs(Tref - r.T))),
           "max_dT_K_temperatures_only": float(np.max(np.abs(Tref_t - r.T))),
           "rhs_us_thermograph": tg_us, "rhs_us_reference": ref_us, "rhs_us_reference_temperatures_only": reft_us,
           "rhs_ratio": tg_us / ref_us, "rhs_ratio_temperatures_only": tg_us / reft_us,
           "cycle_s_thermograph": tg_cycle, "cycle_s_reference": ref_cycle,
           "cycle_s_reference_temperatures_only": reft_cycle, "cycle_ratio": tg_cycle / ref_cycle,
           "cycle_ratio_temperatures_only": tg_cycle / reft_cycle,
           "nfev_thermograph": int(r.stats.nfev), "njev_thermograph": int(r.stats.njev),
           "nfev_reference": int(st_ref["nfev"]), "njev_reference": int(st_ref["njev"]),
           "nfev_reference_jacobians": int(st_ref["nfev_jacobian"]), "steps_reference": int(st_ref["steps"]),
           "nfev_reference_temperatures_only": int(st_t["nfev"]),
           "njev_reference_temperatures_only": int(st_t["njev"]),
           "reference_setup_s": setup, "load_before": [round(v, 2) for v in load0],
           "load_after": [round(v, 2) for v in load1], **extra_ros, **extra}
    if not quiet:
        print("  ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in out.items()))
    return out


if __name__ == "__main__":
    args = sys.argv[1:]
    flags = {a for a in args if a.startswith("--")}
    for spec in ([a for a in args if not a.startswith("--")] or ["fixed:2000:30:1500", "anedc"]):
        check(spec, lambdified="--lambdified" in flags, tight="--tight" in flags)
