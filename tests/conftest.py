"""Test hygiene only: headless plotting, one thread, no user Exudyn settings."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("EXUDYN_NO_USER_SETTINGS", "1")
for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")
