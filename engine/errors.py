"""The one base class for bad user input (files, arguments, material files).

The CLI turns any InputError into one line on stderr and exit code 2; its message must name
the file and the place (line:column or byte offset) where that applies.
"""
from __future__ import annotations


class InputError(ValueError):
    """Bad input from the user: a file, an argument, a setting."""


class SetupError(RuntimeError):
    """The machine lacks something xframe needs (a Vulkan driver, a display).

    Reported like InputError: one line that says what to install, exit code 2.
    """
