"""Illuminated Shadowed Lines in a client/server session: a pvserver on a free loopback port.

The test starts its own pvserver (same DISPLAY: ctest runs under Xvfb), connects, loads the
plugin on both sides and draws polylines given as polydata, as an unstructured grid and as a
multiblock, both with the client rendering (geometry delivered to it) and with the server
rendering (remote rendering), shadows on and off. It checks:
- nothing is logged as an error or warning on either side, and the server is still alive;
- the images are not empty, shadows darken part of them, and client-rendered and
  server-rendered images agree;
- with the server rendering, the server drew shadow maps (ShadowMapRenderCount).
Before the fix the client aborted at the first render ("Wrong tag but don't know how to handle
it"): the client's representation handed a null piece to the delivery, the server a polydata.
The server is always killed: in `finally`, and by the kernel if this process dies first.
Environment: DTIFIBERS_PVSERVER (the pvserver to run), DTIFIBERS_PVSERVER_OPTIONS (extra
options for it). On a failure the server's output is printed: "bad X server connection" there
means the server could not open the (Xvfb) display, not a fault of the representation.
"""
import ctypes
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time

import numpy as np

import dtitest
import linetest
from paraview import simple

STARTUP_TIMEOUT_S = 30
SERVER_OPTIONS = os.environ.get("DTIFIBERS_PVSERVER_OPTIONS", "").split()


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _die_with_parent():
    # PR_SET_PDEATHSIG: the server gets SIGTERM when this test process dies, even by a crash.
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)


class Server:
    """A pvserver child whose output is collected in the background."""

    def __init__(self, executable):
        self.lines = []
        self.process = None
        for _ in range(3):  # the free port can be taken between the probe and the bind
            self.port = free_port()
            self.process = subprocess.Popen(
                [executable, "--server-port=%d" % self.port, "--timeout=2"] + SERVER_OPTIONS,
                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                preexec_fn=_die_with_parent)
            ready = threading.Event()
            threading.Thread(target=self._read, args=(ready,), daemon=True).start()
            if ready.wait(STARTUP_TIMEOUT_S) and self.process.poll() is None:
                return
            self.stop()
        raise AssertionError("pvserver did not start:\n" + self.output())

    def _read(self, ready):
        for line in self.process.stdout:
            self.lines.append(line)
            if "Accepting connection" in line:
                ready.set()
        ready.set()

    def output(self):
        return "".join(self.lines)

    def stop(self):
        if self.process and self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(10)


def pvserver_executable():
    candidates = [os.environ.get("DTIFIBERS_PVSERVER"),
                  os.path.join(os.path.dirname(os.path.realpath(sys.executable)), "pvserver"),
                  shutil.which("pvserver")]
    for path in candidates:
        if path and os.path.isfile(path) and os.access(path, os.X_OK):
            return path
    raise AssertionError("pvserver not found (set DTIFIBERS_PVSERVER)")


def lit_pixels(image):
    return int(np.count_nonzero(image.max(axis=2) > 0.1))


def run(server):
    simple.Connect("localhost", server.port, timeout=STARTUP_TIMEOUT_S)
    dtitest.check(simple.servermanager.ActiveConnection.IsRemote(),
                  "connected to pvserver on port %d" % server.port)
    plugin = dtitest.args().plugin
    simple.LoadPlugin(plugin, remote=False, ns=vars(simple))
    simple.LoadPlugin(plugin, remote=True, ns=vars(simple))

    # A dense bundle in front of a crossing fiber: shadows are large and easy to see.
    fibers = linetest.helix_bundle(fibers=12, points=120)
    polydata = linetest.polylines(fibers)
    grid = simple.MergeBlocks(Input=polydata)  # an unstructured grid of polylines
    blocks = simple.GroupDatasets(Input=[polydata, linetest.polylines(
        [linetest.line((-8, -8, 6), (8, 8, 6), 30)])])
    v = linetest.view((300, 300), parallel=False)
    linetest.camera(v, (0, -40, 30), focal=(0, 0, 6), up=(0, 0, 1))
    images = {}
    for name, source in (("polydata", polydata), ("grid", grid), ("multiblock", blocks)):
        d = linetest.show_lines(source, v, Ambient=0.2, Diffuse=0.8, LineWidth=3,
                                ShadowMapSize=1024, ShadowStrength=0.8, EnableShadows=1)
        for mode, threshold in (("client", 1e9), ("server", 0)):
            v.RemoteRenderThreshold = threshold  # MB of geometry above which the server renders
            d.EnableShadows = 1
            shadowed = linetest.capture(v, "ClientServer_%s_%s_shadows" % (name, mode))
            d.EnableShadows = 0
            unshadowed = linetest.capture(v, "ClientServer_%s_%s" % (name, mode))
            d.EnableShadows = 1
            darker = np.mean(shadowed.max(axis=2) < unshadowed.max(axis=2) - 0.1)
            images[name, mode] = (unshadowed, shadowed, darker)
            dtitest.check(lit_pixels(unshadowed) > 1500, "%s, %s renders: %d lit pixels"
                          % (name, mode, lit_pixels(unshadowed)))
            dtitest.check(darker > 0.01, "%s, %s: shadows darken %.2f%% of the image"
                          % (name, mode, 100 * darker))
            if mode == "server":
                d.UpdatePropertyInformation()
                count = d.GetPropertyValue("ShadowMapRenderCount")
                dtitest.check(count > 0, "%s: the server drew %d shadow maps" % (name, count))
        # The lines themselves differ by a few edge pixels (VTK draws wide lines with a
        # geometry shader in pvserver's offscreen window, as GL lines on the client); the
        # shadows must be the same: the server once drew them 1 texel thin (a quarter of these).
        (plain_c, shadow_c, darker_c), (plain_s, shadow_s, darker_s) = (
            images[name, "client"], images[name, "server"])
        for what, a, b, limit in (("unshadowed", plain_c, plain_s, 0.01),
                                  ("shadowed", shadow_c, shadow_s, 0.02)):
            off = np.mean(np.abs(a - b).max(axis=2) > 0.25)
            dtitest.check(off < limit, "%s, %s: client and server images agree (%.2f%% of the "
                          "pixels differ, limit %.0f%%)" % (name, what, 100 * off, 100 * limit))
        dtitest.check(abs(darker_s - darker_c) <= 0.2 * darker_c,
                      "%s: shadows as large when the server renders (%.2f%%) as when the client "
                      "does (%.2f%%)" % (name, 100 * darker_s, 100 * darker_c))
        simple.Hide(source, v)
    dtitest.check(server.process.poll() is None, "pvserver is still running")
    for view in list(simple.GetViews()):
        simple.Delete(view)


def main():
    if hasattr(sys.stdout, "reconfigure"):
        sys.stdout.reconfigure(line_buffering=True)  # keeps what passed if the client aborts
    dtitest.load_plugin()  # checks the plugin path; the builtin session is replaced below
    server = Server(pvserver_executable())
    started = time.time()
    try:
        with dtitest.CapturedErrors() as errors:
            run(server)
            simple.Disconnect()
        time.sleep(1)  # lets the server print what the last messages caused
        log = server.output()  # before our own SIGTERM, which the server logs as FATL
        # pvpython's print() goes through the output window too: keep only VTK's messages.
        bad = [line for line in errors.text.splitlines()
               if "ERROR" in line or "Warning" in line or "Wrong tag" in line]
        dtitest.check(not bad, "no error or warning on the client" + (
            "" if not bad else ":\n" + "\n".join(bad)))
    except BaseException:
        print("pvserver's output:\n" + server.output())  # why the server went away, if it did
        raise
    finally:
        server.stop()
    bad = [line for line in log.splitlines()
           if "ERR|" in line or "Wrong tag" in line or "Warning" in line or "FATL" in line]
    dtitest.check(not bad, "no error or warning on the server" + (
        "" if not bad else ":\n" + "\n".join(bad)))
    print("client/server checks took %.1f s" % (time.time() - started))
    dtitest.finish()


main()
