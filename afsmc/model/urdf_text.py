"""A URDF file read into the XML that afsmc checks and Pinocchio loads: the file, the XML, xacro, tools.

:func:`read_urdf` is the first of the load's checks, in the order that names the real problem:

- the file: it exists and is UTF-8 text;
- the XML: well formed, or one message with the line, the column and what is wrong there;
  prefixes that tools use without declaring them (Drake's ``drake:``) are declared first;
- xacro: an unexpanded file (``${...}``, ``<xacro:...>``) is refused with the command to run;
- tool extensions: what is not URDF (``<mujoco>``, ``drake:*`` elements and attributes, Drake's
  ``<frame>``) is removed, named in one warning line (ROS's ``<gazebo>`` silently); Pinocchio
  ignores it too;
- Drake's implicit ``world`` link is added when a joint names it and the file does not.

The structure and the dynamics are checked next (:mod:`afsmc.model.urdf_checks`), the meshes last.
"""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from xml.etree import ElementTree

from afsmc.core.exceptions import ModelLoadError

#: The elements URDF puts under ``<robot>``; any other is a tool's extension.
URDF_ELEMENTS = ("link", "joint", "material", "transmission")
#: Extensions that ROS's URDF documentation itself defines (settings of the Gazebo simulator, not
#: of the robot): removed without a warning, since nearly every ROS URDF has them.
ROS_EXTENSIONS = ("<gazebo>",)
#: Elements whose attributes Pinocchio reads (others, e.g. ``<safety_controller>``, may keep ``${...}``).
READ_ELEMENTS = ("robot", "link", "joint", "parent", "child", "origin", "axis", "limit", "mass", "inertia")
XACRO_HINT = "run `xacro FILE > robot.urdf` first"
#: What the XML parser's reasons mean, in the words of someone editing the file.
XML_REASONS = {
    "mismatched tag": "a closing tag does not match the element it closes",
    "not well-formed (invalid token)": "a character not allowed there (an unquoted value, a stray < or &)",
    "no element found": "the file ends before its root element is closed",
    "unclosed token": "the file ends inside a tag or a comment",
    "junk after document element": "text after the closing tag of the root element",
    "duplicate attribute": "an attribute given twice in one tag",
    "undefined entity": "an entity (&name;) that XML does not define",
    "syntax error": "text that is not an XML element",
}
_PREFIX_USE = re.compile(r"""(?:<\s*/?|\s)([A-Za-z_][\w.-]*):[A-Za-z_][\w.-]*""")
_PREFIX_DECLARED = re.compile(r"""xmlns:([A-Za-z_][\w.-]*)\s*=\s*["']([^"']*)["']""")
_ROBOT_TAG = re.compile(r"<robot(?=[\s>/])")


@dataclass(frozen=True)
class UrdfText:
    """A URDF as afsmc loads it.

    Attributes:
        root: The ``<robot>`` element, tool extensions removed.
        text: The XML that Pinocchio parses: the file's own text when nothing was removed.
        warnings: What reading changed, one line each (the extensions ignored, the world link).
    """

    root: ElementTree.Element
    text: str
    warnings: tuple[str, ...]


def read_urdf(path: Path) -> UrdfText:
    """Read and clean a URDF file (see the module docstring).

    Raises:
        ModelLoadError: The file is missing, not UTF-8, not XML, not a ``<robot>``, or an unexpanded xacro.
    """
    if not path.is_file():
        raise ModelLoadError(str(path), "no such file" if not path.is_dir() else "a folder, not a URDF file")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ModelLoadError(str(path), f"not UTF-8 text (byte {exc.start})") from exc
    root, text_parsed = _parse(path, text)
    prefixes = {uri: prefix for prefix, uri in _PREFIX_DECLARED.findall(text_parsed)}
    if root.tag != "robot":
        raise ModelLoadError(str(path), f"root element is <{_shown(str(root.tag), prefixes)}>, not <robot>")
    if any(_unexpanded(e) for e in root.iter()):
        raise ModelLoadError(
            str(path), f"it is an unexpanded xacro file (${{...}} or <xacro:...>); {XACRO_HINT}"
        )
    ignored = _strip_extensions(root, prefixes)
    changed = bool(ignored)
    for name in ROS_EXTENSIONS:
        ignored.pop(name, None)
    warnings = []
    if ignored:
        shown = ", ".join(f"{name} ×{count}" if count > 1 else name for name, count in ignored.items())
        warnings.append(f"ignored what is not URDF (tool extensions; Pinocchio ignores them too): {shown}")
    if _add_world_link(root):
        warnings.append("added the link 'world' that a joint names as its parent (Drake's implicit world)")
    changed = changed or len(warnings) > 0
    return UrdfText(
        root, ElementTree.tostring(root, encoding="unicode") if changed else text, tuple(warnings)
    )


def _parse(path: Path, text: str) -> tuple[ElementTree.Element, str]:
    """The XML tree, and the text parsed: the file's, with the prefixes it uses undeclared declared."""
    try:
        return ElementTree.fromstring(text), text
    except ElementTree.ParseError as exc:
        error = exc
    declared_already = {prefix for prefix, _ in _PREFIX_DECLARED.findall(text)}
    undeclared = sorted(set(_PREFIX_USE.findall(text)) - declared_already - {"xml", "xmlns"})
    robot = _ROBOT_TAG.search(text)
    if str(error).startswith("unbound prefix") and undeclared and robot is not None:
        names = "".join(f' xmlns:{p}="urn:afsmc:undeclared:{p}"' for p in undeclared)
        declared = text[: robot.end()] + names + text[robot.end() :]
        try:
            return ElementTree.fromstring(declared), declared
        except ElementTree.ParseError as exc:
            error = exc
    raise ModelLoadError(str(path), _xml_message(error, text)) from error


def _xml_message(error: ElementTree.ParseError, text: str) -> str:
    """``not valid XML at line L, column C: what is wrong (the parser's words)``, with the xacro hint."""
    line, column = error.position
    reason = str(error).split(":")[0]
    meaning = XML_REASONS.get(reason)
    what = f"{meaning} ({reason})" if meaning else reason
    # a xacro element or ${...}; an expanded file keeps xmlns:xacro and its "generated by xacro" line
    unexpanded = "<xacro:" in text or "${" in text
    hint = f" (it looks like an unexpanded xacro file: {XACRO_HINT})" if unexpanded else ""
    return f"not valid XML at line {line}, column {column + 1}: {what}{hint}"


def _unexpanded(element: ElementTree.Element) -> bool:
    """A xacro element (``<xacro:macro>``), or ``${...}`` in an attribute that Pinocchio reads."""
    tag = str(element.tag)
    if tag.startswith("{") and "xacro" in tag.split("}")[0]:
        return True
    return tag in READ_ELEMENTS and any("${" in value or "$(" in value for value in element.attrib.values())


def _shown(name: str, prefixes: dict[str, str]) -> str:
    """A namespaced name as written in the file: ``drake:acceleration``, not ``{uri}acceleration``."""
    if not name.startswith("{"):
        return name
    uri, local = name[1:].split("}", 1)
    return f"{prefixes.get(uri, uri)}:{local}"


def _strip_extensions(root: ElementTree.Element, prefixes: dict[str, str]) -> Counter[str]:
    """Remove namespaced elements and attributes, and top-level elements URDF does not define."""
    ignored: Counter[str] = Counter()
    for parent in root.iter():
        for key in [k for k in parent.attrib if k.startswith("{")]:
            ignored[_shown(key, prefixes)] += 1
            del parent.attrib[key]
        for child in list(parent):
            tag = str(child.tag)
            if tag.startswith("{") or (parent is root and tag not in URDF_ELEMENTS):
                ignored[f"<{_shown(tag, prefixes)}>"] += 1
                parent.remove(child)
    return ignored


def _add_world_link(root: ElementTree.Element) -> bool:
    """Add ``<link name="world"/>`` when a joint's parent is ``world`` and no link has that name."""
    links = {link.get("name") for link in root.findall("link")}
    parents = {p.get("link") for p in root.findall("joint/parent")}
    if "world" in links or "world" not in parents:
        return False
    root.insert(0, ElementTree.Element("link", {"name": "world"}))
    return True
