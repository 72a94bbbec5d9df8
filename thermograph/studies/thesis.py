"""The thesis's figures each study stands beside, and the bands of issues 4 and 5's "Done means".

A band is ``(low, high)`` on the study row of the same quantity (None: open end).
Relations of the issue ("piston friction rising", "jets the largest source",
"later and less with the bulk-oil model") and of the thesis's text (Section 4.7's
"the crankshaft group shows the largest relative change") are rows of their own
whose value must be positive, so every check is a number against a band.
"""

from __future__ import annotations

#: (study, quantity) -> (thesis figure or None, band (low, high) or None, where the thesis says it)
REFERENCE: dict[tuple[str, str], tuple[float | None, tuple | None, str]] = {
    ("hot-vs-cold", "cold-start fuel"): (0.72, (0.72 * 0.95, 0.72 * 1.05), "Section 6.3.2: 0.72 kg"),
    ("hot-vs-cold", "hot-start fuel"): (0.69, (0.69 * 0.95, 0.69 * 1.05), "Section 6.3.2: 0.69 kg"),
    ("hot-vs-cold", "cold-start penalty"): (4.5, (3.5, 5.5), "Sections 6.3.2, 6.5, 7.1: 4.5 % (4.4 % in 6.3.2)"),
    # not stated as such: derived from Section 6.3.3 (96 kJ is 1 % of W_f + W_b + W_p and 7 % of W_f, Eq. 6.12)
    # and the 4.4 % of Section 6.3.2; no band (they show where the model's friction differs, see issue 5)
    ("hot-vs-cold", "friction work, cold start"): (1370.0, None, "derived, Section 6.3.3: 96 kJ = 7 % of W_f"),
    ("hot-vs-cold", "extra friction work of the cold start"):
        (420.0, None, "derived, Sections 6.3.2-6.3.3: 4.4 % of W_f + W_b + W_p = 9.6 MJ (Eq. 6.12)"),
    ("hot-vs-cold", "friction work, hot start"): (950.0, None, "derived: 1.37 MJ less 0.42 MJ"),
    ("friction-fuel", "friction saving for 1 % fuel, share of cycle friction work"):
        (7.0, (5.0, 9.0), "Section 6.3.3, Eq. 6.12: 7 %"),
    ("friction-fuel", "friction saving for 1 % fuel"): (96.0, None, "Section 6.3.3: 96 kJ"),
    ("oil-heating", "fuel benefit of 1 kW into the sump"): (1.0, (0.6, 1.3), "Section 6.4.4: just under 1 %"),
    ("oil-heating", "share of 1 kW retained in the oil"): (30.0, (20.0, 40.0), "Section 7.1, abstract: about 30 %"),
    ("oil-heating", "power for 1 % fuel"): (1000.0, None, "Section 6.4.4: 1 kW"),
    ("oil-heating", "power for 1 % fuel, mist decoupled"): (350.0, None, "Section 6.4.4: about 350 W"),
    ("oil-heating", "power for 1 % lowered by decoupling the mist"): (650.0, (0.0, None),
                                                                       "Section 6.4.4: 1 kW -> 350 W"),
    ("cooler-effectiveness", "fuel saving, effectiveness 0.2 -> 1.0"): (0.35, (None, 0.6),
                                                                        "Sections 6.4.2, 7.1: 0.3-0.4 %"),
    ("cooler-effectiveness", "piston friction change, 0.2 -> 1.0"): (None, (0.0, None),
                                                                     "Section 6.4.2: piston friction increases"),
    ("cooler-effectiveness", "bearing friction change, 0.2 -> 1.0"): (None, (None, 0.0),
                                                                      "Section 6.4.2: bearing friction falls"),
    ("local-temperature", "friction reduction, +10 K on the mid-stroke liner"): (2.3, None, "Section 7.1: 2.3 %"),
    ("local-temperature", "friction reduction, +10 K on the bearing oil"): (1.2, None, "Section 7.1: 1.2 %"),
    ("local-temperature", "liner advantage (liner minus bearing reduction)"): (1.1, (0.0, None),
                                                                               "Section 4.7: liner better"),
    ("ancillary-pumps", "fuel to drive the coolant pump"): (8.8, None, "Table 6.1: 8.8 g"),
    ("ancillary-pumps", "fuel to drive the oil pump"): (21.0, None, "Table 6.1: 21 g"),
    ("ancillary-pumps", "fuel to drive the fuel pump"): (4.3, None, "Table 6.1: 4.3 g"),
    ("ancillary-pumps", "fuel to drive all pumps"): (34.1, None, "Table 6.1 sum (31 g in Section 6.4.4)"),
    ("ancillary-pumps", "fuel saving of 1 kW driving the pumps"): (4.7, None, "Sections 6.4.4, 7.1: 4.7 %"),
    ("stop-start", "fuel saving of stop-start"): (5.0, None, "Section 6.4.1: 5 %"),
    ("oil-heat-sources", "piston cooling jets share"): (56.0, None, "Section 7.1: 56 %"),
    ("oil-heat-sources", "jets lead over the next source"): (None, (0.0, None), "Section 7.1: jets the largest"),
    ("bulk-vs-local", "rise time lag of the bulk-oil model"): (None, (0.0, None),
                                                              "Section 4.8, Fig. 4.20: bulk responds later"),
    ("bulk-vs-local", "peak rise, local minus bulk"): (None, (0.0, None), "Section 4.8, Fig. 4.20: bulk rises less"),
    # diagnostic figures stated in the thesis's text, beside the issue's: no band but the thesis's own relations
    ("hot-vs-cold", "time for the bulk oil to reach 90 degC"):
        (1100.0, None, "Chapter 7: the oil is below fully warm for around 1100 s of the cycle, read as 90 degC "
                       "(Section 3.9)"),
    ("hot-vs-cold", "time for the bulk oil to stay within 5 K of the hot start"):
        (1100.0, None, "Chapter 7's 1100 s below fully warm, read as below the fully warm (hot) start"),
    ("hot-vs-cold", "cold-start fuel over the urban part (0-780 s)"):
        (0.32, None, "Section 6.3.3: 0.32 kg in the first 780 s, the urban cycles"),
    ("hot-vs-cold", "cold-start fuel over the extra-urban part (780-1180 s)"):
        (0.41, None, "Section 6.3.3: 0.41 kg in the final 400 s, the extra-urban part"),
    ("hot-vs-cold", "crankshaft friction penalty of the cold start, highest"):
        (20.0, None, "Section 4.2.1, Fig. 4.2: around 20 kPa at its highest, when the engine starts"),
    ("hot-vs-cold", "main bearings' share of the cold-start friction work"):
        (13.0, None, "Section 5.6: 13 % of total engine friction power over an aNEDC"),
    ("hot-vs-cold", "main bearings' share of the cold-start rubbing friction work"):
        (13.0, None, "Section 5.6's 13 % read as a share of the rubbing friction (Eq. 3.35 keeps AMEP apart)"),
    ("friction-fuel", "friction saving for 1 % fuel, share of the rubbing friction work"):
        (7.0, None, "Section 6.3.3's 7 % read with W_f as the rubbing friction (Eq. 3.35 keeps AMEP apart)"),
    ("oil-heat-sources", "heat into the oil from the piston cooling jets"):
        (780.0, None, "Section 5.10: 780 kJ over the aNEDC"),
    ("oil-heat-sources", "jets' heat that stays in the oil's net heat"):
        (260.0, None, "Section 5.10: of the 780 kJ from the jets only 260 kJ appears in the net value"),
    ("oil-heat-sources", "jets' heat that stays in the oil's net heat, share"):
        (33.3, None, "Section 5.10: 260 of 780 kJ"),
    ("oil-heat-sources", "main bearing friction heat, share of the oil's heat"):
        (10.0, None, "Section 5.6: around 10 % of the total heat transferred to the oil"),
    ("warm-up-friction", "crankshaft friction, start / fully warm, 25 degC start"):
        (6.5, None, "Section 7.1: 6.5x from 20-25 degC (Section 4.7: six-fold)"),
    ("warm-up-friction", "crankshaft friction, start / fully warm, 20 degC start"):
        (6.5, None, "Section 7.1: 6.5x from 20-25 degC (Section 4.7: six-fold)"),
    ("warm-up-friction", "piston assembly friction reduction, 25 degC start"):
        (70.0, None, "Section 7.1: 0.7 bar from 20-25 degC"),
    ("warm-up-friction", "piston assembly friction reduction, 20 degC start"):
        (70.0, None, "Section 7.1: 0.7 bar from 20-25 degC"),
    ("warm-up-friction", "crankshaft minus piston assembly ratio (start / fully warm)"):
        (None, (0.0, None), "Section 4.7: the crankshaft group shows the largest relative change"),
    ("warm-up-friction", "piston assembly minus crankshaft reduction"):
        (None, (0.0, None), "Section 4.7: in absolute terms the piston's reduction is larger"),
    ("warm-up-friction", "crankshaft minus piston assembly half-fall time"):
        (None, (0.0, None), "Section 4.7: the reciprocating group falls quickly, the bearings much slower"),
    ("warm-up-friction", "bearing friction heat carried off by the oil, first minute"):
        (20.0, None, "Section 5.6 after Jarrier [98]: 20 % heats the oil at engine start (5.8: 20-30 % at 3000 rpm)"),
    ("warm-up-friction", "bearing friction heat carried off by the oil, last minute"):
        (90.0, None, "Section 5.6 after Jarrier [98]: 90 % after 40 minutes, fully warm"),
    ("oil-heat-sources", "valvetrain oil: heat from the structure over friction heat"):
        (3.5, None, "Section 4.2.3: 3-4 times more energy from the structure than from friction"),
    # issue 4's "Done means": rubbing friction (pumps excluded) within 15 % of 0.56 bar
    ("warm-up-friction", "rubbing FMEP, fully warm"):
        (56.0, (56.0 * 0.85, 56.0 * 1.15), "Section 7.1: 0.56 bar at 2000 rev/min, light load; issue 4: 15 %"),
    ("warm-up-friction", "rubbing FMEP, fully warm, every viscosity at 90 degC"):
        (56.0, None, "Section 7.1's 0.56 bar beside the friction law at its reference viscosity (Section 3.9)"),
    ("warm-up-friction", "total FMEP with the pumps, fully warm"):
        (56.0, None, "Section 7.1's 0.56 bar read as the total with the pumps (issue 4 reads it as rubbing)"),
    ("warm-up-friction", "share of the rubbing FMEP: piston assembly"):
        (44.0, None, "Section 7.1: 44/15/18/23 % for piston, crankshaft, valvetrain (the 23 % is not named)"),
    ("warm-up-friction", "share of the rubbing FMEP: crankshaft"):
        (15.0, None, "Section 7.1: 44/15/18/23 % for piston, crankshaft, valvetrain (the 23 % is not named)"),
    ("warm-up-friction", "share of the rubbing FMEP: valvetrain"):
        (18.0, None, "Section 7.1: 44/15/18/23 % for piston, crankshaft, valvetrain (the 23 % is not named)"),
}


def thesis_value(study: str, quantity: str):
    ref = REFERENCE.get((study, quantity))
    return None if ref is None else ref[0]


def within(value, band) -> bool | None:
    """True/False when ``value`` is inside/outside ``band`` (low, high); None without a band or value."""
    if band is None or value is None:
        return None
    lo, hi = band
    return (lo is None or value >= lo) and (hi is None or value <= hi)


def band_of(study: str, quantity: str):
    """The band ``(low, high)`` of a study row (None: unbanded, a figure for comparison only)."""
    ref = REFERENCE.get((study, quantity))
    return None if ref is None else ref[1]


def in_band(value, band) -> bool | None:
    """:func:`within`, except that a banded figure the study could not produce (None) misses its band."""
    if band is not None and value is None:
        return False
    return within(value, band)
