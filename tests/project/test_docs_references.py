"""The repository stands on its own: no citation of files outside it, and every
``docs/<name>.md §N`` (or row key of docs/tram_data.md) cited in code and docs exists in that doc."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TREES = ("tramwear_cli", "tests", "benchmarks", "docs", "scenarios", "examples")
TOP_FILES = ("README.md",)
SUFFIXES = {".py", ".md", ".yaml", ".yml", ".toml", ".txt", ".rst"}

# Names of the former out-of-repository reference files, assembled so that this file does
# not contain them literally.
FORBIDDEN = tuple(
    "".join(parts)
    for parts in (("physics", ".md"), ("tram", "-data"), ("DESIGN", ".md"), ("shared", "/"),
                  ("paper", "-findings"))
)

NUMBER = r"\d+(?:\.\d+)*"
CITATION = re.compile(
    r"docs/(?P<doc>\w+)\.md`?\s*(?P<sections>§\s*" + NUMBER
    + r"(?:\s*(?:[–-]\s*§?\s*" + NUMBER + r"|(?:,|and|/)\s*§\s*" + NUMBER + r"))*)"
)
ROW_CITATION = re.compile(
    r"docs/tram_data\.md`?\s+(?P<keys>[A-Z]{1,2}\d+(?:\s*(?:,|/|–|-|and)\s*[A-Z]{1,2}\d+)*)"
)
HEADING = re.compile(r"^#{1,6}\s+(" + NUMBER + r")\.?\s", re.MULTILINE)
ROW_KEY_CELL = re.compile(r"^\|\s*([A-Z]{1,2}\d+(?:\s*(?:–|,)\s*[A-Z]{1,2}\d+)*)\s*\|", re.MULTILINE)


def _files():
    for name in TOP_FILES:
        if (ROOT / name).is_file():
            yield ROOT / name
    for tree in TREES:
        base = ROOT / tree
        if base.is_dir():
            for path in sorted(base.rglob("*")):
                if path.is_file() and path.suffix in SUFFIXES and "__pycache__" not in path.parts:
                    yield path


def _texts():
    for path in _files():
        try:
            yield path.relative_to(ROOT).as_posix(), path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue


def _headings(doc: str) -> set[str]:
    return set(HEADING.findall((ROOT / "docs" / f"{doc}.md").read_text(encoding="utf-8")))


def _row_keys() -> set[str]:
    """Row keys of docs/tram_data.md's evidence tables, ranges like ``T10–T12`` expanded."""
    keys: set[str] = set()
    text = (ROOT / "docs" / "tram_data.md").read_text(encoding="utf-8")
    for cell in ROW_KEY_CELL.findall(text):
        for part in re.split(r"\s*,\s*", cell):
            ends = re.split(r"\s*–\s*", part)
            first = re.fullmatch(r"([A-Z]{1,2})(\d+)", ends[0])
            last = re.fullmatch(r"([A-Z]{1,2})(\d+)", ends[-1])
            for k in range(int(first.group(2)), int(last.group(2)) + 1):
                keys.add(f"{first.group(1)}{k}")
    return keys


def test_no_citation_of_files_outside_the_repository():
    hits = [
        f"{rel}:{number}: {word}"
        for rel, text in _texts()
        for number, line in enumerate(text.splitlines(), start=1)
        for word in FORBIDDEN
        if word in line
    ]
    assert not hits, "citations of files outside the repository:\n" + "\n".join(hits)


def test_cited_doc_sections_exist():
    missing = []
    cache: dict[str, set[str]] = {}
    for rel, text in _texts():
        for match in CITATION.finditer(text):
            doc = match.group("doc")
            if not (ROOT / "docs" / f"{doc}.md").is_file():
                missing.append(f"{rel}: docs/{doc}.md does not exist")
                continue
            headings = cache.setdefault(doc, _headings(doc))
            for number in re.findall(NUMBER, match.group("sections")):
                if number not in headings:
                    missing.append(f"{rel}: docs/{doc}.md §{number} is not a heading of that doc")
    assert not missing, "\n".join(sorted(set(missing)))


def test_cited_tram_data_rows_exist():
    keys = _row_keys()
    assert {"T1", "T11", "W14", "RW2", "C8", "A3", "R58"} <= keys  # ranges expanded
    missing = [
        f"{rel}: docs/tram_data.md {key}"
        for rel, text in _texts()
        for match in ROW_CITATION.finditer(text)
        for key in re.findall(r"[A-Z]{1,2}\d+", match.group("keys"))
        if key not in keys
    ]
    assert not missing, "row keys cited but not in docs/tram_data.md:\n" + "\n".join(sorted(set(missing)))


@pytest.mark.parametrize(
    "text, expected",
    [
        ("see docs/references.md §2.2–2.4 for", ["2.2", "2.4"]),
        ("(docs/conventions.md` §1–§3)", ["1", "3"]),
        ("docs/references.md §5.1, §5.3; next", ["5.1", "5.3"]),
        ("docs/design.md §2 step 4, 5 tests", ["2"]),
    ],
)
def test_citation_pattern(text, expected):
    match = CITATION.search(text)
    assert re.findall(NUMBER, match.group("sections")) == expected


def _doc_table(text: str, caption: str) -> list[list[float]]:
    """Numeric rows of the markdown table that follows the paragraph starting with ``caption``."""
    block = text[text.index(caption):]
    rows = []
    for line in block.splitlines()[1:]:
        if rows and not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("|") and re.fullmatch(r"\d+(\.\d+)?", cells[0]):
            rows.append([float(c) for c in cells])
    return rows


@pytest.mark.parametrize("caption, branch", [("Table 2a.", "a_le_b"), ("Table 2b.", "a_ge_b")])
def test_kalker_table_in_references_equals_the_code(caption, branch):
    """docs/references.md §2.2 and the arrays of contact/kalker.py are one table."""
    from tramwear_cli.contact.kalker import KALKER_TABLE

    text = (ROOT / "docs" / "references.md").read_text(encoding="utf-8")
    rows = _doc_table(text, caption)
    assert len(rows) == 10
    for i, row in enumerate(rows):
        assert row[0] == pytest.approx(KALKER_TABLE["g"][i])
        for k, name in enumerate(("C11", "C22", "C23")):
            assert row[1 + 3 * k: 4 + 3 * k] == pytest.approx(list(KALKER_TABLE[branch][name][i]), abs=1e-12)
