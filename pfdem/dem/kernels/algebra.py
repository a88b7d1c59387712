"""The algebra written out everywhere in the kernels, inlined: heights and rotations.

Each helper is the expression it replaces, operand for operand and in the same order
(``ox + c * x - s * y`` is ``(ox + c·x) − s·y``, not ``ox + (c·x − s·y)``), so that the
numbers stay the same bit for bit; an expression in another order keeps its written form.
(c, s) is the cosine and sine of a grain's angle, or of one grain's relative to another's.
"""

from __future__ import annotations

from pfdem.dem.kernels.jit import inlined


@inlined
def height(shape, g, k, dx, dy):
    """Height X·d of vertex k of grain g along the body-frame direction d = (dx, dy)."""
    return shape[g, k, 0] * dx + shape[g, k, 1] * dy


@inlined
def rotate(c, s, x, y):
    """The vector (x, y) rotated by the angle (c, s): from a body frame to the world."""
    return c * x - s * y, s * x + c * y


@inlined
def unrotate(c, s, x, y):
    """The vector (x, y) rotated back by the angle (c, s): from the world to a body frame."""
    return c * x + s * y, -s * x + c * y


@inlined
def against(c, s, x, y):
    """The vector −(x, y) rotated back by the angle (c, s): the direction opposite to a
    normal, in the other grain's (or the grain facing a wall's) body frame."""
    return -(c * x + s * y), s * x - c * y


@inlined
def place(ox, oy, c, s, x, y):
    """The point (x, y) of a frame at (ox, oy) turned by the angle (c, s), in the outer frame:
    ``ox + c·x − s·y``, summed left to right."""
    return ox + c * x - s * y, oy + s * x + c * y
