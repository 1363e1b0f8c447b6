"""The README stays a short user's guide, its links resolve, and no file cites development issue numbers."""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from .conftest import ROOT

README = ROOT / "README.md"
#: The README is a user's guide of about 10 KB; measurements live in docs/.
README_LIMIT = 12000  # [bytes]
#: Folders that are not the project's own text (environments, caches, build output).
SKIP = {".git", ".venv", "venv", "build", "dist", "_build", "generated", "__pycache__", ".hypothesis"}
TEXT = {".py", ".md", ".rst", ".toml", ".cff", ".txt", ".cfg", ".ipynb", ".csv", ".json", ".yml", ".yaml"}
ISSUE_NUMBER = re.compile(r"issue[- ]#?[0-9]+", re.IGNORECASE)


def _project_text_files():
    for folder, dirs, files in os.walk(ROOT):
        dirs[:] = [d for d in dirs if d not in SKIP and not d.endswith("cache")]
        for name in files:
            if Path(name).suffix in TEXT:
                yield Path(folder) / name


def test_readme_is_short():
    assert README.stat().st_size <= README_LIMIT


@pytest.mark.parametrize("target", sorted(set(re.findall(r"\]\(((?!https?:)[^)#]+)\)", README.read_text("utf-8")))))
def test_readme_links_resolve(target):
    assert (ROOT / target).exists()


def test_no_development_issue_numbers():
    found = [
        f"{path.relative_to(ROOT)}:{number}: {line.strip()}"
        for path in _project_text_files()
        for number, line in enumerate(path.read_text("utf-8", errors="replace").splitlines(), 1)
        if ISSUE_NUMBER.search(line)
    ]
    assert found == []


#: Pages that say what a user needs, their measurements on the validation and benchmark pages.
USER_PAGES = ("docs/guidance.md", "docs/performance.md")
#: Under 15 KB each [bytes].
USER_PAGE_LIMIT = 15000
#: What a benchmark figure says (the changelog names changes, the benchmark pages measure them).
BENCHMARK_FIGURE = re.compile(r"\bCPU\b|samples/s|per core|load average|[0-9] times as (many|fast)", re.IGNORECASE)


@pytest.mark.parametrize("page", USER_PAGES)
def test_user_pages_are_short(page):
    assert (ROOT / page).stat().st_size < USER_PAGE_LIMIT


def test_the_changelog_has_no_benchmark_figures():
    text = (ROOT / "CHANGELOG.md").read_text("utf-8")
    found = [line.strip() for line in text.splitlines() if BENCHMARK_FIGURE.search(line)]
    assert found == []


WHOLE_JUMP = ["--deploy-altitude", "1500", "--canopy-diameter", "7", "--canopy-cd", "0.56", "--atmosphere", "isa"]
PRINTED = {
    "README.md": [],
    "docs/simulate.md": [],
    "docs/gliding_jump.md": ["--canopy", "mc6"],
    "docs/whole_jump.md": [*WHOLE_JUMP, "--fill-time", "auto", "--duration", "ground"],
    "docs/wind.md": ["--scenario", str(ROOT / "examples" / "windy.toml")],
}


@pytest.mark.parametrize("page", sorted(PRINTED))
def test_the_printed_events_are_what_simulate_prints(page, capsys):
    from paratrooper.cli import main

    assert main(["simulate", *PRINTED[page]]) == 0
    printed = capsys.readouterr().out
    assert printed in (ROOT / page).read_text("utf-8")


#: The pages that describe the package (the changelog names what is gone, as history).
DOC_PAGES = [README, *(page for page in sorted((ROOT / "docs").glob("*.md")) if page.name != "changelog.md")]
#: A dotted name of the package, as a page cites a module, a function or a constant.
DOTTED_NAME = re.compile(r"\bparatrooper(?:\.[A-Za-z_][A-Za-z0-9_]*)+")
#: A benchmark or check script run with its options, inline or in a block (a comment ends it).
SCRIPT_COMMAND = re.compile(r"python\s+scripts/([a-z0-9_]+\.py)((?:[ \t]+[^\s`#]+|[ \t]*\\\n)*)")


def _resolves(name: str) -> bool:
    """Whether `name` is a module of the package, or an attribute of one."""
    import importlib

    parts = name.split(".")
    for split in range(len(parts), 0, -1):
        try:
            found: object = importlib.import_module(".".join(parts[:split]))
        except ImportError:
            continue
        for attribute in parts[split:]:
            if not hasattr(found, attribute):
                return False
            found = getattr(found, attribute)
        return True
    return False


def test_every_documented_name_exists():
    # Sphinx without nitpicky mode lets a role's dead target pass, and prose names are no roles at all.
    cited = {
        (page.relative_to(ROOT).as_posix(), name)
        for page in DOC_PAGES
        for name in DOTTED_NAME.findall(page.read_text("utf-8"))
    }
    missing = sorted(f"{page}: {name}" for page, name in cited if not _resolves(name.rstrip(".")))
    assert missing == []


def test_every_documented_script_option_exists():
    wrong = []
    for page in DOC_PAGES:
        for match in SCRIPT_COMMAND.finditer(page.read_text("utf-8")):
            script = ROOT / "scripts" / match.group(1)
            source = script.read_text("utf-8") if script.exists() else ""
            options = re.findall(r"(?<!\S)--[a-z][a-z0-9-]*", match.group(2))
            wrong += [
                f"{page.name}: scripts/{match.group(1)} {option}" for option in options if f'"{option}"' not in source
            ]
            if not script.exists():
                wrong.append(f"{page.name}: scripts/{match.group(1)} does not exist")
    assert wrong == []


def test_every_documented_file_exists():
    named = {
        (page.name, path.rstrip(".,:;"))
        for page in DOC_PAGES
        for path in re.findall(
            r"(?<![\w./-])((?:scripts|examples|tests|figures)/[A-Za-z0-9_./-]*[A-Za-z0-9_])", page.read_text("utf-8")
        )
    }
    assert sorted(f"{page}: {path}" for page, path in named if not (ROOT / path).exists()) == []


def test_the_scenario_page_shows_the_report_jump_as_written(tmp_path):
    import paratrooper as pt
    from paratrooper.scenario.file import write_jump

    write_jump(pt.REPORT_JUMP, tmp_path / "report.toml")
    written = (tmp_path / "report.toml").read_text("utf-8")
    assert f"```toml\n{written}```" in (ROOT / "docs" / "scenarios.md").read_text("utf-8")


def test_the_planning_page_names_every_key_of_its_json():
    import json

    page = (ROOT / "docs" / "planning.md").read_text("utf-8")
    outputs = page[page.index("**JSON** (`--json`") : page.index("**GeoJSON**")]
    written = json.loads((ROOT / "docs" / "_static" / "plan.json").read_text("utf-8"))
    assert sorted(key for key in written if f"`{key}" not in outputs) == []


@pytest.mark.slow
def test_the_planning_page_prints_what_plan_prints(capsys, gekko_tmp):
    # the page's example is the run scripts/make_plan_map.py makes; its JSON is docs/_static/plan.json
    import runpy

    args = runpy.run_path(str(ROOT / "scripts" / "make_plan_map.py"))["ARGS"]
    from paratrooper.cli import main

    assert main(args) == 0
    printed = capsys.readouterr().out
    assert printed in (ROOT / "docs" / "planning.md").read_text("utf-8")


def test_every_option_a_page_gives_a_subcommand_is_that_subcommands():
    import argparse

    from paratrooper.cli.main import build_parser

    (subparsers,) = (a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    options = {
        name: {o for action in sub._actions for o in action.option_strings} for name, sub in subparsers.choices.items()
    }
    # `simulate --geojson/--kml`, `paratrooper fit --canopy-flight`: an inline command of one subcommand
    inline = re.compile("`(?:paratrooper )?(" + "|".join(options) + ")((?: [^`]*?)?)`")
    wrong = [
        f"{page.name}: {match.group(0)}: {option}"
        for page in DOC_PAGES
        for match in inline.finditer(page.read_text("utf-8"))
        for option in re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", match.group(2))
        if option not in options[match.group(1)]
    ]
    assert wrong == []


def test_the_version_is_the_distributions_and_the_command_lines(capsys):
    # one version, written in paratrooper/__init__.py: the distribution's metadata and --version read it
    from importlib.metadata import version

    import paratrooper
    from paratrooper.cli.main import main

    assert version("paratrooper") == paratrooper.__version__
    assert main(["--version"]) == 0
    assert capsys.readouterr().out == f"paratrooper {paratrooper.__version__}\n"
