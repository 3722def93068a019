"""The `wavebench` command line: one entry point, one module per subcommand.

Each subcommand module provides ``add_arguments(parser)`` and ``run(args) -> int``.
Modules are imported only when their subcommand is used, so `wavebench render` never
imports the scoring code and `wavebench run` never imports Blender.
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys

from clipformat.files import OutputFolderError, describe_os_error
from generator.api import RenderError
from clipformat.yaml_loader import SpecError

SUBCOMMANDS = {
    "render": ("generator.commands.render", "render a scene YAML into a clip folder"),
    "preview": ("generator.commands.preview", "draw a clip's ground truth on its frames"),
    "run": ("benchmark.commands.run", "run detector adapters over a suite and score them"),
    "leaderboard": ("benchmark.commands.leaderboard", "write the leaderboard of a scored suite"),
    "regress": ("benchmark.commands.regress", "compare a scored suite with a baseline"),
    "demo": ("benchmark.commands.demo", "the whole job on the built-in default"),
    "render-suite": ("benchmark.commands.render_suite", "render a suite into the clip cache (local or ray)"),
    "compare-suites": ("benchmark.commands.compare_suites", "sim vs real: rank correlation of adapters' scores on two suites"),
    "realism": ("benchmark.commands.realism", "image statistics per region, rendered clips and real footage side by side"),
}


def build_parser() -> tuple[argparse.ArgumentParser, dict]:
    parser = argparse.ArgumentParser(prog="wavebench", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    modules = {}
    wanted = next((a for a in sys.argv[1:] if not a.startswith("-")), None)
    for name, (module_name, help_text) in SUBCOMMANDS.items():
        sub_parser = sub.add_parser(name, help=help_text)
        if name == wanted:
            module = importlib.import_module(module_name)
            module.add_arguments(sub_parser)
            modules[name] = module
    return parser, modules


def main(argv: list[str] | None = None) -> int:
    if argv is not None:
        sys.argv = [sys.argv[0], *argv]
    parser, modules = build_parser()
    args = parser.parse_args()
    try:
        return int(modules[args.command].run(args) or 0)
    except (SpecError, OutputFolderError) as exc:
        print(f"wavebench {args.command}: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return _reader_went_away()
    except OSError as exc:
        if exc.filename is None:
            raise
        print(f"wavebench {args.command}: {describe_os_error(exc)}", file=sys.stderr)
        return 2
    except RenderError as exc:
        print(f"wavebench {args.command}: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"wavebench {args.command}: interrupted", file=sys.stderr)
        return 130


def _reader_went_away() -> int:
    """stdout's reader closed the pipe (`wavebench ... | head`): stop quietly, as a Unix tool
    does, instead of a traceback; stdout goes to /dev/null so the exit-time flush cannot fail."""
    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    return 141  # 128 + SIGPIPE, what a shell reports for a tool killed by the closed pipe


if __name__ == "__main__":
    sys.exit(main())
