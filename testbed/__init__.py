"""What the tests and the benchmarks need beyond the product, in the source tree only (not in the wheel).

- :mod:`.netns`: several "hosts" on this machine in Linux network namespaces, with a delay/loss relay and
  partitions (root only), for the multi-host tests and ``qsdc bench ros --plan P``;
- :mod:`.bench`: the benchmarks ``qsdc bench ...`` runs, each returning a :mod:`.results` object (its figures
  and their table).

``qsdc bench`` imports this package when it runs; the tests find it through ``pythonpath`` in
``pyproject.toml``. ``python -m testbed.netns reap`` (from the checkout) removes a killed harness's namespaces.
"""
