"""The reliability benchmark's seeded small version (20 malformed requests per service), as CI runs
it: the whole graph in separate processes, fuzz, two bursts and kill -9 of every node mid-call."""

from __future__ import annotations

import math

import pytest

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def test_quick_reliability_bench(tmp_path):
    from hiviscont.reliability.bench import run

    result = run(tmp_path, quick=True)
    assert result["totals"]["crashes"] == 0 and result["totals"]["hangs"] == 0, result["services"]
    for name, counts in result["services"].items():
        assert counts["sent"] == 20, name  # every service, the memory-history ones included
        assert counts.get("errors_without_message", 0) == 0, (name, counts)
    assert result["services"]["/concepts/teach"]["memory_identical_after_refusals"]
    assert result["services"]["/utterance"]["task_node_alive"]
    # latencies are the benchmark's figures (reported, not asserted here: a loaded CI machine varies)
    assert math.isfinite(result["burst"]["max_service_latency_s"]), result["burst"]
    faults = result["faults"]
    assert faults["acknowledged_teach"]["success"], faults["acknowledged_teach"]
    for node in ("sim_robot", "perception", "concept_server", "task_node"):
        assert faults[node]["restarted"], (node, faults[node])
        assert faults[node]["lost_acknowledged"] == 0, (node, faults[node])
        assert faults[node]["error_after_s"] < 5.0, (node, faults[node])  # not the 30 s call timeout
    assert faults["concept_server"]["listed_after_restart"], faults["concept_server"]
