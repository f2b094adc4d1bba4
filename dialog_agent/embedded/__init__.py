"""Files shipped inside the package: the embedded default models."""
