"""Hostile cases of DTI Nrrd Reader: broken files (truncated, too long, wrong sizes, bad
encodings, directories, missing data files, garbage), bad samples (NaN, Inf, huge), degenerate
geometry (zero, NaN, huge, parallel space directions; NaN origins; singular frames), and the
enumerations out of range."""
import gzip
import os

import numpy as np

from hostile_context import sweep
from hostile_driver import Case

DIMS = (4, 3, 2)
HEADER = """NRRD0005
type: float
dimension: 4
space: right-anterior-superior
sizes: 7 {sx} {sy} {sz}
space directions: none (2,0,0) (0,2,0) (0,0,2)
kinds: 3D-masked-symmetric-matrix space space space
endian: little
encoding: {encoding}
space origin: (0,0,0)
measurement frame: (1,0,0) (0,1,0) (0,0,1)
"""


def samples(dims=DIMS):
    """Mask 1 and diag(1.7, 0.3, 0.3) e-3 (xx xy xz yy yz zz) at every voxel."""
    count = int(np.prod(dims))
    return np.tile([1, 1.7e-3, 0, 0, 0.3e-3, 0, 0.3e-3], (count, 1)).astype("<f4")


def header(encoding="ascii", dims=DIMS, replace=(), extra=""):
    text = HEADER.format(sx=dims[0], sy=dims[1], sz=dims[2], encoding=encoding)
    for old, new in replace:
        if old not in text:
            raise AssertionError("the header has no %r" % old)
        text = text.replace(old, new)
    return text + extra


def ascii_body(values):
    return "\n".join(" ".join("%.9g" % v for v in row) for row in np.asarray(values)) + "\n"


def attached(context, name, replace=(), values=None, extra="", dims=DIMS, **properties):
    """An attached ASCII file with header lines replaced."""
    values = samples(dims) if values is None else values
    text = header("ascii", dims, replace, extra) + "\n" + ascii_body(values)
    return context.reader(context.write(name + ".nrrd", text), **properties)


def detached(context, name, data, encoding="raw", replace=(), data_name=None, **properties):
    """A .nhdr with its data in `name`.raw (bytes `data`, None: no data file)."""
    data_name = data_name or name + ".raw"
    text = header(encoding, replace=replace) + "data file: %s\n" % data_name
    if data is not None:
        context.write(data_name, data)
    return context.reader(context.write(name + ".nhdr", text), **properties)


RAW = samples().tobytes()


def case(label, build, expect="error", words=()):
    return Case("DTINrrdReader." + label, "DTINrrdReader", build, expect=expect, words=words)


W_SIZE = ("bytes", "size", "truncated", "read", "short", "data")


def file_cases():
    """Broken files: data, encodings, names, headers."""
    w_size = W_SIZE
    cases = [
        case("valid ascii", lambda c: attached(c, "valid"), "ok"),
        case("valid raw detached", lambda c: detached(c, "rawok", RAW), "ok"),
        case("valid gzip detached", lambda c: detached(c, "gzok", gzip.compress(RAW), "gzip"),
             "ok"),
        case("truncated raw", lambda c: detached(c, "trunc", RAW[:100]), words=w_size),
        case("raw one byte short", lambda c: detached(c, "short1", RAW[:-1]), words=w_size),
        case("raw too long", lambda c: detached(c, "long", RAW + bytes(28)), words=w_size),
        case("empty data file", lambda c: detached(c, "emptyraw", b""), words=w_size),
        case("truncated gzip", lambda c: detached(c, "gztrunc", gzip.compress(RAW)[:40], "gzip"),
             words=w_size + ("gzip",)),
        case("gzip garbage", lambda c: detached(c, "gzbad", b"\x1f\x8b" + bytes(200), "gzip"),
             words=w_size + ("gzip", "inflate", "compress")),
        case("bzip2 garbage", lambda c: detached(c, "bzbad", b"BZh9" + bytes(200), "bzip2"),
             words=w_size + ("bzip2", "compress")),
        case("hex odd digits", lambda c: detached(c, "hexbad", b"zz" * 50, "hex"),
             words=w_size + ("hex",)),
        case("unknown encoding", lambda c: detached(c, "rot13", RAW, "rot13"),
             words=("encoding", "rot13")),
        case("missing data file", lambda c: detached(c, "missing", None), words=("open", "file")),
        case("data file is a directory",
             lambda c: detached(c, "dirdata", None, data_name=_mkdir(c, "datadir")),
             words=("director", "file", "read")),
        case("FileName is a directory", lambda c: c.reader(_mkdir(c, "adir")),
             words=("director",)),
        case("FileName missing", lambda c: c.reader(c.path("nothere.nrrd")),
             words=("nothere", "exist", "open")),
        case("FileName empty string", lambda c: c.reader(""), words=("FileName", "file")),
        case("empty file", lambda c: c.reader(c.write("empty.nrrd", b"")),
             words=("empty", "magic", "NRRD", "EOF", "header")),
        case("magic only", lambda c: c.reader(c.write("magic.nrrd", "NRRD0004\n")),
             words=("type", "dimension", "sizes", "header", "field", "EOF")),
        case("garbage bytes", lambda c: c.reader(c.write("garbage.nrrd", os.urandom(4096))),
             words=("magic", "NRRD", "header")),
        case("wrong magic", lambda c: attached(c, "magicbad", [("NRRD0005", "NRRD9999")]),
             words=("magic", "NRRD", "version")),
        case("negative size", lambda c: attached(c, "negsize", [("sizes: 7 4", "sizes: 7 -4")]),
             words=("size",)),
        case("zero size", lambda c: attached(c, "zerosize", [("sizes: 7 4", "sizes: 7 0")]),
             words=("size",)),
        case("huge sizes, tiny data", lambda c: detached(
            c, "hugesize", RAW, replace=[("sizes: 7 4 3 2", "sizes: 7 2000 2000 2000")]),
            words=w_size + ("memory", "large", "GiB")),
        case("sizes overflow int64", lambda c: detached(
            c, "overflow", RAW, replace=[("sizes: 7 4 3 2", "sizes: 7 4294967296 4294967296 8")]),
            words=w_size + ("memory", "large", "overflow", "GiB")),
        case("dimension says 3", lambda c: attached(c, "dim3", [("dimension: 4", "dimension: 3")]),
             words=("dimension", "sizes", "axes", "field")),
        case("dimension 0", lambda c: attached(c, "dim0", [("dimension: 4", "dimension: 0")]),
             words=("dimension",)),
        case("unknown type", lambda c: attached(c, "typebad", [("type: float", "type: quad")]),
             words=("type", "quad")),
        case("type block", lambda c: attached(c, "typeblock", [("type: float", "type: block")]),
             words=("type", "block")),
        case("kinds count wrong", lambda c: attached(
            c, "kinds3", [(" space space space\n", " space space\n")]), words=("kind",)),
        case("symmetric kind with 7 components", lambda c: attached(
            c, "kind7", [("3D-masked-symmetric-matrix", "3D-symmetric-matrix")]),
            words=("kind", "size", "component", "6")),
        case("masked kind with 6 components", lambda c: attached(
            c, "kind6", [("sizes: 7", "sizes: 6")], values=samples()[:, 1:]),
            words=("kind", "size", "component", "7")),
        case("9 components 3D-matrix", lambda c: attached(
            c, "matrix9", [("sizes: 7", "sizes: 9"), ("3D-masked-symmetric-matrix", "3D-matrix")],
            values=np.tile(np.eye(3).ravel() * 1e-3, (24, 1))), "ok"),
    ]
    return cases


def geometry_cases():
    """Degenerate geometry, odd shapes, odd headers, huge claims."""
    w_size = W_SIZE
    cases = [
        case("space directions parallel", lambda c: attached(
            c, "parallel", [("(0,2,0)", "(2,0,0)")]), words=("parallel", "singular", "direction")),
        case("space directions zero", lambda c: attached(
            c, "sdzero", [("(0,2,0)", "(0,0,0)")]), words=("spacing", "direction", "zero")),
        case("space directions NaN", lambda c: attached(
            c, "sdnan", [("(0,2,0)", "(0,nan,0)")]), words=("direction", "NaN", "finite")),
        case("space directions 1e300", lambda c: attached(
            c, "sdhuge", [("(0,2,0)", "(0,1e300,0)")]), words=("spacing", "direction")),
        case("space directions 1e-300", lambda c: attached(
            c, "sdtiny", [("(0,2,0)", "(0,1e-300,0)")]), words=("spacing", "direction")),
        case("space directions 1e-120 and 1e120", lambda c: attached(
            c, "sd120", [("(2,0,0)", "(1e-120,0,0)"), ("(0,2,0)", "(0,1e120,0)")]),
            words=("spacing",)),
        case("space directions garbage", lambda c: attached(
            c, "sdjunk", [("(0,2,0)", "(0,two,0)")]), words=("direction",)),
        case("space origin NaN", lambda c: attached(
            c, "orignan", [("space origin: (0,0,0)", "space origin: (nan,0,0)")]),
            words=("origin",)),
        case("space origin Inf", lambda c: attached(
            c, "originf", [("space origin: (0,0,0)", "space origin: (inf,0,0)")]),
            words=("origin",)),
        case("space origin 1e300", lambda c: attached(
            c, "orighuge", [("space origin: (0,0,0)", "space origin: (1e300,0,0)")]),
            words=("origin",)),
        case("unknown space", lambda c: attached(
            c, "spacebad", [("right-anterior-superior", "upside-down")]), words=("space",)),
        case("1x1x1 volume", lambda c: attached(c, "one", dims=(1, 1, 1)), "either"),
        case("1x5x1 volume", lambda c: attached(c, "line", dims=(1, 5, 1)), "either"),
        case("CRLF line endings", lambda c: c.reader(c.write(
            "crlf.nrrd", (header() + "\n" + ascii_body(samples())).replace("\n", "\r\n"))),
            "either", words=("header", "line", "field")),
        case("1 MB header line", lambda c: attached(c, "longline", extra="# " + "x" * 2 ** 20
                                                    + "\n"), "either"),
        case("multi-file data with missing parts", lambda c: c.reader(c.write(
            "multi.nhdr", header("raw") + "data file: part%03d.raw 0 99 1\n")),
            words=("open", "file", "part")),
        case("byte skip past the end", lambda c: detached(
            c, "skip", RAW, replace=[("encoding: raw", "encoding: raw\nbyte skip: 100000")]),
            words=w_size + ("skip",)),
        case("byte skip -2", lambda c: detached(
            c, "skipneg", RAW, replace=[("encoding: raw", "encoding: raw\nbyte skip: -2")]),
            words=w_size + ("skip",)),
        case("line skip 1e9", lambda c: detached(
            c, "lskip", RAW, replace=[("encoding: raw", "encoding: raw\nline skip: 1000000000")]),
            words=w_size + ("skip",)),
        case("512^3 tensors, a sparse data file of the right size (3.8 GB)",
             lambda c: detached(c, "sparse", _sparse(c, "sparse.raw", 7 * 4 * 512 ** 3),
                                replace=[("sizes: 7 4 3 2", "sizes: 7 512 512 512")]),
             words=("memory", "GiB", "budget")),
        case("gzip bomb: 256 MB of zeros for 672 bytes of samples",
             lambda c: detached(c, "bomb", _bomb(), "gzip"), words=w_size + ("gzip",)),
        case("256^3 tensors claimed, 40 bytes of gzip",
             lambda c: detached(c, "gzshort", gzip.compress(RAW)[:40], "gzip",
                                replace=[("sizes: 7 4 3 2", "sizes: 7 256 256 256")]),
             words=w_size + ("gzip", "memory")),
    ]
    return cases


def _sparse(context, name, size):
    """None after making `name` a sparse file of `size` bytes (no disk used: zeros)."""
    with open(context.path(name), "wb") as f:
        f.truncate(size)
    return None


def _bomb():
    import zlib
    compressor = zlib.compressobj(1, zlib.DEFLATED, 31)   # gzip container
    chunk = bytes(1 << 24)
    data = compressor.compress(RAW)
    for _ in range(16):
        data += compressor.compress(chunk)
    return data + compressor.flush()


def value_cases():
    def with_sample(c, name, value, component=1, **properties):
        values = samples()
        values[5, component] = value
        return detached(c, name, values.tobytes(), **properties)
    cases = []
    for label, value in (("NaN", np.nan), ("Inf", np.inf), ("-Inf", -np.inf)):
        for mode in (0, 1):
            cases.append(Case("DTINrrdReader.sample %s, NonFiniteSamples=%d" % (label, mode),
                              "DTINrrdReader",
                              lambda c, v=value, m=mode, l=label: with_sample(
                                  c, "nf%s%d" % (l, m), v, NonFiniteSamples=m),
                              expect="error" if mode == 0 else "flagged",
                              words=("NaN", "Inf", "finite", "NonFinite")))
    cases.append(Case("DTINrrdReader.mask NaN", "DTINrrdReader",
                      lambda c: with_sample(c, "masknan", np.nan, component=0),
                      expect="error", words=("NaN", "finite", "Mask", "NonFinite")))
    cases.append(Case("DTINrrdReader.sample 3e38 rotated by a frame", "DTINrrdReader",
                      lambda c: _huge_rotated(c), words=("float", "range", "overflow", "finite",
                                                         "large")))
    for label, frame in (("singular", "(1,0,0) (1,0,0) (0,0,1)"),
                         ("NaN", "(nan,0,0) (0,1,0) (0,0,1)"),
                         ("scaled by 2", "(2,0,0) (0,2,0) (0,0,2)"),
                         ("zero", "(0,0,0) (0,0,0) (0,0,0)")):
        for apply in (1, 0):
            cases.append(Case("DTINrrdReader.measurement frame %s, Apply=%d" % (label, apply),
                              "DTINrrdReader",
                              lambda c, f=frame, a=apply, l=label: attached(
                                  c, "frame%s%d" % (l.replace(" ", ""), a),
                                  [("(1,0,0) (0,1,0) (0,0,1)", f)], ApplyMeasurementFrame=a),
                              expect="error" if apply else "either",
                              words=("frame", "measurement")))
    cases += sweep("DTINrrdReader", "OutputSpace", 0, 1,
                   lambda c, v: attached(c, "os%r" % v, OutputSpace=v), integer=True, enum=True)
    cases += sweep("DTINrrdReader", "NonFiniteSamples", 0, 1,
                   lambda c, v: attached(c, "nfs%r" % v, NonFiniteSamples=v), integer=True,
                   enum=True)
    cases += sweep("DTINrrdReader", "ApplyMeasurementFrame", 0, 1,
                   lambda c, v: attached(c, "amf%r" % v, ApplyMeasurementFrame=v), integer=True)
    return cases


def _huge_rotated(context):
    values = samples()
    values[3, 1:] = np.array([1, -1, 1, 1, -1, 1]) * 3e38
    c, s = np.cos(0.5), np.sin(0.5)
    frame = "(%r,%r,0) (%r,%r,0) (0,0,1)" % (c, s, -s, c)
    return detached(context, "huge", values.tobytes(),
                    replace=[("(1,0,0) (0,1,0) (0,0,1)", frame)])


def _mkdir(context, name):
    os.makedirs(context.path(name), exist_ok=True)
    return context.path(name)


def cases():
    return file_cases() + geometry_cases() + value_cases()
