"""The CVH-style variant: the same tool, another circuit (thesis Sections 3.7, 3.9, 5.3) as graph rows only."""

import pytest
import sympy as sp

from thermograph.compile import compile_graph
from thermograph.engine.cvh import cvh_engine
from thermograph.engine.cycles import get_cycle
from thermograph.simulate import Schedule, simulate


@pytest.fixture(scope="module")
def warmup():
    model = compile_graph(cvh_engine())
    sched = Schedule.from_cycle(get_cycle("fixed:2000:30:2400"))
    sched.signals["T_amb"] = 293.15
    return simulate(model, sched, start=293.15)


def test_cvh_circuit_is_rows_not_code(warmup):
    g = warmup.model.graph
    assert "jets" not in g.nodes and "piston_splash" in g.nodes  # no cooling jets; pistons after the bearings
    assert [f.b for f in g.flows_into("piston_splash")] == ["piston_splash"] and g.flows["to_pistons"].a == "bearings"
    assert warmup.model.parameter("eps_cooler") == 0.4                 # Section 3.7
    assert all(f.viscosity_node == "sump" for f in g.frictions.values())  # bulk-oil model, Eq. 3.32
    assert warmup.model.parameter("n_bulk") == 0.24


def test_cvh_warms_up_to_a_thermostat_controlled_state(warmup):
    T = warmup.final_temperatures()
    assert 90.0 < T["coolant"] < 100.0
    assert T["coolant"] < T["sump"] < 130.0
    assert warmup.audit.closure_relative < 1e-6 and warmup.bound_violations() == []


def test_cvh_head_feed_leaves_before_the_gallery(warmup):
    # thesis Section 5.3: "the feed to the head leaves the main oil flow before the main gallery in the CVH
    # engine": the head feed branches at the pump outlet, the crankcase gallery carries the block's flow only
    g = warmup.model.graph
    assert g.flows["head_feed"].a == "pump" and g.flows["head_feed"].b == "head_gallery"
    assert [f.name for f in g.flows.values() if f.a == "crankcase_gallery"] == ["bearing_feed"]
    assert {f.name for f in g.flows.values() if f.a == "pump"} == {"to_gallery", "head_feed"}
    # mass conserved at the branch: pump = gallery + head
    m_pump, m_block, m_head = (g.flows[f].mdot for f in ("suction", "to_gallery", "head_feed"))
    assert sp.simplify(g.signals[str(m_pump)][0] - m_block - m_head) == 0


def test_cvh_journal_meets_the_bearing_oil_as_the_shell_does(warmup):
    g, m = warmup.model.graph, warmup.model
    # both surfaces the oil runs between, each at the Eq. 5.17 film resistance: 0.035 K/W / 5 bearings
    for name, metal in (("bearing_oil_shell", "bearing_shell"), ("bearing_oil_journal", "journal")):
        lk = g.links[name]
        assert (lk.a, lk.b) == ("bearings", metal)
    T = warmup.final_temperatures()
    # at the end of the 2400 s warm-up the journal is steady: what its friction share (40 % of the bearing
    # terms, add_bulk_friction: (1 - 0.2)/2) and the crankshaft give it leaves through the oil link, and the
    # link's heat is (T_journal - T_oil) / 0.007 W/K
    R = m.parameter("R_film_metal") / m.parameter("NUM_BEARINGS")
    assert R == pytest.approx(0.007)
    Q_oil = warmup.signal("Q:bearing_oil_journal")[-1]       # bearings -> journal, W
    Q_cs = warmup.signal("Q:journal_to_crankshaft")[-1]      # journal -> crankshaft, W
    vd, N = m.parameter("V_SWEPT"), 2000.0
    P_brg = sum(warmup.signal(f"FMEP:{t}")[-1] for t in ("main_bearings", "turbulent_dissipation", "big_ends")) \
        * 1e3 * vd * N / 120
    assert -Q_oil == pytest.approx(0.4 * P_brg - Q_cs, rel=0.01)
    assert T["journal"] - T["bearings"] == pytest.approx(-Q_oil * R, rel=1e-6)
    # it was 13.5 K above the oil with the shell link only (116.0 vs 102.5 degC); now R x 210 W = 1.5 K
    assert 0 < T["journal"] - T["bearings"] < 3.0
