"""Benchmarks whose numbers go into docs/PERFORMANCE.md; each module has ``run(report)`` and runs alone."""
