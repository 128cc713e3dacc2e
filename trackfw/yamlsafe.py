"""YAML read within bounds: the loader policy's first rule (docs/reliability.md).

``yaml.safe_load`` runs no code, but it builds whatever a file describes: a few KB of
nested aliases (``&a [*b, *b, ...]``) describe a structure of billions of elements that
costs nothing to parse and everything to walk (validate, show in a message), and a few
hundred ``[`` exhaust Python's recursion. :func:`load_yaml_bounded` refuses, before
anything walks the result:

- a file larger than ``max_bytes``;
- nesting deeper than ``max_depth`` levels (counted while composing, before the
  recursion gets deep);
- a document larger than ``max_nodes`` nodes once every alias is expanded (aliases are
  allowed, each counts as a full copy of what it names), and recursive aliases;
- anything ``yaml.safe_load`` refuses (Python tags, syntax errors).

Each refusal is one :class:`YamlBoundError` line (the caller turns it into its
:class:`~trackfw.errors.RecordingError` or :class:`~trackfw.errors.ConfigError`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from trackfw.errors import one_line

__all__ = ["YamlBoundError", "YamlLimits", "load_yaml_bounded", "read_yaml_bounded"]


@dataclass(frozen=True)
class YamlLimits:
    """Bounds of one YAML document (defaults: far above any ``recording.yaml`` or config
    the project writes, which are a few KB, ten levels and a few hundred nodes)."""

    max_bytes: int = 1_000_000
    max_depth: int = 32
    max_nodes: int = 100_000


class YamlBoundError(ValueError):
    """A YAML document that is not valid or exceeds :class:`YamlLimits` (one line)."""


class _BoundedLoader(yaml.SafeLoader):
    max_depth = 32

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        self._depth += 1
        try:
            if self._depth > self.max_depth:
                raise YamlBoundError(f"nested deeper than {self.max_depth} levels")
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _expanded_size(root: yaml.Node, limit: int) -> int:
    """Nodes of ``root`` with every alias expanded; raises past ``limit`` or on a cycle.

    Shared nodes (aliases) are sized once (memo by identity), so this is linear in the
    distinct nodes whatever the expansion."""
    memo: dict[int, int] = {}
    active: set[int] = set()
    # iterative post-order walk: no recursion, whatever the depth
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, done = stack.pop()
        key = id(node)
        children: list[yaml.Node] = []
        if isinstance(node, yaml.SequenceNode):
            children = list(node.value)
        elif isinstance(node, yaml.MappingNode):
            children = [n for pair in node.value for n in pair]
        if done:
            active.discard(key)
            size = 1 + sum(memo[id(c)] for c in children)
            if size > limit:
                raise YamlBoundError(f"expands to more than {limit} nodes (YAML aliases "
                                     "repeating large parts of the document)")
            memo[key] = size
            continue
        if key in memo:
            continue
        if key in active:
            raise YamlBoundError("a recursive alias (a node that contains itself)")
        active.add(key)
        stack.append((node, True))
        for child in children:
            if id(child) in active:
                raise YamlBoundError("a recursive alias (a node that contains itself)")
            if id(child) not in memo:
                stack.append((child, False))
    return memo[id(root)]


def load_yaml_bounded(text: str, limits: YamlLimits = YamlLimits()) -> Any:
    """``yaml.safe_load(text)`` within ``limits``; raises :class:`YamlBoundError`."""
    if len(text) > limits.max_bytes:
        raise YamlBoundError(f"larger than {limits.max_bytes} bytes")
    loader_cls = type("_Loader", (_BoundedLoader,), {"max_depth": limits.max_depth})
    try:
        loader = loader_cls(text)     # the reader checks the characters here
    except yaml.YAMLError as exc:
        raise YamlBoundError("not valid YAML: " + one_line(exc)) from None
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _expanded_size(node, limits.max_nodes)
        return loader.construct_document(node)
    except yaml.YAMLError as exc:
        raise YamlBoundError("not valid YAML: " + one_line(exc)) from None
    except RecursionError:
        raise YamlBoundError(f"nested deeper than {limits.max_depth} levels") from None
    finally:
        loader.dispose()


def read_yaml_bounded(path: str | Path, limits: YamlLimits = YamlLimits()) -> Any:
    """Read ``path`` (UTF-8, at most ``limits.max_bytes`` read) and
    :func:`load_yaml_bounded` it. ``OSError`` and ``UnicodeDecodeError`` propagate."""
    with open(path, "rb") as f:
        data = f.read(limits.max_bytes + 1)
    if len(data) > limits.max_bytes:
        raise YamlBoundError(f"larger than {limits.max_bytes} bytes")
    return load_yaml_bounded(data.decode("utf-8"), limits)
