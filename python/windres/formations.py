"""Formation generators: show shapes (ground grid, ring, cylinder, sphere, text, image silhouette;
docs/formations.md), built-in scenarios (demo, experiments) and random formations for tests and
benchmarks, all with a minimum spacing so no two hovering safety buffers overlap. Each show shape
is checked on its finished points and refused with an InputError when it cannot keep the spacing."""

from __future__ import annotations

import math

import numpy as np

from windres.errors import InputError

MAX_DRONES = 100_000  # a record show has about 16,000; more is almost surely a unit mistake
SPACING_TOLERANCE = 1e-9  # relative: what float rounding may take off a pair's distance
_GROWTH = 1.0 + 1e-9  # sizes derived from a spacing are grown this much so rounding never breaks it


def closest_distance(points: np.ndarray) -> float:
    """Distance of the closest pair (infinite for one point), with a k-d tree: fast for 100,000 points."""
    from scipy.spatial import cKDTree

    points = np.asarray(points, float)
    if len(points) < 2:
        return math.inf
    dist, _ = cKDTree(points).query(points, k=2)
    return float(dist[:, 1].min())


def verify_spacing(points: np.ndarray, spacing: float, what: str) -> np.ndarray:
    """The points, after checking that every pair is at least `spacing` apart."""
    closest = closest_distance(points)
    if closest < spacing * (1.0 - SPACING_TOLERANCE):
        raise InputError(f"{what}: two drones are {closest:.4g} m apart, closer than the spacing {spacing:g} m")
    return points


def _positive(value: float, name: str) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise InputError(f"{name} must be a positive finite number of metres, got {value:g}")
    return value


def _drone_count(n) -> int:
    if isinstance(n, float) and n.is_integer():
        n = int(n)
    if not isinstance(n, (int, np.integer)) or isinstance(n, bool):
        raise InputError(f"the number of drones must be a whole number, got {n!r}")
    if not 1 <= n <= MAX_DRONES:
        raise InputError(f"the number of drones must be between 1 and {MAX_DRONES:,}, got {n}")
    return int(n)


def _point(centre, name: str = "centre") -> np.ndarray:
    try:
        arr = np.asarray(centre, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be three numbers x,y,z, got {centre!r}") from None
    if arr.shape != (3,) or not np.isfinite(arr).all():
        raise InputError(f"{name} must be three finite numbers x,y,z, got {centre!r}")
    return arr


def ground_grid(n: int, spacing: float = 0.5, z: float = 0.5, origin=(0.0, 0.0)) -> np.ndarray:
    """n drones on a square-ish grid in a horizontal plane (a take-off pad layout), `spacing` apart,
    the first at `origin`, filled row by row along x."""
    n = _drone_count(n)
    spacing = _positive(spacing, "the spacing")
    corner = _point((*tuple(origin)[:2], z), "the origin and height")
    cols = int(np.ceil(np.sqrt(n)))
    idx = np.arange(n)
    points = np.c_[corner[0] + spacing * (idx % cols), corner[1] + spacing * (idx // cols), np.full(n, corner[2])]
    return verify_spacing(points, spacing, f"a ground grid {spacing:g} m apart")


def ring_capacity(radius: float, spacing: float) -> int:
    """The most drones a circle of `radius` holds with neighbours at least `spacing` apart."""
    if 2.0 * radius < spacing:
        return 1
    return int(math.floor(math.pi / math.asin(spacing / (2.0 * radius)) + 1e-9))


def ring_radius(n: int, spacing: float) -> float:
    """The radius at which n drones evenly round a circle are `spacing` apart."""
    return 0.0 if n == 1 else spacing / (2.0 * math.sin(math.pi / n)) * _GROWTH


def ring(
    n: int | None, radius: float | None = None, centre=(0.0, 0.0, 1.5), spacing: float | None = None
) -> np.ndarray:
    """n drones evenly round a horizontal circle; its radius given, or derived from `spacing`
    (the chord between neighbours). With both, the spacing is checked; n None: as many as fit."""
    if n is None:
        if radius is None or spacing is None:
            raise InputError("a ring without a number of drones needs a radius and a spacing")
        n = ring_capacity(_positive(radius, "the radius"), _positive(spacing, "the spacing"))
    n = _drone_count(n)
    centre = _point(centre)
    if radius is None:
        if spacing is None:
            raise InputError("a ring needs a radius or a spacing")
        radius = ring_radius(n, _positive(spacing, "the spacing"))
    else:
        radius = _positive(radius, "the radius")
    if spacing is not None and n > ring_capacity(radius, spacing):
        raise InputError(
            f"a ring of radius {radius:g} m holds at most {ring_capacity(radius, spacing)} drones "
            f"{spacing:g} m apart, not {n}: give a larger radius or fewer drones"
        )
    ang = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    points = np.c_[centre[0] + radius * np.cos(ang), centre[1] + radius * np.sin(ang), np.full(n, centre[2])]
    return points if spacing is None else verify_spacing(points, spacing, f"a ring of radius {radius:g} m")


def cylinder(n: int, spacing: float = 1.0, radius: float | None = None, centre=(0.0, 0.0, 0.0)) -> np.ndarray:
    """n drones on rings of one radius stacked `spacing` apart (every other ring turned half a step);
    without a radius, one that makes the cylinder about as tall as it is wide."""
    n = _drone_count(n)
    spacing = _positive(spacing, "the spacing")
    centre = _point(centre)
    radius = spacing * math.sqrt(n / (4.0 * math.pi)) if radius is None else _positive(radius, "the radius")
    per_ring = ring_capacity(radius, spacing)
    layers = -(-n // per_ring)
    counts = n // layers + (np.arange(layers) < n % layers)
    z_levels = centre[2] + spacing * (np.arange(layers) - (layers - 1) / 2.0)
    layer = np.repeat(np.arange(layers), counts)
    slot = np.arange(n) - np.repeat(np.cumsum(counts) - counts, counts)
    per = counts[layer]
    ang = 2.0 * np.pi * (slot + 0.5 * (layer % 2)) / per
    points = np.c_[centre[0] + radius * np.cos(ang), centre[1] + radius * np.sin(ang), z_levels[layer]]
    return verify_spacing(points, spacing, f"a cylinder of radius {radius:g} m")


def _pole_offset(n: int) -> float:
    """How far (in lattice steps) the first and last points sit from the poles: the standard half step
    crowds the poles of a large lattice; these offsets give the widest closest pair for each range of n
    (measured: about 3.09 / sqrt(n) with a half step, 3.34 / sqrt(n) at 16,000 drones)."""
    return 0.5 if n < 20 else 1.33 if n < 300 else 3.33 if n < 3000 else 10.0


def _fibonacci_unit_sphere(n: int) -> np.ndarray:
    """n nearly uniform points on the unit sphere: equal-area latitude bands, golden-angle longitudes."""
    eps = _pole_offset(n)
    z = 1.0 - 2.0 * (np.arange(n) + eps) / (n - 1 + 2 * eps)
    r = np.sqrt(np.clip(1.0 - z * z, 0.0, None))
    phi = np.arange(n) * (math.pi * (3.0 - math.sqrt(5.0)))
    return np.c_[r * np.cos(phi), r * np.sin(phi), z]


def _sphere_capacity(radius: float, spacing: float) -> int:
    """The most lattice points a sphere of `radius` holds `spacing` apart: a bracket round the
    estimate from the lattice's density, then bisection (keeping fits(lo) and not fits(hi))."""

    def fits(k: int) -> bool:
        return k == 1 or radius * closest_distance(_fibonacci_unit_sphere(k)) >= spacing

    ratio = radius / spacing
    if 10.0 * ratio**2 > 2 * MAX_DRONES:  # the lattice holds about 11 (r/s)^2 drones
        raise InputError(
            f"a sphere of radius {radius:g} m with drones {spacing:g} m apart would hold more than "
            f"{MAX_DRONES:,} drones"
        )
    guess = max(2, int((3.3 * ratio) ** 2))
    lo, hi = max(1, int(0.95 * guess)), int(1.05 * guess) + 2
    while not fits(lo):
        lo, hi = max(1, lo // 2), lo
    while fits(hi):
        lo, hi = hi, 2 * hi
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (mid, hi) if fits(mid) else (lo, mid)
    return lo


def sphere(
    n: int | None = None, spacing: float = 1.0, radius: float | None = None, centre=(0.0, 0.0, 0.0)
) -> np.ndarray:
    """n drones on a sphere (a Fibonacci lattice), every pair at least `spacing` apart. Without a
    radius, the least radius that keeps the spacing; without n, as many drones as the radius holds."""
    spacing = _positive(spacing, "the spacing")
    centre = _point(centre)
    if radius is not None:
        radius = _positive(radius, "the radius")
    if n is None:
        if radius is None:
            raise InputError("a sphere needs the number of drones or a radius")
        n = _sphere_capacity(radius, spacing)
    n = _drone_count(n)
    unit = _fibonacci_unit_sphere(n)
    least_radius = 0.0 if n == 1 else spacing / closest_distance(unit) * _GROWTH
    if radius is None:
        radius = least_radius
    elif radius < least_radius / _GROWTH:
        raise InputError(
            f"a sphere of radius {radius:g} m cannot hold {n} drones {spacing:g} m apart "
            f"(it needs {least_radius:.3f} m): give a larger radius or fewer drones"
        )
    return verify_spacing(centre + radius * unit, spacing, f"a sphere of radius {radius:g} m")


def _mask_points(mask: np.ndarray, spacing: float, n: int | None, pixel: float | None, what: str):
    """Grid points inside the mask as (column, row) pixel positions, and the pixel size in metres.
    Without a pixel size it is the least one that holds n drones; without n every grid point of
    pitch `spacing` is kept; with both the pitch widens as far as n drones allow."""
    from windres import mask_sampling

    if pixel is None:
        pitch = mask_sampling.finest_pitch_needed(mask, n)
        pixel = spacing / pitch
    else:
        pitch = spacing / pixel
        about = int(mask.sum() / pitch**2)
        if about > 4 * MAX_DRONES:
            raise InputError(f"{what} would hold about {about:,} drones {spacing:g} m apart, more than {MAX_DRONES:,}")
        fits = mask_sampling.count_inside(mask, pitch)
        if n is not None and fits < n:
            raise InputError(
                f"{what} holds at most {fits} drones {spacing:g} m apart, not {n}: "
                "make it larger or the spacing smaller"
            )
        if n is not None:
            pitch = mask_sampling.widest_pitch(mask, n, pitch)
    points = mask_sampling.grid_inside(mask, pitch)
    if n is not None:
        points = mask_sampling.choose_evenly(points, n)
    elif len(points) > MAX_DRONES:
        raise InputError(f"{what} holds {len(points):,} drones {spacing:g} m apart, more than {MAX_DRONES:,}")
    elif not len(points):
        raise InputError(f"{what} holds no drone {spacing:g} m apart: make it larger or the spacing smaller")
    return points, pixel * _GROWTH


def _vertical_plane(points: np.ndarray, mask_shape, pixel: float, centre: np.ndarray) -> np.ndarray:
    """Mask positions (column, row from the top) into the x-z plane through `centre`, the mask's middle there."""
    rows, cols = mask_shape
    x = centre[0] + (points[:, 0] - cols / 2.0) * pixel
    z = centre[2] + (rows / 2.0 - points[:, 1]) * pixel
    return np.c_[x, np.full(len(points), centre[1]), z]


def text(
    string: str, spacing: float = 1.0, n: int | None = None, height: float | None = None, centre=(0.0, 0.0, 0.0)
) -> np.ndarray:
    """A line of text in the built-in 5 x 7 font, standing in the vertical x-z plane through `centre`
    (read from -y, left to right along +x), letters `height` metres high. Without n, a drone on every
    grid point `spacing` apart (no height either: one drone per font pixel); with n and no height,
    the lowest letters that hold n drones."""
    from windres.bitmap_font import GLYPH_HEIGHT, text_mask

    spacing = _positive(spacing, "the spacing")
    centre = _point(centre)
    n = None if n is None else _drone_count(n)
    mask = text_mask(string)
    if height is not None:
        pixel = _positive(height, "the text height") / GLYPH_HEIGHT
    else:
        pixel = spacing if n is None else None
    what = f"the text {string!r}" + ("" if height is None else f" {height:g} m high")
    points, pixel = _mask_points(mask, spacing, n, pixel, what)
    return verify_spacing(_vertical_plane(points, mask.shape, pixel, centre), spacing, what)


def image_mask(path) -> np.ndarray:
    """The inside of a picture, cropped to it: its opaque pixels where it has transparency, else its
    dark ones (luminance below one half)."""
    from pathlib import Path

    from windres.errors import require

    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: file not found")
    mpimg = require("matplotlib.image", "viz")
    try:
        pixels = np.asarray(mpimg.imread(path))
    except Exception as exc:  # matplotlib and Pillow raise many kinds for a file that is not a picture
        raise InputError(f"{path}: cannot read it as an image ({exc})") from None
    if pixels.dtype.kind in "ui":
        pixels = pixels / float(np.iinfo(pixels.dtype).max)
    if pixels.ndim == 2:
        inside = pixels < 0.5
    elif pixels.ndim == 3 and pixels.shape[2] in (3, 4):
        has_alpha = pixels.shape[2] == 4 and pixels[..., 3].min() < 1.0
        luminance = pixels[..., :3] @ np.array([0.299, 0.587, 0.114])
        inside = pixels[..., 3] >= 0.5 if has_alpha else luminance < 0.5
    else:
        raise InputError(f"{path}: expected a grey, RGB or RGBA image, got an array of shape {pixels.shape}")
    rows, cols = np.nonzero(inside)
    if not len(rows):
        raise InputError(f"{path}: no dark or opaque pixels, so no silhouette to draw")
    return inside[rows.min() : rows.max() + 1, cols.min() : cols.max() + 1]


def image(
    path, spacing: float = 1.0, n: int | None = None, size: float | None = None, centre=(0.0, 0.0, 0.0)
) -> np.ndarray:
    """The silhouette of a picture (image_mask) in the vertical x-z plane through `centre`, its longer
    side `size` metres, drones `spacing` apart on a grid: every grid point without n, n of them
    evenly with n; with n and no size, the smallest silhouette that holds n drones."""
    spacing = _positive(spacing, "the spacing")
    centre = _point(centre)
    n = None if n is None else _drone_count(n)
    if n is None and size is None:
        raise InputError("a silhouette needs the number of drones or its size")
    mask = image_mask(path)
    pixel = None if size is None else _positive(size, "the silhouette size") / max(mask.shape)
    what = f"the silhouette of {path}" + ("" if size is None else f" {size:g} m across")
    points, pixel = _mask_points(mask, spacing, n, pixel, what)
    return verify_spacing(_vertical_plane(points, mask.shape, pixel, centre), spacing, what)


def demo_scenario() -> tuple[np.ndarray, np.ndarray, tuple]:
    """20 Crazyflies take off from a 5 x 4 pad grid (0.5 m apart, 0.3 m high) in the middle of a
    5 m x 5 m x 3 m room and form a ring of radius 2 m at 1.5 m, each drone taking the slot three
    places further round than the nearest one (a spiral effect; roles are fixed, so the assignment
    is the identity). Flown all at once the paths cross: drones collide and fly through each
    other's downwash."""
    from scipy.optimize import linear_sum_assignment

    starts = ground_grid(20, spacing=0.5, z=0.3, origin=(1.5, 1.75))
    slots = ring(20, 2.0, centre=(2.5, 2.5, 1.5))
    cost = ((starts[:, None, :] - slots[None, :, :]) ** 2).sum(axis=2)
    rows, nearest = linear_sum_assignment(cost)
    goals = slots[(nearest[np.argsort(rows)] + 3) % len(slots)]
    arena = (0.0, 0.0, 0.0, 5.0, 5.0, 3.0)
    return starts, goals, arena


def random_formation(
    n: int, rng: np.random.Generator, low, high, min_gap: float = 0.35, max_tries: int = 200000
) -> np.ndarray:
    """n points uniformly in the box [low, high] at least min_gap apart (dart throwing on a cell hash)."""
    low = np.asarray(low, float)
    high = np.asarray(high, float)
    pts: list[np.ndarray] = []
    cells: dict[tuple, list[int]] = {}
    tries = 0
    while len(pts) < n:
        tries += 1
        if tries > max_tries:
            raise ValueError(f"could not place {n} drones {min_gap} m apart in the box {low} - {high}")
        p = low + rng.random(3) * (high - low)
        key = tuple((p // min_gap).astype(int))
        ok = True
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for j in cells.get((key[0] + dx, key[1] + dy, key[2] + dz), ()):
                        if np.linalg.norm(pts[j] - p) < min_gap:
                            ok = False
                            break
        if ok:
            cells.setdefault(key, []).append(len(pts))
            pts.append(p)
    return np.array(pts)
