"""Multi-cylinder mode: the end bulkheads are the engine's end walls (progen _Builder.bearing, end=...).

Inboard bulkheads have the crankcase mist on both faces; the first (timing end) looks with its outer face
across the chain case onto the timing cover, the last (flywheel end) is the rear face of the block, open to
ambient (Section 3.8, 10 W/(m^2 K)). The inboard bearings are then identical and the end ones cooler.
"""

import pytest

from thermograph.compile import compile_graph
from thermograph.engine.cycles import get_cycle
from thermograph.engine.generate import generate
from thermograph.simulate import Schedule, simulate

PARTS = ("outer_plate_intake", "inner_plate_exhaust", "bearing_carrier", "bearing_shell")


def _warmup(graph):
    sched = Schedule.from_cycle(get_cycle("fixed:2000:30:1200"))
    sched.signals["T_amb"] = 293.15
    return simulate(compile_graph(graph), sched, start=293.15).final_temperatures()


@pytest.fixture(scope="module")
def multi():
    return generate("viper", {"NUM_CYL": 4}, cylinders="multi")[0]


def test_end_bearings_run_cooler_than_the_inboard_ones(multi):
    T = _warmup(multi)
    for p in PARTS:
        inner = [T[f"{p}_b{j}"] for j in (2, 3, 4)]
        # inboard bulkheads see the same crankcase, mist and film: identical by symmetry
        assert max(inner) - min(inner) < 1e-6, p
        # the end ones lose heat through their outer faces: the rear to ambient, the front to the timing cover
        assert T[f"{p}_b5"] < inner[0] and T[f"{p}_b1"] < inner[0], p
    # the outer support plates, largest faces (pi/4 (R2^2 - R1^2) each), show it most
    assert T["outer_plate_intake_b3"] - T["outer_plate_intake_b5"] > 0.3


def test_the_outer_faces_cool_the_end_bearings(multi):
    # with the outer faces adiabatic (no ambient, no chain-case exchange) the end bulkheads differ from the
    # inboard ones only by the mist-wetted face they do not have (the mist is warmer than the bulkheads in a
    # warm-up, so that alone leaves them a little cooler); the outer faces' exchange cools them further
    T = _warmup(multi)
    T0 = _warmup(multi.with_parameters(h_ambient=0.0, h_chain_case=0.0))
    for p in ("outer_plate_intake", "inner_plate_exhaust", "bearing_carrier"):
        for end in ("b1", "b5"):
            assert T[f"{p}_b3"] - T[f"{p}_{end}"] > T0[f"{p}_b3"] - T0[f"{p}_{end}"], (p, end)
