"""The hostile-input suite's harness: every case runs the real command line in a
child process under a wall-clock limit and an address-space limit, so that a
hang or a runaway allocation fails its own test instead of stalling the suite.

A case passes only if the command ends by itself, within both limits, with the
exit status it should have and no Python traceback on either stream.
"""
from __future__ import annotations

import os
import resource
import signal
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

#: Generous for a 2-core machine with llvmpipe; the cases are tiny inputs.
DEFAULT_SECONDS = 60.0
DEFAULT_MEMORY_MB = 3072


@dataclass
class Outcome:
    argv: list[str]
    returncode: int
    stdout: str
    stderr: str

    @property
    def output(self) -> str:
        return self.stdout + self.stderr

    def assert_clean_error(self, *expected: str) -> None:
        """Exit status 1 or 2, one or more located lines, no traceback; each of
        ``expected`` appears in the output."""
        assert self.returncode in (1, 2), f"exit {self.returncode}\n{self.output}"
        self.assert_no_traceback()
        for text in expected:
            assert text in self.output, f"{text!r} not in:\n{self.output}"

    def assert_ok(self) -> None:
        assert self.returncode == 0, f"exit {self.returncode}\n{self.output}"
        self.assert_no_traceback()

    def assert_no_traceback(self) -> None:
        assert "Traceback (most recent call last)" not in self.output, self.output


def _limits(memory_mb: int, file_size: int | None = None):
    def apply() -> None:
        limit = memory_mb * 1024 * 1024
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
        if file_size is not None:
            # A write past the limit then fails with EFBIG instead of killing
            # the process, as on a full disk or over quota.
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (file_size, file_size))
    return apply


@pytest.fixture
def hostile(tmp_path: Path):
    """``hostile("check", "x.material", seconds=30, memory_mb=1024, cwd=...)``:
    runs ``python -m compositor ARGS`` limited; returns an :class:`Outcome`.
    A run past its time limit fails the test as a hang. ``file_size`` (bytes)
    limits every file the command writes (``ulimit -f``)."""
    def run(*args: str, seconds: float = DEFAULT_SECONDS, memory_mb: int = DEFAULT_MEMORY_MB,
            cwd: Path | None = None, env: dict[str, str] | None = None,
            stdin: str | None = None, file_size: int | None = None) -> Outcome:
        argv = [sys.executable, "-m", "compositor", *map(str, args)]
        full_env = {**os.environ, **(env or {})}
        try:
            proc = subprocess.run(argv, cwd=cwd or tmp_path, env=full_env, input=stdin,
                                  capture_output=True, text=True, timeout=seconds,
                                  preexec_fn=_limits(memory_mb, file_size))
        except subprocess.TimeoutExpired:
            pytest.fail(f"hang: {' '.join(args)} ran past {seconds} s")
        return Outcome(argv, proc.returncode, proc.stdout, proc.stderr)
    return run
