"""Offline datasets: generation, on-disk formats and validated loading."""
