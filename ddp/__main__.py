import sys

from ddp.cli import main

sys.exit(main())
