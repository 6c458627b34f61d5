#!/usr/bin/python3
"""Screenshots of the ParaView GUI at the marked steps of an XML GUI test, for docs/user-guide.md.

    /usr/bin/python3 scripts/gui_screenshots.py [--build build] [--xml Testing/XML/Workflow.xml]
                                                [--out docs/images]

The GUI test is played back unchanged, except that the test's fixed 300x300 view size is left
out and every `<!-- screenshot: NAME | caption -->` comment becomes "File > Save State" to
NAME.pvsm followed by a pause. ParaView runs under its own Xvfb whose frame buffer is a file
(`Xvfb -fbdir`); when a state file appears, this script waits for the GUI to repaint and copies
the frame buffer to OUT/gui-NAME.png (cropped to the main window). So every picture in the user
guide shows a state that the test suite reaches, and the saved states show what was on screen.
"""
import argparse, os, re, shutil, struct, subprocess, sys, tempfile, threading, time, zlib

import numpy as np

MARK = re.compile(r"<!--\s*screenshot:\s*([\w-]+)\s*\|\s*(.*?)\s*(?:\|\s*menu:\s*(\w+)/(\w+)\s*)?-->", re.S)
ESCAPE = 16777216  # Qt::Key_Escape
WINDOW_SIZE = re.compile(r"\s*<pqevent[^>]*actionTesting_Window_Size[^>]*/>|"
                         r"\s*<pqevent[^>]*arguments=\"menuTools\"[^>]*/>")


def capture_events(name, state_dir, pause_ms, menu=None, submenu=None):
    """Save State (the signal to take the picture), optionally open menu > submenu, pause."""
    path = os.path.join(state_dir, name + ".pvsm")
    events = ('<pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menu_File" />\n'
            '  <pqevent object="pqClientMainWindow/menubar/menu_File" command="activate" '
            'arguments="actionFileSaveServerState" />\n'
            f'  <pqevent object="pqClientMainWindow/FileSaveServerStateDialog" command="filesSelected" '
            f'arguments="{path}" />\n')
    if menu:
        bar = "pqClientMainWindow/menubar"
        events += (f'  <pqevent object="{bar}" command="activate" arguments="{menu}" />\n'
                   f'  <pqevent object="{bar}/{menu}" command="activate" arguments="{submenu}" />\n')
    events += f'  <pqevent object="pqClientMainWindow" command="pause" arguments="{pause_ms}" />'
    if menu:
        events += (f'\n  <pqevent object="{bar}/{menu}/{submenu}" command="key" arguments="{ESCAPE}" />'
                   f'\n  <pqevent object="{bar}/{menu}" command="key" arguments="{ESCAPE}" />')
    return events


def read_xwd(path):
    """The screen as an (h, w, 3) uint8 array from an Xvfb XWD frame-buffer file (TrueColor)."""
    with open(path, "rb") as f:
        data = f.read()
    fields = struct.unpack(">25I", data[:100])
    header_size, width, height = fields[0], fields[4], fields[5]
    byte_order, bits_per_pixel, bytes_per_line, ncolors = fields[7], fields[11], fields[12], fields[19]
    if bits_per_pixel != 32:
        raise RuntimeError(f"{path}: {bits_per_pixel} bits per pixel, expected 32 (Xvfb depth 24)")
    start = header_size + 12 * ncolors
    pixels = np.frombuffer(data, dtype="<u4" if byte_order == 0 else ">u4",
                           count=bytes_per_line // 4 * height, offset=start)
    pixels = pixels.reshape(height, bytes_per_line // 4)[:, :width]
    rgb = np.stack([(pixels >> 16) & 255, (pixels >> 8) & 255, pixels & 255], axis=-1)
    return rgb.astype(np.uint8)


def write_png(path, rgb):
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(h))
    def chunk(tag, body):
        return struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def crop_to_window(rgb):
    """Xvfb's background is black; the main window is the bounding box of everything else."""
    ys, xs = np.nonzero(rgb.max(axis=-1) > 0)
    return rgb[ys.min():ys.max() + 1, xs.min():xs.max() + 1] if len(ys) else rgb


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(root, "build"))
    parser.add_argument("--xml", default=os.path.join(root, "Testing", "XML", "Workflow.xml"))
    parser.add_argument("--out", default=os.path.join(root, "docs", "images"))
    parser.add_argument("--screen", default="1440x900")
    parser.add_argument("--pause-ms", type=int, default=4000)
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)

    plugin = open(os.path.join(args.build, "DTIFibersPluginPath.txt")).read().strip()
    work = tempfile.mkdtemp(prefix="dti-gui-shots-")
    text = open(args.xml).read()
    shots = MARK.findall(text)
    if not shots:
        sys.exit(f"{args.xml}: no <!-- screenshot: NAME | caption --> marks")
    text = MARK.sub(lambda m: capture_events(m.group(1), work, args.pause_ms, m.group(3), m.group(4)), text)
    text = WINDOW_SIZE.sub("", text)
    script = os.path.join(work, "guide.xml")
    open(script, "w").write(text)

    display = f":{os.getpid() % 800 + 100}"
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", args.screen + "x24", "-fbdir", work,
                             "-nolisten", "tcp", "-noreset"], stderr=subprocess.DEVNULL)
    time.sleep(2)
    env = dict(os.environ, DISPLAY=display)
    gui = subprocess.Popen(["paraview", "--dr", "--plugin-search-paths=" + os.path.dirname(plugin),
                            "--plugins=DTIFibers", "--data-directory=" + os.path.join(root, "Testing", "Data"),
                            "--test-script=" + script, "--exit", "-geometry", "1440x900+0+0"], env=env)
    done = set()
    try:
        while gui.poll() is None or len(done) < len(shots):
            for name, caption, *_ in shots:
                state = os.path.join(work, name + ".pvsm")
                if name not in done and os.path.exists(state):
                    time.sleep(args.pause_ms / 2000.0)  # the dialog closes, the GUI repaints
                    png = os.path.join(args.out, f"gui-{name}.png")
                    write_png(png, crop_to_window(read_xwd(os.path.join(work, "Xvfb_screen0"))))
                    print(f"{png}: {caption}")
                    done.add(name)
            if gui.poll() is not None and len(done) < len(shots):
                break
            time.sleep(0.1)
    finally:
        if gui.poll() is None:
            gui.kill()
        xvfb.kill()
    missing = [shot[0] for shot in shots if shot[0] not in done]
    shutil.rmtree(work, ignore_errors=True)
    if missing or gui.returncode:
        sys.exit(f"no screenshot for {missing}; paraview exited with {gui.returncode}")


if __name__ == "__main__":
    main()
