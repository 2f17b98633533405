"""What the ``qsdc`` commands do with a finished run: ``replay`` republishes a recording, ``replot`` rebuilds a run's
result from it (``qsdc plot``), ``health`` summarises its ``/diagnostics``, ``attack_io`` runs the attacks on the
eavesdropper's recording (``qsdc attack``), ``collect`` brings the folders of a multi-host run together."""
