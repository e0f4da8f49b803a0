"""A participant's checkpoint file (docs/protocol.md, "Checkpoint and restart"), as the C++ side
writes it: the header of base/StateArchive.hpp (magic "FLXS", the format version as an int64,
the role as an int64 length and its bytes, host byte order) and then the participant's own
bytes; written atomically as base/StateFile.cpp does (to "<path>.tmp", fsync, rename over
<path>, fsync of the folder) and named by its size and FNV-1a 64 digest.

Test hook: when the environment variable FLEXDIE_TEST_KILL_DURING_CHECKPOINT is a non-empty
part of the path, the process kills itself (SIGKILL) half-way through writing that file.
"""

import os
import signal
import struct

MAGIC = b"FLXS"
FORMAT_VERSION = 3  # kFormatVersion of base/StateArchive.cpp
_INT64 = struct.Struct("=q")  # native byte order, standard size: std::int64_t as written

_FNV_OFFSET = 14695981039346656037
_FNV_PRIME = 1099511628211
_MASK = (1 << 64) - 1


class StateFileError(Exception):
    """A state file that cannot be written, read, or is not this role's state."""


def content_digest(data):
    """FNV-1a 64 of `data` (bytes), as 16 lowercase hexadecimal digits (contentDigest of
    base/StateFile.cpp)."""
    h = _FNV_OFFSET
    for byte in data:
        h = ((h ^ byte) * _FNV_PRIME) & _MASK
    return f"{h:016x}"


def header(role):
    """The StateWriter header of a state of `role`."""
    name = role.encode("utf-8")
    return MAGIC + _INT64.pack(FORMAT_VERSION) + _INT64.pack(len(name)) + name


def _sync_folder(folder):
    try:
        fd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
    except OSError:
        return
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def write(path, role, payload):
    """Writes header(role) + payload to `path` atomically (creating its folder); returns
    (size, digest) of the file's bytes."""
    data = header(role) + bytes(payload)
    folder = os.path.dirname(path) or "."
    temporary = path + ".tmp"
    hook = os.environ.get("FLEXDIE_TEST_KILL_DURING_CHECKPOINT", "")
    try:
        os.makedirs(folder, exist_ok=True)
        with open(temporary, "wb") as out:
            if hook and hook in path:
                out.write(data[:len(data) // 2])
                out.flush()
                os.fsync(out.fileno())
                os.kill(os.getpid(), signal.SIGKILL)
            out.write(data)
            out.flush()
            os.fsync(out.fileno())
        os.replace(temporary, path)
    except OSError as exc:
        raise StateFileError(f"checkpoint file {path}: {exc.strerror}; check the output "
                             f"folder's free space and permissions") from None
    _sync_folder(folder)
    return len(data), content_digest(data)


def read(path, role):
    """The participant's bytes of the state file `path` after its header, which must be a
    flexdie state of `role` in this format version."""
    try:
        with open(path, "rb") as source:
            data = source.read()
    except OSError as exc:
        raise StateFileError(f"checkpoint file {path} cannot be read ({exc.strerror})") from None
    position = 0

    def take(size, what):
        nonlocal position
        if position + size > len(data):
            raise StateFileError(f"{path}: truncated (ends at byte {len(data)}, in {what})")
        position += size
        return data[position - size:position]

    if take(len(MAGIC), "the header") != MAGIC:
        raise StateFileError(f"{path}: not a flexdie state file")
    version = _INT64.unpack(take(8, "the header"))[0]
    if version != FORMAT_VERSION:
        raise StateFileError(f"{path}: state format version {version}, this build reads "
                             f"version {FORMAT_VERSION}")
    length = _INT64.unpack(take(8, "the header"))[0]
    if length < 0:
        raise StateFileError(f"{path}: not a flexdie state file (a negative role length)")
    found = take(length, "the header").decode("utf-8", "replace")
    if found != role:
        raise StateFileError(f"{path}: the state of '{found}', expected '{role}'")
    return data[position:]
