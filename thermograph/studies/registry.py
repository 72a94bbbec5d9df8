"""The studies by name (issue 5) and running one or all of them on an engine graph."""

from __future__ import annotations

from pathlib import Path

from thermograph.engine.vehicle import vehicle_name
from thermograph.errors import ThermographError
from thermograph.studies import (ancillary_pumps, bulk_vs_local, cooler_effectiveness, friction_fuel, hot_vs_cold,
                                 local_temperature, oil_heat_sources, oil_heating, stop_start, warm_up_friction)
from thermograph.studies.runner import NotApplicable, StudyContext, StudyResult

#: Study name -> its function ``study(ctx) -> StudyResult``, in the issue's order (then warm-up-friction,
#: the group-by-group friction statements of Sections 4.7 and 7.1).
STUDIES = {m.NAME: m.study for m in (hot_vs_cold, friction_fuel, oil_heating, cooler_effectiveness,
                                     local_temperature, ancillary_pumps, stop_start, oil_heat_sources,
                                     bulk_vs_local, warm_up_friction)}


def study_names() -> list[str]:
    return list(STUDIES)


def run_study(name: str, graph, out=None, ctx: StudyContext | None = None, t_end: float | None = None,
              progress=None, writer=None):
    """Run study ``name`` (or ``all``) on ``graph``; with ``out``, ``writer(result, folder, engine_name)`` writes
    its outputs into ``out`` (``out/<name>`` for all) as each study finishes.

    The writer comes from the caller (the command line passes
    :func:`thermograph.report.study_page.write_study`): drawing and pages belong to the report
    layer, above this one.

    Returns the :class:`~thermograph.studies.runner.StudyResult` (a list of them for ``all``). With ``all``,
    a study the engine lacks the parts for does not stop the others: they run, and one
    :class:`~thermograph.errors.ThermographError` names every study that could not.
    """
    ctx = ctx or StudyContext(graph, t_end=t_end, progress=progress)
    if name == "all":
        # every study that the engine has the parts for runs; the others are named together at the end
        results, failed = [], []
        for n in STUDIES:
            folder = None if out is None else Path(out) / n
            try:
                results.append(run_study(n, graph, folder, ctx, writer=writer))
            except NotApplicable as exc:  # a page that says why, not a failure
                result = StudyResult(n, n, [], f"Not applicable to {graph.name}: {exc.message}", applicable=False)
                if folder is not None:
                    writer(result, folder, graph.name)
                results.append(result)
            except ThermographError as exc:
                failed.append(f"{n} ({exc})")
        if failed:
            raise ThermographError(f"{len(failed)} of {len(STUDIES)} studies could not run: " + "; ".join(failed)
                                   + (f"; the other {len(results)} wrote their outputs" if results else ""))
        return results
    if name not in STUDIES:
        raise ThermographError(f"unknown study {name!r}: expected one of {', '.join(STUDIES)} or all")
    asked = ctx.vehicle_cycles
    result = STUDIES[name](ctx)
    # the car only where the study drove an NEDC-based cycle (a fixed-speed warm-up has none: audit S4)
    result.vehicle = vehicle_name(graph) if ctx.vehicle_cycles > asked else ""
    if out is not None:
        if writer is None:
            raise ThermographError("run_study(out=...) needs a writer, e.g. thermograph.report.study_page.write_study")
        writer(result, out, graph.name)
    return result
