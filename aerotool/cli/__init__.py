"""Command-line layer: one module per subcommand, each thin (parse, one core call, render)."""
