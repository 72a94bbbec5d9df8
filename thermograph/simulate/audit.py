"""Energy audit of a run: integrated heat of every edge and source, storage, closure.

The closure is ``sum of external energies into the network - storage change``
where external energies are heat sources, friction heat dissipated in the
model, and heat exchanged with boundary nodes (links and flows). Internal edges
are reported but cancel in the closure. The energies come from integrals that
the solver carries as states, so the closure measures the consistency of the
compiled balances and the integration, not a quadrature of sampled output.
"""

from __future__ import annotations

from dataclasses import dataclass, field

#: Smallest throughput a closure is measured against. [J]
THROUGHPUT_FLOOR_J = 1.0
#: Runs must close to better than this fraction of the throughput (DESIGN.md).
CLOSURE_TOLERANCE = 1e-6


@dataclass
class EnergyAudit:
    """Cycle energies [J]; ``closure_relative`` = |closure| / throughput."""

    energies: dict[str, float]
    external: dict[str, int]
    storage: dict[str, float]
    closure: float
    throughput: float
    groups: dict[str, float] = field(default_factory=dict)

    @property
    def closure_relative(self) -> float:
        # against at least 1 J: a run in which nothing happens (an engine standing at ambient) has a throughput of
        # round-off, and its closure, the same round-off, would read as 100 %
        return abs(self.closure) / max(self.throughput, THROUGHPUT_FLOOR_J)

    @property
    def closes(self) -> bool:
        return self.closure_relative < CLOSURE_TOLERANCE

    def summary(self) -> dict:
        return {
            "closure_J": self.closure,
            "throughput_J": self.throughput,
            "closure_relative": self.closure_relative,
            "closes": self.closes,
            "storage_J": dict(self.storage),
            "external_J": {k: self.external[k] * self.energies[k] for k in self.external},
            "edges_J": dict(self.energies),
        }


def make_audit(quadrature_names, external, E_end, E_start, capacities, states, T_end, T_start) -> EnergyAudit:
    energies = {name: float(e1 - e0) for name, e1, e0 in zip(quadrature_names, E_end, E_start)}
    storage = {s: float(c * (t1 - t0)) for s, c, t1, t0 in zip(states, capacities, T_end, T_start)}
    ext = {k: external[k] for k in quadrature_names if k in external}
    into = sum(sign * energies[k] for k, sign in ext.items())
    stored = sum(storage.values())
    throughput = sum(abs(energies[k]) for k in ext) + sum(abs(v) for v in storage.values())
    return EnergyAudit(energies, ext, storage, into - stored, float(throughput))

