"""Every invalid graph raises GraphError naming the offending item; all problems are collected at once."""

import pytest
import sympy as sp

from thermograph.errors import GraphError, ThermographError
from thermograph.graph import EngineGraph


def base():
    g = EngineGraph("demo")
    g.input("T_amb")
    cp = g.parameter("cp_oil", 2100.0, "J/(kg K)")
    g.solid("block", 20000.0)
    g.fluid("sump", 10000.0, cp)
    g.stream("gallery", cp)
    g.boundary("ambient", sp.Symbol("T_amb", real=True))
    g.flow("pump", "sump", "gallery", 0.05)
    g.flow("back", "gallery", "sump", 0.05)
    g.convection("wall", "block", "gallery", area=0.01, h=500.0)
    g.convection("air", "block", "ambient", area=0.5, h=10.0)
    return g


def test_base_graph_is_valid():
    base().validate()


def test_graph_error_is_a_thermograph_error():
    assert issubclass(GraphError, ThermographError)


@pytest.mark.parametrize("mutate, message", [
    (lambda g: g.convection("x1", "block", "nowhere", area=1.0, h=1.0), r"link x1: unknown node 'nowhere'"),
    (lambda g: g.flow("x2", "sump", "gallry", 0.0), r"flow x2: unknown node 'gallry' \(did you mean gallery"),
    (lambda g: g.source("x3", sp.Symbol("Q_gas", real=True), "block"), r"source x3, power: unknown name 'Q_gas'"),
    (lambda g: g.source("x4", 10.0, "blok"), r"source x4: unknown node 'blok' \(did you mean block"),
    (lambda g: g.convection("x5", "block", "ambient", area=1.0, h=sp.Symbol("T_bock", real=True)),
     r"link x5, h: unknown name 'T_bock' \(no node 'bock'"),
    (lambda g: g.solid("cold_spot", -5.0), r"node cold_spot: heat capacity \[J/K\] must be positive, found -5"),
    (lambda g: g.convection("x6", "block", "ambient", area=0.0, h=10.0), r"link x6: area must be positive"),
    (lambda g: g.resistance("x7", "block", "ambient", -1.0), r"link x7: R must be positive"),
    (lambda g: g.solid("island", 100.0), r"node island has no path to anything"),
    (lambda g: g.flow("leak", "gallery", "ambient", 0.01),
     r"node gallery: mass flow is not conserved: in pump - out back \+ leak"),
    (lambda g: g.source("x8", 10.0, {"block": 0.5, "sump": 0.4}), r"source x8: heat fractions must sum to 1"),
    (lambda g: g.convection("x9", "block", "block", area=1.0, h=1.0), r"link x9 connects node block to itself"),
    (lambda g: g.flow("x10", "block", "sump", 0.0), r"flow x10: node block is a solid"),
    (lambda g: g.friction("x11", 10.0, "pistons", "block"), r"friction term x11: unknown group 'pistons'"),
    (lambda g: g.friction("x12", 10.0, "reciprocating", "block"), r"friction terms need the engine's swept volume"),
    (lambda g: g.parameter("loop_a", sp.Symbol("loop_b", real=True)) and
     g.parameter("loop_b", sp.Symbol("loop_a", real=True) * 2),
     r"circular parameter definition: loop_a -> loop_b -> loop_a|circular parameter definition: loop_b -> loop_a"),
    (lambda g: g.parameter("bad_param", sp.Symbol("T_amb", real=True) * 2), r"parameter bad_param uses T_amb"),
    (lambda g: g.stream("dead_end", 2100.0) and g.convection("x13", "block", "dead_end", area=1.0, h=1.0),
     r"node dead_end is a stream but no flow enters it"),
    (lambda g: g.solid("2bad", 1.0), r"node '2bad': a name must be an identifier"),
    (lambda g: g.exchanger("x14", "gallery", "block", 0.2), r"link x14: an exchanger joins two fluids; node block"),
    (lambda g: g.exchanger("x15", "gallery", "sump", 1.5, mdot_b=0.1), r"link x15: effectiveness must lie in"),
    (lambda g: g.switch("sw", 0) and g.event("ev", 1.0, {"nosuch": 1}), r"event ev: 'nosuch' is not a switch"),
    # a degC value in a K cell: 20 K would fail the run's 150-1500 K bounds at t = 0, after writing its outputs
    (lambda g: g.boundary("cell", 20.0) and g.convection("x16", "block", "cell", area=1.0, h=1.0),
     r"node cell: temperature 20 K lies outside the physical bounds of a run, 150-1500 K; temperatures are in K: "
     r"did you mean 20 degC, 293.15 K\?"),
    (lambda g: g.set_initial("sump", 80.0), r"node sump: start temperature \(initial\) 80 K lies outside"),
    # the clash names what the name is: a signal is not a "parameter/input"
    (lambda g: g.signal("T_block", 300.0, "K"), r"signal 'T_block' clashes with the temperature of node block"),
    (lambda g: g.parameter("T_sump", 300.0, "K"), r"parameter 'T_sump' clashes with the temperature of node sump"),
    (lambda g: g.set_initial("block", 2000.0), r"node block: start temperature \(initial\) 2000 K lies outside the "
     r"physical bounds of a run, 150-1500 K$"),
])
def test_invalid_graph_names_the_item(mutate, message):
    g = base()
    mutate(g)
    with pytest.raises(GraphError, match=message):
        g.validate()


def test_duplicate_names_are_refused_at_once():
    g = base()
    with pytest.raises(GraphError, match=r"duplicate name 'block'"):
        g.solid("block", 1.0)
    with pytest.raises(GraphError, match=r"duplicate name 'cp_oil'"):
        g.parameter("cp_oil", 1.0)


def test_duplicate_across_kinds_is_found_by_validation():
    g = base()
    g.source("wall", 10.0, "block")  # a source named like the link 'wall'
    with pytest.raises(GraphError, match=r"duplicate name 'wall': used by a link and a source"):
        g.validate()


def test_flow_between_different_fluids():
    g = base()
    g.fluid("coolant", 30000.0, 3500.0)
    g.flow("mix", "gallery", "coolant", 0.0)
    g.flow("mix_back", "coolant", "gallery", 0.0)
    with pytest.raises(GraphError, match=r"flow mix: nodes gallery and coolant carry fluids of different cp"):
        g.validate()


def test_all_problems_are_collected():
    g = base()
    g.convection("x1", "block", "nowhere", area=1.0, h=1.0)
    g.source("x3", sp.Symbol("Q_gas", real=True), "block")
    g.solid("island", 100.0)
    with pytest.raises(GraphError) as info:
        g.validate()
    assert len(info.value.problems) == 3
    assert "3 problems" in str(info.value)


def test_value_checks_are_made_at_every_check_temperature():
    # a heat transfer coefficient that turns negative only when warm (above 350 K): the cold and mid
    # check points (263.15 K, 320 K) pass, the fully warm one (375 K) must still be checked and fail
    g = base()
    T = sp.Symbol("T_block", real=True)
    g.convection("warm_only", "block", "ambient", area=0.1, h=350.0 - T)
    with pytest.raises(GraphError, match=r"link warm_only: h must be positive, found -25 at the nominal point \(inputs "
                                         r"at their nominal values, every node at 375 K\)"):
        g.validate()
    # and a signal that depends on a temperature carries its value at each point into the checks
    g = base()
    g.signal("dT_warm", T - 350.0, "K")
    g.convection("via_signal", "block", "ambient", area=0.1, h=-sp.Symbol("dT_warm", real=True))
    with pytest.raises(GraphError, match=r"link via_signal: h must be positive, found -25 "):
        g.validate()


def test_mass_balance_zero_by_algebra_passes():
    # a split whose parts add up to the inflow symbolically: conserved (the numbers are not even needed)
    g = base()
    f = g.parameter("split", 0.3)
    g.stream("branch", sp.Symbol("cp_oil", real=True))
    g.flows.pop("back")
    g.flow("to_branch", "gallery", "branch", 0.05 * f)
    g.flow("rest", "gallery", "sump", 0.05 * (1 - f))
    g.flow("branch_back", "branch", "sump", 0.05 * f)
    g.validate()


def test_fingerprint_follows_structure_not_values():
    g = base()
    f = g.fingerprint()
    assert g.copy().fingerprint() == f
    assert g.with_parameters(cp_oil=1900.0).fingerprint() == f  # a number is an argument of the compiled code

    def with_h(k):
        x = base()
        x.links.pop("air")
        x.convection("air", "block", "ambient", area=0.5, h=sp.sqrt(sp.Symbol("cp_oil", real=True) / 210 + k))
        return x.fingerprint()

    # the same expression built again spells the same; a change deep inside it (a leaf) does not
    assert with_h(1) == with_h(1) != f
    assert with_h(2) != with_h(1)
    other = base()
    other.parameters.pop("cp_oil")
    other.parameter("cp_oil", 2 * sp.Symbol("k", real=True))
    assert other.fingerprint() != f
