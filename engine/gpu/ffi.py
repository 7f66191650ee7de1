"""wgpu-py's cffi front end, made quick to start: the two costs of a first frame that are not
ours (``xframe capture demo`` spent 3.3 s of 5 in them).

1. ``import wgpu.backends.wgpu_native`` parses wgpu.h with pycparser (0.37 s a process).
   `load_wgpu_ffi()` keeps the parsed declarations in a pickle under the user's cache folder,
   keyed by the header's hash and cffi's and Python's versions, and restores them instead of
   parsing; a missing, stale or unreadable cache file just means parsing as before.
2. Type names. wgpu-py builds every descriptor with `ffi.new("WGPUSomething *")`. cffi parses each new type
string with pycparser, and to do that it re-declares every typedef it knows first: with
wgpu.h's ~440 typedefs that is ~35 ms a type name, and a first frame of the demo meets about 80
of them (2.8 s of a 3.5 s `xframe capture demo`). The strings are almost all of three shapes,
`NAME`, `NAME *` and `NAME[]`, where NAME is a typedef cffi has already parsed from the header
or one of C's primitive types, and callbacks' function types are lists of those: for these the
type is built here from the declarations, exactly as cffi's parser would build it
(tests/gpu/test_ffi.py compares the two for every typedef and every callback wgpu-py declares);
anything else goes to cffi's own parser.
"""
from __future__ import annotations

import contextlib
import hashlib
import logging
import os
import pickle
import re
import sys
import tempfile
from pathlib import Path

log = logging.getLogger("xframe.gpu")
_CACHE_STATE = ("_declarations", "_int_constants", "_included_declarations", "_anonymous_counter",
                "_uses_new_feature")


def cache_dir() -> Path:
    root = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(root) / "xframe"


def _cache_file(csource: str) -> Path:
    import cffi

    key = hashlib.sha256(f"{cffi.__version__}|{sys.version}|{csource}".encode()).hexdigest()[:32]
    return cache_dir() / f"cffi-cdef-{key}.pickle"


@contextlib.contextmanager
def _cached_cdef():
    """While importing wgpu's cffi module: Parser.parse restores a cached parse, or parses and
    stores it."""
    from cffi import cparser

    real_parse = cparser.Parser.parse

    def parse(self, csource, *args, **kwargs):
        path = _cache_file(csource) if isinstance(csource, str) and len(csource) > 10_000 else None
        if path is None or args or any(kwargs.values()):  # cdef() passes override=False
            return real_parse(self, csource, *args, **kwargs)
        try:
            with open(path, "rb") as f:
                state = pickle.load(f)
            for name in _CACHE_STATE:
                setattr(self, name, state[name])
            return None
        except (OSError, pickle.UnpicklingError, EOFError, KeyError, AttributeError, TypeError):
            pass
        result = real_parse(self, csource, **kwargs)
        store(path, {name: getattr(self, name) for name in _CACHE_STATE})
        return result

    real_type = cparser.Parser.parse_type_and_quals

    def parse_type_and_quals(self, cdecl):  # the callback wgpu-py's _ffi.py declares on import
        found = _fast_type(self, cdecl)
        return real_type(self, cdecl) if found is None else found

    cparser.Parser.parse = parse
    cparser.Parser.parse_type_and_quals = parse_type_and_quals
    try:
        yield
    finally:
        cparser.Parser.parse = real_parse
        cparser.Parser.parse_type_and_quals = real_type


def store(path: Path, state: dict) -> None:
    """Best effort: a read-only home only costs the next start the parse again."""
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".cdef-")
        with os.fdopen(fd, "wb") as f:
            pickle.dump(state, f, protocol=4)
        os.replace(tmp, path)
    except (OSError, pickle.PicklingError, RecursionError):
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)


def load_wgpu_ffi():
    """wgpu-py's FFI object, its header parse restored from the cache when there is one, with
    the type-name fast path installed."""
    if "wgpu.backends.wgpu_native._ffi" in sys.modules:
        from wgpu.backends.wgpu_native._ffi import ffi
    else:
        with _cached_cdef():
            from wgpu.backends.wgpu_native._ffi import ffi
    install(ffi)
    return ffi

_SIMPLE = re.compile(r"^\s*([A-Za-z_]\w*)\s*(\*|\[\s*\])?\s*$")
# a callback's type, as wgpu-py writes them: "void(WGPURequestDeviceStatus, WGPUDevice,
# WGPUStringView, void *, void *)", arguments NAME, NAME *, NAME const *
_FUNCTION = re.compile(r"^\s*([A-Za-z_]\w*)\s*\(([^()]*)\)\s*$")
_ARGUMENT = re.compile(r"^\s*([A-Za-z_]\w*)\s*(const\s*)?(\*)?\s*$")


def _fast_type(parser, cdecl):
    """(type, quals) for the shapes above as cffi's parser builds them, or None for cffi."""
    from cffi import model

    if not isinstance(cdecl, str):
        return None
    m = _SIMPLE.match(cdecl)
    if m is not None:
        decl = _named(parser, m.group(1))
        if decl is None:
            return None
        tp, quals = decl
        if m.group(2) is None:
            return tp, quals
        if m.group(2) == "*":
            return parser._get_type_pointer(tp, quals), 0
        return model.ArrayType(tp, None), quals
    f = _FUNCTION.match(cdecl)
    if f is None or "..." in f.group(2):
        return None
    result = _named(parser, f.group(1))
    args = []
    for text in f.group(2).split(",") if f.group(2).strip() else []:
        a = _ARGUMENT.match(text)
        decl = _named(parser, a.group(1)) if a else None
        if decl is None or (a.group(2) and not a.group(3)):
            return None
        tp, quals = decl
        if a.group(3):  # cffi's parser: the const belongs to the pointed-to type
            tp = parser._get_type_pointer(tp, quals | (model.Q_CONST if a.group(2) else 0))
        elif tp is model.void_type:
            return None  # "(void)": no arguments, not one
        args.append(tp)
    if result is None:
        return None
    return model.RawFunctionType(tuple(args), result[0], False, None), 0


def _named(parser, name: str):
    from cffi import model

    if name == "void":
        return model.void_type, 0
    decl = parser._declarations.get("typedef " + name)
    if decl is None and name in model.PrimitiveType.ALL_PRIMITIVE_TYPES:  # uint8_t, char ...
        decl = model.PrimitiveType(name), 0
    return decl


def install(ffi) -> bool:
    """Give `ffi`'s parser the fast path; False (and nothing changed) if cffi's internals are
    not the ones this was written against."""
    parser = getattr(ffi, "_parser", None)
    try:
        from cffi import model

        slow = parser.parse_type_and_quals
        expected = all(hasattr(parser, a) for a in ("_declarations", "_get_type_pointer")) and all(
            hasattr(model, a) for a in ("RawFunctionType", "void_type", "ArrayType", "Q_CONST"))
    except (AttributeError, ImportError):
        expected = False
    if not expected:
        log.info("cffi's parser is not the one expected: wgpu-py's type names are parsed as usual")
        return False
    if getattr(slow, "_xframe_fast", False):
        return True

    def parse_type_and_quals(cdecl):
        found = _fast_type(parser, cdecl)
        return slow(cdecl) if found is None else found

    parse_type_and_quals._xframe_fast = True
    parse_type_and_quals.slow = slow
    parser.parse_type_and_quals = parse_type_and_quals
    return True
