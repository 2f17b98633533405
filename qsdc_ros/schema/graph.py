"""Communication graphs of scenario files: undirected edges between DER ids."""

from __future__ import annotations

from collections.abc import Iterable

from .reader import Section, id_ranges


def parse_edges(section: Section, name: str, ids: Iterable[int]) -> tuple[tuple[int, int], ...]:
    """Read a list of ``[i, j]`` pairs of known DER ids; returns sorted, de-duplicated pairs."""
    known = set(ids)
    edges = set()
    for k, edge in enumerate(section.items(name)):
        key = f"{name}[{k}]"
        if not (isinstance(edge, list) and len(edge) == 2):
            raise section.error(key, f"an edge is a pair [i, j] of DER ids, got {edge!r}")
        i, j = edge
        for der in (i, j):
            if isinstance(der, bool) or not isinstance(der, int) or der not in known:
                raise section.error(key, f"unknown DER id {der!r}; the DERs are {id_ranges(known)}")
        if i == j:
            raise section.error(key, f"edge [{i}, {j}] joins a DER to itself")
        edges.add((min(i, j), max(i, j)))
    return tuple(sorted(edges))


def neighbours(edges: Iterable[tuple[int, int]], der_id: int) -> list[int]:
    """Sorted neighbour ids of ``der_id``."""
    return sorted({j for i, j in edges if i == der_id} | {i for i, j in edges if j == der_id})


def neighbour_lists(edges: Iterable[tuple[int, int]], ids: Iterable[int]) -> dict[int, tuple[int, ...]]:
    """Sorted neighbour ids of every node of ``ids`` (edges to other nodes ignored), in one pass over ``edges``."""
    out: dict[int, set] = {i: set() for i in ids}
    for i, j in edges:
        if i in out and j in out:
            out[i].add(j)
            out[j].add(i)
    return {i: tuple(sorted(v)) for i, v in out.items()}


def is_connected(ids: Iterable[int], edges: Iterable[tuple[int, int]]) -> bool:
    """True when the graph on ``ids`` is connected (an empty or one-node graph is)."""
    ids = list(ids)
    if len(ids) <= 1:
        return True
    adjacent = neighbour_lists(edges, ids)
    seen, frontier = {ids[0]}, [ids[0]]
    while frontier:
        node = frontier.pop()
        for nxt in adjacent[node]:
            if nxt not in seen:
                seen.add(nxt)
                frontier.append(nxt)
    return seen == set(ids)


def check_connected(section: Section, name: str, ids, edges) -> None:
    """Refuse (ScenarioError at key ``name``) a communication graph that does not reach every DER."""
    if not is_connected(ids, edges):
        missing = "" if section.has(name) else "missing key; "
        raise section.error(name, f"{missing}the communication graph is not connected; every DER must reach every "
                                  f"other")


def check_electrically_connected(section: Section, bus_ids, branches) -> None:
    """Refuse (ScenarioError at key ``lines``) a parameter file whose buses do not form one network."""
    if not is_connected(bus_ids, branches):
        missing = "" if section.has("lines") else "missing key; "
        raise section.error("lines", f"{missing}the buses do not form one connected network")


def parse_links(text: str | None, edges) -> list[tuple[int, int]] | None:
    """``"1-2,3>4"`` -> directed links [(1,2),(2,1),(3,4)]; ``"all"`` -> every directed link; None for
    an empty text (callers read that as "all" or "none", as they document). Unknown links are refused."""
    if not text:
        return None
    known = {(i, j) for i, j in edges} | {(j, i) for i, j in edges}
    if text.strip() == "all":
        return sorted(known)
    out = []
    for item in text.split(","):
        item = item.strip()
        sep = ">" if ">" in item else "-"
        try:
            i, j = (int(x) for x in item.split(sep))
        except ValueError:
            raise ValueError(f"a link is I-J (both directions) or I>J, got {item!r}") from None
        pairs = [(i, j)] if sep == ">" else [(i, j), (j, i)]
        for pair in pairs:
            if pair not in known:
                raise ValueError(f"no link {pair[0]}>{pair[1]} in the communication graph")
            out.append(pair)
    return out
