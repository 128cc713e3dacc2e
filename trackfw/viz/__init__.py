"""Scene replay of a run in the rerun viewer (``trackfw-run viz=rerun``, ``trackfw-view``).

Optional: needs the rerun SDK (``pip install -e '.[viz]'``); without it,
:func:`write_scene` raises a :class:`~trackfw.errors.TrackfwError` that says so.
docs/viewer.md.
"""

from trackfw.viz.rrd import ENTITIES, require_rerun, write_scene

__all__ = ["ENTITIES", "require_rerun", "write_scene"]
