"""rigbench scenarios: spec and loader, runner, families, batch, gate, recording and the command line."""

from rigbench import __version__

__all__ = ["__version__"]
