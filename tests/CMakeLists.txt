# CTest: plugin loading and smoke runs (physics tests are pytest, in tests/*.py)
