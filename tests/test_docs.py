"""The documentation site: it builds with ``mkdocs build --strict`` (any warning fails), the
Python examples of the tutorials run as written, and the numbers the pages quote are the
current output of the commands (tools/docs_numbers.py)."""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from test_cli_consistency import _commands

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
# A page whose examples take more than about 10 s carries this line.
SLOW_PAGE = "<!-- docs-test: slow -->"
CODE_PAGES = sorted((DOCS / "tutorials").glob("*.md"))
# The pages written for users of the product (the theory pages are checked by their owners'
# tests); none may refer to issues, the history of the work, or paths outside the repository.
USER_PAGES = [
    DOCS / n for n in ("index.md", "install.md", "quickstart.md", "cli.md", "verification.md")
] + CODE_PAGES + sorted((DOCS / "api").glob("*.md"))  # fmt: skip

pytest.importorskip("mkdocs")
pytest.importorskip("mkdocstrings")


def _docs_numbers():
    spec = importlib.util.spec_from_file_location(
        "docs_numbers", ROOT / "tools" / "docs_numbers.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def python_blocks(text: str) -> list[str]:
    """The fenced ```python blocks of a Markdown page, in order."""
    return re.findall(r"^```python\n(.*?)^```\s*$", text, flags=re.S | re.M)


def test_python_blocks_are_found():
    """Invariant: the extractor sees every python block of a page and only those."""
    page = "x\n```python\na = 1\n```\n```bash\nls\n```\n```python\nb = a + 1\n```\n"
    assert python_blocks(page) == ["a = 1\n", "b = a + 1\n"]


def test_site_builds_strict(tmp_path):
    """Output contract: the site builds with --strict (a broken link, a missing snippet, a
    page left out or a docstring mkdocstrings cannot read fails), and the pages that matter
    are in it with their included numbers and generated API reference."""
    site = tmp_path / "site"
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    r = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "-q", "-d", str(site)],
        cwd=ROOT, capture_output=True, text=True, env=env,
    )  # fmt: skip
    assert r.returncode == 0, r.stdout + r.stderr
    assert "WARNING" not in r.stderr, r.stderr
    pages = ["quickstart", "cli", "verification", "tutorials/paper", "tutorials/sounding_rocket",
             "tutorials/python_api", "tutorials/launcher_api", "outputs", "guidance"]  # fmt: skip
    for page in pages:
        assert (site / page / "index.html").is_file(), page
    cli = (site / "cli" / "index.html").read_text()
    assert "--ambient PRESSURE" in cli and "--8&lt;--" not in cli and "--8<--" not in cli
    api = (site / "api" / "cases" / "index.html").read_text()
    assert "load_flight" in api and "doc-function" in api


def _page_params():
    out = []
    for p in CODE_PAGES:
        if not python_blocks(p.read_text()):
            continue
        marks = [pytest.mark.slow] if SLOW_PAGE in p.read_text() else []
        out.append(pytest.param(p, marks=marks, id=p.stem))
    return out


@pytest.mark.parametrize("page", _page_params())
def test_tutorial_python_runs(page, tmp_path, monkeypatch):
    """Regression: the Python blocks of a tutorial run in order, in one namespace, from a
    copy of the repository's examples (as a user of a checkout runs them)."""
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    ns: dict = {"__name__": "__docs__"}
    for i, block in enumerate(python_blocks(page.read_text())):
        try:
            exec(compile(block, f"{page.name}[block {i + 1}]", "exec"), ns)
        except Exception as exc:  # name the page and block, then fail with the cause
            raise AssertionError(f"{page.name}, python block {i + 1} failed: {exc!r}") from exc


def test_fast_snippets_are_up_to_date():
    """Regression: the help texts, units, catalog, CEA point and motor numbers quoted in the
    docs are what the commands print now (regenerate: python tools/docs_numbers.py)."""
    mod = _docs_numbers()
    snippets = mod.generate(list(mod.FAST))
    bad = mod.stale(snippets)
    assert not bad, f"out of date: {bad}; run python tools/docs_numbers.py --fast"


@pytest.mark.slow
def test_all_snippets_are_up_to_date():
    """Regression: every number quoted in the docs, flights included, is current."""
    mod = _docs_numbers()
    snippets = mod.generate([*mod.FAST, *mod.SLOW])
    bad = mod.stale(snippets)
    assert not bad, f"out of date: {bad}; run python tools/docs_numbers.py"


def test_every_snippet_is_generated_and_used():
    """Invariant: each docs/gen file is produced by tools/docs_numbers.py (no hand-written
    numbers; the timings of ``--bench`` included) and each snippet a page includes exists
    there."""
    mod = _docs_numbers()
    names = {f"cli_{'_'.join(w)}.md" for w in _commands()} | {"cli_hylaunch.md", "cli_other.md"}
    for gen in [*mod.SLOW.values(), *mod.FAST.values(), *mod.BENCH.values()]:
        names |= _md_constants(gen.__code__.co_consts)
    on_disk = {p.name for p in (DOCS / "gen").glob("*.md")}
    assert on_disk <= names, on_disk - names
    included = set()
    for p in DOCS.rglob("*.md"):
        included |= set(re.findall(r'^--8<-- "gen/([^"]+)"', p.read_text(), flags=re.M))
    assert included <= on_disk, included - on_disk


def _md_constants(consts) -> set[str]:
    """The ``*.md`` names among a function's constants, tuples included (a dict literal
    with several constant keys compiles to one tuple of them)."""
    out: set[str] = set()
    for c in consts:
        if isinstance(c, str) and c.endswith(".md"):
            out.add(c)
        elif isinstance(c, tuple):
            out |= _md_constants(c)
    return out


def test_user_pages_speak_to_users():
    """Invariant: the user pages name no issue, team note or history of the work."""
    bad = re.compile(r"\bissues?\b|\bTODO\b|\bFIXME\b|#\d+\b|\bwe (changed|renamed)\b", re.I)
    hits = []
    for p in [*USER_PAGES, *sorted((DOCS / "gen").glob("*.md"))]:
        for n, line in enumerate(p.read_text().splitlines(), 1):
            if bad.search(line):
                hits.append(f"{p.relative_to(ROOT)}:{n}: {line.strip()}")
    assert not hits, "\n".join(hits)


# A flown orbit ("402.7 x 404.3 km") or a moment shortfall ("1480 N m asked") is the result
# of a flight: the flight-software pages include it from docs/gen. An input never has this
# form (a target orbit is one altitude, a vane size is in mm), so the check cannot fire on one.
FLIGHT_RESULT = re.compile(r"\b\d+(?:\.\d+)? x \d+(?:\.\d+)? km\b|\bN m asked\b")
GNC_PAGES = [DOCS / n for n in ("gnc_loop.md", "guidance.md", "control.md")]


def test_gnc_pages_quote_flight_results_only_from_snippets():
    """Invariant: the GNC pages' own text quotes no flown orbit and no moment shortfall (the
    pattern does match such text: the first two lines below)."""
    assert FLIGHT_RESULT.search("reached 402.72 x 404.30 km") and FLIGHT_RESULT.search(
        "asked the vanes for 1480 N m asked"
    )
    assert not FLIGHT_RESULT.search("120 x 88 mm vanes, 2 x 10 N at 2 m, a 400 km orbit")
    hits = [f"{p.name}:{n}: {line.strip()}" for p in GNC_PAGES
            for n, line in enumerate(p.read_text().splitlines(), 1)
            if FLIGHT_RESULT.search(line)]  # fmt: skip
    assert not hits, "\n".join(hits)


def test_nav_hook_drops_missing_pages_and_adds_unlisted_ones(tmp_path):
    """Invariant: the nav hook lists every top-level page once and no missing page."""
    path = ROOT / "tools" / "docs_nav.py"
    spec = importlib.util.spec_from_file_location("docs_nav", path)
    hook = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hook)
    for name, head in [("index.md", "# Home"), ("a.md", "# Page A"), ("new.md", "# A new page")]:
        (tmp_path / name).write_text(f"{head}\n")
    nav = [{"Home": "index.md"}, {"Theory and models": [{"A": "a.md"}, {"B": "b.md"}]},
           {"Gone": [{"C": "c.md"}]}]  # fmt: skip
    config = hook.on_config({"docs_dir": str(tmp_path), "nav": nav})
    assert config["nav"] == [
        {"Home": "index.md"},
        {"Theory and models": [{"A": "a.md"}, {"A new page": "new.md"}]},
    ]


def test_check_mode_leaves_the_timings_out(capsys):
    """Invariant: ``--check`` never compares the timings (``--bench`` snippets vary with
    the machine): asked for them alone it checks nothing and passes, without running a
    benchmark; and no timing generator is in the fast or slow groups."""
    mod = _docs_numbers()
    assert set(mod.BENCH).isdisjoint({**mod.FAST, **mod.SLOW})
    assert mod.main(["--check", *mod.BENCH]) == 0
    assert capsys.readouterr().err == ""
