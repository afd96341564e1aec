"""Headless renders of a textured mesh: a contact sheet of four views (front, back, left, top)
with simple lighting and mipmapped trilinear filtering, through moderngl on Mesa's EGL (no
display, no GPU needed). A view that would see a flat shape edge on (a sheet in a coordinate
plane, from its side) turns 35 degrees towards its surface instead of showing a line."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import ParameterError, TritexError, check_range
from .closeup import closeup_camera, closeup_view

# Camera directions (from the object's centre towards the camera) and up vectors per view.
VIEWS = {
    "front": ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0)),
    "back": ((0.0, 0.0, -1.0), (0.0, 1.0, 0.0)),
    "left": ((-1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
    "top": ((0.0, 1.0, 0.0), (0.0, 0.0, -1.0)),
    "oblique": ((0.6, 0.8, 1.0), (0.0, 1.0, 0.0)),
}
FOUR_VIEWS = ("front", "back", "left", "top")
# A view whose extent along one screen axis is under EDGE_ON of the other sees a flat shape edge
# on, and turns EDGE_ON_TILT degrees towards it.
EDGE_ON = 0.05
EDGE_ON_TILT = 35.0

_VERTEX = """
#version 330
uniform mat4 mvp;
in vec3 in_pos;
in vec3 in_nrm;
in vec2 in_uv;
out vec3 v_nrm;
out vec2 v_uv;
void main() {
    gl_Position = mvp * vec4(in_pos, 1.0);
    v_nrm = in_nrm;
    v_uv = in_uv;
}
"""
_FRAGMENT = """
#version 330
uniform sampler2D atlas;
uniform vec3 light;
in vec3 v_nrm;
in vec2 v_uv;
out vec4 color;
void main() {
    float diffuse = abs(dot(normalize(v_nrm), light));
    vec3 albedo = texture(atlas, v_uv).rgb;
    color = vec4(albedo * (0.3 + 0.7 * diffuse), 1.0);
}
"""


class RenderUnavailable(TritexError):
    """No OpenGL context could be made (no Mesa EGL on this machine)."""


def render_contact_sheet(tm, path, *, size: int = 512, views=FOUR_VIEWS,
                         closeup: bool = True) -> Path:
    """Render ``tm`` from several sides into one PNG (a 2 x 2 grid for four views), with a
    close-up beside the grid (as tall as the grid) at about one atlas texel per pixel.

    Parameters
    ----------
    tm : TexturedMesh
        Positions, normals, atlas UVs, triangles and the atlas.
    path : str or os.PathLike
        The PNG to write (atomically).
    size : int
        Pixel size of each square view, 64-4096.
    views : sequence of str
        Names from :data:`VIEWS`.
    closeup : bool
        Add the close-up of :func:`tritex.render.closeup.closeup_view` to the right.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    RenderUnavailable
        No OpenGL context (one sentence saying so; other outputs are unaffected).
    """
    from PIL import Image

    from ..io_atomic import atomic_path

    check_range("size", size, 64, 4096, integer=True)
    unknown = [v for v in views if v not in VIEWS]
    if unknown or not views:
        raise ParameterError(
            f"parameter 'views' - value '{','.join(unknown)}' is not among {', '.join(VIEWS)}"
        )
    images = render_views(tm, size=size, views=views)
    cols = 2 if len(images) > 1 else 1
    rows = -(-len(images) // cols)
    wide = rows * size if closeup else 0
    sheet = np.full((rows * size, cols * size + wide, 3), 255, np.uint8)
    for i, im in enumerate(images):
        r, c = divmod(i, cols)
        sheet[r * size:(r + 1) * size, c * size:(c + 1) * size] = im
    if closeup:
        sheet[:, cols * size:] = render_closeup(tm, size=wide)
    with atomic_path(path) as tmp:
        Image.fromarray(sheet).save(tmp, format="PNG")
    return Path(path)


def render_views(tm, *, size: int = 512, views=FOUR_VIEWS) -> list[np.ndarray]:
    """Render ``tm`` from each named view; a list of (size, size, 3) uint8 images."""
    cameras = [_camera(tm.positions, np.array(VIEWS[v][0]), np.array(VIEWS[v][1]))
               for v in views]
    return _render(tm, size, cameras)


def render_closeup(tm, *, size: int = 1024) -> np.ndarray:
    """Render the close-up of :func:`tritex.render.closeup.closeup_view`: a (size, size, 3)
    uint8 image of a flat-ish part of ``tm`` at about one atlas texel per pixel."""
    return _render(tm, size, [closeup_camera(closeup_view(tm, size))])[0]


def _render(tm, size: int, cameras) -> list[np.ndarray]:
    """One (size, size, 3) uint8 image per ``(mvp (4, 4), light (3,))`` camera."""
    ctx = _context()
    try:
        prog = ctx.program(vertex_shader=_VERTEX, fragment_shader=_FRAGMENT)
        data = np.hstack([tm.positions, tm.normals, tm.uv]).astype("f4")
        vbo = ctx.buffer(data.tobytes())
        ibo = ctx.buffer(tm.triangles.astype("i4").tobytes())
        vao = ctx.vertex_array(prog, [(vbo, "3f 3f 2f", "in_pos", "in_nrm", "in_uv")], ibo)
        atlas = np.ascontiguousarray(tm.atlas[..., :3])
        tex = ctx.texture((atlas.shape[1], atlas.shape[0]), 3, atlas.tobytes())
        tex.build_mipmaps()
        tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
        tex.repeat_x = tex.repeat_y = False
        tex.use(0)
        prog["atlas"].value = 0
        fbo = ctx.simple_framebuffer((size, size), components=3, samples=4)
        out = ctx.simple_framebuffer((size, size), components=3)
        images = []
        for mvp, light in cameras:
            prog["mvp"].write(mvp.T.astype("f4").tobytes())
            prog["light"].value = tuple(light)
            fbo.use()
            ctx.enable(ctx.DEPTH_TEST)
            ctx.clear(1.0, 1.0, 1.0, depth=1.0)
            vao.render()
            ctx.copy_framebuffer(out, fbo)
            raw = np.frombuffer(out.read(components=3), np.uint8).reshape(size, size, 3)
            images.append(raw[::-1].copy())  # OpenGL rows run bottom to top
        return images
    finally:
        ctx.release()


def _view_frame(eye_dir, up):
    """``(forward, right, up)`` unit vectors of a camera looking from ``eye_dir`` towards the
    centre, ``up`` (not parallel to it) kept upwards."""
    f = -np.asarray(eye_dir, np.float64) / np.linalg.norm(eye_dir)
    r = np.cross(f, up)
    r /= np.linalg.norm(r)
    return f, r, np.cross(r, f)


def _context():
    try:
        import moderngl

        return moderngl.create_context(standalone=True, backend="egl")
    except Exception as exc:  # no libEGL, no Mesa driver, no moderngl
        raise RenderUnavailable(
            f"no OpenGL context could be made for the render ({type(exc).__name__}: {exc}); "
            "install Mesa's EGL (Debian: libegl1 libgl1-mesa-dri) to get renders"
        ) from None


def _camera(points, eye_dir, up):
    """(4, 4) orthographic view-projection framing ``points`` from ``eye_dir``, and the light
    direction (from the upper left of the camera).

    A view that sees a flat shape edge on (its extent along one screen axis under ``EDGE_ON`` of
    the other: the left and top views of a sheet in a coordinate plane) is tilted by
    ``EDGE_ON_TILT`` degrees towards that axis, so that it shows the surface.
    """
    centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
    radius = float(np.linalg.norm(points - centre, axis=1).max()) or 1.0
    f, r, u = _view_frame(eye_dir, up)
    p = points - centre
    wide, tall = np.ptp(p @ r), np.ptp(p @ u)
    light_side = 0.4
    if min(wide, tall) < EDGE_ON * max(wide, tall):  # tilt towards the thin screen axis
        a = np.radians(EDGE_ON_TILT)
        f, r, u = _view_frame(-np.cos(a) * f + np.sin(a) * (u if tall < wide else r), up)
        light_side = 0.0  # a headlight: the surface is seen at a slant
    view = np.eye(4)
    view[0, :3], view[1, :3], view[2, :3] = r, u, -f
    view[:3, 3] = -view[:3, :3] @ centre
    s = 1.0 / (1.05 * radius)
    proj = np.diag([s, s, -1.0 / radius, 1.0])  # depth in [-radius, radius] -> [-1, 1]
    light = 0.8 * -f + light_side * (u - r)
    return proj @ view, light / np.linalg.norm(light)
