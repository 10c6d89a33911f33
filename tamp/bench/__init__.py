"""Benchmarks as a library: repeated runs per planner and seed, their statistics and files.

``runs`` (one run: the whole solve, one motion query, OMPL), ``engine`` (where
runs execute: here, worker processes, Dask), ``stats`` (the table's rows),
``output`` (table, JSON, CSV, plot), ``command`` (``tamp bench``). This
module stays import-free: the command line's parser reads it.
"""

DEFAULT_RUNS = 50
