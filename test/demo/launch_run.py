"""Shared by the tests that run a launch file as a user would (quick_start_test.py,
demo_after_replay_test.py): a free port for a master of their own, and a bounded roslaunch."""

import socket
import subprocess


def free_port():
    """A TCP port on 127.0.0.1 that nothing listens on now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run_until_exit(command, env, timeout_sec):
    """Run `command` (stdin closed, stderr into stdout) for at most timeout_sec.

    @return (returncode, output, ended): ended is False, and returncode None, when it had to be
        stopped at the timeout; output is what it printed either way.
    """
    try:
        done = subprocess.run(command, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, universal_newlines=True, timeout=timeout_sec)
        return done.returncode, done.stdout, True
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
        return None, out, False
