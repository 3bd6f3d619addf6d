"""Clutter props: they rest where they are put, perception finds them with their size, and study
sessions accept them in the inventory (never elsewhere)."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from hiviscont.domains.props import is_prop, prop, prop_types


def test_props_rest_where_spawned_and_are_segmented_at_their_size():
    from hiviscont.perception.segmenter import make_segmenter
    from hiviscont.robot.simulation import Simulation, SpawnRequest

    sim = Simulation()
    try:
        requests = [SpawnRequest("", kind, (0.40 + 0.06 * i, -0.22, 0.0), 0.3 * i) for i, kind in enumerate(prop_types())]
        sim.spawn(requests)
        sim.step(1.0)
        truth = {pose.name: pose for pose in sim.ground_truth()}
        assert len(truth) == len(requests)
        for request, (name, pose) in zip(requests, sorted(truth.items(), key=lambda item: item[1].position[0])):
            assert np.hypot(pose.position[0] - request.position_xyz[0], pose.position[1] - request.position_xyz[1]) < 0.002
            assert abs(pose.position[2] - prop(request.object_type).size_xyz[2] / 2) < 0.002
        rgb, depth = sim.render_rgbd("pick_camera")
        detections = make_segmenter("table").segment(rgb, depth, sim.camera_intrinsics("pick_camera"),
                                                     sim.camera_pose("pick_camera"))
        assert len(detections) == len(requests)
        for detection in detections:
            name, pose = min(truth.items(), key=lambda item: np.hypot(*(detection.centroid_base[:2] - item[1].position[:2])))
            length, width, height = sim.object_size(name)
            assert np.hypot(*(detection.centroid_base[:2] - pose.position[:2])) < 0.004
            assert abs(detection.footprint.height - height) < 0.003
            assert abs(detection.footprint.length - max(length, width)) < 0.006
    finally:
        sim.close()


def test_sessions_take_props_in_the_inventory_only():
    from hiviscont.paths import sim_assets_dir
    from hiviscont.study.session import check_session, load_sessions, parse_session

    clutter = load_sessions(sorted((sim_assets_dir() / "study_clutter").glob("*.yaml")))
    assert clutter and all(check_session(s).valid for s in clutter)
    assert all(any(is_prop(item) for item in s.inventory) for s in clutter)
    entry = dict(yaml.safe_load((sim_assets_dir() / "study" / "pub-01.yaml").read_text()))
    entry["expected"] = ["prop_can", *entry["expected"][1:]]
    problems = check_session(parse_session(entry)).problems
    assert any("expected: unknown house leaf 'prop_can'" in p for p in problems)
    with pytest.raises(KeyError):
        prop("prop_unicorn")
