"""ctest entry point: run the pytest suite in the given directory, or skip
(exit 77) with a message where pytest is not installed for this interpreter."""
import sys

sys.dont_write_bytecode = True  # nothing written into the source tree

try:
    import pytest
except ImportError:
    print("SKIP: pytest is not installed for %s (Debian: python3-pytest)" % sys.executable)
    sys.exit(77)

sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", sys.argv[1]]))
