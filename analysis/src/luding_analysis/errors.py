"""Exceptions with messages meant for the command line."""

from __future__ import annotations


class AnalysisError(Exception):
    """Base class: anything the CLI reports as an error and exits non-zero on."""


class MissingFileError(AnalysisError):
    """A run directory, log, dump or provenance file that is not there."""


class LogReadError(AnalysisError):
    """A log that cannot be read, is empty, or holds no thermo output."""


class MissingColumnsError(AnalysisError):
    """A log without the thermo columns an analysis needs."""

    def __init__(self, source: str, missing: list[str], present: list[str], purpose: str):
        self.missing = list(missing)
        self.present = list(present)
        super().__init__(
            f"{source}: missing column(s) {', '.join(missing)} needed for {purpose} "
            f"(columns present: {' '.join(present) or 'none'}; map other names with --alias RAW=NAME)"
        )


class FitWindowError(AnalysisError):
    """A fit window with too few data points."""


class DumpError(AnalysisError):
    """A dump that cannot be used (no frames, no radius column, triclinic box, ...)."""
