"""Bundled aircraft files (data only)."""
