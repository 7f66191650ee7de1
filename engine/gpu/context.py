"""The one GPU context: adapter choice, optional features, and device-loss recovery.

Adapter choice (environment variable XFRAME_ADAPTER):
  auto      hardware Vulkan adapter first, then a CPU one (Mesa lavapipe)   [default]
  hardware  only a discrete/integrated GPU
  cpu       only a CPU adapter (lavapipe); what CI and the goldens use
  any other value is matched, case-insensitively, against the adapter's device name.

Like a D3D9 device after Reset, the device can be lost and re-created: everything that owns
GPU objects registers a rebuild callback and re-creates them from its CPU-side data.
"""
from __future__ import annotations

import contextlib
import logging
import os
import re
import tempfile
import weakref
from dataclasses import dataclass

from xframe.gpu.ffi import load_wgpu_ffi

load_wgpu_ffi()  # before wgpu's backend is imported and used: see engine/gpu/ffi.py

import wgpu
from xframe.errors import SetupError

log = logging.getLogger("xframe.gpu")

# Optional features the engine uses when present; each technique checks Capabilities.
OPTIONAL_FEATURES = (
    "timestamp-query",
    "timestamp-query-inside-passes",
    "clip-distances",
    "depth32float-stencil8",
    "float32-filterable",
    "indirect-first-instance",
    "polygon-mode-line",  # D3DRS_FILLMODE WIREFRAME
    "polygon-mode-point",  # and POINT
    "immediates",  # per-draw object slot as immediate data (xframe.gpu.scene.DrawSlots)
)

IMMEDIATE_BYTES = 4  # the object slot of a draw (xframe.gpu.scene.DrawSlots)

INSTALL_HINT = (
    "no Vulkan adapter found: install a Vulkan driver, e.g. "
    "`sudo apt-get install mesa-vulkan-drivers libvulkan1` (Mesa lavapipe runs on the CPU)"
)

_HARDWARE_TYPES = ("DiscreteGPU", "IntegratedGPU", "VirtualGPU")

# The lavapipe .ci/setup installs (Debian 12: bookworm-backports). Older ones, Debian 12's own
# 22.3.6 among them, leak native memory and cost ~1.5 ms on every draw that follows a
# bind-group change (docs/gpu.md): a viewer grows by megabytes a frame.
LAVAPIPE_MIN = (25, 0, 7)
LAVAPIPE_FIX = ("install Mesa >= 25.0.7 (Debian 12: `apt-get install -t bookworm-backports "
                "mesa-vulkan-drivers` with bookworm-backports in the apt sources; `make test` does it)")


@dataclass(frozen=True)
class Capabilities:
    """What the device can do; techniques degrade (with a logged notice) when a flag is False."""

    timestamps: bool
    timestamps_inside_passes: bool
    clip_distances: bool
    depth32float_stencil8: bool
    float32_filterable: bool
    indirect_first_instance: bool

    @classmethod
    def from_features(cls, features) -> Capabilities:
        f = set(features)
        return cls(
            timestamps="timestamp-query" in f,
            timestamps_inside_passes="timestamp-query-inside-passes" in f,
            clip_distances="clip-distances" in f,
            depth32float_stencil8="depth32float-stencil8" in f,
            float32_filterable="float32-filterable" in f,
            indirect_first_instance="indirect-first-instance" in f,
        )


def _describe(adapter) -> str:
    info = adapter.info
    return f"{info.get('device', '?')} ({info.get('adapter_type', '?')}, {info.get('backend_type', '?')})"


def driver_description(adapter) -> str:
    """The driver's own words: for Mesa, its version ('Mesa 25.0.7-2~bpo12+1 (LLVM 15.0.6)')."""
    return adapter.info.get("description", "") or "?"


def lavapipe_version(adapter) -> tuple[int, int, int] | None:
    """Mesa's version when `adapter` is lavapipe (llvmpipe on Vulkan), else None."""
    info = adapter.info
    if info.get("adapter_type") != "CPU" or "llvmpipe" not in info.get("device", ""):
        return None
    m = re.search(r"Mesa (\d+)\.(\d+)(?:\.(\d+))?", info.get("description", ""))
    return (int(m.group(1)), int(m.group(2)), int(m.group(3) or 0)) if m else None


def old_lavapipe_notice(adapter) -> str | None:
    """One line naming the fix when `adapter` is a lavapipe older than LAVAPIPE_MIN."""
    v = lavapipe_version(adapter)
    if v is None or v >= LAVAPIPE_MIN:
        return None
    return (f"lavapipe from Mesa {'.'.join(map(str, v))} leaks memory and is slow on every material "
            f"change (docs/gpu.md): {LAVAPIPE_FIX}")


_warned_old_lavapipe = False


def _warn_old_lavapipe(adapter) -> None:
    global _warned_old_lavapipe
    notice = old_lavapipe_notice(adapter)
    if notice and not _warned_old_lavapipe:
        _warned_old_lavapipe = True
        log.warning("%s", notice)


_instance_configured = False


def _quiet_wsi() -> None:
    # Mesa's Wayland WSI prints "XDG_RUNTIME_DIR is invalid" on every enumeration when the
    # variable is unset (headless CI); a private empty runtime dir keeps stderr clean.
    if not os.environ.get("XDG_RUNTIME_DIR"):
        path = os.path.join(tempfile.gettempdir(), f"xframe-runtime-{os.getuid()}")
        os.makedirs(path, mode=0o700, exist_ok=True)
        os.environ["XDG_RUNTIME_DIR"] = path


def _vulkan_adapters():
    global _instance_configured
    if not _instance_configured:
        _quiet_wsi()
        # Vulkan only: the GL backend would also find llvmpipe but lacks features we rely on.
        # (Ineffective if another library made the instance first; the filter below still holds.)
        from wgpu.backends.wgpu_native.extras import set_instance_extras

        set_instance_extras(backends=["Vulkan"])
        _instance_configured = True
    adapters = [a for a in wgpu.gpu.enumerate_adapters_sync() if a.info.get("backend_type") == "Vulkan"]
    return adapters


def choose_adapter(preference: str | None = None):
    """Pick the adapter per XFRAME_ADAPTER (or `preference`); SetupError when none fits."""
    pref = (preference or os.environ.get("XFRAME_ADAPTER") or "auto").strip().lower()
    adapters = _vulkan_adapters()
    if not adapters:
        raise SetupError(INSTALL_HINT)
    hardware = [a for a in adapters if a.info.get("adapter_type") in _HARDWARE_TYPES]
    cpu = [a for a in adapters if a.info.get("adapter_type") == "CPU"]
    if pref == "auto":
        pick = (hardware + cpu + adapters)[:1]
    elif pref == "hardware":
        pick = hardware[:1]
    elif pref in ("cpu", "lavapipe", "llvmpipe"):
        pick = cpu[:1]
    else:
        pick = [a for a in adapters if pref in a.info.get("device", "").lower()][:1]
    if not pick:
        found = ", ".join(_describe(a) for a in adapters)
        raise SetupError(f"XFRAME_ADAPTER={pref}: no matching Vulkan adapter (found: {found})")
    return pick[0]


class GPUContext:
    """Adapter + device + queue, shared by every window and offscreen target."""

    def __init__(self, adapter=None):
        self.adapter = adapter if adapter is not None else choose_adapter()
        self.features = tuple(f for f in OPTIONAL_FEATURES if f in self.adapter.features)
        self.caps = Capabilities.from_features(self.features)
        # a CPU adapter (lavapipe) runs shaders, sRGB decoding included, on the cores: colour
        # textures are then stored decoded (xframe.gpu.upload.create_texture)
        self.cpu_adapter = self.adapter.info.get("adapter_type") == "CPU"
        self.generation = 0
        self._owners: list[weakref.ref] = []  # rebuilt in registration order; dead ones drop out
        self.lost_reason: str | None = None  # set when the driver reports the device lost
        self.device = self._request_device()
        _watcher.contexts.add(self)
        _warn_old_lavapipe(self.adapter)
        # registered first: every other owner rebuilds through these caches
        from xframe.gpu.pipelines import PipelineCache
        from xframe.gpu.shaders import ShaderCache

        self.shaders = ShaderCache(self)
        self.pipelines = PipelineCache(self)
        log.info("adapter: %s; features: %s", self.describe(), ", ".join(self.features) or "none")

    def describe(self) -> str:
        return _describe(self.adapter)

    @property
    def queue(self):
        return self.device.queue

    def _request_device(self):
        limits = {}
        try:
            # storage buffers hold per-object data, materials and skinned vertices: ask for what the
            # adapter has (bone palettes are 64 KiB uniform bindings, which every adapter allows)
            limits["max-storage-buffer-binding-size"] = self.adapter.limits["max-storage-buffer-binding-size"]
            limits["max-buffer-size"] = self.adapter.limits["max-buffer-size"]
            if "immediates" in self.features:
                limits["max-immediate-size"] = IMMEDIATE_BYTES
        except (KeyError, TypeError):
            limits = {}
        return self.adapter.request_device_sync(
            label=f"xframe-device-{self.generation}",
            required_features=list(self.features),
            required_limits=limits,
        )

    # --- device loss -------------------------------------------------------------------------
    def on_rebuild(self, owner) -> None:
        """Register `owner`: after a device loss, `owner.rebuild(ctx)` re-creates its GPU objects.

        Held weakly, so registering never keeps a scene or target alive; an owner that dies
        leaves the list at once (a viewer opening file after file must not grow it).
        """
        self._owners.append(weakref.ref(owner, self._drop_owner))

    def _drop_owner(self, ref) -> None:
        try:
            self._owners.remove(ref)
        except ValueError:
            pass

    def lose_device(self) -> None:
        """Destroy the device, as a driver reset would (tests, the viewer's F9 key)."""
        self.lost_reason = "destroyed on request"
        self.device.destroy()

    def is_lost(self, error: BaseException | None = None) -> bool:
        """True once the device is gone: the driver said so (device-lost callback), or `error`,
        raised by a wgpu call, says its parent device is lost (D3D9's D3DERR_DEVICELOST)."""
        if self.lost_reason is not None:
            return True
        if error is not None and isinstance(error, wgpu.GPUError) and _LOST.search(str(error)):
            self.lost_reason = str(error).strip().splitlines()[-1].strip()
            return True
        return False

    @contextlib.contextmanager
    def tolerate_loss(self):
        """Run a frame's GPU work; a wgpu error that means the device is lost is swallowed and
        marks the context lost (`is_lost()`), for the caller to recreate() and go on, as D3D9
        programs did on D3DERR_DEVICELOST. Any other error propagates."""
        try:
            yield
        except wgpu.GPUError as exc:
            if not self.is_lost(exc):
                raise

    def recover(self) -> bool:
        """recreate() if the device is lost; True when it was."""
        if not self.is_lost():
            return False
        log.warning("the GPU device was lost (%s); re-creating it", self.lost_reason)
        self.recreate()
        return True

    def recreate(self) -> None:
        """New device from the same adapter; every registered owner rebuilds in registration order."""
        self.generation += 1
        self.lost_reason = None
        self.device = self._request_device()
        owners = [ref() for ref in list(self._owners)]
        for owner in owners:
            if owner is not None:
                owner.rebuild(self)
        log.info("device re-created (generation %d), %d owners rebuilt", self.generation,
                 sum(o is not None for o in owners))


_LOST = re.compile(r"device (is|was) lost|DeviceLost", re.IGNORECASE)


class _LostWatcher(logging.Handler):
    """wgpu-py reports a real device loss (and uncaptured errors) by logging on "wgpu": the
    device-lost callback of wgpu-native lands here and marks the contexts lost."""

    def __init__(self):
        super().__init__(level=logging.ERROR)
        self.contexts: weakref.WeakSet = weakref.WeakSet()

    def emit(self, record) -> None:
        try:
            text = record.getMessage()
        except (TypeError, ValueError):  # a malformed record must not break wgpu's logging
            return
        if _LOST.search(text):
            for ctx in list(self.contexts):
                ctx.lost_reason = ctx.lost_reason or text.strip().splitlines()[0]


_watcher = _LostWatcher()
logging.getLogger("wgpu").addHandler(_watcher)

_context: GPUContext | None = None


def get_context() -> GPUContext:
    """The process-wide context (one device for all windows, like D3D9's one device)."""
    global _context
    if _context is None:
        _context = GPUContext()
    return _context


def main() -> int:
    """`python -m xframe.gpu.context`: print the adapter and features (setup checks use it)."""
    import sys

    try:
        ctx = get_context()
    except SetupError as exc:
        print(exc, file=sys.stderr)
        return 2
    print(f"adapter: {ctx.describe()}")
    print(f"driver: {driver_description(ctx.adapter)}")
    print(f"features: {', '.join(ctx.features) or 'none'}")
    return 0  # an old lavapipe was named on stderr by the context's one-time warning


if __name__ == "__main__":
    raise SystemExit(main())
