"""Runs built from scenarios: one run, controller comparisons, the paper's report, plant
cross-validation, and Monte Carlo campaigns and tuning on Dask (``campaign/``).
"""
