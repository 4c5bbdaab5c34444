import sys

from lvmdo.cli import main

sys.exit(main())
