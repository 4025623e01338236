"""`uavwpt bench replan` writes its two parts into one page: the one-event table and the
--events section, each run replacing its own part and keeping the other."""

from __future__ import annotations

import json
from pathlib import Path

from uavwpt.bench.replans import EVENTS_HEADING, publish_section


def test_each_part_of_the_page_is_replaced_on_its_own(tmp_path: Path) -> None:
    page = tmp_path / "bench-replan.md"
    publish_section("# Re-planning in flight\n\none event, first\n", str(page), [1], None)
    events = f"{EVENTS_HEADING}\n\nfive events, first\n"
    publish_section(events, str(page), [2], EVENTS_HEADING)
    assert page.read_text() == "# Re-planning in flight\n\none event, first\n\n" + events
    publish_section("# Re-planning in flight\n\none event, again\n", str(page), [3], None)
    assert page.read_text() == "# Re-planning in flight\n\none event, again\n\n" + events
    again = f"{EVENTS_HEADING}\n\nfive events, again\n"
    publish_section(again, str(page), [4], EVENTS_HEADING)
    assert page.read_text() == "# Re-planning in flight\n\none event, again\n\n" + again
    assert json.loads((tmp_path / "bench-replan.json").read_text()) == [3]
    assert json.loads((tmp_path / "bench-replan-events.json").read_text()) == [4]


def test_a_section_after_the_events_stays(tmp_path: Path) -> None:
    page = tmp_path / "bench-replan.md"
    page.write_text(f"# top\n\n{EVENTS_HEADING}\n\nold\n\n## Later\n\nkept\n")
    publish_section(f"{EVENTS_HEADING}\n\nnew\n", str(page), [], EVENTS_HEADING)
    assert page.read_text() == f"# top\n\n{EVENTS_HEADING}\n\nnew\n\n## Later\n\nkept\n"
