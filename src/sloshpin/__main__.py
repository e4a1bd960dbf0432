"""``python -m sloshpin`` is the ``sloshpin`` command."""

from .cli import main

raise SystemExit(main())
