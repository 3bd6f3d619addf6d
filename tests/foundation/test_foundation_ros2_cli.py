"""The `ros2` command line without a running graph: run (lookup, errors, exec and signals),
interface show for every hiviscont_msgs service, and the error exits of service call / topic pub /
topic echo (clear text on stderr, exit status 1)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from ros_helpers import REPO_ROOT, ros2_command, run_ros2, wait_until

pytestmark = pytest.mark.ros

SERVICES = sorted(p.stem for p in (REPO_ROOT / "hiviscont_msgs" / "srv").glob("*.srv"))


def make_prefix(root: Path, package: str, executables: dict[str, str]) -> Path:
    """An ament prefix with one package whose lib/<package>/ holds the given executables."""
    index = root / "share" / "ament_index" / "resource_index" / "packages"
    index.mkdir(parents=True, exist_ok=True)
    (index / package).write_text("")
    for relative, body in executables.items():
        path = root / "lib" / package / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(body)
        path.chmod(0o755)
    return root


def env_with_prefix(prefix: Path) -> dict:
    return {**os.environ, "AMENT_PREFIX_PATH": f"{prefix}:{os.environ.get('AMENT_PREFIX_PATH', '')}"}


def ros2(*args: str, env: dict | None = None, timeout: float = 60.0) -> subprocess.CompletedProcess:
    return subprocess.run([*ros2_command(), *args], capture_output=True, text=True, timeout=timeout,
                          env=env or os.environ.copy())


# --- ros2 run -------------------------------------------------------------------------------------

def test_run_unknown_package():
    result = run_ros2("run", "no_such_package_xyz", "thing")
    assert result.returncode == 1
    assert result.stderr.strip() == "Package 'no_such_package_xyz' not found"


def test_run_unknown_executable():
    result = run_ros2("run", "hiviscont_msgs", "no_such_executable")
    assert result.returncode == 1
    assert result.stderr.strip() == "No executable found"


def test_run_multiple_executables(tmp_path):
    prefix = make_prefix(tmp_path, "demo_pkg", {"a/tool": "#!/bin/sh\n", "b/tool": "#!/bin/sh\n",
                                                ".hidden/tool": "#!/bin/sh\n"})
    result = ros2("run", "demo_pkg", "tool", env=env_with_prefix(prefix))
    assert result.returncode == 1
    lines = result.stderr.strip().splitlines()
    assert lines == ["Multiple executables found:", f"- {prefix}/lib/demo_pkg/a/tool",
                     f"- {prefix}/lib/demo_pkg/b/tool"]


def test_run_passes_arguments_and_exit_status(tmp_path):
    prefix = make_prefix(tmp_path, "demo_pkg", {"show_args": '#!/bin/sh\necho "args:$*"\nexit 3\n',
                                                "not_executable.txt": ""})
    (prefix / "lib" / "demo_pkg" / "not_executable.txt").chmod(0o644)
    result = ros2("run", "demo_pkg", "show_args", "--ros-args", "-p", "x:=1", env=env_with_prefix(prefix))
    # ros2cli runs the executable as a child and reports a failing exit status on its own line
    assert result.stdout.splitlines() == ["args:--ros-args -p x:=1", "[ros2run]: Process exited with failure 3"]
    assert result.returncode == 3
    assert ros2("run", "demo_pkg", "not_executable.txt", env=env_with_prefix(prefix)).returncode == 1


def test_run_delivers_sigint_to_the_executable(tmp_path):
    """Tests stop nodes by SIGINT to the process group: the executable must get it and its exit
    status must be the command's (ros2 run replaces itself by the executable)."""
    script = "#!/bin/sh\ntrap 'echo got-sigint; exit 7' INT\necho ready\nwhile true; do sleep 0.05; done\n"
    prefix = make_prefix(tmp_path, "demo_pkg", {"wait_for_sigint": script})
    log = tmp_path / "out.log"
    with open(log, "w") as out:
        # SIGINT as a terminal delivers it: a test run started in the background of a shell without
        # job control inherits SIGINT ignored, and a signal ignored on entry cannot be trapped by sh
        process = subprocess.Popen([*ros2_command(), "run", "demo_pkg", "wait_for_sigint"], stdout=out,
                                   stderr=subprocess.STDOUT, env=env_with_prefix(prefix), start_new_session=True,
                                   preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        wait_until(lambda: "ready" in log.read_text(), timeout=20, what="the executable to start")
        os.killpg(process.pid, signal.SIGINT)
        assert process.wait(timeout=10) == 7
        assert "got-sigint" in log.read_text()
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()



def test_run_kills_an_executable_that_ignores_the_forwarded_sigterm(tmp_path):
    """SIGTERM to `ros2 run` is passed on; an executable still running at the deadline is killed."""
    script = tmp_path / "ignores_sigterm"
    script.write_text("#!/bin/sh\ntrap '' TERM\necho ready\nwhile true; do sleep 0.05; done\n")
    script.chmod(0o755)
    runner = ("import sys; from pathlib import Path; from hiviscont_ros2.run import run_executable; "
              f"sys.exit(run_executable(Path({str(script)!r}), [], stop_deadline_s=1.0))")
    process = subprocess.Popen([sys.executable, "-c", runner], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True, start_new_session=True)
    try:
        assert process.stdout.readline().strip() == "ready"
        started = time.monotonic()
        process.send_signal(signal.SIGTERM)
        out, err = process.communicate(timeout=20)
        assert time.monotonic() - started < 5.0
        # the child's status as sys.exit passes it on: killed by SIGKILL, or by the SIGUSR1 before it
        assert process.returncode in (256 - signal.SIGKILL, 256 - signal.SIGUSR1)
        assert "ignores_sigterm did not stop within 1 s of SIGTERM" in err
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()

# --- ros2 interface show ------------------------------------------------------------------------------

def _field_lines(text: str) -> list[str]:
    return [line.rstrip() for line in text.splitlines() if line.split("#", 1)[0].strip()]


@pytest.mark.parametrize("service", SERVICES)
def test_interface_show_every_service(service):
    assert len(SERVICES) == 14
    result = run_ros2("interface", "show", f"hiviscont_msgs/srv/{service}")
    assert result.returncode == 0, result.stderr
    shown = result.stdout.splitlines()
    top_level = [line.rstrip() for line in shown if not line.startswith("\t")]
    definition = (REPO_ROOT / "hiviscont_msgs" / "srv" / f"{service}.srv").read_text()
    for line in _field_lines(definition):
        assert line in top_level, f"{line!r} missing from `ros2 interface show` of {service}"
    assert "---" in top_level
    # every field of a message type is followed by its expansion, one tab deeper
    for i, line in enumerate(shown):
        code = line.split("#", 1)[0].split()
        if code and not line.startswith("\t") and ("/" in code[0] or code[0][0].isupper()):
            assert shown[i + 1].startswith("\t"), f"{line!r} is not expanded"


def test_interface_show_expands_nested_types():
    result = run_ros2("interface", "show", "hiviscont_msgs/msg/Detection")
    assert result.returncode == 0
    lines = result.stdout.splitlines()
    box = lines.index(next(line for line in lines if line.startswith("sensor_msgs/RegionOfInterest box")))
    assert lines[box + 1:box + 6] == ["\tuint32 x_offset", "\tuint32 y_offset", "\tuint32 height",
                                      "\tuint32 width", "\tbool do_rectify"]
    assert "\t\tbuiltin_interfaces/Time stamp" in lines and "\t\t\tint32 sec" in lines
    assert "\tfloat64 yaw" in lines  # Footprint from the same package


def test_interface_show_unknown_types():
    unknown_package = run_ros2("interface", "show", "no_such_msgs/msg/Thing")
    assert unknown_package.returncode == 1 and "Unknown package 'no_such_msgs'" in unknown_package.stderr
    unknown_type = run_ros2("interface", "show", "hiviscont_msgs/srv/NoSuchService")
    assert unknown_type.returncode == 1 and "Could not find the interface" in unknown_type.stderr


# --- error exits of the graph verbs ---------------------------------------------------------------------

def test_service_call_bad_values_and_types():
    unknown_field = run_ros2("service", "call", "/x", "std_srvs/srv/SetBool", "{value: true}")
    assert unknown_field.returncode == 1
    assert "Failed to populate field: value: SetBool_Request has no field 'value' (fields: data)" \
        in unknown_field.stderr
    wrong_type = run_ros2("service", "call", "/x", "std_srvs/srv/SetBool", "{data: 3}")
    assert wrong_type.returncode == 1 and "data: expected a bool" in wrong_type.stderr
    malformed = run_ros2("service", "call", "/x", "std_srvs/srv/SetBool", "{data: [")
    assert malformed.returncode == 1 and "malformed YAML" in malformed.stderr
    not_a_service = run_ros2("service", "call", "/x", "std_msgs/msg/String")
    assert not_a_service.returncode == 1 and "not a service type" in not_a_service.stderr
    assert "requester" not in unknown_field.stdout + wrong_type.stdout + malformed.stdout


def test_service_call_times_out_when_the_service_never_appears():
    started = time.monotonic()
    result = run_ros2("service", "call", "/no_such_service_xyz", "std_srvs/srv/Trigger", "--timeout", "1.5")
    assert result.returncode == 1
    assert "service '/no_such_service_xyz' did not become available within 1.5 s" in result.stderr
    assert time.monotonic() - started < 15


def test_topic_pub_errors():
    unknown_type = run_ros2("topic", "pub", "--once", "/x", "no_such_msgs/msg/Thing", "{}")
    assert unknown_type.returncode == 1 and "unknown interface package 'no_such_msgs'" in unknown_type.stderr
    bad_field = run_ros2("topic", "pub", "-w", "0", "--once", "/x", "std_msgs/msg/String", "{text: hi}")
    assert bad_field.returncode == 1 and "String has no field 'text'" in bad_field.stderr
    not_mapping = run_ros2("topic", "pub", "-w", "0", "--once", "/x", "std_msgs/msg/String", "hello")
    assert not_mapping.returncode == 1 and "needs to be a dictionary" in not_mapping.stderr
    nobody = run_ros2("topic", "pub", "--once", "--max-wait-time-secs", "1", "/nobody_listens_xyz",
                      "std_msgs/msg/String", "{data: hi}")
    assert nobody.returncode == 1 and "matching subscription" in nobody.stderr


def test_topic_pub_once_without_subscribers():
    result = run_ros2("topic", "pub", "-w", "0", "--once", "--keep-alive", "0", "/x_nobody",
                      "std_msgs/String", "{data: hi}")
    assert result.returncode == 0, result.stderr
    assert result.stdout == ("publisher: beginning loop\n"
                             "publishing #1: std_msgs.msg.String(data='hi')\n\n")


def test_topic_echo_times_out_without_publisher():
    # as jazzy's ros2cli: the timeout ends the echo with exit 0 even when nothing came
    result = run_ros2("topic", "echo", "/nobody_publishes_xyz", "std_msgs/msg/String", "--timeout", "1")
    assert result.returncode == 0 and result.stdout == "" and result.stderr == ""
    untyped = run_ros2("topic", "echo", "/nobody_publishes_xyz", "--timeout", "1")
    assert untyped.returncode == 1 and "Could not determine the type" in untyped.stderr


# --- ros2 pkg -------------------------------------------------------------------------------------------

def test_pkg_prefix_and_executables(tmp_path):
    prefix = make_prefix(tmp_path, "demo_pkg", {"tool_b": "#!/bin/sh\n", "sub/tool_a": "#!/bin/sh\n"})
    env = env_with_prefix(prefix)
    assert ros2("pkg", "prefix", "demo_pkg", env=env).stdout.strip() == str(prefix)
    listed = ros2("pkg", "executables", "demo_pkg", env=env)
    assert listed.returncode == 0 and listed.stdout.splitlines() == ["demo_pkg sub/tool_a", "demo_pkg tool_b"]
    full = ros2("pkg", "executables", "demo_pkg", "--full-path", env=env).stdout.splitlines()
    assert full == [f"{prefix}/lib/demo_pkg/sub/tool_a", f"{prefix}/lib/demo_pkg/tool_b"]
    everything = ros2("pkg", "executables", env=env).stdout.splitlines()
    assert "demo_pkg tool_b" in everything and "hiviscont_tasks task_node" in everything
    missing = ros2("pkg", "prefix", "no_such_package_xyz", env=env)
    assert missing.returncode == 1 and missing.stderr.strip() == "Package not found"


def test_parameter_values_are_typed_as_yaml_reads_them():
    from rcl_interfaces.msg import ParameterType

    from hiviscont_ros2.param import parameter_value_from_text as value

    assert value("true").type == ParameterType.PARAMETER_BOOL and value("true").bool_value is True
    assert value("3").type == ParameterType.PARAMETER_INTEGER and value("3").integer_value == 3
    assert value("0.5").type == ParameterType.PARAMETER_DOUBLE and value("0.5").double_value == 0.5
    assert value("house").string_value == "house" and value("'3'").string_value == "3"
    assert list(value("[1, 2]").integer_array_value) == [1, 2]
    assert list(value("[1.5, 2.5]").double_array_value) == [1.5, 2.5]
    assert list(value("[a, b]").string_array_value) == ["a", "b"]
    # jazzy's guessing (rclpy.parameter.get_parameter_value): a mixed list stays text, [] is bool[]
    assert value("[1, 2.5]").type == ParameterType.PARAMETER_STRING and value("[1, 2.5]").string_value == "[1, 2.5]"
    assert value("[]").type == ParameterType.PARAMETER_BOOL_ARRAY
    assert value("{a: 1}").type == ParameterType.PARAMETER_STRING  # no mapping parameters
    assert value("{a: 1}").string_value == "{a: 1}" and value("a: b: c").string_value == "a: b: c"
