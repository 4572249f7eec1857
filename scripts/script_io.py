"""What every script of scripts/ does alike, as aspomdp does: it refuses bad input with one line
on stderr and exit 2, and writes each output whole or not at all."""
import os
import sys
import tempfile


class InputError(Exception):
    """An input a script cannot use, or an output it cannot write: its main() refuses it with
    the script's fail() (one line, exit 2)."""


def failing(name):
    """The script `name`'s fail(message): "name: message" on stderr, then exit 2."""

    def fail(message):
        print(f"{name}: {message}", file=sys.stderr)
        sys.exit(2)

    return fail


def write_replacing(path, write):
    """write(temporary) fills a temporary file beside `path`, which then replaces it: an
    interrupted or failed write leaves the previous file whole, never half a picture or table.
    InputError for a `path` that exists and is not a regular file (a rename would replace a
    folder, a device or the target of a link), or that cannot be written."""
    if os.path.lexists(path) and (os.path.islink(path) or not os.path.isfile(path)):
        raise InputError(f"{path}: exists and is not a regular file; not replacing it")
    stem, extension = os.path.splitext(os.path.basename(path))
    try:
        # The extension kept last: matplotlib and Pillow pick the format from it.
        fd, temporary = tempfile.mkstemp(
            dir=os.path.dirname(path) or ".", prefix=f".{stem}.", suffix=extension
        )
    except OSError as e:
        raise InputError(f"{path}: cannot write it ({e.strerror or e})") from e
    os.close(fd)
    try:
        write(temporary)
        with open(temporary, "rb") as f:
            os.fsync(f.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)  # mkstemp's 0600 would hide the file from the group
        os.replace(temporary, path)
    except OSError as e:
        raise InputError(f"{path}: cannot write it ({e.strerror or e})") from e
    finally:
        if os.path.exists(temporary):
            os.unlink(temporary)


def write_text(path, text):
    """`text` (UTF-8) into `path` by write_replacing."""

    def write(temporary):
        with open(temporary, "w", encoding="utf-8") as f:
            f.write(text)

    write_replacing(path, write)
