"""Energy audit of every node group: what heats it, where its heat goes, what it stores.

A group is the free ``group`` label of the nodes (``block``, ``head``, ``oil``
...). For each group of non-boundary nodes the audit over the run is

    sum of heat sources + friction dissipated in it + heat from other groups
    = storage change (sum C dT of its state nodes) + closure

with heat exchanged through links and mass flows between a node of the group
and a node outside it, named by the other node's group (a boundary node by its
group, or its name when it has none). Heat between two nodes of the same group
cancels and is not listed. Energies in kJ.
"""

from __future__ import annotations

from thermograph.simulate.balances import Term, group_of


def _label(node) -> str:
    if node.kind == "boundary" and not node.group:
        return node.name
    return group_of(node)


def group_audit(result, terms: list[Term]) -> dict[str, dict]:
    """Audit of each node group [kJ] (module notes), in the order the groups first appear.

    Returns
    -------
    dict
        ``{group: {"nodes": [...], "sources": {name: kJ}, "friction": {name: kJ},
        "exchange": {other group: kJ into this group}, "storage": kJ, "in": kJ,
        "closure": kJ, "exact": bool, "sources_total", "friction_total", "exchange_in" (sum of the
        positive exchanges), "exchange_out" (of the negative ones): kJ}}``.
    """
    g = result.model.graph
    storage = result.audit.storage if result.audit is not None else {}
    groups: dict[str, dict] = {}
    for n in g.nodes.values():
        if n.kind == "boundary":
            continue
        grp = groups.setdefault(group_of(n), {"nodes": [], "sources": {}, "friction": {}, "exchange": {},
                                               "storage": 0.0, "exact": True})
        grp["nodes"].append(n.name)
        grp["storage"] += storage.get(n.name, 0.0) / 1e3
    for x in terms:
        grp = groups[group_of(g.nodes[x.node])]
        if x.kind in ("link", "flow"):
            other = g.nodes[x.other]
            if other.kind != "boundary" and group_of(other) == group_of(g.nodes[x.node]):
                continue
            bucket, key = grp["exchange"], _label(other)
        else:
            bucket, key = grp["sources" if x.kind == "source" else "friction"], x.name
        bucket[key] = bucket.get(key, 0.0) + x.total / 1e3
        grp["exact"] = grp["exact"] and x.exact
    for grp in groups.values():
        grp["sources_total"] = sum(grp["sources"].values(), 0.0)
        grp["friction_total"] = sum(grp["friction"].values(), 0.0)
        grp["exchange_in"] = sum((v for v in grp["exchange"].values() if v > 0), 0.0)
        grp["exchange_out"] = sum((v for v in grp["exchange"].values() if v < 0), 0.0)
        grp["in"] = grp["sources_total"] + grp["friction_total"] + sum(grp["exchange"].values(), 0.0)
        grp["closure"] = grp["in"] - grp["storage"]
    return groups


def exchange_matrix(groups: dict[str, dict]) -> dict[str, dict[str, float]]:
    """Net heat [kJ] from each group (rows) into each other group or boundary (columns) over the run."""
    out: dict[str, dict[str, float]] = {}
    for name, grp in groups.items():
        for other, e in grp["exchange"].items():
            out.setdefault(other, {})[name] = e
    return out
