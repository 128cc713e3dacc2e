"""crossing experiment (see run.py and RESULTS.md)."""
