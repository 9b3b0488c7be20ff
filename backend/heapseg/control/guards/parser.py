"""The guard parser: recursive descent over the tokens, one method per precedence level (see the grammar in
`heapseg.control.guards`).

It counts as it goes: nesting (each parenthesis, list, call, `not` and unary `-`) against `MAX_DEPTH`, and
operands against `MAX_OPERANDS`, so a hostile guard is refused at the token that crosses a bound, long before
Python's recursion limit; chains of `not` and `-` are read in a loop, not a recursion. Number literals are
range-checked here, where they become values.
"""

from __future__ import annotations

import math

from heapseg.control.guards.errors import GuardError, shorten, unknown
from heapseg.control.guards.limits import MAX_DEPTH, MAX_NUMBER, MAX_OPERANDS
from heapseg.control.guards.tokens import Token, TokenKind, tokenize
from heapseg.control.guards.tree import COMPARE, Binary, Call, ListLit, Lit, Name, Node, Unary
from heapseg.control.vocabulary import REGION_FUNCTIONS


class Parser:
    def __init__(self, text: str) -> None:
        self.toks = tokenize(text)
        self.i = 0
        self.depth = 0
        self.operands = 0

    def peek(self, offset: int = 0) -> Token:
        return self.toks[min(self.i + offset, len(self.toks) - 1)]

    def take(self) -> Token:
        tok = self.peek()
        self.i = min(self.i + 1, len(self.toks) - 1)  # never past END; whoever takes END refuses it
        return tok

    def enter(self, tok: Token) -> None:
        """One nesting level deeper, at `tok`; call `leave` when its construct is read."""
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise GuardError(f"guard nests deeper than {MAX_DEPTH} levels", tok.col)

    def leave(self, levels: int = 1) -> None:
        self.depth -= levels

    def operand(self, tok: Token) -> None:
        """Count one operand (a literal, name, call or list), at `tok`."""
        self.operands += 1
        if self.operands > MAX_OPERANDS:
            raise GuardError(f"guard has more than {MAX_OPERANDS} operands", tok.col)

    def accept(self, text: str) -> Token | None:
        tok = self.peek()
        if tok.kind in (TokenKind.OP, TokenKind.KEYWORD) and tok.text == text:
            return self.take()
        return None

    def expect(self, text: str) -> Token:
        tok = self.accept(text)
        if tok is None:
            got = self.peek()
            raise GuardError(f"expected {text!r}, found {got.text or 'end of guard'!r}", got.col)
        return tok

    def parse(self) -> Node:
        if self.peek().kind == TokenKind.END:
            raise GuardError("empty guard", 1)
        node = self.or_()
        tok = self.peek()
        if tok.kind != TokenKind.END:
            raise GuardError(f"unexpected {tok.text!r}", tok.col)
        return node

    def or_(self) -> Node:
        node = self.and_()
        while tok := self.accept("or"):
            node = Binary("or", node, self.and_(), tok.col)
        return node

    def and_(self) -> Node:
        node = self.not_()
        while tok := self.accept("and"):
            node = Binary("and", node, self.not_(), tok.col)
        return node

    def not_(self) -> Node:
        nots: list[Token] = []
        while tok := self.accept("not"):
            self.enter(tok)
            nots.append(tok)
        node = self.cmp()
        for tok in reversed(nots):
            node = Unary("not", node, tok.col)
        self.leave(len(nots))
        return node

    def _cmp_op(self) -> str | None:
        tok = self.peek()
        if tok.kind == TokenKind.OP and tok.text in COMPARE:
            self.take()
            return tok.text
        if tok.kind == TokenKind.KEYWORD and tok.text == "in":
            self.take()
            return "in"
        if tok.kind == TokenKind.KEYWORD and tok.text == "not" and self.peek(1).text == "in":
            self.take()
            self.take()
            return "not in"
        return None

    def cmp(self) -> Node:
        node = self.sum()
        col = self.peek().col
        op = self._cmp_op()
        if op is None:
            return node
        node = Binary(op, node, self.sum(), col)
        col = self.peek().col
        if self._cmp_op() is not None:
            raise GuardError("comparisons cannot be chained; join them with 'and'", col)
        return node

    def sum(self) -> Node:
        node = self.prod()
        while (tok := self.accept("+")) or (tok := self.accept("-")):
            node = Binary(tok.text, node, self.prod(), tok.col)
        return node

    def prod(self) -> Node:
        node = self.unary()
        while (tok := self.accept("*")) or (tok := self.accept("/")):
            node = Binary(tok.text, node, self.unary(), tok.col)
        return node

    def unary(self) -> Node:
        minuses: list[Token] = []
        while tok := self.accept("-"):
            self.enter(tok)
            minuses.append(tok)
        node = self.atom()
        for tok in reversed(minuses):
            node = Unary("-", node, tok.col)
        self.leave(len(minuses))
        return node

    def atom(self) -> Node:
        tok = self.take()
        if tok.kind == TokenKind.NUMBER:
            self.operand(tok)
            return Lit(number(tok), tok.col)
        if tok.kind == TokenKind.STRING:
            self.operand(tok)
            return Lit(tok.text[1:-1], tok.col)
        if tok.kind == TokenKind.KEYWORD and tok.text in ("true", "True", "false", "False"):
            self.operand(tok)
            return Lit(tok.text in ("true", "True"), tok.col)
        if tok.kind == TokenKind.OP and tok.text == "(":
            self.enter(tok)
            node = self.or_()
            self.expect(")")
            self.leave()
            return node
        if tok.kind == TokenKind.OP and tok.text == "[":
            self.operand(tok)
            self.enter(tok)
            items: list[Node] = []
            if not self.accept("]"):
                items.append(self.or_())
                while self.accept(","):
                    items.append(self.or_())
                self.expect("]")
            self.leave()
            return ListLit(tuple(items), tok.col)
        if tok.kind == TokenKind.IDENT:
            self.operand(tok)
            if self.accept("("):
                self.enter(tok)
                call = self.call(tok)
                self.leave()
                return call
            parts = [tok.text]
            while self.accept("."):
                nxt = self.take()
                if nxt.kind not in (TokenKind.IDENT, TokenKind.KEYWORD):
                    raise GuardError(
                        f"expected a name after '.', found {nxt.text or 'end of guard'!r}", nxt.col
                    )
                parts.append(nxt.text)
            if self.peek().text == "(":
                raise GuardError(
                    f"only plain functions can be called, not {shorten('.'.join(parts))!r}", tok.col
                )
            return Name(tuple(parts), tok.col)
        raise GuardError(f"unexpected {tok.text or 'end of guard'!r}", tok.col)

    def call(self, name: Token) -> Node:
        if name.text not in REGION_FUNCTIONS:
            raise unknown("function", name.text, list(REGION_FUNCTIONS), name.col)
        kwargs: list[tuple[str, Node]] = []
        if not self.accept(")"):
            while True:
                key = self.take()
                if key.kind != TokenKind.IDENT or self.peek().text != "=":
                    raise GuardError(
                        f"{name.text}() takes keyword arguments only, e.g. shape='flat'", key.col
                    )
                self.take()
                kwargs.append((key.text, self.or_()))
                if self.accept(")"):
                    break
                self.expect(",")
        return Call(name.text, tuple(kwargs), name.col)


def number(tok: Token) -> int | float:
    """The value of a number token: an int for digits only, else a float; GuardError when out of range."""
    if tok.text.isdigit():  # ASCII digits only (the tokenizer's pattern), at most MAX_TOKEN_CHARS of them
        whole = int(tok.text)
        if whole > MAX_NUMBER:
            raise GuardError(
                f"number {shorten(tok.text)} is too large: whole numbers go up to {MAX_NUMBER:,}", tok.col
            )
        return whole
    value = float(tok.text)
    if not math.isfinite(value):
        raise GuardError(f"number {shorten(tok.text)} is too large to be a finite number", tok.col)
    mantissa = tok.text.lower().partition("e")[0]
    if value == 0 and mantissa.strip("0.") != "":
        raise GuardError(f"number {shorten(tok.text)} is too small: it rounds to 0", tok.col)
    return value


def parse(text: str) -> Node:
    """The tree of a guard's text; GuardError with a column on a syntax error."""
    return Parser(text).parse()
