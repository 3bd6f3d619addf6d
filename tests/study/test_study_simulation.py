"""The study's layouts in the real simulator (hiviscont.robot.simulation, no ROS).

Spawning every public session's demonstration and inventory checks the pose conventions the
runner sends (base frame, yaw, resting height) against the simulator, and scoring its ground
truth checks that scoring reads the simulator the way the layout was written.
"""

from __future__ import annotations

import pytest

from hiviscont.paths import sim_assets_dir
from hiviscont.study.scoring import PlacedObject, score_build
from hiviscont.study.session import load_sessions, plan_session

simulation = pytest.importorskip("hiviscont.robot.simulation")

SESSIONS = load_sessions([sim_assets_dir() / "study"])


def ground_truth(sim) -> list[PlacedObject]:
    return [PlacedObject(o.name, o.object_type, o.position[0], o.position[1], o.yaw, o.position[2])
            for o in sim.ground_truth()]


@pytest.fixture(scope="module")
def sim():
    return simulation.Simulation(simulation.SimConfig())


@pytest.mark.parametrize("session", SESSIONS, ids=[s.id for s in SESSIONS])
def test_demonstration_and_inventory_spawn_and_stay_put(sim, session):
    plan = plan_session(session)
    sim.reset()
    for pose in plan.demonstration:  # one by one, as the runner does
        sim.spawn([simulation.SpawnRequest(pose.name, pose.object_type, (pose.x, pose.y, pose.z), pose.yaw)])
    sim.spawn([simulation.SpawnRequest(i.name, i.object_type, (i.x, i.y, i.z), i.yaw) for i in plan.inventory])
    sim.step(0.5)
    truth = ground_truth(sim)
    assert len(truth) == len(plan.demonstration) + len(plan.inventory)
    score = score_build(session, truth)
    # The demonstrated structure sits exactly at the nominal layout; only the requested changes differ.
    changed = sum(shown.object_type != wanted for shown, wanted in zip(session.demonstration, session.expected))
    assert score.node_accuracy == pytest.approx(1 - changed / session.node_count)
    assert all(node.position_ok and node.position_error_m < 0.002 for node in score.nodes)
    assert score.overlaps == [] and score.unmatched_placed == []


@pytest.mark.parametrize("session", SESSIONS[:2], ids=[s.id for s in SESSIONS[:2]])
def test_a_close_inventory_spawns_and_stays_put(sim, session):
    plan = plan_session(session, inventory="close")
    sim.reset()
    sim.spawn([simulation.SpawnRequest(i.name, i.object_type, (i.x, i.y, i.z), i.yaw) for i in plan.inventory])
    sim.step(0.5)
    for item in plan.inventory:
        pose = sim.object_pose(item.name)
        assert abs(pose.position[0] - item.x) < 0.001 and abs(pose.position[1] - item.y) < 0.001, item
