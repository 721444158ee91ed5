"""Writing a file whole or not at all, for every data-root tool that writes
one: a reader of the file sees the old contents or the new, never a part."""

import os
import tempfile


def replace(target, write):
    """Calls write(tmp) with a fresh file beside target (in its folder, so
    the rename is atomic; ending in its extension, lower case, so a program
    that picks its format by the name picks the same), then renames tmp over
    target.  The temporary file is gone afterwards, whether write raised or
    not; the new file has mode 0600 unless write changes it."""
    folder, name = os.path.split(target)
    suffix = os.path.splitext(name)[1].lower()
    fd, tmp = tempfile.mkstemp(prefix="." + name + "-", suffix=suffix, dir=folder)
    os.close(fd)
    try:
        write(tmp)
        os.replace(tmp, target)
    finally:
        if os.path.lexists(tmp):
            os.unlink(tmp)
