"""Schematic drawings of mechanisms, as SVG (matplotlib, no display).

A sketch is a kinematic diagram of a mechanism's instance: the base (hatched
ground) at the bottom, the platform (a plate) at the top, one column per
branch with its joints in order from the base, and the links between them.
Joint positions are schematic (evenly spaced along a branch), but every axis
is drawn in its true direction under one fixed orthographic view
(:data:`VIEW`): parallel axes of any branches are drawn parallel, an axis
seen end-on becomes a circle.  Symbols follow the usual diagrams:

* R — a cylinder on its axis (dash-dotted), a circle when seen end-on;
* P — a slider block on a rod along its direction;
* H — a cylinder with helix stripes; C — a sleeve sliding on its rod;
* U — two crossed cylinders on one centre; S — a ball in a socket;
* Pa — a parallelogram whose four pivots are ∥ the Pa's pivot direction.

Actuated joints are red.  A point where the axes (or centres) of two or more
joints meet (:func:`common_centres`, found exactly) is named ``o1, o2, …``;
each joint through it carries the tag ``⊕o1`` and the legend lists them.

Examples
--------
>>> from gapoc.mechanism import Branch, Joint, Mechanism
>>> leg = lambda i: Branch(f"leg {i}", (Joint("R", f"R{i}1", axis=(0, 0, 1), point=(i, 0, 0),
...                                           actuated=True),
...                                     Joint("S", f"S{i}2", point=(0, 0, 1))))
>>> m = Mechanism("demo", (leg(1), leg(2)))
>>> [(c.name, c.members) for c in common_centres(m)]
[('o1', ('S12', 'S22'))]
>>> text = sketch_svg(m)
>>> text.startswith("<svg"), text.count("<path") > 5, text.count("<circle"), "⊕o1" in text
(True, True, 4, True)
>>> sketch_svg(m) == text
True
"""

from __future__ import annotations

import html
import io
import math
import re
from dataclasses import replace
from fractions import Fraction
from typing import NamedTuple

from .errors import GapocError
from .exact import cross, dot, sub
from .mechanism import pairs_of

__all__ = ["VIEW", "Centre", "project", "common_centres", "sketch_svg", "write_sketch"]


def _unit(v):
    n = math.sqrt(sum(x * x for x in v))
    return tuple(x / n for x in v)


_AZIMUTH, _ELEVATION = math.radians(-58.0), math.radians(24.0)
#: the fixed view: screen-right and screen-up as unit vectors of the base frame
VIEW = (
    (-math.sin(_AZIMUTH), math.cos(_AZIMUTH), 0.0),
    (-math.sin(_ELEVATION) * math.cos(_AZIMUTH), -math.sin(_ELEVATION) * math.sin(_AZIMUTH),
     math.cos(_ELEVATION)),
)

_STEP = 1.3          # vertical distance between joints of a branch
_COLUMN = 2.4        # horizontal distance between branches
_ENDON = 0.3         # an axis whose projection is shorter than this is drawn end-on
_INK, _ACT, _AXIS, _FILL = "#222222", "#c0392b", "#5d6d7e", "#ecf0f1"
_INCH = 0.5          # inches per drawing unit


class Centre(NamedTuple):
    """A point (exact) through which the axes or centres of several joints pass."""

    name: str
    point: tuple
    members: tuple


def project(vector):
    """Screen coordinates ``(right, up)`` of a base-frame vector under :data:`VIEW`.

    >>> [round(x, 3) for x in project((0, 0, 1))]
    [0.0, 0.914]
    """
    v = [float(x) for x in vector]
    return (sum(a * b for a, b in zip(VIEW[0], v)), sum(a * b for a, b in zip(VIEW[1], v)))


def _lines_and_points(mechanism):
    """(joint name, point, direction or None) for every axis line and joint centre."""
    items = []
    for branch in mechanism.branches:
        for j in branch.joints:
            if j.type in ("R", "H", "C"):
                items.append((j.name, j.point, j.axis))
            elif j.type == "U":
                items.extend((j.name, j.point, a) for a in j.axes)
            elif j.type == "S":
                items.append((j.name, j.point, None))
    return items


def _through(point, item) -> bool:
    _, p, s = item
    if s is None:
        return tuple(p) == tuple(point)
    return not any(cross(sub(point, p), s))


def common_centres(mechanism):
    """Points where the axes or centres of at least two joints meet, exactly.

    Candidates are the centres of U and S joints and the intersections of
    two axis lines; a U's own two axes (or an S alone) do not count.
    """
    items = _lines_and_points(mechanism)
    lines = [it for it in items if it[2] is not None]
    candidates = {tuple(Fraction(x) for x in it[1]) for it in items if it[2] is None}
    candidates |= {tuple(Fraction(x) for x in j.point) for b in mechanism.branches
                   for j in b.joints if j.type == "U"}
    for i, (n1, p1, s1) in enumerate(lines):
        for n2, p2, s2 in lines[i + 1:]:
            if n1 == n2:
                continue
            normal = cross(s1, s2)
            if not any(normal) or dot(sub(p2, p1), normal) != 0:
                continue
            t = Fraction(dot(cross(sub(p2, p1), s2), normal)) / dot(normal, normal)
            candidates.add(tuple(Fraction(a) + t * b for a, b in zip(p1, s1)))
    found = []
    for point in sorted(candidates):
        members = []
        for item in items:
            if item[0] not in members and _through(point, item):
                members.append(item[0])
        if len(members) >= 2:
            found.append((tuple(members), point))
    found.sort(key=lambda m: (-len(m[0]), m[0]))
    return [Centre(f"o{k}", point, members) for k, (members, point) in enumerate(found, 1)]


def _axis2(vector, length):
    """Screen vector of a unit axis scaled by ``length``, and the foreshortening."""
    u, v = project(_unit([float(x) for x in vector]))
    return (u * length, v * length), math.hypot(u, v)


def _bar(pen, centre, vector, width, colour, fill, z=3, hatch=None):
    """A rectangle centred at ``centre`` along ``vector`` (full length), ``width`` across."""
    from matplotlib.patches import Polygon

    x, y = centre
    ux, uy = vector[0] / 2, vector[1] / 2
    n = math.hypot(ux, uy) or 1.0
    wx, wy = -uy / n * width / 2, ux / n * width / 2
    corners = [(x - ux - wx, y - uy - wy), (x + ux - wx, y + uy - wy),
               (x + ux + wx, y + uy + wy), (x - ux + wx, y - uy + wy)]
    pen.add_patch(Polygon(corners, closed=True, facecolor=fill, edgecolor=colour, lw=1.1,
                         zorder=z, hatch=hatch))


def _line(pen, a, b, colour=_INK, lw=1.6, style="-", z=1):
    pen.lines.setdefault((colour, lw, style, z), []).append((a, b))


def _circle(pen, centre, r, colour, fill, z=3, lw=1.1):
    pen.ellipse(centre, 2 * r, 2 * r, 0.0, colour, fill, lw)


class _Pen:
    """Records segments (by style) and patches, then adds them to an axes as a few
    collections: one matplotlib artist per style instead of one per stroke."""

    def __init__(self):
        self.lines, self.patches, self.texts, self.ellipses = {}, [], [], []

    def ellipse(self, centre, width, height, angle, colour, fill, lw):
        """Circles and ellipses go straight to SVG elements (a matplotlib ellipse is
        eight Bézier segments: most of a sketch's bytes)."""
        self.ellipses.append((centre, width, height, angle, colour, fill, lw))

    def add_patch(self, patch):
        self.patches.append(patch)

    def text(self, x, y, words, fontsize=6.5, color=_INK, ha="left", va="center",
             fontweight="normal", zorder=6):
        self.texts.append((x, y, words, fontsize, color, ha, va, fontweight == "bold"))

    def flush(self, figure, transform):
        """Add the recorded strokes and patches to ``figure`` (no axes: an axes with its
        ticks costs more to make than the drawing), mapped by ``transform``."""
        from matplotlib.collections import PatchCollection
        from matplotlib.patches import PathPatch
        from matplotlib.path import Path

        artists = []
        for (colour, lw, style, z), segments in self.lines.items():
            vertices = [point for segment in segments for point in segment]
            codes = [Path.MOVETO, Path.LINETO] * len(segments)
            artists.append(PathPatch(Path(vertices, codes), fill=False, edgecolor=colour, lw=lw,
                                     linestyle=style, zorder=z, capstyle="round"))
        plain = [p for p in self.patches if not p.get_hatch()]
        for z in sorted({p.get_zorder() for p in plain}):
            artists.append(PatchCollection([p for p in plain if p.get_zorder() == z],
                                           match_original=True, zorder=z))
        artists.extend(p for p in self.patches if p.get_hatch())
        for artist in artists:
            artist.set_transform(transform)
            figure.add_artist(artist)

    def svg_elements(self, x0, y1) -> str:
        """Circles, ellipses and labels as SVG elements, above matplotlib's paths
        (matplotlib's text layout would be most of a sketch's time; the browser
        sets the type)."""
        anchor = {"left": "start", "center": "middle", "right": "end"}
        baseline = {"center": "central", "top": "hanging", "bottom": "text-after-edge"}
        out = []
        for (x, y), width, height, angle, colour, fill, lw in self.ellipses:
            cx, cy = (x - x0) * _INCH * 72, (y1 - y) * _INCH * 72
            style = f'fill="{fill}" stroke="{colour}" stroke-width="{lw}"'
            if width == height:
                out.append(f'<circle cx="{cx:.1f}" cy="{cy:.1f}" r="{width * 36 * _INCH:.1f}" '
                           f'{style}/>')
            else:
                out.append(f'<ellipse cx="{cx:.1f}" cy="{cy:.1f}" rx="{width * 36 * _INCH:.1f}" '
                           f'ry="{height * 36 * _INCH:.1f}" transform="rotate({-angle:.1f} '
                           f'{cx:.1f} {cy:.1f})" {style}/>')
        classes = {}
        for x, y, words, size, colour, ha, va, bold in self.texts:
            style = (f"font-size:{size}px;fill:{colour};text-anchor:{anchor[ha]};"
                     f"dominant-baseline:{baseline[va]}" + (";font-weight:bold" if bold else ""))
            name = classes.setdefault(style, f"t{len(classes)}")
            out.append(f'<text x="{(x - x0) * _INCH * 72:.1f}" y="{(y1 - y) * _INCH * 72:.1f}" '
                       f'class="{name}">{html.escape(words)}</text>')
        rules = "".join(f".{name}{{{style}}}" for style, name in classes.items())
        out.insert(0, f"<style>text{{font-family:'DejaVu Sans',sans-serif}}{rules}</style>")
        return "\n".join(out)


def _axis_line(pen, centre, d):
    _line(pen, (centre[0] - 1.1 * d[0], centre[1] - 1.1 * d[1]),
          (centre[0] + 1.1 * d[0], centre[1] + 1.1 * d[1]), _AXIS, 0.8, (0, (6, 2, 1, 2)), 2)


def _revolute(pen, at, axis, colour, fill, scale=1.0, hatch=None):
    """A cylinder on its axis, with its near end cap (an ellipse by foreshortening)."""
    d, seen = _axis2(axis, 1.0)
    r = 0.13 * scale
    if seen < _ENDON:
        _circle(pen, at, r * 1.2, colour, fill)
        _circle(pen, at, 0.04 * scale, colour, colour, z=4)
        return
    _axis_line(pen, at, d)
    length = 0.75 * scale
    _bar(pen, at, (length * d[0], length * d[1]), 2 * r, colour, fill, hatch=hatch)
    angle = math.degrees(math.atan2(d[1], d[0]))
    cap = (at[0] + length / 2 * d[0], at[1] + length / 2 * d[1])
    pen.ellipse(cap, 2 * r * math.sqrt(max(0.0, 1 - seen * seen)) + 0.02, 2 * r, angle, colour,
               fill, 1.0)


def _prismatic(pen, at, axis, colour, fill):
    d, seen = _axis2(axis, 1.0)
    if seen < _ENDON:
        _bar(pen, at, (0.34, 0.0), 0.34, colour, fill)
        _line(pen, (at[0] - 0.17, at[1] - 0.17), (at[0] + 0.17, at[1] + 0.17), colour, 1.0, z=4)
        _line(pen, (at[0] - 0.17, at[1] + 0.17), (at[0] + 0.17, at[1] - 0.17), colour, 1.0, z=4)
        return
    _line(pen, (at[0] - 0.75 * d[0], at[1] - 0.75 * d[1]),
          (at[0] + 0.75 * d[0], at[1] + 0.75 * d[1]), colour, 2.2, z=2)
    _bar(pen, at, (0.42 * d[0], 0.42 * d[1]), 0.34, colour, fill)


def _cylindrical(pen, at, axis, colour, fill):
    d, seen = _axis2(axis, 1.0)
    if seen < _ENDON:
        _circle(pen, at, 0.22, colour, fill)
        _circle(pen, at, 0.1, colour, colour, z=4)
        return
    _axis_line(pen, at, d)
    _line(pen, (at[0] - 0.8 * d[0], at[1] - 0.8 * d[1]),
          (at[0] + 0.8 * d[0], at[1] + 0.8 * d[1]), colour, 2.2, z=2)
    _bar(pen, at, (0.8 * d[0], 0.8 * d[1]), 0.3, colour, "none")
    _bar(pen, at, (0.8 * d[0], 0.8 * d[1]), 0.3, "none", fill, z=2)


def _spherical(pen, at, colour, fill):
    from matplotlib.patches import Arc

    _circle(pen, at, 0.2, colour, fill)
    pen.add_patch(Arc(at, 0.62, 0.62, theta1=200, theta2=340, color=colour, lw=1.4, zorder=3))
    _circle(pen, at, 0.035, colour, colour, z=4)


def _parallelogram(pen, at, joint, colour, fill):
    """Draw a Pa; returns its entry and exit points (midpoints of the two bars)."""
    from matplotlib.patches import Polygon

    n = _unit([float(x) for x in joint.axis])
    c = _unit([float(x) for x in joint.crank])
    b = _unit(cross(n, c))
    c2, _ = _axis2(c, 0.8)
    if c2[1] < 0:
        c2 = (-c2[0], -c2[1])
    skew = tuple(0.85 * x + 0.5 * y for x, y in zip(b, c))
    b2, _ = _axis2(skew, 0.9)
    a = (at[0] - b2[0] / 2 - c2[0] / 2, at[1] - b2[1] / 2 - c2[1] / 2)
    corners = [a, (a[0] + b2[0], a[1] + b2[1]), (a[0] + b2[0] + c2[0], a[1] + b2[1] + c2[1]),
               (a[0] + c2[0], a[1] + c2[1])]
    pen.add_patch(Polygon(corners, closed=True, facecolor="none", edgecolor=colour, lw=1.5,
                         zorder=3))
    for corner in corners:
        _circle(pen, corner, 0.06, colour, "white", z=4, lw=0.9)
    low = ((corners[0][0] + corners[1][0]) / 2, (corners[0][1] + corners[1][1]) / 2)
    high = ((corners[2][0] + corners[3][0]) / 2, (corners[2][1] + corners[3][1]) / 2)
    return low, high


def _draw_joint(pen, joint, at, tags):
    colour = _ACT if joint.actuated else _INK
    fill = "#f5b7b1" if joint.actuated else _FILL
    ports = (at, at)
    if joint.type == "R":
        _revolute(pen, at, joint.axis, colour, fill)
    elif joint.type == "H":
        _revolute(pen, at, joint.axis, colour, fill, hatch="////")
    elif joint.type == "P":
        _prismatic(pen, at, joint.axis, colour, fill)
    elif joint.type == "C":
        _cylindrical(pen, at, joint.axis, colour, fill)
    elif joint.type == "U":
        for axis in joint.axes:
            _revolute(pen, at, axis, colour, fill, scale=0.75)
        _circle(pen, at, 0.045, colour, colour, z=5)
    elif joint.type == "S":
        _spherical(pen, at, colour, fill)
    elif joint.type == "Pa":
        ports = _parallelogram(pen, at, joint, colour, fill)
    else:  # pragma: no cover - the model knows no other type
        raise GapocError(f"joint {joint.name}: cannot draw type {joint.type!r}")
    label = joint.name + "".join(f" ⊕{t}" for t in tags)
    pen.text(at[0] + 0.6, at[1] - 0.05, label, fontsize=6.5, color=colour, zorder=6,
            ha="left", va="center", fontweight="bold" if joint.actuated else "normal")
    return ports


def _draw(pen, mechanism):
    centres = common_centres(mechanism)
    tags = {}
    for centre in centres:
        for name in centre.members:
            tags.setdefault(name, []).append(centre.name)
    branches = mechanism.branches
    top = _STEP * (max(len(b.joints) for b in branches) + 1)
    xs = [_COLUMN * (i - (len(branches) - 1) / 2) for i in range(len(branches))]
    left, right = xs[0] - 1.0, xs[-1] + 1.0
    _line(pen, (left, 0), (right, 0), _INK, 2.0)
    for k in range(int((right - left) / 0.4) + 1):
        x = left + 0.4 * k
        _line(pen, (x, 0), (x - 0.18, -0.2), _INK, 0.7)
    from matplotlib.patches import Rectangle

    pen.add_patch(Rectangle((left + 0.3, top), right - left - 0.6, 0.3, facecolor="#d6eaf8",
                           edgecolor=_INK, lw=1.4, zorder=3))
    pen.text((left + right) / 2, top + 0.15, "platform", fontsize=6.5, ha="center",
            va="center", zorder=6, color="#1b4f72")
    for x, branch in zip(xs, branches):
        step = top / (len(branch.joints) + 1)
        previous = (x, 0.0)
        for k, joint in enumerate(branch.joints, start=1):
            entry, exit_ = _draw_joint(pen, joint, (x, step * k), tags.get(joint.name, ()))
            _line(pen, previous, entry)
            previous = exit_
        _line(pen, previous, (x, top))
        pen.text(x, -0.45, branch.name, fontsize=6.5, ha="center", va="top", color="#555555")
    notes = [f"⊕{c.name}: axes/centres of {', '.join(c.members)} meet at one point"
             for c in centres]
    if any(j.actuated for b in branches for j in b.joints):
        notes.append("red: actuated joint")
    for k, note in enumerate(notes):
        pen.text(left, -1.0 - 0.38 * k, note, fontsize=6, ha="left", va="top", color="#555555")
    return left - 0.2, right + 1.3, -1.2 - 0.38 * len(notes), top + 0.6


_DECIMALS = re.compile(r"(\d+\.\d)\d+")


def _mark_actuated(mechanism, labels):
    """The mechanism with the joints named in ``labels`` (joint names or pair labels
    such as ``C11p``, ``U21a``) marked actuated."""
    labels = set(labels)
    if not labels:
        return mechanism
    branches = tuple(replace(b, joints=tuple(
        replace(j, actuated=j.actuated or j.name in labels
                or any(p.label in labels for p in pairs_of(j)))
        for j in b.joints)) for b in mechanism.branches)
    return replace(mechanism, branches=branches)


def sketch_svg(mechanism, *, title: str | None = None, actuated=()) -> str:
    """The SVG text of a schematic drawing of ``mechanism`` (deterministic bytes).

    ``title`` (for example the structure notation) is written above the drawing;
    ``actuated`` names more joints to draw as actuated (joint names or pair
    labels, as a catalogue row's ``actuation``: ``["C11p", "R21"]``).
    Numbers are rounded to one decimal (of a point) and matplotlib's metadata is dropped,
    so a sketch of a three-legged mechanism is a few kilobytes.
    """
    import matplotlib

    from matplotlib.backends.backend_svg import FigureCanvasSVG
    from matplotlib.figure import Figure
    from matplotlib.transforms import Affine2D

    with matplotlib.rc_context({"svg.hashsalt": "gapoc", "svg.fonttype": "none",
                                "font.family": "DejaVu Sans", "hatch.linewidth": 0.6}):
        pen = _Pen()
        x0, x1, y0, y1 = _draw(pen, _mark_actuated(mechanism, actuated))
        if title:
            pen.text((x0 + x1) / 2, y1, title, fontsize=7, ha="center", va="bottom")
            y1 += 0.5
        figure = Figure(figsize=((x1 - x0) * _INCH, (y1 - y0) * _INCH))
        figure.patch.set_visible(False)
        FigureCanvasSVG(figure)
        pen.flush(figure, Affine2D().translate(-x0, -y0).scale(_INCH) + figure.dpi_scale_trans)
        buffer = io.StringIO()
        figure.savefig(buffer, format="svg", metadata={"Date": None, "Creator": None,
                                                       "Format": None, "Type": None})
    text = buffer.getvalue()
    text = text[text.index("<svg"):]
    text = re.sub(r"<metadata>.*?</metadata>\s*", "", text, flags=re.S)
    text = re.sub(r' d="([^"]*)"', lambda m: ' d="' + " ".join(m.group(1).split()) + '"', text)
    text = re.sub(r'\s*<clipPath.*?</clipPath>| clip-path="[^"]*"', "", text, flags=re.S)
    text = _DECIMALS.sub(r"\1", re.sub(r"\n\s+", "\n", text))
    text = re.sub(r'<g id="[^"]*">', "<g>", text)
    return text.replace("</svg>", pen.svg_elements(x0, y1) + "\n</svg>")


def write_sketch(mechanism, path, *, title: str | None = None) -> None:
    """Write :func:`sketch_svg` to ``path``; an unwritable path raises :class:`GapocError`."""
    from .mechanism_file import write_atomically

    text = sketch_svg(mechanism, title=title)
    try:
        write_atomically(path, text)
    except OSError as error:
        raise GapocError(f"cannot write sketch {path}: {error.strerror}") from None
