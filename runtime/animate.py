"""`ancf animate`: a GIF (Pillow) or MP4 (ffmpeg) of a run's VTK frames, the plate's
surface coloured by a field, with the rigid bodies' boxes and axes.

It reads only what a run leaves in its folder (plate.pvd and vtk/, via meshio), so it works
on a finished run and on one that stopped early. A frame lasts as long as the simulated
time between it and the next: the animation plays in real time.
"""
import shutil
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from ancf.fields import FIELDS

VIEWS = {"front": (0.0, 0.0), "side": (0.0, -90.0), "iso": (25.0, -60.0)}   # (elevation, azimuth)
# Faces of a VTK hexahedron, as corner indices.
_HEX_FACES = ((0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7))
_AXIS_COLOURS = {1: "tab:red", 2: "tab:green", 3: "tab:blue"}


class AnimateError(ValueError):
    pass


def read_series(run):
    """[(t, plate mesh, bodies mesh or None)] of a run folder, in the order of plate.pvd."""
    import meshio
    run = Path(run)
    pvd = run / "plate.pvd"
    if not pvd.is_file():
        raise AnimateError(f"{pvd} not found: a run writes it when [output] vtk_every > 0")
    try:
        root = ET.parse(pvd).getroot()
    except ET.ParseError as err:
        raise AnimateError(f"{pvd}: not a readable ParaView collection ({err})") from None
    parts = {}
    for ds in root.iter("DataSet"):
        parts.setdefault(float(ds.get("timestep")), {})[int(ds.get("part", "0"))] = ds.get("file")
    frames = []
    for t, files in parts.items():
        meshes = {}
        for part, name in files.items():
            if not (run / name).is_file():
                raise AnimateError(f"{run / name}: listed in {pvd} but missing")
            meshes[part] = meshio.read(run / name)
        if 0 not in meshes:
            raise AnimateError(f"{pvd}: time {t:g} has no plate frame (part 0)")
        frames.append((t, meshes[0], meshes.get(1)))
    if not frames:
        raise AnimateError(f"{pvd} lists no frames")
    return frames


def field_values(mesh, name):
    """The scalar a frame is coloured by: a scalar field, a vector's magnitude, or one
    component name_x | name_y | name_z of a vector; and its label."""
    data = mesh.point_data
    base, _, comp = name.rpartition("_")
    if name in data:
        v = np.asarray(data[name], float)
        if v.ndim == 2:
            return np.linalg.norm(v, axis=1), f"|{name}| ({FIELDS.get(name, ((), '?'))[1]})"
        return v, f"{name} ({FIELDS.get(name, ((), '?'))[1]})"
    if comp in ("x", "y", "z") and base in data and np.ndim(data[base]) == 2:
        return np.asarray(data[base], float)[:,
                                             "xyz".index(comp)], f"{name} ({FIELDS.get(base, ((), '?'))[1]})"
    vectors = [k for k in data if np.ndim(data[k]) == 2]
    choices = sorted(data) + [f"{k}_{c}" for k in vectors for c in "xyz"]
    raise AnimateError(f"--field {name!r}: the frames have {', '.join(choices)}")


def durations(times):
    """Seconds each frame is shown: the time to the next frame (the last as its predecessor)."""
    t = np.asarray(times, float)
    if len(t) < 2:
        return np.array([1.0])
    d = np.diff(t)
    return np.append(d, d[-1])


def _limits(frames):
    """Fixed axes over all frames: the box of every plate and body point, padded, with a
    minimum extent so a flat plate still has a height."""
    pts = np.vstack([m.points for _, m, _ in frames] + [b.points for _, _, b in frames if b is not None])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = max(float((hi - lo).max()), 1e-12)
    pad = np.maximum(0.05 * span, 0.5 * (0.1 * span - (hi - lo)).clip(0))
    return lo - pad, hi + pad


def _draw(ax, mesh, bodies, values, cmap, norm):
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection
    quads = mesh.cells_dict["quad"]
    colours = cmap(norm(values[quads].mean(axis=1)))
    ax.add_collection3d(Poly3DCollection(mesh.points[quads], facecolors=colours,
                                         edgecolors=(0, 0, 0, 0.25), linewidths=0.3))
    if bodies is None:
        return
    for box in bodies.cells_dict.get("hexahedron", []):
        faces = [bodies.points[box[list(f)]] for f in _HEX_FACES]
        ax.add_collection3d(Poly3DCollection(faces, facecolors=(0.55, 0.55, 0.6, 0.9),
                                             edgecolors=(0.2, 0.2, 0.2, 1.0), linewidths=0.6))
    axis = bodies.point_data["axis"]
    lines = bodies.cells_dict.get("line", [])
    ax.add_collection3d(Line3DCollection([bodies.points[line] for line in lines], linewidths=2.0,
                                         colors=[_AXIS_COLOURS.get(int(axis[line[1]]),
                                                                   "k") for line in lines]))


def render(frames, field="displacement", view="iso", progress=True, size=(6.4, 4.8), dpi=100):
    """RGB images (list of (H, W, 3) uint8), one per frame, coloured by `field`."""
    from matplotlib import colormaps
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize
    from matplotlib.figure import Figure
    if view not in VIEWS:
        raise AnimateError(f"--view {view!r}: expected one of {', '.join(VIEWS)}")
    values = [field_values(m, field)[0] for _, m, _ in frames]
    label = field_values(frames[0][1], field)[1]
    lo, hi = min(float(v.min()) for v in values), max(float(v.max()) for v in values)
    norm = Normalize(lo, hi if hi > lo else lo + 1.0)
    cmap = colormaps["viridis"]
    fig = Figure(figsize=size, dpi=dpi)
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_axes((0.0, 0.0, 0.84, 0.95), projection="3d")
    fig.colorbar(ScalarMappable(norm, cmap), cax=fig.add_axes((0.86, 0.15, 0.025, 0.7)), label=label)
    box_lo, box_hi = _limits(frames)
    images = []
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(frames), unit="frame", desc="ancf animate")
    for (t, mesh, bodies), v in zip(frames, values):
        ax.cla()
        _draw(ax, mesh, bodies, v, cmap, norm)
        ax.set_xlim(box_lo[0], box_hi[0])
        ax.set_ylim(box_lo[1], box_hi[1])
        ax.set_zlim(box_lo[2], box_hi[2])
        ax.set_box_aspect(box_hi - box_lo)
        ax.view_init(*VIEWS[view])
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
        if view != "iso":   # orthographic, without the axis that points at the camera
            ax.set_proj_type("ortho")
            hidden = ax.xaxis if view == "front" else ax.yaxis
            hidden.set_ticks([])
            hidden.set_label_text("")
        ax.set_title(f"t = {t:.3f} s", loc="left")
        canvas.draw()
        images.append(np.asarray(canvas.buffer_rgba())[:, :, :3].copy())
        if bar:
            bar.update()
    if bar:
        bar.close()
    return images


def write_gif(path, images, seconds):
    """An endless GIF; GIF delays are in 10 ms, and viewers show less than 20 ms as 100 ms."""
    from PIL import Image
    frames = [Image.fromarray(im).convert("P", palette=Image.Palette.ADAPTIVE, colors=255) for im in images]
    ms = [max(20, 10 * round(100 * s)) for s in seconds]
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=ms, loop=0)


def write_mp4(path, images, seconds):
    """An H.264 MP4 at the frame rate of the median frame spacing, through ffmpeg."""
    ffmpeg = shutil.which("ffmpeg")
    if ffmpeg is None:
        raise AnimateError(f"{path}: an MP4 needs ffmpeg, which is not on PATH; write a .gif instead")
    h, w = images[0].shape[:2]
    fps = 1.0 / float(np.median(seconds))
    cmd = [ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{w}x{h}",
           "-r", f"{fps:.6g}", "-i", "-", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p",
           str(path)]
    done = subprocess.run(cmd, input=b"".join(im.tobytes() for im in images), capture_output=True)
    if done.returncode:
        raise AnimateError(f"ffmpeg failed writing {path}: {done.stderr.decode(errors='replace').strip()}")


def animate(run, field="displacement", view="iso", out=None, progress=True):
    """Write the animation of a run folder (default DIR/animation.gif; .mp4 needs ffmpeg)."""
    out = Path(out) if out else Path(run) / "animation.gif"
    if out.suffix.lower() not in (".gif", ".mp4"):
        raise AnimateError(f"--out {out}: expected a .gif or .mp4 file")
    frames = read_series(run)
    images = render(frames, field, view, progress)
    seconds = durations([t for t, _, _ in frames])
    (write_mp4 if out.suffix.lower() == ".mp4" else write_gif)(out, images, seconds)
    return out
