"""``python -m gdir.claims``: render ``paper_tables/claims.md``."""

from gdir.claims.render import main

raise SystemExit(main())
