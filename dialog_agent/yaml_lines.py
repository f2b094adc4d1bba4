"""The line of a key in a YAML file, from the node tree `bounded_io.load_yaml` returns, so
that a hand-written file's errors say `file:line:` (stories, domain files)."""
from __future__ import annotations

import yaml


def line_of(root: yaml.Node | None, *keys: str | int) -> int:
    """The 1-based line of the deepest of `keys` (mapping keys, list indexes) found under
    `root`; the line of the root when the first key is missing, 0 without a tree."""
    node = root
    line = node.start_mark.line + 1 if node is not None else 0
    for key in keys:
        child = None
        if isinstance(node, yaml.MappingNode):
            for key_node, value_node in node.value:
                if key_node.value == key:
                    child = value_node
                    line = key_node.start_mark.line + 1
                    break
        elif isinstance(node, yaml.SequenceNode) and isinstance(key, int):
            if 0 <= key < len(node.value):
                child = node.value[key]
                line = child.start_mark.line + 1
        if child is None:
            break
        node = child
    return line
