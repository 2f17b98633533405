"""The nodes of a run plan and the processes that host them.

Each node module holds one node class and its ``main()``, the console script
``qsdc_<role>``: ``der_node``, ``plant_node``, ``recorder_node``,
``eavesdropper_node``, ``forger_node``; ``process`` hosts every node of a plan's
process (``qsdc_process``). Around them: ``plan_node`` (the base: endpoints and
readiness from the plan), ``der_keys`` (a DER's BB84 exchanges),
``diagnostics`` (``/diagnostics``), ``command`` (the command lines, read before
rclpy starts), ``hosting`` (one context and executor for a process's nodes, the
stop order), ``runtime`` (context, executor, signals, spin) and ``stdout_lines``
(what a process tells its launcher).
"""
