"""The compiler: derived equations equal hand-derived ones, generated code equals sympy, Jacobian, cache."""

from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from thermograph.compile import balance, balance_text, build_system, compile_graph
from thermograph.errors import CompileError
from thermograph.graph import EngineGraph

R_ = dict(real=True)


def assert_same(a, b, rel=1e-12):
    """Two expressions agree: exactly if sympy can tell, else at random values of their symbols
    (floating-point constants like 0.02/2000 leave 1e-21 residues that simplify cannot cancel)."""
    diff = sp.simplify(a - b)
    if diff == 0:
        return
    rng = np.random.default_rng(0)
    for _ in range(5):
        point = {s: rng.uniform(300, 400) for s in (a.free_symbols | b.free_symbols)}
        va, vb = float(a.subs(point)), float(b.subs(point))
        assert va == pytest.approx(vb, rel=rel)


def engine():
    """A small engine-like network with every node kind, a film and a temperature-dependent friction."""
    g = EngineGraph("mini", displacement="V_d")
    g.input("N")
    g.input("T_amb")
    g.parameter("V_d", 0.002, "m^3")
    cp = g.parameter("cp_oil", 2100.0, "J/(kg K)")
    bore = g.parameter("bore", 0.0875, "m")
    area = g.parameter("A_liner", sp.pi * bore * 0.05, "m^2")
    N = sp.Symbol("N", **R_)
    g.solid("liner", 3000.0)
    g.solid("block", 30000.0)
    g.solid("shell", 400.0)
    g.fluid("sump", 5 * cp, cp)
    g.stream("gallery", cp, film_temperature="mean")
    g.film("film", cp)
    g.boundary("ambient", sp.Symbol("T_amb", **R_))
    m = 0.02 * N / 2000
    g.flow("pump", "sump", "gallery", m)
    g.flow("feed", "gallery", "film", m)
    g.flow("drain", "film", "sump", m)
    g.conduction("liner_block", "liner", "block", area=area, dx=0.01, k_a=160.0, k_b=160.0)
    g.convection("gallery_wall", "block", "gallery", area=0.01, h=400.0)
    g.resistance("film_shell", "film", "shell", 0.035)
    g.resistance("shell_block", "shell", "block", 0.01)
    g.convection("air", "block", "ambient", area=0.5, h=10.0)
    g.source("gas", 2000.0 * N / 2000, {"liner": 0.8, "block": 0.2})
    Tf = sp.Symbol("T_film", **R_)
    mu_ratio = sp.exp(979 / (Tf - 158.15)) / sp.exp(979 / (363.15 - 158.15))
    g.friction("main_bearings", 20.0 * mu_ratio, "crankshaft", "film", viscosity_node="film")
    Tl = sp.Symbol("T_liner", **R_)
    g.friction("rings", 30.0 * sp.sqrt(sp.exp(979 / (Tl - 158.15)) / sp.exp(979 / (363.15 - 158.15))),
               "reciprocating", "liner", viscosity_node="liner")
    g.friction("fuel_pump", 1.72, "auxiliary")
    return g


def test_node_balance_equals_hand_derivation():
    g = engine()
    sysm = build_system(g)
    eq, terms = balance(sysm, "liner")
    T_l, T_b, N = sp.symbols("T_liner T_block N", **R_)
    A_liner, V_d = sp.symbols("A_liner V_d", **R_)
    # hand: C dT/dt = -A (Tl - Tb)/(dx/2/k + dx/2/k) + 0.8 * gas + ring friction power (all to liner)
    rings = 30.0 * sp.sqrt(sp.exp(979 / (T_l - 158.15)) / sp.exp(979 / (363.15 - 158.15)))
    hand = (-A_liner * (T_l - T_b) / (sp.Rational(1, 2) * 0.01 / 160 * 2) + 0.8 * 2000 * N / 2000
            + rings * 1000 * V_d * N / 120)
    assert_same(sp.Add(*terms.values()), hand)


def test_gallery_closed_form_is_eq_3_17():
    sysm = build_system(engine())
    alg = {a.name: a for a in sysm.algebraic}
    T_s, T_b, N = sp.symbols("T_sump T_block N", **R_)
    m = 0.02 * N / 2000
    X = m * sp.Symbol("cp_oil", **R_) / (400.0 * 0.01)
    hand = (T_b + T_s * (X - sp.Rational(1, 2))) / (X + sp.Rational(1, 2))
    assert_same(alg["gallery"].explicit, hand)
    assert alg["film"].explicit is None  # non-linear: Newton


def _sympy_rhs(sysm, values, point):
    """Evaluate the symbolic balances directly with sympy (film solved with nsolve)."""
    subs = dict(values)
    subs.update(point)
    for a in sysm.algebraic:
        if a.explicit is not None:
            subs[a.symbol] = float(a.explicit.subs(subs))
        else:
            subs[a.symbol] = float(sp.nsolve(a.residual.subs(subs), a.symbol, 340.0))
    return np.array([float((q / c).subs(subs)) for q, c in zip(sysm.net_heat, sysm.capacities)])


def test_generated_code_equals_sympy_at_random_states():
    g = engine()
    model = compile_graph(g)
    sysm = model.system
    from thermograph.graph import parameters as pm
    values = {sp.Symbol(k, **R_): v for k, v in pm.resolve(g.parameters).items()}
    rng = np.random.default_rng(1)
    for _ in range(5):
        x = rng.uniform(290.0, 380.0, model.n)
        u = np.array([rng.uniform(800, 3000), 293.15])
        values.update({sp.Symbol("N", **R_): u[0], sp.Symbol("T_amb", **R_): u[1]})
        point = {s: xv for s, xv in zip(sysm.state_symbols, x)}
        expected = _sympy_rhs(sysm, values, point)
        got = model.rhs(0.0, np.concatenate([x, np.zeros(model.q)]), u, np.zeros(0))[: model.n]
        np.testing.assert_allclose(got, expected, rtol=1e-9)


def test_jacobian_matches_finite_differences():
    model = compile_graph(engine())
    rng = np.random.default_rng(2)
    x = rng.uniform(300.0, 370.0, model.n)
    z = np.concatenate([x, np.zeros(model.q)])
    u = np.array([2000.0, 293.15])
    J = model.jacobian(0.0, z, u, np.zeros(0))
    fd = np.zeros_like(J)
    for j in range(model.n):
        h = 1e-4
        zp, zm = z.copy(), z.copy()
        zp[j] += h
        zm[j] -= h
        fd[:, j] = (model.rhs(0.0, zp, u, np.zeros(0)) - model.rhs(0.0, zm, u, np.zeros(0))) / (2 * h)
    np.testing.assert_allclose(J, fd, rtol=1e-5, atol=1e-7)
    # the sparsity pattern covers every non-zero
    assert not np.any((np.abs(fd) > 1e-9) & ~model.jacobian_sparsity())


def test_vectorised_over_a_batch_of_states():
    model = compile_graph(engine())
    X = np.random.default_rng(3).uniform(300.0, 370.0, (model.n, 7))
    Z = np.vstack([X, np.zeros((model.q, 7))])
    u = np.array([2000.0, 293.15])
    batch = model.rhs(0.0, Z, u[:, None] * np.ones((1, 7)), np.zeros((0, 7)))
    for k in range(7):
        np.testing.assert_allclose(batch[:, k], model.rhs(0.0, Z[:, k], u, np.zeros(0)), rtol=1e-12)


def test_link_is_antisymmetric_and_zero_at_equal_temperatures():
    model = compile_graph(engine())
    x = np.full(model.n, 350.0)
    obs = model.observe(0.0, x, np.array([0.0, 350.0]), np.zeros(0))
    # every node at 350 K and N = 0 (no flow, no heat): every link carries nothing
    for name in ("liner_block", "gallery_wall", "film_shell", "shell_block", "air"):
        assert float(obs[f"Q:{name}"]) == pytest.approx(0.0, abs=1e-9)
    sysm = model.system
    terms_l = sysm.balances["liner"]["Q:liner_block"]
    terms_b = sysm.balances["block"]["Q:liner_block"]
    assert sp.simplify(terms_l + terms_b) == 0


def test_second_compile_comes_from_the_cache_and_agrees(tmp_path, monkeypatch):
    monkeypatch.setenv("THERMOGRAPH_CACHE", str(tmp_path))  # an empty cache: the first compile generates code
    g = engine()
    first = compile_graph(g)
    second = compile_graph(g)
    assert not first.info.cached and second.info.cached
    z = np.concatenate([np.full(first.n, 330.0), np.zeros(first.q)])
    u = np.array([1500.0, 293.15])
    np.testing.assert_array_equal(first.rhs(0, z, u, np.zeros(0)), second.rhs(0, z, u, np.zeros(0)))
    # a new parameter value reuses the structure: still cached, new numbers
    third = compile_graph(g.with_parameters(V_d=0.001))
    assert third.info.cached
    assert third.parameter("V_d") == 0.001


def test_a_damaged_cache_entry_is_compiled_again(tmp_path, monkeypatch):
    # a generated module cut short (a killed run, a full disk) must not be executed: it is rebuilt
    monkeypatch.setenv("THERMOGRAPH_CACHE", str(tmp_path))
    g = engine()
    first = compile_graph(g)
    (py,) = tmp_path.glob("*.py")
    py.write_text(py.read_text()[: len(py.read_text()) // 2])
    again = compile_graph(g)
    assert not again.info.cached
    z = np.concatenate([np.full(first.n, 330.0), np.zeros(first.q)])
    u = np.array([1500.0, 293.15])
    np.testing.assert_array_equal(first.rhs(0, z, u, np.zeros(0)), again.rhs(0, z, u, np.zeros(0)))
    assert compile_graph(g).info.cached  # and stored whole again


def test_an_edited_correlation_does_not_load_code_generated_before_the_edit(tmp_path, monkeypatch):
    # the fingerprint spells oil_pump_fmep(...) by name: the key must also follow the code behind the name
    from thermograph.compile import cache
    monkeypatch.setenv("THERMOGRAPH_CACHE", str(tmp_path))
    g = engine()
    compile_graph(g)
    assert compile_graph(g).info.cached
    monkeypatch.setattr(cache, "code_digest", lambda: "edited")
    assert not compile_graph(g).info.cached


def test_code_digest_follows_the_physics_source(tmp_path, monkeypatch):
    import shutil

    import thermograph
    from thermograph.compile import cache
    root = tmp_path / "thermograph"
    for layer in ("physics", "compile", "graph"):
        shutil.copytree(Path(thermograph.__file__).parent / layer, root / layer,
                        ignore=shutil.ignore_patterns("__pycache__"))
    (root / "__init__.py").write_text("")
    monkeypatch.setattr(thermograph, "__file__", str(root / "__init__.py"))
    cache.code_digest.cache_clear()
    try:
        before = cache.code_digest()
        f = root / "physics" / "friction" / "pumps.py"  # a module inside a physics package counts too
        f.write_text(f.read_text().replace("alpha=8.0", "alpha=8.5"))
        cache.code_digest.cache_clear()
        assert cache.code_digest() != before
    finally:
        cache.code_digest.cache_clear()


def test_compiled_model_is_frozen_against_graph_edits():
    g = engine()
    model = compile_graph(g)
    before = model.rhs(0, np.concatenate([np.full(model.n, 330.0), np.zeros(model.q)]), np.array([2000.0, 293.15]),
                       np.zeros(0))
    g.source("heater", 5000.0, "sump")  # edit the graph after compiling
    after = model.rhs(0, np.concatenate([np.full(model.n, 330.0), np.zeros(model.q)]), np.array([2000.0, 293.15]),
                      np.zeros(0))
    np.testing.assert_array_equal(before, after)
    assert "heater" not in model.graph.sources


def test_with_parameters_changes_derived_values():
    model = compile_graph(engine())
    v = model.with_parameters(bore=0.1)
    assert v.parameter("A_liner") == pytest.approx(np.pi * 0.1 * 0.05)
    assert model.parameter("A_liner") == pytest.approx(np.pi * 0.0875 * 0.05)


def test_linear_algebraic_loop_is_solved_jointly():
    # two streams feeding each other with a bleed: a linear loop, solved in closed form
    g = EngineGraph("loop")
    g.boundary("src", 350.0)
    g.boundary("sink", 300.0)
    g.solid("wall", 1000.0)
    g.stream("a", 2000.0)
    g.stream("b", 2000.0)
    g.flow("in_a", "src", "a", 0.01)
    g.flow("ab", "a", "b", 0.02)
    g.flow("ba", "b", "a", 0.01)
    g.flow("out_b", "b", "sink", 0.01)
    g.convection("wb", "wall", "b", area=0.1, h=100.0)
    g.resistance("w_sink", "wall", "sink", 0.1)
    model = compile_graph(g)
    obs = model.observe(0.0, np.array([320.0]), np.zeros(0), np.zeros(0))
    Ta, Tb = float(obs["T:a"]), float(obs["T:b"])
    # balances by hand: a: 0.01*350 + 0.01*Tb - 0.02*Ta = 0;  b: 0.02*Ta - 0.02*Tb + 10*(320-Tb)/2000 = 0
    assert 0.01 * 350 + 0.01 * Tb - 0.02 * Ta == pytest.approx(0, abs=1e-10)
    assert 0.02 * Ta * 2000 - 0.02 * Tb * 2000 + 10 * (320 - Tb) == pytest.approx(0, abs=1e-8)


def test_nonlinear_algebraic_loop_is_an_error():
    g = EngineGraph("bad_loop")
    g.boundary("src", 350.0)
    g.boundary("sink", 300.0)
    g.film("f1", 2000.0)
    g.stream("s2", 2000.0)
    g.flow("in1", "src", "f1", 0.01)
    g.flow("f12", "f1", "s2", 0.02)
    g.flow("f21", "s2", "f1", 0.01)
    g.flow("out2", "s2", "sink", 0.01)
    g.source("q", 100 * sp.exp(-sp.Symbol("T_f1", **R_) / 100), "f1")
    with pytest.raises(CompileError, match=r"algebraic loop among f1, s2"):
        compile_graph(g)


def test_equations_print_as_text_and_latex():
    model = compile_graph(engine())
    text = balance_text(model.system, "film", "text")
    assert "energy balance of film node film" in text
    assert "P:main_bearings" in text and "solved by Newton's method" in text
    latex = balance_text(model.system, "liner", "latex")
    assert r"\frac{d}{d t} T_{\mathrm{liner}}" in latex
    # names print whole (sympy would make A_liner "A sub liner" and Nu_gallery a Greek Nu), factors dotted
    assert r"\mathrm{A\_liner}" in latex and r"\cdot" in latex
    # the parameters the balance uses are listed with formula and value
    assert "A_liner = 0.05*pi*bore = 0.0137445 m^2" in balance_text(model.system, "liner", "text")


def test_correlation_calls_stay_compact_and_compile_to_the_physics_function():
    from thermograph.physics import friction, registry
    g = EngineGraph("calls", displacement="V_d")
    g.input("N")
    g.parameter("V_d", 0.002)
    bore, stroke = g.parameter("BORE", 0.0875, "m"), g.parameter("STROKE", 0.0831, "m")
    N, T = sp.Symbol("N", **R_), sp.Symbol("T_liner", **R_)
    g.solid("liner", 3000.0)
    g.boundary("coolant", 360.0)
    g.convection("jacket", "liner", "coolant", area=0.1, h=2000.0)
    fmep = registry.call("piston_skirt_fmep", N, bore, stroke) * registry.call("vogel_viscosity_factor", T, 0.5)
    g.friction("skirt", fmep, "reciprocating", "liner")
    model = compile_graph(g)
    # printed in the engineer's terms ...
    assert "piston_skirt_fmep(N, BORE, STROKE)" in balance_text(model.system, "liner")
    # ... and compiled to the physics function itself
    obs = model.observe(0.0, np.array([380.0]), np.array([2500.0]), np.zeros(0))
    expected = friction.piston_skirt_fmep(2500.0, 0.0875, 0.0831) * friction.vogel_viscosity_factor(380.0, 0.5)
    assert float(obs["FMEP:skirt"]) == pytest.approx(expected, rel=1e-12)


def test_unknown_correlation_or_wrong_arguments_are_graph_errors():
    from thermograph.errors import GraphError
    from thermograph.physics import registry  # noqa: F401
    g = EngineGraph("bad_calls")
    g.solid("m", 100.0)
    g.boundary("amb", 300.0)
    T = sp.Symbol("T_m", **R_)
    g.heat("q", "m", "amb", sp.Function("vogle", real=True)(T))
    g.heat("q2", "m", "amb", sp.Function("vogel", real=True)(T, 1, 2, 3, 4))
    with pytest.raises(GraphError, match=r"link q, Q: unknown function 'vogle' \(did you mean vogel"):
        g.validate()
    with pytest.raises(GraphError, match=r"link q2, Q: vogel takes 1 to 4 arguments \(T, A, B, C\), got 5"):
        g.validate()


def test_sparse_and_dense_jacobians_agree():
    model = compile_graph(engine())
    z = np.concatenate([np.random.default_rng(4).uniform(300, 370, model.n), np.zeros(model.q)])
    u = np.array([1800.0, 293.15])
    dense = model.jacobian(0.0, z, u, np.zeros(0), sparse=False)
    sparse = model.jacobian(0.0, z, u, np.zeros(0), sparse=True)
    np.testing.assert_allclose(sparse.toarray(), dense, rtol=1e-12, atol=1e-15)


def test_signals_are_named_quantities_solved_in_order():
    # a heat flow defined through two helper quantities, like spreadsheet helper cells
    g = EngineGraph("helpers")
    g.solid("mass", 1000.0)
    g.boundary("amb", 300.0)
    Tm = sp.Symbol("T_mass", **R_)
    dT = g.signal("dT_air", Tm - 300.0, "K")
    hA = g.signal("hA_air", 5.0 + 0.01 * dT, "W/K")
    g.heat("air", "mass", "amb", hA * dT)
    model = compile_graph(g)
    obs = model.observe(0.0, np.array([350.0]), np.zeros(0), np.zeros(0))
    assert float(obs["dT_air"]) == 50.0 and float(obs["hA_air"]) == pytest.approx(5.5)
    assert float(obs["Q:air"]) == pytest.approx(5.5 * 50.0)
    # the chain rule through the signals: dQ/dT = hA + 0.01 dT
    J = model.jacobian(0.0, np.array([350.0] + [0.0] * model.q), np.zeros(0), np.zeros(0))
    assert J[0, 0] == pytest.approx(-(5.5 + 0.01 * 50.0) / 1000.0)


def test_signal_loop_is_an_error():
    g = EngineGraph("loop")
    g.solid("mass", 1000.0)
    g.boundary("amb", 300.0)
    a = sp.Symbol("a_sig", **R_)
    g.signal("b_sig", a + 1)
    g.signal("a_sig", sp.Symbol("b_sig", **R_) * 2)
    g.heat("air", "mass", "amb", a)
    with pytest.raises(CompileError, match=r"algebraic loop among b_sig, a_sig"):
        compile_graph(g)


def test_finite_difference_jacobian_matches_the_analytic_one():
    g = engine()
    analytic = compile_graph(g, use_cache=False, analytic_jacobian=True)
    numeric = compile_graph(g, use_cache=False, analytic_jacobian=False)
    z = np.concatenate([np.random.default_rng(5).uniform(300, 370, analytic.n), np.zeros(analytic.q)])
    u = np.array([2200.0, 293.15])
    np.testing.assert_allclose(numeric.jacobian(0.0, z, u, np.zeros(0)), analytic.jacobian(0.0, z, u, np.zeros(0)),
                               rtol=2e-5, atol=1e-8)
    r = simulate_short(numeric)
    assert r.audit.closure_relative < 1e-8


def simulate_short(model):
    from thermograph.simulate import Schedule, simulate
    return simulate(model, Schedule({"N": 2000.0, "T_amb": 293.15}), 300.0, start=293.15)


def test_variant_equations_show_the_variant_values():
    model = compile_graph(engine())
    variant = model.with_parameters(bore=0.1)
    # A_liner = 0.05 pi bore: 0.015708 m^2 at bore 0.1 m, 0.0137445 m^2 at 0.0875 m
    assert "A_liner = 0.05*pi*bore = 0.015708 m^2" in balance_text(variant.system, "liner")
    assert "A_liner = 0.05*pi*bore = 0.0137445 m^2" in balance_text(model.system, "liner")


def test_capacity_may_call_a_correlation():
    # a well-mixed coolant whose heat capacity follows its density at its own temperature: the C: observable
    # (read by the energy audit) is compiled like the balance (the call expanded), it used to be left as a call
    from thermograph.physics import registry
    g = EngineGraph("coolant_mass")
    g.input("T_amb")
    g.boundary("ambient", sp.Symbol("T_amb", **R_))
    T = sp.Symbol("T_jacket", **R_)
    g.fluid("jacket", registry.call("coolant_density", T) * 0.004 * 3500.0, 3500.0)
    g.convection("radiator", "jacket", "ambient", area=0.2, h=50.0)
    m = compile_graph(g, use_cache=False)
    x = np.array([350.0])
    C_expected = float(registry.expand(registry.call("coolant_density", sp.Float(350.0)))) * 0.004 * 3500.0
    assert float(m.observe(0.0, x, np.array([293.15]), np.zeros(0))["C:jacket"]) == pytest.approx(C_expected,
                                                                                                rel=1e-12)
    # dT/dt = h A (T_amb - T) / C(T)
    d = m.rhs(0.0, np.concatenate([x, np.zeros(m.q)]), np.array([293.15]), np.zeros(0))
    assert d[0] == pytest.approx(50.0 * 0.2 * (293.15 - 350.0) / C_expected, rel=1e-12)
