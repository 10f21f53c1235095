"""Typed errors raised by ``core``.

Messages are English sentences that say what is wrong; ``hint`` says how to fix
it.  The Processing provider wraps them in ``QgsProcessingException`` and the
GUI shows them in the message bar, so neither ever shows a traceback.
"""

from __future__ import annotations


class SarStereoError(Exception):
    """Base class of every error ``core`` raises on purpose.

    Args:
        message: what is wrong, as a sentence.
        hint: how the user can fix it (optional), as a sentence.
    """

    def __init__(self, message: str, hint: str | None = None):
        super().__init__(message)
        self.message = message
        self.hint = hint

    def __str__(self) -> str:
        if self.hint:
            return f"{self.message} {self.hint}"
        return self.message


class InputError(SarStereoError):
    """An input (file, parameter, table) is unusable as given."""


class MetadataError(InputError):
    """Sensor metadata is unreadable, incomplete or of an unknown format."""


class RpcError(InputError):
    """An RPC is missing, malformed or unusable."""


class ValidityError(InputError):
    """A request lies outside a model's validity domain (heights, image extent)."""


class NoOverlapError(InputError):
    """Two images (or an image and an area) do not overlap."""


class InsufficientDataError(InputError):
    """Too few points (tie points, GCPs, valid pixels) for the requested model."""


class AccuracyError(SarStereoError):
    """A result misses the accuracy it must have (an RPC whose check grid exceeds the limit)."""


class ConvergenceError(SarStereoError):
    """An iterative computation did not converge."""


class DependencyError(SarStereoError):
    """A Python package the operation needs is not installed."""


class OutputError(SarStereoError):
    """An output cannot be written where it was asked for."""


class ClusterError(SarStereoError):
    """A Dask cluster cannot be reached, has no workers, or its workers cannot run the plugin's jobs."""


class Cancelled(Exception):  # noqa: N818  (a state, not an error)
    """The user cancelled the operation; nothing was written."""

    def __init__(self, message: str = "Cancelled by the user; no output was written."):
        super().__init__(message)
