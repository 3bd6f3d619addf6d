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
    assert tilt < 5.0, (leaf, tilt)
    assert abs(data.qpos[2] - height / 2) < 0.002, (leaf, data.qpos[2], height / 2)
    assert np.hypot(*data.qpos[:2]) < 0.003
