"""An arm read from its URDF: a serial chain of revolute and prismatic joints with the
inertial parameters of the bodies they move.

Parsing is ROS's own parser, `urdf_parser_py` (PyPI `urdfdom-py`, offline, on lxml); this
module turns its objects into a `Chain` and refuses what the classifier cannot treat, naming
the element and its line: a file that does not parse, a joint type other than revolute,
continuous, prismatic or fixed, a link with two child joints (not a serial chain), a moving
joint's child link without `<inertial>` (links fixed to it may have none: massless frames).

Conventions (URDF's): a joint's `<origin>` places its frame in the parent link's frame
(x y z, then roll-pitch-yaw, R = Rz(yaw) Ry(pitch) Rx(roll)); the joint's motion is a
rotation about, or a translation along, its `<axis>` in that frame; a link's `<inertial>`
gives its mass, its centre of mass (`<origin>`) and its inertia tensor about the centre of
mass in the frame rotated by the origin's rpy. Links behind a fixed joint are merged into
the body that carries them (parallel-axis theorem); links before the first moving joint do
not move and carry no parameter.
"""

import io
from contextlib import redirect_stderr
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from lxml import etree
from urdf_parser_py import urdf as urdf_model
from urdf_parser_py.xml_reflection import core as reflection
from urdf_parser_py.xml_reflection.core import ParseError

#: URDF joint types the classifier treats; continuous is a revolute joint without limits.
MOVING = {"revolute": "revolute", "continuous": "revolute", "prismatic": "prismatic"}


#: Sampled range of a joint without limits: a turn for a revolute joint, ±1 m for a slide.
DEFAULT_RANGE = {"revolute": (-np.pi, np.pi), "prismatic": (-1.0, 1.0)}


class UrdfError(ValueError):
    """A URDF the classifier cannot read: the message names the file, line and element."""


@dataclass(frozen=True)
class Body:
    """Rigid body moved by one joint, in that joint's child-link frame."""

    mass: float
    com: np.ndarray  # (3,) centre of mass
    inertia: np.ndarray  # (3, 3) about the centre of mass


@dataclass(frozen=True)
class Joint:
    """A moving joint: its frame in the parent's frame, its kind and unit axis."""

    name: str
    kind: str  # "revolute" | "prismatic"
    origin: np.ndarray  # (4, 4) homogeneous transform parent link → joint frame
    axis: np.ndarray  # (3,) unit vector in the joint frame
    lower: float  # range the classifier samples: the URDF's limits, else `DEFAULT_RANGE`
    upper: float


@dataclass(frozen=True)
class Chain:
    """A serial arm: joints from the root outwards and the body each one moves."""

    name: str
    joints: tuple[Joint, ...]
    bodies: tuple[Body, ...]

    @property
    def n(self) -> int:
        return len(self.joints)


def rotation_rpy(rpy) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll) (URDF's fixed-axis roll-pitch-yaw)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def transform(pose) -> np.ndarray:
    """4×4 transform of a urdf_parser_py Pose (None is the identity)."""
    t = np.eye(4)
    if pose is not None:
        t[:3, :3] = rotation_rpy(pose.rpy or (0.0, 0.0, 0.0))
        t[:3, 3] = pose.xyz or (0.0, 0.0, 0.0)
    return t


def read(path: Path) -> Chain:
    """The serial chain of the URDF file at `path` (module doc); UrdfError if it has none."""
    try:
        text = Path(path).read_bytes()
    except OSError as e:
        raise UrdfError(f"{path}: cannot read: {e.strerror}") from e
    return parse(text, str(path))


def parse(text: bytes, source: str) -> Chain:
    """`read` on the file's bytes; `source` names it in messages."""
    # entities stay unexpanded and nothing is fetched: a URDF cannot make us read other files
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)
    try:
        tree = etree.fromstring(text, parser)
    except etree.XMLSyntaxError as e:
        line, column = e.position
        raise UrdfError(f"{source}:{line}:{column}: not XML: {e.msg}") from e
    warnings = io.StringIO()
    try:
        with redirect_stderr(warnings):  # the parser prints unknown tags; they are ignored
            path = reflection.Path(urdf_model.URDF.XML_REFL.tag, tree=etree.ElementTree(tree))
            robot = urdf_model.URDF.from_xml(tree, path)
    except ParseError as e:
        where = str(e.path)
        raise UrdfError(f"{source}:{_line(tree, where)}: {where}: {e.e}") from e
    except (AssertionError, ValueError, TypeError, KeyError) as e:
        raise UrdfError(f"{source}: not a URDF robot: {e}") from e
    return _chain(robot, _Locator(tree, source))


def _line(tree, path: str) -> str:
    """Source line of the element at a urdf_parser_py path such as
    /robot[@name='r']/link[@name='l1']/inertial/origin[@xyz] (its last step may name an
    attribute)."""
    steps = path.strip("/").split("/")
    xpath = "/" + "/".join(s if "=" in s or "[" not in s else s.split("[")[0] for s in steps)
    try:
        found = tree.getroottree().xpath(xpath)
    except etree.XPathError:
        found = []
    return str(found[0].sourceline) if found else "?"


class _Locator:
    """Names a link or joint with its file and line."""

    def __init__(self, tree, source: str):
        self.tree, self.source = tree, source

    def __call__(self, tag: str, name: str) -> str:
        line = _line(self.tree, f"/robot/{tag}[@name='{name}']")
        return f"{self.source}:{line}: {tag} {name!r}"


def _chain(robot, where: _Locator) -> Chain:
    children: dict[str, list] = {}
    for joint in robot.joints:
        if joint.type not in MOVING and joint.type != "fixed":
            raise UrdfError(
                f"{where('joint', joint.name)}: joint type {joint.type!r} is not one the "
                "classifier treats (revolute, continuous, prismatic, fixed)"
            )
        children.setdefault(joint.parent, []).append(joint)
    for parent, joints in children.items():
        if len(joints) > 1:
            names = ", ".join(repr(j.name) for j in joints)
            raise UrdfError(
                f"{where('link', parent)}: not a serial chain: the link is the parent of "
                f"{len(joints)} joints ({names})"
            )
    links = {link.name: link for link in robot.links}
    roots = [name for name in links if all(j.child != name for j in robot.joints)]
    if len(roots) != 1:
        raise UrdfError(f"{where.source}: not a serial chain: {len(roots)} root links {roots}")
    return _walk(robot.name, roots[0], children, links, where)


def _walk(name: str, root: str, children, links, where: _Locator) -> Chain:
    """Joints and bodies from the root outwards, fixed joints merged (module doc)."""
    joints: list[Joint] = []
    parts: list[list[tuple[np.ndarray, object]]] = []  # per body: (pose in body frame, link)
    pose = np.eye(4)  # frame of the current link in the current body's (or the root's) frame
    link = root
    while link in children:
        joint = children[link][0]
        if joint.child not in links:
            raise UrdfError(f"{where('joint', joint.name)}: child link {joint.child!r} missing")
        if joint.type == "fixed":
            pose = pose @ transform(joint.origin)
        else:
            axis = np.array(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), float)
            if not np.linalg.norm(axis) > 0:
                raise UrdfError(f"{where('joint', joint.name)}: axis is zero")
            kind = MOVING[joint.type]
            lower, upper = _range(joint, kind)
            joints.append(
                Joint(
                    name=joint.name,
                    kind=kind,
                    origin=pose @ transform(joint.origin),
                    axis=axis / np.linalg.norm(axis),
                    lower=lower,
                    upper=upper,
                )
            )
            parts.append([])
            pose = np.eye(4)
        link = joint.child
        if joints:
            parts[-1].append((pose, links[link]))
    if not joints:
        raise UrdfError(f"{where.source}: no revolute, continuous or prismatic joint")
    bodies = tuple(_merged(p, where) for p in parts)
    return Chain(name=name, joints=tuple(joints), bodies=bodies)


def _range(joint, kind: str) -> tuple[float, float]:
    """The joint's limits where the URDF gives a non-empty interval (not for continuous)."""
    limit = joint.limit
    if joint.type == "continuous" or limit is None or limit.lower is None:
        return DEFAULT_RANGE[kind]
    if limit.upper is None or not limit.lower < limit.upper:
        return DEFAULT_RANGE[kind]
    return float(limit.lower), float(limit.upper)


def _merged(parts, where: _Locator) -> Body:
    """One body from links rigidly attached to a joint's child (parallel-axis theorem)."""
    masses, coms, inertias = [], [], []
    for k, (pose, link) in enumerate(parts):
        inertial = link.inertial
        if inertial is None and k > 0:
            continue  # a frame fixed to the body (a tool, a sensor) may be massless
        if inertial is None:
            raise UrdfError(f"{where('link', link.name)}: moving link without <inertial>")
        if inertial.inertia is None:
            raise UrdfError(f"{where('link', link.name)}: <inertial> without <inertia>")
        frame = pose @ transform(inertial.origin)
        rotation = frame[:3, :3]
        masses.append(float(inertial.mass))
        coms.append(frame[:3, 3])
        inertias.append(rotation @ np.array(inertial.inertia.to_matrix(), float) @ rotation.T)
    mass = sum(masses)
    com = sum(m * c for m, c in zip(masses, coms, strict=True)) / mass if mass > 0 else coms[0]
    inertia = sum(
        i + m * (np.dot(c - com, c - com) * np.eye(3) - np.outer(c - com, c - com))
        for m, c, i in zip(masses, coms, inertias, strict=True)
    )
    return Body(mass=mass, com=com, inertia=inertia)
