"""mkdocs hook: the gallery's figures, which live beside the experiments that draw them.

Every ``experiments/**/*.png`` of the repository is added to the site as
``figures/experiments/...``, so docs/gallery.md links them and ``mkdocs build --strict``
fails when a linked figure no longer exists.
"""

from __future__ import annotations

from pathlib import Path

from mkdocs.structure.files import File, Files

ROOT = Path(__file__).resolve().parents[2]


def on_files(files: Files, config) -> Files:  # type: ignore[no-untyped-def]
    for png in sorted((ROOT / "experiments").rglob("*.png")):
        rel = png.relative_to(ROOT).as_posix()
        files.append(File.generated(config, f"figures/{rel}", abs_src_path=str(png)))
    return files
