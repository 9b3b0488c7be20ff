"""The bounds of the guard language: a guard past one is a GuardError, raised before the work it would cost.

A guard comes from a user's file (or the workbench's editor), so its size is hostile until checked. The text
is measured before it is tokenized, every token before it is converted, and the parser counts nesting and
operands as it goes. Parsing, checking and evaluating then work on at most `MAX_GUARD_CHARS` characters, and
the tree is at most `MAX_OPERANDS + MAX_DEPTH` nodes deep, far below Python's recursion limit.
The shipped strategies' guards have at most 91 characters, 4 operands and 1 level of nesting.
"""

from __future__ import annotations

from typing import Final

MAX_GUARD_CHARS: Final = 1000
"""Characters in one guard (10x the longest shipped); longer text is refused before it is tokenized."""

MAX_TOKEN_CHARS: Final = 64
"""Characters in one name, string or number token: longer than any state, input or outcome name."""

MAX_DEPTH: Final = 32
"""Nesting levels: each open parenthesis, `[list]`, call, `not` and unary `-` is one level."""

MAX_OPERANDS: Final = 64
"""Operands (literals, `[lists]`, names and calls) in one guard; a longer condition wants two transitions."""

MAX_NUMBER: Final = 10**15
"""Largest magnitude of an integer literal: no count reaches it, and it is exact as a float (below 2**53).
Float literals must be finite and not round a nonzero value to zero."""
