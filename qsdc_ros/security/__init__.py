"""The defences of the links: per-link keys and keystores, check pairs, the sequential test (CUSUM), the two-copy
estimation bound, and BB84 (messages, Cascade, Toeplitz hashing, state machines, the in-process driver, a DER's
exchanges for a transport). No ROS."""
