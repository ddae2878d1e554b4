"""`python3 -m wristlab ARGS...`: the command line's commands (run, analyze-torques, tremor, ...),
run by the `wristlab` program installed with the package (wristlab/bin/wristlab), or, for the
package of a CMake build folder, that folder's program."""

import os
import sys


def _program():
    here = os.path.dirname(os.path.abspath(__file__))
    for candidate in (os.path.join(here, "bin", "wristlab"), os.path.join(here, "..", "..", "wristlab")):
        if os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return os.path.normpath(candidate)
    return None


def main(argv=None):
    """Runs the command line with `argv` (sys.argv[1:] by default); returns its exit code."""
    argv = sys.argv[1:] if argv is None else list(argv)
    program = _program()
    if program is None:
        print("wristlab: the command line program is not installed with this package", file=sys.stderr)
        return 2
    sys.stdout.flush()
    sys.stderr.flush()
    os.execv(program, [program, *argv])
    return 0  # not reached


if __name__ == "__main__":
    sys.exit(main())
