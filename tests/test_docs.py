"""The documents stay true: the repository is self-contained, and what the README says runs.

* No tracked file refers to a design document kept outside the repository (a file named
  ``DESIGN`` ``.md``, in any case) or to a path outside it (the ``shared`` folder beside the
  checkout, or the checkout's own absolute path); the specification is
  ``docs/specification.md``.
* Every relative Markdown link and image of the project's documents resolves to a tracked file
  of the repository.
* ``python qgis_plugin/build_zip.py`` builds with any Python 3, Debian's ``/usr/bin/python3``
  (no oopgis, numpy or numba there) included, as README.md and qgis_plugin/README.md say.
* The README stays short (at most 150 lines) and its Python example runs; every ``python``
  block of the user guide runs (or says why not in an ``<!-- not run: ... -->`` comment right
  before it); every ``oopgis ...`` command of a shell block parses with the real parser.
* The Sphinx site builds with warnings as errors (``slow``).
"""

from __future__ import annotations

import importlib.util
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "qgis_plugin" / "build_zip.py"
SYSTEM_PYTHON = Path("/usr/bin/python3")
#: The documents whose relative links must resolve (the brief list and every tracked README).
LINKED_DOCS = ("README.md", "CONTRIBUTING.md", "docs/**/*.md", "results/README.md",
               "data/README.md", "data/scenarios/README.md", "notebooks/README.md",
               "qgis_plugin/README.md", "benchmarks/RESULTS.md", "SECURITY.md")  # fmt: skip


# -- no reference outside the repository ----------------------------------------------------------
def _outside_patterns(root: Path) -> list[re.Pattern]:
    """What a tracked file must not contain (spelled in pieces, so this file passes itself)."""
    design = "DESIGN" + r"\.md"
    shared = r"(?:\.\./)+" + "shared" + r"\b|/work/" + "shared" + r"\b"
    return [re.compile(design, re.IGNORECASE), re.compile(shared),
            re.compile(re.escape(str(root.resolve())) + r"(?![\w.-])")]  # fmt: skip


def _tracked(root: Path) -> list[Path]:
    done = subprocess.run(["git", "ls-files", "-z"], cwd=root, capture_output=True, timeout=60)
    if done.returncode != 0:
        pytest.skip("not a git checkout")
    return [root / name for name in done.stdout.decode("utf-8").split("\0") if name]


def outside_references(root: Path, files: list[Path]) -> list[str]:
    """``path:line: text`` of every line of ``files`` that refers outside the repository."""
    patterns = _outside_patterns(root)
    found = []
    for path in files:
        try:
            text = path.read_text(encoding="utf-8")
        except (UnicodeDecodeError, OSError):  # binary files (PNG, Parquet, GeoPackage...)
            continue
        for number, line in enumerate(text.splitlines(), 1):
            if any(p.search(line) for p in patterns):
                found.append(f"{path.relative_to(root)}:{number}: {line.strip()[:120]}")
    return found


def test_no_tracked_file_refers_outside_the_repository():
    assert outside_references(ROOT, _tracked(ROOT)) == []


def test_the_reference_check_finds_each_kind(tmp_path):
    (tmp_path / "a.py").write_text("x = 1\n# as " + "DESIGN" + ".md says\n")
    (tmp_path / "b.md").write_text("see [paper](../../" + "shared/paper/p.tex)\n")
    (tmp_path / "c.toml").write_text(f'path = "{tmp_path}/data"\n')
    (tmp_path / "d.md").write_text("design" + ".md, lower case\nTINY_DESIGN = 1\n")
    (tmp_path / "e.md").write_text("docs/specification.md, ../results/x.png, DESIGN.toml\n")
    found = outside_references(tmp_path, sorted(tmp_path.iterdir()))
    assert [f.split(": ")[0] for f in found] == ["a.py:2", "b.md:1", "c.toml:1", "d.md:1"]


def test_the_specification_is_in_the_repository_and_linked():
    spec = (ROOT / "docs" / "specification.md").read_text(encoding="utf-8")
    for part in ("Edge weight", "Reset Disambiguation", "Real networks", "What-if statistics",
                 "Point processes", "Compositions and marks", "GeoPackage output", "Sweeps",
                 "Analysis"):  # fmt: skip
        assert f". {part}" in spec, part
    for doc in ("README.md", "CONTRIBUTING.md"):
        assert "](docs/specification.md)" in (ROOT / doc).read_text(encoding="utf-8"), doc


# -- relative links -------------------------------------------------------------------------------
_FENCE = re.compile(r"^(```|~~~).*?^\1", re.MULTILINE | re.DOTALL)
_CODE = re.compile(r"`[^`\n]*`")
_LINK = re.compile(r"!?\[[^\]\n]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
_REFERENCE = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s|$)", re.MULTILINE)


def relative_links(text: str) -> list[str]:
    """The link and image targets of Markdown ``text`` that are paths (not URLs or anchors)."""
    text = _CODE.sub("", _FENCE.sub("", text))
    targets = _LINK.findall(text) + _REFERENCE.findall(text)
    return [t for t in targets if not re.match(r"^([a-z][a-z0-9+.-]*:|#|//)", t, re.IGNORECASE)]


def broken_links(root: Path, docs: list[Path], tracked: set[Path]) -> list[str]:
    """``doc: target`` for every relative link of ``docs`` not resolving to a tracked file."""
    broken = []
    for doc in docs:
        for target in relative_links(doc.read_text(encoding="utf-8")):
            path = (doc.parent / target.split("#", 1)[0]).resolve()
            inside = path == root or root in path.parents
            if not inside or not (path in tracked or any(t.is_relative_to(path) for t in tracked)):
                broken.append(f"{doc.relative_to(root)}: {target}")
    return broken


def test_relative_links_resolve_to_files_of_the_repository():
    root = ROOT.resolve()
    tracked = {p.resolve() for p in _tracked(ROOT)}
    docs = sorted({p.resolve() for pattern in LINKED_DOCS for p in root.glob(pattern)})
    assert {root / "README.md", root / "docs" / "specification.md"} <= set(docs)
    assert sum(len(relative_links(d.read_text(encoding="utf-8"))) for d in docs) > 30
    assert broken_links(root, docs, tracked) == []


def test_the_link_check_finds_broken_links(tmp_path):
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "there.md").write_text("x")
    doc = tmp_path / "README.md"
    doc.write_text(
        "[ok](docs/there.md#part) ![img](docs/there.md) [web](https://example.org/x.md)\n"
        "[anchor](#quick-start) `[code](not/a/link.md)` [dir](docs/)\n"
        "[gone](docs/missing.md) [out](../outside.md) [untracked](docs/new.md)\n"
        "```\n[fenced](fenced/missing.md)\n```\n[ref]: docs/also-missing.md\n"
    )
    (tmp_path / "docs" / "new.md").write_text("x")
    tracked = {(tmp_path / "docs" / "there.md").resolve(), doc.resolve()}
    assert broken_links(tmp_path.resolve(), [doc.resolve()], tracked) == [
        "README.md: docs/missing.md",
        "README.md: ../outside.md",
        "README.md: docs/new.md",
        "README.md: docs/also-missing.md",
    ]


# -- qgis_plugin/build_zip.py with the system Python -----------------------------------------------
def _system_python() -> str:
    if not SYSTEM_PYTHON.exists():
        pytest.skip("no /usr/bin/python3")
    return str(SYSTEM_PYTHON)


def _lacks(python: str, module: str) -> bool:
    done = subprocess.run([python, "-c", f"import {module}"], cwd="/", capture_output=True)
    return done.returncode != 0


@pytest.mark.parametrize("flags", [(), ("-S", "-E")], ids=["system", "no-site-packages"])
def test_build_zip_runs_with_the_system_python(tmp_path, flags):
    """The system interpreter (and one without any site-packages) builds zip and folder."""
    from oopgis.processes.registry import registry_json

    python = _system_python()
    if not flags:  # the premise: this interpreter cannot import oopgis's engine
        assert _lacks(python, "numba") and _lacks(python, "oopgis")
    out, folder = tmp_path / "oopgis_qgis.zip", tmp_path / "plugins"
    done = subprocess.run([python, *flags, str(BUILD), "--out", str(out), "--dir", str(folder)],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == [str(folder / "oopgis_qgis"), str(out)]
    patterns = (folder / "oopgis_qgis" / "patterns.json").read_text(encoding="utf-8")
    assert json.loads(patterns) == registry_json()
    with zipfile.ZipFile(out) as zf:
        assert zf.read("oopgis_qgis/patterns.json").decode("utf-8") == patterns
        meta = zf.read("oopgis_qgis/metadata.txt").decode("utf-8")
    assert "version=" in meta and "@VERSION@" not in meta


def test_build_zip_names_the_interpreter_when_the_registry_needs_more(tmp_path):
    """A registry that imports a third-party module: one line saying which Python to use."""
    python = _system_python()
    shutil.copytree(ROOT / "qgis_plugin", tmp_path / "qgis_plugin",
                    ignore=shutil.ignore_patterns("__pycache__"))  # fmt: skip
    shutil.copytree(ROOT / "oopgis" / "styles", tmp_path / "oopgis" / "styles")
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    registry = tmp_path / "oopgis" / "processes" / "registry.py"
    registry.parent.mkdir(parents=True)
    text = (ROOT / "oopgis" / "processes" / "registry.py").read_text(encoding="utf-8")
    future = "from __future__ import annotations\n"
    registry.write_text(text.replace(future, future + "import numba\n"), encoding="utf-8")
    out = tmp_path / "x.zip"
    argv = [python, str(tmp_path / "qgis_plugin" / "build_zip.py"), "--out", str(out)]
    done = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode != 0 and not out.exists()
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert "numba" in lines[0] and ".venv/bin/python" in lines[0] and python in lines[0]


def test_the_readmes_name_the_interpreter_of_build_zip():
    for doc in ("README.md", "qgis_plugin/README.md"):
        text = (ROOT / doc).read_text(encoding="utf-8")
        assert "/usr/bin/python3 qgis_plugin/build_zip.py" in text, doc
        assert "standard library" in text, doc


# -- the README and the user guide run ------------------------------------------------------------
#: The user guide's pages: every ``python`` block of them (and of the front page) runs.
GUIDE = ROOT / "docs" / "guide"
#: The documents whose shell blocks' ``oopgis`` commands must parse.
COMMAND_DOCS = ("README.md", "CONTRIBUTING.md", "docs/**/*.md", "qgis_plugin/README.md",
                "results/README.md", "data/README.md", "data/scenarios/README.md")  # fmt: skip
#: The languages of shell blocks.
SHELLS = ("bash", "sh", "console", "shell")
_BLOCK = re.compile(r"^```([\w-]*)[^\n]*\n(.*?)^```", re.MULTILINE | re.DOTALL)
_NOT_RUN = re.compile(r"<!--\s*not run:\s*[^\s>-][^\n]*?-->\s*$")


def code_blocks(text: str, languages: tuple[str, ...]) -> list[tuple[int, str, bool]]:
    """``(line, code, marked_not_run)`` of every fenced block of ``text`` in ``languages``.

    A block is marked when an HTML comment ``<!-- not run: REASON -->`` stands right before it
    (blank lines between allowed).
    """
    found = []
    for match in _BLOCK.finditer(text):
        if match.group(1) in languages:
            line = text.count("\n", 0, match.start()) + 1
            found.append((line, match.group(2), bool(_NOT_RUN.search(text[: match.start()]))))
    return found


def oopgis_commands(code: str) -> list[list[str]]:
    """The argument lists of every ``oopgis`` command of a shell block (prompts, comments and
    continuation lines handled; ``a && oopgis ...`` and ``.venv/bin/oopgis`` count too)."""
    joined = code.replace("\\\n", " ")
    commands = []
    for line in joined.splitlines():
        lexer = shlex.shlex(re.sub(r"^\s*\$\s+", "", line), posix=True, punctuation_chars=True)
        lexer.whitespace_split = True
        words: list[str] = []
        for token in [*lexer, ";"]:  # the shell's separators end a command
            if token not in ("&&", "||", ";", "|", "&"):
                words.append(token)
                continue
            if words and (words[0] == "oopgis" or words[0].endswith("/oopgis")):
                commands.append(words[1:])
            words = []
    return commands


def refused_commands(docs: list[Path]) -> list[str]:
    """``doc:line: command: error`` for every documented command the real parser refuses."""
    from oopgis.cli import _glue_negative_values, build_parser

    refused = []
    for doc in docs:
        for line, code, _ in code_blocks(doc.read_text(encoding="utf-8"), SHELLS):
            for argv in oopgis_commands(code):
                errors = _parse_error(build_parser(), _glue_negative_values(argv))
                if errors is not None:
                    refused.append(f"{doc.name}:{line}: oopgis {shlex.join(argv)}: {errors}")
    return refused


def _parse_error(parser, argv: list[str]) -> str | None:
    """The parser's one-line error for ``argv`` (``--help`` and ``--version`` count as errors:
    a documented command must do its work), or None when it parses."""
    import contextlib
    import io

    stderr, stdout = io.StringIO(), io.StringIO()
    try:
        with contextlib.redirect_stderr(stderr), contextlib.redirect_stdout(stdout):
            parser.parse_args(argv)
    except SystemExit as exc:
        return (stderr.getvalue().strip() or stdout.getvalue().strip()[:80]) or f"exit {exc.code}"
    return None


def _docs(patterns: tuple[str, ...]) -> list[Path]:
    root = ROOT.resolve()
    return sorted({p.resolve() for pattern in patterns for p in root.glob(pattern)})


def test_the_readme_is_short():
    lines = (ROOT / "README.md").read_text(encoding="utf-8").splitlines()
    assert len(lines) <= 150, f"README.md has {len(lines)} lines: move the details to docs/"


def test_the_readme_python_example_runs(tmp_path, monkeypatch):
    import geopandas as gpd

    blocks = code_blocks((ROOT / "README.md").read_text(encoding="utf-8"), ("python",))
    assert len(blocks) == 1, "README.md has one Python example"
    _, code, _ = blocks[0]
    assert len(code.strip().splitlines()) <= 5
    monkeypatch.chdir(tmp_path)  # whatever it writes goes here
    scope: dict = {}
    exec(compile(code, "README.md", "exec"), scope)  # noqa: S102 - our own README
    for name in ("route", "legs", "events"):
        assert isinstance(scope[name], gpd.GeoDataFrame), name
    assert scope["route"]["status"].iloc[0] == "reached"
    assert scope["route"]["cost"].iloc[0] == pytest.approx(scope["trav"].cost)


def _guide_blocks() -> list:
    blocks = []
    for page in [ROOT / "docs" / "index.md", *sorted(GUIDE.glob("*.md"))]:
        for line, code, marked in code_blocks(page.read_text(encoding="utf-8"), ("python",)):
            blocks.append(pytest.param(page.name, line, code, marked, id=f"{page.name}:{line}"))
    return blocks


def test_the_guide_has_python_examples():
    assert {b.values[0] for b in _guide_blocks()} >= {"python.md", "catalog.md", "compare.md"}


@pytest.mark.parametrize(("page", "line", "code", "marked"), _guide_blocks())
def test_every_python_block_of_the_guide_runs(page, line, code, marked, tmp_path, monkeypatch):
    if marked:
        pytest.skip(f"{page}:{line} is marked not run")
    monkeypatch.chdir(tmp_path)  # files the example writes go here
    exec(compile(code, f"{page}:{line}", "exec"), {"__name__": "__guide__"})  # noqa: S102


def test_the_not_run_marker_is_read():
    text = (
        "<!-- not run: needs network access -->\n\n```python\nimport x\n```\n\n"
        "```python\nimport y\n```\n<!-- not run: -->\n```python\nimport z\n```\n"
    )
    assert [marked for _, _, marked in code_blocks(text, ("python",))] == [True, False, False]


def test_every_documented_command_parses():
    docs = _docs(COMMAND_DOCS)
    assert sum(len(oopgis_commands(c)) for d in docs
               for _, c, _ in code_blocks(d.read_text(encoding="utf-8"), SHELLS)) > 25  # fmt: skip
    assert refused_commands(docs) == []


def test_the_command_check_finds_bad_commands(tmp_path):
    doc = tmp_path / "guide.md"
    doc.write_text(
        "```bash\n$ oopgis route --seed 7 \\\n    --no-such-option 1   # a comment\n"
        "oopgis route --from -85.48,32.6 --json\n```\n\n"
        "```console\npython -m venv .venv && .venv/bin/oopgis sweep\n```\n\n"
        "```text\noopgis route --not-a-shell-block\n```\n"
    )
    refused = refused_commands([doc])
    assert len(refused) == 2, refused
    assert refused[0].startswith("guide.md:1: oopgis route --seed 7 --no-such-option 1:")
    assert "unrecognized arguments" in refused[0] or "--no-such-option" in refused[0]
    assert refused[1].startswith("guide.md:7: oopgis sweep:")


# -- benchmarks/RESULTS.md keeps its notes ---------------------------------------------------------
def test_run_all_keeps_the_notes_of_the_results_file():
    spec = importlib.util.spec_from_file_location("run_all", ROOT / "benchmarks" / "run_all.py")
    run_all = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(run_all)
    report = {"date": "2026-01-01 00:00 UTC", "quick": True, "machine": "Linux x86_64",
              "cpus": 2, "python": "3.11.7", "benchmarks": {"rd": {"wall_s": 1.0,
              "result": {"x": 1}}}}  # fmt: skip
    previous = (ROOT / "benchmarks" / "RESULTS.md").read_text(encoding="utf-8")
    assert run_all.NOTES_END in previous
    text = run_all.results_text(report, previous)
    assert text.split(run_all.NOTES_END)[0] == previous.split(run_all.NOTES_END)[0]
    assert "Recorded 2026-01-01 00:00 UTC" in text and '"x": 1' in text
    assert "Recorded 2026-01-01" not in previous
    fresh = run_all.results_text(report, None)
    assert fresh.startswith("# Benchmark results") and run_all.NOTES_END in fresh


# -- the Sphinx site ------------------------------------------------------------------------------
#: What the documentation build needs (the ``docs`` extra).
SPHINX_MODULES = ("sphinx", "myst_parser", "sphinxarg", "furo")


@pytest.mark.slow
def test_the_sphinx_site_builds_without_warnings(tmp_path):
    missing = [m for m in SPHINX_MODULES if importlib.util.find_spec(m) is None]
    if missing:
        msg = f"the docs extra is not installed ({', '.join(missing)} missing)"
        if os.environ.get("CI"):
            pytest.fail(msg)
        pytest.skip(msg)
    out = tmp_path / "html"
    argv = [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-E", "-q", "-b", "html",
            "-d", str(tmp_path / "doctrees"), "docs", str(out)]  # fmt: skip
    done = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr[-4000:]
    assert done.stderr.strip() == "", done.stderr[-4000:]
    pages = {p.relative_to(out).as_posix() for p in out.rglob("*.html")}
    for page in ("index.html", "cli.html", "specification.html", "reproduction.html",
                 "layers.html", "qgis.html", "benchmarks.html", "guide/route.html",
                 "api/index.html", "api/generated/oopgis.network.html"):  # fmt: skip
        assert page in pages, page
    cli = (out / "cli.html").read_text(encoding="utf-8")
    for command in ("route", "compare", "sample", "sweep", "optimize", "analyze", "fit"):
        assert f'id="oopgis-{command}"' in cli, command
    assert "--max-snap" in cli and "--certify-reps" in cli
