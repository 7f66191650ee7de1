"""The ``xframe`` command: one sub-command per front-end module.

Each front-end module exposes ``add_parser(subparsers)`` and ``run(args) -> int``.
Bad input exits 2 with one line on stderr naming the file and the place.
"""
from __future__ import annotations

import argparse
import importlib
import logging
import sys

from engine.errors import InputError, SetupError

# sub-command -> module under xframe_apps; imported lazily so `xframe info` never loads wgpu.
COMMANDS = {
    "view": "viewer",
    "walk": "walk",
    "capture": "capture",
    "info": "info",
    "bench": "bench",
}


class UsageError(Exception):
    """Bad command-line input: reported as one line, exit code 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse's default prints usage; keep it to one line
        raise UsageError(f"{self.prog}: {message}")


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    parser = _Parser(prog="xframe", description="Direct3D 9 techniques on wgpu, from .x files")
    parser.add_argument("-q", "--quiet", action="store_true", help="only warnings and errors on stderr")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name, module in COMMANDS.items():
        if only is not None and name != only:
            # keep the others listed in --help without importing their modules
            sub.add_parser(name, help=f"see `xframe {name} --help`")
            continue
        mod = importlib.import_module(f"xframe_apps.{module}")
        mod.add_parser(sub)
    return parser


def _setup_logging(quiet: bool) -> None:
    # the engine logs the adapter and features once, and degraded features, at INFO
    log = logging.getLogger("xframe")
    if not log.handlers:
        handler = logging.StreamHandler(sys.stderr)
        handler.setFormatter(logging.Formatter("xframe: %(message)s"))
        log.addHandler(handler)
        log.propagate = False
    log.setLevel(logging.WARNING if quiet else logging.INFO)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    command = next((a for a in argv if not a.startswith("-")), None)
    try:
        parser = build_parser(command if command in COMMANDS else None)
        args = parser.parse_args(argv)
        _setup_logging(args.quiet)
        return int(args.run(args) or 0)
    except (UsageError, InputError, SetupError) as exc:
        print(" ".join(str(exc).split()), file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # `xframe info f.x | head`: the reader left, nothing more to say
        sys.stderr.close()
        return 0


if __name__ == "__main__":
    sys.exit(main())
