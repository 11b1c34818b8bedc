"""``python -m twinlift.compiled FOLDER``: the detached -O1 build of a tiered compile
(twinlift.compiled.background.main), started by the run that built the -O0 library."""

import sys
from pathlib import Path

from .background import main

if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1])))
