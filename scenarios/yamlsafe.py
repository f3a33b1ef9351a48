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
from typing import Any

import yaml

MAX_BYTES = 1 << 20  # 1 MiB: the largest committed scenario file is about 5 KB
MAX_ALIASES = 100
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

    def compose_node(self, parent, index):  # noqa: ANN001 - PyYAML's signature
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > MAX_ALIASES:
                raise UnsafeYamlError(f"more than {MAX_ALIASES} alias references (*name): refused, scenario files "
                                      "need none")
        return super().compose_node(parent, index)


# YAML 1.2 core schema floats that YAML 1.1 misses: an exponent without a dot (1e308, -2E-3, 5e+2).
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float", re.compile(r"^[-+]?[0-9]+[eE][-+]?[0-9]+$"), list("-+0123456789"))


def load_text(text: str) -> Any:
    """Parse one YAML document with the limits above. Raises yaml.YAMLError (UnsafeYamlError for the limits)."""
    if len(text.encode("utf-8", "surrogatepass")) > MAX_BYTES:
        raise UnsafeYamlError(f"larger than {MAX_BYTES} bytes: refused")
    loader = _Loader(text)
    try:
        data = loader.get_single_data()
    finally:
        loader.dispose()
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
