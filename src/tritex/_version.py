"""The one version source (read by pyproject.toml and ``tritex --version``)."""

__version__ = "0.1.0"
