from narrowbackfill.cli import main

raise SystemExit(main())
