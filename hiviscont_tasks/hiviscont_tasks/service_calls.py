"""One way to call a ROS 2 service from a node whose executor spins in another thread.

`call_async` plus an event set by the future's done callback: the caller blocks on the event with
a timeout, never on the executor (a blocking call inside a callback of a single-threaded executor
deadlocks). While it waits it watches the graph: a server that leaves it (its node stopped or
died) ends the call at once with a clear error, not at the timeout. A late answer is dropped with
`remove_pending_request`, so it cannot arrive after the caller has given up.
"""

from __future__ import annotations

import threading
import time

GONE_AFTER_S = 0.3  # the server absent from the graph this long: it is gone, not flickering


class ServiceCallError(RuntimeError):
    """The service was unavailable, did not answer in time, left the graph, raised, or failed."""


class ServiceTimeout(ServiceCallError):
    """The service stayed in the graph but gave no answer in time."""


def call_service(client, request, timeout_s: float, wait_for_service_s: float = 5.0):
    """The response of `client` to `request`, or ServiceCallError with a reason a person can act on."""
    if not client.wait_for_service(timeout_sec=min(timeout_s, wait_for_service_s)):
        raise ServiceCallError(f"service {client.srv_name} is not available (is its node running?)")
    future = client.call_async(request)
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    deadline = time.monotonic() + timeout_s
    missing_since = None
    while not done.wait(max(0.0, min(0.1, deadline - time.monotonic()))):
        now = time.monotonic()
        if now >= deadline:
            client.remove_pending_request(future)
            raise ServiceTimeout(f"service {client.srv_name} did not answer within {timeout_s:.0f} s")
        if client.service_is_ready():
            missing_since = None
        elif missing_since is None:
            missing_since = now
        elif now - missing_since >= GONE_AFTER_S:
            client.remove_pending_request(future)
            raise ServiceCallError(f"service {client.srv_name} left the graph while handling the call "
                                   "(its node stopped or died)")
    response = future.result()
    if response is None:
        raise ServiceCallError(f"service {client.srv_name} failed: {future.exception()}")
    return response
