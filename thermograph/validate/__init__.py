"""Model versus measurements: compare, see where the model fails, find the missing effect, add it.

- :mod:`~thermograph.validate.measurements` reads test-bed files (CSV or xlsx, any subset of signals,
  irregular sampling, gaps), :mod:`~thermograph.validate.metrics` scores the model and estimates the
  noise floor, :mod:`~thermograph.validate.compare` runs the model on the measured test;
- :mod:`~thermograph.validate.localise` says where it fails (signal x phase map, residuals against
  drivers, nodal energy residuals, calibration or structure);
- :mod:`~thermograph.validate.effects` is the library of candidate effects as nested graph patches,
  :mod:`~thermograph.validate.sensors` the sensor models, :mod:`~thermograph.validate.discovery` the
  generic heat and friction terms; :mod:`~thermograph.validate.batch` integrates many variants at
  once for :mod:`~thermograph.validate.fitting`; :mod:`~thermograph.validate.ranking` decides;
- :mod:`~thermograph.validate.diagnose` puts it together and applies a candidate,
  :mod:`~thermograph.validate.report` writes ``diagnosis.json`` and the page,
  :mod:`~thermograph.validate.synthetic` makes measurements with a hidden effect for the tests.
"""
