"""The README and docs/ link to files and sections that exist, and /docs names the docs."""

import re
from pathlib import Path

import pytest

from tests.conftest import make_settings

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
# [text](target) outside code; external and page-local links are checked separately.
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
FENCE = re.compile(r"^```.*?^```", re.S | re.M)


def _anchor(heading: str) -> str:
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"`", "", heading.strip().lower())
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def _anchors(page: Path) -> set[str]:
    text = FENCE.sub("", page.read_text(encoding="utf-8"))
    return {_anchor(line.lstrip("#")) for line in text.splitlines() if re.match(r"#{1,6} ", line)}


def _links(page: Path) -> list[str]:
    return LINK.findall(FENCE.sub("", page.read_text(encoding="utf-8")))


@pytest.mark.parametrize("page", PAGES, ids=lambda page: page.name)
def test_every_relative_link_names_an_existing_file_and_section(page):
    broken = []
    for target in _links(page):
        if re.match(r"[a-z]+:", target):
            continue
        path, _, anchor = target.partition("#")
        linked = (page.parent / path).resolve() if path else page
        if not linked.exists():
            broken.append(target)
        elif anchor and linked.suffix == ".md" and anchor not in _anchors(linked):
            broken.append(target)
    assert broken == []


def test_the_readme_links_the_design_model_and_integrator_docs():
    links = _links(ROOT / "README.md")
    for doc in ("docs/design.md", "docs/model.md", "docs/integrators.md", "examples/booking_client.py"):
        assert doc in links
    assert "DESIGN.md" not in (ROOT / "README.md").read_text(encoding="utf-8")
    assert "MODEL.md" not in (ROOT / "README.md").read_text(encoding="utf-8")


def test_the_api_docs_name_the_design_model_and_integrator_docs(tmp_path):
    from app.main import create_app

    description = create_app(make_settings(f"sqlite:///{tmp_path / 'unused.db'}")).openapi()["info"]["description"]
    for doc in ("docs/design.md", "docs/model.md", "docs/integrators.md"):
        assert doc in description
