"""The one exception type a subcommand raises for a user error (bad file, bad option)."""
from __future__ import annotations


class CliError(Exception):
    """Printed as `dialog-agent CMD: error: MESSAGE`, exit code `exit_code` (default 2)."""

    def __init__(self, message: str, exit_code: int = 2) -> None:
        super().__init__(message)
        self.exit_code = exit_code
