"""The content of PNG pictures, decoded here (zlib and the five row filters;
8-bit RGB or RGBA, not interlaced: what cairo writes), for the CLI tests.

    png_check.py FILE...             each: a PNG of at least 300 x 200 pixels,
                                     not blank (a background that fills at
                                     most 97 % of it, at least 8 colours), its
                                     corner pixel the page's white
    png_check.py --same A B          A and B hold the same pixels (at most
                                     0.5 % differ)
    png_check.py --self-test         a blank picture, a tiny one and a
                                     non-PNG are refused; a drawn one passes
Exit 0 when every check holds; prints what it measured."""
import struct
import sys
import zlib


def decode(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("%s: not a PNG" % path)
    pos, idat, head = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if zlib.crc32(kind + body) != struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])[0]:
            raise ValueError("%s: chunk %s fails its CRC" % (path, kind))
        if kind == b"IHDR":
            head = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
        pos += 12 + n
    w, h, depth, colour, _, _, interlace = head
    if depth != 8 or colour not in (2, 6) or interlace:
        raise ValueError("%s: depth %d colour %d interlace %d not decoded here" % (path, depth, colour, interlace))
    bpp = 3 if colour == 2 else 4
    raw, stride, rows, prev = zlib.decompress(idat), w * bpp, [], bytearray(w * bpp)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, [[tuple(r[x * bpp:x * bpp + 3]) for x in range(w)] for r in rows]


def content(path):
    w, h, px = decode(path)
    counts = {}
    for row in px[::2]:
        for p in row[::2]:
            counts[p] = counts.get(p, 0) + 1
    total = sum(counts.values())
    top = max(counts.values()) / total
    corner = px[1][1]
    print("  %s: %d x %d, %d colours, the most common one %.1f %% of it, corner %s" %
          (path.split("/")[-1], w, h, len(counts), 100 * top, corner))
    return w >= 300 and h >= 200 and top <= 0.97 and len(counts) >= 8 and min(corner) >= 250


def same(a, b):
    if open(a, "rb").read() == open(b, "rb").read():
        print("  %s: byte for byte the first drawing" % b.split("/")[-1])
        return True
    wa, ha, pa = decode(a)
    wb, hb, pb = decode(b)
    if (wa, ha) != (wb, hb):
        print("  %s and %s: sizes %dx%d and %dx%d" % (a, b, wa, ha, wb, hb))
        return False
    diff = sum(1 for ra, rb in zip(pa, pb) for x, y in zip(ra, rb) if x != y)
    print("  %s: %d of %d pixels differ from the first drawing" % (b.split("/")[-1], diff, wa * ha))
    return diff <= 0.005 * wa * ha


def write_png(path, w, h, pixel):
    raw = b"".join(b"\x00" + bytes(c for x in range(w) for c in pixel(x, y)) for y in range(h))
    def chunk(k, b):
        return struct.pack(">I", len(b)) + k + b + struct.pack(">I", zlib.crc32(k + b))
    open(path, "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
                           chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def self_test():
    import os, tempfile
    d = tempfile.mkdtemp()
    p = os.path.join(d, "x.png")
    write_png(p, 400, 300, lambda x, y: (255, 255, 255))
    assert not content(p), "a blank picture passed"
    write_png(p, 40, 30, lambda x, y: (255, 255, 255) if x < 20 else ((x * 7) & 255, y, 9))
    assert not content(p), "a tiny picture passed"
    write_png(p, 400, 300, lambda x, y: (255, 255, 255) if x < 200 else ((x * 7) & 255, y & 255, 9))
    assert content(p), "a drawn picture failed"
    q = os.path.join(d, "y.png")
    write_png(q, 400, 300, lambda x, y: (255, 255, 255) if x < 250 else ((x * 7) & 255, y & 255, 9))
    assert same(p, p) and not same(p, q), "--same"
    open(p, "wb").write(b"GIF89a")
    try:
        content(p)
        raise AssertionError("a non-PNG passed")
    except ValueError:
        pass
    print("png_check self-test: ok")
    return True


if __name__ == "__main__":
    args = sys.argv[1:]
    if args == ["--self-test"]:
        ok = self_test()
    elif args[:1] == ["--same"]:
        ok = same(args[1], args[2])
    else:
        ok = all([content(a) for a in args])
    sys.exit(0 if ok else 1)
