"""lex_text's quick run ends (_Stops) give exactly the exact way's tokens (_RunEnds), or the
file is lexed the exact way: same tokens, same numbers, same first error."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from xcorpus import corpus_files, corpus_path, needs_corpus
from xframe.xfile import XFileError
from xframe.xfile import lex_text as lx

FIXTURES = sorted((Path(__file__).resolve().parents[1] / "regressions" / "xfile").glob("*.x"))


def _lexed(data: bytes, monkeypatch, quick: bool):
    with monkeypatch.context() as m:
        if not quick:
            m.setattr(lx._Stops, "of", classmethod(lambda cls, data: None))
        try:
            stream = lx.lex_text(data, "<test>")
        except XFileError as exc:
            return str(exc)
    return [(k, v.tolist() if isinstance(v, np.ndarray) else v, at) for k, v, at in stream.tokens]


def _same(data: bytes, monkeypatch):
    assert _lexed(data, monkeypatch, True) == _lexed(data, monkeypatch, False)


@needs_corpus
@pytest.mark.parametrize("name", [n for n in corpus_files() if n.endswith(".x")])
def test_corpus_text_files_lex_the_same(name, monkeypatch):
    data = corpus_path(name).read_bytes()
    if data[8:12] == b"txt ":
        _same(data, monkeypatch)


@pytest.mark.parametrize("path", FIXTURES, ids=lambda p: p.name)
def test_fixtures_lex_the_same(path, monkeypatch):
    data = path.read_bytes()
    if data[8:12] == b"txt ":
        _same(data, monkeypatch)


STRAYS = [b"1;2;\x01;3;", b"1;2;$3;", b"1;(2);3;", b"1:2;", b"1;2;\x00;3;", b"1;\x1f2;", b"1;2;*",
          b"1;2;!;", b"1.5;'2';", b"1;2;/3;", b"1;2; // three\n3;", b"1;2; # three\n3;",
          b'1;2;"s";', b"1;2;%;x", b"1;\x00", b"1; \t\r\n\f\v 2;"]


@pytest.mark.parametrize("run", STRAYS)
def test_stray_bytes_in_a_run_lex_the_same(run, monkeypatch):
    for data in (b"xof 0303txt 0032\nThing { " + run + b" }\n", b"xof 0303txt 0032\n" + run):
        _same(data, monkeypatch)


def test_many_quotes_take_the_exact_way(monkeypatch):
    # past MAX_MARKS quotes, hashes and slashes the quick list is not made at all
    data = b"xof 0303txt 0032\nThing { " + b" ".join(b'"s%d";' % i for i in range(10)) + b" 1;2; }\n"
    monkeypatch.setattr(lx._Stops, "MAX_MARKS", 4)
    assert lx._Stops.of(data) is None
    _same(data, monkeypatch)
    monkeypatch.setattr(lx._Stops, "MAX_MARKS", 1 << 16)
    assert lx._Stops.of(data) is not None
