"""Report layer: summary.json, the HTML report and the Excel workbook of a run, comparisons of runs.

Reads results (:class:`thermograph.simulate.Result`) and summaries only.

- :mod:`~thermograph.report.summary` ``engine_summary(result, cycle, start)``: the numbers of a run;
  :mod:`~thermograph.simulate.balances`, :mod:`~thermograph.report.energy_groups`,
  :mod:`~thermograph.simulate.heat_paths` compute them from the solver's energy integrals.
- :mod:`~thermograph.report.html` ``write_run_report(path, result, summary)``: ``report.html``
  (template ``templates/report.html.j2``; plots :mod:`~thermograph.report.plots`,
  :mod:`~thermograph.report.graph_drawing`; equations :mod:`~thermograph.report.equations`,
  :mod:`~thermograph.report.mathml`).
- :mod:`~thermograph.report.excel` ``write_audit(path, result, summary)``: ``audit.xlsx`` from the template
  workbook ``templates/audit_template.xlsx`` (renderer :mod:`~thermograph.report.xltemplate`).
- :mod:`~thermograph.report.compare`: several runs side by side (HTML and workbook).
- :mod:`~thermograph.report.progress` ``ProgressBar``: ``simulate(..., progress=ProgressBar(...))``.
- :mod:`~thermograph.report.examples`: ``python -m thermograph.report.examples`` regenerates ``reports/``.
"""
