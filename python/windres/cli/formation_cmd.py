"""windres formation KIND [options] -o poses.csv: a show formation (windres.formations) as an x,y,z CSV."""

from __future__ import annotations

import math

import numpy as np

KINDS = ("grid", "sphere", "ring", "cylinder", "text", "image")
DEFAULT_LOWEST = 0.5  # metres: without --centre the lowest drone hovers this high over x = y = 0

# The options each kind reads; any other one given is refused rather than silently ignored.
_OPTIONS = {
    "grid": {"drones"},
    "sphere": {"drones", "radius"},
    "ring": {"drones", "radius"},
    "cylinder": {"drones", "radius"},
    "text": {"drones", "text", "size"},
    "image": {"drones", "image", "size"},
}
_FLAGS = {"drones": "-n", "radius": "--radius", "text": "--text", "image": "--image", "size": "--size"}


def register(sub) -> None:
    p = sub.add_parser(
        "formation",
        help="write a show formation (grid, sphere, ring, cylinder, text, image) as an x,y,z CSV",
        description="Drones at least --spacing apart (checked): grid: take-off pads in a horizontal square grid; "
        "sphere: a Fibonacci lattice (radius from -n, or -n from --radius); ring: a horizontal circle; "
        "cylinder: stacked rings; text: a line in the built-in 5x7 font, upright in the x-z plane "
        "(--size: letter height); image: the dark or opaque pixels of a PNG, upright in the x-z plane "
        "(--size: its longer side). The CSV is what plan, simulate and the other verbs read.",
    )
    p.add_argument("kind", choices=KINDS)
    p.add_argument("-o", "--output", required=True, metavar="poses.csv")
    p.add_argument("-n", "--drones", type=int, default=None, help="number of drones")
    p.add_argument("--spacing", type=float, default=1.0, help="least distance between two drones in metres (default 1)")
    p.add_argument(
        "--centre",
        default=None,
        metavar="X,Y,Z",
        help=f"centre of the formation (default: over x = y = 0, lowest drone at {DEFAULT_LOWEST} m)",
    )
    p.add_argument("--radius", type=float, default=None, help="sphere, ring, cylinder: radius in metres")
    p.add_argument("--text", default=None, help="text: the letters (A-Z, 0-9, space and a few symbols)")
    p.add_argument("--image", default=None, metavar="PICTURE.png", help="image: the picture whose silhouette to draw")
    p.add_argument(
        "--size",
        type=float,
        default=None,
        help="text: letter height; image: length of the silhouette's longer side (metres)",
    )
    p.add_argument("--force", action="store_true", help="overwrite the output file if it exists")
    p.set_defaults(run=run)


def parse_centre(text: str) -> np.ndarray:
    from windres.errors import InputError

    parts = text.split(",")
    try:
        values = [float(v) for v in parts]
    except ValueError:
        raise InputError(f"--centre must be three numbers X,Y,Z, got {text!r}") from None
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise InputError(f"--centre must be three finite numbers X,Y,Z, got {text!r}")
    return np.array(values)


def check_options(args) -> None:
    from windres.errors import InputError

    for option, flag in _FLAGS.items():
        if getattr(args, option) is not None and option not in _OPTIONS[args.kind]:
            raise InputError(f"{flag} does not apply to the {args.kind} formation")
    needs = {"grid": "drones", "cylinder": "drones", "text": "text", "image": "image"}.get(args.kind)
    if needs and getattr(args, needs) is None:
        article = "an" if args.kind[0] in "aeiou" else "a"
        raise InputError(f"{article} {args.kind} formation needs {_FLAGS[needs]}")


def build(args, centre: np.ndarray) -> np.ndarray:
    from windres import formations

    kind, n, spacing = args.kind, args.drones, args.spacing
    if kind == "grid":
        cols = int(np.ceil(np.sqrt(n))) if n and n > 0 else 1
        rows = -(-n // cols) if n and n > 0 else 1
        origin = centre[:2] - spacing * np.array([cols - 1, rows - 1]) / 2.0
        return formations.ground_grid(n, spacing=spacing, z=centre[2], origin=origin)
    if kind == "sphere":
        return formations.sphere(n, spacing=spacing, radius=args.radius, centre=centre)
    if kind == "ring":
        return formations.ring(n, radius=args.radius, centre=centre, spacing=spacing)
    if kind == "cylinder":
        return formations.cylinder(n, spacing=spacing, radius=args.radius, centre=centre)
    if kind == "text":
        return formations.text(args.text, spacing=spacing, n=n, height=args.size, centre=centre)
    return formations.image(args.image, spacing=spacing, n=n, size=args.size, centre=centre)


def run(args) -> int:
    from windres.cli.common import output_path
    from windres.formations import closest_distance, verify_spacing
    from windres.problem import write_positions_csv

    out = output_path(args.output, args.force)
    check_options(args)
    centre = parse_centre(args.centre) if args.centre is not None else np.zeros(3)
    points = build(args, centre)
    if args.centre is None:
        points = points + np.array([0.0, 0.0, DEFAULT_LOWEST - points[:, 2].min()])
    verify_spacing(points, args.spacing, f"the {args.kind} formation")
    write_positions_csv(out, points)
    extent = np.ptp(points, axis=0)
    closest = closest_distance(points)
    closest_text = "one drone" if math.isinf(closest) else f"closest pair {closest:.3f} m"
    print(
        f"wrote {out}: {len(points)} drones ({args.kind}), {extent[0]:.2f} x {extent[1]:.2f} x {extent[2]:.2f} m, "
        f"lowest at {points[:, 2].min():.2f} m, {closest_text}"
    )
    return 0
