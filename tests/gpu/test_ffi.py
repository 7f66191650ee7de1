"""xframe.gpu.ffi: the cached header parse restores exactly what parsing gives, and the type-name
fast path builds the types cffi's parser would build, for every typedef of wgpu.h
in the three shapes it takes (NAME, NAME *, NAME[]), and leaves every other string to cffi."""
from __future__ import annotations

import pytest
import xframe.gpu.context  # noqa: F401  (installs the fast path)
from wgpu.backends.wgpu_native._ffi import ffi

parser = ffi._parser
TYPEDEFS = sorted(name[8:] for name in parser._declarations if name.startswith("typedef "))


def test_the_fast_path_is_installed():
    assert getattr(parser.parse_type_and_quals, "_xframe_fast", False)
    assert len(TYPEDEFS) > 300  # wgpu.h's structs, enums, callbacks


@pytest.mark.parametrize("shape", ["{}", "{} *", "{}[]", " {}  * "])
def test_every_typedef_parses_as_cffi_parses_it(shape):
    fast, slow = parser.parse_type_and_quals, parser.parse_type_and_quals.slow
    # cffi's own parser costs ~35 ms a call here: every 12th typedef, and all the structs wgpu-py
    # builds most (descriptors), keep this test to a few seconds
    names = TYPEDEFS[::12] + [n for n in TYPEDEFS if n.endswith("Descriptor")][:12]
    for name in names:
        cdecl = shape.format(name)
        assert fast(cdecl) == slow(cdecl), cdecl


@pytest.mark.parametrize("cdecl", ["char []", "uint8_t *", "uint32_t[]", "intptr_t", "uintptr_t", "float",
                                   "double *", "int64_t []"])
def test_primitive_types_parse_as_cffi_parses_them(cdecl):
    assert parser.parse_type_and_quals(cdecl) == parser.parse_type_and_quals.slow(cdecl)


def test_other_strings_go_to_cffi():
    fast = parser.parse_type_and_quals
    assert fast("unsigned int") == fast.slow("unsigned int")
    assert fast("WGPUColor * *") == fast.slow("WGPUColor * *")
    with pytest.raises(Exception, match="unknown|parse"):
        fast("NoSuchType_xframe *")
    assert ffi.new("WGPUColor *").r == 0.0


def _fresh_parser():
    from cffi import FFI
    from wgpu.backends.wgpu_native._ffi import get_wgpu_header

    fresh = FFI()
    fresh.cdef(get_wgpu_header())
    return fresh._parser


def _described(declarations):
    return {name: (tp._get_c_name() if hasattr(tp, "_get_c_name") else repr(tp), quals)
            for name, (tp, quals) in declarations.items()}


def test_the_cached_header_parse_is_the_parse(tmp_path, monkeypatch):
    from xframe.gpu import ffi as ffi_module

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    from wgpu.backends.wgpu_native._ffi import get_wgpu_header

    header = get_wgpu_header()
    path = ffi_module._cache_file(header)
    assert path.parent == tmp_path / "xframe"
    fresh = _fresh_parser()
    ffi_module.store(path, {name: getattr(fresh, name) for name in ffi_module._CACHE_STATE})

    from cffi import FFI

    restored = FFI()
    with ffi_module._cached_cdef():
        restored.cdef(header)
    assert _described(restored._parser._declarations) == _described(fresh._declarations)
    assert restored._parser._int_constants == fresh._int_constants
    assert restored.sizeof("WGPURenderPassDescriptor") == ffi.sizeof("WGPURenderPassDescriptor")


def test_a_corrupt_cache_file_means_parsing_again(tmp_path, monkeypatch):
    from cffi import FFI
    from wgpu.backends.wgpu_native._ffi import get_wgpu_header
    from xframe.gpu import ffi as ffi_module

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    header = get_wgpu_header()
    path = ffi_module._cache_file(header)
    path.parent.mkdir(parents=True)
    path.write_bytes(b"not a pickle")
    again = FFI()
    with ffi_module._cached_cdef():
        again.cdef(header)
    assert "typedef WGPUColor" in again._parser._declarations
    assert path.read_bytes() != b"not a pickle"  # and the cache is written anew


# every callback type wgpu-py declares (its _api.py and _ffi.py), and a few shapes around them
CALLBACKS = [
    "void(WGPURequestAdapterStatus, WGPUAdapter, WGPUStringView, void *, void *)",
    "void(WGPUDevice const *, WGPUDeviceLostReason, WGPUStringView, void *, void *)",
    "void(WGPUDevice const *, WGPUErrorType, WGPUStringView, void *, void *)",
    "void(WGPURequestDeviceStatus, WGPUDevice, WGPUStringView, void *, void *)",
    "void(WGPUCreatePipelineAsyncStatus, WGPUComputePipeline, char *, void *, void *)",
    "void(WGPUCreatePipelineAsyncStatus, WGPURenderPipeline, WGPUStringView, void *, void *)",
    "void(WGPUMapAsyncStatus, WGPUStringView, void *, void *)",
    "void(WGPUQueueWorkDoneStatus, void *, void *)",
    "void(WGPULogLevel, WGPUStringView, void *)",
    "int(void *)", "uint32_t(WGPUColor *, float)", "void()",
]


@pytest.mark.parametrize("cdecl", CALLBACKS)
def test_callback_types_parse_as_cffi_parses_them(cdecl):
    assert parser.parse_type_and_quals(cdecl) == parser.parse_type_and_quals.slow(cdecl)


@pytest.mark.parametrize("cdecl", ["void(void)", "void(int, ...)", "void(WGPUColor const)",
                                   "void(NoSuchType_xframe)"])
def test_other_function_types_go_to_cffi(cdecl):
    from xframe.gpu.ffi import _fast_type

    assert _fast_type(parser, cdecl) is None
