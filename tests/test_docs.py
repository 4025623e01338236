"""The README stays a page a newcomer reads, every relative link of the README and of
docs/ leads to a file of the repository, and no issue number stands in the code or in
openapi.yaml."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README_MAX_LINES = 250
INDEX = ROOT / "docs" / "index.md"
# [text](target) and ![alt](target); the target ends at a space (a title) or ")"
LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?[^)]*\)")
ISSUE = re.compile(r"\bissues? ?#?[0-9]+|\bissue-[0-9]+", re.IGNORECASE)


def pages() -> list[Path]:
    return [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def without_code(text: str) -> str:
    return re.sub(r"^```.*?^```", "", text, flags=re.MULTILINE | re.DOTALL)


def relative_targets(text: str) -> list[str]:
    """The relative targets of a markdown text's links, `file` or `file#anchor` (no URLs,
    no anchors alone), outside fenced code blocks."""
    return [
        target
        for target in LINK.findall(without_code(text))
        if not re.match(r"^[a-z][a-z0-9+.-]*:", target, re.IGNORECASE)
        and not target.startswith("#")
    ]


def anchors(text: str) -> set[str]:
    """The anchors GitHub gives a page's headings: lower case, punctuation dropped,
    spaces as dashes, a repeated one numbered."""
    seen: dict[str, int] = {}
    out = set()
    for heading in re.findall(r"^#+ (.+)$", without_code(text), flags=re.MULTILINE):
        slug = re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")
        out.add(f"{slug}-{seen[slug]}" if slug in seen else slug)
        seen[slug] = seen.get(slug, 0) + 1
    return out


def test_the_readme_is_short():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert len(lines) <= README_MAX_LINES, f"README.md: {len(lines)} lines"


def test_every_relative_link_leads_to_a_file_and_its_heading():
    broken = []
    for page in pages():
        for target in relative_targets(page.read_text()):
            path, _, anchor = target.partition("#")
            file = page.parent / path
            if not file.exists():
                broken.append(f"{page.relative_to(ROOT)}: {target}")
            elif anchor and file.suffix == ".md" and anchor not in anchors(file.read_text()):
                broken.append(f"{page.relative_to(ROOT)}: {target} (no such heading)")
    assert not broken


def test_the_link_reader_finds_links_and_skips_urls_and_code():
    text = (
        "[a](docs/a.md) ![b](img/b.png 'x') [c](https://x.org/c.md) [d](#d) [e](e.md#part)\n"
        "```sh\n[f](f.md)\n```\n"
    )
    assert relative_targets(text) == ["docs/a.md", "img/b.png", "e.md#part"]


def test_anchors_are_githubs():
    text = "# The plan\n## `unassigned[].code`\n## Fleets: lat/lon, UAV types\n## The plan\n"
    assert anchors(text) == {"the-plan", "unassignedcode", "fleets-latlon-uav-types", "the-plan-1"}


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


def test_the_index_links_every_page_of_docs():
    linked = {target.partition("#")[0] for target in relative_targets(INDEX.read_text())}
    pages_of_docs = {p.name for p in (ROOT / "docs").glob("*.md")} - {INDEX.name}
    missing = sorted(pages_of_docs - linked)
    assert not missing, f"docs/index.md has no line for {missing}"


def code_layout() -> dict[str, list[str]]:
    """docs/code.md's sections: a package's folder and the files its table names."""
    sections: dict[str, list[str]] = {}
    folder = None
    for line in (ROOT / "docs" / "code.md").read_text().splitlines():
        heading = re.match(r"^## `(uavwpt/[^`]*)`$", line)
        if heading:
            folder = heading.group(1)
            sections[folder] = []
        elif folder and line.startswith("| `"):
            sections[folder] += re.findall(r"`([^`]+)`", line.split(" | ")[0])
    return sections


def test_the_code_layout_is_true_to_the_tree():
    sections = code_layout()
    packages = {f"{p.parent.relative_to(ROOT)}/" for p in (ROOT / "uavwpt").rglob("__init__.py")}
    unnamed = sorted(packages - set(sections))
    assert not unnamed, f"docs/code.md has no section for {unnamed}"
    assert all(sections.values()), "docs/code.md: a table of files in each section"
    named = [f"{folder}{name}" for folder, names in sections.items() for name in names]
    gone = [path for path in named if not (ROOT / path).exists()]
    assert not gone, f"docs/code.md names files that are not in the tree: {gone}"
