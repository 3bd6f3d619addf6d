"""Zoo figurines: sizes, naming convention, distinct looks, and they rest stably on a table."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from hiviscont.domains.figurines import figurine_leaves, figurine_model
from hiviscont.domains.hierarchy import load_domain
from hiviscont.domains.objects import object_body_xml, object_footprint


def test_figurines_cover_the_zoo_animals_and_plants() -> None:
    zoo = load_domain("zoo")
    assert set(figurine_leaves()) == set(zoo.leaves_of("living_thing"))
    for leaf in figurine_leaves():
        size = figurine_model(leaf).size_xyz
        assert 0.04 - 1e-9 <= max(size) <= 0.08 + 1e-9, (leaf, size)


def test_figurines_differ_in_shape_or_colour() -> None:
    signatures = {}
    for leaf in figurine_leaves():
        model = figurine_model(leaf)
        colours = sorted({tuple(round(c, 2) for c in p.rgba[:3]) for p in model.parts})
        signatures[leaf] = (tuple(round(v, 3) for v in model.size_xyz), tuple(colours))
    assert len(set(signatures.values())) == len(signatures)


@pytest.mark.parametrize("leaf", load_domain("zoo").leaves)
def test_objects_rest_upright_on_the_table(leaf: str) -> None:
    length, width, height = object_footprint("zoo", leaf)
    body = object_body_xml("zoo", leaf, "thing", (0.0, 0.0, height / 2 + 0.001))
    model = mujoco.MjModel.from_xml_string(
        f'<mujoco><option timestep="0.002"/><worldbody><geom type="plane" size="1 1 .1"/>{body}'
        "</worldbody></mujoco>")
    names = [model.geom(g).name for g in range(model.ngeom) if model.geom_bodyid[g] != 0]
    assert names and all(n.startswith("thing/") for n in names)
    data = mujoco.MjData(model)
    for _ in range(500):
        mujoco.mj_step(model, data)
    w, x, y, z = data.qpos[3:7]
    tilt = np.degrees(2 * np.arccos(min(1.0, np.hypot(w, z))))  # rotation away from a pure yaw
    assert tilt < 3.0, (leaf, tilt)
    assert abs(data.qpos[2] - height / 2) < 0.002, (leaf, data.qpos[2], height / 2)
    assert np.hypot(*data.qpos[:2]) < 0.003


def test_a_figurine_body_frame_is_the_centre_of_its_exact_box() -> None:
    for leaf in figurine_leaves():
        model = figurine_model(leaf)
        lows, highs = zip(*(part.exact_aabb() for part in model.parts))
        low, high = np.min(lows, axis=0), np.max(highs, axis=0)
        low[2] = max(low[2], -model.size_xyz[2] / 2)  # parts sunk below the ground plane do not count
        assert np.allclose((low + high)[:2] / 2, 0.0, atol=1e-9), leaf
        assert np.allclose(high - low, model.size_xyz, atol=1e-9), leaf
        # the exact box is inside the boxes of the parts turned with them
        loose = np.max([part.aabb()[1] for part in model.parts], axis=0)
        assert np.all(high <= loose + 1e-12), leaf


def test_exact_half_extents_of_turned_primitives() -> None:
    from hiviscont.domains.figurines import _quat_euler, _quat_to_mat, geom_half_extents

    turn = _quat_to_mat(_quat_euler(0, 0, 90))
    assert np.allclose(geom_half_extents("ellipsoid", (0.03, 0.01, 0.02), turn), (0.01, 0.03, 0.02))
    tilt = _quat_to_mat(_quat_euler(0, 45, 0))
    # an ellipsoid turned 45 degrees about y reaches sqrt((a^2 + c^2) / 2) along x, less than its box
    assert np.isclose(geom_half_extents("ellipsoid", (0.03, 0.01, 0.01), tilt)[0], np.sqrt((0.03**2 + 0.01**2) / 2))
    assert np.isclose(geom_half_extents("capsule", (0.01, 0.02), tilt)[0], 0.02 * np.sqrt(0.5) + 0.01)
    assert np.isclose(geom_half_extents("cylinder", (0.01, 0.02), tilt)[2], 0.02 * np.sqrt(0.5) + 0.01 * np.sqrt(0.5))
