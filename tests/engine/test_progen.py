"""PROGEN-like structure generator: dimensions, materials, elements, links, layouts.

Reference values are the thesis's Table 5.4 (bearing elements), hand calculations
written out in the comments, an independent crank-angle quadrature of the liner
exposure, and consistency between the single- and multi-cylinder layouts of the
same engine.
"""

import math
import re

import numpy as np
import pytest
import sympy as sp

from thermograph.engine import materials as mat
from thermograph.engine.dimensions import VIPER_DIMENSIONS, EngineDimensions
from thermograph.engine.progen import build_structure
from thermograph.errors import GraphError
from thermograph.graph import EngineGraph
from thermograph.graph.parameters import resolve

V = VIPER_DIMENSIONS


def _build(dims=V, **kw):
    g = EngineGraph("viper")
    layout = build_structure(g, dims, **kw)
    return g, layout


@pytest.fixture(scope="module")
def viper():
    g, layout = _build()
    return g, layout, resolve(g.parameters)


def _num(expr, vals):
    return float(sp.sympify(expr).xreplace({sp.Symbol(k, real=True): v for k, v in vals.items()}))


def _check_positive(g, layout, vals):
    """Every element volume/mass/capacity and every link area, distance, resistance is > 0."""
    bad = []
    for n in layout.masses:
        for q in (layout.element_volumes[n], layout.masses[n], layout.capacities[n]):
            if not _num(q, vals) > 0:
                bad.append(f"{n}: {q}")
    for lk in g.links.values():
        for k in ("area", "dx", "dx_a", "dx_b", "k_a", "k_b", "R"):
            if k in lk.params and not _num(lk.params[k], vals) > 0:
                bad.append(f"{lk.name}.{k}")
    for kind, items in layout.surfaces.items():
        for n, a in items:
            if not _num(a, vals) > 0:
                bad.append(f"{kind} {n}")
    return bad


# --- Table 5.4 -----------------------------------------------------------------------

TABLE_5_4 = {  # element: (volume per bearing [m^3], rho [kg/m^3], cp [J/(kg K)], k [W/(m K)])
    "outer_plate_intake": (1.3e-4, 2660, 871, 162), "outer_plate_exhaust": (1.3e-4, 2660, 871, 162),
    "inner_plate_intake": (6.3e-5, 2660, 871, 162), "inner_plate_exhaust": (6.3e-5, 2660, 871, 162),
    "bearing_carrier": (8.6e-5, 2660, 871, 162), "bearing_shell": (4.16e-6, 8700, 420, 26),
    "journal": (3.82e-5, 7570, 460, 54),
}


@pytest.mark.parametrize("node", list(TABLE_5_4))
def test_bearing_elements_reproduce_table_5_4(viper, node):
    g, layout, vals = viper
    vol, rho, cp, k = TABLE_5_4[node]
    nb = vals["NUM_BEARINGS"]
    assert nb == 5  # public: five main bearings; single mode holds all five
    # volumes from the dimensions (templates chosen for VIPER) within 1 % of Table 5.4
    assert _num(layout.element_volumes[node], vals) / nb == pytest.approx(vol, rel=0.01)
    # materials: mass / volume and capacity / mass give back Table 5.4's density and cp
    m, C = _num(layout.masses[node], vals), _num(layout.capacities[node], vals)
    assert m / _num(layout.element_volumes[node], vals) == pytest.approx(rho, rel=1e-12)
    assert C / m == pytest.approx(cp, rel=1e-12)
    # and the conductivity its links use is Table 5.4's
    ks = {_num(lk.params["k_a" if lk.a == node else "k_b"], vals)
          for lk in g.links.values() if lk.kind == "conduction" and node in (lk.a, lk.b)}
    assert ks == {k}


def test_journal_volume_is_the_public_journal():
    # pi/4 * 0.052^2 * 0.018 = 3.8227e-5 m^3 per journal (52 mm public, 18 mm Table 5.1) = Table 5.4's 3.82e-5
    assert math.pi / 4 * V.brg_dia ** 2 * V.brg_len == pytest.approx(3.82e-5, rel=1e-3)


def test_material_constants_have_their_sources():
    assert (mat.ALUMINIUM.density, mat.ALUMINIUM.cp, mat.ALUMINIUM.k) == (2660.0, 871.0, 162.0)   # Table 5.4
    assert (mat.CAST_IRON.density, mat.CAST_IRON.cp, mat.CAST_IRON.k) == (7570.0, 460.0, 54.0)    # Table 5.4
    assert (mat.BEARING_SHELL.density, mat.BEARING_SHELL.cp, mat.BEARING_SHELL.k) == (8700.0, 420.0, 26.0)
    assert "bimetal" in mat.BEARING_SHELL.source
    assert mat.by_code(1) is mat.ALUMINIUM and mat.by_code(2) is mat.CAST_IRON  # Table 3.1 codes
    with pytest.raises(GraphError, match="BLK_MAT = 3: expected 1 .aluminium alloy. or 2 .cast iron."):
        mat.by_code(3, "BLK_MAT")


# --- positivity, validation, variants ------------------------------------------------

@pytest.mark.parametrize("bore, stroke", [(1, 1), (1.2, 1), (0.8, 1), (1, 1.2), (1, 0.8), (1.2, 1.2), (0.8, 0.8)])
def test_positive_volumes_areas_distances_for_bore_stroke_variants(viper, bore, stroke):
    g, layout, vals = viper
    # the workbook route: edit BORE/STROKE in the generated graph, resolve the formulas again
    g2 = g.with_parameters(BORE=V.bore * bore, STROKE=V.stroke * stroke)
    v2 = resolve(g2.parameters)
    assert _check_positive(g2, layout, v2) == []
    g2.validate()
    # the generator route: generate from scaled dimensions (runs its own positivity check)
    g3, lay3 = _build(V.scaled(bore, stroke))
    g3.validate()
    assert resolve(g3.parameters)["M_METAL"] == pytest.approx(v2["M_METAL"], rel=1e-12)


def test_editing_bore_changes_areas_as_the_formulas_say(viper):
    g, layout, vals = viper
    v2 = resolve(g.with_parameters(BORE=0.1).parameters)
    # axial conduction area of the cylinder walls, 4 cylinders, wall 6 mm:
    # 4 pi ((0.05 + 0.006)^2 - 0.05^2) = 4 pi (0.003136 - 0.0025) = 7.9922e-3 m^2 (VIPER: 7.0493e-3)
    assert v2["A_liner_top_to_liner_mid"] == pytest.approx(4 * math.pi * 0.000636, rel=1e-12)
    assert vals["A_liner_top_to_liner_mid"] == pytest.approx(4 * math.pi * (0.04975 ** 2 - 0.04375 ** 2), rel=1e-12)
    # crown face: 4 pi/4 0.1^2 = 0.0314159 m^2; swept volume 4 pi/4 0.1^2 0.0831 = 2.6107e-3 m^3
    assert v2["A_gas_piston_crown"] == pytest.approx(math.pi * 0.01, rel=1e-12)
    assert v2["V_SWEPT"] == pytest.approx(math.pi * 0.01 * 0.0831, rel=1e-12)
    assert vals["V_SWEPT"] == pytest.approx(1.999e-3, rel=1e-3)  # public: 1999 cc
    # the block length is (NUM_CYL + 1/2) BORE_SPACE: a wider bore alone leaves it unchanged
    assert v2["BLOCK_LEN"] == vals["BLOCK_LEN"] == pytest.approx(4.5 * 0.096)


def test_editing_a_material_code_switches_the_properties(viper):
    g, layout, vals = viper
    assert vals["rho_block"] == 2660 and vals["k_liner"] == 54  # aluminium block, cast-iron liners
    v2 = resolve(g.with_parameters(BLK_MAT=2).parameters)
    assert v2["rho_block"] == 7570 and v2["k_block"] == 54
    # a cast-iron crankcase is 7570/2660 times heavier (same volume)
    assert v2["m_crankcase_upper"] / vals["m_crankcase_upper"] == pytest.approx(7570 / 2660)


# --- gas-side exposure (Eq. 3.5) -----------------------------------------------------

def test_liner_exposure_matches_a_crank_angle_quadrature(viper):
    g, layout, vals = viper
    S = vals["STROKE"]
    # independent: crank angle uniform over the cycle, crown depth x = S/2 (1 - cos theta);
    # a point of the bore at depth z sees gas while x > z; integrate the exposed share over z.
    theta = (np.arange(200000) + 0.5) / 200000 * 2 * np.pi
    x = np.sort(S / 2 * (1 - np.cos(theta)))

    def exposed_length(z0, z1, n=4001):
        z = np.linspace(z0, z1, n)
        share = 1 - np.searchsorted(x, z) / x.size
        return np.trapezoid(share, z)

    zt, zm, L = vals["Z_LINER_TOP"], vals["Z_LINER_MID"], vals["LINER_LEN"]
    assert vals["EXPO_TOP"] == pytest.approx(exposed_length(0, zt), rel=2e-4)
    assert vals["EXPO_MID"] == pytest.approx(exposed_length(zt, zm), rel=2e-4)
    assert vals["EXPO_BOTTOM"] == pytest.approx(exposed_length(zm, L), rel=2e-3)
    # the mean exposed liner is half the stroke, so A_cyl,eff = 2 pi B^2/4 + pi B S/2 + roof excess
    assert vals["EXPO_TOP"] + vals["EXPO_MID"] + vals["EXPO_BOTTOM"] == pytest.approx(S / 2, rel=1e-12)
    # ring pack over the TDC third: share of crank angle with x < S/3 = acos(1/3)/pi = 0.39183
    assert vals["W_TDC"] == pytest.approx(np.mean(x < S / 3), abs=1e-4)
    assert vals["W_TDC"] == pytest.approx(0.391827, abs=1e-6)


def test_gas_and_port_surfaces(viper):
    g, layout, vals = viper
    B = V.bore
    gas = {n: _num(a, vals) for n, a in layout.surfaces["gas_cylinder"]}
    assert set(gas) == {"head_deck", "valve_intake", "valve_exhaust", "piston_crown", "liner_top", "liner_mid",
                        "liner_bottom"}
    # pent roof of 40 deg included angle: 4 pi/4 B^2 / cos(20 deg) = 0.025596 m^2 less the valve faces;
    # the valve faces return in the valve elements, so head + valves = the roof
    roof = 4 * math.pi / 4 * B ** 2 / math.cos(math.radians(20))
    assert gas["head_deck"] + gas["valve_intake"] + gas["valve_exhaust"] == pytest.approx(roof, rel=1e-12)
    assert gas["valve_intake"] == pytest.approx(4 * 2 * math.pi / 4 * 0.035 ** 2, rel=1e-12)
    # exhaust port walls 4 x 2 (26 + 34 mm) x 65 mm = 0.0312 m^2
    exh = dict((n, _num(a, vals)) for n, a in layout.surfaces["exhaust_port"])
    assert exh["head_exhaust"] == pytest.approx(4 * 2 * 0.060 * 0.065, rel=1e-12)


# --- layout contents -------------------------------------------------------------------

ROLES = ["liner_top", "liner_mid", "liner_bottom", "piston_crown", "ring_belt", "piston_skirt", "head_deck",
         "head_intake", "head_exhaust", "valve_intake", "valve_exhaust", "cam_carrier", "block_deck",
         "crankcase_upper", "crankcase_lower", "outer_plate_intake", "outer_plate_exhaust", "inner_plate_intake",
         "inner_plate_exhaust", "bearing_carrier", "bearing_shell", "journal", "main_gallery_wall",
         "cvh_gallery_wall", "head_gallery_wall"]
KINDS = ["gas_cylinder", "exhaust_port", "intake_port", "coolant_block", "coolant_head", "ambient",
         "crankcase_mist", "piston_underside", "valvetrain", "sump_pan", "head_gallery", "main_gallery"]


def test_layout_names_the_roles_surfaces_and_lengths(viper):
    g, layout, vals = viper
    for r in ROLES:
        assert layout.nodes[r] in g.nodes, r
    assert layout.nodes["main_gallery_wall"] == "gallery_rail"      # beneath the jacket, Section 5.3
    assert layout.nodes["cvh_gallery_wall"] == "crankcase_upper"    # CVH galleries in the crankcase walls
    assert layout.nodes["head_gallery_wall"] == "cam_carrier"
    for kind in KINDS:
        assert layout.surfaces[kind] and all(n in g.nodes for n, _ in layout.surfaces[kind]), kind
    # the jet target is not also a mist surface (the caller wires one or the other)
    assert "piston_crown" not in {n for n, _ in layout.surfaces["crankcase_mist"]}
    L = {k: _num(v, vals) for k, v in layout.lengths.items()}
    # rectangular jacket passage 7 x 95 mm: D_h = 4A/P = 2 * 0.007 * 0.095 / 0.102 = 0.0130392 m
    assert L["coolant_hydraulic_diameter"] == pytest.approx(2 * 0.007 * 0.095 / 0.102, rel=1e-12)
    assert L["main_gallery_length"] == 0.38  # thesis Section 2.4.2: 380 mm, representative of VIPER
    # jet 0.1 B below the bore end (83.1 + 51 mm) to the crown underside at mid-stroke (41.55 + 8.75 mm):
    # 134.1 + 8.75 - 41.55 - 8.75 = 92.55 mm
    assert L["jet_distance"] == pytest.approx(0.09255, rel=1e-9)
    vol = {k: _num(v, vals) for k, v in layout.volumes.items()}
    assert vol["coolant"] == pytest.approx(vol["coolant_block"] + vol["coolant_head"] + vol["coolant_aux"])
    # block jacket: 7 mm x 95 mm x mean perimeter of (0.8886 m cylinder side, 0.9336 m outer wall)
    p_cyl = 6 * 0.096 + 2 * math.pi * 0.04975
    p_out = 6 * 0.096 + 2 * math.pi * 0.05675
    assert vol["coolant_block"] == pytest.approx(0.007 * 0.095 * (p_cyl + p_out) / 2, rel=1e-12)
    assert g.displacement == "V_SWEPT"


def test_total_metal_mass_is_plausible(viper):
    g, layout, vals = viper
    total = vals["M_METAL"]
    assert total == pytest.approx(sum(_num(m, vals) for m in layout.masses.values()), rel=1e-12)
    crank = vals["m_crankshaft"] + vals["m_journal"]
    # thesis Section 5.6: the crankshaft "accounts for around a fifth of the total engine"
    assert 0.15 < crank / total < 0.25
    # public: 149 kg dry mass of the dressed engine (manifolds, turbocharger, flywheel and
    # ancillaries included, all outside PROMETS, Section 3.4): the structure is well below it
    assert 40.0 < total < 0.6 * 149.0
    # one aluminium piston (no pin, no rings): public service data for an 87.5 mm bore piston
    # (Chrysler 2.4, 66 mm tall) give 345-355 g; the 51 mm tall VIPER piston is lighter
    al = (vals["m_piston_crown"] + vals["V_ring_belt_piston"] * 2660 + vals["V_piston_skirt_piston"] * 2660) / 4
    assert 0.25 < al < 0.36


def test_compiles_and_a_heated_crown_gives_a_field_falling_to_the_crankcase():
    from thermograph.compile import compile_graph
    from thermograph.simulate import steady_state
    g = EngineGraph("viper_structure")
    T_amb = g.input("T_amb")
    layout = build_structure(g, V)
    g.boundary("ambient", T_amb)
    h = g.parameter("h_ambient", 10.0, "W/(m^2 K)", "thesis Section 3.8: 10 W/m2K to ambient")
    for n, a in layout.surfaces["ambient"]:
        g.convection(f"{n}_to_ambient", n, "ambient", area=a, h=h)
    g.source("crown_heat", 500.0, layout.nodes["piston_crown"])
    model = compile_graph(g)
    x, _ = steady_state(model, np.array([298.15]), np.array(model.switch_initial))
    T = dict(zip(model.states, x))
    chain = ["piston_crown", "ring_belt", "liner_mid", "crankcase_upper", "crankcase_lower"]
    temps = [T[layout.nodes[r]] for r in chain]
    assert all(a > b for a, b in zip(temps, temps[1:])), dict(zip(chain, temps))
    assert max(T, key=T.get) == "piston_crown" and min(T.values()) > 298.15
    # all 500 W leave through the ambient convection at steady state
    vals = resolve(g.parameters)
    lost = sum(10.0 * _num(a, vals) * (T[n] - 298.15) for n, a in layout.surfaces["ambient"])
    assert lost == pytest.approx(500.0, rel=1e-6)


# --- multi-cylinder --------------------------------------------------------------------

def test_multi_cylinder_layout():
    g1, l1 = _build()
    g4, l4 = _build(cylinders="multi")
    g4.validate()
    v1, v4 = resolve(g1.parameters), resolve(g4.parameters)
    n1, n4 = len(g1.state_nodes()), len(g4.state_nodes())
    assert 3.0 < n4 / n1 < 4.5        # "about 4x the states": 95 vs 28
    assert l4.groups["liner_mid"] == [f"liner_mid_c{i}" for i in range(1, 5)]
    assert l4.groups["journal"] == [f"journal_b{j}" for j in range(1, 6)]
    # inboard cylinders are adiabatic to their neighbours: no link joins two cylinders' elements
    def cyl(node):
        m = re.search(r"_c(\d+)$", node)
        return m and m.group(1)
    joined = [lk.name for lk in g4.links.values() if cyl(lk.a) and cyl(lk.b) and cyl(lk.a) != cyl(lk.b)]
    assert joined == []
    assert sum(1 for lk in g4.links.values() if cyl(lk.a) == "1" and cyl(lk.b) == "1") > 20
    # outboard slices carry the end faces: more ambient area than an inboard one
    amb = {n: _num(a, v4) for n, a in l4.surfaces["ambient"]}
    assert amb["head_intake_c1"] > amb["head_intake_c2"] and amb["head_intake_c4"] == amb["head_intake_c1"]
    assert amb["jacket_wall_c2"] == pytest.approx(2 * 0.096 * 0.095)  # two straight sides, 96 mm each
    # the same engine either way: total mass and every kind of surface add up to the single-mode totals, but
    # for the end bulkheads' outer faces (the engine's end walls), which leave the crankcase mist: one face of
    # the plates pi/2 (R2^2 - Rh^2) and of the cap pi/2 (Rc^2 - Rh^2), R2 = 2.02 x 52 mm, Rc = 1.06 x 52 mm,
    # Rh = 26 + 1.38 mm: 0.016154 + 0.003595 = 0.019749 m^2 per end
    face = math.pi / 2 * (0.10504 ** 2 - 0.02738 ** 2) + math.pi / 2 * (0.05512 ** 2 - 0.02738 ** 2)
    assert face == pytest.approx(0.019749, abs=1e-6)
    assert v4["M_METAL"] == pytest.approx(v1["M_METAL"], rel=1e-12)
    for kind in l1.surfaces:
        assert sum(_num(a, v4) for _, a in l4.surfaces[kind]) == pytest.approx(
            sum(_num(a, v1) for _, a in l1.surfaces[kind]) - (2 * face if kind == "crankcase_mist" else 0),
            rel=1e-12), kind
    # the front one faces the timing cover across the chain case, the rear one is the block's rear face: it
    # carries that part of the crankcase walls' ambient area (the engine's ambient area is unchanged, above)
    assert {n for n, _ in l4.surfaces["timing_case"]} == {f"{p}_plate_{s}_b1" for p in ("outer", "inner")
                                                          for s in ("intake", "exhaust")} | {"bearing_carrier_b1"}
    assert sum(_num(a, v4) for _, a in l4.surfaces["timing_case"]) == pytest.approx(face, rel=1e-9)
    assert sum(amb.get(n, 0) for n in g4.nodes if n.endswith("_b5")) == pytest.approx(face, rel=1e-9)
    assert not any(n.endswith(("_b1", "_b2", "_b3", "_b4")) for n in amb)
    mist = {n: _num(a, v4) for n, a in l4.surfaces["crankcase_mist"]}
    for part in ("outer_plate_intake", "inner_plate_exhaust"):  # one face at the ends, both inboard
        assert mist[f"{part}_b1"] == mist[f"{part}_b5"] == pytest.approx(mist[f"{part}_b3"] / 2, rel=1e-12)


# --- names, prefix, options, errors ------------------------------------------------------

def test_names_are_identifiers_unique_for_excel_and_prefixed(viper):
    from thermograph.graph.model import valid_name
    g, layout, vals = viper
    names = [*g.parameters, *g.nodes, *g.links]
    assert all(valid_name(n) for n in names)
    # Excel defined names are case-insensitive: no two names may differ only in case
    assert len({n.lower() for n in names}) == len(names)
    assert {"BORE", "STROKE", "NUM_CYL", "WALL_TH1", "COOL_LEN", "BORE_SPACE", "A2IN", "VALVE_ANGLE",
            "VT_CONFIG", "FOLLOWER_TYPE", "SF_CYL_WALL", "SF_CRANKSHAFT"} <= set(g.parameters)
    assert sum(n.startswith("SF_") for n in g.parameters) == 10
    gp, lp = _build(prefix="v_")
    assert all(n.startswith("v_") for n in [*gp.parameters, *gp.nodes, *gp.links])
    assert lp.nodes["liner_mid"] == "v_liner_mid" and gp.displacement == "v_V_SWEPT"
    gp.validate()


def test_unknown_values_use_templates_and_no_liner_is_all_block():
    d = V.replace(liner_th=-1, head_width=-1, in_valve_dia=-1, ex_valve_dia=-1, blk_mat=2)
    g, layout = _build(d)
    vals = resolve(g.parameters)
    # HEAD_WIDTH = 2.35 BORE = 0.205625 m; IN_VALVE_DIA = 0.40 BORE sqrt(2/2) = 0.035 m
    assert not g.parameters["HEAD_WIDTH"].value.is_Number
    assert vals["HEAD_WIDTH"] == pytest.approx(2.35 * 0.0875) and vals["IN_VALVE_DIA"] == pytest.approx(0.035)
    assert "V_liner_mid_liner" not in g.parameters
    assert vals["m_liner_mid"] / vals["V_liner_mid"] == pytest.approx(7570)  # cast-iron block, no liner
    g.validate()


def test_dimension_errors_name_the_variable():
    with pytest.raises(GraphError, match=r"LINER_MAT = 3: expected 1 \(aluminium alloy\) or 2"):
        V.replace(liner_mat=3)
    with pytest.raises(GraphError, match=r"BORE = -0.0875: expected a positive value \[m\]"):
        V.replace(bore=-0.0875)
    with pytest.raises(GraphError, match="LINER_TH = 0.006 m must be less than WALL_TH1"):
        V.replace(liner_th=0.006)
    with pytest.raises(GraphError, match="ring pack centre .* more than STROKE/3"):
        V.replace(ring1top=0.03)
    with pytest.raises(GraphError, match=r"VT_CONFIG = 6: expected a code 1..5"):
        V.replace(vt_config=6)
    with pytest.raises(GraphError, match="the value is in radians"):
        V.replace(valve_angle=40.0)
    assert isinstance(V, EngineDimensions) and V.sources["bore"].startswith("public data")


def test_build_errors():
    with pytest.raises(GraphError, match="cylinders='double': expected 'single' or 'multi'"):
        _build(cylinders="double")
    g, _ = _build()
    with pytest.raises(GraphError, match="duplicate name 'BORE'"):
        build_structure(g, V)  # a second structure needs its own prefix
    layout = build_structure(g, V, prefix="second_")
    assert layout.nodes["journal"] == "second_journal"
    # dimensions whose jacket stops above the mid-stroke element give a negative wetted area
    with pytest.raises(GraphError, match="non-positive generated quantity: A_coolant_liner_bottom"):
        _build(V.replace(cool_len=0.05))
