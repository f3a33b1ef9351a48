"""Reading YAML that a user wrote (scenario and suite files, `--set` values) without trusting it.

- Only plain data: PyYAML's SafeLoader (no Python tags, nothing is constructed but str, numbers, bools, None,
  lists and mappings).
- Bounded: a file larger than MAX_BYTES is refused before parsing, a document with more than MAX_ALIASES alias
  references is refused while composing, and one whose values, with every alias expanded, would hold more than
  MAX_NODES items is refused before anything walks it. (A 478-byte file of nested aliases expands to gigabytes:
  the "billion laughs"; 81 aliases in 9 levels are enough. Real scenario files use no aliases at all.)
- Numbers as YAML 1.2 writes them: PyYAML implements YAML 1.1, whose float pattern needs a dot, so `1e308` and
  `1E-3` would arrive as strings. The resolver below adds the 1.2 forms.
- Errors never format the offending input whole: `short_repr` bounds depth, items and length before converting.
"""

from __future__ import annotations

import re
import reprlib
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import yaml

MAX_BYTES = 1 << 20  # 1 MiB: the largest committed scenario file is about 5 KB
MAX_ALIASES = 100
MAX_DEPTH = 64  # nesting levels; the deepest committed scenario has 6 (PyYAML and the checks recurse per level)
MAX_NODES = 200_000  # items of the expanded document; the largest committed scenario has about 300

_SHORT = reprlib.Repr()
_SHORT.maxlevel, _SHORT.maxdict, _SHORT.maxlist, _SHORT.maxtuple = 3, 6, 6, 6
_SHORT.maxstring, _SHORT.maxother, _SHORT.maxlong = 80, 80, 40


class UnsafeYamlError(yaml.YAMLError):
    """A document this reader refuses (too large, too many aliases)."""


class _Loader(yaml.SafeLoader):
    """SafeLoader with an alias budget and YAML 1.2 floats."""

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._aliases = 0
        self._depth = 0

    def compose_node(self, parent, index):  # noqa: ANN001 - PyYAML's signature
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > MAX_ALIASES:
                raise UnsafeYamlError(f"more than {MAX_ALIASES} alias references (*name): refused, scenario files "
                                      "need none")
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise UnsafeYamlError(f"nested deeper than {MAX_DEPTH} levels: refused")
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


# YAML 1.2 core schema floats that YAML 1.1 misses: an exponent without a dot (1e308, -2E-3, 5e+2).
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float", re.compile(r"^[-+]?[0-9]+[eE][-+]?[0-9]+$"), list("-+0123456789"))


@contextmanager
def _bounded_loader(text: str) -> Iterator[_Loader]:
    """A loader over `text` once its size is checked; disposed after use."""
    if len(text.encode("utf-8", "surrogatepass")) > MAX_BYTES:
        raise UnsafeYamlError(f"larger than {MAX_BYTES} bytes: refused")
    loader = _Loader(text)
    try:
        yield loader
    except RecursionError:  # PyYAML's scanner recurses on flow collections before composing: [[[[...]]]]
        raise UnsafeYamlError(f"nested deeper than {MAX_DEPTH} levels: refused") from None
    finally:
        loader.dispose()


def load_text(text: str) -> Any:
    """Parse one YAML document with the limits above. Raises yaml.YAMLError (UnsafeYamlError for the limits)."""
    with _bounded_loader(text) as loader:
        data = loader.get_single_data()
    size = _expanded_size(data, {})
    if size > MAX_NODES:
        raise UnsafeYamlError(f"expands to {size} values (aliases nested in aliases); at most {MAX_NODES}")
    return data


def _expanded_size(value: Any, memo: dict[int, int]) -> int:
    """How many values the document holds once every alias is expanded, counted without expanding: a subtree that
    aliases share is one object, measured once (memo by id)."""
    if not isinstance(value, (dict, list)):
        return 1
    key = id(value)
    if key not in memo:
        memo[key] = 0  # a (self-referencing) cycle counts as nothing more while it is being measured
        children = value.values() if isinstance(value, dict) else value
        memo[key] = 1 + sum(_expanded_size(child, memo) for child in children)
    return memo[key]


def load_bytes(raw: bytes) -> Any:
    """Parse a file's bytes: UTF-8 only (a UnicodeDecodeError says where it is not)."""
    if len(raw) > MAX_BYTES:
        raise UnsafeYamlError(f"larger than {MAX_BYTES} bytes: refused")
    return load_text(raw.decode("utf-8"))


def short_repr(value: Any) -> str:
    """A bounded repr for error messages: never expands a large or deeply nested value."""
    return _SHORT.repr(value)


def compose_marks(text: str) -> dict[tuple[Any, ...], tuple[int, int]]:
    """Where each value of a document is written: data path -> (line, column), both 1-based.

    A mapping entry is marked at its key, a list item at the item. Composed with the same loader and limits as
    load_text (nothing is constructed); a node reached again through an alias is not walked twice, so its paths
    fall back to the alias's own mark (the caller looks up the nearest marked ancestor). Raises yaml.YAMLError.
    """
    with _bounded_loader(text) as loader:
        root = loader.get_single_node()
    marks: dict[tuple[Any, ...], tuple[int, int]] = {}
    if root is None:
        return marks
    seen: set[int] = set()
    stack: list[tuple[tuple[Any, ...], yaml.Node]] = [((), root)]
    marks[()] = (root.start_mark.line + 1, root.start_mark.column + 1)
    while stack:
        path, node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        children: list[tuple[tuple[Any, ...], yaml.Node]] = []
        if isinstance(node, yaml.MappingNode):
            for key, value in node.value:
                if not isinstance(key, yaml.ScalarNode):
                    continue
                child = (*path, _key(key))
                marks.setdefault(child, (key.start_mark.line + 1, key.start_mark.column + 1))
                children.append((child, value))
        elif isinstance(node, yaml.SequenceNode):
            for i, value in enumerate(node.value):
                child = (*path, i)
                marks.setdefault(child, (value.start_mark.line + 1, value.start_mark.column + 1))
                children.append((child, value))
        stack += reversed(children)  # walked in document order: an anchor is walked where it is written
    return marks


def _key(node: yaml.ScalarNode) -> Any:
    """A mapping key as the loader would construct it (`0:` is the int 0, `a:` the str 'a')."""
    if node.tag == "tag:yaml.org,2002:int":
        try:
            return int(node.value.replace("_", ""), 0)
        except ValueError:
            return node.value
    return node.value
