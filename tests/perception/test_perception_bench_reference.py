"""The perception benchmark's machine reference: a fixed workload timed beside the latencies."""

import math

import cv2
import torch

from hiviscont.perception.bench import machine_reference_ms


def test_machine_reference_is_a_best_of_time_on_the_threads_set():
    threads = cv2.getNumThreads(), torch.get_num_threads()
    cv2.setNumThreads(1)
    torch.set_num_threads(1)
    try:
        once, best = machine_reference_ms(repeats=1), machine_reference_ms(repeats=3)
    finally:
        cv2.setNumThreads(threads[0])
        torch.set_num_threads(threads[1])
    assert math.isfinite(once) and math.isfinite(best)
    # a few milliseconds on a 2-core CI machine: a frame's work, not a frame
    assert 0.1 < best < 200.0 and 0.1 < once < 400.0
