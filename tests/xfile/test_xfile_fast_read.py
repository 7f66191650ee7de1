"""The fast readers of AnimationKey, SkinWeights and FrameTransformMatrix (xfile/fast_read.py)
give exactly what the general reader gives, or decline and leave the object to it."""
from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from xcorpus import corpus_files, corpus_path, needs_corpus
from xframe.xfile import XFileError, fast_read, read_tree
from xframe.xfile.tree import DataObject

FIXTURES = sorted((Path(__file__).resolve().parents[1] / "regressions" / "xfile").glob("*.x"))


def _tree(data: bytes, fast: bool, monkeypatch):
    with monkeypatch.context() as m:
        if not fast:
            m.setattr(fast_read, "_READERS", {})
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                return read_tree(data)
            except XFileError as exc:
                return str(exc)


def _same(a, b, where=""):
    assert type(a) is type(b), where
    if isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape, where
        assert np.array_equal(a, b, equal_nan=True) and np.array_equal(np.signbit(a), np.signbit(b)), where
    elif isinstance(a, dict):
        assert list(a) == list(b), where
        for k in a:
            _same(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            _same(x, y, f"{where}[{i}]")
    elif isinstance(a, DataObject):
        assert (a.type, a.name, a.guid, a.position) == (b.type, b.name, b.guid, b.position), where
        _same(a.values, b.values, f"{where}/{a.type}")
        _same(a.parts, b.parts, f"{where}/{a.type}")
    elif hasattr(a, "__dataclass_fields__"):
        assert repr(a) == repr(b), where
    else:
        assert a == b, where


def _check(data: bytes, monkeypatch):
    general, fast = _tree(data, False, monkeypatch), _tree(data, True, monkeypatch)
    if isinstance(general, str):
        assert fast == general  # the same error, from the general reader
    else:
        _same(general.objects, fast.objects)


@needs_corpus
@pytest.mark.parametrize("name", corpus_files())
def test_corpus_files_read_the_same(name, monkeypatch):
    _check(corpus_path(name).read_bytes(), monkeypatch)


@pytest.mark.parametrize("path", FIXTURES, ids=lambda p: p.name)
def test_fixtures_read_the_same(path, monkeypatch):
    _check(path.read_bytes(), monkeypatch)


class _Outcomes:
    """Records the fast reads of a parse: `taken()` is, per fast read, whether its values are
    in the tree the load gives (read at once, and the fast parse's deferred checks held)."""

    def __init__(self, monkeypatch):
        self.reads, self.finished = [], []
        read, finish = fast_read.FastReaders.read, fast_read.FastReaders.finish
        monkeypatch.setattr(fast_read.FastReaders, "read", lambda s, r, cur: self._read(read(s, r, cur)))
        monkeypatch.setattr(fast_read.FastReaders, "finish", lambda s: self._finish(finish(s)))

    def _read(self, values):
        self.reads.append(values is not None)
        return values

    def _finish(self, ok: bool) -> bool:
        self.finished.append(ok)
        return ok

    def taken(self) -> list[bool]:
        return [r and self.finished == [True] for r in self.reads]


KEYS = [  # (body, taken by the fast reader)
    ("4;2;0;16;1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1;;,80;16;1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1;;;", True),
    ("0;2;0;4;1,0,0,0;;,4960;4;0.7,0.7,0,0;;;", True),
    # declined: counts that differ, times or counts that are not DWORDs, too few numbers, no keys
    ("2;2;0;3;1,2,3;;,10;4;1,2,3,4;;;", False),
    ("2;2;0.5;3;1,2,3;;,10;3;1,2,3;;;", False),
    ("2;2;0;3;1,2,3;;,10;3;1,2;;;", False),
    ("2;0;;", False),
    ("2;2;-1;3;1,2,3;;,10;3;1,2,3;;;", False),
    ("2;1;4294967296;3;1,2,3;;;", False),
    ("-1;1;0;3;1,2,3;;;", False),
]


@pytest.mark.parametrize("body,taken", KEYS)
def test_animation_keys_read_the_same(body, taken, monkeypatch):
    text = f"xof 0303txt 0032\nAnimationSet s {{ Animation a {{ AnimationKey {{ {body} }} {{ f }} }} }}\n"
    _check(text.encode(), monkeypatch)
    seen = _Outcomes(monkeypatch)
    _tree(text.encode(), True, monkeypatch)
    assert seen.taken() == [taken]


IDENTITY = "1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1;;"
SKINS = [(f'"b"; 2; 0, 1; 0.5, 0.5; {IDENTITY}', True), (f'"b"; 0; {IDENTITY}', True),
         (f'"b"; 2; 0, 1.5; 0.5, 0.5; {IDENTITY}', False), ('"b"; 2; 0, 1; 0.5, 0.5; 1,0,0;;', False),
         (f'2; 0, 1; 0.5, 0.5; {IDENTITY}', False), (f'"b"; -2; 0, 1; 0.5, 0.5; {IDENTITY}', False)]


@pytest.mark.parametrize("body,taken", SKINS)
def test_skin_weights_read_the_same(body, taken, monkeypatch):
    text = (f"xof 0303txt 0032\nFrame f {{ FrameTransformMatrix {{ {IDENTITY} }}\n"
            "Mesh m { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;;\n"
            f"XSkinMeshHeader {{ 1; 1; 1; }} SkinWeights {{ {body} }} }} }}\n")
    _check(text.encode(), monkeypatch)
    seen = _Outcomes(monkeypatch)
    _tree(text.encode(), True, monkeypatch)
    assert seen.taken() == [taken, taken]  # the frame's matrix and the weights: one parse


def test_a_template_declared_otherwise_is_read_by_the_general_reader(monkeypatch):
    # the file's own FrameTransformMatrix holds 3 numbers: not the standard one, not fast-read
    text = (b"xof 0303txt 0032\ntemplate FrameTransformMatrix { <F6F23F41-7686-11CF-8F52-0040333594A3>"
            b" FLOAT a; FLOAT b; FLOAT c; }\nFrame f { FrameTransformMatrix { 1; 2; 3; } }\n")
    taken = []
    real = fast_read._frame_transform
    monkeypatch.setitem(fast_read._READERS, "FrameTransformMatrix",
                        lambda *a: taken.append(1) or real(*a))
    tree = read_tree(text)
    assert not taken
    assert list(tree.objects[0].children[0].values) == ["a", "b", "c"]


def test_the_fast_readers_take_the_common_objects(monkeypatch):
    text = (b"xof 0303txt 0032\nFrame f { FrameTransformMatrix { 1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1;; } }\n"
            b"AnimationSet s { Animation a { AnimationKey { 2; 1; 0; 3; 1, 2, 3;;; } { f } } }\n")
    taken = []
    for name, read in list(fast_read._READERS.items()):
        monkeypatch.setitem(fast_read._READERS, name,
                            lambda f, c, read=read, name=name: taken.append(name) or read(f, c))
    read_tree(text)
    assert taken == ["FrameTransformMatrix", "AnimationKey"]


def _keys(xf):
    return [(k.key_type, k.times, k.values) for s in xf.animation_sets for a in s.animations
            for k in a.keys]


@needs_corpus
@pytest.mark.parametrize("name", corpus_files(loads=True))
def test_animation_keys_built_together_equal_one_by_one(name, monkeypatch):
    from xframe.xfile import anim, load

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        together = _keys(load(corpus_path(name)))
        monkeypatch.setattr(anim, "_build_keys", lambda ctx, objs: None)
        alone = _keys(load(corpus_path(name)))
    assert len(together) == len(alone)
    for (ta, ea, va), (tb, eb, vb) in zip(together, alone):
        assert ta == tb and ea.dtype == eb.dtype and va.dtype == vb.dtype and va.shape == vb.shape
        assert np.array_equal(ea, eb) and np.array_equal(va, vb)


@pytest.mark.parametrize("second,message", [
    ("2;2;0;3;1,2,3;;,10;3;4,5,6;;;", "AnimationKey: key 1 has 4 values"),  # the first key's error
    ("7;1;0;3;1,2,3;;;", "AnimationKey: key 1 has 4 values")])
def test_the_first_bad_key_in_file_order_names_the_error(second, message):
    # key A has a value count that is not its type's; key B after it is fine or has a bad type
    from xframe.xfile import load

    text = ("xof 0303txt 0032\nFrame f { }\nAnimationSet s { Animation a { { f }\n"
            "AnimationKey { 2; 2; 0;3;0,0,0;;, 9;4;1,1,1,1;;; }\n"
            f"AnimationKey {{ {second} }} }} }}\n")
    with pytest.raises(XFileError, match=message):
        load(text.encode())
