"""The tie-point tool inside the epipolar dock: suggestions along the curve, the table, the adjustment.

``controller`` suggests conjugates with ``core.matching.conjugate``, keeps the
points and adjusts them with ``core.adjustment.adjust``; ``store`` writes them to
a GeoPackage table at every change (and reads and writes CSV files);
``canvas_items`` paints the points, their residual arrows and the suggestion;
``panel`` holds the table and its buttons.
"""
