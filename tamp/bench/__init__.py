"""Benchmarks as a library: repeated runs per planner and seed, their statistics and files."""
