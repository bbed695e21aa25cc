"""Screenshots of Meshcat pages (live server or StaticHtml replay) with headless chromium.

Used by the browser test and handy by hand::

    from browser_check import screenshot, colour_fraction
    png = screenshot(meshcat.web_url(), "live.png")
    print(colour_fraction(load_rgb(png), (0.2, 0.35, 0.9)))

WebGL without a GPU: chromium's software rasteriser (SwiftShader, through
ANGLE) renders three.js's canvas; ``--enable-unsafe-swiftshader`` is needed
since chromium 139 for WebGL to fall back to it at all.
"""

from __future__ import annotations

import base64
import contextlib
import json
import os
import select
import shutil
import signal
import tempfile
import time
from pathlib import Path
from typing import Callable

import numpy as np

CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")

BASE_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-extensions",
    "--disable-default-apps",
    "--no-first-run",
    "--no-default-browser-check",
    "--hide-scrollbars",
    "--mute-audio",
    "--disable-dev-shm-usage",
)


def find_chromium() -> str | None:
    """The path of a chromium (or chrome) executable on PATH, or None."""
    for name in CHROMIUM_NAMES:
        path = shutil.which(name)
        if path:
            return path
    return None


def _as_url(url_or_file: str | os.PathLike) -> str:
    text = str(url_or_file)
    if "://" in text:
        return text
    return Path(text).resolve().as_uri()


class _DevTools:
    """Chromium driven over the DevTools protocol on a pipe (``--remote-debugging-pipe``: JSON messages, each
    ended by a NUL byte, read on the browser's fd 3 and written on its fd 4), so no websocket client is needed."""

    def __init__(self, exe: str, flags: list[str], log):
        self._commands_r, self._commands = os.pipe()
        self._replies, replies_w = os.pipe()
        actions = [(os.POSIX_SPAWN_DUP2, self._commands_r, 3), (os.POSIX_SPAWN_DUP2, replies_w, 4),
                   (os.POSIX_SPAWN_OPEN, 0, os.devnull, os.O_RDONLY, 0), (os.POSIX_SPAWN_DUP2, log.fileno(), 1),
                   (os.POSIX_SPAWN_DUP2, log.fileno(), 2)]
        # posix_spawn, not subprocess: the fds must be 3 and 4 in the child, and a preexec_fn is unsafe beside
        # the threads of the process that serves Meshcat.
        self.pid = os.posix_spawn(exe, [exe, *flags, "--remote-debugging-pipe", "about:blank"], os.environ,
                                  file_actions=actions, setpgroup=0)
        os.close(self._commands_r)
        os.close(replies_w)
        self._buffer, self._next_id, self._session = b"", 0, None

    def call(self, method: str, timeout_s: float, **params) -> dict:
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params}
        if self._session is not None:
            message["sessionId"] = self._session
        os.write(self._commands, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout_s
        while True:
            while b"\0" in self._buffer:
                raw, self._buffer = self._buffer.split(b"\0", 1)
                reply = json.loads(raw)
                if reply.get("id") == self._next_id:
                    if "error" in reply:
                        raise RuntimeError(f"chromium refused {method}: {reply['error'].get('message')}")
                    return reply.get("result", {})
            ready, _, _ = select.select([self._replies], [], [], max(0.0, deadline - time.monotonic()))
            if not ready:
                raise TimeoutError(f"chromium did not answer {method} within {timeout_s:g} s")
            chunk = os.read(self._replies, 1 << 20)
            if not chunk:
                raise RuntimeError(f"chromium exited during {method}")
            self._buffer += chunk

    def open_page(self, timeout_s: float) -> None:
        """Attach to the browser's page; later calls go to it."""
        targets = self.call("Target.getTargets", timeout_s)["targetInfos"]
        page = next(t for t in targets if t["type"] == "page")
        self._session = self.call("Target.attachToTarget", timeout_s, targetId=page["targetId"], flatten=True)["sessionId"]

    def close(self, timeout_s: float = 10.0) -> None:
        """Ask the browser to quit (it ends its renderer and GPU processes), then kill what is left of its
        process group after ``timeout_s`` at most, and reap it."""
        self._session = None
        with contextlib.suppress(RuntimeError, TimeoutError, OSError):  # already gone, or not answering
            self.call("Browser.close", timeout_s)
        deadline = time.monotonic() + timeout_s
        exited = False
        while not exited and time.monotonic() < deadline:
            exited = os.waitpid(self.pid, os.WNOHANG) != (0, 0)
            time.sleep(0.0 if exited else 0.05)
        with contextlib.suppress(ProcessLookupError):  # the whole group has ended
            os.killpg(self.pid, signal.SIGKILL)
        if not exited:
            os.waitpid(self.pid, 0)
        os.close(self._commands)
        os.close(self._replies)


def screenshot(url_or_file: str | os.PathLike, out_png: str | os.PathLike, size: tuple[int, int] = (1024, 768),
               wait_ms: int = 4000, timeout_s: float = 60.0, until: Callable[[np.ndarray], bool] | None = None,
               extra_flags: tuple[str, ...] = ()) -> Path:
    """Load ``url_or_file`` in headless chromium and write a ``size`` PNG screenshot to ``out_png``.

    The page runs ``wait_ms`` of wall-clock time before the shot. With
    ``until`` (a test of the (H, W, 3) image, as :func:`load_rgb` gives it),
    it is shot again every half second after that until the test passes, and
    the last shot is kept if it never does by ``timeout_s``. Meshcat's live
    page draws its scene only once its websocket has delivered it, seconds
    after the page has loaded on a busy machine, so the waiting is done here,
    in a browser session over the DevTools protocol: chromium's own
    ``--screenshot`` shoots when the page has loaded (its ``--timeout`` only
    cuts a slow load short: 1.9 s with a timeout of 2.5, 8 or 20 s, measured),
    and ``--virtual-time-budget`` never expires while a Meshcat animation is
    loaded. Raises RuntimeError if chromium is missing, fails or does not
    answer.
    """
    exe = find_chromium()
    if exe is None:
        raise RuntimeError("chromium is not installed (apt-get install chromium)")
    out = Path(out_png).resolve()
    out.parent.mkdir(parents=True, exist_ok=True)
    if out.exists():
        out.unlink()
    deadline = time.monotonic() + timeout_s
    with tempfile.TemporaryDirectory(prefix="groundplan-chromium-", ignore_cleanup_errors=True) as profile, \
            tempfile.TemporaryFile(mode="w+") as log:
        browser = _DevTools(exe, [*BASE_FLAGS, *extra_flags, f"--user-data-dir={profile}",
                                  f"--window-size={size[0]},{size[1]}"], log)
        try:
            browser.open_page(timeout_s)
            browser.call("Emulation.setDeviceMetricsOverride", timeout_s, width=size[0], height=size[1],
                         deviceScaleFactor=1, mobile=False)
            browser.call("Page.navigate", timeout_s, url=_as_url(url_or_file))
            time.sleep(wait_ms / 1000)
            while True:
                png = base64.b64decode(browser.call("Page.captureScreenshot", timeout_s, format="png")["data"])
                out.write_bytes(png)
                if until is None or until(load_rgb(out)) or time.monotonic() + 0.5 > deadline:
                    return out
                time.sleep(0.5)
        except (RuntimeError, TimeoutError, StopIteration) as error:
            log.seek(0)
            raise RuntimeError(f"chromium failed for {url_or_file}: {error}\n{log.read()[-2000:]}") from error
        finally:
            browser.close()


def load_rgb(png: str | os.PathLike) -> np.ndarray:
    """An (H, W, 3) float array in [0, 1] of the PNG's colours (alpha dropped)."""
    from PIL import Image

    with Image.open(png) as image:
        return np.asarray(image.convert("RGB"), dtype=np.float64) / 255.0


def colour_mask(rgb: np.ndarray, colour: tuple[float, float, float], tol: float = 0.12) -> np.ndarray:
    """Pixels within ``tol`` (max abs per channel) of ``colour``."""
    return np.max(np.abs(rgb - np.asarray(colour, dtype=np.float64)), axis=-1) <= tol


def colour_fraction(rgb: np.ndarray, colour: tuple[float, float, float], tol: float = 0.12) -> float:
    """The fraction of pixels within ``tol`` of ``colour``."""
    return float(colour_mask(rgb, colour, tol).mean())
