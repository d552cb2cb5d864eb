"""Which keys are valid where: walks the task-file models along a YAML path.

Used to give "did you mean" hints for unknown keys and to check ``--set`` paths before
validation. Discriminated unions (objects and faults, by ``kind``) are resolved with the
data actually present at that path.
"""

from __future__ import annotations

import types
import typing
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Union

from pydantic import BaseModel

from csgc.spec.diagnostics import YamlPath
from csgc.spec.models import TaskFile


@dataclass(frozen=True)
class Shape:
    """What a YAML path may hold.

    kind: ``"model"`` (fixed keys: ``models`` are the candidate classes, one unless a
    discriminated union could not be resolved), ``"dict"`` (free names -> ``item``),
    ``"list"`` (index -> ``item``), ``"tuple"`` (``size`` numbers) or ``"scalar"``.
    """

    kind: str
    models: tuple[type[BaseModel], ...] = ()
    item: Any = None
    size: int = 0

    def field_names(self) -> list[str]:
        """Valid keys of a model mapping (the union of the candidates' fields)."""
        names: dict[str, None] = {}
        for model in self.models:
            names.update(dict.fromkeys(model.model_fields))
        return list(names)


def _strip(annotation: Any) -> Any:
    """Remove Annotated[...] and Optional[...] wrappers."""
    while True:
        origin = typing.get_origin(annotation)
        if origin is typing.Annotated:
            annotation = typing.get_args(annotation)[0]
            continue
        if origin in (Union, types.UnionType):
            args = [a for a in typing.get_args(annotation) if a is not type(None)]
            if len(args) == 1:
                annotation = args[0]
                continue
        return annotation


def shape_of(annotation: Any, data: Any) -> Shape:
    """The :class:`Shape` of ``annotation`` given the ``data`` found there (may be None)."""
    annotation = _strip(annotation)
    origin = typing.get_origin(annotation)
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return Shape("model", (annotation,))
    if origin in (Union, types.UnionType):
        members = [a for a in (_strip(m) for m in typing.get_args(annotation))
                   if isinstance(a, type) and issubclass(a, BaseModel)]
        kind = data.get("kind") if isinstance(data, dict) else None
        for member in members:
            field = member.model_fields.get("kind")
            if field is not None and kind in typing.get_args(field.annotation):
                return Shape("model", (member,))
        return Shape("model", tuple(members)) if members else Shape("scalar")
    if origin is list:
        return Shape("list", item=typing.get_args(annotation)[0])
    if origin is dict:
        return Shape("dict", item=typing.get_args(annotation)[1])
    if origin is tuple:
        return Shape("tuple", item=float, size=len(typing.get_args(annotation)))
    return Shape("scalar")


def child_annotation(shape: Shape, element: str | int) -> Any | None:
    """Annotation of ``element`` inside a node of ``shape`` (None if it does not exist)."""
    if shape.kind == "model":
        for model in shape.models:
            field = model.model_fields.get(element) if isinstance(element, str) else None
            if field is not None:
                return field.annotation
        return None
    if shape.kind == "dict":
        return shape.item if isinstance(element, str) else None
    if shape.kind in ("list", "tuple"):
        return shape.item if isinstance(element, int) else None
    return None


def shape_at(path: Sequence[str | int], data: Any, root: Any = TaskFile) -> Shape | None:
    """The shape of the node at ``path`` in a task file, or None if the path is invalid.

    ``data`` is the whole (raw) document, used to resolve ``kind`` unions on the way.
    """
    annotation = root
    node = data
    for element in path:
        shape = shape_of(annotation, node)
        annotation = child_annotation(shape, element)
        if annotation is None:
            return None
        if isinstance(node, dict):
            node = node.get(element)
        elif isinstance(node, list) and isinstance(element, int) and 0 <= element < len(node):
            node = node[element]
        else:
            node = None
    return shape_of(annotation, node)


def known_keys_at(path: YamlPath, data: Any) -> list[str]:
    """Valid keys of the mapping at ``path`` ([] if it is not a fixed-key mapping)."""
    shape = shape_at(path, data)
    return shape.field_names() if shape is not None and shape.kind == "model" else []
