<?xml version='1.0' encoding='utf-8'?>
<!DOCTYPE TS>
<TS version="2.1">
<context>
    <name>AttachRpcAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/attach_rpc.py" line="21" />
        <source>Attach RPC to raster</source>
        <translation>RPC an Raster anhängen</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/attach_rpc.py" line="24" />
        <source>Writes a VRT that wraps the raster (unchanged) and carries the RPC read from RPC_FILE in GDAL's RPC metadata domain, so that GDAL, gdalwarp -rpc, QGIS and this plugin's algorithms use it. Known RPC formats: {formats}. With a .tif output name a GeoTIFF copy with the RPC tag is written instead of a VRT.</source>
        <translation>Schreibt ein VRT, das das Raster (unverändert) umhüllt und das aus RPC_FILE gelesene RPC in der RPC-Metadatendomäne von GDAL trägt, sodass GDAL, gdalwarp -rpc, QGIS und die Algorithmen dieses Plugins es verwenden. Bekannte RPC-Formate: {formats}. Bei einem Ausgabenamen mit .tif wird statt eines VRT eine GeoTIFF-Kopie mit RPC-Tag geschrieben.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/attach_rpc.py" line="32" />
        <source>Raster</source>
        <translation>Raster</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/attach_rpc.py" line="33" />
        <source>RPC file (DIMAP XML, Maxar XML/RPB, _RPC.TXT, _rpc.txt, JSON, raster)</source>
        <translation>RPC-Datei (DIMAP-XML, Maxar-XML/RPB, _RPC.TXT, _rpc.txt, JSON, Raster)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/attach_rpc.py" line="33" />
        <source>RPC files (*.xml *.XML *.RPB *.rpb *.txt *.TXT *.json *.tif);;All files (*)</source>
        <translation>RPC-Dateien (*.xml *.XML *.RPB *.rpb *.txt *.TXT *.json *.tif);;Alle Dateien (*)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/attach_rpc.py" line="37" />
        <source>Raster with RPC</source>
        <translation>Raster mit RPC</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/attach_rpc.py" line="44" />
        <source>RPC read: {}</source>
        <translation>RPC gelesen: {}</translation>
    </message>
</context>
<context>
    <name>CheckInstallationAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/check_installation.py" line="25" />
        <source>Check installation</source>
        <translation>Installation prüfen</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/check_installation.py" line="28" />
        <source>Checks that every library the plugin uses is installed and works: numpy, scipy, GDAL (with its RPC transformer), PROJ, numba, OpenCV and laspy. Each is exercised by a small computation with a known answer. The report lists versions and results, and for missing packages the command that installs them into QGIS's Python. N_FAILED is the number of failed checks.</source>
        <translation>Prüft, ob jede vom Plugin verwendete Bibliothek installiert ist und funktioniert: numpy, scipy, GDAL (mit seinem RPC-Transformator), PROJ, numba, OpenCV und laspy. Jede wird mit einer kleinen Rechnung mit bekanntem Ergebnis getestet. Der Bericht listet Versionen und Ergebnisse auf und nennt für fehlende Pakete den Befehl, der sie in das Python von QGIS installiert. N_FAILED ist die Zahl der fehlgeschlagenen Prüfungen.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/check_installation.py" line="37" />
        <source>Installation report</source>
        <translation>Installationsbericht</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/check_installation.py" line="37" />
        <source>HTML files (*.html)</source>
        <translation>HTML-Dateien (*.html)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/check_installation.py" line="42" />
        <source>Failed checks</source>
        <translation>Fehlgeschlagene Prüfungen</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/check_installation.py" line="43" />
        <source>Checks run</source>
        <translation>Durchgeführte Prüfungen</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/check_installation.py" line="51" />
        <source>{name} failed: {detail}</source>
        <translation>{name} fehlgeschlagen: {detail}</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/check_installation.py" line="54" />
        <source>Install the missing packages with: {}</source>
        <translation>Installieren Sie die fehlenden Pakete mit: {}</translation>
    </message>
</context>
<context>
    <name>EpipolarController</name>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="247" />
        <source>The height ranges of the two RPCs do not overlap ({a} and {b}); the curves can only be computed where both are valid.</source>
        <translation>Die Höhenbereiche der beiden RPCs überschneiden sich nicht ({a} und {b}); die Kurven lassen sich nur berechnen, wo beide gelten.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="258" />
        <source>Hover over the source image on the map to see its epipolar curve in the target view; click to keep it. Shift-click in the target view for the curve back in the source image. Esc clears the curves.</source>
        <translation>Fahren Sie mit der Maus über das Quellbild in der Karte, um seine Epipolarkurve in der Zielansicht zu sehen; ein Klick behält sie. Umschalt-Klick in der Zielansicht zeigt die Kurve zurück im Quellbild. Esc löscht die Kurven.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="294" />
        <source>Kept curve {id}: {text}</source>
        <translation>Behaltene Kurve {id}: {text}</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="363" />
        <source>Epipolar curves in {name}</source>
        <translation>Epipolarkurven in {name}</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="409" />
        <source>Choose a source and a target raster layer.</source>
        <translation>Wählen Sie einen Quell- und einen Ziel-Rasterlayer.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="411" />
        <source>The source and the target are the same layer; choose two images.</source>
        <translation>Quelle und Ziel sind derselbe Layer; wählen Sie zwei Bilder.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="422" />
        <source>No curve: {detail}</source>
        <translation>Keine Kurve: {detail}</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="424" />
        <source>The point cannot be transformed into the layer's coordinate reference system.</source>
        <translation>Der Punkt lässt sich nicht in das Koordinatenbezugssystem des Layers umrechnen.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="446" />
        <source>the curve does not reach the target image's display</source>
        <translation>die Kurve erreicht die Anzeige des Zielbildes nicht</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="534" />
        <source>source pixel ({col}, {row}): curve in the target image at {n} heights, {h_min}..{h_max} m.</source>
        <translation>Quellpixel ({col}, {row}): Kurve im Zielbild in {n} Höhen, {h_min}..{h_max} m.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="536" />
        <source>target pixel ({col}, {row}): curve back in the source image at {n} heights, {h_min}..{h_max} m.</source>
        <translation>Zielpixel ({col}, {row}): Kurve zurück im Quellbild in {n} Höhen, {h_min}..{h_max} m.</translation>
    </message>
</context>
<context>
    <name>EpipolarCurvesAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="90" />
        <source>Epipolar curves</source>
        <translation>Epipolarkurven</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="60" />
        <source>Epipolar curves of pixels of a source image in a target image (any rasters with an RPC: a file, a VRT from sarstereo:sarrpc or sarstereo:attachrpc, a layer): each pixel is localised with the source RPC at the heights HEIGHT_MIN, HEIGHT_MIN + HEIGHT_STEP, ..., HEIGHT_MAX (m, ellipsoidal; default: the heights both RPCs are valid for) and projected with the target RPC. POINTS is a table or layer: with fields col and row (source pixels, GDAL convention: 0,0 is the image's top-left corner) those are used; otherwise the point geometries, in the source raster's display coordinates as QGIS shows it (EPSG:4326 for a raster shown through its RPC, pixel space x = col, y = -row for a raster without georeferencing). OUTPUT holds one line per point in the target raster's display coordinates, vertices in height order, with the straightness of the curve (RMS and maximum residual of a straight-line fit, maximum residual of a parabola fit, length, in target pixels); OUTPUT_POINTS every vertex with its height and target pixel. Points outside the source image are reported and skipped.</source>
        <translation>Epipolarkurven von Pixeln eines Quellbildes in einem Zielbild (beliebige Raster mit RPC: eine Datei, ein VRT aus sarstereo:sarrpc oder sarstereo:attachrpc, ein Layer): Jedes Pixel wird mit dem Quell-RPC in den Höhen HEIGHT_MIN, HEIGHT_MIN + HEIGHT_STEP, ..., HEIGHT_MAX lokalisiert (m, ellipsoidisch; Standard: die Höhen, für die beide RPCs gelten) und mit dem Ziel-RPC projiziert. POINTS ist eine Tabelle oder ein Layer: Mit den Feldern col und row (Quellpixel, GDAL-Konvention: 0,0 ist die linke obere Bildecke) werden diese verwendet, sonst die Punktgeometrien in den Anzeigekoordinaten des Quellrasters, wie QGIS es zeigt (EPSG:4326 für ein über sein RPC angezeigtes Raster, Pixelraum x = col, y = -row für ein Raster ohne Georeferenzierung). OUTPUT enthält je Punkt eine Linie in den Anzeigekoordinaten des Zielrasters, die Stützpunkte nach Höhe geordnet, mit der Geradheit der Kurve (RMS und größtes Residuum einer Geradenanpassung, größtes Residuum einer Parabelanpassung, Länge, in Zielpixeln); OUTPUT_POINTS jeden Stützpunkt mit seiner Höhe und seinem Zielpixel. Punkte außerhalb des Quellbildes werden gemeldet und übersprungen.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="76" />
        <source>Source image (with RPC)</source>
        <translation>Quellbild (mit RPC)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="77" />
        <source>Target image (with RPC)</source>
        <translation>Zielbild (mit RPC)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="78" />
        <source>Source points (fields col, row; or point geometries)</source>
        <translation>Quellpunkte (Felder col, row; oder Punktgeometrien)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="81" />
        <source>Lowest height (m, ellipsoidal; empty: from the RPCs)</source>
        <translation>Niedrigste Höhe (m, ellipsoidisch; leer: aus den RPCs)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="84" />
        <source>Highest height (m, ellipsoidal; empty: from the RPCs)</source>
        <translation>Größte Höhe (m, ellipsoidisch; leer: aus den RPCs)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="87" />
        <source>Height step (m)</source>
        <translation>Höhenschritt (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="92" />
        <source>Epipolar curve vertices</source>
        <translation>Stützpunkte der Epipolarkurven</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="95" />
        <source>Straightness and conjugacy report</source>
        <translation>Bericht zu Geradheit und Konjugiertheit</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="95" />
        <source>HTML files (*.html)</source>
        <translation>HTML-Dateien (*.html)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="98" />
        <source>Number of curves</source>
        <translation>Anzahl der Kurven</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="99" />
        <source>Points skipped</source>
        <translation>Übersprungene Punkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="116" />
        <source>Point {id}: col/row are not numbers.</source>
        <translation>Punkt {id}: col/row sind keine Zahlen.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="121" />
        <source>Point {id} has neither col/row fields nor a point geometry.</source>
        <translation>Punkt {id} hat weder col/row-Felder noch eine Punktgeometrie.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="131" />
        <source>The points table is empty.</source>
        <translation>Die Punkttabelle ist leer.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="132" />
        <source>fields col/row</source>
        <translation>Feldern col/row</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="132" />
        <source>point geometries ({})</source>
        <translation>Punktgeometrien ({})</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="134" />
        <source>{n} source point(s) read from {how}.</source>
        <translation>{n} Quellpunkt(e) gelesen aus {how}.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="141" />
        <source>Give both the source and the target image.</source>
        <translation>Geben Sie das Quell- und das Zielbild an.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="154" />
        <source>The RPCs have no height in common (source {a:.0f}..{b:.0f} m, target {c:.0f}..{d:.0f} m): they cannot belong to one scene.</source>
        <translation>Die RPCs haben keine gemeinsame Höhe (Quelle {a:.0f}..{b:.0f} m, Ziel {c:.0f}..{d:.0f} m): Sie können nicht zu einer Szene gehören.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="187" />
        <source>Point {id} skipped: {why}.</source>
        <translation>Punkt {id} übersprungen: {why}.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="205" />
        <source>Heights {lo:g}..{hi:g} m every {st:g} m; the target is {how}.</source>
        <translation>Höhen {lo:g}..{hi:g} m alle {st:g} m; das Ziel ist {how}.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="212" />
        <source>No point has a curve, so there is nothing to report.</source>
        <translation>Kein Punkt hat eine Kurve, es gibt also nichts zu berichten.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="213" />
        <source>Epipolar curves: straightness and conjugacy</source>
        <translation>Epipolarkurven: Geradheit und Konjugiertheit</translation>
    </message>
</context>
<context>
    <name>EpipolarDock</name>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="193" />
        <source>Epipolar curves</source>
        <translation>Epipolarkurven</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="96" />
        <source>The image shown on the main map: hover over it to see curves</source>
        <translation>Das Bild in der Hauptkarte: Fahren Sie darüber, um Kurven zu sehen</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="99" />
        <source>The image shown in the view below, where the curves are drawn</source>
        <translation>Das Bild in der Ansicht unten, in der die Kurven gezeichnet werden</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="100" />
        <source>Source image (main map)</source>
        <translation>Quellbild (Hauptkarte)</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="101" />
        <source>Target image (view below)</source>
        <translation>Zielbild (Ansicht unten)</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="104" />
        <source>Lowest height of the curves, m above the WGS84 ellipsoid</source>
        <translation>Niedrigste Höhe der Kurven, m über dem WGS84-Ellipsoid</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="105" />
        <source>Highest height of the curves, m above the WGS84 ellipsoid</source>
        <translation>Größte Höhe der Kurven, m über dem WGS84-Ellipsoid</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="106" />
        <source>Height step between the curves' vertices, m</source>
        <translation>Höhenschritt zwischen den Stützpunkten der Kurven, m</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="111" />
        <source>min</source>
        <translation>von</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="111" />
        <source>max</source>
        <translation>bis</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="111" />
        <source>step</source>
        <translation>Schritt</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="115" />
        <source>RPC range</source>
        <translation>RPC-Bereich</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="116" />
        <source>Use the heights both RPCs are valid for</source>
        <translation>Die Höhen verwenden, für die beide RPCs gelten</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="118" />
        <source>Heights (m, ellipsoidal)</source>
        <translation>Höhen (m, ellipsoidisch)</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="126" />
        <source>Target image. Drag to pan, wheel to zoom, Shift-click for the curve back in the source image.</source>
        <translation>Zielbild. Ziehen verschiebt, das Mausrad zoomt, Umschalt-Klick zeigt die Kurve zurück im Quellbild.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="131" />
        <source>Display copies in pixel space</source>
        <translation>Anzeigekopien im Pixelraum</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="132" />
        <source>Write pixel-space copies (VRT) of both images, load them and use them: both images in their raw geometry, side by side</source>
        <translation>Pixelraum-Kopien (VRT) beider Bilder schreiben, laden und verwenden: beide Bilder in ihrer Rohgeometrie nebeneinander</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="134" />
        <source>Save curves to layer</source>
        <translation>Kurven als Layer speichern</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="135" />
        <source>Add the kept curves as a line layer, with their straightness</source>
        <translation>Die behaltenen Kurven als Linienlayer mit ihrer Geradheit hinzufügen</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="136" />
        <source>Clear</source>
        <translation>Löschen</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="137" />
        <source>Remove every curve (Esc on a canvas does the same)</source>
        <translation>Alle Kurven entfernen (Esc in einer Kartenansicht tut dasselbe)</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="265" />
        <source>There are no kept curves to save: click on the source image to keep one.</source>
        <translation>Es gibt keine behaltenen Kurven zu speichern: Klicken Sie auf das Quellbild, um eine zu behalten.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="271" />
        <source>Saved {n} curves to {names}.</source>
        <translation>{n} Kurven in {names} gespeichert.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="280" />
        <source>Choose a source and a target raster layer first.</source>
        <translation>Wählen Sie zuerst einen Quell- und einen Ziel-Rasterlayer.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="309" />
        <source>{name} (pixel space)</source>
        <translation>{name} (Pixelraum)</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="311" />
        <source>QGIS cannot open the display copy {path}.</source>
        <translation>QGIS kann die Anzeigekopie {path} nicht öffnen.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="316" />
        <source>Display copies (pixel space)</source>
        <translation>Anzeigekopien (Pixelraum)</translation>
    </message>
</context>
<context>
    <name>EpipolarMapTool</name>
    <message>
        <location filename="../plugin/epipolar/map_tool.py" line="48" />
        <source>Epipolar curve</source>
        <translation>Epipolarkurve</translation>
    </message>
</context>
<context>
    <name>FitRpcGcpAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="37" />
        <source>RPC from ground control points</source>
        <translation>RPC aus Passpunkten</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="40" />
        <source>Fits an RPC to ground control points (the terrain-dependent approach, as OTB's GenerateRPCSensorModel): GCPS is a table or layer with the fields lon, lat (degrees WGS84), h (m, ellipsoidal), col, row (pixels, GDAL convention: 0,0 is the top-left corner of the image). A 3rd-order RPC needs at least 39 points, 2nd order 19, 1st order 7; with few points choose a lower order. The coefficients are estimated by least squares with Tikhonov regularisation (weight by generalised cross-validation, the L-curve, or none). With CHECK_POINTS (same fields) the result numbers are computed on those independent points; otherwise on the GCPs. The report gives RMS, STD and maximum of row and column residuals in pixels.</source>
        <translation>Passt ein RPC an Passpunkte an (der geländeabhängige Ansatz, wie GenerateRPCSensorModel von OTB): GCPS ist eine Tabelle oder ein Layer mit den Feldern lon, lat (Grad WGS84), h (m, ellipsoidisch), col, row (Pixel, GDAL-Konvention: 0,0 ist die linke obere Bildecke). Ein RPC 3. Ordnung braucht mindestens 39 Punkte, 2. Ordnung 19, 1. Ordnung 7; bei wenigen Punkten wählen Sie eine niedrigere Ordnung. Die Koeffizienten werden nach kleinsten Quadraten mit Tikhonov-Regularisierung geschätzt (Gewicht durch verallgemeinerte Kreuzvalidierung, die L-Kurve oder keines). Mit CHECK_POINTS (gleiche Felder) werden die Ergebniszahlen an diesen unabhängigen Punkten berechnet, sonst an den Passpunkten. Der Bericht nennt RMS, Standardabweichung und Maximum der Zeilen- und Spaltenresiduen in Pixeln.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="52" />
        <source>Ground control points (fields lon, lat, h, col, row)</source>
        <translation>Passpunkte (Felder lon, lat, h, col, row)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="55" />
        <source>Independent check points (same fields, optional)</source>
        <translation>Unabhängige Kontrollpunkte (gleiche Felder, optional)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="58" />
        <source>RPC order</source>
        <translation>Ordnung des RPC</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="58" />
        <source>1st order (7 points or more)</source>
        <translation>1. Ordnung (ab 7 Punkten)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="58" />
        <source>2nd order (19 points or more)</source>
        <translation>2. Ordnung (ab 19 Punkten)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="58" />
        <source>3rd order (39 points or more)</source>
        <translation>3. Ordnung (ab 39 Punkten)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="63" />
        <source>Regularisation weight</source>
        <translation>Regularisierungsgewicht</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="63" />
        <source>generalised cross-validation</source>
        <translation>verallgemeinerte Kreuzvalidierung</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="63" />
        <source>L-curve</source>
        <translation>L-Kurve</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="63" />
        <source>none</source>
        <translation>keines</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="67" />
        <source>RPC file (GDAL _RPC.TXT)</source>
        <translation>RPC-Datei (GDAL _RPC.TXT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="67" />
        <source>RPC text (*.txt *.TXT)</source>
        <translation>RPC-Text (*.txt *.TXT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="69" />
        <source>Fit report</source>
        <translation>Bericht der Anpassung</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="69" />
        <source>HTML files (*.html)</source>
        <translation>HTML-Dateien (*.html)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="86" />
        <source>GCP table</source>
        <translation>Passpunkttabelle</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="91" />
        <source>check point table</source>
        <translation>Kontrollpunkttabelle</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="102" />
        <source>RPC fit to control points</source>
        <translation>RPC-Anpassung an Passpunkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="73" />
        <source>Check points (or GCPs): RMS of row residuals (px)</source>
        <translation>Kontrollpunkte (oder Passpunkte): RMS der Zeilenresiduen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="74" />
        <source>Check points (or GCPs): RMS of column residuals (px)</source>
        <translation>Kontrollpunkte (oder Passpunkte): RMS der Spaltenresiduen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="75" />
        <source>Check points (or GCPs): largest residual (px)</source>
        <translation>Kontrollpunkte (oder Passpunkte): größtes Residuum (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="76" />
        <source>GCPs: RMS of row residuals (px)</source>
        <translation>Passpunkte: RMS der Zeilenresiduen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="77" />
        <source>GCPs: RMS of column residuals (px)</source>
        <translation>Passpunkte: RMS der Spaltenresiduen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="78" />
        <source>GCPs: largest residual (px)</source>
        <translation>Passpunkte: größtes Residuum (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="79" />
        <source>Number of GCPs</source>
        <translation>Anzahl der Passpunkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="80" />
        <source>Number of check points</source>
        <translation>Anzahl der Kontrollpunkte</translation>
    </message>
</context>
<context>
    <name>SarOpticalStereoPlugin</name>
    <message>
        <location filename="../plugin/main.py" line="57" />
        <source>Missing Python packages: {names}. The algorithms that need them are disabled. Install them into QGIS's Python with: {command}</source>
        <translation>Fehlende Python-Pakete: {names}. Die Algorithmen, die sie benötigen, sind deaktiviert. Installieren Sie sie in das Python von QGIS mit: {command}</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="71" />
        <source>SAR-Optical Stereo</source>
        <translation>SAR-Optik-Stereo</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="74" />
        <source>Processing algorithms</source>
        <translation>Processing-Algorithmen</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="74" />
        <source>Show the SAR-Optical Stereo algorithms in the Processing toolbox</source>
        <translation>Die Algorithmen von SAR-Optik-Stereo in der Processing-Werkzeugkiste anzeigen</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="78" />
        <source>Check installation…</source>
        <translation>Installation prüfen…</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="78" />
        <source>Check that numpy, GDAL, PROJ, numba, OpenCV and laspy work in QGIS's Python</source>
        <translation>Prüfen, ob numpy, GDAL, PROJ, numba, OpenCV und laspy im Python von QGIS funktionieren</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="88" />
        <source>Help</source>
        <translation>Hilfe</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="88" />
        <source>Open the user guide</source>
        <translation>Das Benutzerhandbuch öffnen</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="82" />
        <source>Epipolar curves</source>
        <translation>Epipolarkurven</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="82" />
        <source>Show the epipolar curve of the point under the mouse in the other image</source>
        <translation>Die Epipolarkurve des Punktes unter der Maus im anderen Bild zeigen</translation>
    </message>
</context>
<context>
    <name>SarRpcAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="52" />
        <source>SAR RPC from product metadata</source>
        <translation>SAR-RPC aus Produktmetadaten</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="55" />
        <source>Builds the rigorous range-Doppler model of a SAR image from its product metadata (orbit state vectors, azimuth times, range sampling) and fits a terrain-independent 3rd-order RPC to it: a grid of virtual control points (GRID_SIZE x GRID_SIZE image points at HEIGHT_LAYERS heights over the height range) is localised through the rigorous model, and the 78 RPC coefficients are estimated by least squares with Tikhonov regularisation (weight chosen by generalised cross-validation). The RPC is checked on a separate grid offset by half a cell, never used in the fit; the report gives RMS, STD and maximum of the row and column residuals in pixels and metres. Supported metadata: Sentinel-1 SAFE (folder, manifest.safe or annotation XML; stripmap SLC and GRD), TerraSAR-X/TanDEM-X/PAZ level-1b XML, and the plugin's generic SAR JSON (written by the scene simulator). Heights are ellipsoidal metres: give HEIGHT_MIN and HEIGHT_MAX, or a DEM whose heights (plus DEM_MARGIN) set the range. WINDOW (col_off,row_off,width,height in pixels) fits part of the scene only; the RPC keeps the full image's pixel coordinates. With SAR_RASTER, OUTPUT_RASTER is a VRT of the image carrying the RPC, which GDAL, gdalwarp -rpc and QGIS use directly.</source>
        <translation>Erstellt aus den Produktmetadaten eines SAR-Bildes (Orbit-Zustandsvektoren, Azimutzeiten, Entfernungsabtastung) das strenge Range-Doppler-Modell und passt ihm ein geländeunabhängiges RPC 3. Ordnung an: Ein Gitter virtueller Passpunkte (GRID_SIZE x GRID_SIZE Bildpunkte in HEIGHT_LAYERS Höhen über den Höhenbereich) wird mit dem strengen Modell lokalisiert, und die 78 RPC-Koeffizienten werden nach kleinsten Quadraten mit Tikhonov-Regularisierung geschätzt (Gewicht durch verallgemeinerte Kreuzvalidierung). Geprüft wird das RPC an einem eigenen, um eine halbe Zelle versetzten Gitter, das nie in die Anpassung eingeht; der Bericht nennt RMS, Standardabweichung und Maximum der Zeilen- und Spaltenresiduen in Pixeln und Metern. Unterstützte Metadaten: Sentinel-1 SAFE (Ordner, manifest.safe oder Annotations-XML; Stripmap-SLC und GRD), TerraSAR-X/TanDEM-X/PAZ Level-1b-XML und das generische SAR-JSON des Plugins (vom Szenensimulator geschrieben). Höhen sind ellipsoidische Meter: Geben Sie HEIGHT_MIN und HEIGHT_MAX an oder ein DGM, dessen Höhen (plus DEM_MARGIN) den Bereich festlegen. WINDOW (col_off,row_off,width,height in Pixeln) passt nur einen Teil der Szene an; das RPC behält die Pixelkoordinaten des ganzen Bildes. Mit SAR_RASTER ist OUTPUT_RASTER ein VRT des Bildes mit dem RPC, das GDAL, gdalwarp -rpc und QGIS direkt verwenden.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="73" />
        <source>SAR product metadata (SAFE folder or manifest.safe, annotation XML, TerraSAR-X XML, generic JSON)</source>
        <translation>SAR-Produktmetadaten (SAFE-Ordner oder manifest.safe, Annotations-XML, TerraSAR-X-XML, generisches JSON)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="73" />
        <source>SAR metadata (manifest.safe *.xml *.XML *.json);;All files (*)</source>
        <translation>SAR-Metadaten (manifest.safe *.xml *.XML *.json);;Alle Dateien (*)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="78" />
        <source>Polarisation (Sentinel-1, e.g. VV)</source>
        <translation>Polarisation (Sentinel-1, z. B. VV)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="82" />
        <source>SAR image (optional, for the output VRT)</source>
        <translation>SAR-Bild (optional, für das Ausgabe-VRT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="84" />
        <source>Lowest height (m, ellipsoidal)</source>
        <translation>Niedrigste Höhe (m, ellipsoidisch)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="87" />
        <source>Highest height (m, ellipsoidal)</source>
        <translation>Größte Höhe (m, ellipsoidisch)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="90" />
        <source>DEM setting the height range (optional)</source>
        <translation>DGM, das den Höhenbereich festlegt (optional)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="92" />
        <source>Vertical datum of the DEM</source>
        <translation>Höhenbezug des DGM</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="92" />
        <source>ellipsoid (WGS84)</source>
        <translation>Ellipsoid (WGS84)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="92" />
        <source>EGM96 geoid (SRTM)</source>
        <translation>Geoid EGM96 (SRTM)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="92" />
        <source>EGM2008 geoid (Copernicus DEM)</source>
        <translation>Geoid EGM2008 (Copernicus-DGM)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="96" />
        <source>Margin around the DEM's heights (m)</source>
        <translation>Zuschlag zu den Höhen des DGM (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="99" />
        <source>Image window col_off,row_off,width,height (px; empty: whole image)</source>
        <translation>Bildausschnitt col_off,row_off,width,height (px; leer: ganzes Bild)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="102" />
        <source>Fit grid size (points per image axis)</source>
        <translation>Größe des Anpassungsgitters (Punkte je Bildachse)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="107" />
        <source>Height layers of the fit grid</source>
        <translation>Höhenschichten des Anpassungsgitters</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="112" />
        <source>RPC file (GDAL _RPC.TXT)</source>
        <translation>RPC-Datei (GDAL _RPC.TXT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="112" />
        <source>RPC text (*.txt *.TXT)</source>
        <translation>RPC-Text (*.txt *.TXT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="114" />
        <source>SAR image with the RPC (VRT)</source>
        <translation>SAR-Bild mit RPC (VRT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="116" />
        <source>Fit report</source>
        <translation>Bericht der Anpassung</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="116" />
        <source>HTML files (*.html)</source>
        <translation>HTML-Dateien (*.html)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="137" />
        <source>Give the SAR product metadata (SAR_METADATA).</source>
        <translation>Geben Sie die SAR-Produktmetadaten an (SAR_METADATA).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="140" />
        <source>Rigorous model: {}</source>
        <translation>Strenges Modell: {}</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="147" />
        <source>The SAR image is {w} x {h} pixels but the metadata describes {mw} x {mh}: they do not belong together.</source>
        <translation>Das SAR-Bild hat {w} x {h} Pixel, die Metadaten beschreiben aber {mw} x {mh}: Sie gehören nicht zusammen.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="154" />
        <source>heights given as HEIGHT_MIN/HEIGHT_MAX (ellipsoidal)</source>
        <translation>Höhen aus HEIGHT_MIN/HEIGHT_MAX (ellipsoidisch)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="160" />
        <source>from the DEM {dem} ({datum}, converted to ellipsoidal) ± {m:g} m; the DEM covers {pct:.0f} % of the footprint</source>
        <translation>aus dem DGM {dem} ({datum}, in ellipsoidische Höhen umgerechnet) ± {m:g} m; das DGM deckt {pct:.0f} % der Bildfläche ab</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="164" />
        <source>The DEM covers only {:.0f} % of the image footprint.</source>
        <translation>Das DGM deckt nur {:.0f} % der Bildfläche ab.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="167" />
        <source>Give the height range: HEIGHT_MIN and HEIGHT_MAX (m, ellipsoidal), or a DEM.</source>
        <translation>Geben Sie den Höhenbereich an: HEIGHT_MIN und HEIGHT_MAX (m, ellipsoidisch) oder ein DGM.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="172" />
        <source>Height range {lo:.1f} .. {hi:.1f} m ({note})</source>
        <translation>Höhenbereich {lo:.1f} .. {hi:.1f} m ({note})</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="192" />
        <source>OUTPUT_RASTER needs SAR_RASTER; no raster was written.</source>
        <translation>OUTPUT_RASTER braucht SAR_RASTER; es wurde kein Raster geschrieben.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="198" />
        <source>SAR RPC fit</source>
        <translation>SAR-RPC-Anpassung</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="209" />
        <source>Check grid: RMS row {r:.3g} px, RMS column {c:.3g} px, max {m:.3g} px</source>
        <translation>Kontrollgitter: RMS Zeile {r:.3g} px, RMS Spalte {c:.3g} px, Maximum {m:.3g} px</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="120" />
        <source>Check grid: RMS of row residuals (px)</source>
        <translation>Kontrollgitter: RMS der Zeilenresiduen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="121" />
        <source>Check grid: RMS of column residuals (px)</source>
        <translation>Kontrollgitter: RMS der Spaltenresiduen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="122" />
        <source>Check grid: largest residual (px)</source>
        <translation>Kontrollgitter: größtes Residuum (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="123" />
        <source>Fit grid: RMS of row residuals (px)</source>
        <translation>Anpassungsgitter: RMS der Zeilenresiduen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="124" />
        <source>Fit grid: RMS of column residuals (px)</source>
        <translation>Anpassungsgitter: RMS der Spaltenresiduen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="125" />
        <source>Fit grid: largest residual (px)</source>
        <translation>Anpassungsgitter: größtes Residuum (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="126" />
        <source>Check grid: RMS of row residuals (m)</source>
        <translation>Kontrollgitter: RMS der Zeilenresiduen (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="127" />
        <source>Check grid: RMS of column residuals (m)</source>
        <translation>Kontrollgitter: RMS der Spaltenresiduen (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="128" />
        <source>Lowest height fitted (m)</source>
        <translation>Niedrigste angepasste Höhe (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="129" />
        <source>Highest height fitted (m)</source>
        <translation>Größte angepasste Höhe (m)</translation>
    </message>
</context>
<context>
    <name>SarStereoAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="78" />
        <source>This algorithm needs the Python package(s) {names}, which QGIS's Python does not have. Install them with: {command} and restart QGIS.</source>
        <translation>Dieser Algorithmus benötigt die Python-Pakete {names}, die im Python von QGIS fehlen. Installieren Sie sie mit: {command} und starten Sie QGIS neu.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="93" />
        <source>Cancelled: no output was written.</source>
        <translation>Abgebrochen: Es wurde keine Ausgabe geschrieben.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="30" />
        <source>Sensor models</source>
        <translation>Sensormodelle</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="31" />
        <source>Simulation</source>
        <translation>Simulation</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="32" />
        <source>Stereo geometry</source>
        <translation>Stereogeometrie</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="33" />
        <source>Utilities</source>
        <translation>Werkzeuge</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="102" />
        <source>Unexpected error ({kind}: {message}). This is a bug; please report it with the algorithm's log.</source>
        <translation>Unerwarteter Fehler ({kind}: {message}). Das ist ein Programmfehler; bitte melden Sie ihn mit dem Protokoll des Algorithmus.</translation>
    </message>
</context>
<context>
    <name>SarStereoParameters</name>
    <message>
        <location filename="../processing_provider/algorithms/params.py" line="11" />
        <source>The {what} could not be read.</source>
        <translation>Die Eingabe „{what}“ konnte nicht gelesen werden.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/params.py" line="12" />
        <source>The {what} lacks the field(s) {missing}; it has {have}. Name the columns {need}.</source>
        <translation>In „{what}“ fehlen die Felder {missing}; vorhanden sind {have}. Benennen Sie die Spalten {need}.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/params.py" line="14" />
        <source>Row {row} of the {what}: {field} = {value!r} is not a number.</source>
        <translation>Zeile {row} von „{what}“: {field} = {value!r} ist keine Zahl.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/params.py" line="15" />
        <source>The {what} is empty.</source>
        <translation>„{what}“ ist leer.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/params.py" line="16" />
        <source>Row {row} of the {what} has no value in field {field}.</source>
        <translation>Zeile {row} von „{what}“ hat keinen Wert im Feld {field}.</translation>
    </message>
</context>
<context>
    <name>SarStereoProvider</name>
    <message>
        <location filename="../processing_provider/provider.py" line="35" />
        <source>SAR-Optical Stereo</source>
        <translation>SAR-Optik-Stereo</translation>
    </message>
    <message>
        <location filename="../processing_provider/provider.py" line="38" />
        <source>SAR-Optical Stereo {version}</source>
        <translation>SAR-Optik-Stereo {version}</translation>
    </message>
    <message>
        <location filename="../processing_provider/provider.py" line="55" />
        <source>Could not load the model {path}</source>
        <translation>Das Modell {path} konnte nicht geladen werden</translation>
    </message>
</context>
<context>
    <name>SimulateSceneAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="64" />
        <source>Simulate SAR-optical scene</source>
        <translation>SAR-Optik-Szene simulieren</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="67" />
        <source>Renders a SAR image and an optical image of one digital surface model through rigorous sensor models, with every truth known: a city DSM (terrain, streets, flat and gable-roofed buildings of 5-60 m, trees; deterministic for SEED) or your own DSM (a projected raster in metres); a SAR image in slant-range geometry from a ~514 km sun-synchronous orbit (pass, look side, incidence angle and pixel spacing as chosen; layover, foreshortening, shadow, double bounce, speckle with SAR_LOOKS looks) with its metadata in the plugin's generic SAR JSON; an optical pushbroom image (off-nadir angle, azimuth of the satellite seen from the scene, GSD as chosen; hidden surfaces removed, sun shading and cast shadows) with a vendor-like RPC fitted to the rigorous camera, into which a bias of BIAS_COL_PX, BIAS_ROW_PX pixels is injected (optical_true.vrt carries the unbiased RPC). Truth outputs: the DSM, tie points on roof corners (TIE_POINT_NOISE_PX noise on the optical coordinates, N_BLUNDERS gross errors flagged only in truth.json), a LiDAR-like LAS cloud (~6 points per m²), an SRTM-like 30 m DEM (EGM96 heights), and a geometry report: intersection angle, parallax per metre of height, expected height precision, fraction of the scene both sensors see. The 'small' preset (about 200 x 250 pixels) runs in seconds; 'default' (about 1000 x 1500 pixels) in well under a minute. Planning a real acquisition? Set the angles of the offered images and read the report.</source>
        <translation>Rendert ein SAR-Bild und ein optisches Bild desselben digitalen Oberflächenmodells mit strengen Sensormodellen, bei voll bekannter Wahrheit: ein Stadt-DOM (Gelände, Straßen, Gebäude mit Flach- und Satteldächern von 5-60 m, Bäume; deterministisch für SEED) oder Ihr eigenes DOM (ein projiziertes Raster in Metern); ein SAR-Bild in Schrägentfernungsgeometrie aus einem sonnensynchronen Orbit in ~514 km Höhe (Überflugrichtung, Blickseite, Einfallswinkel und Pixelabstand wählbar; Layover, Verkürzung, Schatten, Doppelreflexion, Speckle mit SAR_LOOKS Looks) mit seinen Metadaten im generischen SAR-JSON des Plugins; ein optisches Pushbroom-Bild (Off-Nadir-Winkel, Azimut des Satelliten von der Szene aus, GSD wählbar; verdeckte Flächen entfernt, Sonnenschattierung und Schlagschatten) mit einem herstellerähnlichen, an die strenge Kamera angepassten RPC, in das ein Bias von BIAS_COL_PX, BIAS_ROW_PX Pixeln eingebracht wird (optical_true.vrt trägt das unverfälschte RPC). Wahrheitsausgaben: das DOM, Verknüpfungspunkte an Dachecken (TIE_POINT_NOISE_PX Rauschen auf den optischen Koordinaten, N_BLUNDERS grobe Fehler, nur in truth.json gekennzeichnet), eine LiDAR-ähnliche LAS-Punktwolke (~6 Punkte je m²), ein SRTM-ähnliches 30-m-DGM (EGM96-Höhen) und ein Geometriebericht: Schnittwinkel, Parallaxe je Höhenmeter, zu erwartende Höhengenauigkeit, Anteil der Szene, den beide Sensoren sehen. Die Voreinstellung ‚small‘ (etwa 200 x 250 Pixel) läuft in Sekunden, ‚default‘ (etwa 1000 x 1500 Pixel) in deutlich unter einer Minute. Sie planen eine echte Aufnahme? Stellen Sie die Winkel der angebotenen Bilder ein und lesen Sie den Bericht.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="87" />
        <source>Scene size</source>
        <translation>Szenengröße</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="87" />
        <source>default (1000 m x 1500 m)</source>
        <translation>Standard (1000 m x 1500 m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="87" />
        <source>small (200 m x 200 m)</source>
        <translation>klein (200 m x 200 m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="90" />
        <source>Random seed</source>
        <translation>Startwert des Zufallsgenerators</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="92" />
        <source>Your own DSM instead (projected CRS, metres; optional)</source>
        <translation>Stattdessen eigenes DOM (projiziertes KBS, Meter; optional)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="94" />
        <source>SAR orbit pass</source>
        <translation>SAR-Überflugrichtung</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="94" />
        <source>descending</source>
        <translation>absteigend</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="94" />
        <source>ascending</source>
        <translation>aufsteigend</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="97" />
        <source>SAR look side</source>
        <translation>SAR-Blickseite</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="97" />
        <source>right</source>
        <translation>rechts</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="97" />
        <source>left</source>
        <translation>links</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="99" />
        <source>SAR incidence angle at the scene centre (degrees)</source>
        <translation>SAR-Einfallswinkel in der Szenenmitte (Grad)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="102" />
        <source>SAR pixel spacing, slant range and azimuth (m)</source>
        <translation>SAR-Pixelabstand, Schrägentfernung und Azimut (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="105" />
        <source>SAR equivalent number of looks (0: no speckle)</source>
        <translation>Äquivalente Anzahl der SAR-Looks (0: kein Speckle)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="108" />
        <source>Despeckle the SAR image (non-local means)</source>
        <translation>SAR-Bild entspeckeln (Non-Local-Means)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="112" />
        <source>Optical off-nadir angle (degrees)</source>
        <translation>Optischer Off-Nadir-Winkel (Grad)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="115" />
        <source>Azimuth of the optical satellite seen from the scene (degrees from north)</source>
        <translation>Azimut des optischen Satelliten von der Szene aus (Grad ab Nord)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="119" />
        <source>Optical ground sample distance (m)</source>
        <translation>Optische Bodenauflösung (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="122" />
        <source>Bias injected into the optical RPC, columns (px)</source>
        <translation>Bias im optischen RPC, Spalten (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="125" />
        <source>Bias injected into the optical RPC, rows (px)</source>
        <translation>Bias im optischen RPC, Zeilen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="128" />
        <source>Tie point noise, standard deviation (optical px)</source>
        <translation>Rauschen der Verknüpfungspunkte, Standardabweichung (optische px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="131" />
        <source>Tie point blunders</source>
        <translation>Grobe Fehler unter den Verknüpfungspunkten</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="134" />
        <source>Output folder</source>
        <translation>Ausgabeordner</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="136" />
        <source>SAR image (amplitude, slant range geometry)</source>
        <translation>SAR-Bild (Amplitude, Schrägentfernungsgeometrie)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="137" />
        <source>SAR metadata (generic JSON)</source>
        <translation>SAR-Metadaten (generisches JSON)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="138" />
        <source>Optical image with the delivered (biased) RPC</source>
        <translation>Optisches Bild mit dem gelieferten (verfälschten) RPC</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="139" />
        <source>Optical image with the true RPC (VRT)</source>
        <translation>Optisches Bild mit dem wahren RPC (VRT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="140" />
        <source>Truth DSM</source>
        <translation>Wahres DOM</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="140" />
        <source>SRTM-like DEM (EGM96 heights)</source>
        <translation>SRTM-ähnliches DGM (EGM96-Höhen)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="141" />
        <source>LiDAR-like reference cloud (LAS)</source>
        <translation>LiDAR-ähnliche Referenzpunktwolke (LAS)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="142" />
        <source>Tie points (CSV)</source>
        <translation>Verknüpfungspunkte (CSV)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="142" />
        <source>Truth (JSON)</source>
        <translation>Wahrheit (JSON)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="143" />
        <source>Geometry report (HTML)</source>
        <translation>Geometriebericht (HTML)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="151" />
        <source>Intersection angle of the lines of sight (degrees)</source>
        <translation>Schnittwinkel der Sichtstrahlen (Grad)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="152" />
        <source>SAR parallax (px per m of height)</source>
        <translation>SAR-Parallaxe (px je Höhenmeter)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="153" />
        <source>Optical parallax (px per m of height)</source>
        <translation>Optische Parallaxe (px je Höhenmeter)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="154" />
        <source>Optical px per m along a SAR pixel's epipolar curve</source>
        <translation>Optische px je Meter entlang der Epipolarkurve eines SAR-Pixels</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="155" />
        <source>Height precision for 0.5 px matching error (m)</source>
        <translation>Höhengenauigkeit bei 0,5 px Zuordnungsfehler (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="156" />
        <source>Fraction of the scene both sensors see</source>
        <translation>Anteil der Szene, den beide Sensoren sehen</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="157" />
        <source>Number of tie points</source>
        <translation>Anzahl der Verknüpfungspunkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="186" />
        <source>SAR {sw} x {sh} px, optical {ow} x {oh} px; intersection angle {ang:.1f} deg; parallax {sp:.3f} SAR px/m, {op:.3f} optical px/m; height precision {hp:.2f} m for 0.5 px; both sensors see {jv:.0f} % of the scene; {n} tie points; {t:.1f} s</source>
        <translation>SAR {sw} x {sh} px, optisch {ow} x {oh} px; Schnittwinkel {ang:.1f} Grad; Parallaxe {sp:.3f} SAR-px/m, {op:.3f} optische px/m; Höhengenauigkeit {hp:.2f} m bei 0,5 px; beide Sensoren sehen {jv:.0f} % der Szene; {n} Verknüpfungspunkte; {t:.1f} s</translation>
    </message>
</context>
</TS>