"""The experiments of trackfw: one package per experiment, each with its RESULTS.md.

Installed from the checkout with ``pip install -e ./experiments`` (its own small
distribution, never part of trackfw's wheel); see experiments/README.md.
"""
