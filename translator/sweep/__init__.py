"""`hatp sweep`: plan every configuration of a set of varied beliefs (docs/sweep.md).

vary.py reads the --vary file, worker.py plans configurations with one warm program per
process, engine.py spreads chunks of configurations over local processes or a Dask cluster,
results.py writes the rows (CSV, Parquet) and the summary, plots.py the figures.
"""
