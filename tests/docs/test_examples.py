"""Every JSON answer shown in README.md and docs/ is the one a fresh server gives to the
request shown before it (ids and timestamps aside): tools/docs_examples.py replays them,
and `make docs-examples` writes the live answers in."""

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("docs_examples", ROOT / "tools" / "docs_examples.py")
docs_examples = sys.modules.setdefault("docs_examples", importlib.util.module_from_spec(_spec))
_spec.loader.exec_module(docs_examples)

KINDS = {"answer": "replayed here", "request": "a body to send", "event": "what the service sends (webhooks.md)",
         "log": "a line of the request log"}


def _json_blocks(page: Path) -> list[list[str]]:
    return [match.group(1).split() for match in docs_examples.FENCE.finditer(page.read_text(encoding="utf-8"))
            if match.group(1).split()[:1] == ["json"]]


@pytest.mark.parametrize("page", docs_examples.PAGES, ids=lambda page: page.name)
def test_every_json_block_says_what_it_is(page):
    assert [info for info in _json_blocks(page) if info[1:2] not in ([kind] for kind in KINDS)] == []


ANSWERING = [page for page in docs_examples.PAGES if ["json", "answer"] in _json_blocks(page)]


@pytest.mark.parametrize("page", ANSWERING, ids=lambda page: page.name)
def test_every_documented_answer_is_the_live_one(page):
    answers = docs_examples.replay(page)
    assert answers
    assert {answer.start: answer.problems for answer in answers if answer.problems} == {}


def test_the_readme_and_the_api_walkthrough_show_answers():
    assert {"README.md", "api.md", "integrators.md"} <= {page.name for page in ANSWERING}


def test_a_changed_figure_a_missing_key_or_a_wrong_item_is_found_and_ids_are_not_compared():
    live = {"id": 7, "created_at": "2026-12-22T10:00:00Z", "category": "safe", "tilt_margin_deg": 5.7245,
            "options": [{"name": "A"}, {"name": "B"}], "reason": "At a 0.050 m drop under either side"}
    shown = {"id": 1, "created_at": "2026-01-01T00:00:00Z", "category": "safe", "tilt_margin_deg": 5.7245,
             "options": [{"name": "A"}, "..."], "reason": "At a 0.050 m drop ..."}
    assert docs_examples.differences(shown, live) == []
    assert docs_examples.differences({**shown, "tilt_margin_deg": 5.8}, live) != []
    assert docs_examples.differences({**shown, "options": [{"name": "B"}, "..."]}, live) != []
    assert docs_examples.differences({key: shown[key] for key in shown if key != "reason"}, live) != []
    assert docs_examples.differences({"category": "safe", "...": "..."}, live) == []
    assert docs_examples.reshaped({"category": "critical", "...": "..."}, live) == {"category": "safe", "...": "..."}
