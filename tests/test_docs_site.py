"""The documentation site (mkdocs.yml): every public module has its API page, every page
is in the navigation, and the getting-started page runs as written."""

from __future__ import annotations

import importlib
import pkgutil
import re
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def documented_modules() -> set[str]:
    found = set()
    for page in (DOCS / "api").glob("*.md"):
        found |= set(re.findall(r"^::: ([\w.]+)$", page.read_text(), re.M))
    return found


def public_modules() -> set[str]:
    """trackfw and every module or package of it that declares ``__all__`` (its public
    names), except the compiled kernels' internals and the command-line apps."""
    import trackfw

    out = {"trackfw"}
    for info in pkgutil.walk_packages(trackfw.__path__, "trackfw."):
        name = info.name
        if name.startswith(("trackfw.fast", "trackfw.cli", "trackfw.conf")):
            continue
        parts = name.split(".")
        if any(".".join(parts[:i]) in out for i in range(2, len(parts))):
            continue            # inside a public package: documented through the package
        source = ROOT / Path(*name.split(".")).with_suffix(".py") if not info.ispkg else \
            ROOT / Path(*name.split(".")) / "__init__.py"
        if "__all__" in source.read_text():
            out.add(name)
    return out


def test_every_public_module_has_an_api_page() -> None:
    documented = documented_modules()
    covered = {m for m in public_modules()
               if m in documented or any(d.startswith(m + ".") for d in documented)}
    assert public_modules() - covered == set()
    for m in documented:          # every directive names something importable
        module, _, attr = m.rpartition(".")
        try:
            importlib.import_module(m)
        except ModuleNotFoundError:
            assert hasattr(importlib.import_module(module), attr), m


def test_every_page_is_in_the_navigation() -> None:
    nav = yaml.safe_load((ROOT / "mkdocs.yml").read_text().replace("!!python", ""))["nav"]

    def pages(node: object) -> list[str]:
        if isinstance(node, str):
            return [node]
        if isinstance(node, dict):
            return [p for v in node.values() for p in pages(v)]
        if isinstance(node, list):
            return [p for v in node for p in pages(v)]
        return []

    listed = set(pages(nav))
    on_disk = {p.relative_to(DOCS).as_posix() for p in DOCS.rglob("*.md")}
    assert on_disk == listed


def test_gallery_figures_exist() -> None:
    text = (DOCS / "gallery.md").read_text()
    figures = re.findall(r"\]\(figures/(experiments/[^)]+\.png)\)", text)
    assert len(figures) >= 10
    for f in figures:
        assert (ROOT / f).is_file(), f


def test_getting_started_runs_as_written(tmp_path: Path, monkeypatch) -> None:
    text = (DOCS / "getting-started.md").read_text()
    shell = re.search(r"<!-- example: getting-started -->\s*```bash\n(.*?)```", text, re.S)
    python = re.search(r"<!-- example: getting-started-python -->\s*```python\n(.*?)```",
                       text, re.S)
    assert shell is not None and python is not None
    bindir = Path(sys.executable).parent
    for line in shell.group(1).strip().splitlines():
        exe, *args = line.split()
        proc = subprocess.run([str(bindir / exe), *args], cwd=tmp_path, capture_output=True,
                              text=True, timeout=600)
        assert proc.returncode == 0, (line, proc.stderr[-2000:])
    assert "MSE on vy" in proc.stdout
    monkeypatch.chdir(tmp_path)
    exec(compile(python.group(1), "docs/getting-started.md", "exec"), {})
