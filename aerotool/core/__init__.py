"""The numeric core: pure functions on numbers and arrays, no I/O.

Imports numpy (and scipy where needed) only; never the CLI, output or file layers.
"""
