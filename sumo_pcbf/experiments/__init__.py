"""Experiments built on :func:`sumo_pcbf.runner.run`.

- :mod:`sumo_pcbf.experiments.paper`: the paper's four experiments (``sumo-pcbf paper``), with
  :mod:`sumo_pcbf.experiments.paper_report` writing their report and figures.

Nothing is imported here, so importing one experiment never loads another (or SUMO, or matplotlib).
"""
