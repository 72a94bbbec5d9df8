"""Multi-cylinder mode: the end bulkheads are the engine's end walls (progen _Builder.bearing, end=...).

Inboard bulkheads have the crankcase mist on both faces; the first (timing end) looks with its outer face
across the chain case onto the timing cover, the last (flywheel end) is the rear face of the block, open to
ambient (Section 3.8, 10 W/(m^2 K)). The inboard bearings are then identical and the end ones cooler.
"""

import pytest

from thermograph.compile import compile_graph
from thermograph.engine.cycles import get_cycle
from thermograph.engine.generate import generate
from thermograph.simulate import Schedule, simulate

PARTS = ("outer_plate_intake", "inner_plate_exhaust", "bearing_carrier", "bearing_shell", "journal", "bearing_film")


def _warmup(graph):
    sched = Schedule.from_cycle(get_cycle("fixed:2000:30:1200"))
    sched.signals["T_amb"] = 293.15
    return simulate(compile_graph(graph), sched, start=293.15)


@pytest.fixture(scope="module")
def multi():
    return generate("viper", {"NUM_CYL": 4}, cylinders="multi")[0]


@pytest.fixture(scope="module")
def warm(multi):
    return _warmup(multi)


def test_end_bearings_run_cooler_than_the_inboard_ones(warm):
    r = warm
    T = r.final_temperatures()
    for p in PARTS:
        inner = [T[f"{p}_b{j}"] for j in (2, 3, 4)]
        # inboard bulkheads see the same crankcase, mist and film: identical by symmetry
        assert max(inner) - min(inner) < 1e-6, p
        # the end ones lose heat through their outer faces: the rear to ambient, the front to the timing cover
        assert T[f"{p}_b5"] < inner[0] and T[f"{p}_b1"] < inner[0], p
    # the outer support plates, largest faces (pi/4 (R2^2 - R1^2) each), show it most
    assert T["outer_plate_intake_b3"] - T["outer_plate_intake_b5"] > 0.3
    # each film's friction follows its own temperature (Eq. 4.5, viscosity ratio to the power 1): cooler, more
    fmep = {j: float(r.observables[f"FMEP:main_bearings_b{j}"][-1]) for j in (1, 3, 5)}
    assert fmep[5] > fmep[3] and fmep[1] > fmep[3]


def test_the_outer_faces_cool_the_end_bearings(multi, warm):
    # with the outer faces adiabatic (no ambient, no chain-case exchange) the end bulkheads differ from the
    # inboard ones only by the mist-wetted face they do not have (the mist is warmer than the bulkheads in a
    # warm-up, so that alone leaves them a little cooler); the outer faces' exchange cools them further
    T = warm.final_temperatures()
    T0 = _warmup(multi.with_parameters(h_ambient=0.0, h_chain_case=0.0)).final_temperatures()
    for p in ("outer_plate_intake", "inner_plate_exhaust", "bearing_carrier"):
        for end in ("b1", "b5"):
            assert T[f"{p}_b3"] - T[f"{p}_{end}"] > T0[f"{p}_b3"] - T0[f"{p}_{end}"], (p, end)


def test_one_film_per_bearing_adds_up_to_the_lumped_film(multi):
    import sympy as sp
    from thermograph.engine.viper import viper_engine
    single = viper_engine()
    films = [f"bearing_film_b{j}" for j in range(1, 6)]
    assert all(multi.nodes[f].kind == "film" for f in films) and "bearing_film" not in multi.nodes
    # each bearing 1/5 of the C_cb term (linear in n_b, Eq. 4.5) at its own film: at one film temperature
    # the five rows are the lumped row (NUM_BEARINGS = 5 is structural in multi mode)
    T = sp.Symbol("T_bearing_film", real=True)
    same = {sp.Symbol(f"T_{f}", real=True): T for f in films} | {sp.Symbol("NUM_BEARINGS", real=True): 5}
    total = sp.Add(*[multi.frictions[f"main_bearings_b{j}"].fmep for j in range(1, 6)]).subs(same)
    assert sp.simplify(total - single.frictions["main_bearings"].fmep.subs(same)) == 0
    for j, f in enumerate(films, start=1):
        assert multi.frictions[f"main_bearings_b{j}"].heat_to == {f: 1}
        assert multi.links[f"film_to_journal_journal_b{j}"].a == f
    # the oil: every film fed a fifth of the main-bearing and big-end flows from the main gallery
    feed = sp.Add(*[multi.flows[f"main_bearing_feed_b{j}"].mdot for j in range(1, 6)])
    assert sp.simplify((feed - single.flows["main_bearing_feed"].mdot).subs(same)) == 0


def test_each_cylinder_rubs_at_its_own_liner(multi, warm):
    # Local model (Section 4.2.1): piston friction at the mid-stroke liner. In multi mode each cylinder's skirt
    # and rings are a row of 1/NUM_CYL of the engine's FMEP (Eq. 4.7, per unit swept volume) at its own liner.
    import sympy as sp
    from thermograph.engine.viper import viper_engine
    single = viper_engine()
    cyl = ("c1", "c2", "c3", "c4")
    T = sp.Symbol("T_liner_mid", real=True)
    same = {sp.Symbol(f"T_liner_mid_{c}", real=True): T for c in cyl} | {sp.Symbol("NUM_CYL", real=True): 4}
    for term in ("piston_skirt", "piston_rings"):
        rows = [multi.frictions[f"{term}_{c}"] for c in cyl]
        # at one liner temperature the four rows are the representative cylinder's row
        total = sp.Add(*[r.fmep for r in rows]).subs(same)
        assert sp.simplify(total - single.frictions[term].fmep.subs(same)) == 0, term
        for c, r in zip(cyl, rows):
            assert r.viscosity_node == f"liner_mid_{c}"
            assert set(r.heat_to) == {f"liner_top_{c}", f"liner_mid_{c}", f"liner_bottom_{c}"}
    assert "piston_skirt" not in multi.frictions
    # warm, the outboard cylinders (an open end face each) run cooler liners, hence more viscous oil and more
    # skirt friction (viscosity ratio to the power 0.5, Eq. 4.7); the inboard pair is identical by symmetry
    Tf = warm.final_temperatures()
    fmep = {c: float(warm.observables[f"FMEP:piston_skirt_{c}"][-1]) for c in cyl}
    assert Tf["liner_mid_c1"] < Tf["liner_mid_c2"] and Tf["liner_mid_c4"] < Tf["liner_mid_c3"]
    assert fmep["c1"] > fmep["c2"] and fmep["c4"] > fmep["c3"]
    assert fmep["c2"] == pytest.approx(fmep["c3"], rel=1e-6)
