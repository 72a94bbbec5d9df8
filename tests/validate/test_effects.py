"""The effect library: every patch is nested (null = base exactly) and does what its physics says."""

import math

import numpy as np
import sympy as sp
import pytest

from thermograph.compile import compile_graph
from thermograph.engine.demo import demo_engine
from thermograph.physics.friction import vogel_viscosity_factor
from thermograph.validate import effects
from thermograph.validate.batch import parameter_vector
from thermograph.validate.roles import resolve_roles


@pytest.fixture(scope="module")
def models():
    g = demo_engine()
    sup, used, skipped = effects.combined(g)
    return g, compile_graph(g), compile_graph(sup), used, skipped


def _points(model, k=25, seed=0):
    rng = np.random.default_rng(seed)
    X = rng.uniform(280.0, 400.0, size=(model.n, k))
    t = rng.uniform(0.0, 1200.0, size=k)
    U = np.vstack([rng.uniform(700, 4000, k), rng.uniform(0, 150, k), rng.uniform(270, 310, k)])
    return t, X, U


def test_roles_of_the_demo_engine():
    r = resolve_roles(demo_engine())
    assert (r.sump, r.coolant, r.ambient, r.liner) == ("sump", "coolant", "ambient", "liner_mid")
    assert r.main_bearings == ["main_bearings"] and r.bearing_housing == "block"
    assert r.piston_terms == ["piston_assembly"] and r.valvetrain_terms == ["valvetrain"]
    assert r.pump_terms == ["oil_pump"] and set(r.mist_links) == {"mist_liner", "mist_crank", "mist_piston"}
    assert set(r.ambient_links) == {"sump_air", "block_air", "head_air"}   # the radiator is not a convection link
    assert r.coolers == [] and r.exhaust_temperature is None


def test_every_patch_is_nested(models):
    """At null values the graph with every effect gives the base model's derivatives and outputs to rounding."""
    g, base, sup, used, skipped = models
    assert sup.states == base.states
    t, X, U = _points(base)
    S = np.zeros((0, t.size))
    zb = np.vstack([X, np.zeros((base.q, t.size))])
    zs = np.vstack([X, np.zeros((sup.q, t.size))])
    d_base = base.rhs(t, zb, U, S)[: base.n]
    d_sup = sup.rhs(t, zs, U, S)[: sup.n]
    assert np.max(np.abs(d_sup - d_base)) <= 1e-12 * np.max(np.abs(d_base))
    ob, os_ = base.observe(t, X, U, S), sup.observe(t, X, U, S)
    for k in ("FMEP:total", "FMEP:main_bearings", "Q:mist_liner", "Q:sump_air", "T:gallery", "T:bearing_film"):
        assert np.allclose(os_[k], ob[k], rtol=1e-12, atol=1e-12), k
    # ten effects apply to the demo engine; the oil cooler does not (it has no exchanger) and says why
    assert len(used) == 10 and skipped == {"oil_cooler": "no oil cooler (exchanger link)"}


def _obs(model, values, t, X, U):
    p = parameter_vector(model, values)
    return model.observe(t, X, U, np.zeros((0, t.size)), p)


def test_effects_do_what_they_say(models):
    g, base, sup, used, skipped = models
    t, X, U = _points(base, seed=3)
    b = _obs(sup, {}, t, X, U)
    # mist and ambient factors scale their links' heat flows
    assert np.allclose(_obs(sup, {"k_mist": 2.0}, t, X, U)["Q:mist_liner"], 2 * b["Q:mist_liner"])
    assert np.allclose(_obs(sup, {"k_ambient": 3.0}, t, X, U)["Q:sump_air"], 3 * b["Q:sump_air"])
    # cold start, Eq. 4.3: C_f = 1 + A exp(-t/tau) on every term (the main bearings also warm their own
    # film, an algebraic node, so their ratio is a little less: the terms at state temperatures are exact)
    cs = _obs(sup, {"A_cold_start": 0.4, "tau_cold_start": 50.0}, t, X, U)
    for term in ("FMEP:piston_assembly", "FMEP:valvetrain", "FMEP:oil_pump"):
        assert np.allclose(cs[term], b[term] * (1 + 0.4 * np.exp(-t / 50.0))), term
    assert np.all(cs["FMEP:main_bearings"] > b["FMEP:main_bearings"])
    # clearance: exp(-beta (T_housing - 90 degC)) on the main bearings only
    pg = effects.patched(g, effects.effect("bearing_clearance"), {"beta_clearance": 0.01})
    ratio = sp.simplify(pg.frictions["main_bearings"].fmep / g.frictions["main_bearings"].fmep)
    T_block = sp.Symbol("T_block", real=True)
    beta = sp.Symbol("beta_clearance", real=True)
    assert ratio.free_symbols == {beta, T_block}
    for T in (298.15, 363.15, 390.0):
        assert float(ratio.subs({beta: 0.01, T_block: T})) == pytest.approx(math.exp(-0.01 * (T - 363.15)))
    cl = _obs(sup, {"beta_clearance": 0.01}, t, X, U)
    assert np.allclose(cl["FMEP:valvetrain"], b["FMEP:valvetrain"])
    cold = X[list(base.states).index("block")] < 363.15   # a cold housing: tighter clearance, more friction
    assert np.all(cl["FMEP:main_bearings"][cold] > b["FMEP:main_bearings"][cold])
    # oil pump viscosity index: times (mu(T_sump)/mu(90 degC))^dn (Ford 913c Vogel)
    pv = _obs(sup, {"dn_pump": 0.3}, t, X, U)
    T_sump = X[list(base.states).index("sump")]
    assert np.allclose(pv["FMEP:oil_pump"], b["FMEP:oil_pump"] * vogel_viscosity_factor(T_sump, 0.3))
    # sump mass factor on its heat capacity
    assert float(_obs(sup, {"k_sump_mass": 0.5}, t, X, U)["C:sump"][0]) == pytest.approx(0.5 * 4.5 * 2000.0)
    # turbo heat as a share of gas-side heat in an engine without an exhaust temperature
    assert np.allclose(_obs(sup, {"turbo_oil_share": 0.05}, t, X, U)["Q:turbo_oil_heat"], 0.05 * b["Q:gas_heat"])


def test_viscosity_temperature_blends(models):
    """w = 1 puts the bulk oil in place of the metal: the term equals the base term at T_metal := T_sump."""
    g, base, sup, used, skipped = models
    t, X, U = _points(base, seed=4)
    st = list(base.states)
    X2 = X.copy()
    X2[st.index("liner_mid")] = X[st.index("sump")]
    X3 = X.copy()
    X3[st.index("head")] = X[st.index("sump")]
    pis = _obs(sup, {"w_piston_bulk": 1.0}, t, X, U)["FMEP:piston_assembly"]
    assert np.allclose(pis, _obs(sup, {}, t, X2, U)["FMEP:piston_assembly"])
    vt = _obs(sup, {"w_valvetrain_oil": 1.0}, t, X, U)["FMEP:valvetrain"]
    assert np.allclose(vt, _obs(sup, {}, t, X3, U)["FMEP:valvetrain"])


def test_heat_share_moves_friction_heat_to_the_oil():
    g = demo_engine()
    eff = effects.effect("friction_heat_to_oil")
    pg = effects.patched(g, eff, {"oil_share_extra": 0.25})
    piston = pg.frictions["piston_assembly"].heat_to
    vals = {k: float(v.subs(sp.Symbol("oil_share_extra", real=True), 0.25)) for k, v in piston.items()}
    assert vals == pytest.approx({"liner_mid": 0.75, "sump": 0.25})
    vt = {k: float(v.subs(sp.Symbol("oil_share_extra", real=True), 0.25)) for k, v in pg.frictions["valvetrain"].heat_to.items()}
    # 80 % to the head before: a quarter of it moves, the sump's 20 % stays
    assert vt == pytest.approx({"head": 0.6, "sump": 0.4}) and math.isclose(sum(vt.values()), 1.0)


def test_patch_rows_and_errors():
    g = demo_engine()
    eff = effects.effect("mist_htc")
    patch = eff.build(g, resolve_roles(g)).with_values({"k_mist": 2.5}, {"k_mist": "fitted"})
    rows = patch.describe()
    assert rows[0] == {"sheet": "Parameters", "action": "add", "name": "k_mist", "row": "k_mist = 2.50000000000000"}
    assert {r["name"] for r in rows[1:]} == {"mist_liner", "mist_crank", "mist_piston"}
    assert all(r["action"] == "change" for r in rows[1:])
    pg = patch.apply(g)
    assert pg.parameters["k_mist"].description.endswith("fitted")
    assert "k_mist" not in g.parameters                       # the input graph is unchanged
    with pytest.raises(Exception, match="already has"):
        patch.apply(pg)
    with pytest.raises(KeyError, match="did you mean mist_htc"):
        effects.effect("mist_htcc")


def test_library_covers_the_issue_list():
    keys = {e.key for e in effects.library()}
    assert keys >= {"turbo_oil_heat", "bearing_clearance", "flooded_head", "cold_start_friction",
                    "friction_heat_to_oil", "mist_htc", "ambient_htc", "oil_cooler", "sump_mass",
                    "piston_viscosity", "pump_viscosity"}
    for e in effects.library():
        assert e.signals and e.phases and e.reference
        for p in e.parameters:
            assert p.lower <= p.null <= p.upper


def test_an_effect_already_in_the_engine_is_not_a_candidate_again():
    # a workbook written by --apply holds the effect's rows: diagnosing it again must not add them twice
    g = demo_engine()
    g2 = effects.patched(g, effects.effect("sump_mass"), {"k_sump_mass": 0.6})
    _, used, skipped = effects.combined(g2)
    assert "sump_mass" not in [e.key for e, _ in used]
    assert skipped["sump_mass"] == "already in the engine (parameter k_sump_mass)"
    ok, skipped2 = effects.applicable(g2)
    assert "sump_mass" not in [e.key for e, _ in ok] and "sump_mass" in skipped2
    # the base engine still has it as a candidate
    assert "sump_mass" in [e.key for e, _ in effects.combined(g)[1]]


def test_the_re_tune_keeps_an_efficiency_at_most_one():
    # the calibration test re-tunes every parameter by +-25 %: a combustion efficiency of 0.98 goes to 0.735 ...
    # 1.0, never 1.225 (README walk-through: 'eta_c +25 %' had been a re-tune's largest move)
    from thermograph.validate.localise import calibration_candidates
    g = demo_engine()
    g.parameter("eta_c", 0.98, "", "combustion efficiency")
    g.parameter("h_other", 0.98, "W/(m^2 K)", "a coefficient that happens to be below 1")
    cands = {c.name: c.params[0] for c in calibration_candidates(compile_graph(g))}
    assert (cands["eta_c"].lower, cands["eta_c"].upper) == pytest.approx((0.735, 1.0))
    assert (cands["h_other"].lower, cands["h_other"].upper) == pytest.approx((0.735, 1.225))
