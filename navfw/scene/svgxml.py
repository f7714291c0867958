"""A hardened XML reader for SVG files: no DTD entities, no external references, bounded size.

Built on the standard library's expat with every entity door shut: an internal DTD subset,
any entity declaration, any reference to an entity expat does not define itself (the five
XML ones and character references) and any external entity stop the parse with one line, so
'billion laughs', quadratic blow-up and external-entity (XXE) files are refused before any
expansion. A DOCTYPE naming the public SVG DTD is allowed (it is never fetched).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from xml.parsers import expat

#: Tag and attribute names come back as "namespace local" (no namespace: just "local").
SVG_NS = "http://www.w3.org/2000/svg"
MAX_ELEMENTS = 200_000
MAX_DEPTH = 256


class SvgSyntaxError(ValueError):
    """The file is not well-formed XML or is refused as hostile (one line)."""


@dataclass
class Element:
    """One XML element: local tag name, namespace ('' for none), attributes, source line."""

    tag: str
    namespace: str
    attrs: dict[str, str]
    line: int
    children: list["Element"] = field(default_factory=list)
    text: str = ""

    @property
    def is_svg(self) -> bool:
        return self.namespace in (SVG_NS, "")


def parse_xml(data: bytes) -> Element:
    """The root element of the XML document `data` (SvgSyntaxError when malformed or hostile)."""
    parser = expat.ParserCreate(namespace_separator=" ")
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    stack: list[Element] = []
    root: list[Element] = []
    count = [0]

    def refuse(why: str):
        def handler(*_args):
            raise SvgSyntaxError(f"{why} (line {parser.CurrentLineNumber}); entities and DTD "
                                 "declarations are refused for safety")
        return handler

    def doctype(_name, _system, _public, has_internal_subset):
        if has_internal_subset:
            raise SvgSyntaxError(f"the file declares an internal DTD subset (line "
                                 f"{parser.CurrentLineNumber}); entities and DTD declarations "
                                 "are refused for safety")

    def start(name: str, attrs: dict[str, str]) -> None:
        count[0] += 1
        if count[0] > MAX_ELEMENTS:
            raise SvgSyntaxError(f"more than {MAX_ELEMENTS} elements")
        if len(stack) >= MAX_DEPTH:
            raise SvgSyntaxError(f"elements nested more than {MAX_DEPTH} deep (line "
                                 f"{parser.CurrentLineNumber})")
        ns, _, local = name.rpartition(" ")
        keys = {}
        for key, value in attrs.items():
            kns, _, klocal = key.rpartition(" ")
            keys[klocal if not kns else f"{kns} {klocal}"] = value
        element = Element(local, ns, keys, parser.CurrentLineNumber)
        if stack:
            stack[-1].children.append(element)
        else:
            root.append(element)
        stack.append(element)

    def end(_name: str) -> None:
        stack.pop()

    def text(data: str) -> None:
        if stack:
            stack[-1].text += data

    parser.StartDoctypeDeclHandler = doctype
    parser.EntityDeclHandler = refuse("the file declares an entity")
    parser.UnparsedEntityDeclHandler = refuse("the file declares an unparsed entity")
    parser.ExternalEntityRefHandler = refuse("the file refers to an external entity")
    parser.SkippedEntityHandler = refuse("the file uses an undefined entity")
    parser.NotationDeclHandler = refuse("the file declares a notation")
    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = text
    try:
        parser.Parse(data, True)
    except expat.ExpatError as exc:
        raise SvgSyntaxError(f"not well-formed XML: {expat.errors.messages[exc.code]} "
                             f"(line {exc.lineno}, column {exc.offset})") from None
    if not root:
        raise SvgSyntaxError("the file holds no XML element")
    return root[0]
