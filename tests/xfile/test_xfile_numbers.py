"""The bulk number parser gives exactly what float() gives, for every form exporters write."""
from __future__ import annotations

import math
import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from xframe.xfile.numbers import BadNumber, parse_runs

FORMS = [lambda x: f"{x:f}", lambda x: f"{x:.3f}", lambda x: repr(x), lambda x: f"{x:g}",
         lambda x: f"{x:.9g}", lambda x: f"{x:+f}", lambda x: str(int(x)),
         lambda x: f"{x:.2f}".replace("0.", ".", 1), lambda x: f"{int(x)}."]
SEPARATORS = st.sampled_from([";", ",", ";,", ";;", ";;;", " ", "\n", "\r\n", ";\n ", ",\t", " ; "])


@st.composite
def runs(draw):
    out, expected = [], []
    for _ in range(draw(st.integers(1, 4))):
        words = []
        for _ in range(draw(st.integers(1, 30))):
            x = draw(st.floats(-1e6, 1e6, allow_nan=False) | st.integers(0, 2 ** 32).map(float))
            words.append(draw(st.sampled_from(FORMS))(x))
        seps = [draw(SEPARATORS) for _ in words]
        out.append("".join(w + s for w, s in zip(words, seps)).encode())
        expected.append([float(w) for w in words])
    return out, expected


@settings(max_examples=300, deadline=None)
@given(runs())
def test_bulk_parse_equals_float(case):
    raw, expected = case
    got = parse_runs(raw)
    assert [g.tolist() for g in got] == expected
    for g, e in zip(got, expected):  # signs of zero too
        assert [math.copysign(1, v) for v in g] == [math.copysign(1, v) for v in e]


def test_fast_path_edge_cases():
    (values,) = parse_runs([b"-0.000000;0.5;-.25;+3;7.;-0;123456789012345;1.000001"])
    assert values.tolist() == [-0.0, 0.5, -0.25, 3, 7, -0.0, 123456789012345, 1.000001]
    assert np.signbit(values[0]) and np.signbit(values[5])
    (long,) = parse_runs([b"12345678901234567890.5 0.1234567890123456789"])  # the careful path
    assert long.tolist() == [12345678901234567890.5, 0.1234567890123456789]


def test_bad_numbers_are_located():
    for run, offset, text in ((b"1;2;1.2.3;", 4, b"1.2.3"), (b"1, -, 2", 3, b"-"),
                              (b"5-5;", 0, b"5-5"), (b"1e;", 0, b"1e")):
        try:
            parse_runs([b"1;", run])
        except BadNumber as bad:
            assert (bad.run, bad.offset, bad.text) == (1, offset, text)
        else:
            raise AssertionError(run)


@settings(max_examples=100, deadline=None)
@given(runs(), st.integers(1, 64))
def test_chunks_cut_runs_between_numbers(case, chunk):
    # tiny chunks: every run is cut, some mid-way, and each piece parsed on its own
    from xframe.xfile import numbers

    raw, expected = case
    saved, numbers.CHUNK_BYTES = numbers.CHUNK_BYTES, chunk
    try:
        got = parse_runs(raw)
    finally:
        numbers.CHUNK_BYTES = saved
    assert [g.tolist() for g in got] == expected


def test_a_chunk_the_fast_path_declines_leaves_the_others_to_it(monkeypatch):
    from xframe.xfile import numbers

    monkeypatch.setattr(numbers, "CHUNK_BYTES", 16)
    monkeypatch.setattr(numbers, "_WORKERS", 1)  # chunks of exactly CHUNK_BYTES, in order
    declined = []
    fast = numbers._fast_chunk
    monkeypatch.setattr(numbers, "_fast_chunk",
                        lambda pieces: declined.append(pieces) if (r := fast(pieces)) is None else r)
    runs = [b"1.5;2.25;", b"3e2;4;", b"-123456789.1234567;", b"0.1;-0.0;7;"]
    got = parse_runs(runs)
    assert [g.tolist() for g in got] == [[1.5, 2.25], [300.0, 4.0], [-123456789.1234567],
                                         [0.1, -0.0, 7.0]]
    assert np.signbit(got[3][1])
    # chunks of 16 bytes: the exponent's and the 18 characters' are declined, the last is not
    assert [b"|".join(map(bytes, p)) for p in declined] == [b"1.5;2.25;|3e2;4;",
                                                            b"-123456789.1234567"]


@pytest.mark.parametrize("workers", [2, 3])
def test_chunks_parsed_on_threads_give_what_one_thread_gives(monkeypatch, workers):
    from xframe.xfile import numbers

    rng = np.random.default_rng(7)
    runs = [";".join(f"{v:.6f}" for v in rng.normal(0, 100, n)).encode() + b";,"
            for n in rng.integers(1, 400, 60)]
    runs[17] = b"1e3;2.5E-2;" + runs[17]  # a chunk the fast path declines, among threaded ones
    monkeypatch.setattr(numbers, "CHUNK_BYTES", 4096)
    monkeypatch.setattr(numbers, "THREADED_BYTES", 8192)
    monkeypatch.setattr(numbers, "_WORKERS", 1)
    one = parse_runs(runs)
    monkeypatch.setattr(numbers, "_WORKERS", workers)
    monkeypatch.setattr(numbers, "_POOL", [])
    threaded = parse_runs(runs)
    assert len(numbers._POOL) == 1 and numbers._POOL[0][0] == os.getpid()  # the pool really ran them
    assert all(np.array_equal(a, b) for a, b in zip(one, threaded, strict=True))
    assert [len(a) for a in one] == [len(r.split(b";")) - 1 for r in runs]


def _parse_in_child(runs, expected, workers, threaded_bytes):
    from xframe.xfile import numbers

    numbers._WORKERS, numbers.CHUNK_BYTES, numbers.THREADED_BYTES = workers, 4096, threaded_bytes
    got = parse_runs(runs)
    ok = all(np.array_equal(a, b) for a, b in zip(got, expected, strict=True))
    os._exit(0 if ok else 3)


def test_a_forked_child_parses_on_threads_of_its_own(monkeypatch):
    import multiprocessing

    from xframe.xfile import numbers

    runs = [";".join(f"{v:.4f}" for v in np.arange(n) * 1.5).encode() + b";" for n in range(50, 400, 7)]
    monkeypatch.setattr(numbers, "CHUNK_BYTES", 4096)
    monkeypatch.setattr(numbers, "THREADED_BYTES", 8192)
    monkeypatch.setattr(numbers, "_WORKERS", 2)
    expected = parse_runs(runs)  # the parent's pool exists now, its threads idle
    assert numbers._POOL
    child = multiprocessing.get_context("fork").Process(
        target=_parse_in_child, args=(runs, expected, 2, 8192))
    child.start()
    child.join(30)
    if child.is_alive():
        child.kill()
        pytest.fail("the forked child hung on its parent's thread pool")
    assert child.exitcode == 0


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 7), st.lists(st.floats(-999999, 999999, allow_nan=False) | st.integers(0, 10 ** 9)
                                   .map(int), min_size=1, max_size=60), st.data())
def test_fixed_precision_chunks_equal_float(decimals, values, data):
    # what "%f" exporters write: every point the same distance from its number's end, with
    # integers (counts, indices) among the numbers; the fixed path reads them all
    from xframe.xfile import numbers

    words = [str(v) if isinstance(v, int) else
             data.draw(st.sampled_from(["%.{}f", "%+.{}f"])).format(decimals) % v for v in values]
    run = ";".join(words).encode() + b";,"
    assert numbers._fast_chunk([run]) is not None  # no fallback: the fast path vouched for it
    (got,) = parse_runs([run])
    assert got.tolist() == [float(w) for w in words]
    assert [math.copysign(1, v) for v in got] == [math.copysign(1, float(w)) for w in words]


def test_fixed_precision_is_declined_when_a_point_stands_elsewhere(monkeypatch):
    from xframe.xfile import numbers

    tried, read = [], []
    decimals, fixed = numbers._decimals, numbers._fixed_word
    monkeypatch.setattr(numbers, "_decimals", lambda *a: tried.append(r := decimals(*a)) or r)
    monkeypatch.setattr(numbers, "_fixed_word", lambda *a: read.append(r := fixed(*a)) or r)
    values = [f"{v:f}" for v in np.linspace(-50, 50, 40)]
    values[5] = "2.25"  # a width the sampled points do not show
    for run, expected in ((";".join(values).encode(), [float(v) for v in values]),
                          (b"1.5;25;0.25;", [1.5, 25.0, 0.25]),  # the last point says so
                          (b"1.5;1.234567895;", [1.5, 1.234567895]),  # a point in a first word
                          (b"12.5;3;-4.5;", [12.5, 3.0, -4.5])):  # one width: taken
        (got,) = parse_runs([run])
        assert got.tolist() == expected
    assert tried == [6, None, None, 1]
    assert [r is None for r in read] == [True, False]  # the first tried and refused
    for bad in (b"1.5;2.5.5;", b"1.5;2.5e;", b"1.5;-2-5;", b"1.5;.;"):
        with pytest.raises(BadNumber):
            parse_runs([bad])
