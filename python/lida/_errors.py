"""The exceptions of the lida package (raised by the compiled core and the Python layer)."""

from __future__ import annotations


class ConfigError(ValueError):
    """Bad configuration or usage: what `lida` reports with exit code 2.

    ``str(error)`` is the command's text without its ``lida: `` prefix, e.g.::

        configuration error:
          config/agents/lifting.yaml:12:5: modules[2].params.theta: expected a number, found 'x'

    Attributes:
        errors: the individual errors, one formatted line each (``file:line:col: key.path: message``).
        diagnostics: the same as dicts with the keys ``file``, ``line``, ``column``, ``path`` and
            ``message`` (line and column are 0 when unknown, e.g. for a ``set`` override).
    """

    def __init__(self, message: str, errors: list[str] | None = None, diagnostics: list[dict] | None = None):
        super().__init__(message)
        self.errors: list[str] = list(errors) if errors is not None else [message]
        self.diagnostics: list[dict] = list(diagnostics) if diagnostics is not None else []


class RuntimeFailure(RuntimeError):
    """A failure while running (I/O, a world that went unstable, ...): what `lida` reports with
    exit code 1. ``str(error)`` is the command's text after ``lida: error: ``."""
