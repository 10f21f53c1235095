"""The interactive "Epipolar curve" tool: map tools, controller, canvas items and the dock.

``map_tool`` collects points, ``controller`` computes the curves with ``core`` and
draws them, ``canvas_items`` paints ticks and labels, ``dock`` holds the widgets.
"""
