"""The guard parser: recursive descent over the tokens, one method per precedence level (see the grammar in
`heapseg.control.guards`)."""

from __future__ import annotations

import re

from heapseg.control.guards.errors import GuardError, unknown
from heapseg.control.guards.tokens import Token, tokenize
from heapseg.control.guards.tree import COMPARE, Binary, Call, ListLit, Lit, Name, Node, Unary
from heapseg.control.vocabulary import REGION_FUNCTIONS


class Parser:
    def __init__(self, text: str) -> None:
        self.toks = tokenize(text)
        self.i = 0

    def peek(self, offset: int = 0) -> Token:
        return self.toks[min(self.i + offset, len(self.toks) - 1)]

    def take(self) -> Token:
        tok = self.toks[self.i]
        self.i += 1
        return tok

    def accept(self, text: str) -> Token | None:
        tok = self.peek()
        if tok.kind in ("op", "kw") and tok.text == text:
            return self.take()
        return None

    def expect(self, text: str) -> Token:
        tok = self.accept(text)
        if tok is None:
            got = self.peek()
            raise GuardError(f"expected {text!r}, found {got.text or 'end of guard'!r}", got.col)
        return tok

    def parse(self) -> Node:
        if self.peek().kind == "end":
            raise GuardError("empty guard", 1)
        node = self.or_()
        tok = self.peek()
        if tok.kind != "end":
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
        if tok := self.accept("not"):
            return Unary("not", self.not_(), tok.col)
        return self.cmp()

    def _cmp_op(self) -> str | None:
        tok = self.peek()
        if tok.kind == "op" and tok.text in COMPARE:
            self.take()
            return tok.text
        if tok.kind == "kw" and tok.text == "in":
            self.take()
            return "in"
        if tok.kind == "kw" and tok.text == "not" and self.peek(1).text == "in":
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
        if tok := self.accept("-"):
            return Unary("-", self.unary(), tok.col)
        return self.atom()

    def atom(self) -> Node:
        tok = self.take()
        if tok.kind == "num":
            value = float(tok.text)
            return Lit(int(value) if re.fullmatch(r"\d+", tok.text) else value, tok.col)
        if tok.kind == "str":
            return Lit(tok.text[1:-1], tok.col)
        if tok.kind == "kw" and tok.text in ("true", "True", "false", "False"):
            return Lit(tok.text in ("true", "True"), tok.col)
        if tok.kind == "op" and tok.text == "(":
            node = self.or_()
            self.expect(")")
            return node
        if tok.kind == "op" and tok.text == "[":
            items: list[Node] = []
            if not self.accept("]"):
                items.append(self.or_())
                while self.accept(","):
                    items.append(self.or_())
                self.expect("]")
            return ListLit(tuple(items), tok.col)
        if tok.kind == "ident":
            if self.accept("("):
                return self.call(tok)
            parts = [tok.text]
            while self.accept("."):
                nxt = self.take()
                if nxt.kind not in ("ident", "kw"):
                    raise GuardError(
                        f"expected a name after '.', found {nxt.text or 'end of guard'!r}", nxt.col
                    )
                parts.append(nxt.text)
            if self.peek().text == "(":
                raise GuardError(f"only plain functions can be called, not {'.'.join(parts)!r}", tok.col)
            return Name(tuple(parts), tok.col)
        raise GuardError(f"unexpected {tok.text or 'end of guard'!r}", tok.col)

    def call(self, name: Token) -> Node:
        if name.text not in REGION_FUNCTIONS:
            raise unknown("function", name.text, list(REGION_FUNCTIONS), name.col)
        kwargs: list[tuple[str, Node]] = []
        if not self.accept(")"):
            while True:
                key = self.take()
                if key.kind != "ident" or self.peek().text != "=":
                    raise GuardError(
                        f"{name.text}() takes keyword arguments only, e.g. shape='flat'", key.col
                    )
                self.take()
                kwargs.append((key.text, self.or_()))
                if self.accept(")"):
                    break
                self.expect(",")
        return Call(name.text, tuple(kwargs), name.col)


def parse(text: str) -> Node:
    """The tree of a guard's text; GuardError with a column on a syntax error."""
    return Parser(text).parse()
