"""Processing algorithms of the ``sarstereo`` provider, one class per module."""

from .check_installation import CheckInstallationAlgorithm


def algorithm_classes():
    """Every algorithm class the provider offers, in toolbox order."""
    return [CheckInstallationAlgorithm]
