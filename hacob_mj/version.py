"""The package version, recorded in every trial, summary and manifest (a module of its own
so that those writers need not import the package's ``__init__``)."""
__version__ = "0.1.0"
