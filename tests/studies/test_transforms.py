"""Graph transforms of the studies: they change exactly what they say, find their targets, and fail clearly."""

import numpy as np
import pytest
import sympy as sp

from thermograph.engine.demo import demo_engine
from thermograph.errors import GraphError, ThermographError
from thermograph.graph.elements import temperature_symbol
from thermograph.physics.registry import expand
from thermograph.studies import transforms as tf
from thermograph.studies.runner import StudyContext, require_fuel

COLLECTIONS = ("parameters", "inputs", "switches", "events", "nodes", "links", "flows", "sources", "initial")


def _node_T(g, expr):
    return {s for s in expr.free_symbols if s.name.startswith("T_") and s.name[2:] in g.nodes}


def _at(g, expr, T):
    """An FMEP expression evaluated with every node temperature at T [K] and the graph's parameter values."""
    subs = {s: T for s in _node_T(g, expr)}
    subs.update({sp.Symbol(n, real=True): p.value for n, p in g.parameters.items()})
    subs.update({sp.Symbol("N", real=True): 2000.0, sp.Symbol("torque", real=True): 30.0})
    for _ in range(5):  # parameters given by formulas of other parameters
        expr = expr.xreplace(subs)
    return float(expand(expr).evalf())


@pytest.mark.parametrize("source", ["demo", "viper"])
def test_bulk_oil_transform_changes_only_viscosity_temperatures(source, viper_graph):
    g = demo_engine() if source == "demo" else viper_graph
    b = tf.with_bulk_oil_viscosity(g)  # weight 1: every viscosity at the bulk oil
    for attr in COLLECTIONS:  # everything but the friction expressions (and the new weight) is the same
        if attr == "parameters":
            assert set(b.parameters) - set(g.parameters) == {"bulk_oil_weight"}
            assert all(b.parameters[n] == p for n, p in g.parameters.items())
        else:
            assert getattr(b, attr) == getattr(g, attr), attr
    sump = temperature_symbol(tf.bulk_oil_node(g))
    changed = 0
    for name, fr in g.frictions.items():
        new = b.frictions[name]
        assert (new.group, new.heat_to, new.viscosity_node) == (fr.group, fr.heat_to, fr.viscosity_node)
        assert _node_T(b, new.fmep.subs(sp.Symbol("bulk_oil_weight", real=True), 1)) <= {sump}
        changed += new.fmep != fr.fmep
        # with every node at one temperature the two models agree: only the temperature the viscosity sees moved
        for T in (293.15, 363.15):
            assert _at(b, new.fmep, T) == pytest.approx(_at(g, fr.fmep, T), rel=1e-12)
    assert changed >= 2  # the demo's liner, film and head terms; VIPER's piston, bearing and valvetrain terms


def test_viscosity_offset_shifts_only_the_named_terms():
    g = demo_engine()
    terms = tf.piston_terms(g)
    assert terms == ["piston_assembly"]
    v = tf.with_viscosity_offset(g, terms, "dT_test", 10.0)
    assert float(tf.with_viscosity_offset(g, terms, "dT_test").parameters["dT_test"].value) == 0  # neutral default
    assert v.parameters["dT_test"].value == 10.0
    for name, fr in g.frictions.items():
        if name in terms:
            # the variant at T equals the original at T + 10 K
            assert _at(v, v.frictions[name].fmep, 330.0) == pytest.approx(_at(g, fr.fmep, 340.0), rel=1e-12)
        else:
            assert v.frictions[name].fmep == fr.fmep
    assert v.links == g.links and v.sources == g.sources


def test_friction_scale_keeps_the_fuel_friction_signal_in_step(viper_graph):
    # VIPER's fuel reads FMEP_engine = FMEP_total, the built-in sum of the friction terms: it follows the scaled terms
    s = tf.with_friction_scale(viper_graph)
    k = sp.Symbol("friction_scale", real=True)
    total = sp.Add(*[fr.fmep for fr in s.frictions.values()])
    assert s.signals["FMEP_engine"][0] == sp.Symbol("FMEP_total", real=True)
    assert s.signal_rows()["FMEP_total"][0] == total
    assert all(k in fr.fmep.free_symbols for fr in s.frictions.values())
    assert viper_graph.signal_rows()["FMEP_total"][0] != total  # the original graph is untouched


def test_friction_scale_keeps_a_written_out_friction_sum_in_step():
    # an engine whose fuel reads its own written-out sum of the friction terms (a workbook from before FMEP_total,
    # the demo of the studies): the transform rewrites that signal to the scaled sum
    from study_engines import demo_with_fuel
    g = demo_with_fuel()
    s = tf.with_friction_scale(g)
    assert s.signals["FMEP_engine"][0] == sp.Add(*[fr.fmep for fr in s.frictions.values()])
    assert g.signals["FMEP_engine"][0] != s.signals["FMEP_engine"][0]


def test_pump_factors_leave_the_engine_unchanged_at_their_defaults():
    g = demo_engine()
    p, factors = tf.with_pump_factors(g)
    assert factors == {"oil_pump": "pump_factor_oil_pump"}
    fr0, fr1 = g.frictions["oil_pump"], p.frictions["oil_pump"]
    subs = {sp.Symbol(n, real=True): v.value for n, v in p.parameters.items() if n not in g.parameters}
    for T in (293.15, 363.15):
        assert _at(p, fr1.fmep.xreplace(subs), T) == pytest.approx(_at(g, fr0.fmep, T), rel=1e-12)
    # 1e9 W of external power takes the whole load
    subs[sp.Symbol("P_external_pumps", real=True)] = 1e9
    assert _at(p, fr1.fmep.xreplace(subs), 330.0) == 0.0


def test_heater_reuses_a_workbook_heater_or_adds_one(viper_graph):
    g, knob = tf.with_oil_heater(viper_graph)
    assert knob == tf.Knob("input", "P_oil_heater")  # VIPER's own sump heater row
    d, knob_d = tf.with_oil_heater(demo_engine())
    assert knob_d == tf.Knob("parameter", "P_study_oil_heater")
    assert dict(d.sources["study_oil_heater"].to) == {"sump": 1}


def test_mist_decoupling_zeroes_only_mist_wall_links(viper_graph):
    k = sp.Symbol("mist_coupling", real=True)
    for g in (demo_engine(), viper_graph):
        names = tf.mist_links(g)
        d = tf.without_mist_coupling(g)
        assert float(d.parameters["mist_coupling"].value) == 0
        assert names and set(d.links) == set(g.links)
        for n, lk in g.links.items():
            if n not in names:
                assert d.links[n] == lk
                continue
            ends = {lk.a, lk.b}
            assert any(g.nodes[e].group == "oil" for e in ends) and any(g.nodes[e].kind == "solid" for e in ends)
            h = d.links[n].params["h"]  # both engines' mist links are convection
            assert h.subs(k, 1) == lk.params["h"] and h.subs(k, 0) == 0


def test_jet_coupling_scales_only_the_jets_piston_links(viper_graph):
    k = sp.Symbol("jet_coupling", real=True)
    names = tf.jet_links(viper_graph)
    assert names == ["jet_cooling_piston_crown"]  # VIPER: the jets' oil on the crown underside
    d = tf.with_jet_coupling(viper_graph)
    for n, lk in viper_graph.links.items():
        if n in names:
            h = d.links[n].params["h"]
            assert h.subs(k, 1) == lk.params["h"] and h.subs(k, 0) == 0
        else:
            assert d.links[n] == lk
    with pytest.raises(GraphError, match="no piston cooling jet links"):
        tf.jet_links(demo_engine())  # the demo has no jets


def test_imposed_coolant_adds_a_trace_boundary():
    g = tf.with_imposed_coolant(demo_engine())
    assert g.nodes["coolant_trace"].kind == "boundary"
    assert "T_coolant_imposed" in g.inputs
    assert g.links["coolant_held"].a == "coolant_trace" and g.links["coolant_held"].b == "coolant"
    assert float(tf.with_imposed_coolant(demo_engine(), on=0.0).parameters["coolant_imposed"].value) == 0


def test_study_engine_at_its_neutral_knobs_is_the_engine_as_built():
    from thermograph.compile import compile_graph
    from thermograph.engine.cycles import get_cycle
    from thermograph.simulate import Schedule, simulate
    g = demo_engine()
    se = tf.study_engine(g)
    assert set(se.knobs) == {"heater", "mist_coupling", "dT_viscosity_liner", "dT_viscosity_bearings",
                             "bulk_oil_weight", "coolant_imposed", "pump_factors", "P_external_pumps",
                             "friction_scale", "capacity_scales"}
    with pytest.raises(GraphError, match="no study knob"):
        se.knob("flux_capacitor")
    m0, m1 = compile_graph(g), compile_graph(se.graph)
    assert m0.states == m1.states
    rng = np.random.default_rng(5)
    nominal = {"N": 2500.0, "torque": 50.0, "T_amb": 298.15, "T_coolant_imposed": 300.0}
    for _ in range(5):  # the temperature derivatives agree at random states: the knobs are neutral exactly
        x = rng.uniform(290.0, 400.0, m0.n)
        u0 = np.array([nominal[k] for k in m0.inputs])
        u1 = np.array([nominal[k] for k in m1.inputs])
        d0 = m0.rhs(0.0, np.concatenate([x, np.zeros(m0.q)]), u0, np.array(m0.switch_initial, float))[: m0.n]
        d1 = m1.rhs(0.0, np.concatenate([x, np.zeros(m1.q)]), u1, np.array(m1.switch_initial, float))[: m1.n]
        assert np.allclose(d0, d1, rtol=1e-12, atol=1e-12)
    sched = Schedule.from_cycle(get_cycle("fixed:2500:50:300"))
    sched.signals["T_amb"] = 298.15
    # and so do whole runs: the two models carry different energy integrals, so the step-size control takes
    # other steps; at 1e-8 both runs are within ~1e-6 K of the exact solution and must agree to 1e-4 K
    a, b = (simulate(m, sched, start="cold", rtol=1e-8, atol=1e-8) for m in (m0, m1))
    for node in g.nodes:
        assert np.allclose(a.temperature(node), b.temperature(node), rtol=0, atol=1e-4), node


def test_capacity_scales_multiply_the_solid_and_coolant_capacities_only():
    from thermograph.compile import compile_graph
    g = demo_engine()
    new, knobs = tf.with_capacity_scales(g)
    m = compile_graph(new)
    base = dict(zip(m.states, m.capacities()))
    scaled = dict(zip(m.states, m.with_parameters(**{knobs["structure"]: 2.0, knobs["coolant"]: 1.5}).capacities()))
    cool = tf.coolant_node(g)
    for s in m.states:
        factor = 2.0 if g.nodes[s].kind == "solid" else 1.5 if s == cool else 1.0
        assert scaled[s] == pytest.approx(factor * base[s], rel=1e-12), s
    assert any(g.nodes[s].kind == "fluid" and s != cool for s in m.states)  # the sump oil is left as it is
    # a lumped node's capacity sets its time constant only: a solid with its links and twice the capacity warms
    # at half the rate at the same state (C dT/dt = sum Q)
    x = np.full(m.n, 330.0)
    u = np.array([{"N": 2000.0, "torque": 30.0, "T_amb": 298.15}.get(k, 300.0) for k in m.inputs])
    sw = np.array(m.switch_initial, float)
    z = np.concatenate([x, np.zeros(m.q)])
    d0 = m.rhs(0.0, z, u, sw)[: m.n]
    d1 = m.with_parameters(**{knobs["structure"]: 2.0}).rhs(0.0, z, u, sw)[: m.n]
    for i, s in enumerate(m.states):
        if g.nodes[s].kind == "solid":
            assert d1[i] == pytest.approx(d0[i] / 2.0, rel=1e-12, abs=1e-15), s


def test_transforms_name_what_the_engine_lacks():
    g = demo_engine()
    with pytest.raises(GraphError, match="no oil cooler"):
        tf.cooler_effectiveness_parameter(g)
    bare = g.copy()
    for n in [n for n in bare.links if "mist" in n]:
        del bare.links[n]
    with pytest.raises(GraphError, match="no crankcase mist links"):
        tf.without_mist_coupling(bare)
    with pytest.raises(ThermographError, match="defines no 'fuel' signal"):
        require_fuel(g, "hot-vs-cold")
    nopump = g.copy()
    del nopump.frictions["oil_pump"]
    with pytest.raises(GraphError, match="no auxiliary"):
        tf.with_pump_factors(nopump)


def test_context_applies_parameter_values_of_a_same_structure_graph():
    g = demo_engine()
    ctx = StudyContext(g)
    m1 = ctx.compile(g)
    m2 = ctx.compile(g.with_parameters(h_ambient=25.0))
    assert m1.parameter("h_ambient") == 10.0 and m2.parameter("h_ambient") == 25.0
    assert np.isclose(ctx.compile(g).parameter("h_ambient"), 10.0)


@pytest.mark.parametrize("source", ["demo", "viper"])
def test_reference_viscosity_puts_every_friction_term_at_90_degC(source, viper_graph):
    g = demo_engine() if source == "demo" else viper_graph
    r = tf.with_reference_viscosity(g)  # weight 1
    w = sp.Symbol("reference_viscosity_weight", real=True)
    changed = 0
    for name, fr in g.frictions.items():
        new = r.frictions[name]
        assert (new.group, new.heat_to, new.viscosity_node) == (fr.group, fr.heat_to, fr.viscosity_node)
        at_ref = new.fmep.subs(w, 1)
        assert not _node_T(r, at_ref)  # no node temperature left: every viscosity at the reference
        changed += new.fmep != fr.fmep
        # at weight 1 the term is the as-built term with every node at 90 degC, whatever the engine's temperatures
        assert _at(r, at_ref, 293.15) == pytest.approx(_at(g, fr.fmep, 363.15), rel=1e-12)
        # at weight 0 it is the term as built
        assert _at(r, new.fmep.subs(w, 0), 320.0) == pytest.approx(_at(g, fr.fmep, 320.0), rel=1e-12)
    assert changed >= 2
    for attr in COLLECTIONS:  # only the friction expressions and the new weight change
        if attr == "parameters":
            assert set(r.parameters) - set(g.parameters) == {"reference_viscosity_weight"}
        else:
            assert getattr(r, attr) == getattr(g, attr), attr


def test_piston_and_bearing_terms_under_the_bulk_oil_model_are_found_by_their_correlations(viper_graph):
    # Under the local model (VIPER) the viscosity node says what a term is: skirt and rings at the liner, main
    # bearings and big ends at the film. Under the bulk-oil model (the CVH, Section 3.7) every term is at the
    # sump, so the PNH correlation a term calls says it (Eq. 3.27-3.32): piston_skirt_fmep, piston_ring_fmep;
    # crankshaft_main_bearing_fmep, big_end_bearing_fmep.
    from thermograph.engine.cvh import cvh_engine
    cvh = cvh_engine()
    assert tf.local_friction(viper_graph) and not tf.local_friction(cvh)
    assert {cvh.frictions[n].viscosity_node for n in cvh.frictions} == {"sump"}
    assert tf.piston_assembly_terms(cvh) == ["piston_skirt", "piston_rings"]
    assert tf.journal_bearing_terms(cvh) == ["main_bearings", "big_ends"]
    assert tf.piston_assembly_terms(viper_graph) == tf.piston_terms(viper_graph)
    assert tf.journal_bearing_terms(viper_graph) == tf.bearing_terms(viper_graph)
    # a reciprocating term that calls no piston correlation (the big ends) is not the piston assembly
    no_pistons = cvh.copy()
    for n in ("piston_skirt", "piston_rings"):
        del no_pistons.frictions[n]
    with pytest.raises(GraphError, match="no piston friction terms"):
        tf.piston_assembly_terms(no_pistons)


def test_local_temperature_names_every_liner_it_warms(viper_graph):
    # the +10 K goes on every piston term's viscosity temperature: one liner in the single-cylinder layout, one
    # per cylinder in multi mode (where the verdict had named only the first)
    from thermograph.engine.viper import viper_engine
    from thermograph.studies.local_temperature import _liners
    assert _liners(viper_graph) == "liner_mid"
    assert _liners(viper_engine(cylinders="multi")) == \
        "4 liners' (liner_mid_c1, liner_mid_c2, liner_mid_c3, liner_mid_c4)"
