"""Tools for the benchmark results (benchmarks/results/): track_results.py."""
