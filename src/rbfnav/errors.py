"""The project's error types: the CLI turns each into a one-line message and exit status 2."""

from __future__ import annotations


class RbfnavError(Exception):
    """Base of every error the project raises on purpose.

    ``source`` names the file (or "command line") and ``field`` the key or
    parameter at fault, so that a message can point at the problem.
    """

    def __init__(self, message: str, *, source: str | None = None, field: str | None = None):
        super().__init__(message)
        self.message = message
        self.source = source
        self.field = field

    def __str__(self) -> str:
        parts = [p for p in (self.source, self.field) if p]
        prefix = ": ".join(parts)
        return f"{prefix}: {self.message}" if prefix else self.message


class MapError(RbfnavError):
    """A map file, or a world built in code, is malformed or impossible."""


class ConfigError(RbfnavError):
    """A configuration value is missing, malformed or out of range."""


class ModelError(RbfnavError):
    """A model file is missing, truncated, corrupt or of another format."""
