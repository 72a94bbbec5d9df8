"""PROGEN-like generator: the engine's metal as lumped elements, from its main dimensions.

The thesis's PROGEN (Section 3.2) builds the lumped-capacity structure of PROMETS
from the block and head variables of Tables 3.1 and 3.2, generic templates
("physical ratios found in production engines") and ten scaling factors.
:func:`build_structure` does the same on an :class:`~thermograph.graph.EngineGraph`:

- it declares every Table 3.1/3.2 variable as a parameter under its PROMETS name
  (``BORE``, ``STROKE``, ``WALL_TH1`` ...), the bearing and gallery dimensions, the
  scaling factors (``SF_*``) and the material properties (``rho_aluminium`` ...);
- every template length (deck thickness, crankcase depth, bulkhead radii ...) and
  every element volume ``V_<node>``, mass ``m_<node>``, heat capacity ``C_<node>``,
  conduction area ``A_<link>`` and distance ``dx_<link>`` (``dxa_``/``dxb_`` from
  each element centre to the interface) is a parameter holding a sympy *formula* of
  those, so that editing ``BORE`` in the workbook moves every volume and area;
- it adds the solid nodes (Eq. 3.1-3.2) and the links between them: conduction
  between metal elements (Eq. 3.3, with each side's own half-distance), and
  thermal resistances where the path crosses an interface (head gasket, the oil
  film under the rings and skirt, the big and small ends).

It builds the metal only. Gas-side heat, coolant, oil circuits, friction and the
ambient boundary are the caller's (``engine/viper.py``, ``engine/cvh.py``); the
returned :class:`Layout` names the nodes and areas they need.

Representation (thesis Sections 3.2-3.3)
----------------------------------------
``cylinders="single"`` (default; PROMETS single-cylinder mode, the thesis's choice
for VIPER): one representative cylinder whose elements stand for *all* cylinders:
volumes, masses, capacities and areas are whole-engine totals (per-cylinder
formulas times ``NUM_CYL``), so energies and masses are the engine's and a heat
transfer coefficient times an area of :class:`Layout` is the whole engine's heat
flow. Per-bearing elements likewise stand for all ``NUM_BEARINGS`` bearings.

``cylinders="multi"``: per-cylinder liner, piston and head elements (suffix
``_c1`` .. ``_cN``), each cylinder's slice of the block deck and jacket wall
included. Inboard cylinders have no link to their neighbours (adiabatic faces,
Section 3.2); the outboard slices carry the engine's end faces and are open to
ambient there. The main bearing assembly is per bearing (suffix ``_b1`` ..);
the end bulkheads are the engine's end walls: the first (timing end) looks with
its outer face into the chain case onto the timing cover (surface kind
``timing_case``), the last (flywheel end) is the rear face of the block, open to
ambient; inboard bulkheads have the crankcase mist on both faces (:meth:`_Builder.bearing`);
the outboard cylinders run cooler than the inboard ones mainly because their
slices hold more coolant-wetted area (the jacket wraps round the end bores,
BORE_SPACE + pi R_CYL_OUT against 2 BORE_SPACE, and the slice of length
L_SLICE_END takes its share of the end walls: 0.097 against 0.078 m^2 for the
VIPER); their end faces add 0.3 W/K to ambient, a few thousandths of the jacket's
conductance, so a separate end-wall element would change little;
the crankcase walls, main gallery rail, oil pan, timing cover, cam carrier (the
camshafts span the head), crankshaft and con-rods are shared (95 solids for the
VIPER's 4 cylinders and 5 bearings, 3.4 times the single mode's 28). ``NUM_CYL`` and ``NUM_BEARINGS``
are then structural: change them by generating again.

Elements (single mode: 28 solids; the thesis's SI model has 41, Figures 3.1-3.3,
which are missing from the text)
-----------------------------------------------------------------------------
block      liner_top, liner_mid (friction reference, Section 4.2.2), liner_bottom
           (composite: iron liner plus the aluminium wall to the jacket);
           block_deck (closed deck over the jacket); jacket_wall (outer jacket
           wall); gallery_rail (the boss of the VIPER main gallery, directly
           beneath the jacket beside the liners, Section 5.3); crankcase_upper,
           crankcase_lower; oil_pan (pan metal; the sump oil is the caller's);
           timing_cover (front cover of the chain case)
head       head_deck (fire deck), head_intake, head_exhaust (port sides),
           valve_intake, valve_exhaust, cam_carrier (cam zone with camshafts and
           valve gear; head gallery wall and valvetrain reference, Section 4.2.3)
piston     piston_crown, ring_belt (with the rings), piston_skirt (with the pin)
bearings   outer_plate_intake/_exhaust, inner_plate_intake/_exhaust (the four
           support plates), bearing_carrier, bearing_shell, journal (Table 5.4)
crank      crankshaft (webs, counterweights, pins, nose, flange), con_rods

Geometry (z down from the block deck; every template ratio is in its
parameter's formula and description, replace it with a measured value freely)
-----------------------------------------------------------------------------
Liner elements split the travel of the ring-pack centre (from
``RING1TOP + PACK_HGT/2`` at TDC, over one stroke) into thirds: the top element
holds the TDC reversal, the middle one the mid-stroke position, the bottom one
the BDC reversal and the part of the bore below the piston at TDC. Their
gas-side areas are time-weighted (A_cyl,eff of Eq. 3.5) for simple harmonic
piston motion (connecting-rod obliquity neglected): a point of the bore at depth z
(0 <= z <= S) sees gas for the fraction ``acos(2 z/S - 1)/pi`` of the cycle, so an
element [0, z] has the exposed length

    F(z) = S/(2 pi) [u acos(u) - sqrt(1 - u^2) + pi],  u = 2 z/S - 1,

and F(S) = S/2 (the mean exposed liner is half the stroke). The ring belt spends
``acos(1/3)/pi`` = 39.2 % of the time over each end third and 21.6 % over the
middle one; the ring and skirt heat paths to the liner are split in those
proportions.

The main bearing assembly (Section 5.6, Table 5.4) is built radially around
each journal: shell, then in the block bulkhead (axial width 4/3 BRG_LEN) two
inner support plates (quarter annuli to 1.23 BRG_DIA, intake and exhaust side)
and two outer ones (to 2.02 BRG_DIA), and below the split line the bearing
carrier (the main bearing cap, half annulus to 1.06 BRG_DIA). The radii are
template ratios chosen so that the VIPER journal (52 mm x 18 mm) reproduces the
Table 5.4 volumes within 1 %; the journal volume pi/4 D^2 L reproduces Table 5.4
(3.82e-5 m^3) for those dimensions, and SHELL_TH was chosen to do the same for
the shell. Materials follow Table 5.4 (support plates and carrier of the block
material, journal cast iron, bimetal shell).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import sympy as sp

from thermograph.engine.dimensions import EngineDimensions
from thermograph.engine.progen_rows import _PI, Declarations, _r
from thermograph.errors import GraphError
from thermograph.graph.model import EngineGraph, valid_name


#: Surface kinds of :class:`Layout` and the short names of their area parameters.
SURFACE_KINDS = {
    "gas_cylinder": "gas", "exhaust_port": "exhport", "intake_port": "intport",
    "coolant_block": "coolant", "coolant_head": "coolant", "ambient": "ambient",
    "crankcase_mist": "mist", "piston_underside": "jet", "valvetrain": "valvetrain",
    "sump_pan": "pan", "sump_oil": "sumpoil", "head_gallery": "headgal", "main_gallery": "maingal",
    "main_bearing": "film", "timing_case": "chain",
}


@dataclass
class Layout:
    """What the caller needs to wire fluids, heat sources and friction onto the structure.

    Attributes
    ----------
    mode
        ``"single"`` or ``"multi"``.
    nodes
        Role -> node name. Single mode: liner_top, liner_mid, liner_bottom,
        piston_crown, ring_belt, piston_skirt, head_deck, head_intake, head_exhaust,
        valve_intake, valve_exhaust, cam_carrier, block_deck, jacket_wall,
        crankcase_upper, crankcase_lower, outer_plate_intake, outer_plate_exhaust,
        inner_plate_intake, inner_plate_exhaust, bearing_carrier, bearing_shell,
        journal, crankshaft, con_rods, gallery_rail, oil_pan, timing_cover,
        main_gallery_wall, cvh_gallery_wall, head_gallery_wall. Multi mode: the shared roles, and the
        per-cylinder and per-bearing roles with their suffix (``liner_mid_c1``,
        ``journal_b3``).
    groups
        Role (without suffix) -> every node of that role (one in single mode; one
        per cylinder or bearing in multi mode).
    surfaces
        Surface kind -> list of (node, area [m^2]); areas are sympy expressions
        (parameter symbols). Kinds: gas_cylinder (combustion chamber: head deck,
        valve faces, crown and the liner elements with their time-weighted
        exposure, A_cyl,eff of Eq. 3.5), exhaust_port and intake_port (port walls
        and valve backs, A_pt of Eq. 3.4), coolant_block and coolant_head (jacket-
        wetted), ambient (exterior, not the oil pan), crankcase_mist (Eq. 3.20:
        exposed liner bottom, crankcase walls, skirt inside, con-rods, crankshaft,
        bulkhead faces), piston_underside (crown underside, the jet target of
        Eq. 5.11; not repeated in crankcase_mist), valvetrain (cam carrier wetted
        by the head oil), sump_pan (pan exterior), sump_oil (pan wetted by the sump
        oil), head_gallery, main_gallery (gallery bores, pi D L), main_bearing
        (journal and shell faces of the film, pi D L each), timing_case (multi mode
        only: the outer faces of the front end bulkhead, facing the timing cover across the chain case).
    lengths
        Name -> parameter symbol [m]: main_gallery_length, main_gallery_diameter,
        head_gallery_length (one gallery), head_gallery_diameter,
        head_gallery_count [-], coolant_hydraulic_diameter (rectangular jacket
        passage 2 COOL_TH COOL_LEN/(COOL_TH + COOL_LEN)), jet_distance (jet outlet
        to the crown underside at mid-stroke, z of Eq. 5.11), bearing_diameter,
        bearing_length, crankpin_diameter, crankpin_length, bore, stroke.
    volumes
        Name -> parameter symbol: coolant_block, coolant_head, coolant_aux,
        coolant (their sum), sump_oil [m^3], swept (engine swept volume) [m^3],
        metal_mass (all elements) [kg].
    masses, capacities, element_volumes
        Node -> parameter symbol of its mass [kg], heat capacity [J/K], volume [m^3].
    """

    mode: str
    nodes: dict[str, str] = field(default_factory=dict)
    groups: dict[str, list[str]] = field(default_factory=dict)
    surfaces: dict[str, list[tuple[str, sp.Expr]]] = field(default_factory=dict)
    lengths: dict[str, sp.Expr] = field(default_factory=dict)
    volumes: dict[str, sp.Expr] = field(default_factory=dict)
    masses: dict[str, sp.Expr] = field(default_factory=dict)
    capacities: dict[str, sp.Expr] = field(default_factory=dict)
    element_volumes: dict[str, sp.Expr] = field(default_factory=dict)

    def area(self, kind: str, node: str | None = None) -> sp.Expr:
        """Total area of a surface kind [m^2] (of one node if given)."""
        if kind not in self.surfaces:
            raise GraphError(f"no surface kind {kind!r}; kinds: {', '.join(sorted(self.surfaces))}")
        return sp.Add(*[a for n, a in self.surfaces[kind] if node is None or n == node])

    @property
    def solids(self) -> list[str]:
        """Every node the generator declared."""
        return list(self.masses)


@dataclass
class _Ctx:
    """One cylinder (or the representative cylinder) of the layout."""

    suffix: str
    mult: sp.Expr          # how many cylinders the elements stand for
    length: sp.Expr        # block/head length of this slice [m]
    ends: int              # end faces of the engine this slice carries (ambient)
    p_cyl: sp.Expr         # perimeter of the cylinder walls facing the jacket [m]
    p_in: sp.Expr          # inner perimeter of the outer jacket wall [m]
    p_out: sp.Expr         # outer perimeter of the outer jacket wall [m]
    share: sp.Expr         # share of the main gallery rail beside this slice [-]


class _Builder(Declarations):
    """Places the elements, conduction paths and surfaces of one layout on its rows (:class:`Declarations`)."""

    def __init__(self, graph: EngineGraph, dims: EngineDimensions, mode: str, prefix: str,
                 big_end_film: str | None = None):
        super().__init__(graph, dims, prefix)
        self.mode = mode
        self.big_end_film = big_end_film
        self.layout = Layout(mode)
        self.parts: dict[str, list[tuple[sp.Expr, str]]] = {}

    # ------------------------------------------------------------------ elements
    def solid(self, base: str, parts: list[tuple[sp.Expr, str]], group: str, description: str):
        """A solid of several material parts [(volume formula [m^3], material key)]."""
        n = self.node(base)
        vols = []
        for i, (v, m) in enumerate(parts):
            if len(parts) == 1:
                vols.append((self.P(f"V_{base}", v, "m^3", f"volume of {n} ({m})"), m))
            else:
                vols.append((self.P(f"V_{base}_{m}", v, "m^3", f"volume of {n}: {m} part"), m))
        if len(parts) > 1:
            V = self.P(f"V_{base}", sp.Add(*[v for v, _ in vols]), "m^3", f"volume of {n}")
        else:
            V = vols[0][0]
        M = self.P(f"m_{base}", sp.Add(*[self.rho(m) * v for v, m in vols]), "kg", f"mass of {n}")
        C = self.P(f"C_{base}", sp.Add(*[self.rho(m) * self.cp(m) * v for v, m in vols]), "J/K",
                   f"heat capacity of {n}")
        self.g.solid(n, C, group=group, description=description)
        self.layout.masses[n] = M
        self.layout.capacities[n] = C
        self.layout.element_volumes[n] = V
        return n

    def conduct(self, a: str, b: str, area, dxa, dxb, ka, kb, description: str = ""):
        """Conduction between element centres (Eq. 3.3); distances from each centre to the interface."""
        na, nb = self.node(a), self.node(b)
        lk = f"{a}_to_{b}"
        A = self.Q(f"A_{lk}", area, "m^2", f"conduction area {na} - {nb}")
        xa = self.Q(f"dxa_{lk}", dxa, "m", f"distance from the centre of {na} to the interface with {nb}")
        xb = self.Q(f"dxb_{lk}", dxb, "m", f"distance from the centre of {nb} to the interface with {na}")
        dx = self.P(f"dx_{lk}", xa + xb, "m", f"distance between the centres of {na} and {nb}")
        self.g.conduction(self.name(lk), na, nb, area=A, dx=dx, k_a=ka, k_b=kb, dx_a=xa, dx_b=xb,
                          group="structure", description=description or "conduction, Eq. 3.3")

    def resist(self, a: str, b: str, R, description: str):
        na, nb = self.node(a), self.node(b)
        lk = f"{a}_to_{b}"
        Rs = self.Q(f"R_{lk}", R, "K/W", f"thermal resistance {na} - {nb}: {description}")
        self.g.resistance(self.name(lk), na, nb, Rs, group="structure", description=description)

    def surface(self, kind: str, base: str, area, description: str = ""):
        short = SURFACE_KINDS[kind]
        n = self.node(base)
        A = self.Q(f"A_{short}_{base}", area, "m^2", description or f"{kind.replace('_', ' ')} area of {n}")
        self.layout.surfaces.setdefault(kind, []).append((n, A))

    def role(self, role: str, base: str, suffix: str = ""):
        n = self.node(base)
        self.layout.nodes[role + suffix] = n
        self.layout.groups.setdefault(role, []).append(n)

    # ------------------------------------------------------------------ contexts
    def contexts(self) -> list[_Ctx]:
        S = self.S
        N, BS = S("NUM_CYL"), S("BORE_SPACE")
        ncyl = int(self.d.num_cyl)
        if self.mode == "single" or ncyl == 1:
            return [_Ctx("", N if self.mode == "single" else sp.Integer(1), S("BLOCK_LEN"), 2, S("P_CYL_WET"),
                         S("P_JACKET_IN"), S("P_JACKET_OUT"), sp.Integer(1))]
        self.T("L_SLICE_END", (S("BLOCK_LEN") - (N - 2) * BS) / 2, "m",
               "length of an outboard cylinder's slice (its share of the end walls included)")
        Ro, Rj, t = S("R_CYL_OUT"), S("R_JACKET"), S("JACKET_WALL_TH")
        self.T("P_CYL_WET_IN", sp.Min(2 * _PI * Ro, 2 * BS), "m", "wetted cylinder-wall perimeter, inboard")
        self.T("P_CYL_WET_END", sp.Min(2 * _PI * Ro, BS + _PI * Ro), "m",
               "wetted cylinder-wall perimeter, outboard")
        self.T("P_JACKET_IN_END", BS + _PI * Rj, "m", "inner perimeter of the outer jacket wall, outboard slice")
        self.T("P_JACKET_OUT_END", BS + _PI * (Rj + t), "m", "outer perimeter of the outer jacket wall, "
               "outboard slice")
        out = []
        for i in range(1, ncyl + 1):
            end = i in (1, ncyl)
            out.append(_Ctx(f"_c{i}", sp.Integer(1), S("L_SLICE_END") if end else BS, 1 if end else 0,
                            S("P_CYL_WET_END") if end else S("P_CYL_WET_IN"),
                            S("P_JACKET_IN_END") if end else 2 * BS,
                            S("P_JACKET_OUT_END") if end else 2 * BS, 1 / N))
        return out

    # ------------------------------------------------------------------ assemblies
    def cylinder(self, c: _Ctx):
        S, sfx, m, L = self.S, c.suffix, c.mult, c.length
        B, Rb, Ro = S("BORE"), S("R_BORE"), S("R_CYL_OUT")
        Rl = Rb + S("LINER_T")
        wall = Ro ** 2 - Rb ** 2
        kb, kh, kp, kw = self.k("block"), self.k("head"), self.k("piston"), S("K_CYL_WALL")
        # --- block: liner elements, deck, jacket wall
        for part, what in (("top", "TDC third of the ring travel"), ("mid", "mid-stroke: piston friction "
                           "reference, Section 4.2.2"), ("bottom", "BDC third and the bore below")):
            H = S(f"H_liner_{part}")
            parts = [(m * _PI * (Rl ** 2 - Rb ** 2) * H, "liner")] if self.d.liner_th > 0 else []
            self.solid(f"liner_{part}{sfx}", parts + [(m * _PI * (Ro ** 2 - Rl ** 2) * H, "block")], "block",
                       f"cylinder wall, {what}")
            self.role(f"liner_{part}", f"liner_{part}{sfx}", sfx)
        deck_area = L * S("W_BLOCK_TOP") - m * _PI * Ro ** 2
        self.P(f"A_deck{sfx}", deck_area, "m^2", f"block deck face{sfx and ' of cylinder ' + sfx[2:]}")
        self.solid(f"block_deck{sfx}", [(S(f"A_deck{sfx}") * S("DECK_TH"), "block")], "block",
                   "closed block deck over the jacket")
        self.role("block_deck", f"block_deck{sfx}", sfx)
        p_mid = (c.p_in + c.p_out) / 2
        self.solid(f"jacket_wall{sfx}", [(p_mid * S("COOL_LEN") * S("JACKET_WALL_TH"), "block")], "block",
                   "outer wall of the block coolant jacket")
        self.role("jacket_wall", f"jacket_wall{sfx}", sfx)
        for a, b in (("top", "mid"), ("mid", "bottom")):
            self.conduct(f"liner_{a}{sfx}", f"liner_{b}{sfx}", m * _PI * wall, S(f"H_liner_{a}") / 2,
                         S(f"H_liner_{b}") / 2, kw, kw, "axial conduction along the cylinder wall")
        deck_w = S("COOL_TH") + S("JACKET_WALL_TH")
        self.conduct(f"liner_top{sfx}", f"block_deck{sfx}", c.p_cyl * S("DECK_TH"), S("WALL_T") / 2, deck_w / 2,
                     kw, kb, "cylinder wall into the closed deck")
        self.conduct(f"block_deck{sfx}", f"jacket_wall{sfx}", p_mid * S("JACKET_WALL_TH"), S("DECK_TH") / 2,
                     S("COOL_LEN") / 2, kb, kb)
        self.conduct(f"jacket_wall{sfx}", "crankcase_upper", p_mid * S("JACKET_WALL_TH"), S("COOL_LEN") / 2,
                     S("H_CC_UPPER") / 2, kb, kb)
        self.conduct(f"liner_bottom{sfx}", "crankcase_upper", c.p_cyl * S("DECK_TH"), S("WALL_T") / 2,
                     S("H_CC_UPPER") / 2, kw, kb, "barrel into the jacket floor and crankcase")
        rail = S("GAL_RAIL") * S("MAIN_GAL_LEN") * c.share
        self.conduct("gallery_rail", f"liner_bottom{sfx}", rail, S("GAL_RAIL") / 2, S("WALL_T") / 2, kb, kw,
                     "main gallery boss beside the liners (Section 5.3)")
        self.conduct("gallery_rail", f"jacket_wall{sfx}", rail, S("GAL_RAIL") / 2, S("COOL_LEN") / 2, kb, kb,
                     "main gallery boss beneath the jacket (Section 5.3)")
        # --- head
        self.solid(f"head_deck{sfx}", [((L * S("HEAD_WIDTH") - m * S("A_VALVE_FACES")) * S("HEAD_DECK_TH"),
                                        "head")], "head", "head fire deck (flame face)")
        half = L * S("HEAD_WIDTH") / 2 * S("H_PORT_ZONE") * S("HEAD_SOLIDITY")
        self.solid(f"head_intake{sfx}", [(half - m * S("A2IN") * S("B2IN") * S("IN_PORT_LEN"), "head")], "head",
                   "intake side of the head: port walls and side wall")
        self.solid(f"head_exhaust{sfx}", [(half - m * S("A2EX") * S("B2EX") * S("EX_PORT_LENGTH"), "head")],
                   "head", "exhaust side of the head: port walls and side wall")
        for side, nv, dv in (("intake", "NUM_IN_VALVE", "IN_VALVE_DIA"), ("exhaust", "NUM_EX_VALVE",
                                                                           "EX_VALVE_DIA")):
            d = S(dv)
            self.solid(f"valve_{side}{sfx}", [(m * S(nv) * _r("0.22") * _PI / 4 * d ** 3, "valve_steel")],
                       "head", f"{side} valves: head (0.1 d thick) and stem (0.2 d x 3 d) per valve")
            self.role(f"valve_{side}", f"valve_{side}{sfx}", sfx)
            self.conduct(f"valve_{side}{sfx}", f"head_deck{sfx}", m * S(nv) * _PI * d * _r("0.05") * d, d / 4,
                         S("HEAD_DECK_TH") / 2, self.k("valve_steel"), kh,
                         "valve head through its seat (seat width 0.05 d)")
            self.conduct(f"valve_{side}{sfx}", f"head_{side}{sfx}", m * S(nv) * _PI / 4 * (_r("0.2") * d) ** 2, d,
                         S("PORT_WALL_TH"), self.k("valve_steel"), kh, "valve stem into its guide")
        for r in ("head_deck", "head_intake", "head_exhaust"):
            self.role(r, f"{r}{sfx}", sfx)
        gasket = m * _PI * wall
        self.P(f"A_gasket_liner{sfx}", gasket, "m^2", "head gasket over the cylinder walls")
        self.resist(f"head_deck{sfx}", f"liner_top{sfx}",
                    (S("HEAD_DECK_TH") / 2 / kh + 1 / S("H_GASKET") + S("H_liner_top") / 2 / kw)
                    / S(f"A_gasket_liner{sfx}"), "through the head gasket into the cylinder wall")
        self.resist(f"head_deck{sfx}", f"block_deck{sfx}",
                    (S("HEAD_DECK_TH") / 2 / kh + 1 / S("H_GASKET") + S("DECK_TH") / 2 / kb) / S(f"A_deck{sfx}"),
                    "through the head gasket into the block deck")
        for side in ("intake", "exhaust"):
            self.conduct(f"head_deck{sfx}", f"head_{side}{sfx}", L * S("HEAD_WIDTH") / 2 * S("HEAD_SOLIDITY"),
                         S("HEAD_DECK_TH") / 2, S("H_PORT_ZONE") / 2, kh, kh)
            self.conduct(f"head_{side}{sfx}", "cam_carrier", L * S("HEAD_WIDTH") / 2 * S("CAM_SOLIDITY"),
                         S("H_PORT_ZONE") / 2, S("H_CAM_ZONE") / 2, kh, kh)
        self.conduct(f"head_intake{sfx}", f"head_exhaust{sfx}", L * S("H_PORT_ZONE") * S("HEAD_SOLIDITY"),
                     S("HEAD_WIDTH") / 4, S("HEAD_WIDTH") / 4, kh, kh)
        # --- piston
        Ri = Rb - S("RING_BELT_TH")
        self.solid(f"piston_crown{sfx}", [(m * (_PI * Ri ** 2 * S("CROWN_TH") + _PI * (Rb ** 2 - Ri ** 2)
                                                * S("RING1TOP")), "piston")], "piston",
                   "piston crown with the top land")
        rings = m * S("NUM_RINGS") * _PI * (B - S("DELTAC")) * S("DELTAC") * S("RING_THK")
        self.solid(f"ring_belt{sfx}", [(m * _PI * (Rb ** 2 - Ri ** 2) * S("PACK_HGT") - rings, "piston"),
                                       (rings, "rings")], "piston", "ring belt (lands and grooves) with the rings")
        Rs = Rb - S("SKIRT_TH")
        self.solid(f"piston_skirt{sfx}", [(m * (_PI * (Rb ** 2 - Rs ** 2) * S("H_SKIRT")
                                                + 2 * _PI / 4 * ((_r("1.8") * S("PIN_DIA")) ** 2 - S("PIN_DIA") ** 2)
                                                * S("BOSS_LEN")), "piston"),
                                           (m * _r("0.75") * _PI / 4 * S("PIN_DIA") ** 2 * S("PIN_LEN"), "steel")],
                   "piston", "skirt and pin bosses with the gudgeon pin (hollow, bore 0.5 d)")
        for r in ("piston_crown", "ring_belt", "piston_skirt"):
            self.role(r, f"{r}{sfx}", sfx)
        self.conduct(f"piston_crown{sfx}", f"ring_belt{sfx}", m * _PI * B * S("CROWN_TH"), B / 8,
                     S("PACK_HGT") / 2, kp, kp, "crown to its rim (uniformly heated disc: mean-to-rim "
                     "resistance 1/(8 pi k t), i.e. B/8 over the rim area pi B t) and into the ring belt")
        self.conduct(f"ring_belt{sfx}", f"piston_skirt{sfx}", m * _PI * (Rb ** 2 - Rs ** 2), S("PACK_HGT") / 2,
                     S("H_SKIRT") / 2, kp, kp, "down the piston wall")
        self.conduct(f"piston_crown{sfx}", f"piston_skirt{sfx}",
                     m * 2 * _r("1.8") * S("PIN_DIA") * S("BOSS_LEN"), S("CROWN_TH") / 2, S("H_SKIRT") / 2, kp, kp,
                     "through the pin bosses hanging from the crown")
        A_r = m * S("NUM_RINGS") * _PI * B * S("RING_THK")
        self.P(f"A_rings{sfx}", A_r, "m^2", "ring faces bearing on the liner")
        self.P(f"R_rings{sfx}", (S("DELTAC") / self.k("rings") + S("FILM_RING") / S("k_oil_film")
                                 + S("WALL_T") / 2 / kw) / S(f"A_rings{sfx}"), "K/W",
               "ring belt to the cylinder wall through the rings (radial DELTAC), the oil film and half the "
               "wall, all liner elements together")
        for part, w in (("top", S("W_TDC")), ("mid", 1 - 2 * S("W_TDC")), ("bottom", S("W_TDC"))):
            self.resist(f"ring_belt{sfx}", f"liner_{part}{sfx}", S(f"R_rings{sfx}") / w,
                        "rings and oil film, for the share of the cycle the ring pack is over this element")
        A_s = m * _PI * B * S("H_SKIRT") * S("SKIRT_ARC")
        self.P(f"A_skirt{sfx}", A_s, "m^2", "skirt faces bearing on the liner")
        self.P(f"R_skirt{sfx}", (S("SKIRT_TH") / 2 / kp + S("FILM_SKIRT") / S("k_oil_film")
                                 + S("WALL_T") / 2 / kw) / S(f"A_skirt{sfx}"), "K/W",
               "skirt to the cylinder wall through the oil film, both liner elements together")
        self.resist(f"piston_skirt{sfx}", f"liner_mid{sfx}", S(f"R_skirt{sfx}") / S("W_SKIRT_MID"),
                    "skirt oil film while the skirt centre is above the bottom of liner_mid")
        self.resist(f"piston_skirt{sfx}", f"liner_bottom{sfx}", S(f"R_skirt{sfx}") / (1 - S("W_SKIRT_MID")),
                    "skirt oil film while the skirt centre is over liner_bottom")
        self.resist("con_rods", f"piston_skirt{sfx}", S("FILM_BEARING") / S("k_oil_film")
                    / (m * _PI * S("PIN_DIA") * S("ROD_WIDTH") * _r("0.75")),
                    "small end: pin bearing oil film (small-end width 0.75 ROD_WIDTH)")
        self.surfaces_cylinder(c)

    def surfaces_cylinder(self, c: _Ctx):
        S, sfx, m, L = self.S, c.suffix, c.mult, c.length
        B = S("BORE")
        sf = self.surface
        # gas side: A_cyl,eff (Eq. 3.5)
        sf("gas_cylinder", f"head_deck{sfx}", m * (_PI / 4 * B ** 2 / sp.cos(S("VALVE_ANGLE") / 2)
                                                   - S("A_VALVE_FACES")),
           "pent-roof chamber (included angle VALVE_ANGLE) less the valve faces")
        sf("gas_cylinder", f"valve_intake{sfx}", m * S("NUM_IN_VALVE") * _PI / 4 * S("IN_VALVE_DIA") ** 2)
        sf("gas_cylinder", f"valve_exhaust{sfx}", m * S("NUM_EX_VALVE") * _PI / 4 * S("EX_VALVE_DIA") ** 2)
        sf("gas_cylinder", f"piston_crown{sfx}", m * _PI / 4 * B ** 2)
        for part in ("top", "mid", "bottom"):
            sf("gas_cylinder", f"liner_{part}{sfx}", m * _PI * B * S(f"EXPO_{part.upper()}"),
               f"bore of liner_{part} times its time-weighted exposed length (Eq. 3.5)")
        # ports (A_pt of Eq. 3.4)
        sf("exhaust_port", f"head_exhaust{sfx}", m * 2 * (S("A2EX") + S("B2EX")) * S("EX_PORT_LENGTH"))
        sf("exhaust_port", f"valve_exhaust{sfx}", m * S("NUM_EX_VALVE") * _PI / 4 * S("EX_VALVE_DIA") ** 2,
           "backs of the exhaust valve heads")
        sf("intake_port", f"head_intake{sfx}", m * 2 * (S("A2IN") + S("B2IN")) * S("IN_PORT_LEN"))
        sf("intake_port", f"valve_intake{sfx}", m * S("NUM_IN_VALVE") * _PI / 4 * S("IN_VALVE_DIA") ** 2,
           "backs of the intake valve heads")
        # coolant jacket
        sf("coolant_block", f"liner_top{sfx}", c.p_cyl * (S("Z_LINER_TOP") - S("DECK_TH")))
        sf("coolant_block", f"liner_mid{sfx}", c.p_cyl * S("H_liner_mid"))
        sf("coolant_block", f"liner_bottom{sfx}", c.p_cyl * (S("Z_JACKET_BOTTOM") - S("Z_LINER_MID")))
        sf("coolant_block", f"jacket_wall{sfx}", c.p_in * S("COOL_LEN"))
        sf("coolant_block", f"block_deck{sfx}", (c.p_cyl + c.p_in) / 2 * S("COOL_TH"), "deck underside")
        sf("coolant_head", f"head_deck{sfx}", L * S("HEAD_WIDTH") - m * S("A_VALVE_BOSSES"),
           "top of the fire deck less the seat and port bosses")
        pw = 4 * S("PORT_WALL_TH")
        sf("coolant_head", f"head_intake{sfx}", m * 2 * (S("A2IN") + S("B2IN") + pw) * S("IN_PORT_LEN"),
           "outside of the intake port walls")
        sf("coolant_head", f"head_exhaust{sfx}", m * 2 * (S("A2EX") + S("B2EX") + pw) * S("EX_PORT_LENGTH"),
           "outside of the exhaust port walls")
        # ambient (outboard ends only in multi mode)
        sf("ambient", f"jacket_wall{sfx}", c.p_out * S("COOL_LEN"))
        sf("ambient", f"block_deck{sfx}", c.p_out * S("DECK_TH"))
        sf("ambient", f"head_deck{sfx}", (2 * L + c.ends * S("HEAD_WIDTH")) * S("HEAD_DECK_TH"))
        for side, a2, b2 in (("intake", "A2IN", "B2IN"), ("exhaust", "A2EX", "B2EX")):
            sf("ambient", f"head_{side}{sfx}", L * S("H_PORT_ZONE") - m * S(a2) * S(b2)
               + c.ends * S("HEAD_WIDTH") / 2 * S("H_PORT_ZONE"), "side face less the manifold flange openings")
        # crankcase
        sf("crankcase_mist", f"liner_bottom{sfx}", m * _PI * B * S("CCX_BOTTOM")
           + c.p_cyl * sp.Max(S("LINER_LEN") - S("Z_JACKET_BOTTOM"), 0),
           "bore open below the skirt (time-weighted) and the barrel below the jacket")
        sf("crankcase_mist", f"piston_skirt{sfx}", m * _PI * (B - 2 * S("SKIRT_TH")) * S("H_SKIRT"),
           "inside of the skirt")
        sf("piston_underside", f"piston_crown{sfx}", m * _PI * (S("R_BORE") - S("RING_BELT_TH")) ** 2,
           "underside of the crown inside the ring belt (the jet target)")

    def shared(self):
        S = self.S
        kb = self.k("block")
        single = self.mode == "single" or int(self.d.num_cyl) == 1
        ends = S("CC_PERIM")
        self.solid("crankcase_upper", [(ends * S("H_CC_UPPER") * S("CC_WALL_TH"), "block")], "block",
                   "upper crankcase walls: jacket bottom to crank centre (the CVH galleries run here)")
        self.solid("crankcase_lower", [(ends * S("H_CC_LOWER") * S("CC_WALL_TH"), "block")], "block",
                   "lower crankcase walls below the crank centre")
        self.solid("gallery_rail", [((S("GAL_RAIL") ** 2 - _PI / 4 * S("MAIN_GAL_DIA") ** 2) * S("MAIN_GAL_LEN"),
                                     "block")], "block", "boss of the main oil gallery beneath the jacket")
        pan = S("BLOCK_LEN") * S("CC_WIDTH") + 2 * (S("BLOCK_LEN") + S("CC_WIDTH")) * S("PAN_DEPTH")
        self.solid("oil_pan", [(pan * S("PAN_TH"), "aluminium")], "oil_pan", "oil pan (cast aluminium)")
        L, H = S("BLOCK_LEN"), S("H_CAM_ZONE")
        gear = (S("NUM_IN_VALVE") * S("IN_VALVE_DIA") ** 3 + S("NUM_EX_VALVE") * S("EX_VALVE_DIA") ** 3) / 5
        self.solid("cam_carrier", [(S("CAM_SOLIDITY") * L * S("HEAD_WIDTH") * H, "head"),
                                   (S("NUM_CAMS") * _PI / 4 * S("CAM_DIA") ** 2 * L, "cast_iron"),
                                   (S("NUM_CYL") * gear, "steel")], "head",
                   "cam zone of the head with the camshafts and valve gear (buckets, springs: d^3/5 per valve)")
        self.solid("con_rods", [(S("NUM_CYL") * _r("0.054") * S("CON_ROD") * S("BORE") ** 2, "steel")], "crank",
                   "connecting rods (template 0.054 CON_ROD BORE^2 each, about 0.5 kg for VIPER)")
        D, Lp = S("CRANKPIN_DIA"), S("CRANKPIN_LEN")
        self.solid("crankshaft", [(S("SF_CRANKSHAFT") * S("NUM_WEBS") * _PI * S("WEB_R") ** 2 * S("WEB_TH")
                                   + S("NUM_CYL") * _PI / 4 * D ** 2 * Lp
                                   + _PI / 4 * (_r("0.45") * S("BORE")) ** 2 * _r("0.6") * S("BORE")
                                   + _PI / 4 * S("BORE") ** 2 * _r("0.15") * S("BORE"), "cast_iron")], "crank",
                   "crankshaft less the main journals: webs with counterweights, crankpins, nose (0.45 x 0.6 "
                   "BORE) and flange (1 x 0.15 BORE)")
        front = S("HEAD_HEIGHT") + S("CRANK_DEPTH") + S("H_CC_LOWER")
        self.T("H_FRONT", front, "m", "height of the engine's front face, pan rail to cam-cover face")
        self.solid("timing_cover", [(S("CC_WIDTH") * S("H_FRONT") * S("COVER_TH"), "aluminium")], "block",
                   "timing (front) cover over the chain drive, oil-splashed inside")
        self.conduct("timing_cover", "crankcase_upper", (2 * S("H_CC_UPPER") + S("CC_WIDTH")) * S("COVER_TH"),
                     S("H_FRONT") / 4, S("H_CC_UPPER") / 2, self.k("aluminium"), kb, "bolted flange on the block")
        self.conduct("timing_cover", "cam_carrier", (2 * H + S("HEAD_WIDTH")) * S("COVER_TH"), S("H_FRONT") / 4,
                     H / 2, self.k("aluminium"), self.k("head"), "bolted flange on the head")
        self.conduct("crankcase_upper", "crankcase_lower", ends * S("CC_WALL_TH"), S("H_CC_UPPER") / 2,
                     S("H_CC_LOWER") / 2, kb, kb)
        self.conduct("crankcase_lower", "oil_pan", ends * S("PAN_TH"), S("H_CC_LOWER") / 2, S("PAN_DEPTH") / 2,
                     kb, self.k("aluminium"), "pan flange")
        self.conduct("gallery_rail", "crankcase_upper", S("GAL_RAIL") * S("MAIN_GAL_LEN"), S("GAL_RAIL") / 2,
                     S("H_CC_UPPER") / 2, kb, kb)
        R_pin = S("FILM_BEARING") / S("k_oil_film") / (S("NUM_CYL") * _PI * D * Lp)
        if self.big_end_film is None:
            self.resist("con_rods", "crankshaft", R_pin, "big ends: crankpin oil film")
        else:
            # the caller's oil node is the crankpin films: rods and pins reach it across half a film each,
            # as the main bearing film reaches shell and journal (Eq. 5.17)
            half = self.P("R_big_end_film_half", R_pin / 2, "K/W", "big-end oil film to the con-rod eyes, and "
                          "to the crankpins: half the crankpin film's conduction resistance")
            self.g.resistance(self.name("con_rods_to_big_end_film"), self.node("con_rods"), self.big_end_film,
                              half, group="oil", description="big ends: con-rod eye to the crankpin oil film")
            self.g.resistance(self.name("crankpins_to_big_end_film"), self.node("crankshaft"), self.big_end_film,
                              half, group="oil", description="big ends: crankpin to its oil film")
        for r in ("crankcase_upper", "crankcase_lower", "gallery_rail", "oil_pan", "cam_carrier", "con_rods",
                  "crankshaft", "timing_cover"):
            self.role(r, r)
        self.role("main_gallery_wall", "gallery_rail")
        self.role("cvh_gallery_wall", "crankcase_upper")
        self.role("head_gallery_wall", "cam_carrier")
        sf = self.surface
        if single or int(self.d.num_bearings) < 2:
            sf("ambient", "crankcase_upper", ends * S("H_CC_UPPER"))
            sf("ambient", "crankcase_lower", ends * S("H_CC_LOWER"))
        else:
            # the rear end bulkhead (:meth:`bearing`, end="rear") is that part of the crankcase's rear wall and
            # carries its ambient face: the walls keep the rest (the engine's ambient area is unchanged)
            Rh, R2, Rc = S("R_HOUSING"), S("R_PLATE_OUTER"), S("R_CARRIER")
            sf("ambient", "crankcase_upper", ends * S("H_CC_UPPER") - _PI / 2 * (R2 ** 2 - Rh ** 2),
               "walls and ends, less the rear bulkhead's plates (their outer faces are its own ambient area)")
            sf("ambient", "crankcase_lower", ends * S("H_CC_LOWER") - _PI / 2 * (Rc ** 2 - Rh ** 2),
               "walls and ends, less the rear bearing cap (its outer face is its own ambient area)")
        sf("ambient", "cam_carrier", 2 * L * H + L * S("HEAD_WIDTH") + 2 * S("HEAD_WIDTH") * H,
           "sides, ends and (under the cam cover) top of the cam zone")
        sf("ambient", "timing_cover", S("CC_WIDTH") * S("H_FRONT"), "outer face of the front cover")
        sf("crankcase_mist", "timing_cover", S("CC_WIDTH") * S("H_FRONT"), "inner face (oil-splashed chain case)")
        sf("crankcase_mist", "crankcase_upper", ends * S("H_CC_UPPER"))
        sf("crankcase_mist", "crankcase_lower", ends * S("H_CC_LOWER"))
        sf("crankcase_mist", "con_rods", S("NUM_CYL") * 2 * S("CON_ROD") * S("ROD_WIDTH"))
        sf("crankcase_mist", "crankshaft", S("NUM_WEBS") * (2 * _PI * S("WEB_R") ** 2
                                                            + 2 * _PI * S("WEB_R") * S("WEB_TH")))
        sf("valvetrain", "cam_carrier", L * S("HEAD_WIDTH") + S("NUM_CAMS") * _PI * S("CAM_DIA") * L,
           "carrier floor and bucket bores, and the camshafts")
        sf("sump_pan", "oil_pan", pan, "oil pan exterior (bottom and sides)")
        sf("sump_oil", "oil_pan", L * S("CC_WIDTH") + 2 * (L + S("CC_WIDTH")) * S("H_SUMP_OIL"),
           "pan wetted by the sump oil")
        sf("main_gallery", "gallery_rail", _PI * S("MAIN_GAL_DIA") * S("MAIN_GAL_LEN"))
        sf("head_gallery", "cam_carrier", S("NUM_HEAD_GAL") * _PI * S("HEAD_GAL_DIA") * S("HEAD_GAL_LEN"))
        return single

    def bearing(self, sfx: str, m, end: str | None = None):
        """A main bearing assembly (Section 5.6, Table 5.4): ``m`` bearings lumped (``NUM_BEARINGS`` in single mode).

        ``end`` is None for an inboard bulkhead (multi mode) and for the representative bearing (single mode):
        both faces of every support plate and of the cap look into the crankcase and are wetted by the mist
        (Eq. 3.20). In multi mode the first and last bulkheads are the engine's end walls, and only their
        inner faces are in the crankcase:

        - ``"front"`` (bearing 1, timing end): the outer face of each plate and of the cap looks into the
          chain case and across it onto the timing cover (surface kind ``timing_case``; the caller links it
          to the timing cover);
        - ``"rear"`` (bearing NUM_BEARINGS, flywheel end): the outer faces are the rear face of the block,
          open to ambient (surface kind ``ambient``, 10 W/(m^2 K), Section 3.8), in place of the part of
          the crankcase walls' rear end (:meth:`shared`) that the bulkhead is.

        One face of a quarter-annulus plate is pi/4 (r_out^2 - r_in^2), of the half-annulus cap
        pi/2 (R_CARRIER^2 - R_HOUSING^2) [m^2].
        """
        S = self.S
        W, Rh, R1, R2, Rc = S("W_BULKHEAD"), S("R_HOUSING"), S("R_PLATE_INNER"), S("R_PLATE_OUTER"), S("R_CARRIER")
        D, Lb = S("BRG_DIA"), S("BRG_LEN")
        kb, ks, kj = self.k("block"), self.k("bearing_shell"), self.k("cast_iron")
        for side in ("intake", "exhaust"):
            self.solid(f"outer_plate_{side}{sfx}", [(m * _PI / 4 * (R2 ** 2 - R1 ** 2) * W, "block")], "bearings",
                       f"outer bearing support plate, {side} side (Table 5.4)")
            self.solid(f"inner_plate_{side}{sfx}", [(m * _PI / 4 * (R1 ** 2 - Rh ** 2) * W, "block")], "bearings",
                       f"inner bearing support plate, {side} side (Table 5.4)")
        self.solid(f"bearing_carrier{sfx}", [(m * _PI / 2 * (Rc ** 2 - Rh ** 2) * W, "block")], "bearings",
                   "bearing carrier: the main bearing cap (Table 5.4)")
        self.solid(f"bearing_shell{sfx}", [(m * _PI * (Rh ** 2 - (D / 2) ** 2) * Lb, "bearing_shell")], "bearings",
                   "main bearing shell, bimetal (Table 5.4)")
        self.solid(f"journal{sfx}", [(m * _PI / 4 * D ** 2 * Lb, "cast_iron")], "bearings",
                   "main journal of the crankshaft (Table 5.4 'Main Bearing Shaft')")
        for r in ("outer_plate_intake", "outer_plate_exhaust", "inner_plate_intake", "inner_plate_exhaust",
                  "bearing_carrier", "bearing_shell", "journal"):
            self.role(r, f"{r}{sfx}", sfx)
        arc = _PI / 4  # quarter arc: a quadrant's centre lies 45 degrees from its edges
        for side in ("intake", "exhaust"):
            self.conduct(f"bearing_shell{sfx}", f"inner_plate_{side}{sfx}", m * _PI / 2 * Rh * Lb, S("SHELL_TH") / 2,
                         (R1 - Rh) / 2, ks, kb, "shell back into the bulkhead (upper half, one quadrant)")
            self.conduct(f"inner_plate_{side}{sfx}", f"outer_plate_{side}{sfx}", m * _PI / 2 * R1 * W,
                         (R1 - Rh) / 2, (R2 - R1) / 2, kb, kb, "radially through the bulkhead")
            self.conduct(f"inner_plate_{side}{sfx}", f"bearing_carrier{sfx}", m * (Rc - Rh) * W, arc * (R1 + Rh) / 2,
                         arc * (Rc + Rh) / 2, kb, kb, "across the cap joint")
            self.conduct(f"outer_plate_{side}{sfx}", "crankcase_upper", m * _PI / 2 * R2 * W, (R2 - R1) / 2,
                         S("H_CC_UPPER") / 2, kb, kb, "bulkhead into the crankcase walls")
        self.conduct(f"inner_plate_intake{sfx}", f"inner_plate_exhaust{sfx}", m * (R1 - Rh) * W,
                     arc * (R1 + Rh) / 2, arc * (R1 + Rh) / 2, kb, kb, "across the bulkhead's mid plane")
        self.conduct(f"outer_plate_intake{sfx}", f"outer_plate_exhaust{sfx}", m * (R2 - R1) * W,
                     arc * (R2 + R1) / 2, arc * (R2 + R1) / 2, kb, kb, "across the bulkhead's mid plane")
        self.conduct(f"bearing_shell{sfx}", f"bearing_carrier{sfx}", m * _PI * Rh * Lb, S("SHELL_TH") / 2,
                     (Rc - Rh) / 2, ks, kb, "shell back into the cap (lower half)")
        self.conduct(f"bearing_carrier{sfx}", "crankcase_lower", m * _PI * Rc * W, (Rc - Rh) / 2,
                     S("H_CC_LOWER") / 2, kb, kb, "cap into the lower crankcase (ladder)")
        self.conduct(f"journal{sfx}", "crankshaft", m * 2 * _PI / 4 * D ** 2, Lb / 4, S("WEB_TH") / 2, kj, kj,
                     "journal into the webs on both sides")
        sf = self.surface
        if end is None:  # an inboard bulkhead (or the representative one): crankcase on both sides
            for side in ("intake", "exhaust"):
                sf("crankcase_mist", f"outer_plate_{side}{sfx}", m * 2 * _PI / 4 * (R2 ** 2 - R1 ** 2),
                   "both faces of the plate")
                sf("crankcase_mist", f"inner_plate_{side}{sfx}", m * 2 * _PI / 4 * (R1 ** 2 - Rh ** 2),
                   "both faces of the plate")
            sf("crankcase_mist", f"bearing_carrier{sfx}", m * (2 * _PI / 2 * (Rc ** 2 - Rh ** 2) + _PI * Rc * W),
               "faces and underside of the cap")
        else:  # an end bulkhead: its inner face to the crankcase mist, its outer face out of the crankcase
            kind, what = (("timing_case", "outer face in the chain case, facing the timing cover") if end == "front"
                          else ("ambient", "outer face: the rear face of the block (flywheel side)"))
            for side in ("intake", "exhaust"):
                for plate, r_out, r_in in (("outer", R2, R1), ("inner", R1, Rh)):
                    node = f"{plate}_plate_{side}{sfx}"
                    face = self.Q(f"A_face_{node}", m * _PI / 4 * (r_out ** 2 - r_in ** 2), "m^2",
                                  f"one face of {self.node(node)}")
                    sf("crankcase_mist", node, face, "inner face of the end bulkhead's plate")
                    sf(kind, node, face, what)
            face = self.Q(f"A_face_bearing_carrier{sfx}", m * _PI / 2 * (Rc ** 2 - Rh ** 2), "m^2",
                          f"one face of {self.node('bearing_carrier' + sfx)}")
            sf("crankcase_mist", f"bearing_carrier{sfx}", face + m * _PI * Rc * W,
               "inner face and underside of the end cap")
            sf(kind, f"bearing_carrier{sfx}", face, what)
        sf("main_bearing", f"bearing_shell{sfx}", m * _PI * D * Lb, "shell face of the oil film")
        sf("main_bearing", f"journal{sfx}", m * _PI * D * Lb, "journal face of the oil film")

    def finish(self):
        S, lay = self.S, self.layout
        total = self.P("M_METAL", sp.Add(*lay.masses.values()), "kg", "total metal mass of the generated "
                       "structure")
        lay.volumes.update(coolant_block=S("V_COOL_BLOCK"), coolant_head=S("V_COOL_HEAD"),
                           coolant_aux=S("V_COOL_AUX"), coolant=S("V_COOLANT"), sump_oil=S("OIL_VOL"),
                           swept=S("V_SWEPT"), metal_mass=total)
        lay.lengths.update(main_gallery_length=S("MAIN_GAL_LEN"), main_gallery_diameter=S("MAIN_GAL_DIA"),
                           head_gallery_length=S("HEAD_GAL_LEN"), head_gallery_diameter=S("HEAD_GAL_DIA"),
                           head_gallery_count=S("NUM_HEAD_GAL"), coolant_hydraulic_diameter=S("D_COOL_HYD"),
                           jet_distance=S("JET_Z"), bearing_diameter=S("BRG_DIA"), bearing_length=S("BRG_LEN"),
                           crankpin_diameter=S("CRANKPIN_DIA"), crankpin_length=S("CRANKPIN_LEN"),
                           bore=S("BORE"), stroke=S("STROKE"))


def build_structure(graph: EngineGraph, dims: EngineDimensions, *, cylinders: str = "single",
                    prefix: str = "", big_end_film: str | None = None) -> Layout:
    """Add the engine's metal to ``graph`` from its main dimensions (PROGEN, thesis Section 3.2).

    Parameters
    ----------
    graph : EngineGraph
        The graph to add to (modified in place). If it has no swept-volume
        parameter yet, ``graph.displacement`` is set to the generated ``V_SWEPT``.
    dims : EngineDimensions
        Tables 3.1/3.2 variables, bearings, galleries and scaling factors.
    cylinders : str
        ``"single"`` (one representative cylinder standing for all, whole-engine
        totals; default) or ``"multi"`` (per-cylinder elements ``_c1`` .. and
        per-bearing assemblies ``_b1`` ..).
    prefix : str
        Put in front of every parameter, node and link name the generator creates.
    big_end_film : str, optional
        Name of the caller's oil node that stands for the big-end (crankpin) oil films. Given, the con-rods
        and the crankpins each reach that node across half the film's conduction resistance, so the
        big-end friction heat the oil cannot carry goes into the metal; not given, rods and pins exchange
        heat directly through the film.

    Returns
    -------
    Layout
        Node roles, surfaces (areas [m^2]), lengths [m], volumes [m^3] and masses
        [kg] as parameter symbols, for the caller to wire fluids and sources.

    Raises
    ------
    GraphError
        For an unknown mode or prefix, a name already in the graph, or dimensions
        that give a non-positive volume, area or distance (all such parameters
        are named).

    Notes
    -----
    Element energy balances are Eq. 3.1-3.2 (``rho c V dT/dt = sum Q``); element
    to element conduction is Eq. 3.3, ``Q = A dT/(dx_a/k_a + dx_b/k_b)``, where
    the thesis's "distance between the centres" is split into each element's
    own distance to the interface (see :class:`thermograph.graph.elements.Link`).
    Geometry, templates and the Table 5.4 bearing elements are described in the
    module docstring; every template ratio is written in the formula and
    description of its parameter.
    """
    if cylinders not in ("single", "multi"):
        raise GraphError(f"cylinders={cylinders!r}: expected 'single' or 'multi' (thesis Section 3.3)")
    if prefix and not valid_name(prefix + "x"):
        raise GraphError(f"prefix {prefix!r} does not make valid names (letters, digits, underscores)")
    if not isinstance(dims, EngineDimensions):
        raise GraphError(f"dims must be an EngineDimensions, not {type(dims).__name__}")
    b = _Builder(graph, dims, cylinders, prefix, big_end_film)
    b.dimensions()
    b.materials()
    b.templates()
    ctxs = b.contexts()
    single = b.shared()
    for c in ctxs:
        b.cylinder(c)
    if single:
        b.bearing("", b.S("NUM_BEARINGS"))
    else:
        nb = int(dims.num_bearings)
        for j in range(1, nb + 1):
            b.bearing(f"_b{j}", sp.Integer(1), "front" if j == 1 else "rear" if j == nb else None)
    b.finish()
    if graph.displacement is None:
        graph.displacement = b.name("V_SWEPT")
    _check_positive(graph, prefix)
    _check_oil_fits(graph, prefix)
    return b.layout


_POSITIVE = ("V_", "m_", "C_", "A_", "dx_", "dxa_", "dxb_", "R_", "H_", "EXPO_", "CCX_")


def _check_positive(graph: EngineGraph, prefix: str) -> None:
    """Every generated volume, mass, capacity, area, distance and resistance must be positive."""
    from thermograph.graph.parameters import resolve
    values = resolve(graph.parameters)
    bad = [f"{n} = {values[n]:.4g}" for n in values
           if n.startswith(prefix) and n[len(prefix):].startswith(_POSITIVE)
           and not (values[n] > 0 and math.isfinite(values[n]))]
    if bad:
        raise GraphError([f"the dimensions give a non-positive generated quantity: {b}" for b in bad]
                         + ["check the dimensions (a jacket shallower than the liner elements, a skirt "
                            "longer than the stroke allows ...) or the template formulas"],
                         location="build_structure")


def _check_oil_fits(graph: EngineGraph, prefix: str) -> None:
    """The sump oil OIL_VOL [m^3] must fit the oil pan, BLOCK_LEN x CC_WIDTH x PAN_DEPTH [m^3].

    The sump oil depth H_SUMP_OIL = OIL_VOL / (BLOCK_LEN CC_WIDTH) sets the oil-wetted pan area (sump_oil
    surface); at or above PAN_DEPTH the oil would stand in the crankcase, where the model has no wetted area
    for it. The VIPER's 4.5 l fills 47 % of its 9.7 l pan.
    """
    from thermograph.graph.parameters import resolve
    v = resolve(graph.parameters)
    n = lambda name: v[prefix + name]  # noqa: E731
    pan = n("BLOCK_LEN") * n("CC_WIDTH") * n("PAN_DEPTH")
    if not n("H_SUMP_OIL") < n("PAN_DEPTH"):
        raise GraphError(f"OIL_VOL = {n('OIL_VOL') * 1e3:.3g} l does not fit the oil pan: it holds BLOCK_LEN x "
                         f"CC_WIDTH x PAN_DEPTH = {n('BLOCK_LEN'):.4g} x {n('CC_WIDTH'):.4g} x {n('PAN_DEPTH'):.4g} "
                         f"m = {pan * 1e3:.3g} l (sump oil depth H_SUMP_OIL {n('H_SUMP_OIL'):.4g} m, pan depth "
                         f"{n('PAN_DEPTH'):.4g} m); give a smaller OIL_VOL (in m^3, --set OIL_VOL=...)",
                         location="OIL_VOL")


__all__ = ["Layout", "SURFACE_KINDS", "build_structure"]
