"""Bad input never gives anything but ScriptErrors, and never takes long.

Property-based: corpus scripts mutated by truncation, byte flips, token
deletion and duplication, brace removal and random insertions; each result
must compile to a library whose diagnostics are all located ScriptErrors,
within a time bound per input.
"""
from __future__ import annotations

import re
import time
from datetime import timedelta
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from compositor.errors import ScriptError
from compositor.library.load import compile_text, decode
from compositor.script.report import Reporter

from shared_paths import SHARED  # noqa: E402  (../shared beside the checkout)

CORPUS = SHARED / "ogre-scripts"

#: Seconds one mutated script may take (the largest corpus file compiles in
#: about 0.03 s; the bound leaves room for a loaded machine).
TIME_BOUND = 3.0

_SCRIPTS = sorted(p for p in CORPUS.rglob("*") if p.suffix in (".material", ".program",
                                                                ".compositor")) \
    if CORPUS.is_dir() else []
#: Small and medium scripts keep the run short; every construct is in them.
_SAMPLES = [p.read_bytes() for p in _SCRIPTS if p.stat().st_size < 12000]
_TOKEN = re.compile(rb"\S+")

pytestmark = pytest.mark.skipif(not _SAMPLES, reason=f"OGRE's sample scripts are not at {CORPUS}")


@st.composite
def mutated(draw) -> bytes:
    data = bytearray(draw(st.sampled_from(_SAMPLES)) if _SAMPLES else b"")
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.sampled_from(["truncate", "flip", "delete_token", "duplicate_token",
                                   "drop_brace", "insert"]))
        if not data:
            data = bytearray(draw(st.binary(max_size=64)))
            continue
        if op == "truncate":
            data = data[:draw(st.integers(0, len(data)))]
        elif op == "flip":
            i = draw(st.integers(0, len(data) - 1))
            data[i] ^= 1 << draw(st.integers(0, 7))
        elif op in ("delete_token", "duplicate_token"):
            spans = [m.span() for m in _TOKEN.finditer(data)]
            if spans:
                a, b = spans[draw(st.integers(0, len(spans) - 1))]
                data = data[:a] + (b"" if op == "delete_token" else data[a:b] + b" " + data[a:b]) \
                    + data[b:]
        elif op == "drop_brace":
            braces = [i for i, c in enumerate(data) if c in b"{}"]
            if braces:
                i = braces[draw(st.integers(0, len(braces) - 1))]
                data = data[:i] + data[i + 1:]
        else:
            i = draw(st.integers(0, len(data)))
            junk = draw(st.sampled_from([b"{", b"}", b":", b'"', b"$", b"/*", b"\x00", b"\xff",
                                         b"\n", b"import * from x.material\n", b"set $v\n"]))
            data = data[:i] + junk + data[i:]
    return bytes(data)


def _check(data: bytes) -> None:
    rep = Reporter()
    start = time.perf_counter()
    text = decode(data, "fuzz.material", rep)
    lib = compile_text(text, "fuzz.material")
    elapsed = time.perf_counter() - start
    assert elapsed < TIME_BOUND, f"took {elapsed:.2f} s"
    for d in rep.diagnostics + lib.diagnostics:
        assert isinstance(d, ScriptError) and d.severity in ("error", "warning")
        assert d.loc.file == "fuzz.material" and d.loc.line >= 1 and d.loc.column >= 1
        assert d.message and d.format()


@settings(max_examples=120, deadline=timedelta(seconds=TIME_BOUND),
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(mutated())
def test_mutated_corpus_scripts_give_only_script_errors(data):
    _check(data)


@settings(max_examples=60, deadline=timedelta(seconds=TIME_BOUND))
@given(st.binary(max_size=2048))
def test_random_bytes_give_only_script_errors(data):
    _check(data)


@pytest.mark.parametrize("data", [
    b"", b"\xff\xfe\x00\x00", b"{" * 5000, b"}" * 5000, b"material a " + b"{ x " * 2000,
    b"material a { " + b"technique { " * 300 + b"}" * 300 + b"}", b'"' * 3000,
    b"set $a $a\nmaterial m { texture $a }", b"a:b:c{{{" * 1000, bytes(range(256)) * 20,
])
def test_pathological_inputs(data):
    _check(data)
