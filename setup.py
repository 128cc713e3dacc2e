"""The one build step pyproject.toml cannot state: the Hydra configs of the top-level
``conf/`` (their one source) are copied into the package, as ``trackfw/conf/``, when a
wheel is built (``pip install .``, ``python -m build``). An editable install copies
nothing: ``trackfw.CONF_DIR`` is then the checkout's ``conf/`` itself.
"""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

CONF = Path(__file__).resolve().parent / "conf"


class BuildPyWithConf(build_py):
    """``build_py`` plus a copy of ``conf/**/*.yaml`` into ``<build_lib>/trackfw/conf``."""

    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):
            return
        target = Path(self.build_lib) / "trackfw" / "conf"
        for src in sorted(CONF.rglob("*.yaml")):
            dst = target / src.relative_to(CONF)
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst)


setup(cmdclass={"build_py": BuildPyWithConf})
