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


def exec_executable(path: Path, argv: list[str], prefix: str | None = None) -> None:
    """Replace this process by the executable, so signals (SIGINT to the process group, SIGTERM to
    the pid) reach the node directly and its exit status is the command's."""
    import shlex
    import sys

    command = [*(shlex.split(prefix) if prefix else []), str(path), *argv]
    sys.stdout.flush()
    sys.stderr.flush()
    if prefix:
        os.execvp(command[0], command)
    os.execv(str(path), command)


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
