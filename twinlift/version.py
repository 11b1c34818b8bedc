"""The version of twinlift, in one place: read by twinlift.__version__, the command-line
tools' --version, the provenance of results and campaigns, and pyproject.toml (setuptools'
dynamic version)."""

__version__ = "0.2.0"
