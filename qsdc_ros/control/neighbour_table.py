"""Who hears whom this step, as a padded index table: the batched engine's view of the communication graph."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np


class NeighbourTable:
    """Connected neighbours of every connected DER as a padded index table, rebuilt when connections change.

    ``index[k, s]`` is the position of the s-th connected neighbour (in id order, as the plant
    lists them) of DER position k, or ``n`` (a padding slot whose values are zero) past its degree
    and for disconnected DERs; ``degree[k]`` counts them.

    Parameters
    ----------
    ids : list of int
        DER ids in plant order.
    neighbours : dict of int to tuple of int
        Communication neighbours of each DER, sorted by id (connected or not).
    """

    def __init__(self, ids: Sequence[int], neighbours: Mapping[int, Sequence[int]]) -> None:
        self.ids, self.n = list(ids), len(ids)
        self._position = {der: k for k, der in enumerate(self.ids)}
        self._neighbours = [[self._position[j] for j in neighbours[i]] for i in self.ids]
        self._key: bytes | None = None

    def update(self, connected: np.ndarray) -> None:
        """Rebuild the table if ``connected`` (bool per DER) differs from the last call's."""
        key = connected.tobytes()
        if key == self._key:
            return
        self._key = key
        rows = [[j for j in nbrs if connected[j]] if connected[k] else [] for k, nbrs in enumerate(self._neighbours)]
        width = max((len(r) for r in rows), default=0)
        self.index = np.full((self.n, width), self.n, dtype=np.intp)
        for k, r in enumerate(rows):
            self.index[k, :len(r)] = r
        self.degree = np.array([len(r) for r in rows], dtype=float)

    def sum(self, values: np.ndarray) -> np.ndarray:
        """Per DER, the sum of ``values`` over its connected neighbours, added in id order from 0."""
        padded = np.append(values, 0.0)
        out = np.zeros(self.n)
        for s in range(self.index.shape[1]):
            out = out + padded[self.index[:, s]]
        return out

    def sum_differences(self, values: np.ndarray) -> np.ndarray:
        """Per DER k, sum over its connected neighbours j of values[k] - values[j], added in id order from 0."""
        padded = np.append(values, 0.0)
        out = np.zeros(self.n)
        for s in range(self.index.shape[1]):
            column = self.index[:, s]
            out = out + np.where(column < self.n, values - padded[column], 0.0)
        return out
