"""rigbench scenarios: spec and loader, runner, scorers, recording and the command line."""

__version__ = "0.1.0"
