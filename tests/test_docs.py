"""The README stays a page a newcomer reads, every relative link of the README and of
docs/ leads to a file of the repository, and no issue number stands in the code or in
openapi.yaml."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README_MAX_LINES = 250
# [text](target) and ![alt](target); the target ends at a space (a title) or ")"
LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?[^)]*\)")
ISSUE = re.compile(r"\bissues? ?#?[0-9]+|\bissue-[0-9]+", re.IGNORECASE)


def pages() -> list[Path]:
    return [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def relative_targets(text: str) -> list[str]:
    """The relative file targets of a markdown text's links (no URLs, no anchors alone),
    outside fenced code blocks."""
    text = re.sub(r"^```.*?^```", "", text, flags=re.MULTILINE | re.DOTALL)
    targets = []
    for target in LINK.findall(text):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.IGNORECASE) or target.startswith("#"):
            continue
        targets.append(target.split("#", 1)[0])
    return targets


def test_the_readme_is_short():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert len(lines) <= README_MAX_LINES, f"README.md: {len(lines)} lines"


def test_every_relative_link_leads_to_a_file():
    broken = [
        f"{page.relative_to(ROOT)}: {target}"
        for page in pages()
        for target in relative_targets(page.read_text())
        if not (page.parent / target).exists()
    ]
    assert not broken


def test_the_link_reader_finds_links_and_skips_urls_and_code():
    text = (
        "[a](docs/a.md) ![b](img/b.png 'x') [c](https://x.org/c.md) [d](#d) [e](e.md#part)\n"
        "```sh\n[f](f.md)\n```\n"
    )
    assert relative_targets(text) == ["docs/a.md", "img/b.png", "e.md"]


def test_no_issue_number_in_the_code_or_the_openapi_document():
    files = [*sorted((ROOT / "uavwpt").rglob("*.py")), ROOT / "openapi.yaml"]
    found = [
        f"{path.relative_to(ROOT)}:{n}: {line.strip()}"
        for path in files
        for n, line in enumerate(path.read_text().splitlines(), 1)
        if ISSUE.search(line)
    ]
    assert not found


def test_the_issue_pattern_matches_issue_numbers_only():
    n = 27  # not written out: this file holds no issue number either
    assert all(ISSUE.search(s) for s in (f"(issue {n})", f"Issue {n}", f"issue-{n}", f"issue #{n}"))
    assert not any(ISSUE.search(s) for s in ("an issue", "the issue's bound", "issues/642"))
