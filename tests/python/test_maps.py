"""Maps and fields: every loader, numpy round trips, zero-copy views, error classes."""
import gc
import sys
import weakref

import numpy as np
import pytest

import chargenav as cn
from conftest import DATA, shared


def test_load_every_format(paper20, depot):
    assert (paper20.width, paper20.height, paper20.resolution) == (20, 20, 1.0)
    assert paper20.start is not None and paper20.goal is not None
    assert depot.resolution == pytest.approx(0.05)
    m = cn.load_map(str(shared("movingai", "arena.map")), movingai_resolution=0.5)
    assert m.resolution == 0.5 and m.start is None
    barn = sorted(shared("barn").rglob("*.npy"))
    grids = [p for p in barn if "grid" in p.name]
    if grids:
        b = cn.load_map(str(grids[0]), npy_resolution=0.15)
        assert b.resolution == pytest.approx(0.15)
    assert "GridMap(20x20 cells" in repr(paper20)


def test_numpy_round_trip_both_orders_and_dtypes(paper20):
    occ = paper20.to_numpy()
    assert occ.dtype == np.bool_ and occ.shape == paper20.shape == (20, 20)
    # Row 0 is the bottom row: the text file's last line.
    lines = [l for l in (DATA / "maps" / "paper_20x20.txt").read_text().splitlines() if l and not l.startswith("#")]
    assert [c == "#" for c in lines[-1]] == list(occ[0])
    img = paper20.to_numpy(image_order=True, dtype="uint8")
    assert img.dtype == np.uint8 and (img[::-1] == occ).all()
    for back in (cn.GridMap.from_numpy(occ, 1.0), cn.GridMap.from_numpy(img, image_order=True),
                 cn.GridMap.from_numpy(occ.astype(np.int64)), cn.GridMap.from_numpy(np.asfortranarray(occ))):
        assert back == paper20
    m = cn.GridMap.from_numpy(np.zeros((3, 5), bool), resolution=0.25, origin=(-1.0, 2.0))
    assert m.shape == (3, 5) and m.extent == (-1.0, 0.25, 2.0, 2.75)
    assert m.world_to_cell(-0.9, 2.3) == (0, 1) and m.cell_center(0, 0) == (-0.875, 2.125)


def test_random_numpy_round_trip():
    rng = np.random.default_rng(7)
    a = rng.random((37, 53)) < 0.3
    m = cn.GridMap.from_numpy(a, 0.1, (1.5, -2.0))
    assert (m.to_numpy() == a).all() and m.obstacle_count == int(a.sum())
    assert all(m.blocked(x, y) == a[y, x] for y in range(0, 37, 5) for x in range(0, 53, 7))


def test_from_numpy_errors():
    with pytest.raises(ValueError, match="2-D"):
        cn.GridMap.from_numpy(np.zeros(5, bool))
    with pytest.raises(ValueError, match="bool or integer"):
        cn.GridMap.from_numpy(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="resolution"):
        cn.GridMap.from_numpy(np.zeros((3, 3), bool), resolution=-1.0)
    with pytest.raises(ValueError, match="origin"):
        cn.GridMap.from_numpy(np.zeros((3, 3), bool), origin=(1.0,))


def test_load_errors(tmp_path):
    with pytest.raises(FileNotFoundError) as e:
        cn.load_map(str(tmp_path / "missing.yaml"))
    assert e.value.filename == str(tmp_path / "missing.yaml") and "missing.yaml" in str(e.value)
    bad = tmp_path / "bad.txt"
    bad.write_text("..#\n.x.\n")
    with pytest.raises(cn.ParseError) as e:
        cn.load_map(str(bad))
    assert isinstance(e.value, ValueError)
    assert e.value.file == str(bad) and e.value.line == 2 and str(e.value).startswith(f"{bad}:2:")
    (tmp_path / "map.bmp").write_bytes(b"BM")
    with pytest.raises(cn.ParseError, match="supported"):
        cn.load_map(str(tmp_path / "map.bmp"))
    with pytest.raises(ValueError, match="unknown"):
        cn.load_map(str(DATA / "maps" / "paper_20x20.txt"), unknown="maybe")
    with pytest.raises(TypeError):
        cn.load_map(str(DATA / "maps" / "paper_20x20.txt"), resolution=2.0)


def brute_force_clearance(occ, res):
    """Distance from each cell centre to the nearest obstacle square (numpy, O(N^2))."""
    ys, xs = np.nonzero(occ)
    out = np.empty(occ.shape)
    for y in range(occ.shape[0]):
        for x in range(occ.shape[1]):
            dx = np.maximum(np.abs(xs - x) - 0.5, 0.0)
            dy = np.maximum(np.abs(ys - y) - 0.5, 0.0)
            out[y, x] = res * np.sqrt(dx * dx + dy * dy).min()
    return out


def test_fields_values_cross_checked(paper20):
    occ = paper20.to_numpy()
    d = cn.distance_field(paper20)
    assert np.allclose(d.values, brute_force_clearance(occ, 1.0), rtol=0, atol=1e-12)
    ob = cn.obstacle_influence(paper20)
    ys, xs = np.nonzero(occ)
    y, x = 4, 7
    expected = (1.0 / (1.0 + np.hypot(xs - x, ys - y))).sum()  # SPEC Eq. 3, every obstacle cell
    assert ob.values[y, x] == pytest.approx(expected, rel=1e-12)
    e = cn.obstacle_density(paper20, 2.0)
    inside = np.hypot(xs - x, ys - y) <= 2.0 * (1 + 1e-9)
    assert e.counts[y, x] == inside.sum()
    assert e.values[y, x] == pytest.approx(inside.sum() / (np.pi * 4.0))


def test_fields_are_views_without_copy(depot):
    d = cn.distance_field(depot)
    v = d.values
    # 1. The array's memory is the library's buffer: the padded view starts at its address,
    #    the interior view one padded row and one cell later.
    stride = depot.width + 2
    assert d.padded.__array_interface__["data"][0] == d.data_address
    assert v.__array_interface__["data"][0] == d.data_address + (stride + 1) * 8
    assert v.strides == (stride * 8, 8) and not v.flags.owndata and not v.flags.writeable
    # 2. Two accesses share memory (no copy per access) and the array's base is the field.
    assert np.shares_memory(v, d.values) and np.shares_memory(v, d.padded)
    assert v.base is d
    ob = cn.obstacle_influence(depot, truncation_radius_m=1.5, scaling="area_fraction", outside_is_obstacle=True)
    assert ob.values.__array_interface__["data"][0] == ob.data_address + (stride + 1) * 8
    e = cn.obstacle_density(depot, 1.5, outside_is_obstacle=True)
    assert e.counts.__array_interface__["data"][0] == e.data_address + (stride + 1) * 4 and e.counts.base is e
    occ = depot.occupancy_view()
    assert occ.base is depot and (occ == depot.to_numpy()).all()
    with pytest.raises(ValueError):
        v[0, 0] = 1.0  # read-only: the library shares its fields read-only


def test_view_keeps_its_owner_alive():
    m = cn.GridMap.from_numpy(np.eye(30, dtype=bool))
    d = cn.distance_field(m)
    w = weakref.ref(d)
    v = d.values
    before = sys.getrefcount(d)
    del d
    gc.collect()
    assert w() is not None  # the array holds the field
    assert np.array_equal(v, brute_force_clearance(np.eye(30, dtype=bool), 1.0))
    del v
    gc.collect()
    assert w() is None and before >= 2  # ... and releases it with the last view


def test_field_errors(paper20):
    with pytest.raises(ValueError, match="radius"):
        cn.obstacle_density(paper20, 0.0)
    with pytest.raises(ValueError):
        cn.obstacle_influence(paper20, truncation_radius_m=-1.0)
    with pytest.raises(ValueError, match="area_fraction|radius"):
        cn.obstacle_influence(paper20, scaling="area_fraction")
    with pytest.raises(ValueError, match="method"):
        cn.obstacle_influence(paper20, method="magic")
