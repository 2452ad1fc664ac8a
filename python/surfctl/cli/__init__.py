"""The ``surfctl`` command: ``main`` and the ``sweep`` sub-command's arguments."""
