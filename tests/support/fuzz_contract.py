"""The contract every input fuzz test checks, how the fuzz tests run, and how they break files (imported by
tests/test_fuzz_*.py).

An input either loads, or raises the one documented error of its surface, whose message is a single printable
line that names the culprit: the file (or option) first, then the key inside it. A case breaks a file by editing
its parsed document (:func:`mutate`) or its bytes (:func:`damage`), as :data:`damages` draws. The folder the
cases write their files to is the ``scratch`` fixture of tests/conftest.py.
"""

from __future__ import annotations

import copy
import json
import math
from collections import Counter

import yaml
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from qsdc_ros.schema.quantities import UNITS

#: cases each fuzz test must have run; hypothesis may stop short of max_examples, so each test counts its own
CASES = 2000
#: seeded (derandomized: the same cases every run), no example database, no deadline on a loaded machine
FUZZ = settings(max_examples=CASES, derandomize=True, database=None, deadline=None,
                suppress_health_check=list(HealthCheck))


def assert_one_line(message: str) -> None:
    """``message`` is one line of printable text (no newline, no control character)."""
    assert message and message.isprintable(), repr(message)


def has_key(doc, key: str) -> bool:
    """True when the parsed YAML document ``doc`` has the key path ``key``, as the scenario reader names keys in
    messages: ``a.b`` inside a mapping, ``a[3]`` inside a list, ``""`` for the document itself."""
    from qsdc_ros.schema.errors import one_line

    if key == "":
        return True
    if isinstance(doc, list) and key.startswith("["):
        index, _, rest = key[1:].partition("]")
        return index.isdigit() and int(index) < len(doc) and has_key(doc[int(index)], rest.removeprefix("."))
    if isinstance(doc, dict):
        for name, value in doc.items():
            name = one_line(name)
            rest = key[len(name):]
            if key.startswith(name) and (rest == "" or rest[0] in ".[") and has_key(value, rest.removeprefix(".")):
                return True
    return False


def assert_names_the_culprit(exc, docs) -> None:
    """A ScenarioError (or PlanError) ``exc`` is one line naming a file of ``docs`` (source -> its parsed document,
    or None when it does not parse) or an option of ``docs``, and a key that the document has, or a missing key
    whose mapping it has."""
    text = str(exc)
    assert_one_line(text)
    assert exc.source in docs, (exc.source, sorted(docs))
    assert text.startswith(f"{exc.source}: "), text
    if exc.key and isinstance(docs[exc.source], (dict, list)):
        doc, parent = docs[exc.source], exc.key.rsplit(".", 1)[0] if "." in exc.key else ""
        assert has_key(doc, exc.key) or (exc.problem.startswith("missing key") and has_key(doc, parent)), text


class Documents(dict):
    """source -> parsed YAML document (None where it does not parse), parsed when first asked for."""

    def __init__(self, base: dict, written: dict):
        super().__init__(base)
        self.update(dict.fromkeys(written))
        self.written = written  # source -> (bytes, parsed document or None to parse)

    def __getitem__(self, source):
        if source in self.written:
            data, doc = self.written[source]
            if doc is None:
                import yaml

                try:
                    doc = yaml.load(data.decode("utf-8"), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
                except (UnicodeDecodeError, yaml.YAMLError):
                    doc = None
            return doc
        return super().__getitem__(source)


class Tally(Counter):
    """How the cases of one fuzz test ended (``loaded``, ``error``, ...); ``cases`` is their number."""

    @property
    def cases(self) -> int:
        return sum(self.values())


# --- values a key may be given instead of its own ------------------------------------------------------------
# Drawn from fixed pools (hypothesis draws an index): a drawn number or text costs ten times more, and the suite's
# budget is seconds. The pools hold what a user gets wrong: types, signs, units, NaN, infinities, garbage.
NUMBERS = [0, 1, -1, 2, 3, 5, 16, 100, 10 ** 6, 10 ** 30, 10 ** 400, 0.5, -0.0, 1e-300, 1e300, math.nan, math.inf,
           -math.inf, 7, -5, 0.001]
QUANTITIES = [f"{x} {u}" for x in (0, -1, 1, 0.001, 1e-300, 1e300, 1e400, "nan", 3) for u in
              [*sorted(UNITS), "parsec", "", "s s"]]
WORDS = ["", "qsdc", "qdc", "dapi", "three-node", "phase", "ac", "dc", "ac-ring", "phase-ring", "eve", "mixing",
         "load_step", "disconnect", "reconnect", "droop_change", "ac-networked-microgrid", "dc-microgrid",
         "missing.yaml", "/", "first-order", "exact", "bb84", "pre-shared", "1>2", "a\nb", "\x00", "\u2028", "é",
         "ders", "x" * 200]
SCALARS = NUMBERS + QUANTITIES + WORDS + [True, False, None]
JUNK = [*SCALARS, [], [1, 2], [1], ["1 s"], [[1, 2]], [None], {}, {"type": "mixing"}, {"at": "1 s", "bus": 1},
        {1: {"bus": 1}}, {"from": 1, "to": 1}, [{"type": "load_step", "at": "1 s", "bus": 99, "power": "1 kW"}]]
#: what an edit does at its node (``keep`` leaves it: a case makes one to three edits)
EDITS = ["replace", "replace", "tweak", "delete", "add", "wrap", "keep"]
#: one edit, drawn as one number: which node of the document (an index into its nodes), what to do there, and
#: the new value; the first edit of a case changes something
NODES = 1000
edit = st.sampled_from(range(NODES * len(EDITS) * len(JUNK))).map(
    lambda n: (n % NODES, EDITS[n // NODES % len(EDITS)], JUNK[n // NODES // len(EDITS)]))
edits = st.tuples(edit.map(lambda e: e if e[1] != "keep" else (e[0], "replace", e[2])), edit, edit)


def _nodes(doc, path=()):
    out = [path]
    items = doc.items() if isinstance(doc, dict) else enumerate(doc) if isinstance(doc, list) else ()
    for key, value in items:
        out += _nodes(value, (*path, key))
    return out


def _tweak(value, new):
    """A near miss: a quantity's unit with another number (``new``, or -1), or else ``new``."""
    if isinstance(value, str) and " " in value:
        number = new if isinstance(new, (int, float)) and not isinstance(new, bool) else -1
        return f"{number} {value.split(' ', 1)[1]}"
    return new


#: id -> (a base document, held so that its id stays its own; its nodes), for the first edit of each case
_BASE_NODES: dict[int, tuple[object, list]] = {}


def mutate(doc, changes):
    """``doc`` with ``changes`` applied, each at the node its index picks among the nodes the document has then.

    ``doc`` stays as it is (a base document, shared by the cases): the containers on the path of an edit are
    copied, the rest is shared with it.
    """
    for k, (index, how, value) in enumerate(changes):
        if how == "keep":
            continue
        if k == 0:
            nodes = _BASE_NODES.setdefault(id(doc), (doc, _nodes(doc)[1:]))[1]
        else:
            nodes = _nodes(doc)[1:]
        if not nodes:
            return copy.deepcopy(value)
        path = nodes[index % len(nodes)]
        doc = parent = copy.copy(doc)
        for key in path[:-1]:
            parent[key] = copy.copy(parent[key])
            parent = parent[key]
        key, value = path[-1], copy.deepcopy(value)  # the pools' values stay as they are
        if how == "replace":
            parent[key] = value
        elif how == "tweak":
            parent[key] = _tweak(parent[key], value)
        elif how == "delete":
            del parent[key]
        elif how == "add" and isinstance(parent, dict):
            parent["typo" if isinstance(value, (list, dict)) else str(value)[:8]] = value
        else:
            parent[key] = [parent[key]]
    return doc


def dump(doc) -> bytes:
    """``doc`` as yaml.dump writes it (block style)."""
    return yaml.dump(doc, Dumper=getattr(yaml, "CSafeDumper", yaml.SafeDumper), allow_unicode=True).encode()


def _scalar(value) -> str:
    if value is None or isinstance(value, bool):
        return {None: "null", True: "true", False: "false"}[value]
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            return ".nan" if math.isnan(value) else ".inf" if value > 0 else "-.inf"
        text = repr(value)  # YAML 1.1 reads a float only with a point, and a sign in its exponent
        mantissa, e, exponent = text.partition("e")
        return (mantissa if "." in mantissa else mantissa + ".0") + (e + ("+" if exponent[0] != "-" else "") +
                                                                    exponent.lstrip("+") if e else "")
    return json.dumps(value)  # a JSON string is a YAML double-quoted one


def flow_yaml(doc) -> bytes:
    """``doc`` as one line of flow-style YAML: what yaml.dump writes, read back the same, ten times faster (its
    representer asks a regex of every scalar how YAML would read it)."""
    def emit(node) -> str:
        if isinstance(node, dict):
            return "{" + ", ".join(f"{emit(k)}: {emit(v)}" for k, v in node.items()) + "}"
        if isinstance(node, list):
            return "[" + ", ".join(emit(v) for v in node) + "]"
        return _scalar(node)
    return (emit(doc) + "\n").encode()


#: id -> (a base document, held so that its id stays its own; its yaml.dump)
_DUMPED: dict[int, tuple[object, bytes]] = {}


def dumped(doc) -> bytes:
    """``yaml.dump`` of a base document (never changed: cases change copies), computed once."""
    if id(doc) not in _DUMPED:
        _DUMPED[id(doc)] = (doc, dump(doc))
    return _DUMPED[id(doc)][1]


#: byte-level damage: up to three (position in per mille of the length, new bytes); where to cut, if at all
BYTES = [b"", b"\x00", b"\xff", b"\xff\xfe", b"\n", b":", b"- ", b"[", b"{", b"\t", b"\"", b"&a", b"*a", b"!!", b"%",
         b"\x00\x00\x00\x00", b"\xc3", b"\x85", b"1e400", b"---\n"]
byte_edits = st.tuples(*[st.sampled_from(range(1000 * len(BYTES))).map(lambda n: (n % 1000, BYTES[n // 1000]))] * 3)
cuts = st.sampled_from([None] * 4 + list(range(0, 1000, 7)))


#: what a case does to its file: edits of the parsed document, or damage to its bytes
damages = st.one_of(edits.map(lambda e: ("edit", e)), st.tuples(byte_edits, cuts).map(lambda b: ("bytes", b)))


def broken(doc, how) -> tuple[bytes, object]:
    """The bytes of ``doc`` broken as ``how`` (drawn from :data:`damages`) says, and the document they hold (None
    when they were damaged as bytes: parse them to know)."""
    kind, what = how
    if kind == "edit":
        doc = mutate(doc, what)
        return flow_yaml(doc), doc
    return damage(dumped(doc), *what), None


def damage(data: bytes, edits, cut) -> bytes:
    """``data`` with ``edits`` (per mille of the length, new bytes) written over it, then cut at ``cut`` per
    mille (None: not cut)."""
    out = bytearray(data)
    for where, new in edits:
        k = where * len(out) // 1000
        out[k:k + len(new)] = new
    return bytes(out[:cut * len(out) // 1000] if cut is not None else out)
