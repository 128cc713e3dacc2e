"""ablations experiment (see run.py and RESULTS.md)."""
