"""Guard expressions: a tiny declarative language, parsed and interpreted here (never eval).

Grammar (lowest precedence first)::

    expr    := and_ ('or' and_)*
    and_    := not_ ('and' not_)*
    not_    := 'not' not_ | cmp
    cmp     := sum (('=='|'!='|'<'|'<='|'>'|'>='|'in'|'not' 'in') sum)?     (no chaining)
    sum     := prod (('+'|'-') prod)*
    prod    := unary (('*'|'/') unary)*
    unary   := '-' unary | atom
    atom    := NUMBER | 'string' | true | false | name | call | '[' [expr (',' expr)*] ']' | '(' expr ')'
    name    := IDENT ('.' IDENT)*
    call    := IDENT '(' [IDENT '=' expr (',' IDENT '=' expr)*] ')'

Identifiers may not start with an underscore; only whitelisted names and functions resolve (see
`heapseg.control.vocabulary`), and `check` rejects anything else before a guard is ever evaluated. Evaluation
walks the tree with a fixed set of operators: a guard can read inputs and compute a truth value, nothing more.

A guard's size is bounded (`limits`): length, token length, nesting depth, operands, number range; a guard
past a bound is a GuardError at the offending token, raised before the work it would cost.

Modules, in the order a guard goes through them: `tokens` (text to tokens), `parser` (tokens to the `tree`),
`check` (names and types against a `Namespace`), `evaluate` (a checked tree over the values read), `bounds`
(what the verifier learns from a guard), `guard` (`Guard` and `parse_guard`, tying them together);
`errors` and `limits` are shared by all.
"""

from heapseg.control.guards.check import Namespace, name_type
from heapseg.control.guards.errors import GuardError, GuardEvalError
from heapseg.control.guards.evaluate import Inputs
from heapseg.control.guards.guard import Guard, parse_guard
from heapseg.control.guards.tree import Binary, Call, ListLit, Lit, Name, Node, Unary, Value, leaves

__all__ = [
    "Binary",
    "Call",
    "Guard",
    "GuardError",
    "GuardEvalError",
    "Inputs",
    "ListLit",
    "Lit",
    "Name",
    "Namespace",
    "Node",
    "Unary",
    "Value",
    "leaves",
    "name_type",
    "parse_guard",
]
