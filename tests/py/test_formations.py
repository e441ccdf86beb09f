"""Show formations: each shape has the drones asked for, every pair at least the spacing apart, the
shape it names; 16,000 drones are quick; the CLI writes a CSV the planner reads; bad input refused."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.distance import pdist

from windres import formations
from windres.bitmap_font import _GLYPHS, GLYPH_HEIGHT, GLYPH_WIDTH, text_mask
from windres.errors import InputError
from windres.problem import read_positions_csv

TOL = 1e-9


def assert_spaced(points, spacing):
    """Every pair, checked by brute force (independently of the k-d tree the module uses)."""
    assert pdist(points).min() >= spacing * (1 - TOL)


def write_disc_png(path, filled_fraction=0.8, transparent=False):
    """A black disc on white (or an opaque disc on a transparent background), 200 x 200 pixels."""
    import matplotlib.image as mpimg

    y, x = np.mgrid[0:200, 0:200]
    disc = (x - 99.5) ** 2 + (y - 99.5) ** 2 <= (100 * filled_fraction) ** 2
    if transparent:
        rgba = np.zeros((200, 200, 4))
        rgba[..., 0] = 1.0  # red where opaque: not dark, so only the alpha can say it is inside
        rgba[..., 3] = disc
        mpimg.imsave(path, rgba)
    else:
        mpimg.imsave(path, np.where(disc, 0.0, 1.0), cmap="gray", vmin=0, vmax=1)
    return path


# --- the existing generators keep their behaviour -------------------------------------------------


def test_ground_grid_layout_is_unchanged():
    grid = formations.ground_grid(5, spacing=0.5, z=0.3, origin=(1.0, 2.0))
    expected = [[1.0, 2.0, 0.3], [1.5, 2.0, 0.3], [2.0, 2.0, 0.3], [1.0, 2.5, 0.3], [1.5, 2.5, 0.3]]
    assert np.allclose(grid, expected)


def test_ring_with_a_radius_is_unchanged():
    r = formations.ring(4, 2.0, centre=(1.0, 1.0, 1.5))
    assert np.allclose(r, [[3, 1, 1.5], [1, 3, 1.5], [-1, 1, 1.5], [1, -1, 1.5]])


# --- shapes ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("n", [1, 2, 7, 300, 2000])
def test_sphere_has_n_drones_on_its_radius_and_the_spacing(n):
    pts = formations.sphere(n, spacing=0.8, centre=(1.0, 2.0, 30.0))
    assert pts.shape == (n, 3)
    if n > 1:
        assert_spaced(pts, 0.8)
        radii = np.linalg.norm(pts - [1.0, 2.0, 30.0], axis=1)
        assert np.allclose(radii, radii[0])
        # as tight as the lattice allows: the closest pair is the spacing itself
        assert pdist(pts).min() == pytest.approx(0.8, rel=1e-6)


def test_sphere_from_a_radius_holds_as_many_as_fit():
    pts = formations.sphere(spacing=1.0, radius=10.0)
    assert np.allclose(np.linalg.norm(pts, axis=1), 10.0)
    assert_spaced(pts, 1.0)
    assert 1000 <= len(pts) <= 1450  # about 10.9 per (radius / spacing)^2; hexagonal packing bounds it by 14.5
    with pytest.raises(InputError, match="cannot hold"):  # one more does not fit that radius
        formations.sphere(len(pts) + 1, spacing=1.0, radius=10.0)


def test_sphere_refuses_a_radius_too_small():
    with pytest.raises(InputError, match=r"radius 2 m cannot hold 200 drones 1 m apart \(it needs"):
        formations.sphere(200, spacing=1.0, radius=2.0)


def test_ring_from_the_spacing_lies_in_a_plane_at_its_radius():
    pts = formations.ring(50, centre=(0.0, 0.0, 4.0), spacing=1.5)
    assert pts.shape == (50, 3)
    assert np.all(pts[:, 2] == 4.0)
    radius = np.hypot(pts[:, 0], pts[:, 1])
    assert np.allclose(radius, radius[0])
    assert_spaced(pts, 1.5)
    assert pdist(pts).min() == pytest.approx(1.5, rel=1e-6)


def test_ring_from_a_radius_holds_as_many_as_fit_and_refuses_more():
    pts = formations.ring(None, radius=5.0, spacing=1.0)
    assert len(pts) == 31  # 2 pi 5 / 1 = 31.4
    assert_spaced(pts, 1.0)
    with pytest.raises(InputError, match="holds at most 31 drones 1 m apart, not 32"):
        formations.ring(32, radius=5.0, spacing=1.0)
    with pytest.raises(InputError, match="needs a radius or a spacing"):
        formations.ring(5)


def test_cylinder_stacks_rings_spacing_apart():
    pts = formations.cylinder(300, spacing=0.5, centre=(0.0, 0.0, 3.0))
    assert pts.shape == (300, 3)
    assert_spaced(pts, 0.5)
    assert np.allclose(np.hypot(pts[:, 0], pts[:, 1]), np.hypot(pts[0, 0], pts[0, 1]))
    levels = np.unique(np.round(pts[:, 2], 9))
    assert np.allclose(np.diff(levels), 0.5) and len(levels) > 3
    assert np.mean(levels) == pytest.approx(3.0)


def test_the_font_has_every_letter_and_digit_drawn_in_5_by_7():
    for char in "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789":
        rows = _GLYPHS[char]
        assert len(rows) == GLYPH_HEIGHT and all(len(r) == GLYPH_WIDTH for r in rows), char
        assert any("#" in r for r in rows), char
    assert len({_GLYPHS[c] for c in "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"}) == 36  # all distinct
    assert text_mask("hi").tolist() == text_mask("HI").tolist()


def test_text_stands_in_a_vertical_plane_and_i_is_a_narrow_column():
    i_pts = formations.text("I", spacing=0.5, centre=(0.0, 3.0, 10.0))
    assert np.all(i_pts[:, 1] == 3.0)  # the plane y = 3
    width, height = np.ptp(i_pts[:, 0]), np.ptp(i_pts[:, 2])
    assert width <= 0.5 * height
    hi_pts = formations.text("HI", spacing=0.5, centre=(0.0, 3.0, 10.0))
    assert np.ptp(hi_pts[:, 0]) > 2 * width
    assert np.ptp(hi_pts[:, 2]) == pytest.approx(height)
    assert_spaced(hi_pts, 0.5)
    # H is the left letter: its drones are left of every drone of I in "HI"
    assert (hi_pts[:, 0] < 0).sum() > (hi_pts[:, 0] > 0).sum()


def test_text_with_n_and_a_height_spreads_exactly_n():
    pts = formations.text("SHOW", spacing=1.0, n=120, height=14.0)
    assert pts.shape == (120, 3)
    assert_spaced(pts, 1.0)
    assert np.ptp(pts[:, 2]) <= 14.0 * (1 + 1e-6)


def test_text_with_n_only_grows_to_hold_n():
    pts = formations.text("GO", spacing=1.0, n=5000)
    assert pts.shape == (5000, 3)
    assert_spaced(pts, 1.0)


def test_text_too_small_for_n_is_refused():
    with pytest.raises(InputError, match=r"the text 'HI' 3 m high holds at most \d+ drones 1 m apart, not 500"):
        formations.text("HI", spacing=1.0, n=500, height=3.0)


@pytest.mark.parametrize(
    "text,needle", [("", "the text is empty"), ("   ", "the text is empty"), ("caf\u00e9", "lacks: '\u00e9'")]
)
def test_text_refuses_what_the_font_cannot_draw(text, needle):
    with pytest.raises(InputError, match=needle):
        formations.text(text)


@pytest.mark.parametrize("transparent", [False, True])
def test_a_png_silhouette_has_drones_inside_it_only(tmp_path, transparent):
    path = write_disc_png(tmp_path / "disc.png", transparent=transparent)
    pts = formations.image(path, spacing=0.5, n=400, size=20.0, centre=(0.0, 0.0, 15.0))
    assert pts.shape == (400, 3)
    assert_spaced(pts, 0.5)
    assert np.all(pts[:, 1] == 0.0)
    # the disc (160 pixels across) fills the 20 m crop: a drone sits in a lit pixel, so within 10 m
    # of the centre plus half a pixel's diagonal (0.09 m), never in the corners; and they fill it
    dist = np.hypot(pts[:, 0], pts[:, 2] - 15.0)
    assert dist.max() <= 10.0 + 0.09
    assert dist.max() > 8.5


def test_a_png_silhouette_without_n_fills_the_grid(tmp_path):
    path = write_disc_png(tmp_path / "disc.png")
    pts = formations.image(path, spacing=1.0, size=10.0)
    assert_spaced(pts, 1.0)
    assert 60 <= len(pts) <= 100  # pi 5^2 = 78.5 cells of 1 m^2
    assert np.hypot(pts[:, 0], pts[:, 2]).max() <= 5.0 + 0.05


def test_png_refusals(tmp_path):
    with pytest.raises(InputError, match="file not found"):
        formations.image(tmp_path / "none.png", n=5)
    (tmp_path / "text.png").write_text("not a picture")
    with pytest.raises(InputError, match="cannot read it as an image"):
        formations.image(tmp_path / "text.png", n=5)
    import matplotlib.image as mpimg

    mpimg.imsave(tmp_path / "white.png", np.ones((20, 20)), cmap="gray", vmin=0, vmax=1)
    with pytest.raises(InputError, match="no dark or opaque pixels"):
        formations.image(tmp_path / "white.png", n=5)
    path = write_disc_png(tmp_path / "disc.png")
    with pytest.raises(InputError, match="needs the number of drones or its size"):
        formations.image(path)
    with pytest.raises(InputError, match=r"holds at most \d+ drones 1 m apart, not 1000"):
        formations.image(path, spacing=1.0, n=1000, size=10.0)


@pytest.mark.parametrize(
    "call,needle",
    [
        (lambda: formations.sphere(0), "between 1 and 100,000, got 0"),
        (lambda: formations.sphere(2.5), "whole number"),
        (lambda: formations.sphere(10, spacing=0.0), "spacing must be a positive"),
        (lambda: formations.sphere(10, spacing=float("nan")), "spacing must be a positive"),
        (lambda: formations.sphere(10, centre=(0, 0)), "three finite numbers"),
        (lambda: formations.ground_grid(10, spacing=-1.0), "spacing must be a positive"),
        (lambda: formations.sphere(spacing=0.01, radius=1000.0), "more than 100,000 drones"),
        (lambda: formations.text("A", spacing=0.001, height=100.0), "more than 100,000"),
    ],
)
def test_bad_parameters_are_refused(call, needle):
    with pytest.raises(InputError, match=needle):
        call()


# --- scale -----------------------------------------------------------------------------------------


def test_16000_drones_sphere_and_ground_grid():
    grid = formations.ground_grid(16000, spacing=1.0)
    assert grid.shape == (16000, 3)
    assert formations.closest_distance(grid) >= 1.0 * (1 - TOL)
    sphere = formations.sphere(16000, spacing=1.0, centre=(0.0, 0.0, 50.0))
    assert sphere.shape == (16000, 3)
    assert formations.closest_distance(sphere) >= 1.0 * (1 - TOL)
    assert np.allclose(np.linalg.norm(sphere - [0, 0, 50], axis=1), np.linalg.norm(sphere[0] - [0, 0, 50]))


def test_the_spacing_check_finds_a_close_pair():
    pts = formations.ground_grid(100, spacing=1.0)
    pts[57] = pts[12] + [0.3, 0.0, 0.0]
    assert formations.closest_distance(pts) == pytest.approx(0.3)
    with pytest.raises(InputError, match="0.3 m apart, closer than the spacing 1 m"):
        formations.verify_spacing(pts, 1.0, "test")


# --- CLI -------------------------------------------------------------------------------------------


def test_cli_sphere_round_trip(tmp_path, run_cli):
    code, out, err = run_cli(
        "formation", "sphere", "-n", "500", "--spacing", "0.7", "--centre", "1,2,20", "-o", "s.csv"
    )
    assert code == 0, err
    assert "500 drones" in out
    pts = read_positions_csv(tmp_path / "s.csv")
    assert pts.shape == (500, 3)
    assert pdist(pts).min() >= 0.7 - 1e-5  # written to the micrometre
    assert np.allclose(np.linalg.norm(pts - [1, 2, 20], axis=1), np.linalg.norm(pts[0] - [1, 2, 20]), atol=1e-5)


def test_cli_default_centre_puts_the_lowest_drone_at_half_a_metre(tmp_path, run_cli):
    code, out, err = run_cli("formation", "text", "--text", "HI", "--spacing", "0.5", "-o", "t.csv")
    assert code == 0, err
    pts = read_positions_csv(tmp_path / "t.csv")
    assert pts[:, 2].min() == pytest.approx(0.5)
    # the text block (11 font columns of 0.5 m) is centred over x = 0
    assert pts[:, 0].min() >= -2.75 and pts[:, 0].max() <= 2.75 and pts[:, 0].min() < -2.0


def test_cli_grid_is_centred_on_the_given_centre(tmp_path, run_cli):
    code, out, err = run_cli("formation", "grid", "-n", "9", "--spacing", "2", "--centre", "10,20,0.3", "-o", "g.csv")
    assert code == 0, err
    pts = read_positions_csv(tmp_path / "g.csv")
    assert np.allclose(pts.mean(axis=0), [10, 20, 0.3])
    assert np.allclose(np.ptp(pts, axis=0), [4, 4, 0])


def test_cli_image_round_trip(tmp_path, run_cli):
    write_disc_png(tmp_path / "disc.png")
    code, out, err = run_cli("formation", "image", "--image", "disc.png", "-n", "200", "--size", "30", "-o", "i.csv")
    assert code == 0, err
    assert read_positions_csv(tmp_path / "i.csv").shape == (200, 3)


def test_cli_never_overwrites_without_force(tmp_path, run_cli):
    (tmp_path / "p.csv").write_text("mine\n")
    code, out, err = run_cli("formation", "ring", "-n", "10", "-o", "p.csv")
    assert code == 2 and "already exists; pass --force" in err
    assert (tmp_path / "p.csv").read_text() == "mine\n"
    code, out, err = run_cli("formation", "ring", "-n", "10", "-o", "p.csv", "--force")
    assert code == 0, err
    assert read_positions_csv(tmp_path / "p.csv").shape == (10, 3)


@pytest.mark.parametrize(
    "args,needle",
    [
        (["grid"], "a grid formation needs -n"),
        (["image", "-n", "5"], "an image formation needs --image"),
        (["text", "--text", "A", "--radius", "3"], "--radius does not apply to the text formation"),
        (["sphere", "-n", "5", "--size", "3"], "--size does not apply to the sphere formation"),
        (["sphere", "-n", "100", "--radius", "1"], "cannot hold 100 drones"),
        (["sphere", "-n", "5", "--centre", "1,2"], "--centre must be three finite numbers"),
        (["sphere", "-n", "5", "--centre", "a,b,c"], "--centre must be three numbers"),
        (["text", "--text", "HI", "-n", "500", "--size", "3"], "holds at most"),
        (["text", "--text", "\u00e9"], "the built-in font lacks"),
        (["image", "--image", "none.png", "-n", "3"], "none.png: file not found"),
        (["grid", "-n", "0"], "between 1 and 100,000"),
        (["ring", "-n", "5", "--spacing", "-1"], "spacing must be a positive"),
    ],
)
def test_cli_refusals_are_one_line_and_write_nothing(tmp_path, run_cli, args, needle):
    code, out, err = run_cli("formation", *args, "-o", "x.csv")
    assert code == 2
    assert "Traceback" not in err
    lines = [line for line in err.strip().splitlines() if line.strip()]
    assert len(lines) == 1 and needle in lines[0], err
    assert not (tmp_path / "x.csv").exists()
