"""The JSON answers shown in README.md and docs/*.md, replayed against a fresh server.

A page's ``curl`` commands (in ``sh`` and ``console`` blocks) run in order against one
fresh server of its own: an app on a new migrated SQLite database, with the API keys the
pages use (``$KEY`` booking, ``$APPROVER_KEY`` approver, ``$ADMIN_KEY`` admin) and the
shell variables the page sets (``ID=1``). A block fenced as ```` ```json answer ```` is
the answer to the last command before it. It may be shortened: ``"...": "..."`` in an
object stands for the keys left out, ``"..."`` last in a list for the items left out, and a
string ending in `` ...`` for the rest of it. Ids and timestamps are not compared.

    python tools/docs_examples.py           # write each page's live answers in
    python tools/docs_examples.py --check   # say which answers differ (exit status 1)

A command whose body comes from a file (``-d @file``) is not replayed.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import shlex
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import urlsplit

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
FENCE = re.compile(r"^```([^\n]*)\n(.*?)^```[ \t]*$", re.S | re.M)
ELLIPSIS = "..."
KEY_ROLES = {"KEY": ("booking-system", "booking"), "APPROVER_KEY": ("superintendent", "approver"),
             "ADMIN_KEY": ("catalogue-admin", "admin")}
ASSIGNMENT = re.compile(r"^([A-Z_][A-Z0-9_]*)=([^\s$()`]+)\s*(?:#.*)?$")


@dataclass
class Answer:
    """A documented answer: where it is in the page, what it says, and what the server said."""
    page: Path
    start: int
    end: int
    documented: object
    live: object = None
    problems: list[str] = field(default_factory=list)


def _commands(block: str, console: bool) -> list[str]:
    """The shell commands of a block: continuation lines and quotes over several lines joined."""
    lines = block.splitlines()
    if console:
        lines = [line[2:] for line in lines if line.startswith("$ ")]
    joined, current = [], ""
    for line in lines:
        if line.rstrip().endswith("\\"):
            current += line.rstrip()[:-1] + " "
            continue
        current += line
        try:
            shlex.split(current)
        except ValueError:  # a quote still open: the command goes on
            current += "\n"
            continue
        joined.append(current)
        current = ""
    return [command.strip() for command in joined if command.strip()]


def _expand(text: str, variables: dict[str, str]) -> str:
    return re.sub(r"\$\{?([A-Z_][A-Z0-9_]*)\}?", lambda m: variables.get(m.group(1), m.group(0)), text)


def _request(command: str, variables: dict[str, str]) -> dict | None:
    """curl's method, path, headers and body; None for what is not a replayable curl."""
    tokens = shlex.split(command, comments=False)
    if "|" in tokens:
        tokens = tokens[: tokens.index("|")]
    if not tokens or tokens[0] != "curl":
        return None
    method, url, headers, body = None, None, {}, None
    words = iter(tokens[1:])
    for word in words:
        if word in ("-X", "--request"):
            method = next(words)
        elif word in ("-H", "--header"):
            name, _, value = _expand(next(words), variables).partition(":")
            headers[name.strip()] = value.strip()
        elif word in ("-d", "--data", "--data-raw"):
            body = next(words)
            if body.startswith("@"):
                return None
        elif word.startswith("-"):
            continue
        else:
            url = _expand(word, variables)
    parts = urlsplit(url)
    path = parts.path + (f"?{parts.query}" if parts.query else "")
    return {"method": method or ("POST" if body is not None else "GET"), "url": path, "headers": headers,
            "content": body}


def _ignored(key: str) -> bool:
    return key == "id" or key.endswith("_id") or key.endswith("_at")


def differences(documented, live, where: str = "answer") -> list[str]:
    """Where the live answer differs from the documented one (shortenings and ids aside)."""
    if isinstance(documented, dict):
        if not isinstance(live, dict):
            return [f"{where}: the server answers {type(live).__name__}, not an object"]
        shown = [key for key in documented if key != ELLIPSIS]
        problems = []
        if ELLIPSIS not in documented and set(shown) != set(live):
            extra, missing = sorted(set(live) - set(shown)), sorted(set(shown) - set(live))
            problems.append(f"{where}: keys differ (not shown: {extra}, not in the answer: {missing})")
        for key in shown:
            if key not in live:
                problems.append(f"{where}.{key}: not in the answer")
            elif not _ignored(key):
                problems += differences(documented[key], live[key], f"{where}.{key}")
        return problems
    if isinstance(documented, list):
        if not isinstance(live, list):
            return [f"{where}: the server answers {type(live).__name__}, not a list"]
        shown = documented[:-1] if documented and documented[-1] == ELLIPSIS else documented
        if len(shown) > len(live) or (shown is documented and len(shown) != len(live)):
            return [f"{where}: {len(live)} items, the page shows {len(documented)}"]
        return [problem for index, item in enumerate(shown)
                for problem in differences(item, live[index], f"{where}[{index}]")]
    if isinstance(documented, str) and documented.endswith(" " + ELLIPSIS) and isinstance(live, str):
        prefix = documented[: -len(ELLIPSIS) - 1]
        return [] if live.startswith(prefix) else [f"{where}: {live!r} does not start with {prefix!r}"]
    if isinstance(documented, bool) or isinstance(live, bool) or documented is None or live is None:
        return [] if documented == live else [f"{where}: {live!r}, the page says {documented!r}"]
    if isinstance(documented, (int, float)) and isinstance(live, (int, float)):
        close = math.isclose(documented, live, rel_tol=1e-6, abs_tol=1e-9)
        return [] if close else [f"{where}: {live!r}, the page says {documented!r}"]
    return [] if documented == live else [f"{where}: {live!r}, the page says {documented!r}"]


def reshaped(documented, live):
    """The live answer, shortened the way the page shortens it."""
    if isinstance(documented, dict) and isinstance(live, dict):
        def value(key):
            # An id or a time the page shows stays as it is, so that a rewrite changes only what changed.
            if _ignored(key) and key in documented:
                return documented[key]
            return reshaped(documented.get(key), live[key])

        if ELLIPSIS not in documented:
            return {key: value(key) for key in live}
        return {**{key: value(key) for key in documented if key != ELLIPSIS and key in live}, ELLIPSIS: ELLIPSIS}
    if isinstance(documented, list) and isinstance(live, list):
        if documented and documented[-1] == ELLIPSIS:
            shown = documented[:-1]
            return [reshaped(item, value) for item, value in zip(shown, live)] + [ELLIPSIS]
        return [reshaped(documented[index] if index < len(documented) else None, value)
                for index, value in enumerate(live)]
    if isinstance(documented, str) and documented.endswith(" " + ELLIPSIS) and isinstance(live, str):
        if live.startswith(documented[: -len(ELLIPSIS) - 1]):
            return documented
    return live


def _fresh_client(directory: Path):
    from fastapi.testclient import TestClient

    from app.main import create_app
    from app.migrate import upgrade_database
    from app.services.actors import Actor
    from app.services.auth import create_api_key_and_person
    from app.settings import Settings

    database_url = f"sqlite:///{directory / 'docs.db'}"
    upgrade_database(database_url)
    app = create_app(Settings(database_url=database_url, environment="test", warm_up=False,
                              secret_key="docs-examples-secret-key-0123456789abcdef"))
    keys = {}
    with app.state.session_factory.begin() as session:
        for variable, (name, role) in KEY_ROLES.items():
            # As the walkthrough makes them: any key but a booking key acts for a person.
            keys[variable] = create_api_key_and_person(session, name=name, role=role, password=f"{name}-docs-password",
                                                       actor=Actor.system("docs")).key
    return TestClient(app), keys


def replay(page: Path) -> list[Answer]:
    """Every documented answer of a page, with the live one beside it."""
    text = page.read_text(encoding="utf-8")
    answers = []
    blocks = list(FENCE.finditer(text))
    if not any(block.group(1).split()[:2] == ["json", "answer"] for block in blocks):
        return answers
    with tempfile.TemporaryDirectory(prefix="rollover-docs-") as directory:
        client, keys = _fresh_client(Path(directory))
        variables = {"API": "http://127.0.0.1:8000/api/v1", **keys}
        last = None
        with client:
            for block in blocks:
                info = block.group(1).split()
                body = block.group(2)
                if info[:1] in (["sh"], ["console"]):
                    for command in _commands(body, console=info[0] == "console"):
                        assignment = ASSIGNMENT.match(command)
                        if assignment and assignment.group(1) not in variables:
                            variables[assignment.group(1)] = _expand(assignment.group(2), variables)
                            continue
                        request = _request(command, variables)
                        if request is not None:
                            last = client.request(**request)
                elif info[:2] == ["json", "answer"]:
                    answer = Answer(page, block.start(2), block.end(2), json.loads(body))
                    if last is None:
                        answer.problems.append("no command before this answer")
                    else:
                        answer.live = last.json()
                        answer.problems = differences(answer.documented, answer.live)
                    answers.append(answer)
    return answers


def rewrite(page: Path, answers: list[Answer]) -> bool:
    text = page.read_text(encoding="utf-8")
    for answer in sorted(answers, key=lambda a: a.start, reverse=True):
        if answer.live is None:
            continue
        new = json.dumps(reshaped(answer.documented, answer.live), indent=2, ensure_ascii=False) + "\n"
        text = text[: answer.start] + new + text[answer.end:]
    changed = text != page.read_text(encoding="utf-8")
    page.write_text(text, encoding="utf-8")
    return changed


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only say which answers differ")
    args = parser.parse_args(argv)
    failed = False
    for page in PAGES:
        answers = replay(page)
        name = page.relative_to(ROOT)
        for answer in answers:
            line = page.read_text(encoding="utf-8").count("\n", 0, answer.start) + 1
            for problem in answer.problems:
                failed = True
                print(f"{name}:{line}: {problem}")
        if answers and not args.check and rewrite(page, answers):
            print(f"{name}: {len(answers)} answers written")
    return 1 if failed and args.check else 0


if __name__ == "__main__":
    sys.exit(main())
