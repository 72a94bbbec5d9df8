"""The legacy bulk-oil friction model (thesis Eq. 3.27-3.32, after Patton et al. [25]): every term at the
bulk oil's viscosity, with the cold-start correction of Eq. 4.3-4.4.

FMEP [kPa]; N [rev/min]; geometry [m]; temperatures [K]; pressures [Pa].
"""

from __future__ import annotations

from thermograph.physics import oil as _oil
from thermograph.physics.friction.constants import ORIGINAL, PNH_1989, T_REF
from thermograph.physics.friction.crankshaft import (crankshaft_main_bearing_fmep, crankshaft_seal_fmep,
                                                     crankshaft_turbulent_dissipation_fmep)
from thermograph.physics.friction.pumps import auxiliary_pnh_fmep
from thermograph.physics.friction.reciprocating import (big_end_bearing_fmep, piston_ring_fmep, piston_skirt_fmep,
                                                        ring_gas_loading_fmep)
from thermograph.physics.friction.terms import PNHGeometry
from thermograph.physics.friction.valvetrain import (cam_bearing_fmep, camshaft_seal_fmep, flat_follower_fmep,
                                                     oscillating_hydrodynamic_fmep, oscillating_mixed_fmep,
                                                     roller_follower_fmep)
from thermograph.physics.friction.viscosity import cold_start_factor, viscosity_ratio_factor


def legacy_fmep_breakdown(N, geometry: PNHGeometry, T_oil, p_i, p_a, t=None, T_oil_start=None,
                          constants: dict = ORIGINAL, follower: str = "flat", n=0.24, T_0=T_REF,
                          W1=_oil.SAE_5W30_WALTHER.W1, W2=_oil.SAE_5W30_WALTHER.W2):
    """Legacy PROMETS friction: PNH terms at fully warm, scaled by bulk oil viscosity.

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    geometry
        Engine geometry.
    T_oil
        Bulk (sump) oil temperature. [K]
    p_i
        Intake manifold pressure (gas-loading term). [Pa]
    p_a
        Ambient pressure. [Pa]
    t
        Time since start for the cold-start correction, or None to omit it. [s]
    T_oil_start
        Oil temperature at start for Eq. 4.4 (defaults to T_oil). [K]
    constants
        C constants (default Table 4.1 "Original"; ``C_rf`` from PNH if absent).
    follower
        ``"flat"`` or ``"roller"``: which follower term of Eq. 3.29 is used.
    n
        Bulk viscosity index, 0.24 (Eq. 3.32). [-]
    T_0
        Fully warm reference temperature, 90 degC. [K]
    W1, W2
        Walther constants of the oil (Eq. 4.11, Table 4.3; default 5W-30). [-]

    Returns
    -------
    dict
        Fully warm FMEP [kPa] of each term, the groups, ``fully_warm`` (Eq. 3.31),
        ``factor`` (viscosity x cold start) and ``total`` (Eq. 3.32 x C_f).

    Notes
    -----
    Eq. 3.27-3.31 with ``1 + 1000/N`` and the gas-loading term (PNH form), auxiliary
    Eq. 3.30 (corrected to PNH's 5.22e-3), Eq. 3.32 ``FMEP_wu = FMEP_fw (mu/mu_0)^0.24``
    applied to the whole total with the Walther (kinematic) viscosity of the bulk oil
    (Sec. 3.9: PROMETS used Eq. 4.11); the kinematic ratio differs from the dynamic one
    by the density ratio (< 3 % between 40 and 90 degC, < 1 % after the 0.24 power).
    Optional cold-start correction C_f (Eq. 4.3-4.4) multiplies the result (Sec. 4.1).
    """
    c = {**PNH_1989, **constants}
    g = geometry
    out = {
        "crank_seals": crankshaft_seal_fmep(g.D_b, g.B, g.S, g.n_c, c["C_cs"]),
        "main_bearings": crankshaft_main_bearing_fmep(N, g.D_b, g.L_b, g.n_b, g.B, g.S, g.n_c, c["C_cb"]),
        "turbulent_dissipation": crankshaft_turbulent_dissipation_fmep(N, g.D_b, g.n_b, g.n_c, c["C_td"]),
        "piston_skirt": piston_skirt_fmep(N, g.B, g.S, c["C_ps"]),
        "piston_rings": piston_ring_fmep(N, g.B, c["C_pr"], N_0=1000.0),
        "ring_gas_loading": ring_gas_loading_fmep(N, g.S, p_i, p_a, g.r_c),
        "big_ends": big_end_bearing_fmep(N, g.D_be, g.L_be, g.n_be, g.B, g.S, g.n_c, c["C_be"]),
        "cam_seals": camshaft_seal_fmep(c["C_vs"]),
        "cam_bearings": cam_bearing_fmep(N, g.n_cb, g.B, g.S, g.n_c, c["C_vb"]),
        "oscillating_hydrodynamic": oscillating_hydrodynamic_fmep(N, g.L_v, g.n_v, g.B, g.S, g.n_c, c["C_oh"]),
        "oscillating_mixed": oscillating_mixed_fmep(N, g.L_v, g.n_v, g.S, g.n_c, c["C_om"], N_0=1000.0),
        "auxiliary": auxiliary_pnh_fmep(N),
    }
    if follower == "roller":
        out["roller_follower"] = roller_follower_fmep(N, g.n_v, g.S, g.n_c, c["C_rf"])
    else:
        out["flat_follower"] = flat_follower_fmep(N, g.n_v, g.S, g.n_c, c["C_ff"], N_0=1000.0)
    out["crankshaft"] = out["crank_seals"] + out["main_bearings"] + out["turbulent_dissipation"]
    out["reciprocating"] = out["piston_skirt"] + out["piston_rings"] + out["ring_gas_loading"] + out["big_ends"]
    out["valvetrain"] = (out["cam_seals"] + out["cam_bearings"] + out.get("flat_follower", 0.0)
                         + out.get("roller_follower", 0.0) + out["oscillating_hydrodynamic"]
                         + out["oscillating_mixed"])
    out["fully_warm"] = out["crankshaft"] + out["reciprocating"] + out["valvetrain"] + out["auxiliary"]
    factor = viscosity_ratio_factor(_oil.walther(T_oil, W1, W2), _oil.walther(T_0, W1, W2), n)
    if t is not None:
        factor = factor * cold_start_factor(t, T_oil if T_oil_start is None else T_oil_start)
    out["factor"] = factor
    out["total"] = out["fully_warm"] * factor
    return out
