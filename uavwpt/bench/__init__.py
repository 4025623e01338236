"""Benchmarks behind `uavwpt bench`."""

from __future__ import annotations

import argparse
import json


def publish(text: str, output: str | None, rows: list | dict | None = None) -> None:
    """Print a benchmark's markdown; write it (and its rows, a list or a dict of lists, as
    JSON beside it) to output."""
    print(text)
    if output:
        with open(output, "w") as f:
            f.write(text)
        if rows is not None:
            with open(output.rsplit(".", 1)[0] + ".json", "w") as f:
                json.dump(rows, f, indent=1, default=float)


def run_bench(args: argparse.Namespace) -> int:
    if args.suite == "scale":
        from .scale import main

        return main(args)
    if args.suite == "fast":
        from .fast_plans import main

        return main(args)
    if args.suite == "routing":
        from .routing import main

        return main(args)
    if args.suite == "airspace":
        from .airspace import main

        return main(args)
    if args.suite == "core":
        from .core import main

        return main(args)
    if args.suite == "agentic":
        from .agentic import main

        return main(args)
    if args.suite == "slm":
        from .slm import main

        return main(args)
    if args.suite == "chaos":
        from .chaos import main

        return main(args)
    if args.suite == "load":
        from .load import main

        return main(args)
    if args.suite == "replan":
        from .replans import main

        return main(args)
    if args.suite == "sorties":
        from .sorties import main

        return main(args)
    if args.suite == "service":
        from .service import main

        return main(args)
    raise SystemExit(f"unknown suite {args.suite}")
