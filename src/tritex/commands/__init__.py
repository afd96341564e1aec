"""What each CLI subcommand does with its parsed arguments: call the API, write the outputs."""
