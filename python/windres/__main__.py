import sys

from windres.cli import main

sys.exit(main())
