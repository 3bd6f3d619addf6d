"""A bounded exit for long-running processes (the graph's nodes).

When the process's middleware has stopped, its executor is woken (a wait that missed the stop
returns into the normal shutdown), and the process gets `grace_s` to finish; a shutdown that
stalls (a callback that never returns, a middleware thread that never joins) would otherwise leave
a process that holds its services in the graph without serving them. On the deadline every
thread's stack goes to stderr, so the stall can be found, and the process exits with status 1.
SIGUSR1 prints the same stacks at any time without stopping the process.
"""

from __future__ import annotations

import faulthandler
import os
import signal
import sys
import threading
import time
from collections.abc import Callable

STACK_DUMP_SIGNAL = signal.SIGUSR1
# the interpreter's own finalisation can stall where no Python thread runs; faulthandler's timer
# is a C thread that still fires there, this long after the Python deadline
FINALISATION_MARGIN_S = 2.0


def exit_within_after_stop(name: str, stopped: Callable[[], bool], grace_s: float = 5.0,
                           poll_s: float = 0.1, wake: Callable[[], None] | None = None) -> threading.Thread:
    """Watch `stopped()` from a daemon thread; when it first returns true, call `wake()` (an
    executor's wake: a wait that missed the stop returns and sees it), and `grace_s` later, if the
    process is still running, print its threads' stacks to stderr and exit with status 1."""
    if grace_s <= 0 or poll_s <= 0:
        raise ValueError("grace_s and poll_s must be positive")
    faulthandler.register(STACK_DUMP_SIGNAL, file=sys.stderr, all_threads=True)

    def has_stopped() -> bool:
        try:
            return bool(stopped())
        except Exception:  # noqa: BLE001 - a context torn down under the check has stopped too
            return True

    def watch() -> None:
        while not has_stopped():
            time.sleep(poll_s)
        if wake is not None:
            try:
                wake()
            except Exception:  # noqa: BLE001 - an executor already torn down needs no waking
                pass
        faulthandler.dump_traceback_later(grace_s + FINALISATION_MARGIN_S, exit=True, file=sys.stderr)
        time.sleep(grace_s)
        print(f"[{name}] shutdown did not finish within {grace_s:g} s; the stacks of its threads follow, "
              "then it exits with status 1", file=sys.stderr, flush=True)
        faulthandler.dump_traceback(file=sys.stderr, all_threads=True)
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(1)

    thread = threading.Thread(target=watch, name=f"{name}-exit-watchdog", daemon=True)
    thread.start()
    return thread
