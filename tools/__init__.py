"""Developer tools: fuzzers and fault runs. Not part of the installed package (pyproject's
packages.find does not include tools*); run them from a checkout, e.g. `python -m tools.fuzz`."""
