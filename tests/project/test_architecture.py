"""The package's layers (docs/architecture.md): the import-linter contracts of pyproject.toml
hold (no import up a layer, no cycle), no private name is imported across packages but the
one known exception, the study's work functions satisfy their protocol, and the
architecture page lists the layers and every module as they are."""

from __future__ import annotations

import ast
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "tramwear_cli"
ARCHITECTURE = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")

KNOWN_PRIVATE_IMPORTS: set[tuple[str, str, str]] = set()
"""(importer, module, name) of private names allowed across packages: none (the linear layer
uses the kernel's public entry points)."""


def test_the_import_contracts_hold():
    """`lint-imports` on this checkout (not an installed copy), with the contracts of
    pyproject.toml: layers, the study's protocol, no cycles."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    done = subprocess.run(
        [sys.executable, "-c", "from importlinter.cli import lint_imports_command; lint_imports_command()",
         "--no-cache"],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert re.search(r"Contracts: \d+ kept, 0 broken", done.stdout), done.stdout
    assert str(ROOT) in subprocess.run(
        [sys.executable, "-c", "import tramwear_cli; print(tramwear_cli.__file__)"],
        cwd=ROOT, env=env, capture_output=True, text=True).stdout  # it analysed this checkout


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _package_of(module: str) -> str:
    parts = module.split(".")
    return ".".join(parts[:2])


def test_no_private_name_is_imported_across_packages():
    found = set()
    for path in sorted(PACKAGE.rglob("*.py")):
        importer = _module_name(path)
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("tramwear_cli."):
                for alias in node.names:
                    if (alias.name.startswith("_") and not alias.name.startswith("__")
                            and _package_of(node.module) != _package_of(importer)):
                        found.add((importer, node.module, alias.name))
    assert found <= KNOWN_PRIVATE_IMPORTS, sorted(found - KNOWN_PRIVATE_IMPORTS)


def test_the_work_modules_satisfy_the_protocol():
    from tramwear_cli.study import tasks
    from tramwear_cli.study.executor import DEFAULT_WORK_MODULE
    from tramwear_cli.study.protocol import MEMBERS, WarmUp, WorkFunctions

    assert DEFAULT_WORK_MODULE == "tramwear_cli.units.work"
    assert set(MEMBERS) == {"SettledState", "SimulationFailure", "settle_case", "run_baseline", "unit_runs",
                            "unit_rows"}
    real = tasks.work(DEFAULT_WORK_MODULE)
    assert isinstance(real, WorkFunctions) and isinstance(real, WarmUp)
    assert isinstance(tasks.work("helpers.fake_work"), WorkFunctions)
    with pytest.raises(tasks.WorkUnavailable, match=r"lacks SettledState, SimulationFailure, settle_case"):
        tasks.work("tramwear_cli.scenario")


def _pyproject_layers() -> list[str]:
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    block = re.search(r'type = "layers".*?layers = \[(.*?)\]', text, re.S).group(1)
    return re.findall(r'"([^"]+)"', block)


def test_the_architecture_page_shows_the_layers_of_the_contract():
    section = ARCHITECTURE[ARCHITECTURE.index("## 2. The layers"):ARCHITECTURE.index("## 3.")]
    block = re.search(r"```\n(.*?)```", section, re.S).group(1)
    assert block.splitlines() == _pyproject_layers()


def test_the_architecture_page_lists_every_module():
    """One table per package (docs/architecture.md §3); every module in it, every entry a file."""
    section = ARCHITECTURE[ARCHITECTURE.index("## 3. The packages"):ARCHITECTURE.index("## 4.")]
    listed: set[Path] = set()
    packages: set[Path] = set()
    for part in section.split("\n### ")[1:]:
        heading, _, body = part.partition("\n")
        folder = re.search(r"`([^`]*/)`", heading).group(1)
        base = PACKAGE if folder == "tramwear_cli/" else PACKAGE / folder
        packages.add(base)
        for row in re.findall(r"^\| (.+?) \|", body, re.M):
            listed.update(base / name for name in re.findall(r"`([\w/]+\.py)`", row))
    missing = [p for p in listed if not p.is_file()]
    assert not missing, missing
    expected = {p for p in PACKAGE.glob("*.py")}
    expected |= {p for base in packages if base != PACKAGE for p in base.rglob("*.py")}
    unlisted = sorted(str(p.relative_to(PACKAGE)) for p in expected - listed if p.name != "__init__.py")
    assert not unlisted, unlisted
    subpackages = {p.parent for p in PACKAGE.glob("*/__init__.py")}
    assert subpackages <= packages, sorted(str(p) for p in subpackages - packages)
