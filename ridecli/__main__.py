"""Allow ``python -m ridecli``."""

from ridecli.cli import main

main()
