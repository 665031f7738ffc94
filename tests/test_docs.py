"""The documentation's measured numbers against their sources: every generated block of
every page under docs/ is what its source makes now (regenerate: python tests/docs_blocks.py)."""

import json

import docs_blocks as db
import pytest

PAGES = sorted((db.ROOT / "docs").glob("*.md"))


def _blocks(name: str) -> list[str]:
    return [content for page in PAGES for n, content in db.blocks(page.read_text()) if n == name]


def test_every_block_names_a_source_and_the_checks_table_is_on_its_page():
    names = {n for page in PAGES for n, _ in db.blocks(page.read_text())}
    assert names <= set(db.SOURCES) and {"checks", "types"} <= names


def test_the_checks_table_is_the_reference_table():
    """Its numbers are the ones every build is held to (tests/test_reference_table.py)."""
    reference = json.loads(db.REFERENCE.read_text())["checks"]
    made = db.checks_table(reference)
    assert _blocks("checks") == [made + "\n"]
    assert made.count("\n") == len(reference) + 1  # a row for every check


def test_a_moved_value_changes_the_page():
    """The comparison above can fail: a value moved in the source rewrites the page."""
    reference = json.loads(db.REFERENCE.read_text())["checks"]
    moved = {**reference, "rim_gap": {**reference["rim_gap"], "value": reference["rim_gap"]["value"] + 0.01}}
    page = next(p.read_text() for p in PAGES if "<!-- end: checks -->" in p.read_text())
    assert db.rewritten(page, {"checks": db.checks_table(moved)}) != page
    assert db.rewritten(page, {"checks": db.checks_table(reference)}) == page


@pytest.mark.slow
def test_the_wheel_types_table_is_the_comparison_at_the_defaults():
    assert _blocks("types") == [db.SOURCES["types"]() + "\n"]
