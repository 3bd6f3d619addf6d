"""hiviscont.process_exit: a process whose shutdown stalls exits on its deadline with its stacks."""

import signal
import subprocess
import sys
import textwrap
import time

import pytest

STALLED = textwrap.dedent("""
    import threading, time
    from hiviscont.process_exit import exit_within_after_stop

    stop = threading.Event()
    exit_within_after_stop("stalled", stopped=stop.is_set, grace_s=1.0)
    never = threading.Event()
    threading.Thread(target=never.wait, name="stuck_callback").start()  # not a daemon: exit waits for it
    print("running", flush=True)
    time.sleep(0.3)
    stop.set()
""")

CLEAN = textwrap.dedent("""
    import threading, time
    from hiviscont.process_exit import exit_within_after_stop

    stop = threading.Event()
    exit_within_after_stop("clean", stopped=stop.is_set, grace_s=1.0)
    stop.set()
    print("done", flush=True)
""")


def test_a_stalled_shutdown_exits_on_its_deadline_with_the_stacks():
    started = time.monotonic()
    result = subprocess.run([sys.executable, "-c", STALLED], capture_output=True, text=True, timeout=30)
    elapsed = time.monotonic() - started
    assert result.returncode == 1, result.stderr
    assert 1.0 <= elapsed < 10.0
    assert "[stalled] shutdown did not finish within 1 s" in result.stderr
    assert "stuck_callback" in result.stderr or "in wait" in result.stderr, result.stderr


def test_a_clean_exit_is_not_delayed_or_changed():
    started = time.monotonic()
    result = subprocess.run([sys.executable, "-c", CLEAN], capture_output=True, text=True, timeout=30)
    assert result.returncode == 0 and result.stdout.strip() == "done", result.stderr
    assert time.monotonic() - started < 10.0
    assert "did not finish" not in result.stderr


def test_sigusr1_prints_the_stacks_and_the_process_goes_on():
    script = "import threading, time\n" \
             "from hiviscont.process_exit import exit_within_after_stop\n" \
             "exit_within_after_stop('probe', stopped=lambda: False)\n" \
             "print('ready', flush=True)\n" \
             "time.sleep(2.0)\n" \
             "print('still running', flush=True)\n"
    process = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
    assert process.stdout.readline().strip() == "ready"
    process.send_signal(signal.SIGUSR1)
    out, err = process.communicate(timeout=30)
    assert process.returncode == 0 and "still running" in out
    assert "Thread" in err and "line" in err, err


def test_the_deadline_must_be_positive():
    from hiviscont.process_exit import exit_within_after_stop

    with pytest.raises(ValueError):
        exit_within_after_stop("bad", stopped=lambda: True, grace_s=0.0)


def test_the_stop_wakes_a_waiting_executor_once():
    # in a process of its own: the watchdog would end the test process at its deadline
    script = textwrap.dedent("""
        import threading, time
        from hiviscont.process_exit import exit_within_after_stop

        stop, woken = threading.Event(), []
        exit_within_after_stop("wakes", stopped=stop.is_set, grace_s=30.0, poll_s=0.01,
                               wake=lambda: woken.append(1))
        stop.set()
        time.sleep(0.5)
        print("woken", len(woken), flush=True)
    """)
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=30)
    assert result.returncode == 0 and result.stdout.strip() == "woken 1", result.stderr
