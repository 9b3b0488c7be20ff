"""One module per `heapseg` subcommand: each adds its arguments and runs; the CLI only dispatches."""
