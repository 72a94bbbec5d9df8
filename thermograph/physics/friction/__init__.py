"""Engine friction: Patton-Nitschke-Heywood (PNH) terms, local-temperature and legacy bulk-oil models.

Every term returns a friction mean effective pressure, FMEP [kPa], at the reference
(fully warm) viscosity. The viscosity correction is separate: a term's warm-up value is
``fmep * viscosity_ratio_factor(mu, mu_0, n)`` with the index n and the temperature
that sets mu listed in :data:`FRICTION_TERMS` (the declarative table the compiler
reads). The pumps (Eq. 4.10) scale only their speed terms, so they take the factor as
an argument. Engine speed N is in [rev/min] as in the correlations; geometry is in [m].

The package, by what each module models:

- :mod:`~thermograph.physics.friction.constants`: Table 4.1 (revised, original), PNH 1989, the pump table;
  the units of the constants and the two printing errors of Table 4.1 found against PNH;
- :mod:`~thermograph.physics.friction.viscosity`: the viscosity ratio and cold-start factors;
- :mod:`~thermograph.physics.friction.crankshaft`, :mod:`~thermograph.physics.friction.reciprocating`,
  :mod:`~thermograph.physics.friction.valvetrain`, :mod:`~thermograph.physics.friction.pumps`: the terms of
  each group (Eq. 4.5, 4.7, 4.9, 4.10);
- :mod:`~thermograph.physics.friction.terms`: the local model's term table and breakdown;
- :mod:`~thermograph.physics.friction.legacy`: the bulk-oil model (Eq. 3.27-3.32).

Every name is importable from the package (``from thermograph.physics.friction import piston_skirt_fmep``),
and the correlation registry offers the functions as ``friction_<name>`` as when this was one module.

Sources: thesis Eq. 3.27-3.32 (legacy, after Patton et al. [25]), Eq. 4.1-4.10 and
Table 4.1 (local model, after Shayler, Leong et al. [26], [27], [71]); PNH SAE 890836;
Sandoval and Heywood SAE 2003-01-0725 (1 + 500/N, (mu/mu0)^0.5).
"""

from thermograph.physics.friction.constants import ORIGINAL, PNH_1989, PUMPS, REVISED, T_REF
from thermograph.physics.friction.crankshaft import (crankshaft_main_bearing_fmep, crankshaft_seal_fmep,
                                                     crankshaft_turbulent_dissipation_fmep)
from thermograph.physics.friction.legacy import legacy_fmep_breakdown
from thermograph.physics.friction.pumps import (auxiliary_pnh_fmep, coolant_pump_fmep, fuel_pump_fmep, oil_pump_fmep,
                                                pump_fmep)
from thermograph.physics.friction.reciprocating import (big_end_bearing_fmep, piston_ring_fmep, piston_skirt_fmep,
                                                        ring_gas_loading_fmep)
from thermograph.physics.friction.terms import (FRICTION_TERMS, GROUPS, ROLLER_FOLLOWER_TERM, FrictionTerm,
                                                PNHGeometry, local_fmep_breakdown, term_fmep)
from thermograph.physics.friction.valvetrain import (cam_bearing_fmep, camshaft_seal_fmep, flat_follower_fmep,
                                                     oscillating_hydrodynamic_fmep, oscillating_mixed_fmep,
                                                     roller_follower_fmep)
from thermograph.physics.friction.viscosity import cold_start_factor, viscosity_ratio_factor, vogel_viscosity_factor

__all__ = [
    "REVISED", "ORIGINAL", "PNH_1989", "PUMPS", "T_REF",
    "viscosity_ratio_factor", "vogel_viscosity_factor", "cold_start_factor",
    "crankshaft_seal_fmep", "crankshaft_main_bearing_fmep", "crankshaft_turbulent_dissipation_fmep",
    "piston_skirt_fmep", "piston_ring_fmep", "ring_gas_loading_fmep", "big_end_bearing_fmep",
    "camshaft_seal_fmep", "cam_bearing_fmep", "flat_follower_fmep", "roller_follower_fmep",
    "oscillating_hydrodynamic_fmep", "oscillating_mixed_fmep",
    "pump_fmep", "coolant_pump_fmep", "oil_pump_fmep", "fuel_pump_fmep", "auxiliary_pnh_fmep",
    "PNHGeometry", "FrictionTerm", "FRICTION_TERMS", "ROLLER_FOLLOWER_TERM", "GROUPS",
    "term_fmep", "local_fmep_breakdown", "legacy_fmep_breakdown",
]
