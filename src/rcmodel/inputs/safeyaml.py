"""Bounded, strict reading of input files: athlete files, parameter sets and strength tables.

Every input file is read in bounded time and memory, whatever it holds:

* :func:`read_bounded` opens without blocking (a FIFO or a device such as ``/dev/zero`` is refused
  before a byte is read), accepts regular files only and reads at most ``max_bytes``;
* :func:`load` parses YAML with the YAML 1.2 core schema (an explicit resolver, below), refuses
  duplicate keys, nesting deeper than :data:`MAX_DEPTH` levels and alias expansion beyond
  :data:`MAX_NODES` nodes ("billion laughs"), and builds only plain data (mappings, lists, text,
  numbers, booleans, null: no other tag).

YAML 1.2 core schema, as opposed to PyYAML's YAML 1.1 default (YAML 1.2.2 spec, sec. 10.3):
``6e1`` is the number 60 (1.1: text), ``4:10`` is text (1.1: 250, base 60), ``1_000`` is text,
``010`` is 10 (1.1: octal 8), ``0o17`` and ``0x1f`` are integers, ``yes``/``no``/``on``/``off`` are
text, ``.inf`` and ``.nan`` are floats (refused later by every numeric field). Every refusal is an
:class:`~rcmodel.errors.InputError` with a one-line message naming the file (and the line).
"""

from __future__ import annotations

import os
import re
import reprlib
import stat
from pathlib import Path
from typing import Any

import yaml
from yaml.composer import Composer
from yaml.constructor import ConstructorError, SafeConstructor
from yaml.nodes import MappingNode, ScalarNode, SequenceNode
from yaml.parser import Parser
from yaml.reader import Reader
from yaml.resolver import BaseResolver
from yaml.scanner import Scanner

from rcmodel.errors import InputError

#: Largest YAML input file [bytes]; the package's athlete files and parameter sets are ~2 kB.
MAX_YAML_BYTES = 64 * 1024
#: Deepest nesting of mappings and lists (an athlete file needs 4: file, section, field, pair).
MAX_DEPTH = 20
#: Most nodes of the document once every alias is expanded (an athlete file has ~40).
MAX_NODES = 10_000
#: Longest echo of a value inside an error message [characters].
SHOW_CHARS = 60

_show_repr = reprlib.Repr()
_show_repr.maxstring = SHOW_CHARS
_show_repr.maxother = SHOW_CHARS
_show_repr.maxlong = SHOW_CHARS
_show_repr.maxlist = _show_repr.maxtuple = _show_repr.maxdict = 4
_show_repr.maxlevel = 2


def show(value: Any, limit: int = SHOW_CHARS) -> str:
    """``repr(value)`` cut to about ``limit`` characters, in bounded time for any value.

    Examples
    --------
    >>> len(show("x" * 500))
    60
    >>> show(250.0)
    '250.0'
    """
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 200:
        text = f"an integer of about {int(value.bit_length() * 0.30103) + 1} digits"
        return text
    text = _show_repr.repr(value)
    text = text.replace("\n", "\\n").replace("\r", "\\r")
    return text if len(text) <= limit + 5 else text[:limit] + "..."


def show_path(path: str | Path, limit: int = 100) -> str:
    """A path for a message: control characters escaped, a long one cut in the middle."""
    text = "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(path))
    return text if len(text) <= limit else text[:40] + "..." + text[-(limit - 43):]


def read_bounded(path: str | Path, max_bytes: int, what: str = "file") -> str:
    """The UTF-8 text of a regular file of at most ``max_bytes`` bytes, or a one-line InputError.

    The file is opened non-blocking and checked with ``fstat`` before any read: folders, devices
    and FIFOs are refused, and at most ``max_bytes + 1`` bytes are ever read (a file growing
    while it is read is refused too).
    """
    where = show_path(path)
    path = Path(path)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise InputError(f"{where}: {what} not found") from None
    except (OSError, ValueError) as exc:  # ValueError: a NUL byte in the path
        reason = getattr(exc, "strerror", None) or str(exc)
        raise InputError(f"{where}: cannot read the {what} ({reason})") from None
    try:
        mode = os.fstat(fd)
        if not stat.S_ISREG(mode.st_mode):
            kind = "a folder" if stat.S_ISDIR(mode.st_mode) else "a device, pipe or socket"
            raise InputError(f"{where}: is {kind}, not a regular file; the {what} must be a file")
        if mode.st_size > max_bytes:
            raise InputError(f"{where}: {mode.st_size} bytes; allowed at most {max_bytes} bytes "
                             f"for the {what}")
        chunks, size = [], 0
        while size <= max_bytes:
            chunk = os.read(fd, max_bytes + 1 - size)
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    except OSError as exc:
        raise InputError(f"{where}: cannot read the {what} ({exc.strerror})") from None
    finally:
        os.close(fd)
    if size > max_bytes:
        raise InputError(f"{where}: more than {max_bytes} bytes; allowed at most {max_bytes} "
                         f"bytes for the {what}")
    data = b"".join(chunks)
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise InputError(f"{where}: not UTF-8 text (byte {exc.start + 1}, line {line}); "
                         f"the {what} must be UTF-8") from None


# --------------------------------------------------------------------------------------------
# YAML 1.2 core schema (yaml.org/spec/1.2.2, sec. 10.3.2), as an explicit resolver
# --------------------------------------------------------------------------------------------

class _Resolver(BaseResolver):
    """Implicit tags of the YAML 1.2 core schema only (no sexagesimal, no yes/no, no merge)."""


_INT = re.compile(r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$")
_FLOAT = re.compile(r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
                    r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$")
_BOOL = {"true": True, "True": True, "TRUE": True, "false": False, "False": False, "FALSE": False}
_NULL = re.compile(r"^(?:~|null|Null|NULL|)$")

# order matters: the first matching resolver wins, so integers before floats
_Resolver.add_implicit_resolver("tag:yaml.org,2002:bool",
                                re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF"))
_Resolver.add_implicit_resolver("tag:yaml.org,2002:int", _INT, list("-+0123456789"))
_Resolver.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT, list("-+0123456789."))
_Resolver.add_implicit_resolver("tag:yaml.org,2002:null", _NULL, ["~", "n", "N", ""])


class _Refused(Exception):
    """A structural refusal inside the loader (turned into an InputError naming the file)."""

    def __init__(self, message: str, node=None, mark=None, tail: str = ""):
        mark = mark if mark is not None else getattr(node, "start_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        super().__init__(f"{message}{where}{tail}")


class _Constructor(SafeConstructor):
    """Plain data only: map, seq, str, int, float, bool, null; duplicate keys refused."""

    yaml_constructors: dict = {}
    yaml_multi_constructors: dict = {}

    def flatten_mapping(self, node):  # no YAML 1.1 merge keys ("<<" is ordinary text)
        return None

    def construct_mapping(self, node, deep=False):
        if not isinstance(node, MappingNode):
            raise ConstructorError(None, None, f"expected a mapping, found a {node.id}",
                                   node.start_mark)
        mapping: dict = {}
        first: dict = {}
        for key_node, value_node in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                hash(key)
            except TypeError:
                raise _Refused("a key that is a list or mapping", key_node) from None
            if key in mapping:
                field = _dotted(self._root, node, key)
                raise _Refused(f"duplicate key '{_short(field)}'", key_node,
                               tail=f" (first at line {first[key] + 1}); every key may appear once")
            first[key] = key_node.start_mark.line
            mapping[key] = self.construct_object(value_node, deep=deep)
        return mapping

    def construct_core_int(self, node):
        text = self.construct_scalar(node)
        if not _INT.match(text):
            raise _Refused(f"!!int {show(text)}: not a YAML 1.2 integer", node)
        sign, body = (-1, text[1:]) if text[0] == "-" else (1, text.lstrip("+"))
        if body.startswith(("0o", "0x")):
            if len(body) > 1000:
                raise _Refused(f"an integer of {len(body)} digits", node)
            return sign * int(body[2:], 8 if body[1] == "o" else 16)
        if len(body) > 4000:  # past Python's int digit limit (4300): read it the way floats are
            return float(text)
        return sign * int(body)

    def construct_core_float(self, node):
        text = self.construct_scalar(node)
        low = text.lower()
        if low in (".inf", "+.inf", "-.inf"):
            return float("-inf") if low.startswith("-") else float("inf")
        if low == ".nan":
            return float("nan")
        if not (_FLOAT.match(text) or _INT.match(text)) or text.startswith(("0o", "0x")):
            raise _Refused(f"!!float {show(text)}: not a YAML 1.2 number", node)
        return float(text)

    def construct_core_bool(self, node):
        text = self.construct_scalar(node)
        if text not in _BOOL:
            raise _Refused(f"!!bool {show(text)}: allowed true or false", node)
        return _BOOL[text]

    def construct_core_null(self, node):
        text = self.construct_scalar(node)
        if not _NULL.match(text):
            raise _Refused(f"!!null {show(text)}: allowed null, ~ or nothing", node)
        return None

    def construct_other(self, node):
        tag = str(node.tag).replace("tag:yaml.org,2002:", "!!")
        raise _Refused(f"tag {show(tag)} is not allowed (plain data only: mappings, lists, "
                       "text, numbers, true/false, null)", node)


_Constructor.add_constructor("tag:yaml.org,2002:map", SafeConstructor.construct_yaml_map)
_Constructor.add_constructor("tag:yaml.org,2002:seq", SafeConstructor.construct_yaml_seq)
_Constructor.add_constructor("tag:yaml.org,2002:str", SafeConstructor.construct_yaml_str)
_Constructor.add_constructor("tag:yaml.org,2002:int", _Constructor.construct_core_int)
_Constructor.add_constructor("tag:yaml.org,2002:float", _Constructor.construct_core_float)
_Constructor.add_constructor("tag:yaml.org,2002:bool", _Constructor.construct_core_bool)
_Constructor.add_constructor("tag:yaml.org,2002:null", _Constructor.construct_core_null)
_Constructor.add_constructor(None, _Constructor.construct_other)


class _Composer(Composer):
    """The composer with a nesting limit (it recurses once per level)."""

    _depth = 0

    def compose_node(self, parent, index):
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise _Refused(f"nested deeper than {MAX_DEPTH} levels",
                               mark=self.peek_event().start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


class _Loader(Reader, Scanner, Parser, _Composer, _Constructor, _Resolver):
    def __init__(self, stream):
        Reader.__init__(self, stream)
        Scanner.__init__(self)
        Parser.__init__(self)
        _Composer.__init__(self)
        _Constructor.__init__(self)
        _Resolver.__init__(self)
        self._root = None


def _children(node):
    if isinstance(node, SequenceNode):
        return node.value
    if isinstance(node, MappingNode):
        return [n for pair in node.value for n in pair]
    return ()


def _measure(root) -> None:
    """Refuse a document whose alias expansion exceeds MAX_NODES nodes or MAX_DEPTH levels.

    Iterative post-order walk of the composed graph; every node is measured once (aliases share
    nodes), so the walk costs the file's size, not its expansion. A node that contains itself
    (``&a [*a]``) is refused as a recursive alias.
    """
    size: dict[int, int] = {}
    depth: dict[int, int] = {}
    open_: set[int] = set()
    stack = [(root, False)]
    while stack:
        node, done = stack.pop()
        key = id(node)
        if done:
            open_.discard(key)
            kids = _children(node)
            size[key] = 1 + sum(size[id(c)] for c in kids)
            depth[key] = 1 + max((depth[id(c)] for c in kids), default=0)
            if size[key] > MAX_NODES:
                raise _Refused(f"more than {MAX_NODES} values once aliases are expanded "
                               "(an athlete file has fewer than 100)", node)
            if depth[key] > MAX_DEPTH:
                raise _Refused(f"aliases nest deeper than {MAX_DEPTH} levels", node)
            continue
        if key in size:
            continue
        if key in open_:
            raise _Refused("a recursive alias (a node that contains itself)", node)
        open_.add(key)
        stack.append((node, True))
        stack.extend((c, False) for c in reversed(_children(node)) if id(c) not in size)


def _short(text: str) -> str:
    return text if len(text) <= SHOW_CHARS else text[:SHOW_CHARS] + "..."


def _dotted(root, target, key) -> str:
    """Dotted name of ``key`` inside mapping node ``target`` (for the duplicate-key message)."""
    trail = []
    stack = [(root, [])]
    seen = set()
    while stack:
        node, names = stack.pop()
        if node is target:
            trail = names
            break
        if id(node) in seen or not isinstance(node, MappingNode):
            continue
        seen.add(id(node))
        for k, v in node.value:
            name = k.value if isinstance(k, ScalarNode) else "?"
            stack.append((v, [*names, str(name)]))
    return ".".join([*trail, str(key)])


def loads(text: str, origin: str = "<text>") -> Any:
    """Parse YAML text under the rules of this module (see the module docstring)."""
    loader = None
    try:
        loader = _Loader(text)
        root = loader.get_single_node()
        if root is None:
            return None
        loader._root = root
        _measure(root)
        return loader.construct_document(root)
    except _Refused as exc:
        raise InputError(f"{origin}: not valid YAML: {exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        parts = [str(p) for p in (getattr(exc, "context", None), getattr(exc, "problem", None)) if p]
        detail = f": {_short(' '.join(parts))}" if parts else ""
        raise InputError(f"{origin}: not valid YAML{where}{detail}") from None
    except RecursionError:
        raise InputError(f"{origin}: not valid YAML: nested too deeply") from None
    finally:
        if loader is not None:
            loader.dispose()


def load(path: str | Path, what: str = "file", max_bytes: int = MAX_YAML_BYTES) -> Any:
    """Read and parse a YAML input file: :func:`read_bounded`, then :func:`loads`."""
    return loads(read_bounded(path, max_bytes, what), origin=show_path(path))
