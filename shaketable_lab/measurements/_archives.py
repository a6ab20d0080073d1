"""Compressed exports: a ``.gz`` file or a ``.zip`` of one record, found by their content.

:func:`unpacked` writes the one record a compressed file holds to a private temporary folder
(refusing more than the folder's disk can take, with a margin) and yields its path and name;
:func:`~shaketable_lab.measurements.reading.read_measurement` reads it as any file and names
the archive, not the temporary copy, in its messages. The folder is removed afterwards.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile

__all__: list[str] = []

_CHUNK = 1 << 20
_MAGIC = {b"\x1f\x8b": "gzip", b"PK\x03\x04": "zip"}


def archive_kind(path) -> str | None:
    """``"gzip"``, ``"zip"`` or None, from the file's first bytes (not its name)."""
    with open(path, "rb") as fh:
        head = fh.read(4)
    for magic, kind in _MAGIC.items():
        if head.startswith(magic):
            return kind
    return None


@contextlib.contextmanager
def unpacked(path, kind: str):
    """Yield ``(inner path, member name)`` of the record in the gzip or zip file ``path``."""
    import gzip
    import zipfile

    with tempfile.TemporaryDirectory(prefix="shaketable-unpacked-") as folder:
        if kind == "zip":
            try:
                archive = zipfile.ZipFile(path)
            except (zipfile.BadZipFile, OSError) as exc:
                raise ValueError(f"{path}: cannot be read as a zip archive ({exc})") from None
            with archive:
                members = [i for i in archive.infolist() if not i.is_dir()]
                if len(members) != 1:
                    listed = ", ".join(i.filename for i in members[:5]) or "none"
                    raise ValueError(f"{path}: a zip archive of a record holds one file; this one "
                                     f"holds {len(members)} ({listed}{', …' if len(members) > 5 else ''})"
                                     ": unpack the one to read")
                info = members[0]
                member = os.path.basename(info.filename) or "record"
                _check_room(path, info.file_size, folder)
                target = os.path.join(folder, member)
                try:
                    with archive.open(info) as src, open(target, "wb") as dst:
                        _copy_capped(src, dst, path, folder)
                except (zipfile.BadZipFile, OSError, EOFError) as exc:
                    raise ValueError(f"{path}: the archive is damaged ({exc})") from None
        else:
            name = os.path.basename(path)
            member = name[:-3] if name.lower().endswith(".gz") else name + ".unpacked"
            target = os.path.join(folder, member)
            try:
                with gzip.open(path, "rb") as src, open(target, "wb") as dst:
                    _copy_capped(src, dst, path, folder)
            except (OSError, EOFError) as exc:  # gzip.BadGzipFile is an OSError
                raise ValueError(f"{path}: the gzip file is damaged or cut short ({exc})") from None
        yield target, member


def _room(folder) -> int:
    """Bytes the temporary folder may take: its disk's free space less a tenth (and 64 MiB)."""
    free = shutil.disk_usage(folder).free
    return max(0, int(0.9 * free) - (64 << 20))


def _check_room(path, size: int, folder) -> None:
    if size > _room(folder):
        raise ValueError(f"{path}: its record unpacks to {size / 2**20:.4g} MiB, more than the "
                         f"temporary folder's disk can take ({_room(folder) / 2**20:.4g} MiB): "
                         "unpack it where there is room and read the file")


def _copy_capped(src, dst, path, folder) -> None:
    """Copy in chunks, refusing once the copy outgrows the room (a gzip's size is not stored
    reliably: its trailer keeps the size modulo 4 GiB)."""
    room, written = _room(folder), 0
    while True:
        block = src.read(_CHUNK)
        if not block:
            return
        written += len(block)
        if written > room:
            raise ValueError(f"{path}: its record unpacks to more than the temporary folder's "
                             f"disk can take ({room / 2**20:.4g} MiB): unpack it where there is "
                             "room and read the file")
        dst.write(block)
