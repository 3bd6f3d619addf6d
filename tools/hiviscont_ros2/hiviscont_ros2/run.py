"""`ros2 run <pkg> <exe> [args]`: find the executable through the ament index and exec it."""

from __future__ import annotations

import os
from pathlib import Path


class RunError(RuntimeError):
    """The package or executable cannot be found; the text is what ros2cli prints."""


def executable_paths(prefix: Path, package: str) -> list[Path]:
    """Every executable file under <prefix>/lib/<package>, skipping hidden folders (as ros2pkg)."""
    base = prefix / "lib" / package
    found: list[Path] = []
    for dirpath, dirnames, filenames in os.walk(base):
        dirnames[:] = sorted(d for d in dirnames if not d.startswith("."))
        for filename in sorted(filenames):
            path = Path(dirpath) / filename
            if os.access(path, os.X_OK) and path.is_file():
                found.append(path)
    return found


def find_executable(package: str, executable: str) -> Path:
    from ament_index_python.packages import PackageNotFoundError, get_package_prefix

    try:
        prefix = Path(get_package_prefix(package))
    except (PackageNotFoundError, ValueError):
        raise RunError(f"Package '{package}' not found") from None
    matches = [p for p in executable_paths(prefix, package) if p.name == executable]
    if not matches:
        raise RunError("No executable found")
    if len(matches) > 1:
        raise RunError("Multiple executables found:" + "".join(f"\n- {p}" for p in matches))
    return matches[0]


RUN_MESSAGE_PREFIX = "[ros2run]:"
# a node's own deadline after it stops is 5 s (hiviscont.process_exit); this one ends what that misses
STOP_DEADLINE_S = 8.0


def run_executable(path: Path, argv: list[str], prefix: str | None = None,
                   stop_deadline_s: float = STOP_DEADLINE_S) -> int:
    """Run the executable as a child, as ros2cli does, and return its exit status; a failure is
    reported as `[ros2run]: Process exited with failure N` (or the signal's name when killed).
    SIGINT to the process group reaches the child directly; SIGTERM to this process is passed on
    (ros2cli does not, which leaves the node running when only `ros2 run` is terminated), and a
    child still running `stop_deadline_s` later is asked for its threads' stacks (SIGUSR1, see
    hiviscont.process_exit) and killed, as launch ends a process that ignores SIGTERM. The child
    gets SIGTERM when this process dies, even by SIGKILL, so no node outlives its `ros2 run`."""
    import shlex
    import signal
    import subprocess
    import sys
    import threading
    import time

    command = [*(shlex.split(prefix) if prefix else []), str(path), *argv]
    sys.stdout.flush()
    sys.stderr.flush()
    try:
        process = subprocess.Popen(command, preexec_fn=_terminate_with_parent)
    except OSError as exc:
        raise RunError(f"Failed to run '{command[0]}': {exc.strerror}") from None

    def end_if_running() -> None:
        if process.poll() is None:
            print(RUN_MESSAGE_PREFIX, f"{path.name} did not stop within {stop_deadline_s:g} s of SIGTERM: "
                  "its threads' stacks, then SIGKILL", file=sys.stderr, flush=True)
            process.send_signal(signal.SIGUSR1)
            time.sleep(0.5)
            process.kill()

    deadline = threading.Timer(stop_deadline_s, end_if_running)
    deadline.daemon = True

    def forward(signum, _frame) -> None:
        if process.poll() is None:
            process.send_signal(signum)
            if deadline.ident is None:  # the first SIGTERM starts the deadline
                deadline.start()

    signal.signal(signal.SIGTERM, forward)
    # the child shares the terminal's process group and gets Ctrl-C itself: just wait for it
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    returncode = process.wait()
    if returncode != 0:
        if returncode < 0 and -returncode in signal.valid_signals():
            print(RUN_MESSAGE_PREFIX, signal.strsignal(-returncode), flush=True)
        else:
            print(RUN_MESSAGE_PREFIX, f"Process exited with failure {returncode}", flush=True)
    return returncode


def _terminate_with_parent() -> None:
    """In the child before exec: SIGTERM when the parent dies (Linux prctl PR_SET_PDEATHSIG)."""
    import ctypes
    import signal

    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGTERM), 0, 0, 0)  # 1: PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass  # not Linux: the node may outlive a killed `ros2 run`, as with ros2cli


def package_prefix(package: str) -> Path:
    from ament_index_python.packages import PackageNotFoundError, get_package_prefix

    try:
        return Path(get_package_prefix(package))
    except (PackageNotFoundError, ValueError):
        raise RunError("Package not found") from None


def package_executables(package: str | None) -> list[tuple[str, str]]:
    """(package, executable name) pairs, as `ros2 pkg executables` prints them."""
    from ament_index_python.packages import get_packages_with_prefixes

    packages = get_packages_with_prefixes()
    if package is not None and package not in packages:
        raise RunError("Package not found")
    names = [package] if package is not None else sorted(packages)
    pairs = []
    for name in names:
        for path in executable_paths(Path(packages[name]), name):
            pairs.append((name, str(path.relative_to(Path(packages[name]) / "lib" / name))))
    return sorted(pairs)


def package_names() -> list[str]:
    """`ros2 pkg list`: every package of the ament index, sorted."""
    from ament_index_python.packages import get_packages_with_prefixes

    return sorted(get_packages_with_prefixes())


def package_xml(package: str, tag: str | None) -> str:
    """`ros2 pkg xml <pkg> [-t TAG]`: the package manifest, or the text of each TAG element."""
    import xml.etree.ElementTree as ElementTree

    from ament_index_python.packages import PackageNotFoundError, get_package_share_directory

    try:
        share = Path(get_package_share_directory(package))
    except (PackageNotFoundError, ValueError):
        raise RunError("Package not found") from None
    path = share / "package.xml"
    if not path.is_file():
        raise RunError(f"Could not find package.xml of package '{package}' ({path})")
    text = path.read_text()
    if tag is None:
        return text.rstrip("\n")
    values = [element.text or "" for element in ElementTree.fromstring(text).findall(tag)]
    if not values:
        raise RunError(f"No '{tag}' tag in package.xml of package '{package}'")
    return "\n".join(values)
