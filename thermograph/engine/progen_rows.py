"""The parameter rows of a PROGEN-like layout (thesis Tables 3.1-3.2): the engine's dimensions, the materials,
and the template ratios that size what the dimensions do not give (wall, jacket and port thicknesses, piston
and bearing parts, oil films), each a formula of the dimensions so the workbook shows the dependence.

:class:`Declarations` is the base of :class:`thermograph.engine.progen._Builder`, which places the elements on
these rows; lengths [m], areas [m^2], volumes [m^3], SI units throughout.
"""

from __future__ import annotations

import sympy as sp

from thermograph.engine import materials as mat
from thermograph.engine.dimensions import EngineDimensions
from thermograph.graph.model import EngineGraph

_PI = sp.pi
_HALF = sp.Rational(1, 2)


def _r(text: str) -> sp.Rational:
    """An exact template ratio (keeps formulas exact and printable as Excel decimals)."""
    return sp.Rational(text)


class Declarations:
    """Named rows of one layout: every name is prefixed with the layout's ``prefix``."""

    def __init__(self, graph: EngineGraph, dims: EngineDimensions, prefix: str):
        self.g, self.d, self.pre = graph, dims, prefix

    # ------------------------------------------------------------------ helpers
    def name(self, base: str) -> str:
        return f"{self.pre}{base}"

    def P(self, base: str, value, unit: str = "", description: str = "", origin: str = "") -> sp.Symbol:
        return self.g.parameter(self.name(base), value, unit, description, origin)

    def Q(self, base: str, value, unit: str = "", description: str = "") -> sp.Symbol:
        """A derived quantity as a named parameter, unless it is already one parameter's symbol
        (no alias rows: the workbook shows the quantity's formula once)."""
        if isinstance(value, sp.Symbol):
            return value
        return self.P(base, value, unit, description)

    def S(self, base: str) -> sp.Symbol:
        return sp.Symbol(self.name(base), real=True)

    def T(self, base: str, value, unit: str, description: str) -> sp.Symbol:
        """A template parameter: a formula of the dimensions (PROGEN's generic ratios)."""
        return self.P(base, value, unit, description, "PROGEN-like template (estimate; replace with a "
                                                       "measured value when known)")

    def node(self, base: str) -> str:
        return self.name(base)

    # rings are iron with the conductivity RINGS_K of Table 3.1 (no alias parameters: a formula
    # that is only another parameter's name is avoided, see the report on graph.parameters.resolve)
    _ALIAS = {"rings": ("cast_iron", "cast_iron", "RINGS_K")}

    def rho(self, m: str):
        return self.S(f"rho_{self._ALIAS[m][0]}" if m in self._ALIAS else f"rho_{m}")

    def cp(self, m: str):
        return self.S(f"cp_{self._ALIAS[m][1]}" if m in self._ALIAS else f"cp_{m}")

    def k(self, m: str):
        return self.S(self._ALIAS[m][2] if m in self._ALIAS else f"k_{m}")

    # ------------------------------------------------------------------ declarations
    def dimensions(self):
        d = self.d
        for promets, value, unit, desc, origin in d.rows():
            if promets == "HEAD_WIDTH" and value == -1:
                self.T("HEAD_WIDTH", _r("2.35") * self.S("BORE"), "m",
                       "head width (unknown in the dimensions): template 2.35 BORE, DOHC 4-valve heads")
                continue
            if promets in ("IN_VALVE_DIA", "EX_VALVE_DIA") and value == -1:
                ratio, n = (_r("0.40"), "NUM_IN_VALVE") if promets == "IN_VALVE_DIA" else (_r("0.34"),
                                                                                           "NUM_EX_VALVE")
                self.T(promets, ratio * self.S("BORE") * sp.sqrt(2 / self.S(n)), "m",
                       f"{desc} (unknown in the dimensions): template {ratio} BORE for two valves, "
                       f"scaled by sqrt(2/{n}) for the same flow area")
                continue
            if promets in self._GALLERY_TEMPLATES and value == -1:
                continue  # a formula of BLOCK_LEN, declared with the templates (:meth:`gallery_templates`)
            val = int(value) if isinstance(value, int) else float(value)
            self.P(promets, val, unit, desc, origin)
        self.P("NUM_RINGS", 3, "", "piston rings per piston (Table 3.1 notes: 'mean of the 3 rings')",
               "thesis Table 3.1")

    #: Gallery lengths as template formulas of the block length (a -1 in the dimensions): the VIPER's
    #: lengths at the VIPER's block length, (4 + 1/2) x 96 mm = 432 mm, so a longer or shorter block (another
    #: cylinder count or bore spacing) carries its galleries with it. PROMETS name -> (ratio, what, origin).
    _GALLERY_TEMPLATES = {
        "MAIN_GAL_LEN": (_r("95") / 108, "main oil gallery length: template 95/108 BLOCK_LEN (380 mm at the "
                         "VIPER's 432 mm block)", "thesis Section 2.4.2 (Roberts et al. [47]): a 380 mm gallery "
                         "'representative of the VIPER oil gallery', at the VIPER's block length"),
        "HEAD_GAL_LEN": (_r("25") / 27, "length of one head oil gallery: template 25/27 BLOCK_LEN (400 mm at "
                         "the VIPER's 432 mm head)", "estimate: the head galleries run the length of the head "
                         "(400 mm for the VIPER), at the VIPER's block length"),
    }

    def gallery_templates(self):
        """MAIN_GAL_LEN and HEAD_GAL_LEN as formulas of BLOCK_LEN where the dimensions leave them at -1 [m]."""
        values = {p: v for p, v, *_ in self.d.rows()}
        for promets, (ratio, what, origin) in self._GALLERY_TEMPLATES.items():
            if values[promets] == -1:
                self.P(promets, ratio * self.S("BLOCK_LEN"), "m", what, origin)

    def materials(self):
        for m in mat.MATERIALS.values():
            self.P(f"rho_{m.name}", m.density, "kg/m^3", f"density of {m.name.replace('_', ' ')}", m.source)
            self.P(f"cp_{m.name}", m.cp, "J/(kg K)", f"specific heat of {m.name.replace('_', ' ')}", m.source)
            self.P(f"k_{m.name}", m.k, "W/(m K)", f"conductivity of {m.name.replace('_', ' ')}", m.source)
        for comp, code in (("block", "BLK_MAT"), ("head", "HEAD_MAT"), ("liner", "LINER_MAT"),
                           ("piston", "PTN_MAT")):
            c = self.S(code)
            for prop in ("rho", "cp", "k"):
                unit = {"rho": "kg/m^3", "cp": "J/(kg K)", "k": "W/(m K)"}[prop]
                self.P(f"{prop}_{comp}", sp.Piecewise((self.S(f"{prop}_aluminium"), sp.Eq(c, 1)),
                                                      (self.S(f"{prop}_cast_iron"), True)), unit,
                       f"{prop} of the {comp}: aluminium if {code} = 1, cast iron otherwise (Table 3.1)")
        self.P("k_oil_film", 0.138, "W/(m K)", "engine oil conductivity in the films under rings, skirt and "
               "bearings", "Incropera et al., Table A.5, engine oil (unused) at 350 K")
        self.P("H_GASKET", 1.0e4, "W/(m^2 K)", "head gasket conductance per area (multi-layer steel gasket "
               "0.7 mm, about half in contact)", "estimate: 15 W/(m K) / 0.7 mm x 0.5")
        self.P("FILM_RING", 5e-6, "m", "oil film under the rings",
               "thesis Section 4.2.2: measured liner films 2-8.4 microns")
        self.P("FILM_SKIRT", 2e-5, "m", "oil film between skirt and liner", "estimate: half of a 40 micron "
               "diametral skirt clearance")
        self.P("FILM_BEARING", 3e-5, "m", "oil film of the big- and small-end bearings",
               "thesis Section 5.4: 30 micron bearing clearance")

    def templates(self):
        S, T = self.S, self.T
        B, STR, N = S("BORE"), S("STROKE"), S("NUM_CYL")
        T("WALL_T", S("WALL_TH1") * S("SF_CYL_WALL"), "m", "cylinder wall thickness used: WALL_TH1 x SF_CYL_WALL")
        T("LINER_T", sp.Max(S("LINER_TH"), 0), "m", "liner thickness used (LINER_TH = -1: no liner)")
        T("R_BORE", B / 2, "m", "bore radius")
        T("R_CYL_OUT", B / 2 + S("WALL_T"), "m", "outer radius of the cylinder wall (jacket side)")
        T("R_JACKET", S("R_CYL_OUT") + S("COOL_TH"), "m", "inner radius of the outer jacket wall")
        T("JACKET_WALL_TH", _r("0.05") * B * S("SF_JACKET_WALL"), "m",
          "outer coolant-jacket wall thickness: template 0.05 BORE x SF_JACKET_WALL")
        T("DECK_TH", _r("0.1") * B, "m", "block deck (and jacket floor) thickness: template 0.1 BORE")
        T("BLOCK_LEN", (N + _HALF) * S("BORE_SPACE"), "m",
          "block and head length: template (NUM_CYL + 1/2) BORE_SPACE (end walls, timing drive)")
        self.gallery_templates()
        T("W_BLOCK_TOP", 2 * (S("R_JACKET") + S("JACKET_WALL_TH")), "m", "block width at the deck")
        T("COMP_HGT", _r("0.56") * S("PISTON_DEPTH"), "m", "piston compression height (pin to crown): "
          "template 0.56 PISTON_DEPTH (Mazda LF: 28.5 of 51.0 mm)")
        T("CRANK_DEPTH", S("COMP_HGT") + S("CON_ROD") + STR / 2, "m", "crank centre below the deck")
        T("LINER_LEN", STR + S("PISTON_DEPTH"), "m", "bore length: the skirt stays guided at BDC")
        T("RING_C0", S("RING1TOP") + S("PACK_HGT") / 2, "m", "ring-pack centre below the crown")
        T("Z_LINER_TOP", S("RING_C0") + STR / 3, "m", "bottom of the liner_top element (first third of the "
          "ring travel)")
        T("Z_LINER_MID", S("RING_C0") + 2 * STR / 3, "m", "bottom of the liner_mid element")
        T("Z_JACKET_BOTTOM", S("DECK_TH") + S("COOL_LEN"), "m", "bottom of the coolant jacket")
        T("H_liner_top", S("RING_C0") + STR / 3, "m", "height of liner_top (deck to Z_LINER_TOP)")
        T("H_liner_mid", S("Z_LINER_MID") - S("Z_LINER_TOP"), "m", "height of liner_mid")
        T("H_liner_bottom", S("LINER_LEN") - S("Z_LINER_MID"), "m", "height of liner_bottom")
        T("CC_WALL_TH", _r("0.1") * B * S("SF_CRANKCASE_WALL"), "m",
          "crankcase wall thickness with its ribs, bosses and mounting pads smeared in: template 0.1 BORE x "
          "SF_CRANKCASE_WALL")
        T("CC_WIDTH", STR + B, "m", "crankcase width: template STROKE + BORE (clears the big-end sweep)")
        T("CC_PERIM", 2 * S("BLOCK_LEN") + 2 * S("CC_WIDTH"), "m", "crankcase perimeter")
        T("H_CC_UPPER", S("CRANK_DEPTH") - S("Z_JACKET_BOTTOM"), "m",
          "upper crankcase height: jacket bottom to crank centre")
        T("H_CC_LOWER", (STR + B) / 2, "m", "lower crankcase (skirt, ladder) below the crank centre: template "
          "(STROKE + BORE)/2, half the crankcase width (clears the counterweights)")
        T("PAN_DEPTH", _r("1.5") * B, "m", "oil pan depth: template 1.5 BORE")
        T("PAN_TH", _r("0.04") * B, "m", "oil pan wall thickness: template 0.04 BORE (cast aluminium)")
        T("COVER_TH", _r("0.05") * B, "m", "timing (front) cover wall thickness: template 0.05 BORE")
        T("GAL_RAIL", _r("2.5") * S("MAIN_GAL_DIA"), "m", "side of the square boss around the main gallery: "
          "template 2.5 MAIN_GAL_DIA")
        T("K_CYL_WALL", (self.k("liner") * ((B / 2 + S("LINER_T")) ** 2 - (B / 2) ** 2)
                         + self.k("block") * (S("R_CYL_OUT") ** 2 - (B / 2 + S("LINER_T")) ** 2))
          / (S("R_CYL_OUT") ** 2 - (B / 2) ** 2), "W/(m K)",
          "conductivity of the composite cylinder wall along its axis (liner and block in parallel)")
        # time-weighted gas exposure of the liner (simple harmonic motion)
        def F(z):
            u = 2 * z / STR - 1
            return STR / (2 * _PI) * (u * sp.acos(u) - sp.sqrt(1 - u ** 2) + _PI)
        T("EXPO_TOP", F(S("Z_LINER_TOP")), "m", "exposed (gas-side) length of liner_top, time-weighted")
        T("EXPO_MID", F(S("Z_LINER_MID")) - S("EXPO_TOP"), "m",
          "exposed (gas-side) length of liner_mid, time-weighted")
        T("EXPO_BOTTOM", STR / 2 - F(S("Z_LINER_MID")), "m",
          "exposed (gas-side) length of liner_bottom, time-weighted (the three add to STROKE/2)")
        w0 = sp.Max(S("Z_LINER_MID") - S("PISTON_DEPTH"), 0)
        T("CCX_BOTTOM", STR / 2 - w0 + F(w0), "m", "length of liner_bottom's bore open to the crankcase "
          "below the skirt, time-weighted")
        T("W_TDC", sp.acos(sp.Rational(1, 3)) / _PI, "", "share of the cycle the ring pack spends over each "
          "end third of its travel (simple harmonic motion); the middle third gets 1 - 2 W_TDC")
        T("Z_SKIRT_C0", (S("RING1TOP") + S("PACK_HGT") + S("PISTON_DEPTH")) / 2, "m",
          "skirt centre below the crown")
        T("W_SKIRT_MID", 1 - sp.acos(2 * (S("Z_LINER_MID") - S("Z_SKIRT_C0")) / STR - 1) / _PI, "",
          "share of the cycle the skirt centre is above the bottom of liner_mid")
        # piston
        T("CROWN_TH", _r("0.1") * B * S("SF_PISTON_WALL"), "m", "crown thickness: template 0.1 BORE x "
          "SF_PISTON_WALL")
        T("RING_BELT_TH", (S("DELTAC") + _r("0.035") * B) * S("SF_RING_PACK"), "m",
          "radial thickness of the ring belt: ring groove depth DELTAC plus 0.035 BORE behind the groove, "
          "x SF_RING_PACK")
        T("SKIRT_TH", _r("0.035") * B * S("SF_PISTON_WALL"), "m", "skirt wall: template 0.035 BORE x "
          "SF_PISTON_WALL")
        T("H_SKIRT", S("PISTON_DEPTH") - S("RING1TOP") - S("PACK_HGT"), "m", "skirt height below the rings")
        T("PIN_DIA", _r("0.25") * B, "m", "gudgeon pin diameter: template 0.25 BORE")
        T("PIN_LEN", _r("0.75") * B, "m", "gudgeon pin length: template 0.75 BORE")
        T("BOSS_LEN", _r("0.2") * B, "m", "length of each pin boss: template 0.2 BORE")
        T("SKIRT_ARC", _r("0.5"), "", "share of the skirt circumference bearing on the liner (thrust faces)")
        # head
        T("HEAD_DECK_TH", _r("0.1") * B * S("SF_HEAD_WALL"), "m", "head fire-deck thickness: template "
          "0.1 BORE x SF_HEAD_WALL")
        T("PORT_WALL_TH", _r("0.05") * B, "m", "port wall thickness: template 0.05 BORE")
        T("Z_PORT_TOP", sp.Max(S("FIN") + S("A2IN"), S("FEX") + S("A2EX")) + S("PORT_WALL_TH"), "m",
          "top of the port zone above the gasket")
        T("H_PORT_ZONE", S("Z_PORT_TOP") - S("HEAD_DECK_TH"), "m", "height of the port zone above the deck")
        T("H_CAM_ZONE", _r("0.6") * B, "m", "height of the cam-carrier zone: template 0.6 BORE")
        T("HEAD_HEIGHT", S("Z_PORT_TOP") + S("H_CAM_ZONE"), "m", "head height, gasket to cam-cover face")
        T("IN_PORT_LEN", S("HEAD_WIDTH") / 2, "m", "intake port length: template HEAD_WIDTH/2")
        T("HEAD_SOLIDITY", _r("0.45") * S("SF_HEAD_WALL"), "", "metal share of the port zone outside the "
          "ports (jacket, guides, spring bores and wells make the rest): template 0.45 x SF_HEAD_WALL")
        T("CAM_SOLIDITY", _r("0.35") * S("SF_HEAD_WALL"), "", "metal share of the cam-carrier zone: "
          "template 0.35 x SF_HEAD_WALL")
        T("NUM_CAMS", sp.Piecewise((2, sp.Eq(S("VT_CONFIG"), 4)), (1, True)), "",
          "camshafts: 2 for DOHC (VT_CONFIG = 4), else 1")
        T("CAM_DIA", _r("0.25") * B, "m", "equivalent solid camshaft diameter (lobes included): template "
          "0.25 BORE")
        T("A_VALVE_FACES", S("NUM_IN_VALVE") * _PI / 4 * S("IN_VALVE_DIA") ** 2
          + S("NUM_EX_VALVE") * _PI / 4 * S("EX_VALVE_DIA") ** 2, "m^2", "valve head faces of one cylinder")
        T("A_VALVE_BOSSES", S("NUM_IN_VALVE") * _PI / 4 * (_r("1.5") * S("IN_VALVE_DIA")) ** 2
          + S("NUM_EX_VALVE") * _PI / 4 * (_r("1.5") * S("EX_VALVE_DIA")) ** 2, "m^2",
          "seat and port bosses of one cylinder on the deck (1.5 valve diameters)")
        # bearings (Table 5.4 geometry)
        D = S("BRG_DIA")
        T("W_BULKHEAD", _r("4") / 3 * S("BRG_LEN"), "m", "axial width of a main bearing bulkhead: "
          "template 4/3 BRG_LEN")
        T("R_HOUSING", D / 2 + S("SHELL_TH"), "m", "bearing housing bore radius")
        T("R_PLATE_INNER", _r("1.23") * D, "m", "outer radius of the inner support plates: template "
          "1.23 BRG_DIA (Table 5.4 volumes for VIPER)")
        T("R_PLATE_OUTER", _r("2.02") * D, "m", "outer radius of the outer support plates: template "
          "2.02 BRG_DIA (Table 5.4 volumes for VIPER)")
        T("R_CARRIER", _r("1.06") * D, "m", "outer radius of the bearing carrier (cap): template 1.06 "
          "BRG_DIA (Table 5.4 volume for VIPER)")
        # crankshaft, con-rods
        T("NUM_WEBS", 2 * N, "", "crank webs (with counterweights): two per throw")
        T("WEB_TH", _r("0.2") * S("BORE_SPACE"), "m", "crank web thickness: template 0.2 BORE_SPACE")
        T("WEB_R", _r("0.6") * STR, "m", "radius of the disc equivalent to a web with its counterweight: "
          "template 0.6 STROKE")
        T("ROD_WIDTH", _r("0.4") * B, "m", "mean width of a con-rod's side profile: template 0.4 BORE")
        # coolant and oil volumes
        T("P_CYL_WET", sp.Min(N * 2 * _PI * S("R_CYL_OUT"),
                              2 * (N - 1) * S("BORE_SPACE") + 2 * _PI * S("R_CYL_OUT")), "m",
          "perimeter of the cylinder walls wetted by the jacket (whole engine; siamesed bores share walls)")
        T("P_JACKET_IN", 2 * (N - 1) * S("BORE_SPACE") + 2 * _PI * S("R_JACKET"), "m",
          "inner perimeter of the outer jacket wall (whole engine)")
        T("P_JACKET_OUT", 2 * (N - 1) * S("BORE_SPACE") + 2 * _PI * (S("R_JACKET") + S("JACKET_WALL_TH")),
          "m", "outer perimeter of the outer jacket wall (whole engine)")
        self.P("V_SWEPT", _PI / 4 * B ** 2 * STR * N, "m^3", "engine swept volume")
        self.P("V_COOL_BLOCK", S("SF_COOL_BLOCK") * S("COOL_TH") * S("COOL_LEN")
               * (S("P_CYL_WET") + S("P_JACKET_IN")) / 2, "m^3", "coolant in the block jacket x SF_COOL_BLOCK")
        self.P("V_COOL_HEAD", S("SF_COOL_HEAD") * _r("0.25") * S("BLOCK_LEN") * S("HEAD_WIDTH")
               * S("H_PORT_ZONE"), "m^3", "coolant in the head: template 0.25 of the port-zone envelope x "
               "SF_COOL_HEAD", "PROGEN-like template (estimate)")
        self.P("V_COOL_AUX", S("SF_COOL_AUX") * _r("0.75") * S("V_SWEPT"), "m^3",
               "coolant in the auxiliaries circulating with the thermostat shut (pump, hoses, heater, bypass):"
               " template 0.75 V_SWEPT x SF_COOL_AUX", "PROGEN-like template (estimate)")
        self.P("V_COOLANT", S("V_COOL_BLOCK") + S("V_COOL_HEAD") + S("V_COOL_AUX"), "m^3",
               "coolant volume: block + head + auxiliaries")
        self.P("D_COOL_HYD", 2 * S("COOL_TH") * S("COOL_LEN") / (S("COOL_TH") + S("COOL_LEN")), "m",
               "hydraulic diameter of the jacket passage (4 A / P of COOL_TH x COOL_LEN)")
        self.P("JET_Z", S("LINER_LEN") + _r("0.1") * B - (STR / 2 + S("CROWN_TH")), "m",
               "piston cooling jet outlet (0.1 BORE below the bore) to the crown underside at mid-stroke "
               "(z of Eq. 5.11)", "PROGEN-like template (estimate)")
        self.P("H_SUMP_OIL", S("OIL_VOL") / (S("BLOCK_LEN") * S("CC_WIDTH")), "m",
               "sump oil depth over the pan footprint")
