"""IMM against single motion models on the bend under tracker=best (see run.py)."""
