"""Errors raised when a dataset file is missing, malformed or inconsistent."""

from __future__ import annotations

from pathlib import Path


class DatasetError(ValueError):
    """A dataset file cannot be used. The message names the file, the field and the fix."""

    def __init__(self, message: str, *, path: str | Path | None = None, field: str | None = None):
        super().__init__(message)
        self.path = None if path is None else Path(path)
        self.field = field
