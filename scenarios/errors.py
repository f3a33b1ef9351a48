"""Errors with the exit codes of the command line (README.md, "Exit codes")."""

from __future__ import annotations

EXIT_PASSED, EXIT_FAILED_CRITERIA, EXIT_BAD_INPUT, EXIT_RUN_ERROR = 0, 1, 2, 3


class ScenarioError(ValueError):
    """Bad input: names the file, the field and what was expected. Exit code 2."""

    def __init__(self, file: str, field: str, message: str) -> None:
        self.file, self.field, self.message = file, field, message
        super().__init__(f"{file}: {field}: {message}")
