"""Helpers shared by the figure scripts of this folder for reading mesoshock run files."""

import numpy as np


def names(attr):
    """A name list attribute: an array of strings, or (older files) one comma-joined string."""
    def text(x):
        return x.decode() if isinstance(x, (bytes, np.bytes_)) else str(x)
    if isinstance(attr, (bytes, np.bytes_, str)):
        return text(attr).split(",")
    return [text(x) for x in np.asarray(attr).ravel()]
