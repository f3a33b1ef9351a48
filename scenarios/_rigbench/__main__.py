"""`python -m rigbench`: the same command line as the `rigbench` script."""

from rigbench.scenarios.cli import main

if __name__ == "__main__":
    main()
