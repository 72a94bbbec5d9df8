"""The thesis's studies (Chapters 4-6) as ``thermograph study NAME WORKBOOK``: see :mod:`thermograph.studies.registry`.

Each study module says exactly what it computes; :mod:`~thermograph.studies.transforms`
holds the graph variants (heater, mist decoupled, viscosity offsets, bulk-oil
viscosity, imposed coolant, friction and pump factors) and
:mod:`~thermograph.studies.thesis` the thesis's figures and the issue's bands.
"""

from thermograph.studies.registry import STUDIES, run_study, study_names

__all__ = ["STUDIES", "run_study", "study_names"]
