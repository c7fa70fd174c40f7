"""A plugin whose module fails to import: gdir must list every other family and name this one."""

import a_module_that_is_not_installed  # noqa: F401


def register() -> None:
    raise AssertionError("never reached")
