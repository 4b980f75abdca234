"""The gateway to PyYAML: a spec file (YAML, or JSON, which YAML reads too) as a tree of
values that each know where they were written, so that every error names file:line:col.

PyYAML's composer gives the node tree with its marks; scalars are resolved by its safe
constructor (so `1`, `1.5`, `true`, `paper` are an int, a float, a bool and a str as in
any YAML reader). Mappings with a repeated key are an error at the second one.
"""
import yaml


class SpecError(ValueError):
    """A bad spec: the message starts with file:line:col."""


class Located:
    """A value from the spec and where it was written. `value` is a dict of str -> Located,
    a list of Located, or a plain scalar (str, int, float, bool, None)."""

    __slots__ = ("value", "where", "key_where")

    def __init__(self, value, where, key_where=None):
        self.value = value
        self.where = where
        self.key_where = key_where or {}  # a mapping's keys: {key: where it is written}

    def key(self, name):
        """A mapping's key `name` as a Located str at the key's place."""
        return Located(name, self.key_where.get(name, self.where))

    def error(self, message):
        return SpecError(f"{self.where}: {message}")

    def plain(self):
        """The value with every position dropped (dicts, lists and scalars)."""
        if isinstance(self.value, dict):
            return {k: v.plain() for k, v in self.value.items()}
        if isinstance(self.value, list):
            return [v.plain() for v in self.value]
        return self.value


def _where(name, mark):
    return f"{name}:{mark.line + 1}:{mark.column + 1}"


def _convert(node, name, constructor):
    where = _where(name, node.start_mark)
    if isinstance(node, yaml.MappingNode):
        out, key_where = {}, {}
        for key_node, value_node in node.value:
            key = _convert(key_node, name, constructor)
            if not isinstance(key.value, str):
                raise key.error(f"a key must be a name, not {key.value!r}")
            if key.value in out:
                raise key.error(f"'{key.value}' is given twice")
            out[key.value] = _convert(value_node, name, constructor)
            key_where[key.value] = key.where
        return Located(out, where, key_where)
    if isinstance(node, yaml.SequenceNode):
        return Located([_convert(n, name, constructor) for n in node.value], where)
    return Located(constructor.construct_object(node), where)


def read_spec_text(text, name):
    """The spec in `text` (named `name` in messages) as a Located tree; SpecError for text
    that is not YAML or JSON."""
    try:
        loader = yaml.SafeLoader(text)
        try:
            node = loader.get_single_node()
            if node is None:
                raise SpecError(f"{name}:1:1: the spec is empty")
            return _convert(node, name, loader)
        finally:
            loader.dispose()
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        where = _where(name, mark) if mark else f"{name}:1:1"
        raise SpecError(f"{where}: {e.problem or e.context}") from None
    except yaml.YAMLError as e:
        raise SpecError(f"{name}:1:1: {e}") from None
