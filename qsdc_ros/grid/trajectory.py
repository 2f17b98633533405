"""Trajectories streamed to disk row by row, and read back by column, by row or in chunks.

A plant records one row of named values per step (``t`` first). Kept in Python
lists, a 15-DER run grows by ~0.7 MB per simulated second and a 1500-DER run by
~50 MB; so rows go through a :class:`TrajectorySink`, which holds at most
``buffer_bytes`` of them in memory and appends the rest to a file as raw
float64 in the ``.npy`` layout (a 128-byte header whose shape is rewritten on
every flush, so a named file is a valid ``.npy`` that ``numpy.load`` opens).
Without a path the file is an anonymous temporary file, deleted when the sink
and every reader of it are gone.

A :class:`Trajectory` reads the rows back: it is a read-only mapping of column
name -> array (what plots, metrics and CSV writers used to get as a dict), and
offers :meth:`Trajectory.chunks` and :meth:`Trajectory.reduce` to compute over
all rows in bounded memory. Small trajectories (under ``LOAD_LIMIT_BYTES``) are
read into memory once; larger ones are scanned in chunks of ``CHUNK_BYTES``.
"""

from __future__ import annotations

import os
import struct
import tempfile
from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import IO

import numpy as np
from numpy.typing import ArrayLike

HEADER_BYTES = 128                  # magic, version, length, and the dict padded with spaces
LOAD_LIMIT_BYTES = 16 * 2 ** 20     # trajectories up to this size are read into memory once
CHUNK_BYTES = 8 * 2 ** 20           # larger ones are scanned in chunks of about this size
BUFFER_BYTES = 2 ** 20              # rows a sink holds before writing them


def _npy_header(rows: int, cols: int) -> bytes:
    text = f"{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, {cols}), }}"
    body = text.ljust(HEADER_BYTES - 10 - 1) + "\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(body)) + body.encode("latin1")


class TrajectorySink:
    """Rows of named float values, appended one at a time and streamed to a file.

    Parameters
    ----------
    names : sequence of str
        Column names, ``t`` (s) first by convention.
    path : str or Path, optional
        File to write (a ``.npy``); an anonymous temporary file when omitted.
    buffer_bytes : int
        Rows held in memory before they are written (at least one row).
    """

    def __init__(self, names: Sequence[str], path: str | os.PathLike[str] | None = None,
                 buffer_bytes: int = BUFFER_BYTES):
        self.names = list(names)
        self.path = None if path is None else str(path)
        # held open for the sink's life (rows are appended as they come; close() or the sink's end closes it)
        self._file = open(path, "w+b") if path is not None else tempfile.TemporaryFile(prefix="qsdc-trajectory-")  # noqa: SIM115
        self._cols = len(self.names)
        self._buffer = np.empty((max(1, buffer_bytes // (8 * self._cols)), self._cols))
        self._buffered = 0
        self._written = 0
        self._last: np.ndarray | None = None
        self._file.write(_npy_header(0, self._cols))

    def __len__(self) -> int:
        return self._written + self._buffered

    def append(self, row: ArrayLike) -> None:
        """Record one row (``len(names)`` values)."""
        self._buffer[self._buffered] = row
        self._buffered += 1
        if self._buffered == len(self._buffer):
            self.flush()

    def last_row(self) -> np.ndarray:
        """The most recent row (a read-only array of ``len(names)`` values)."""
        if self._buffered:
            out = self._buffer[self._buffered - 1].copy()
        elif self._last is not None:
            out = self._last.copy()
        else:
            raise IndexError("no row recorded yet")
        out.flags.writeable = False
        return out

    def flush(self) -> None:
        """Write the buffered rows and update the header's row count."""
        if self._buffered:
            block = self._buffer[:self._buffered]
            os.pwrite(self._file.fileno(), block.tobytes(), HEADER_BYTES + 8 * self._cols * self._written)
            self._written += self._buffered
            self._last = block[-1].copy()
            self._buffered = 0
            os.pwrite(self._file.fileno(), _npy_header(self._written, self._cols), 0)

    def trajectory(self) -> Trajectory:
        """A reader of every row recorded so far (later rows are not part of it)."""
        self.flush()
        return Trajectory(self.names, self._written, file=self._file)

    @property
    def memory_bytes(self) -> int:
        """Bytes of rows this sink holds in memory: its buffer, whatever the length of the run."""
        return self._buffer.nbytes


class Trajectory(Mapping):
    """Recorded rows, read back: a read-only mapping of column name -> float array, plus chunked access.

    Parameters
    ----------
    names : sequence of str
        Column names.
    n_rows : int
        Rows.
    file : file object, optional
        Open file holding the rows in the ``.npy`` layout of :class:`TrajectorySink`.
    data : numpy.ndarray, optional
        The rows in memory instead, shape (n_rows, len(names)).
    """

    def __init__(self, names: Sequence[str], n_rows: int, file: IO[bytes] | None = None,
                 data: np.ndarray | None = None):
        self.names = list(names)
        self.n_rows = n_rows
        self._index = {n: k for k, n in enumerate(self.names)}
        self._file, self._data = file, data
        if data is None and self.nbytes <= LOAD_LIMIT_BYTES:
            self._data = self._read(0, n_rows)

    @classmethod
    def from_columns(cls, columns: Mapping[str, np.ndarray]) -> Trajectory:
        """A trajectory in memory from equal-length columns (a Trajectory is returned as it is)."""
        if isinstance(columns, Trajectory):
            return columns
        names = list(columns)
        arrays = [np.asarray(columns[n], dtype=float) for n in names]
        n_rows = len(arrays[0]) if arrays else 0
        data = np.column_stack(arrays) if arrays else np.empty((0, 0))
        return cls(names, n_rows, data=data.reshape(n_rows, len(names)))

    # --- mapping ---------------------------------------------------------------
    def __getitem__(self, name: str) -> np.ndarray:
        k = self._index[name]
        if self._data is not None:
            return self._data[:, k].copy()
        return np.concatenate([block[:, k].copy() for _, block in self.chunks()]) if self.n_rows else np.empty(0)

    def __iter__(self) -> Iterator[str]:
        return iter(self.names)

    def __len__(self) -> int:
        return len(self.names)

    def __contains__(self, name: object) -> bool:
        return name in self._index

    # --- rows and chunks -------------------------------------------------------
    @property
    def nbytes(self) -> int:
        """Size of the rows (bytes)."""
        return 8 * self.n_rows * len(self.names)

    def index(self, names: Sequence[str]) -> np.ndarray:
        """Column positions of ``names``."""
        return np.array([self._index[n] for n in names], dtype=int)

    def _read(self, start: int, stop: int) -> np.ndarray:
        if self._file is None:
            raise ValueError("a trajectory given neither a file nor its rows")
        cols = len(self.names)
        raw = os.pread(self._file.fileno(), 8 * cols * (stop - start), HEADER_BYTES + 8 * cols * start)
        return np.frombuffer(raw, dtype="<f8").reshape(stop - start, cols)

    def rows(self, start: int, stop: int) -> np.ndarray:
        """Rows ``start`` to ``stop`` (exclusive), shape (stop - start, len(names))."""
        if self._data is not None:
            return self._data[start:stop]
        return self._read(start, stop)

    def row(self, k: int) -> np.ndarray:
        """Row ``k`` (negative counts from the end)."""
        k = k + self.n_rows if k < 0 else k
        if not 0 <= k < self.n_rows:
            raise IndexError(f"row {k} of a trajectory of {self.n_rows} rows")
        return self.rows(k, k + 1)[0]

    def chunks(self, chunk_bytes: int = CHUNK_BYTES) -> Iterator[tuple[int, np.ndarray]]:
        """(first row, block of rows) covering every row in order, each block about ``chunk_bytes``."""
        if self._data is not None:
            yield 0, self._data
            return
        step = max(1, chunk_bytes // max(1, 8 * len(self.names)))
        for start in range(0, self.n_rows, step):
            yield start, self._read(start, min(self.n_rows, start + step))

    def reduce(self, names: Sequence[str], fn: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
        """``fn`` applied to the columns ``names`` of each chunk (an array of shape (rows, len(names))),
        the per-row results concatenated: e.g. ``reduce(f_columns, lambda b: b.max(axis=1))``."""
        idx = self.index(names)
        parts = [np.asarray(fn(block[:, idx])) for _, block in self.chunks()]
        return np.concatenate(parts) if parts else np.empty(0)
