"""What each joint of a URDF is for, read from the file's contents (never from its name).

- **placeholder limits**: a ``<limit>`` whose lower, upper, effort and velocity are all 0
  (what CAD exporters write when nothing was set) states no limit; read as none, with a warning;
- **immobile**: a joint whose range is one point (lower = upper, not a placeholder) or whose
  velocity limit is 0 cannot move: it is held at that position, like a fixed joint;
- **mimic**: a ``<mimic>`` joint follows another; afsmc does not control coupled joints, so
  both are locked (or refused if ``--joints`` asks for one);
- **multi-DOF**: planar and floating joints are refused when controlled (locked, they are fine);
- **gripper**: the fingers, locked by default so that the arm is controlled: the joints below
  the first link where the moving tree forks into short branches (at most
  :data:`FINGER_JOINTS` moving joints each), mimic joints and those they follow, and prismatic
  joints of at most :data:`FINGER_STROKE` at the end of the chain.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from xml.etree import ElementTree

from afsmc.core.exceptions import ModelLoadError
from afsmc.model.urdf_checks import MOVING_JOINTS, numbers

#: Joint types Pinocchio loads with more than one degree of freedom.
MULTI_DOF = ("planar", "floating")
#: Most moving joints in one finger of a gripper (a branch below the hand).
FINGER_JOINTS = 3
#: Longest stroke of a prismatic finger at the end of the chain [m].
FINGER_STROKE = 0.1
#: Fewest moving joints above the gripper for the rest to be an arm.
ARM_JOINTS = 2


@dataclass(frozen=True)
class JointRoles:
    """The roles of a URDF's joints (see the module docstring).

    Attributes:
        placeholder: Joints whose ``<limit>`` is all zeros (read as no limits).
        immobile: Joints that cannot move, with why.
        mimic: Each mimic joint and the joint it follows.
        multi_dof: Planar and floating joints, with their type.
        gripper: Joints of the gripper or fingers.
        hand: Link the gripper hangs from (``None`` without a gripper).
    """

    placeholder: tuple[str, ...] = ()
    immobile: dict[str, str] = field(default_factory=dict)
    mimic: dict[str, str] = field(default_factory=dict)
    multi_dof: dict[str, str] = field(default_factory=dict)
    gripper: tuple[str, ...] = ()
    hand: str | None = None

    def default_joints(self, movable: Sequence[str]) -> tuple[list[str], list[str]]:
        """The joints to control by default among ``movable``, and one notice per kind locked."""
        locked_gripper = [j for j in movable if j in self.gripper]
        locked_still = [j for j in movable if j in self.immobile and j not in self.gripper]
        kept = [j for j in movable if j not in locked_gripper and j not in locked_still]
        if not kept:
            return list(movable), []
        notices = []
        if locked_gripper:
            notices.append(
                f"locked the gripper joints {', '.join(locked_gripper)} at home (below link {self.hand!r}); "
                "name them in --joints to control them"
            )
        if locked_still:
            why = "; ".join(f"{j}: {self.immobile[j]}" for j in locked_still)
            notices.append(f"locked the joints that cannot move ({why})")
        return kept, notices

    def check_controlled(self, source: str, joints: Sequence[str]) -> None:
        """Refuse to control a joint afsmc cannot control faithfully (one line naming it and the way out).

        Raises:
            ModelLoadError: A planar or floating joint, a joint that cannot move, a mimic
                joint, or a joint that a locked mimic joint follows.
        """
        for joint in joints:
            if joint in self.multi_dof:
                raise ModelLoadError(
                    source,
                    f"joint {joint!r} is {self.multi_dof[joint]} (several degrees of freedom): afsmc "
                    "controls one-DOF joints (revolute, continuous, prismatic); lock it by naming the "
                    "others in --joints",
                )
            if joint in self.immobile:
                raise ModelLoadError(
                    source,
                    f"joint {joint!r} cannot move ({self.immobile[joint]}): leave it out of --joints "
                    "(it is then locked) or give it a range and a velocity limit",
                )
            if joint in self.mimic:
                raise ModelLoadError(
                    source,
                    f"joint {joint!r} mimics {self.mimic[joint]!r}: coupled joints are not supported; "
                    "leave both out of --joints (they are then locked)",
                )
        for follower, leader in self.mimic.items():
            if leader in joints and follower not in joints:
                raise ModelLoadError(
                    source,
                    f"joint {leader!r} drives the mimic joint {follower!r}, which would stay locked: coupled "
                    f"joints are not supported; leave {leader!r} out of --joints too",
                )


def joint_roles(root: ElementTree.Element) -> JointRoles:
    """The roles of the joints of a URDF tree (as :func:`~afsmc.model.urdf_text.read_urdf` read it)."""
    joints = root.findall("joint")
    placeholder, immobile, mimic, multi = [], {}, {}, {}
    for joint in joints:
        name, kind = str(joint.get("name")), joint.get("type")
        if kind in MULTI_DOF:
            multi[name] = str(kind)
        if kind not in MOVING_JOINTS:
            continue
        follows = joint.find("mimic")
        if follows is not None and follows.get("joint"):
            mimic[name] = str(follows.get("joint"))
        limit = joint.find("limit")
        if limit is None:
            continue
        value = {k: (numbers(limit.get(k)) or [0.0])[0] for k in ("lower", "upper", "effort", "velocity")}
        unit = "m" if kind == "prismatic" else "rad"
        if not any(value.values()) or (kind == "continuous" and value["effort"] == value["velocity"] == 0.0):
            placeholder.append(name)
        elif kind != "continuous" and value["lower"] == value["upper"]:
            immobile[name] = f"lower = upper = {value['lower']:g} {unit}"
        elif value["velocity"] == 0.0:
            immobile[name] = f"velocity limit 0 {unit}/s"
    gripper, hand = _gripper(root, mimic)
    return JointRoles(tuple(placeholder), immobile, mimic, multi, gripper, hand)


def _gripper(root: ElementTree.Element, mimic: dict[str, str]) -> tuple[tuple[str, ...], str | None]:
    """The gripper's joints and the link it hangs from (see the module docstring)."""
    below: dict[str, list[ElementTree.Element]] = {}
    for joint in root.findall("joint"):
        below.setdefault(_end(joint, "parent"), []).append(joint)

    def moves(joint: ElementTree.Element) -> bool:
        return joint.get("type") in (*MOVING_JOINTS, *MULTI_DOF)

    def moving(joint: ElementTree.Element) -> list[ElementTree.Element]:
        """The moving joints of a branch: ``joint`` and those below its child link."""
        found, stack = [], [joint]
        while stack:  # no recursion: a chain may be thousands of joints long
            branch = stack.pop()
            found += [branch] if moves(branch) else []
            stack += reversed(below.get(_end(branch, "child"), []))
        return found

    children = {_end(joint, "child") for joint in root.findall("joint")}
    link = next((str(k.get("name")) for k in root.findall("link") if k.get("name") not in children), "")
    order, queue = [], [link]  # the links from the root down; then, bottom up, the moving joints below each
    while queue:
        order.append(queue.pop())
        queue += [_end(j, "child") for j in below.get(order[-1], [])]
    count: dict[str, int] = {}
    for name in reversed(order):
        count[name] = sum(moves(j) + count[_end(j, "child")] for j in below.get(name, []))
    arm: list[ElementTree.Element] = []  # the moving joints of the chain from the root to the first fork
    live = [j for j in below.get(link, []) if moves(j) or count[_end(j, "child")]]
    while len(live) == 1:
        arm += [live[0]] if moves(live[0]) else []
        link = _end(live[0], "child")
        live = [j for j in below.get(link, []) if moves(j) or count[_end(j, "child")]]
    branches = [moving(j) for j in live]
    fingers: list[ElementTree.Element] = []
    hand = None
    if len(branches) > 1 and len(arm) >= ARM_JOINTS and all(len(b) <= FINGER_JOINTS for b in branches):
        fingers, hand = [j for b in branches for j in b], link
    else:
        while len(arm) - len(fingers) > ARM_JOINTS and _short_slider(arm[-1 - len(fingers)]):
            fingers.insert(0, arm[-1 - len(fingers)])
        hand = _end(fingers[0], "parent") if fingers else None
    names = [str(j.get("name")) for j in fingers]
    coupled = [j for j in dict.fromkeys([*mimic, *mimic.values()]) if j not in names]
    if coupled and len([j for j in arm if j.get("name") not in coupled]) >= ARM_JOINTS:
        names += coupled
        first = next((j for j in arm if j.get("name") in coupled), None)
        hand = hand or (None if first is None else _end(first, "parent"))
    return tuple(names), hand


def _end(joint: ElementTree.Element, end: str) -> str:
    """The ``parent`` or ``child`` link of a joint (the tree is checked before roles are read)."""
    element = joint.find(end)
    return "" if element is None else str(element.get("link"))


def _short_slider(joint: ElementTree.Element) -> bool:
    """A prismatic joint whose stroke is at most :data:`FINGER_STROKE`."""
    limit = joint.find("limit")
    if joint.get("type") != "prismatic" or limit is None:
        return False
    low, high = ((numbers(limit.get(key)) or [0.0])[0] for key in ("lower", "upper"))
    return high - low <= FINGER_STROKE
