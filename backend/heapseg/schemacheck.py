"""JSON Schema validation of documents read from YAML: JSON's numbers, not Python's.

YAML has infinities and NaN, and jsonschema takes any Python float as a ``number``: NaN then passes every
range check (each comparison with it is false), so ``duration: .nan`` would reach the simulation. A number
here is finite and not a boolean; an ``integer`` is written as one (3, not 3.0). Both file kinds validate
through `validator_for`.
"""

from __future__ import annotations

import math
from typing import Any

import jsonschema


def is_number(_: Any, value: Any) -> bool:
    """JSON's numbers: no booleans, and no infinity or NaN (which YAML has and JSON has not)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return False
    return isinstance(value, int) or math.isfinite(value)


def is_integer(_: Any, value: Any) -> bool:
    """Whole numbers written as such: 3, not 3.0 (JSON Schema's own check would take 3.0)."""
    return isinstance(value, int) and not isinstance(value, bool)


_Validator = jsonschema.validators.extend(
    jsonschema.Draft202012Validator,
    type_checker=jsonschema.Draft202012Validator.TYPE_CHECKER.redefine_many(
        {"number": is_number, "integer": is_integer}
    ),
)


def validator_for(schema: dict[str, Any]) -> Any:
    """A draft 2020-12 validator of `schema` with JSON's numbers."""
    return _Validator(schema)
