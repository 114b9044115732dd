"""Subcommands of the ``compositor`` CLI, one module each (see ``compositor.cli``)."""
