"""A benchmark's report: its markdown printed, and written with its rows as JSON."""

from __future__ import annotations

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
