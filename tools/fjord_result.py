"""Opening fjord result files, for the plot scripts.

Checks that the file exists (naming the .partial file of a run that has not
finished), is readable HDF5 and holds the datasets a plot needs.
"""
import h5py


class ResultError(Exception):
    """The file cannot be used; the message says why."""


def open_result(path, required, what="a fjord result file"):
    """Returns the open h5py.File; raises ResultError. `what` completes "is it ...?"."""
    if not path.exists():
        partial = path.with_name(path.name + ".partial")
        hint = f" ({partial.name} exists: the run has not finished)" if partial.exists() else ""
        raise ResultError(f"no such file: {path}{hint}")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise ResultError(f"{path} is not a readable HDF5 file ({e})") from None
    missing = ["/" + n for n in required if n not in f]
    if missing:
        f.close()
        raise ResultError(f"{path} lacks {', '.join(missing)}; is it {what}?")
    return f
