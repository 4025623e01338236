"""Benchmarks behind `uavwpt bench`."""

from __future__ import annotations

import argparse


def run_bench(args: argparse.Namespace) -> int:
    if args.suite == "routing":
        from .routing import main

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
    if args.suite == "service":
        from .service import main

        return main(args)
    raise SystemExit(f"unknown suite {args.suite}")
