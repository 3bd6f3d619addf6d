"""The task node's modes: every transition checked and made atomically."""

from __future__ import annotations

import threading

from hiviscont.tasks.modes import BUILDING, DEMONSTRATING, IDLE, TaskModes


def test_a_demonstration_is_discarded_only_by_an_explicit_restart():
    modes = TaskModes()
    assert modes.start_demonstration().accepted and modes.mode == DEMONSTRATING
    second = modes.start_demonstration(objects_recorded=3)
    assert not second.accepted and "3 object(s) recorded" in second.message and modes.mode == DEMONSTRATING
    first_id = modes.demonstration_id
    assert modes.restart_demonstration().accepted and modes.demonstration_id == first_id + 1
    assert not modes.start_build().accepted  # finish first
    assert modes.finish_demonstration().accepted and modes.mode == IDLE
    assert not modes.finish_demonstration().accepted


def test_only_one_of_many_simultaneous_build_starts_wins():
    modes = TaskModes()
    barrier = threading.Barrier(16)
    outcomes = []

    def start():
        barrier.wait()
        outcomes.append(modes.start_build().accepted)

    threads = [threading.Thread(target=start) for _ in range(16)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert outcomes.count(True) == 1 and modes.mode == BUILDING
    assert not modes.start_demonstration().accepted and not modes.restart_demonstration().accepted
    assert modes.build_ended().accepted and modes.mode == IDLE
