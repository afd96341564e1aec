"""PNG encoding of the baked image, fast enough for 4096 x 4096: each row filtered by its
upper neighbour, bands of rows deflated in parallel and joined into one zlib stream (as pigz
does), the same bytes whatever the number of threads."""

from __future__ import annotations

import struct
import zlib

import numpy as np

# Rows per independently deflated band: the bands, not the threads, fix the bytes.
_BAND_ROWS = 256
# zlib level: on baked textures 1 compresses as well as Pillow's level 6 in a quarter of
# the time (docs/decisions.md, bake).
_LEVEL = 1


def png_bytes(image: np.ndarray) -> bytes:
    """The PNG file of an (h, w, 3) uint8 image (8-bit RGB, filter 'Up' on every row).

    Example
    -------
    >>> import io; from PIL import Image
    >>> img = np.arange(48, dtype=np.uint8).reshape(4, 4, 3)
    >>> bool((np.asarray(Image.open(io.BytesIO(png_bytes(img)))) == img).all())
    True
    """
    from concurrent.futures import ThreadPoolExecutor

    img = np.ascontiguousarray(image, np.uint8)
    h, w, c = img.shape
    rows = img.reshape(h, w * c)
    up = rows.copy()
    up[1:] -= rows[:-1]  # modulo 256: the 'Up' filter
    raw = np.concatenate([np.full((h, 1), 2, np.uint8), up], axis=1)
    bands = [raw[k:k + _BAND_ROWS].tobytes() for k in range(0, h, _BAND_ROWS)]
    last = len(bands) - 1
    with ThreadPoolExecutor(max_workers=2) as pool:
        parts = list(pool.map(_deflate, bands, [k == last for k in range(len(bands))]))
    adler = 1
    for band in bands:
        adler = zlib.adler32(band, adler)
    stream = b"\x78\x01" + b"".join(parts) + struct.pack(">I", adler)
    header = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", header) + _chunk(b"IDAT", stream)
            + _chunk(b"IEND", b""))


def _deflate(band: bytes, final: bool) -> bytes:
    """Raw deflate of one band, ending on a byte boundary (a full flush) unless ``final``."""
    z = zlib.compressobj(_LEVEL, zlib.DEFLATED, -15)
    return z.compress(band) + z.flush(zlib.Z_FINISH if final else zlib.Z_FULL_FLUSH)


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(
        ">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
