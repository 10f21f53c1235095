"""Input and output: the only part of ``core`` that touches files and GDAL."""
