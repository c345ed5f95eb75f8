"""The documentation site: builds strictly, and its API reference holds every public name.

The build is the real one (``mkdocs build --strict`` on the repository's ``mkdocs.yml``), so a broken
link, a missing page in the nav, a docstring mkdocstrings cannot render or a name that cannot be
resolved fails here — and so in CI.
"""
from __future__ import annotations

import importlib
import inspect
import shutil
import subprocess
import sys
import zlib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
pytest.importorskip("mkdocs", reason="the docs extra (mkdocs, mkdocstrings-python) is not installed")
pytest.importorskip("mkdocstrings_handlers.python", reason="mkdocstrings-python is not installed")

sys.path.insert(0, str(ROOT / "docs" / "hooks"))
import api_pages  # noqa: E402  (the MkDocs hook that generates the API pages)


def _build(config: Path, out: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-f", str(config), "-d", str(out)],
                          capture_output=True, text=True, cwd=config.parent, timeout=300)


def _inventory(site: Path) -> dict[str, str]:
    """``objects.inv`` (Sphinx format, written by mkdocstrings): documented name → page."""
    raw = (site / "objects.inv").read_bytes()
    body = raw
    for _ in range(4):  # four header lines, then the zlib stream
        body = body[body.index(b"\n") + 1:]
    entries = {}
    for line in zlib.decompress(body).decode().splitlines():
        name, _role, _prio, page, *_ = line.split(" ")
        entries[name] = page
    return entries


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("site")
    done = _build(ROOT / "mkdocs.yml", out)
    assert done.returncode == 0, done.stdout + done.stderr
    return out


def _api_packages() -> list[str]:
    text = (ROOT / "mkdocs.yml").read_text()
    pages = [line.split(":", 1)[1].strip() for line in text.splitlines() if line.strip().startswith("- reachlab")]
    packages = []
    for page in pages:
        marker = api_pages.MARKER.search((ROOT / "docs" / page).read_text())
        assert marker, f"{page} has no API marker"
        packages.append(marker.group(1))
    return packages


def test_the_site_builds_strictly_without_warnings(site):
    assert (site / "index.html").exists() and (site / "api" / "stats" / "index.html").exists()


def test_every_public_package_has_an_api_page():
    """Every subpackage that declares ``__all__`` (its public API) is in the reference."""
    declared = {"reachlab"}
    for init in sorted((ROOT / "reachlab").glob("*/__init__.py")):
        if "__all__" in init.read_text():
            declared.add(f"reachlab.{init.parent.name}")
    assert declared <= set(_api_packages()), sorted(declared - set(_api_packages()))


def test_every_public_function_and_class_is_in_the_api_reference(site):
    inventory = _inventory(site)
    documented = {page.split("#", 1)[1] for page in inventory.values() if "#" in page} | set(inventory)
    missing = []
    for package in _api_packages():
        for name, obj in api_pages.public_names(package):
            if inspect.isfunction(obj) or inspect.isclass(obj):
                if f"{obj.__module__}.{obj.__qualname__}" not in documented:
                    missing.append(f"{package}.{name}")
    assert not missing, missing


def test_every_public_constant_is_listed_on_its_page(site):
    for package in _api_packages():
        page = (site / "api" / package.removeprefix("reachlab.").replace("reachlab", "reachlab") / "index.html")
        html = page.read_text()
        for name, obj in api_pages.public_names(package):
            assert f"<code>{name}</code>" in html, f"{package}.{name} not on {page}"


def test_a_broken_link_fails_the_build(tmp_path):
    """The strict build is what guards the site: plant a dead link in a copy and it must fail."""
    copy = tmp_path / "repo"
    shutil.copytree(ROOT / "docs", copy / "docs")
    shutil.copy(ROOT / "mkdocs.yml", copy / "mkdocs.yml")
    (copy / "reachlab").symlink_to(ROOT / "reachlab")
    page = copy / "docs" / "guide" / "fitting.md"
    page.write_text(page.read_text() + "\nSee [the missing page](no-such-page.md).\n")
    done = _build(copy / "mkdocs.yml", tmp_path / "site")
    assert done.returncode != 0 and "no-such-page.md" in done.stdout + done.stderr


def test_readme_starts_with_the_two_commands():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert lines[:5] == ["# reachlab", "", "```bash", 'pip install -e ".[test]" && reachlab demo',
                         "python -m pytest -q -n 2"]
    assert lines[5] == "```"


def test_the_generated_api_markdown_names_each_callable_once():
    text = api_pages.api_markdown("reachlab.stats")
    module = importlib.import_module("reachlab.stats")
    for name in module.__all__:
        obj = getattr(module, name)
        if inspect.isfunction(obj) or inspect.isclass(obj):
            assert text.count(f"::: {obj.__module__}.{obj.__qualname__}\n") == 1, name
