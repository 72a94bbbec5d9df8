"""The energy-audit bars draw friction heat by friction group, in the groups' colours (audit R1).

Thirteen friction terms in five alternating purples could not be told apart; the terms are in the tables.
"""

from thermograph.report.plots import _GROUPS, _SOURCES, GROUP_COLOURS, stacked_balance


def _groups():
    return {"block": {"sources": {"gas": 300.0}, "friction": {"piston_skirt": 40.0, "piston_rings": 10.0,
                                                                "main_bearings": 5.0},
                      "exchange": {"coolant": -320.0}, "storage": 35.0},
            "coolant": {"sources": {}, "friction": {}, "exchange": {"block": 320.0}, "storage": 320.0}}


def test_friction_heat_is_drawn_by_group_in_the_groups_colours():
    groups = {"piston_skirt": "reciprocating", "piston_rings": "reciprocating", "main_bearings": "crankshaft"}
    svg = stacked_balance(_groups(), friction_groups=groups)
    assert "friction reciprocating" in svg and "friction crankshaft" in svg
    assert "piston_skirt" not in svg and "main_bearings" not in svg
    assert GROUP_COLOURS["reciprocating"] in svg and GROUP_COLOURS["crankshaft"] in svg
    # without the map, each term is its own entry, as before
    assert "friction piston_skirt" in stacked_balance(_groups())


def test_no_other_family_takes_a_friction_groups_colour():
    taken = {c.lower() for c in GROUP_COLOURS.values()}
    assert not taken & {c.lower() for c in _SOURCES + _GROUPS}


def test_oil_heat_lines_keep_their_colour_whatever_the_legend_order():
    # the VIPER's and the CVH's pages listed the exchanges in another order, and the palette followed the order
    # (audit R22): "exchange with block" was orange on one page and blue on the other
    from thermograph.report.plots import named_colours
    viper = named_colours(["exchange with crank", "exchange with block", "exchange with head", "friction: crankshaft",
                           "source: oil_heater"])
    cvh = named_colours(["exchange with head", "friction: crankshaft", "exchange with block", "source: oil_heater"])
    for name in ("exchange with block", "exchange with head", "friction: crankshaft"):
        assert viper[name] == cvh[name], name
    assert viper["friction: crankshaft"] == GROUP_COLOURS["crankshaft"]
    assert len(set(viper.values())) == len(viper)  # and no two lines alike
