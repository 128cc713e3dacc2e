"""Where the shipped Hydra configs are: ``CONF_DIR``.

Their one source is the top-level ``conf/`` of the source tree. An installed wheel carries
a copy as ``trackfw/conf/`` (setup.py copies it at build time); a checkout, including an
editable install, has no ``trackfw/conf/`` and uses ``conf/`` itself.
"""

from __future__ import annotations

from pathlib import Path


def _conf_dir() -> Path:
    here = Path(__file__).resolve().parent
    packaged = here / "conf"
    return packaged if packaged.is_dir() else here.parent / "conf"


#: The directory of the shipped configs (``conf/config.yaml``, ``conf/tracker/``, ...).
CONF_DIR = str(_conf_dir())
