"""ragmop.Case: a case document held as a dict, validated by the C++ case loader."""

import copy
import json
import math

from . import _core
from ._errors import ValidationError


# Placeholders of non-finite numbers while json.dumps writes the rest: whole string
# values framed by NUL characters, which no case key takes.
_INF, _NEG_INF, _NAN = "\u0000+inf\u0000", "\u0000-inf\u0000", "\u0000nan\u0000"
_INF_QUOTED, _NEG_INF_QUOTED, _NAN_QUOTED = (json.dumps(t) for t in (_INF, _NEG_INF, _NAN))


def _mark_non_finite(node):
    if isinstance(node, float) and not math.isfinite(node):
        return _NAN if math.isnan(node) else (_INF if node > 0 else _NEG_INF)
    if isinstance(node, dict):
        return {k: _mark_non_finite(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_mark_non_finite(v) for v in node]
    return node


def _unmark_non_finite(node):
    if isinstance(node, str):
        return {_INF: math.inf, _NEG_INF: -math.inf, _NAN: math.nan}.get(node, node)
    if isinstance(node, dict):
        return {k: _unmark_non_finite(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_unmark_non_finite(v) for v in node]
    return node


def _pointer_tokens(pointer):
    if pointer == "":
        return []
    if not pointer.startswith("/"):
        raise ValueError(f"{pointer!r} is not a JSON pointer (RFC 6901): it must be '' or start with '/'")
    return [t.replace("~1", "/").replace("~0", "~") for t in pointer[1:].split("/")]


class Case:
    """A RAGMOP case (configs/schema/case-format.md).

    ``Case(dict)`` copies the document; ``Case.load(path)`` reads a case file as
    ``ragmop validate`` does. ``set(pointer, value)`` edits one value (RFC 6901 pointer;
    missing object keys on the way are created). ``validate()`` returns every problem as
    ``(pointer, message)``; ``simulate``/``run`` raise ``ValidationError`` with all of them.
    """

    def __init__(self, document):
        if isinstance(document, Case):
            document = document.to_dict()
        if not isinstance(document, dict):
            raise TypeError("Case(document): document must be a dict (a case's JSON object)")
        self._doc = copy.deepcopy(document)

    @classmethod
    def load(cls, path):
        return cls(_unmark_non_finite(json.loads(_core.load_json(str(path)))))

    def to_dict(self):
        return copy.deepcopy(self._doc)

    def to_json(self):
        """The document as JSON text for the C++ loader. A number that overflowed a double
        when the file was read (Python holds it as inf) is written back as 1e999, so the
        loader reports it at its pointer as `ragmop validate` does; a NaN (which JSON has
        no spelling for) stays NaN and makes the text unreadable, reported at the root."""
        text = json.dumps(_mark_non_finite(self._doc))
        return text.replace(_INF_QUOTED, "1e999").replace(_NEG_INF_QUOTED, "-1e999").replace(_NAN_QUOTED, "NaN")

    def get(self, pointer):
        node = self._doc
        for t in _pointer_tokens(pointer):
            node = node[int(t)] if isinstance(node, list) else node[t]
        return copy.deepcopy(node)

    def set(self, pointer, value):
        tokens = _pointer_tokens(pointer)
        if not tokens:
            raise ValueError("set(''): the whole document cannot be replaced; build a new Case")
        node = self._doc
        for t in tokens[:-1]:
            if isinstance(node, list):
                node = node[int(t)]
            else:
                node = node.setdefault(t, {})
        last = tokens[-1]
        value = copy.deepcopy(value)
        if isinstance(node, list):
            if last == "-":
                node.append(value)
            else:
                node[int(last)] = value
        else:
            node[last] = value
        return self

    def validate(self):
        return [(p, m) for p, m in _core.validate(self.to_json())]

    def check(self):
        """Raises ValidationError listing every problem; returns self when valid."""
        issues = self.validate()
        if issues:
            raise ValidationError(issues)
        return self

    @property
    def name(self):
        return self._doc.get("name")

    def __repr__(self):
        return f"ragmop.Case({self.name!r})"


def as_case(case):
    """A Case from a Case, a dict or a path."""
    if isinstance(case, Case):
        return case
    if isinstance(case, dict):
        return Case(case)
    return Case.load(case)
