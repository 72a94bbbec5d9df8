"""The batched BDF2 twin against the adaptive solver, and the sensor models."""

import numpy as np
import pytest
import sympy as sp

from thermograph.compile import compile_graph
from thermograph.engine.cycles import get_cycle
from thermograph.engine.demo import demo_engine
from thermograph.errors import SimulationError
from thermograph.graph.elements import Source
from thermograph.simulate import Schedule, simulate
from thermograph.validate import effects
from thermograph.validate.batch import Batch, Variant, parameter_vector
from thermograph.validate.sensors import SensorLag, SensorOffset, first_order_lag

OUT = ("T:coolant", "T:sump", "T:gallery", "T:liner_mid", "FMEP:total")


@pytest.fixture(scope="module")
def setup():
    sup, _, _ = effects.combined(demo_engine())
    model = compile_graph(sup)
    sched = Schedule.from_cycle(get_cycle("fixed:2500:60:600"))
    sched.signals["T_amb"] = 293.15
    grid = np.arange(0.0, 601.0)
    return sup, model, sched, grid, Batch(model, sched, grid, "cold", OUT)


def test_variants_match_the_adaptive_solver(setup):
    sup, model, sched, grid, batch = setup
    variants = [{}, {"k_mist": 3.0}, {"A_cold_start": 0.5, "tau_cold_start": 80.0}, {"k_sump_mass": 0.5},
                {"beta_clearance": 0.008}]
    out = batch.run([Variant(v) for v in variants])
    for i, v in enumerate(variants):
        ref = simulate(model.with_parameters(**v) if v else model, sched, 600.0, start="cold", t_eval=grid,
                       rtol=1e-9, atol=1e-9).observables
        # defect-corrected fixed-step results within a few hundredths of a kelvin (0.05 K in the first seconds
        # of a 2500 rpm start, the fastest part) and a tenth of a kPa; the noise is 1 K and 10 kPa
        for o in OUT[:4]:
            assert np.max(np.abs(out[o][i] - ref[o])) < 0.06, (v, o)
        assert np.max(np.abs(out["FMEP:total"][i] - ref["FMEP:total"])) < 0.3, v
    # the effects are far larger than that: the test can tell them apart
    assert np.max(np.abs(out["T:sump"][1] - out["T:sump"][0])) > 1.0


def test_parameter_vector_equals_with_parameters(setup):
    _, model, *_ = setup
    v = {"k_mist": 2.0, "m_oil": 3.0}
    assert np.allclose(parameter_vector(model, v), model.with_parameters(**v).p)


def test_heat_forcing_equals_an_added_source(setup):
    """Heat ``UA (T_coolant - T_sump) + 150 W`` into the sump, as a variant and as a graph source."""
    sup, model, sched, grid, batch = setup
    UA, Q0 = 4.0, 150.0
    st = list(model.states)
    a = np.zeros(model.n)
    a[st.index("coolant")], a[st.index("sump")] = UA, -UA
    out = batch.run([Variant(heat=[("sump", a, np.full(grid.size, Q0))])])
    g = sup.copy()
    expr = UA * (sp.Symbol("T_coolant", real=True) - sp.Symbol("T_sump", real=True)) + Q0
    g.sources["extra"] = Source("extra", expr, {"sump": sp.Integer(1)})
    g._order.append(("sources", "extra"))
    ref = simulate(compile_graph(g), sched, 600.0, start="cold", t_eval=grid, rtol=1e-9, atol=1e-9).observables
    assert np.max(np.abs(out["T:sump"][0] - ref["T:sump"])) < 0.03
    assert np.max(np.abs(out["T:sump"][0] - batch.base["T:sump"])) > 1.0


def test_added_fmep_shows_in_the_total(setup):
    *_, grid, batch = setup
    out = batch.run([Variant(fmep=np.full(grid.size, 5.0))])
    assert np.allclose(out["FMEP:total"][0] - batch.base["FMEP:total"], 5.0, atol=1e-6)


def test_extra_variants_of_the_first_run_equal_later_runs(setup):
    # the variants integrated with the base run (for the defect correction) are corrected the same way as a
    # later run, the added FMEP included: the two must agree to round-off
    sup, model, sched, grid, batch = setup
    extra = [Variant({"k_mist": 3.0}), Variant(fmep=np.full(grid.size, 5.0))]
    b2 = Batch(model, sched, grid, "cold", OUT, reference=batch.reference, extra=extra)
    later = b2.run(extra)
    for o in OUT:
        assert np.allclose(b2.extra_outputs[o], later[o], atol=1e-9), o
    assert np.allclose(b2.extra_outputs["FMEP:total"][1] - b2.base["FMEP:total"], 5.0, atol=1e-6)


def test_a_variant_that_cannot_be_integrated_changes_nothing(setup):
    # heat of 1e305 W drives the temperatures to infinity (SimulationError inside the block): the other columns
    # are still integrated exactly, the bad one reproduces the base and is named in ``failed``
    *_, grid, batch = setup
    bad = Variant(heat=[("sump", None, np.full(grid.size, 1e305))], label="runaway")
    good = Variant({"k_mist": 3.0})
    out = batch.run([good, bad])
    alone = batch.run([good])
    for o in OUT:
        assert np.allclose(out[o][0], alone[o][0], atol=1e-9), o
        assert np.allclose(out[o][1], batch.base[o], atol=1e-9), o
    assert "runaway" in batch.failed


def test_grid_must_be_uniform(setup):
    _, model, sched, _, _ = setup
    with pytest.raises(SimulationError, match="uniform"):
        Batch(model, sched, np.array([0.0, 1.0, 3.0, 4.0]), "cold", OUT)


def test_first_order_lag_exact():
    t = np.arange(0.0, 300.0)
    x = np.minimum(t, 100.0)
    y = first_order_lag(x, 20.0, 1.0)
    # ramp response of tau y' = x - y from y(0) = 0: y = t - tau (1 - exp(-t/tau))
    assert y[50] == pytest.approx(50 - 20 * (1 - np.exp(-50 / 20)), rel=1e-10)
    # after the ramp stops the lag closes exponentially: at t = 200, 100 - 20 (e^{5} - 1) e^{-10} ... from y(100)
    y100 = 100 - 20 * (1 - np.exp(-5))
    assert y[200] == pytest.approx(100 - (100 - y100) * np.exp(-100 / 20), rel=1e-10)
    assert np.array_equal(first_order_lag(x, 0.0, 1.0), x)


def test_sensor_candidates_and_rows():
    base = {"T:sump": np.linspace(300.0, 360.0, 11)}
    off = SensorOffset("T:sump")
    assert np.allclose(off.transform([1.5], base)["T:sump"], base["T:sump"] + 1.5)
    lag = SensorLag("T:sump", 1.0)
    assert lag.transform([10.0], base)["T:sump"][-1] < base["T:sump"][-1]
    g = demo_engine()
    pg = lag.patch(g, {"tau_sensor_sump": 30.0}).apply(g)
    assert pg.nodes["tc_sump"].group == "sensor" and "sensor_sump" in pg.signals
    model = compile_graph(pg)
    sched = Schedule.from_cycle(get_cycle("fixed:2500:60:400"))
    sched.signals["T_amb"] = 293.15
    r = simulate(model, sched, 400.0, start="cold")
    obs = r.observables
    # the modelled thermocouple lags its node during the warm-up by about tau x dT/dt
    slope = np.gradient(obs["T:sump"], r.time)[300]
    assert obs["T:sump"][300] - obs["sensor_sump"][300] == pytest.approx(30.0 * slope, rel=0.15)
    pg2 = off.patch(g, {"offset_sump": 2.0}).apply(g)
    obs2 = simulate(compile_graph(pg2), sched, 400.0, start="cold").observables
    assert np.allclose(obs2["sensor_sump"] - obs2["T:sump"], 2.0)
