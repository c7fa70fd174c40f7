from gdir.figures.render import main

raise SystemExit(main())
