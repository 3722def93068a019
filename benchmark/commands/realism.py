"""`wavebench realism`: image statistics per region on rendered clips and real footage, side by side.

Syntax: ``wavebench realism [--frames N] [--json FILE] [--overlays DIR] SOURCE [--regions FILE] [SOURCE [--regions FILE] ...]``;
a ``--regions FILE`` belongs to the SOURCE just before it (docs/realism.md).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..clip_truth import ClipError

DEFAULT_FRAMES = 12


class UsageError(ValueError):
    pass


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.usage = ("wavebench realism [--frames N] [--json FILE] [--overlays DIR] "
                    "SOURCE [--regions FILE] [SOURCE [--regions FILE] ...]")
    parser.description = ("Measure FAST-30 density, edge density, edge width, noise, blockiness and people's "
                          "contrast and size per region (open ground, people, shadows, trees/bushes, markers, "
                          "paths, rocks) at 640 px wide, and print one column per source.")
    parser.add_argument("--frames", type=int, default=DEFAULT_FRAMES,
                        help=f"frames per source, spread evenly (default {DEFAULT_FRAMES})")
    parser.add_argument("--json", type=Path, metavar="FILE", help="also write the numbers as JSON")
    parser.add_argument("--overlays", type=Path, metavar="DIR",
                        help="save each source's first sampled frame with its regions tinted, DIR/<source>.png "
                             "(to check a regions file)")
    parser.add_argument("--regions", dest="regions_first", help=argparse.SUPPRESS)
    parser.add_argument("sources", nargs=argparse.REMAINDER, metavar="SOURCE [--regions FILE]",
                        help="a rendered clip folder, a folder of images, an image or a video; "
                             "--regions FILE (docs/realism.md) after a source applies to it")


def parse_sources(tokens: list, args) -> list:
    """[(source, regions or None), ...] from the tokens after the first SOURCE; --frames and
    --json may also appear among them."""
    sources = []
    i = 0
    while i < len(tokens):
        token = tokens[i]
        name, _, inline = token.partition("=") if token.startswith("--") else (token, "", "")
        if name in ("--regions", "--frames", "--json", "--overlays"):
            if inline:
                value = inline
            elif i + 1 < len(tokens):
                i += 1
                value = tokens[i]
            else:
                raise UsageError(f"{name} needs a value")
            if name == "--regions":
                if not sources:
                    raise UsageError("--regions FILE must follow the SOURCE it describes")
                if sources[-1][1] is not None:
                    raise UsageError(f"{sources[-1][0]}: --regions given twice")
                sources[-1] = (sources[-1][0], Path(value))
            elif name == "--frames":
                try:
                    args.frames = int(value)
                except ValueError:
                    raise UsageError(f"--frames must be a whole number, got {value!r}") from None
            else:
                setattr(args, name[2:], Path(value))
        elif token.startswith("-") and token != "-":
            raise UsageError(f"unknown option {token} (known: --regions FILE, --frames N, --json FILE, --overlays DIR)")
        else:
            sources.append((Path(token), None))
        i += 1
    if not sources:
        raise UsageError("give at least one SOURCE (a clip folder, an image folder, an image or a video)")
    if args.frames < 1:
        raise UsageError(f"--frames must be at least 1, got {args.frames}")
    return sources


def run(args) -> int:
    from ..realism import SourceError, format_table, measure_source, open_source, write_json
    try:
        if args.regions_first is not None:
            raise UsageError("--regions FILE must follow the SOURCE it describes")
        pairs = parse_sources(list(args.sources), args)
        results = []
        for k, (path, regions) in enumerate(pairs):
            source = open_source(path, regions)
            shot = args.overlays / f"{k + 1:02d}-{source.name}.png" if args.overlays is not None else None
            results.append(measure_source(source, args.frames, shot))
    except (UsageError, SourceError, ClipError) as exc:
        print(f"wavebench realism: {exc}", file=sys.stderr)
        return 2
    print(format_table(results, args.frames))
    if args.json is not None:
        write_json(args.json, results, args.frames)
        print(f"json: {args.json}")
    if args.overlays is not None:
        print(f"overlays: {args.overlays}/")
    return 0
