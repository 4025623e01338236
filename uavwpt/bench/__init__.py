"""Benchmarks behind `uavwpt bench`."""

from __future__ import annotations

import argparse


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
    if args.suite == "wind":
        from .wind import main

        return main(args)
    raise SystemExit(f"unknown suite {args.suite}")
