"""Errors windres raises for bad input (shown to CLI users as one line, never a traceback)."""


class InputError(ValueError):
    """A user-supplied input (file, pose, option) is invalid; the message names what and where."""


class MissingExtraError(ImportError):
    """An optional dependency is not installed; the message names the extra to install."""

    def __init__(self, module: str, extra: str):
        super().__init__(f"this feature needs '{module}': install it with  pip install 'windres[{extra}]'")
        self.module = module
        self.extra = extra


def require(module: str, extra: str):
    """Import an optional heavy dependency where it is used, with a helpful error if absent."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise MissingExtraError(module, extra) from exc
