"""Tests of the benchmarks' own code (tables, rows, diagnostics), beside them; planner episodes are `slow`."""
