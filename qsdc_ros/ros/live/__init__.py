"""Watching a run in Foxglove: the live view a recorder serves over the Foxglove WebSocket protocol, and the
Foxglove layout that shows a run, live or recorded."""
