"""The one reader of user YAML files (scenes and strategies): the safe loader, and the line of every value.

Errors point into the file, so the reader keeps, for every key path (``("objects", 0, "size")``), the
1-based line it starts on: for a mapping entry the line of its key, a better pointer than its value's.
A duplicate key, which YAML itself would silently resolve to the last value, is an error.

Files come from users and from the browser, so everything is bounded before the work it would cost
(`YamlLimits`): the size of the text, how deeply it nests, and how many values it holds once aliases are
expanded (a "billion laughs" file is a few hundred bytes of aliases that expand to 10**9 values), all checked
while the document is composed, before anything walks or builds it. An alias inside the node it names
(``&a [*a]``) is refused. The document holds only what JSON holds (text, numbers, true/false, null, lists,
mappings with text keys): no tags that build other types, integers within 64 bits (Python refuses to convert
more than 4300 digits, and huge ones overflow every float), and text without control characters or lone
surrogates (which no file, terminal or JSON reply can carry). Unlike YAML 1.1, ``1e-3`` is a number, as in
JSON and YAML 1.2, not the text "1e-3"; dates stay text.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import yaml
from yaml.constructor import SafeConstructor
from yaml.resolver import Resolver

from heapseg.errors import InputFileError
from heapseg.userfiles import UnreadableFileError, read_limited

PathKey = tuple[str | int, ...]
Lines = dict[PathKey, int]
Locate = Callable[[PathKey, int], str]
"""How a file kind names a place: (key path, line) -> e.g. ``line 4, objects[0], field 'size'``."""


@dataclass(frozen=True)
class YamlLimits:
    """What one document may cost. The defaults are far above any scene or strategy a person writes: a
    scene of the most objects a cell holds is under 10 KiB and 2,000 values, a strategy a few hundred."""

    max_bytes: int = 256 * 1024
    """Of the file (UTF-8), or characters of a text; the pure-Python parser reads about 100 KiB/s."""
    max_depth: int = 32
    """Levels of nesting, the document itself the first: a scene's deepest values are 5 levels down."""
    max_values: int = 20_000
    """Values (scalars and keys, lists, mappings) in the document with every alias expanded."""


LIMITS = YamlLimits()
MAX_INTEGER_BITS = 63
"""Integers are within a signed 64-bit range: seeds, counts and indices all are, and any float holds them."""

_STR = "tag:yaml.org,2002:str"
_INT = "tag:yaml.org,2002:int"
_MERGE = "tag:yaml.org,2002:merge"
_SCALARS = ("null", "bool", "int", "float", "str")
_ALLOWED_TAGS = {f"tag:yaml.org,2002:{t}" for t in (*_SCALARS, "seq", "map", "merge")}
_TAG_WORDS = {
    "tag:yaml.org,2002:null": "nothing (null)",
    "tag:yaml.org,2002:bool": "true or false",
    "tag:yaml.org,2002:int": "an integer",
    "tag:yaml.org,2002:float": "a number",
}
_NOT_TEXT = re.compile("[^\x09\x0a\x0d\x20-\x7e\x85\xa0-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")
"""Characters YAML itself refuses in a file (C0 and C1 controls but tab and newlines, lone surrogates,
U+FFFE/U+FFFF); refused in values too, where an escape ("\\0", "\\ud800") would put them."""
_JSON_EXPONENT = re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$")


class _Refused(Exception):
    """A budget exceeded while composing, at a mark."""

    def __init__(self, mark: Any, message: str) -> None:
        self.mark = mark
        self.message = message


class _Resolver(Resolver):
    """YAML 1.1's implicit types without timestamps, and with JSON's exponent numbers (``1e-3``)."""


_Resolver.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag != "tag:yaml.org,2002:timestamp"]
    for first, resolvers in Resolver.yaml_implicit_resolvers.items()
}
_Resolver.add_implicit_resolver("tag:yaml.org,2002:float", _JSON_EXPONENT, list("-+0123456789"))


class _Constructor(SafeConstructor):
    """The safe constructors of JSON's types only; `_walk` has refused every other tag before."""

    yaml_constructors: ClassVar = {
        tag: make for tag, make in SafeConstructor.yaml_constructors.items() if tag in _ALLOWED_TAGS
    }


_INTEGERS = _Constructor()
"""Reads an integer scalar that `_scalar_problem` has found short enough to convert."""


class _PyEvents(yaml.reader.Reader, yaml.scanner.Scanner, yaml.parser.Parser):
    """PyYAML's own parser, where libyaml is not installed (about 20 times slower)."""

    def __init__(self, text: str) -> None:
        yaml.reader.Reader.__init__(self, text)
        yaml.scanner.Scanner.__init__(self)
        yaml.parser.Parser.__init__(self)


def _events(text: str) -> Any:
    """A parser of `text` into YAML events: libyaml's if it is there (its lines and columns are the same)."""
    try:
        from yaml._yaml import CParser
    except ImportError:
        return _PyEvents(text)
    return CParser(text)


class _Loader(yaml.composer.Composer, _Constructor, _Resolver):
    """The safe loader, composing within `YamlLimits`: depth, expanded values, no recursive alias."""

    def __init__(self, text: str, limits: YamlLimits) -> None:
        self.events = _events(text)
        yaml.composer.Composer.__init__(self)
        _Constructor.__init__(self)
        _Resolver.__init__(self)
        self.limits = limits
        self.depth = 0
        self.values = 0
        self.weights: dict[str, int] = {}
        """Expanded values under each anchor, once its node is complete."""
        self.open_anchors: set[str] = set()

    def check_event(self, *choices: Any) -> bool:
        return bool(self.events.check_event(*choices))

    def peek_event(self) -> Any:
        return self.events.peek_event()

    def get_event(self) -> Any:
        return self.events.get_event()

    def dispose(self) -> None:
        self.events.dispose()

    def _count(self, n: int, mark: Any) -> None:
        self.values += n
        if self.values > self.limits.max_values:
            raise _Refused(
                mark, f"too many values: more than {self.limits.max_values} with every alias expanded"
            )

    def compose_node(self, parent: yaml.Node | None, index: Any) -> Any:
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent):
            anchor = event.anchor
            if anchor in self.open_anchors:
                raise _Refused(event.start_mark, f"the alias *{anchor} is inside the node it names")
            node: Any = super().compose_node(parent, index)  # the anchored node, or undefined alias
            self._count(self.weights.get(anchor or "", 1), event.start_mark)
            return node
        self.depth += 1
        if self.depth > self.limits.max_depth:
            raise _Refused(event.start_mark, f"nested deeper than {self.limits.max_depth} levels")
        self._count(1, event.start_mark)
        before = self.values
        anchor = getattr(event, "anchor", None)
        if anchor is not None:
            self.open_anchors.add(anchor)
        node = super().compose_node(parent, index)
        if anchor is not None:
            self.open_anchors.discard(anchor)
            self.weights[anchor] = 1 + self.values - before
        self.depth -= 1
        return node


def _line_and_key(key: PathKey, line: int) -> str:
    return f"line {line}, " + ".".join(str(k) for k in key) if key else f"line {line}"


def _tag(tag: str) -> str:
    return "!!" + tag.removeprefix("tag:yaml.org,2002:") if tag.startswith("tag:yaml.org,2002:") else tag


def _shown(text: str, width: int = 24) -> str:
    return repr(text) if len(text) <= width else repr(text[:width]) + f"... ({len(text)} characters)"


def _not_text(character: str) -> str:
    code = ord(character)
    what = "a lone surrogate" if 0xD800 <= code <= 0xDFFF else "a control character"
    return f"U+{code:04X} is {what}, not allowed in text"


def _scalar_problem(node: yaml.ScalarNode) -> str | None:
    """What is wrong with a scalar, before anything converts it (a 10**5-digit int() is slow or refused)."""
    if node.tag not in _ALLOWED_TAGS:
        return f"the tag {_tag(node.tag)} is not allowed: only text, numbers, true/false, lists and mappings"
    bad = _NOT_TEXT.search(node.value)
    if bad is not None:
        return _not_text(bad.group())
    if node.tag == _INT:
        digits = node.value.lstrip("+-").replace("_", "")
        too_big = f"the integer {_shown(node.value)} is too large: at most {MAX_INTEGER_BITS} bits"
        if len(digits) > 2 * MAX_INTEGER_BITS:  # no base needs more digits than binary
            return too_big
        value = _INTEGERS.construct_yaml_int(node)
        if int(value).bit_length() > MAX_INTEGER_BITS:
            return too_big
    return None


def _key_problem(node: yaml.Node) -> str | None:
    if not isinstance(node, yaml.ScalarNode):
        return "a key must be a name, not a list or a mapping"
    if node.tag not in (_STR, _MERGE):
        what = _TAG_WORDS.get(node.tag, _tag(node.tag))
        return f"the key {_shown(node.value)} is read as {what}, not as a name; quote it: '{node.value}'"
    return _scalar_problem(node)


def _walk(node: yaml.Node, key: PathKey, lines: Lines, fail: Callable[[PathKey, int, str], None]) -> None:
    line = node.start_mark.line + 1
    lines.setdefault(key, line)
    if isinstance(node, yaml.ScalarNode):
        problem = _scalar_problem(node)
        if problem is not None:
            fail(key, line, problem)
    elif node.tag not in _ALLOWED_TAGS:
        fail(
            key,
            line,
            f"the tag {_tag(node.tag)} is not allowed: only text, numbers, true/false, lists and mappings",
        )
    if isinstance(node, yaml.MappingNode):
        seen: set[str] = set()
        for k, v in node.value:
            name = str(k.value) if isinstance(k, yaml.ScalarNode) else str(k)
            at = (*key, name)
            key_line = k.start_mark.line + 1
            problem = _key_problem(k)
            if problem is not None:
                fail(at, key_line, problem)
            if name in seen:
                fail(at, key_line, f"duplicate key {name!r}")
            seen.add(name)
            lines[at] = key_line
            _walk(v, at, lines, fail)
    elif isinstance(node, yaml.SequenceNode):
        for i, v in enumerate(node.value):
            _walk(v, (*key, i), lines, fail)


def _line_column(text: str, position: int) -> str:
    line = text.count("\n", 0, position) + 1
    column = position - (text.rfind("\n", 0, position) + 1) + 1
    return f"line {line}, column {column}"


def parse_yaml(
    text: str,
    path: str,
    error: type[InputFileError] = InputFileError,
    locate: Locate = _line_and_key,
    limits: YamlLimits = LIMITS,
) -> tuple[Any, Lines]:
    """Parse `text` (from `path`) with the safe loader; returns the data and the line of every key path.

    Raises `error` naming the file and the line on a YAML syntax error, a duplicate key, a value outside
    what the reader takes, or a text over `limits` (placed by `locate` where a key path is known, so each
    file kind keeps its own way of naming a field). An empty document is None.
    """
    if len(text) > limits.max_bytes:
        raise error(path, "", f"too large: {len(text)} characters, at most {limits.max_bytes}")

    def fail(at: PathKey, line: int, message: str) -> None:
        raise error(path, locate(at, line), message)

    bad = _NOT_TEXT.search(text)
    if bad is not None:  # raw in the file, or from the browser's text
        raise error(path, _line_column(text, bad.start()), _not_text(bad.group()))
    loader: _Loader | None = None
    try:
        loader = _Loader(text, limits)
        node = loader.get_single_node()
        if node is None:
            return None, {}
        lines: Lines = {}
        _walk(node, (), lines, fail)
        data = loader.construct_document(node)
    except _Refused as exc:
        raise error(path, f"line {exc.mark.line + 1}, column {exc.mark.column + 1}", exc.message) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = str(exc.problem or exc.context)
        if "nesting depth" in problem:  # libyaml's own limit (1000), met while it scans ahead of ours
            raise error(path, where, f"nested deeper than {limits.max_depth} levels") from None
        raise error(path, where, f"YAML syntax error: {problem}") from None
    except yaml.YAMLError as exc:
        raise error(path, "", f"YAML error: {exc}") from None
    finally:
        if loader is not None:
            loader.dispose()
    return data, lines


def decode_text(raw: bytes, path: str, error: type[InputFileError] = InputFileError) -> str:
    """UTF-8 bytes as text; anything else is an `error` at the line and column of the first bad byte."""
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        before = raw[: exc.start].decode("utf-8", errors="replace")
        where = _line_column(before, len(before))
        raise error(path, where, f"not UTF-8 text (byte 0x{raw[exc.start]:02x})") from None


def read_text(
    path: str | Path, error: type[InputFileError] = InputFileError, limits: YamlLimits = LIMITS
) -> str:
    """The UTF-8 text of the file at `path`, at most `limits.max_bytes` long; an `error` otherwise."""
    name = str(path)
    try:
        raw = read_limited(path, limits.max_bytes)
    except UnreadableFileError as exc:
        raise error(name, "", exc.reason) from None
    return decode_text(raw, name, error)


def read_yaml(
    path: str | Path,
    error: type[InputFileError] = InputFileError,
    locate: Locate = _line_and_key,
    limits: YamlLimits = LIMITS,
) -> tuple[Any, Lines]:
    """`parse_yaml` of the file at `path`, read once within `limits`; a missing, unreadable or too large
    file (or a symlink to one, or to a device) is an `error` too."""
    return parse_yaml(read_text(path, error, limits), str(path), error, locate, limits)


def line_of(lines: Lines, key: PathKey) -> int | None:
    """The line of `key`, or of its nearest enclosing key that has one."""
    k = tuple(key)
    while k:
        if k in lines:
            return lines[k]
        k = k[:-1]
    return lines.get(())
