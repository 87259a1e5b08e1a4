"""A small, safe XML reader that keeps line numbers.

Why not ElementTree: its elements forget their line, and our users need "plan.xml line 12"
in every message. Why expat directly: it lets us refuse DOCTYPE and entity declarations
before anything is expanded (no billion-laughs, no external entities).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Optional
from xml.parsers import expat


class XmlError(Exception):
    """The text is not XML we accept; `line` says where."""

    def __init__(self, message: str, line: int) -> None:
        super().__init__(message)
        self.message = message
        self.line = line


@dataclass
class Element:
    """One XML element with the line its start tag is on."""

    tag: str
    attrib: Dict[str, str]
    line: int
    children: List["Element"] = field(default_factory=list)
    text: str = ""

    def find_all(self, tag: str) -> List["Element"]:
        return [c for c in self.children if c.tag == tag]

    def find(self, tag: str) -> Optional["Element"]:
        found = self.find_all(tag)
        return found[0] if found else None


def parse_xml(text: str) -> Element:
    """Parse `text` into an Element tree; raise XmlError for anything unsafe or broken."""
    if not text.strip():
        raise XmlError("the file is empty", 1)
    parser = expat.ParserCreate()
    stack: List[Element] = []
    roots: List[Element] = []

    def refuse_doctype(*_args: object) -> None:
        raise XmlError("DOCTYPE declarations are refused (no entity expansion); "
                       "remove the <!DOCTYPE ...> line", parser.CurrentLineNumber)

    def refuse_entity(*_args: object) -> None:
        raise XmlError("entity declarations are refused; remove the <!ENTITY ...> line",
                       parser.CurrentLineNumber)

    def start(tag: str, attrib: Dict[str, str]) -> None:
        element = Element(tag, dict(attrib), parser.CurrentLineNumber)
        if stack:
            stack[-1].children.append(element)
        else:
            roots.append(element)
        stack.append(element)

    def end(_tag: str) -> None:
        element = stack.pop()
        element.text = element.text.strip()

    def chars(data: str) -> None:
        if stack:
            stack[-1].text += data

    parser.StartDoctypeDeclHandler = refuse_doctype
    parser.EntityDeclHandler = refuse_entity
    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = chars
    try:
        parser.Parse(text, True)
    except expat.ExpatError as error:
        raise XmlError(f"not well-formed XML: {expat.ErrorString(error.code)}",
                       error.lineno) from None
    return roots[0]
