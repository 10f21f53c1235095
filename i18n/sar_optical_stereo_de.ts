<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1">
<context>
    <name>AttachRpcAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/attach_rpc.py" line="25"/>
        <source>Attach RPC to raster</source>
        <translation>RPC an Raster anhängen</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/attach_rpc.py" line="37"/>
        <source>Raster</source>
        <translation>Raster</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/attach_rpc.py" line="38"/>
        <source>RPC file (DIMAP XML, Maxar XML/RPB, _RPC.TXT, _rpc.txt, JSON, raster)</source>
        <translation>RPC-Datei (DIMAP-XML, Maxar-XML/RPB, _RPC.TXT, _rpc.txt, JSON, Raster)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/attach_rpc.py" line="38"/>
        <source>RPC files (*.xml *.XML *.RPB *.rpb *.txt *.TXT *.json *.tif);;All files (*)</source>
        <translation>RPC-Dateien (*.xml *.XML *.RPB *.rpb *.txt *.TXT *.json *.tif);;Alle Dateien (*)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/attach_rpc.py" line="42"/>
        <source>Raster with RPC</source>
        <translation>Raster mit RPC</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/attach_rpc.py" line="50"/>
        <source>RPC read: {}</source>
        <translation>RPC gelesen: {}</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/attach_rpc.py" line="28"/>
        <source>Writes a VRT that wraps the Raster (RASTER, unchanged) and carries the RPC read from the RPC file (RPC_FILE) in GDAL&apos;s RPC metadata domain, so that GDAL, gdalwarp -rpc, QGIS and this plugin&apos;s algorithms use it. Known RPC formats: {formats}. With a .tif name for Raster with RPC (OUTPUT_RASTER) a GeoTIFF copy with the RPC tag is written instead of a VRT. GCPs of the raster are left out of the output, so that GDAL and QGIS use the RPC.</source>
        <translation>Schreibt ein VRT, das das Raster (RASTER, unverändert) umschließt und den aus der RPC-Datei (RPC_FILE) gelesenen RPC in GDALs RPC-Metadatenbereich trägt, sodass GDAL, gdalwarp -rpc, QGIS und die Algorithmen dieses Plugins ihn verwenden. Bekannte RPC-Formate: {formats}. Mit einem .tif-Namen für Raster mit RPC (OUTPUT_RASTER) wird statt eines VRT eine GeoTIFF-Kopie mit RPC-Tag geschrieben. GCPs des Rasters werden nicht übernommen, damit GDAL und QGIS den RPC verwenden.</translation>
    </message>
</context>
<context>
    <name>BlockAdjustmentAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="79"/>
        <source>Block adjustment (RPC bias correction)</source>
        <translation>Blockausgleichung (RPC-Bias-Korrektur)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="119"/>
        <source>Reference image (with RPC; stays fixed)</source>
        <translation>Referenzbild (mit RPC; bleibt unverändert)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="121"/>
        <source>Target image (with the RPC to correct)</source>
        <translation>Zielbild (mit dem zu korrigierenden RPC)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="123"/>
        <source>Tie points (fields ref_col, ref_row, tgt_col, tgt_row; id, enabled, h)</source>
        <translation>Verknüpfungspunkte (Felder ref_col, ref_row, tgt_col, tgt_row; id, enabled, h)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="126"/>
        <source>Height of points without h or DEM (m, ellipsoidal)</source>
        <translation>Höhe der Punkte ohne h oder DGM (m, ellipsoidisch)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="129"/>
        <source>DEM for points without h</source>
        <translation>DGM für Punkte ohne h</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="131"/>
        <source>Vertical datum of the DEM</source>
        <translation>Höhenbezug des DGM</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="132"/>
        <source>Correction model</source>
        <translation>Korrekturmodell</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="133"/>
        <source>Outlier threshold, at least (px)</source>
        <translation>Ausreißerschwelle, mindestens (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="136"/>
        <source>Outlier sigmas (threshold = this x a robust sigma)</source>
        <translation>Ausreißer-Sigmas (Schwelle = dieser Wert x ein robustes Sigma)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="144"/>
        <source>Check points (same fields, h required)</source>
        <translation>Kontrollpunkte (dieselben Felder, h erforderlich)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="147"/>
        <source>Target image with the corrected RPC (VRT)</source>
        <translation>Zielbild mit korrigiertem RPC (VRT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="149"/>
        <source>Corrected RPC (GDAL _RPC.TXT)</source>
        <translation>Korrigierter RPC (GDAL _RPC.TXT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="149"/>
        <source>RPC text (*.txt *.TXT)</source>
        <translation>RPC-Text (*.txt *.TXT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="152"/>
        <source>Tie point residuals</source>
        <translation>Residuen der Verknüpfungspunkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="155"/>
        <source>Block adjustment report</source>
        <translation>Bericht der Blockausgleichung</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="155"/>
        <source>HTML files (*.html)</source>
        <translation>HTML-Dateien (*.html)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="159"/>
        <source>Bias of the target RPC at the image centre, columns (px)</source>
        <translation>Bias des Ziel-RPC in der Bildmitte, Spalten (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="160"/>
        <source>Bias of the target RPC at the image centre, rows (px)</source>
        <translation>Bias des Ziel-RPC in der Bildmitte, Zeilen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="165"/>
        <source>RMS of the residuals of the used tie points (px)</source>
        <translation>RMS der Residuen der verwendeten Verknüpfungspunkte (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="166"/>
        <source>A-posteriori sigma (px)</source>
        <translation>A-posteriori-Sigma (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="167"/>
        <source>Tie points used</source>
        <translation>Verwendete Verknüpfungspunkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="168"/>
        <source>Tie points rejected</source>
        <translation>Verworfene Verknüpfungspunkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="169"/>
        <source>Check points: RMSE in the reference before (px)</source>
        <translation>Kontrollpunkte: RMSE im Referenzbild vorher (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="170"/>
        <source>Check points: RMSE in the reference after (px)</source>
        <translation>Kontrollpunkte: RMSE im Referenzbild nachher (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="171"/>
        <source>Refitted RPC: largest check-grid residual (px; 0 for a shift)</source>
        <translation>Neu angepasster RPC: größtes Residuum des Kontrollgitters (px; 0 beim Modell shift)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="180"/>
        <source>Give both the reference and the target image.</source>
        <translation>Geben Sie das Referenz- und das Zielbild an.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="183"/>
        <source>tie point table</source>
        <translation>Verknüpfungspunkttabelle</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="186"/>
        <source>check point table</source>
        <translation>Kontrollpunkttabelle</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="220"/>
        <source>Block adjustment</source>
        <translation>Blockausgleichung</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="220"/>
        <source>reference ({})</source>
        <translation>Referenz ({})</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="220"/>
        <source>target ({})</source>
        <translation>Ziel ({})</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="241"/>
        <source>{model}: bias of the target RPC {c:+.3f}, {r:+.3f} px (columns, rows) at the image centre; {used} tie points used, {rej} rejected ({ids}); RMS {rms:.3f} px, sigma0 {s0:.3f} px.</source>
        <translation>{model}: Bias des Ziel-RPC {c:+.3f}, {r:+.3f} px (Spalten, Zeilen) in der Bildmitte; {used} Verknüpfungspunkte verwendet, {rej} verworfen ({ids}); RMS {rms:.3f} px, Sigma0 {s0:.3f} px.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="241"/>
        <source>none</source>
        <translation>keine</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="254"/>
        <source>Check points in the reference image: RMSE {b:.3f} px before, {a:.3f} px after.</source>
        <translation>Kontrollpunkte im Referenzbild: RMSE {b:.3f} px vorher, {a:.3f} px nachher.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="161"/>
        <source>Bias across the epipolar curves at the points&apos; centre (px; from the tie points alone)</source>
        <translation>Versatz quer zu den Epipolarkurven im Schwerpunkt der Punkte (px; allein aus den Verknüpfungspunkten)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="163"/>
        <source>Bias along the epipolar curves at the points&apos; centre (px; rests on the heights)</source>
        <translation>Versatz entlang der Epipolarkurven im Schwerpunkt der Punkte (px; beruht auf den Höhen)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="248"/>
        <source>At the points&apos; centre: {a:+.3f} px across the epipolar curves (what the tie points alone determine), {b:+.3f} px along them ({m:+.2f} m of height: this part rests on the points&apos; heights, {r:.2f} px per metre).</source>
        <translation>Im Schwerpunkt der Punkte: {a:+.3f} px quer zu den Epipolarkurven (was die Verknüpfungspunkte allein bestimmen), {b:+.3f} px entlang ({m:+.2f} m Höhe: dieser Anteil beruht auf den Höhen der Punkte, {r:.2f} px je Meter).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="82"/>
        <source>Corrects the RPC of a Target image (TARGET_RASTER, usually the optical image) to a Reference image (REFERENCE_RASTER, usually the SAR image with the RPC of sarstereo:sarrpc, whose geolocation is the accurate one and stays fixed) with Tie points (TIE_POINTS): a table or layer with the fields ref_col, ref_row, tgt_col, tgt_row (pixels, GDAL convention: 0,0 is the top-left corner) and optionally id, enabled (yes/no) and h (m, ellipsoidal); the simulator&apos;s tiepoints.csv loads as it is. Each tie point is localised in the reference at its height (its own h, else the DEM under it, else the constant Height, HEIGHT; Vertical datum of the DEM, DEM_DATUM: auto, ellipsoid, egm96 or egm2008) and projected with the target RPC; the difference to the target pixel is modelled by the Correction model (MODEL): shift (2 coefficients), shift_drift (a shift and a drift with the image row, 4) or affine (6) (Grodecki &amp; Dial; the paper&apos;s equation BA), estimated by iterative least squares. Tie points whose residual exceeds Outlier sigmas (OUTLIER_SIGMAS, default 3) times a robust sigma, but at least the Outlier threshold (OUTLIER_THRESHOLD_PX, px), are rejected one at a time and the adjustment repeated until the set is stable. Heights matter: along the epipolar curve a bias and a height error look alike (on the sample scene 1 m of height is 1.84 optical px), so give each point its height (e.g. from LiDAR), or use ground-level points with a DEM.

Outputs: Target image with the corrected RPC (OUTPUT_RASTER, a VRT), the corrected RPC (OUTPUT_RPC, GDAL _RPC.TXT; a shift is folded exactly into the offsets, a drift or affine correction refitted to &lt;= 0.001 px), Tie point residuals (OUTPUT_RESIDUALS, a table with each point&apos;s residuals and a rejected flag) and an HTML report with the paper&apos;s two tables and a residual picture. With Check points (CHECK_POINTS, same fields, h required) the residuals of those independent points in the reference image are reported before and after (the paper&apos;s verification with LiDAR heights). Results: the target RPC&apos;s bias at the image centre (BIAS_COL_PX, BIAS_ROW_PX: its projection minus the true position, px), the RMS of the residuals (RMS_PX), the a-posteriori sigma, the points used and rejected; the bias at the points&apos; centre split across the epipolar curves (BIAS_ACROSS_PX: what tie points alone determine) and along them (BIAS_ALONG_PX: it rests on the heights; the report gives it in metres of height).

Heights as unknowns (advanced): give the accuracy of the tie points&apos; own h (TIE_POINT_H_SIGMA), of the DEM (DEM_SIGMA) and of the constant height (HEIGHT_SIGMA), in m, and each point&apos;s height is estimated with the bias, tied to its starting height with that accuracy against 1 px in the images (Grodecki &amp; Dial with ground points); a source left empty stays fixed. The bias along the curves then follows the accurate heights: on the sample scene 5 points with LiDAR heights (0.3 m) and 35 with DEM heights (20 m) give the injected bias to 0.02 px, where holding the DEM heights fixed is 22 px off. Rejection uses standardised residuals (the leverage of each point taken out).</source>
        <translation>Korrigiert den RPC eines Zielbildes (TARGET_RASTER, meist das optische Bild) auf ein Referenzbild (REFERENCE_RASTER, meist das SAR-Bild mit dem RPC aus sarstereo:sarrpc, dessen Geolokalisierung die genaue ist und unverändert bleibt) mithilfe von Verknüpfungspunkten (TIE_POINTS): eine Tabelle oder ein Layer mit den Feldern ref_col, ref_row, tgt_col, tgt_row (Pixel, GDAL-Konvention: 0,0 ist die linke obere Ecke) und optional id, enabled (yes/no) und h (m, ellipsoidisch); die tiepoints.csv des Simulators lässt sich unverändert laden. Jeder Verknüpfungspunkt wird im Referenzbild in seiner Höhe lokalisiert (sein eigenes h, sonst das DGM unter ihm, sonst die konstante Höhe, HEIGHT; Höhenbezug des DGM, DEM_DATUM: auto, ellipsoid, egm96 oder egm2008) und mit dem Ziel-RPC projiziert; die Abweichung zum Zielpixel beschreibt das Korrekturmodell (MODEL): shift (2 Koeffizienten), shift_drift (eine Verschiebung und eine Drift mit der Bildzeile, 4) oder affine (6) (Grodecki &amp; Dial; Gleichung BA des Artikels), iterativ nach kleinsten Quadraten geschätzt. Verknüpfungspunkte, deren Residuum größer ist als Ausreißer-Sigmas (OUTLIER_SIGMAS, Vorgabe 3) mal ein robustes Sigma, mindestens aber als die Ausreißerschwelle (OUTLIER_THRESHOLD_PX, px), werden einer nach dem anderen verworfen, und die Ausgleichung wird wiederholt, bis die Punktmenge stabil ist. Die Höhen sind wichtig: Entlang der Epipolarkurve sind ein Bias und ein Höhenfehler nicht zu unterscheiden (in der Beispielszene entspricht 1 m Höhe 1,84 optischen px); geben Sie daher jedem Punkt seine Höhe (etwa aus LiDAR) oder verwenden Sie Punkte am Boden mit einem DGM.

Ausgaben: Zielbild mit korrigiertem RPC (OUTPUT_RASTER, ein VRT), der korrigierte RPC (OUTPUT_RPC, GDAL _RPC.TXT; eine Verschiebung wird exakt in die Offsets eingerechnet, eine Drift- oder affine Korrektur auf &lt;= 0,001 px neu angepasst), Residuen der Verknüpfungspunkte (OUTPUT_RESIDUALS, eine Tabelle mit den Residuen jedes Punktes und einem Feld rejected, das verworfene Punkte kennzeichnet) und ein HTML-Bericht mit den beiden Tabellen des Artikels und einer Residuendarstellung. Mit Kontrollpunkten (CHECK_POINTS, dieselben Felder, h erforderlich) werden die Residuen dieser unabhängigen Punkte im Referenzbild vor und nach der Ausgleichung angegeben (die Überprüfung des Artikels mit LiDAR-Höhen). Ergebnisse: der Bias des Ziel-RPC in der Bildmitte (BIAS_COL_PX, BIAS_ROW_PX: seine Projektion minus die wahre Position, px), der RMS der Residuen (RMS_PX), das A-posteriori-Sigma, die verwendeten und die verworfenen Punkte; der Versatz im Schwerpunkt der Punkte, zerlegt quer zu den Epipolarkurven (BIAS_ACROSS_PX: was Verknüpfungspunkte allein bestimmen) und entlang (BIAS_ALONG_PX: beruht auf den Höhen; der Bericht gibt ihn in Metern Höhe an).

Höhen als Unbekannte (erweitert): geben Sie die Genauigkeit der eigenen h der Verknüpfungspunkte (TIE_POINT_H_SIGMA), des DGM (DEM_SIGMA) und der konstanten Höhe (HEIGHT_SIGMA) in m an, und die Höhe jedes Punkts wird mit dem Versatz geschätzt, an ihre Ausgangshöhe gebunden mit dieser Genauigkeit gegenüber 1 px in den Bildern (Grodecki &amp; Dial mit Bodenpunkten); eine leer gelassene Quelle bleibt fest. Der Versatz entlang der Kurven folgt dann den genauen Höhen: in der Beispielszene geben 5 Punkte mit LiDAR-Höhen (0,3 m) und 35 mit DGM-Höhen (20 m) den eingebrachten Versatz auf 0,02 px genau, wo feste DGM-Höhen 22 px daneben liegen. Verworfen wird nach standardisierten Residuen (die Hebelwirkung jedes Punkts herausgerechnet).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="139"/>
        <source>Accuracy of the tie points&apos; own h (m; empty: fixed)</source>
        <translation>Genauigkeit der eigenen h der Verknüpfungspunkte (m; leer: fest)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="139"/>
        <source>Accuracy of the DEM heights (m; empty: fixed)</source>
        <translation>Genauigkeit der DGM-Höhen (m; leer: fest)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="139"/>
        <source>Accuracy of the constant height (m; empty: fixed)</source>
        <translation>Genauigkeit der konstanten Höhe (m; leer: fest)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/block_adjustment.py" line="266"/>
        <source>A height accuracy of {v} m: give a positive number of metres, or leave it empty to hold those heights fixed.</source>
        <translation>Eine Höhengenauigkeit von {v} m: geben Sie eine positive Zahl von Metern an, oder lassen Sie das Feld leer, um diese Höhen festzuhalten.</translation>
    </message>
</context>
<context>
    <name>CheckInstallationAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/check_installation.py" line="27"/>
        <source>Check installation</source>
        <translation>Installation prüfen</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/check_installation.py" line="30"/>
        <source>Checks that every library the plugin uses is installed and works: numpy, scipy, GDAL (with its RPC transformer), PROJ, numba, OpenCV and laspy. Each is exercised by a small computation with a known answer. The report lists versions and results, and for missing packages the command that installs them into QGIS&apos;s Python. N_FAILED is the number of failed checks.</source>
        <translation>Prüft, ob jede vom Plugin verwendete Bibliothek installiert ist und funktioniert: numpy, scipy, GDAL (mit seinem RPC-Transformator), PROJ, numba, OpenCV und laspy. Jede wird mit einer kleinen Rechnung mit bekanntem Ergebnis getestet. Der Bericht listet Versionen und Ergebnisse auf und nennt für fehlende Pakete den Befehl, der sie in das Python von QGIS installiert. N_FAILED ist die Zahl der fehlgeschlagenen Prüfungen.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/check_installation.py" line="39"/>
        <source>Installation report</source>
        <translation>Installationsbericht</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/check_installation.py" line="39"/>
        <source>HTML files (*.html)</source>
        <translation>HTML-Dateien (*.html)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/check_installation.py" line="44"/>
        <source>Failed checks</source>
        <translation>Fehlgeschlagene Prüfungen</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/check_installation.py" line="45"/>
        <source>Checks run</source>
        <translation>Durchgeführte Prüfungen</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/check_installation.py" line="55"/>
        <source>{name} failed: {detail}</source>
        <translation>{name} fehlgeschlagen: {detail}</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/check_installation.py" line="58"/>
        <source>Install the missing packages with: {}</source>
        <translation>Installieren Sie die fehlenden Pakete mit: {}</translation>
    </message>
</context>
<context>
    <name>DemOutlierFilterAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="42"/>
        <source>DEM outlier filter (point cloud)</source>
        <translation>DGM-Ausreißerfilter (Punktwolke)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="112"/>
        <source>Point cloud</source>
        <translation>Punktwolke</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="70"/>
        <source>DEM (e.g. SRTM)</source>
        <translation>DGM (z. B. SRTM)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="70"/>
        <source>The DEM the points are compared with (heights in m).</source>
        <translation>Das DGM, mit dem die Punkte verglichen werden (Höhen in m).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="72"/>
        <source>Vertical datum of the DEM</source>
        <translation>Höhenbezug des DGM</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="72"/>
        <source>auto: as the DEM declares (EGM96 where it declares none); ellipsoid, egm96 or egm2008: the DEM&apos;s heights are of that datum.</source>
        <translation>auto: wie im DGM angegeben (EGM96, wenn es keinen angibt); ellipsoid, egm96 oder egm2008: Die Höhen des DGM beziehen sich auf diesen Höhenbezug.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="80"/>
        <source>Threshold (m)</source>
        <translation>Schwelle (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="80"/>
        <source>Points whose height differs from the DEM by more than this (m) are removed (the paper: 5 m from SRTM).</source>
        <translation>Punkte, deren Höhe um mehr als diesen Wert (m) vom DGM abweicht, werden entfernt (im Artikel: 5 m gegenüber SRTM).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="85"/>
        <source>CRS of a cloud that has none</source>
        <translation>KBS einer Punktwolke ohne KBS</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="85"/>
        <source>The CRS of a cloud whose file declares none (CSV, XYZ, PLY).</source>
        <translation>Das KBS einer Punktwolke, deren Datei keines angibt (CSV, XYZ, PLY).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="88"/>
        <source>Cleaned point cloud</source>
        <translation>Bereinigte Punktwolke</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="88"/>
        <source>LAS files (*.las);;LAZ files (*.laz);;PLY files (*.ply);;CSV files (*.csv);;XYZ files (*.xyz *.txt);;GeoPackage (*.gpkg)</source>
        <translation>LAS-Dateien (*.las);;LAZ-Dateien (*.laz);;PLY-Dateien (*.ply);;CSV-Dateien (*.csv);;XYZ-Dateien (*.xyz *.txt);;GeoPackage (*.gpkg)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="88"/>
        <source>The points within the threshold, with their attributes, in the input&apos;s CRS; the format from the extension.</source>
        <translation>Die Punkte innerhalb der Schwelle mit ihren Attributen im KBS der Eingabe; das Format ergibt sich aus der Dateiendung.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="94"/>
        <source>Points read</source>
        <translation>Gelesene Punkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="95"/>
        <source>Points removed</source>
        <translation>Entfernte Punkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="103"/>
        <source>Give the point cloud.</source>
        <translation>Geben Sie die Punktwolke an.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="106"/>
        <source>OUTPUT {path}: give a file ending in {extensions}.</source>
        <translation>OUTPUT {path}: Geben Sie eine Datei mit einer dieser Endungen an: {extensions}.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="110"/>
        <source>Give the DEM.</source>
        <translation>Geben Sie das DGM an.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="45"/>
        <source>Removes the points of a Point cloud (POINT_CLOUD: LAS/LAZ, PLY, CSV or XYZ/TXT with x, y, z columns, or a GeoPackage point layer) whose height differs from a DEM (DEM, e.g. SRTM; its Vertical datum DEM_DATUM: auto, ellipsoid, egm96 or egm2008) by more than the Threshold (THRESHOLD, m, default 5 as in the paper). The cloud&apos;s Vertical datum (CLOUD_VERTICAL_DATUM: auto, ellipsoid, egm96 or egm2008; auto: what the file&apos;s CRS declares, compound or 3-D, else ellipsoidal heights as sarstereo:sgmpointcloud writes them; a datum chosen overrides the file&apos;s, logged) and the DEM&apos;s are both converted to ellipsoidal heights through PROJ&apos;s geoid grids, the DEM bilinear at each point. Points where the DEM has no height (outside it, no-data) are kept and counted in the log. A cloud without a CRS (CSV, XYZ, PLY) takes the CRS given (CRS).

Output: the cleaned cloud (OUTPUT) in the input&apos;s CRS and heights with its attributes, in the format of its extension: .las (default; LAS 1.4, the input&apos;s coordinate scales where it is a LAS), .laz, .ply, .csv, .xyz, .txt or .gpkg. Results: N_IN (points read), N_REMOVED (points removed).</source>
        <translation>Entfernt die Punkte einer Punktwolke (POINT_CLOUD: LAS/LAZ, PLY, CSV oder XYZ/TXT mit Spalten x, y, z oder ein GeoPackage-Punktlayer), deren Höhe um mehr als die Schwelle (THRESHOLD, m, Vorgabe 5 wie im Artikel) von einem DGM abweicht (DEM, z. B. SRTM; sein Höhenbezug DEM_DATUM: auto, ellipsoid, egm96 oder egm2008). Die Höhen der Punktwolke (ihr Höhenbezug CLOUD_VERTICAL_DATUM: auto, ellipsoid, egm96 oder egm2008; auto: was das KBS der Datei angibt, zusammengesetzt oder 3-D, sonst ellipsoidische Höhen, wie sarstereo:sgmpointcloud sie schreibt; ein gewählter Höhenbezug ersetzt den der Datei und wird protokolliert) und die des DGM werden beide über die Geoidgitter von PROJ in ellipsoidische Höhen umgerechnet, die des DGM bilinear an jedem Punkt. Punkte, an denen das DGM keine Höhe hat (außerhalb, NoData), bleiben erhalten und werden im Protokoll gezählt. Eine Punktwolke ohne KBS (CSV, XYZ, PLY) erhält das angegebene KBS (CRS).

Ausgabe: die bereinigte Punktwolke (OUTPUT) in KBS und Höhen der Eingabe mit ihren Attributen, im Format ihrer Dateiendung: .las (Vorgabe; LAS 1.4, bei einer LAS-Eingabe mit deren Koordinatenskalen), .laz, .ply, .csv, .xyz, .txt oder .gpkg. Ergebnisse: N_IN (gelesene Punkte), N_REMOVED (entfernte Punkte).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="66"/>
        <source>The cloud to clean: LAS/LAZ, PLY, CSV or XYZ (x, y, z; m) or a GeoPackage point layer; its heights&apos; datum: CLOUD_VERTICAL_DATUM.</source>
        <translation>Die zu bereinigende Punktwolke: LAS/LAZ, PLY, CSV oder XYZ (x, y, z; m) oder ein GeoPackage-Punktlayer; der Höhenbezug ihrer Höhen: CLOUD_VERTICAL_DATUM.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="76"/>
        <source>Vertical datum of the point cloud</source>
        <translation>Höhenbezug der Punktwolke</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/dem_outlier_filter.py" line="76"/>
        <source>auto: as the file&apos;s CRS declares (compound or 3-D), else ellipsoidal heights; ellipsoid, egm96 or egm2008: the cloud&apos;s heights are of that datum.</source>
        <translation>auto: wie im KBS der Datei angegeben (zusammengesetzt oder 3-D), sonst ellipsoidische Höhen; ellipsoid, egm96 oder egm2008: Die Höhen der Punktwolke beziehen sich auf diesen Höhenbezug.</translation>
    </message>
</context>
<context>
    <name>DespeckleAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="56"/>
        <source>Despeckle SAR image</source>
        <translation>SAR-Bild entspeckeln</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="59"/>
        <source>Filters the speckle of a SAR amplitude image (INPUT: linear amplitude, e.g. the VRT of sarstereo:sarrpc, a GRD measurement or the modulus of an SLC; not dB, not complex pixels) and writes the filtered amplitude as a float32 GeoTIFF (OUTPUT) of the same size and geometry: its RPC (in the GeoTIFF&apos;s .tif.aux.xml sidecar, exact to the last digit: keep the two files together), GCPs or geotransform and metadata, so that every algorithm takes it like the input.

Band (BAND, default 1). Filter (METHOD): refined_lee (default; Lee 1981: the window is split into 3 x 3 sub-windows, their gradients give the edge direction and the filter averages only in the half-window on the centre&apos;s side, so edges and lines stay sharp), lee (Lee 1980: the local-statistics MMSE filter in the square window; smooths more, blurs edges) or nlmeans (non-local means on the log amplitude, needs OpenCV). Window (WINDOW, px, odd, &gt;= 3, default 7): the side of the Lee filters&apos; window; for nlmeans the patch size (the search window is 3 times as large). Equivalent number of looks (LOOKS, default 1): of the input intensity (1 for single-look data, about 4.4 for Sentinel-1 IW GRD); it sets the speckle level the Lee filters remove (coefficient of variation 1 / sqrt(LOOKS)) and the log-mean correction of nlmeans. Strength (STRENGTH, nlmeans only, default 1): the filter&apos;s strength in units of the speckle level of LOOKS looks; larger smooths more.

Results: the equivalent number of looks (ENL = mean^2 / variance of the intensity) before and after (ENL_BEFORE, ENL_AFTER) on the most homogeneous {block} x {block} px block of the input (the one of the lowest coefficient of variation); NaN where no block is fully valid. No-data pixels are left out of the filters and stay no-data.</source>
        <translation>Filtert den Speckle eines SAR-Amplitudenbildes (INPUT: lineare Amplitude, z. B. das VRT aus sarstereo:sarrpc, eine GRD-Messung oder der Betrag eines SLC; keine dB-Werte, keine komplexen Pixel) und schreibt die gefilterte Amplitude als float32-GeoTIFF (OUTPUT) mit derselben Größe und Geometrie: ihrem RPC (in der Begleitdatei .tif.aux.xml des GeoTIFF, bis auf die letzte Stelle genau: Halten Sie beide Dateien zusammen), GCPs oder Geotransformation und Metadaten, sodass jeder Algorithmus sie wie die Eingabe verwendet.

Bandnummer (BAND, Vorgabe 1). Filterverfahren (METHOD): refined_lee (Vorgabe; Lee 1981: Das Fenster wird in 3 x 3 Teilfenster zerlegt, deren Gradienten die Kantenrichtung liefern, und der Filter mittelt nur im Halbfenster auf der Seite des Zentrums, sodass Kanten und Linien scharf bleiben), lee (Lee 1980: der MMSE-Filter mit lokaler Statistik im quadratischen Fenster; glättet stärker, verwischt Kanten) oder nlmeans (Non-Local-Means auf der logarithmierten Amplitude, benötigt OpenCV). Fenster (WINDOW, px, ungerade, &gt;= 3, Vorgabe 7): die Seitenlänge des Fensters der Lee-Filter; bei nlmeans die Patchgröße (das Suchfenster ist dreimal so groß). Äquivalente Anzahl der Looks (LOOKS, Vorgabe 1): die der Eingangsintensität (1 für Single-Look-Daten, etwa 4,4 für Sentinel-1 IW GRD); sie legt das Speckle-Niveau fest, das die Lee-Filter entfernen (Variationskoeffizient 1 / sqrt(LOOKS)), sowie die Korrektur des logarithmischen Mittels bei nlmeans. Stärke (STRENGTH, nur nlmeans, Vorgabe 1): die Filterstärke in Einheiten des Speckle-Niveaus von LOOKS Looks; größere Werte glätten stärker.

Ergebnisse: die äquivalente Anzahl der Looks (ENL = Mittelwert^2 / Varianz der Intensität) vorher und nachher (ENL_BEFORE, ENL_AFTER) auf dem homogensten Block von {block} x {block} px der Eingabe (dem mit dem kleinsten Variationskoeffizienten); NaN, wenn kein Block vollständig gültig ist. NoData-Pixel gehen nicht in die Filter ein und bleiben NoData.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="87"/>
        <source>SAR amplitude image (linear amplitude)</source>
        <translation>SAR-Amplitudenbild (lineare Amplitude)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="87"/>
        <source>The SAR image to filter: linear amplitude (not dB, not complex), in its own geometry.</source>
        <translation>Das zu filternde SAR-Bild: lineare Amplitude (keine dB-Werte, nicht komplex), in seiner eigenen Geometrie.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="92"/>
        <source>Band number</source>
        <translation>Bandnummer</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="92"/>
        <source>The band of the image to filter (1 = the first).</source>
        <translation>Das zu filternde Band des Bildes (1 = das erste).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="96"/>
        <source>Filter (refined_lee, lee, nlmeans)</source>
        <translation>Filterverfahren (refined_lee, lee, nlmeans)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="96"/>
        <source>refined_lee: edge-aligned Lee (keeps edges); lee: Lee&apos;s square-window MMSE filter; nlmeans: non-local means on the log amplitude (OpenCV).</source>
        <translation>refined_lee: kantenorientierter Lee-Filter (erhält Kanten); lee: MMSE-Filter nach Lee mit quadratischem Fenster; nlmeans: Non-Local-Means auf der logarithmierten Amplitude (OpenCV).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="100"/>
        <source>Window (px, odd)</source>
        <translation>Fenster (px, ungerade)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="100"/>
        <source>Side of the square filter window in pixels, odd and at least 3 (7: Lee&apos;s refined filter); for nlmeans the patch size.</source>
        <translation>Seitenlänge des quadratischen Filterfensters in Pixeln, ungerade und mindestens 3 (7: verfeinerter Lee-Filter); bei nlmeans die Patchgröße.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="105"/>
        <source>Equivalent number of looks of the input</source>
        <translation>Äquivalente Anzahl der Looks der Eingabe</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="105"/>
        <source>Equivalent number of looks of the input intensity (dimensionless, &gt; 0): 1 for single-look data; sets the speckle level the filter removes.</source>
        <translation>Äquivalente Anzahl der Looks der Eingangsintensität (dimensionslos, &gt; 0): 1 für Single-Look-Daten; legt das Speckle-Niveau fest, das der Filter entfernt.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="110"/>
        <source>Strength (nlmeans; 1 = the speckle level)</source>
        <translation>Stärke (nlmeans; 1 = das Speckle-Niveau)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="110"/>
        <source>nlmeans only: the filter strength in units of the speckle level of the given looks (dimensionless, &gt; 0); larger smooths more.</source>
        <translation>Nur nlmeans: die Filterstärke in Einheiten des Speckle-Niveaus der angegebenen Looks (dimensionslos, &gt; 0); größere Werte glätten stärker.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="115"/>
        <source>Despeckled amplitude (GeoTIFF)</source>
        <translation>Entspeckelte Amplitude (GeoTIFF)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="115"/>
        <source>The filtered amplitude, float32 GeoTIFF with the input&apos;s size, RPC (in the .tif.aux.xml sidecar), GCPs or geotransform.</source>
        <translation>Die gefilterte Amplitude, float32-GeoTIFF mit Größe, RPC (in der Begleitdatei .tif.aux.xml), GCPs oder Geotransformation der Eingabe.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="118"/>
        <source>ENL of the input on its most homogeneous block</source>
        <translation>ENL der Eingabe auf ihrem homogensten Block</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="120"/>
        <source>ENL of the output on the same block</source>
        <translation>ENL der Ausgabe auf demselben Block</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="136"/>
        <source>No fully valid {block} x {block} px block: ENL not measured.</source>
        <translation>Kein vollständig gültiger Block von {block} x {block} px: ENL nicht gemessen.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="140"/>
        <source>{method}, window {window} px, {looks:g} look(s): ENL {before:.2f} -&gt; {after:.2f} on the block of columns {c0}..{c1}, rows {r0}..{r1}.</source>
        <translation>{method}, Fenster {window} px, {looks:g} Look(s): ENL {before:.2f} -&gt; {after:.2f} auf dem Block der Spalten {c0}..{c1}, Zeilen {r0}..{r1}.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="146"/>
        <source>The input has no RPC; the output keeps its {}.</source>
        <translation>Die Eingabe hat keinen RPC; die Ausgabe behält ihre {}.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="146"/>
        <source>GCPs</source>
        <translation>Passpunkte (GCPs)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="146"/>
        <source>geotransform</source>
        <translation>Geotransformation</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/despeckle.py" line="146"/>
        <source>pixel geometry</source>
        <translation>Pixelgeometrie</translation>
    </message>
</context>
<context>
    <name>EpipolarController</name>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="397"/>
        <source>Hover over the source image on the map to see its epipolar curve in the target view; click to keep it. Shift-click in the target view for the curve back in the source image. Esc clears the curves.</source>
        <translation>Fahren Sie mit der Maus über das Quellbild in der Karte, um seine Epipolarkurve in der Zielansicht zu sehen; ein Klick behält sie. Umschalt-Klick in der Zielansicht zeigt die Kurve zurück im Quellbild. Esc löscht die Kurven.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="524"/>
        <source>Kept curve {id}: {text}</source>
        <translation>Behaltene Kurve {id}: {text}</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="616"/>
        <source>Epipolar curves in {name}</source>
        <translation>Epipolarkurven in {name}</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="702"/>
        <source>Choose a source and a target raster layer.</source>
        <translation>Wählen Sie einen Quell- und einen Ziel-Rasterlayer.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="704"/>
        <source>The source and the target are the same layer; choose two images.</source>
        <translation>Quelle und Ziel sind derselbe Layer; wählen Sie zwei Bilder.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="716"/>
        <source>No curve: {detail}</source>
        <translation>Keine Kurve: {detail}</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="718"/>
        <source>The point cannot be transformed into the layer&apos;s coordinate reference system.</source>
        <translation>Der Punkt lässt sich nicht in das Koordinatenbezugssystem des Layers umrechnen.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="742"/>
        <source>the curve does not reach the target image&apos;s display</source>
        <translation>die Kurve erreicht die Anzeige des Zielbildes nicht</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="843"/>
        <source>source pixel ({col}, {row}): curve in the target image at {n} heights, {h_min}..{h_max} m.</source>
        <translation>Quellpixel ({col}, {row}): Kurve im Zielbild in {n} Höhen, {h_min}..{h_max} m.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="845"/>
        <source>target pixel ({col}, {row}): curve back in the source image at {n} heights, {h_min}..{h_max} m.</source>
        <translation>Zielpixel ({col}, {row}): Kurve zurück im Quellbild in {n} Höhen, {h_min}..{h_max} m.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="601"/>
        <source>There are no kept curves to save: click on the source image to keep one.</source>
        <translation>Es gibt keine behaltenen Kurven zu speichern: Klicken Sie auf das Quellbild, um eine zu behalten.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/controller.py" line="674"/>
        <source>Cannot write the table {table} to {path}: {message}</source>
        <translation>Die Tabelle {table} lässt sich nicht nach {path} schreiben: {message}</translation>
    </message>
</context>
<context>
    <name>EpipolarCurvesAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="120"/>
        <source>Epipolar curves</source>
        <translation>Epipolarkurven</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="100"/>
        <source>Source image (with RPC)</source>
        <translation>Quellbild (mit RPC)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="101"/>
        <source>Target image (with RPC)</source>
        <translation>Zielbild (mit RPC)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="111"/>
        <source>Lowest height (m, ellipsoidal; empty: from the RPCs)</source>
        <translation>Niedrigste Höhe (m, ellipsoidisch; leer: aus den RPCs)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="114"/>
        <source>Highest height (m, ellipsoidal; empty: from the RPCs)</source>
        <translation>Größte Höhe (m, ellipsoidisch; leer: aus den RPCs)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="117"/>
        <source>Height step (m)</source>
        <translation>Höhenschritt (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="122"/>
        <source>Epipolar curve vertices</source>
        <translation>Stützpunkte der Epipolarkurven</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="125"/>
        <source>Straightness and conjugacy report</source>
        <translation>Bericht zu Geradheit und Konjugiertheit</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="125"/>
        <source>HTML files (*.html)</source>
        <translation>HTML-Dateien (*.html)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="128"/>
        <source>Number of curves</source>
        <translation>Anzahl der Kurven</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="129"/>
        <source>Points skipped</source>
        <translation>Übersprungene Punkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="155"/>
        <source>{n} source point(s) read from {how}.</source>
        <translation>{n} Quellpunkt(e) gelesen aus {how}.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="163"/>
        <source>Give both the source and the target image.</source>
        <translation>Geben Sie das Quell- und das Zielbild an.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="195"/>
        <source>Point {id} skipped: {why}.</source>
        <translation>Punkt {id} übersprungen: {why}.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="219"/>
        <source>Heights {lo:g}..{hi:g} m every {st:g} m; the target is {how}.</source>
        <translation>Höhen {lo:g}..{hi:g} m alle {st:g} m; das Ziel ist {how}.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="211"/>
        <source>Epipolar curves: straightness and conjugacy</source>
        <translation>Epipolarkurven: Geradheit und Konjugiertheit</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="76"/>
        <source>Epipolar curves of pixels of a Source image in a Target image (SOURCE_RASTER, TARGET_RASTER: any rasters with an RPC: a file, a VRT from sarstereo:sarrpc or sarstereo:attachrpc, a layer; rasters that also carry GCPs work too): each pixel is localised with the source RPC at the heights Lowest height, Lowest height + Height step, ..., Highest height (HEIGHT_MIN, HEIGHT_STEP, HEIGHT_MAX; m, ellipsoidal; default: the heights both RPCs are valid for; heights outside an RPC's HEIGHT_OFF ± HEIGHT_SCALE are refused) and projected with the target RPC.

Source points (POINTS) is a point layer or a table (a CSV such as the simulator's tiepoints.csv). With the Column field and Row field (COL_FIELD, ROW_FIELD; default: fields col and row, else ref_col and ref_row) the source pixels are read from the attributes (GDAL convention: 0,0 is the image's top-left corner); without such fields, from the point geometries, in the source raster's display coordinates as QGIS shows it (EPSG:4326 for a raster shown through its RPC, pixel space x = col, y = -row for a raster without georeferencing).

Epipolar curves (OUTPUT) holds one line per point in the target raster's display coordinates, vertices in height order, with the straightness of the curve (RMS and maximum residual of a straight-line fit, maximum residual of a parabola fit, length, in target pixels) and the number of its vertices outside the target image; Epipolar curve vertices (OUTPUT_POINTS) every vertex with its height, target pixel and whether it lies in the target image. Points outside the source image, and curves that lie wholly outside the target image, are reported and skipped; when no curve reaches the target image the images do not overlap over those heights and the algorithm stops with that message.</source>
        <translation>Epipolarkurven von Pixeln eines Quellbildes in einem Zielbild (SOURCE_RASTER, TARGET_RASTER: beliebige Raster mit RPC: eine Datei, ein VRT aus sarstereo:sarrpc oder sarstereo:attachrpc, ein Layer; Raster, die zusätzlich GCPs tragen, gehen auch): Jedes Pixel wird mit dem Quell-RPC in den Höhen Niedrigste Höhe, Niedrigste Höhe + Höhenschritt, ..., Größte Höhe lokalisiert (HEIGHT_MIN, HEIGHT_STEP, HEIGHT_MAX; m, ellipsoidisch; Vorgabe: die Höhen, für die beide RPCs gelten; Höhen außerhalb von HEIGHT_OFF ± HEIGHT_SCALE eines RPC werden abgelehnt) und mit dem Ziel-RPC projiziert.

Quellpunkte (POINTS) ist ein Punktlayer oder eine Tabelle (eine CSV-Datei wie die tiepoints.csv des Simulators). Mit Spaltenfeld und Zeilenfeld (COL_FIELD, ROW_FIELD; Vorgabe: die Felder col und row, sonst ref_col und ref_row) werden die Quellpixel aus den Attributen gelesen (GDAL-Konvention: 0,0 ist die linke obere Ecke des Bildes); ohne solche Felder aus den Punktgeometrien, in den Anzeigekoordinaten des Quellrasters, wie QGIS es zeigt (EPSG:4326 für ein über seinen RPC gezeigtes Raster, Pixelraum x = col, y = -row für ein Raster ohne Georeferenzierung).

Epipolarkurven (OUTPUT) enthält eine Linie je Punkt in den Anzeigekoordinaten des Zielrasters, Stützpunkte nach Höhe geordnet, mit der Geradheit der Kurve (RMS und größtes Residuum einer Geradenanpassung, größtes Residuum einer Parabelanpassung, Länge, in Zielpixeln) und der Zahl ihrer Stützpunkte außerhalb des Zielbildes; Stützpunkte der Epipolarkurven (OUTPUT_POINTS) jeden Stützpunkt mit seiner Höhe, seinem Zielpixel und ob er im Zielbild liegt. Punkte außerhalb des Quellbildes und Kurven, die ganz außerhalb des Zielbildes liegen, werden gemeldet und übersprungen; erreicht keine Kurve das Zielbild, überlappen die Bilder in diesen Höhen nicht, und der Algorithmus bricht mit dieser Meldung ab.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="102"/>
        <source>Source points (point layer, or table with pixel fields)</source>
        <translation>Quellpunkte (Punktlayer oder Tabelle mit Pixelfeldern)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="105"/>
        <source>Column field (source pixels)</source>
        <translation>Spaltenfeld (Quellpixel)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="108"/>
        <source>Row field (source pixels)</source>
        <translation>Zeilenfeld (Quellpixel)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="140"/>
        <source>Give both the column and the row field; the points have the fields {have}.</source>
        <translation>Geben Sie Spalten- und Zeilenfeld an; die Punkte haben die Felder {have}.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="140"/>
        <source>none</source>
        <translation>keine</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="204"/>
        <source>{n} of {m} point(s) have no curve in the target image.</source>
        <translation>{n} von {m} Punkt(en) haben keine Kurve im Zielbild.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="151"/>
        <source>points</source>
        <translation>Punkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/epipolar_curves.py" line="151"/>
        <source>Name pixel fields col/row or ref_col/ref_row, or choose the Column field and Row field (COL_FIELD, ROW_FIELD).</source>
        <translation>Benennen Sie Pixelfelder col/row oder ref_col/ref_row, oder wählen Sie das Spalten- und das Zeilenfeld (COL_FIELD, ROW_FIELD).</translation>
    </message>
</context>
<context>
    <name>EpipolarDock</name>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="361"/>
        <source>Epipolar curves</source>
        <translation>Epipolarkurven</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="221"/>
        <source>The image shown on the main map: hover over it to see curves</source>
        <translation>Das Bild in der Hauptkarte: Fahren Sie darüber, um Kurven zu sehen</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="224"/>
        <source>The image shown in the view below, where the curves are drawn</source>
        <translation>Das Bild in der Ansicht unten, in der die Kurven gezeichnet werden</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="225"/>
        <source>Source image (main map)</source>
        <translation>Quellbild (Hauptkarte)</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="226"/>
        <source>Target image (view below)</source>
        <translation>Zielbild (Ansicht unten)</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="229"/>
        <source>Lowest height of the curves, m above the WGS84 ellipsoid</source>
        <translation>Niedrigste Höhe der Kurven, m über dem WGS84-Ellipsoid</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="230"/>
        <source>Highest height of the curves, m above the WGS84 ellipsoid</source>
        <translation>Größte Höhe der Kurven, m über dem WGS84-Ellipsoid</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="231"/>
        <source>Height step between the curves&apos; vertices, m</source>
        <translation>Höhenschritt zwischen den Stützpunkten der Kurven, m</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="236"/>
        <source>min</source>
        <translation>von</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="236"/>
        <source>max</source>
        <translation>bis</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="236"/>
        <source>step</source>
        <translation>Schritt</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="240"/>
        <source>RPC range</source>
        <translation>RPC-Bereich</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="241"/>
        <source>Use the heights both RPCs are valid for</source>
        <translation>Die Höhen verwenden, für die beide RPCs gelten</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="243"/>
        <source>Heights (m, ellipsoidal)</source>
        <translation>Höhen (m, ellipsoidisch)</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="272"/>
        <source>Display copies in pixel space</source>
        <translation>Anzeigekopien im Pixelraum</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="273"/>
        <source>Write pixel-space copies (VRT) of both images, load them and use them: both images in their raw geometry, side by side</source>
        <translation>Pixelraum-Kopien (VRT) beider Bilder schreiben, laden und verwenden: beide Bilder in ihrer Rohgeometrie nebeneinander</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="279"/>
        <source>Clear</source>
        <translation>Löschen</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="280"/>
        <source>Remove every curve (Esc on a canvas does the same)</source>
        <translation>Alle Kurven entfernen (Esc in einer Kartenansicht tut dasselbe)</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="848"/>
        <source>There are no kept curves to save: click on the source image to keep one.</source>
        <translation>Es gibt keine behaltenen Kurven zu speichern: Klicken Sie auf das Quellbild, um eine zu behalten.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="933"/>
        <source>Choose a source and a target raster layer first.</source>
        <translation>Wählen Sie zuerst einen Quell- und einen Ziel-Rasterlayer.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="967"/>
        <source>{name} (pixel space)</source>
        <translation>{name} (Pixelraum)</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="969"/>
        <source>QGIS cannot open the display copy {path}.</source>
        <translation>QGIS kann die Anzeigekopie {path} nicht öffnen.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="927"/>
        <source>Display copies (pixel space)</source>
        <translation>Anzeigekopien (Pixelraum)</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="275"/>
        <source>Save curves…</source>
        <translation>Kurven speichern…</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="276"/>
        <source>Save the kept curves to a GeoPackage (lines with their heights as Z, their straightness, and every vertex), in the coordinates of the image they lie in, and add them above that image</source>
        <translation>Die behaltenen Kurven in ein GeoPackage speichern (Linien mit ihren Höhen als Z, ihrer Geradheit und jedem Stützpunkt), in den Koordinaten des Bildes, in dem sie liegen, und über diesem Bild einfügen</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="519"/>
        <source>QGIS does not draw the complex pixels of {name}; &quot;Display copies in pixel space&quot; shows their amplitude.</source>
        <translation>QGIS zeichnet die komplexen Pixel von {name} nicht; „Anzeigekopien im Pixelraum“ zeigt ihre Amplitude.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="871"/>
        <source>Saved {n} curves to {path} ({names}), in the coordinates of the image they lie in.</source>
        <translation>{n} Kurven nach {path} gespeichert ({names}), in den Koordinaten des Bildes, in dem sie liegen.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="879"/>
        <source>Save epipolar curves</source>
        <translation>Epipolarkurven speichern</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="879"/>
        <source>GeoPackage (*.gpkg)</source>
        <translation>GeoPackage-Dateien (*.gpkg)</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="887"/>
        <source>QGIS cannot open the table {table} of {path}.</source>
        <translation>QGIS kann die Tabelle {table} von {path} nicht öffnen.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="893"/>
        <source>Epipolar curves in {name}</source>
        <translation>Epipolarkurven in {name}</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="139"/>
        <source>Epipolar curves and tie points</source>
        <translation>Epipolarkurven und Verknüpfungspunkte</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="245"/>
        <source>measures a tie point (suggests its conjugate)</source>
        <translation>misst einen Verknüpfungspunkt (schlägt seinen Gegenpunkt vor)</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="246"/>
        <source>keeps its epipolar curve</source>
        <translation>behält seine Epipolarkurve</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="247"/>
        <source>What a click in the source image on the main map does</source>
        <translation>Was ein Klick ins Quellbild in der Hauptkarte bewirkt</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="250"/>
        <source>A click in the source image</source>
        <translation>Ein Klick ins Quellbild</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="259"/>
        <source>Target image. Drag to pan, wheel to zoom. A click places the pending tie point (or moves the selected one), Shift-click draws the curve back in the source image.</source>
        <translation>Zielbild. Ziehen verschiebt die Ansicht, das Mausrad zoomt. Ein Klick setzt den offenen Verknüpfungspunkt (oder verschiebt den ausgewählten), Umschalt-Klick zeichnet die Kurve zurück im Quellbild.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="590"/>
        <source>The DEM is not used: {problem}</source>
        <translation>Das DGM wird nicht verwendet: {problem}</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="784"/>
        <source>Load tie points</source>
        <translation>Verknüpfungspunkte laden</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="779"/>
        <source>Tie points (*.gpkg *.csv);;GeoPackage (*.gpkg);;CSV (*.csv)</source>
        <translation>Verknüpfungspunkte (*.gpkg *.csv);;GeoPackage-Dateien (*.gpkg);;CSV-Dateien (*.csv)</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="784"/>
        <source>The {n} tie points of the table are replaced by those of {path}. Go on?</source>
        <translation>Die {n} Verknüpfungspunkte der Tabelle werden durch die aus {path} ersetzt. Fortfahren?</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="796"/>
        <source>Save tie points as</source>
        <translation>Verknüpfungspunkte speichern unter</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="808"/>
        <source>Export tie points</source>
        <translation>Verknüpfungspunkte exportieren</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="808"/>
        <source>CSV (*.csv)</source>
        <translation>CSV-Dateien (*.csv)</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="820"/>
        <source>There are no tie points to adjust: click a point of the source image first.</source>
        <translation>Es gibt keine Verknüpfungspunkte zum Ausgleichen: Klicken Sie zuerst auf einen Punkt des Quellbildes.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="436"/>
        <source>Generate its RPC…</source>
        <translation>Seinen RPC erzeugen…</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="305"/>
        <source>Open SAR RPC from product metadata (sarstereo:sarrpc) with this SAR image, its product metadata and a height range filled in; the SAR image with the RPC it writes is then chosen here</source>
        <translation>Den Algorithmus SAR-RPC aus Produktmetadaten (sarstereo:sarrpc) mit diesem SAR-Bild, seinen Produktmetadaten und einem Höhenbereich vorausgefüllt öffnen; das SAR-Bild mit dem dort geschriebenen RPC wird danach hier ausgewählt</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="436"/>
        <source>Use {name}</source>
        <translation>{name} verwenden</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="504"/>
        <source>QGIS cannot open {path}.</source>
        <translation>QGIS kann {path} nicht öffnen.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="659"/>
        <source>{ready} Points without h take their heights from the DEM {name}.</source>
        <translation>{ready} Punkte ohne h erhalten ihre Höhen aus dem DGM {name}.</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="678"/>
        <source>{n} of the points take the constant height ({h} m) on a SAR-optical pair: along the epipolar curve a height error looks like a bias, so those points bias the adjustment. Choose a DEM, or type their h (double-click the h cell).</source>
        <translation>{n} der Punkte erhalten bei einem SAR-Optik-Paar die konstante Höhe ({h} m): Entlang der Epipolarkurve sieht ein Höhenfehler wie ein Bias aus, daher verfälschen diese Punkte die Ausgleichung. Wählen Sie ein DGM oder geben Sie ihr h ein (Doppelklick auf die h-Zelle).</translation>
    </message>
    <message>
        <location filename="../plugin/epipolar/dock.py" line="684"/>
        <source>{n} of the points take the ground heights of the DEM {name}: a point on a roof or a tree gets a height too low by the object&apos;s height, which biases the adjustment as much; type the h of such points, or choose a surface model (DSM).</source>
        <translation>{n} der Punkte erhalten die Geländehöhen des DGM {name}: Ein Punkt auf einem Dach oder Baum erhält eine um die Objekthöhe zu niedrige Höhe, was die Ausgleichung ebenso verfälscht; geben Sie das h solcher Punkte ein oder wählen Sie ein Oberflächenmodell (DOM).</translation>
    </message>
</context>
<context>
    <name>EpipolarMapTool</name>
    <message>
        <location filename="../plugin/epipolar/map_tool.py" line="61"/>
        <source>Epipolar curve</source>
        <translation>Epipolarkurve</translation>
    </message>
</context>
<context>
    <name>FitRpcGcpAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="39"/>
        <source>RPC from ground control points</source>
        <translation>RPC aus Passpunkten</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="56"/>
        <source>Ground control points (fields lon, lat, h, col, row)</source>
        <translation>Passpunkte (Felder lon, lat, h, col, row)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="64"/>
        <source>Regularisation weight</source>
        <translation>Regularisierungsgewicht</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="66"/>
        <source>RPC file (GDAL _RPC.TXT)</source>
        <translation>RPC-Datei (GDAL _RPC.TXT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="66"/>
        <source>RPC text (*.txt *.TXT)</source>
        <translation>RPC-Text (*.txt *.TXT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="68"/>
        <source>Fit report</source>
        <translation>Bericht der Anpassung</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="68"/>
        <source>HTML files (*.html)</source>
        <translation>HTML-Dateien (*.html)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="85"/>
        <source>GCP table</source>
        <translation>Passpunkttabelle</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="90"/>
        <source>check point table</source>
        <translation>Kontrollpunkttabelle</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="102"/>
        <source>RPC fit to control points</source>
        <translation>RPC-Anpassung an Passpunkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="72"/>
        <source>Check points (or GCPs): RMS of row residuals (px)</source>
        <translation>Kontrollpunkte (oder Passpunkte): RMS der Zeilenresiduen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="73"/>
        <source>Check points (or GCPs): RMS of column residuals (px)</source>
        <translation>Kontrollpunkte (oder Passpunkte): RMS der Spaltenresiduen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="74"/>
        <source>Check points (or GCPs): largest residual (px)</source>
        <translation>Kontrollpunkte (oder Passpunkte): größtes Residuum (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="75"/>
        <source>GCPs: RMS of row residuals (px)</source>
        <translation>Passpunkte: RMS der Zeilenresiduen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="76"/>
        <source>GCPs: RMS of column residuals (px)</source>
        <translation>Passpunkte: RMS der Spaltenresiduen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="77"/>
        <source>GCPs: largest residual (px)</source>
        <translation>Passpunkte: größtes Residuum (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="78"/>
        <source>Number of GCPs</source>
        <translation>Anzahl der Passpunkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="79"/>
        <source>Number of check points</source>
        <translation>Anzahl der Kontrollpunkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="42"/>
        <source>Fits an RPC to ground control points (the terrain-dependent approach, as OTB&apos;s GenerateRPCSensorModel): Ground control points (GCPS) is a table or layer with the fields lon, lat (degrees WGS84), h (m, ellipsoidal), col, row (pixels, GDAL convention: 0,0 is the top-left corner of the image). RPC order (ORDER): 1, 2 or 3; a 3rd-order RPC needs at least 39 points, 2nd order 19, 1st order 7; with few points choose a lower order. The coefficients are estimated by least squares with Tikhonov regularisation; Regularisation weight (REGULARISATION): gcv (generalised cross-validation), lcurve (the L-curve) or none. With Independent check points (CHECK_POINTS, same fields) the result numbers are computed on those independent points; otherwise on the GCPs. The report gives RMS, STD and maximum of row and column residuals in pixels.</source>
        <translation>Passt einen RPC an Passpunkte an (der geländeabhängige Ansatz, wie GenerateRPCSensorModel von OTB): Passpunkte (GCPS) ist eine Tabelle oder ein Layer mit den Feldern lon, lat (Grad WGS84), h (m, ellipsoidisch), col, row (Pixel, GDAL-Konvention: 0,0 ist die linke obere Ecke des Bildes). RPC-Ordnung (ORDER): 1, 2 oder 3; ein RPC 3. Ordnung braucht mindestens 39 Punkte, 2. Ordnung 19, 1. Ordnung 7; mit wenigen Punkten wählen Sie eine niedrigere Ordnung. Die Koeffizienten werden nach kleinsten Quadraten mit Tikhonov-Regularisierung geschätzt; Regularisierungsgewicht (REGULARISATION): gcv (verallgemeinerte Kreuzvalidierung), lcurve (die L-Kurve) oder none (keine). Mit Unabhängigen Kontrollpunkten (CHECK_POINTS, dieselben Felder) werden die Ergebniszahlen an diesen unabhängigen Punkten berechnet, sonst an den Passpunkten. Der Bericht gibt RMS, STD und Maximum der Zeilen- und Spaltenresiduen in Pixeln.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="59"/>
        <source>Independent check points (same fields)</source>
        <translation>Unabhängige Kontrollpunkte (dieselben Felder)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="62"/>
        <source>RPC order (1: 7 points or more, 2: 19, 3: 39)</source>
        <translation>RPC-Ordnung (1: ab 7 Punkten, 2: ab 19, 3: ab 39)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/fit_rpc_gcp.py" line="113"/>
        <source>RPC of order {d} fitted to {n} GCPs.</source>
        <translation>RPC der Ordnung {d} an {n} Passpunkte angepasst.</translation>
    </message>
</context>
<context>
    <name>PointCloudAccuracyAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="106"/>
        <source>Point cloud accuracy (against a reference cloud)</source>
        <translation>Genauigkeit einer Punktwolke (gegenüber einer Referenzpunktwolke)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="154"/>
        <source>Point cloud to assess</source>
        <translation>Zu bewertende Punktwolke</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="154"/>
        <source>The reconstructed cloud: LAS/LAZ, PLY, CSV or XYZ (x, y, z; m) or a GeoPackage point layer.</source>
        <translation>Die rekonstruierte Punktwolke: LAS/LAZ, PLY, CSV oder XYZ (x, y, z; m) oder ein GeoPackage-Punktlayer.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="157"/>
        <source>Reference point cloud (e.g. LiDAR)</source>
        <translation>Referenzpunktwolke (z. B. LiDAR)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="157"/>
        <source>The reference, e.g. airborne LiDAR (LAS/LAZ, PLY, CSV, XYZ or GeoPackage); its CRS is the CRS of the comparison.</source>
        <translation>Die Referenz, z. B. luftgestütztes LiDAR (LAS/LAZ, PLY, CSV, XYZ oder GeoPackage); ihr KBS ist das KBS des Vergleichs.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="161"/>
        <source>Reference points per plane (k)</source>
        <translation>Referenzpunkte je Ebene (k)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="161"/>
        <source>How many nearest reference points the plane of each point is fitted to (at least 3; the paper used 6).</source>
        <translation>An wie viele nächste Referenzpunkte die Ebene jedes Punktes angepasst wird (mindestens 3; der Artikel verwendete 6).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="166"/>
        <source>Largest neighbour distance (m)</source>
        <translation>Größter Nachbarabstand (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="179"/>
        <source>DEM for the outlier filter (e.g. SRTM)</source>
        <translation>DGM für den Ausreißerfilter (z. B. SRTM)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="179"/>
        <source>A DEM: points farther than the DEM threshold from it (in height) are removed for the second set of statistics.</source>
        <translation>Ein DGM: Punkte, die (in der Höhe) weiter als die DGM-Schwelle davon entfernt sind, werden für die zweite Statistik entfernt.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="183"/>
        <source>Vertical datum of the DEM</source>
        <translation>Höhenbezug des DGM</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="183"/>
        <source>auto: as the DEM declares (EGM96 where it declares none); ellipsoid, egm96 or egm2008: the DEM&apos;s heights are of that datum.</source>
        <translation>auto: wie im DGM angegeben (EGM96, wenn es keinen angibt); ellipsoid, egm96 oder egm2008: Die Höhen des DGM beziehen sich auf diesen Höhenbezug.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="187"/>
        <source>DEM threshold (m)</source>
        <translation>DGM-Schwelle (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="187"/>
        <source>Points whose height differs from the DEM (ellipsoidal) by more than this (m) are outliers (the paper: 5 m from SRTM).</source>
        <translation>Punkte, deren Höhe um mehr als diesen Wert (m) vom DGM (ellipsoidisch) abweicht, sind Ausreißer (im Artikel: 5 m gegenüber SRTM).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="191"/>
        <source>CRS of clouds that have none</source>
        <translation>KBS von Punktwolken ohne KBS</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="191"/>
        <source>The CRS of a cloud whose file declares none (CSV, XYZ, PLY); a projected CRS in metres.</source>
        <translation>Das KBS einer Punktwolke, deren Datei keines angibt (CSV, XYZ, PLY); ein projiziertes KBS in Metern.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="194"/>
        <source>Accuracy report</source>
        <translation>Genauigkeitsbericht</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="194"/>
        <source>HTML files (*.html)</source>
        <translation>HTML-Dateien (*.html)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="194"/>
        <source>HTML report with the paper&apos;s tables, histograms and a map of the distances.</source>
        <translation>HTML-Bericht mit den Tabellen des Artikels, Histogrammen und einer Karte der Abstände.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="198"/>
        <source>Accuracy statistics (CSV)</source>
        <translation>Genauigkeitsstatistik (CSV)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="198"/>
        <source>CSV files (*.csv)</source>
        <translation>CSV-Dateien (*.csv)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="198"/>
        <source>One row per set (all, dem_filtered), the columns named as the results (m; counts).</source>
        <translation>Eine Zeile je Menge (all, dem_filtered), die Spalten benannt wie die Ergebnisse (m; Anzahlen).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="202"/>
        <source>Points with their distance</source>
        <translation>Punkte mit ihrem Abstand</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="202"/>
        <source>GeoPackage (*.gpkg);;CSV files (*.csv);;LAS files (*.las)</source>
        <translation>GeoPackage (*.gpkg);;CSV-Dateien (*.csv);;LAS-Dateien (*.las)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="202"/>
        <source>Every point of the cloud (in the reference&apos;s CRS) with distance, dx, dy, dz (m) and reason; GeoPackage PointZ, CSV or LAS by the extension.</source>
        <translation>Jeder Punkt der Punktwolke (im KBS der Referenz) mit distance, dx, dy, dz (m) und reason; GeoPackage PointZ, CSV oder LAS je nach Endung.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="209"/>
        <source>Mean of the X components (m)</source>
        <translation>Mittelwert der X-Komponenten (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="209"/>
        <source>Mean of the Y components (m)</source>
        <translation>Mittelwert der Y-Komponenten (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="210"/>
        <source>Mean of the Z components (m)</source>
        <translation>Mittelwert der Z-Komponenten (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="210"/>
        <source>STD of the X components (m)</source>
        <translation>Standardabweichung der X-Komponenten (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="211"/>
        <source>STD of the Y components (m)</source>
        <translation>Standardabweichung der Y-Komponenten (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="211"/>
        <source>STD of the Z components (m)</source>
        <translation>Standardabweichung der Z-Komponenten (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="212"/>
        <source>RMSE of the X components (m)</source>
        <translation>RMSE der X-Komponenten (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="212"/>
        <source>RMSE of the Y components (m)</source>
        <translation>RMSE der Y-Komponenten (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="213"/>
        <source>RMSE of the Z components (m)</source>
        <translation>RMSE der Z-Komponenten (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="214"/>
        <source>25 % quantile of the absolute distance (m)</source>
        <translation>25-%-Quantil des absoluten Abstands (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="215"/>
        <source>Median of the absolute distance (m)</source>
        <translation>Median des absoluten Abstands (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="216"/>
        <source>75 % quantile of the absolute distance (m)</source>
        <translation>75-%-Quantil des absoluten Abstands (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="217"/>
        <source>Mean of the absolute distance (m)</source>
        <translation>Mittelwert des absoluten Abstands (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="218"/>
        <source>Points evaluated</source>
        <translation>Bewertete Punkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="218"/>
        <source>Points excluded</source>
        <translation>Ausgeschlossene Punkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="223"/>
        <source>{what}, after the DEM filter</source>
        <translation>{what}, nach dem DGM-Filter</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="225"/>
        <source>Points removed by the DEM filter</source>
        <translation>Vom DGM-Filter entfernte Punkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="234"/>
        <source>Give both the point cloud and the reference point cloud.</source>
        <translation>Geben Sie sowohl die Punktwolke als auch die Referenzpunktwolke an.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="240"/>
        <source>OUTPUT_POINTS {path}: give a .gpkg, .csv or .las file.</source>
        <translation>OUTPUT_POINTS {path}: Geben Sie eine .gpkg-, .csv- oder .las-Datei an.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="271"/>
        <source>Point cloud accuracy</source>
        <translation>Genauigkeit der Punktwolke</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="293"/>
        <source>all points</source>
        <translation>alle Punkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="295"/>
        <source>after the DEM filter ({n} removed, |z - DEM| &gt; {t:g} m)</source>
        <translation>nach dem DGM-Filter ({n} entfernt, |z - DGM| &gt; {t:g} m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="300"/>
        <source>{which}: {n} points evaluated, {x} excluded; mean X, Y, Z {mx:+.3f}, {my:+.3f}, {mz:+.3f} m; STD {sx:.3f}, {sy:.3f}, {sz:.3f} m; RMSE {rx:.3f}, {ry:.3f}, {rz:.3f} m; absolute distance: quantiles 25/50/75 % {q25:.3f}, {q50:.3f}, {q75:.3f} m, mean {md:.3f} m.</source>
        <translation>{which}: {n} Punkte bewertet, {x} ausgeschlossen; Mittelwert X, Y, Z {mx:+.3f}, {my:+.3f}, {mz:+.3f} m; Standardabweichung {sx:.3f}, {sy:.3f}, {sz:.3f} m; RMSE {rx:.3f}, {ry:.3f}, {rz:.3f} m; absoluter Abstand: Quantile 25/50/75 % {q25:.3f}, {q50:.3f}, {q75:.3f} m, Mittelwert {md:.3f} m.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="166"/>
        <source>Points whose k nearest reference points are not all within this 3-D distance (m) are excluded (also points far above or below the reference); empty: no limit.</source>
        <translation>Punkte, deren k nächste Referenzpunkte nicht alle innerhalb dieses 3-D-Abstands (m) liegen, werden ausgeschlossen (auch Punkte weit über oder unter der Referenz); leer: keine Grenze.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="109"/>
        <source>Step 5 of the paper: the accuracy of a reconstructed Point cloud (POINT_CLOUD, e.g. the LAS of sarstereo:sgmpointcloud) against a Reference point cloud (REFERENCE, e.g. airborne LiDAR such as the simulator&apos;s reference.las). Both are files: LAS/LAZ, PLY, CSV or XYZ/TXT (x, y, z columns) or a GeoPackage point layer (file.gpkg|layername=... picks a layer). For every point a plane is fitted to its K nearest reference points (K_NEIGHBOURS, at least 3, default 6 as in the paper); its perpendicular distance to that plane (m) is the error, split into X, Y and Z components. Points whose nearest reference points lie farther than the Largest neighbour distance (MAX_NEIGHBOUR_DISTANCE, m; empty = no limit; a 3-D distance, so it also drops points far above or below the reference, the worst errors) or whose neighbours are degenerate (collinear, coincident) are excluded and counted. Points outside the reference&apos;s area (no reference point within 5 times the reference&apos;s typical point spacing in plan view) are left out and counted. The cloud is taken into the reference&apos;s CRS; a cloud without a CRS (CSV, XYZ, PLY) takes the CRS given (CRS); projected CRSs in metres suit best.

Vertical datums: heights are compared in the reference&apos;s datum. The Vertical datum of the cloud (CLOUD_VERTICAL_DATUM) and of the reference (REFERENCE_VERTICAL_DATUM) are auto, ellipsoid, egm96 or egm2008: auto takes what the file&apos;s CRS declares (a compound CRS such as EPSG:32632+5773 for EGM96 heights, a 3-D CRS for ellipsoidal heights), else WGS84 ellipsoidal heights (what sarstereo:sgmpointcloud writes), as the log says; a datum chosen overrides the file&apos;s (logged). Where the two differ the cloud&apos;s heights are converted through PROJ&apos;s geoid grid (egm2008 needs us_nga_egm08_25.tif in PROJ&apos;s data folder).

DEM outlier removal as in the paper (SRTM, 5 m): with a DEM (DEM, its Vertical datum DEM_DATUM: auto, ellipsoid, egm96 or egm2008; both converted to ellipsoidal heights for the comparison), the statistics are also given for the points within the DEM threshold (DEM_THRESHOLD, m, default 5) of the DEM.

Outputs: an HTML report (OUTPUT_REPORT) with the paper&apos;s two tables (mean, STD and RMSE of the X, Y, Z components; 25/50/75 % quantiles and mean of the absolute distance) next to the paper&apos;s Munich and Berlin figures, the exclusions, histograms of the distances before and after the DEM filter and a map of the points by distance (those closer than 1 m in green); the statistics as a CSV table (OUTPUT_TABLE, one row per set: all, dem_filtered); optionally the points with their distance (OUTPUT_POINTS: GeoPackage PointZ, CSV or LAS by its extension; fields distance, dx, dy, dz, reason: 0 used, 1 too few reference points in reach, 2 degenerate neighbourhood, 3 not finite, 4 removed by the DEM filter, 5 outside the reference&apos;s area). Results: MEAN_X, MEAN_Y, MEAN_Z, STD_X, STD_Y, STD_Z, RMSE_X, RMSE_Y, RMSE_Z (m), Q25, Q50, Q75, MEAN_DIST (m, of the absolute distance), N_EVALUATED, N_EXCLUDED for all points; the same with _FILTERED after the DEM filter (NaN without a DEM), and N_REMOVED (points the DEM filter removed).</source>
        <translation>Schritt 5 des Artikels: die Genauigkeit einer rekonstruierten Punktwolke (POINT_CLOUD, z. B. die LAS-Datei aus sarstereo:sgmpointcloud) gegenüber einer Referenzpunktwolke (REFERENCE, z. B. luftgestütztes LiDAR wie die reference.las des Simulators). Beide sind Dateien: LAS/LAZ, PLY, CSV oder XYZ/TXT (Spalten x, y, z) oder ein GeoPackage-Punktlayer (file.gpkg|layername=... wählt einen Layer). Für jeden Punkt wird eine Ebene an seine K nächsten Referenzpunkte angepasst (K_NEIGHBOURS, mindestens 3, Vorgabe 6 wie im Artikel); sein senkrechter Abstand zu dieser Ebene (m) ist der Fehler, zerlegt in X-, Y- und Z-Komponenten. Punkte, deren nächste Referenzpunkte weiter entfernt liegen als der größte Nachbarabstand (MAX_NEIGHBOUR_DISTANCE, m; leer = keine Grenze; ein 3-D-Abstand, er verwirft also auch Punkte weit über oder unter der Referenz, die größten Fehler) oder deren Nachbarn entartet sind (kollinear, zusammenfallend), werden ausgeschlossen und gezählt. Punkte außerhalb des Gebiets der Referenz (kein Referenzpunkt innerhalb des Fünffachen des typischen Punktabstands der Referenz im Grundriss) werden ausgelassen und gezählt. Die Punktwolke wird in das KBS der Referenz überführt; eine Punktwolke ohne KBS (CSV, XYZ, PLY) erhält das angegebene KBS (CRS); am besten eignen sich projizierte KBS in Metern.

Höhenbezüge: Die Höhen werden im Höhenbezug der Referenz verglichen. Der Höhenbezug der Punktwolke (CLOUD_VERTICAL_DATUM) und der der Referenz (REFERENCE_VERTICAL_DATUM) sind jeweils auto, ellipsoid, egm96 oder egm2008: auto übernimmt, was das KBS der Datei angibt (ein zusammengesetztes KBS wie EPSG:32632+5773 für EGM96-Höhen, ein 3-D-KBS für ellipsoidische Höhen), sonst ellipsoidische Höhen über WGS84 (wie sarstereo:sgmpointcloud sie schreibt), wie das Protokoll angibt; ein gewählter Höhenbezug ersetzt den der Datei (protokolliert). Wo sich die beiden unterscheiden, werden die Höhen der Punktwolke über das Geoidgitter von PROJ umgerechnet (egm2008 braucht us_nga_egm08_25.tif im Datenordner von PROJ).

Ausreißerentfernung mit einem DGM wie im Artikel (SRTM, 5 m): Mit einem DGM (DEM, sein Höhenbezug DEM_DATUM: auto, ellipsoid, egm96 oder egm2008; beide für den Vergleich in ellipsoidische Höhen umgerechnet) werden die Statistiken zusätzlich für die Punkte innerhalb der DGM-Schwelle (DEM_THRESHOLD, m, Vorgabe 5) um das DGM angegeben.

Ausgaben: ein HTML-Bericht (OUTPUT_REPORT) mit den beiden Tabellen des Artikels (Mittelwert, Standardabweichung und RMSE der X-, Y-, Z-Komponenten; 25-/50-/75-%-Quantile und Mittelwert des absoluten Abstands) neben den Werten des Artikels für München und Berlin, den Ausschlüssen, Histogrammen der Abstände vor und nach dem DGM-Filter und einer Karte der Punkte nach Abstand (die näher als 1 m in Grün); die Statistiken als CSV-Tabelle (OUTPUT_TABLE, eine Zeile je Menge: all, dem_filtered); optional die Punkte mit ihrem Abstand (OUTPUT_POINTS: GeoPackage PointZ, CSV oder LAS je nach Endung; Felder distance, dx, dy, dz, reason: 0 verwendet, 1 zu wenige Referenzpunkte in Reichweite, 2 entartete Nachbarschaft, 3 nicht endlich, 4 vom DGM-Filter entfernt, 5 außerhalb des Gebiets der Referenz). Ergebnisse: MEAN_X, MEAN_Y, MEAN_Z, STD_X, STD_Y, STD_Z, RMSE_X, RMSE_Y, RMSE_Z (m), Q25, Q50, Q75, MEAN_DIST (m, des absoluten Abstands), N_EVALUATED, N_EXCLUDED für alle Punkte; dieselben mit _FILTERED nach dem DGM-Filter (NaN ohne DGM) sowie N_REMOVED (vom DGM-Filter entfernte Punkte).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="171"/>
        <source>Vertical datum of the point cloud</source>
        <translation>Höhenbezug der Punktwolke</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="171"/>
        <source>auto: as the file&apos;s CRS declares (compound or 3-D), else ellipsoidal heights; ellipsoid, egm96 or egm2008: the cloud&apos;s heights are of that datum.</source>
        <translation>auto: wie im KBS der Datei angegeben (zusammengesetzt oder 3-D), sonst ellipsoidische Höhen; ellipsoid, egm96 oder egm2008: Die Höhen der Punktwolke beziehen sich auf diesen Höhenbezug.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="175"/>
        <source>Vertical datum of the reference</source>
        <translation>Höhenbezug der Referenz</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="175"/>
        <source>auto: as the file&apos;s CRS declares (compound or 3-D), else ellipsoidal heights; ellipsoid, egm96 or egm2008: the reference&apos;s heights are of that datum (LiDAR often comes in geoid heights).</source>
        <translation>auto: wie im KBS der Datei angegeben (zusammengesetzt oder 3-D), sonst ellipsoidische Höhen; ellipsoid, egm96 oder egm2008: Die Höhen der Referenz beziehen sich auf diesen Höhenbezug (LiDAR liegt oft in Geoidhöhen vor).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="245"/>
        <source>Point cloud</source>
        <translation>Punktwolke</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="249"/>
        <source>Reference</source>
        <translation>Referenz</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="312"/>
        <source>{datum} (both clouds)</source>
        <translation>{datum} (beide Punktwolken)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="313"/>
        <source>{datum} (the reference&apos;s); the point cloud&apos;s {other} converted</source>
        <translation>{datum} (Höhenbezug der Referenz); {other} der Punktwolke umgerechnet</translation>
    </message>
</context>
<context>
    <name>SarOpticalStereoPlugin</name>
    <message>
        <location filename="../plugin/main.py" line="61"/>
        <source>Missing Python packages: {names}. The algorithms that need them are disabled. Install them into QGIS&apos;s Python with: {command}</source>
        <translation>Fehlende Python-Pakete: {names}. Die Algorithmen, die sie benötigen, sind deaktiviert. Installieren Sie sie in das Python von QGIS mit: {command}</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="75"/>
        <source>SAR-Optical Stereo</source>
        <translation>SAR-Optik-Stereo</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="78"/>
        <source>Processing algorithms</source>
        <translation>Processing-Algorithmen</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="78"/>
        <source>Show the SAR-Optical Stereo algorithms in the Processing toolbox</source>
        <translation>Die Algorithmen von SAR-Optik-Stereo in der Processing-Werkzeugkiste anzeigen</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="82"/>
        <source>Check installation…</source>
        <translation>Installation prüfen…</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="82"/>
        <source>Check that numpy, GDAL, PROJ, numba, OpenCV and laspy work in QGIS&apos;s Python</source>
        <translation>Prüfen, ob numpy, GDAL, PROJ, numba, OpenCV und laspy im Python von QGIS funktionieren</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="93"/>
        <source>Help</source>
        <translation>Hilfe</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="93"/>
        <source>Open the user guide</source>
        <translation>Das Benutzerhandbuch öffnen</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="86"/>
        <source>Epipolar curves and tie points</source>
        <translation>Epipolarkurven und Verknüpfungspunkte</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="86"/>
        <source>Show the epipolar curve of the point under the mouse in the other image, and measure tie points along it (suggested conjugates, their table and block adjustment)</source>
        <translation>Die Epipolarkurve des Punktes unter der Maus im anderen Bild anzeigen und entlang der Kurve Verknüpfungspunkte messen (vorgeschlagene Gegenpunkte, ihre Tabelle und Blockausgleichung)</translation>
    </message>
</context>
<context>
    <name>SarRpcAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="63"/>
        <source>SAR RPC from product metadata</source>
        <translation>SAR-RPC aus Produktmetadaten</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="107"/>
        <source>Polarisation (Sentinel-1, e.g. VV)</source>
        <translation>Polarisation (Sentinel-1, z. B. VV)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="111"/>
        <source>Lowest height (m, ellipsoidal)</source>
        <translation>Niedrigste Höhe (m, ellipsoidisch)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="114"/>
        <source>Highest height (m, ellipsoidal)</source>
        <translation>Größte Höhe (m, ellipsoidisch)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="119"/>
        <source>Vertical datum of the DEM</source>
        <translation>Höhenbezug des DGM</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="120"/>
        <source>Margin around the DEM&apos;s heights (m)</source>
        <translation>Zuschlag zu den Höhen des DGM (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="123"/>
        <source>Image window col_off,row_off,width,height (px; empty: whole image)</source>
        <translation>Bildausschnitt col_off,row_off,width,height (px; leer: ganzes Bild)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="126"/>
        <source>Fit grid size (points per image axis)</source>
        <translation>Größe des Anpassungsgitters (Punkte je Bildachse)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="129"/>
        <source>Height layers of the fit grid</source>
        <translation>Höhenschichten des Anpassungsgitters</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="135"/>
        <source>RPC file (GDAL _RPC.TXT)</source>
        <translation>RPC-Datei (GDAL _RPC.TXT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="135"/>
        <source>RPC text (*.txt *.TXT)</source>
        <translation>RPC-Text (*.txt *.TXT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="137"/>
        <source>SAR image with the RPC (VRT)</source>
        <translation>SAR-Bild mit RPC (VRT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="139"/>
        <source>Fit report</source>
        <translation>Bericht der Anpassung</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="139"/>
        <source>HTML files (*.html)</source>
        <translation>HTML-Dateien (*.html)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="185"/>
        <source>Give the SAR product metadata (SAR_METADATA).</source>
        <translation>Geben Sie die SAR-Produktmetadaten an (SAR_METADATA).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="188"/>
        <source>Rigorous model: {}</source>
        <translation>Strenges Modell: {}</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="180"/>
        <source>heights given as HEIGHT_MIN/HEIGHT_MAX (ellipsoidal)</source>
        <translation>Höhen aus HEIGHT_MIN/HEIGHT_MAX (ellipsoidisch)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="169"/>
        <source>The DEM covers only {:.0f} % of the image footprint.</source>
        <translation>Das DGM deckt nur {:.0f} % der Bildfläche ab.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="178"/>
        <source>Give the height range: HEIGHT_MIN and HEIGHT_MAX (m, ellipsoidal), or a DEM.</source>
        <translation>Geben Sie den Höhenbereich an: HEIGHT_MIN und HEIGHT_MAX (m, ellipsoidisch) oder ein DGM.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="202"/>
        <source>Height range {lo:.1f} .. {hi:.1f} m ({note})</source>
        <translation>Höhenbereich {lo:.1f} .. {hi:.1f} m ({note})</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="230"/>
        <source>OUTPUT_RASTER needs SAR_RASTER; no raster was written.</source>
        <translation>OUTPUT_RASTER braucht SAR_RASTER; es wurde kein Raster geschrieben.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="243"/>
        <source>SAR RPC fit</source>
        <translation>SAR-RPC-Anpassung</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="260"/>
        <source>Check grid: RMS row {r:.3g} px, RMS column {c:.3g} px, max {m:.3g} px</source>
        <translation>Kontrollgitter: RMS Zeile {r:.3g} px, RMS Spalte {c:.3g} px, Maximum {m:.3g} px</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="143"/>
        <source>Check grid: RMS of row residuals (px)</source>
        <translation>Kontrollgitter: RMS der Zeilenresiduen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="144"/>
        <source>Check grid: RMS of column residuals (px)</source>
        <translation>Kontrollgitter: RMS der Spaltenresiduen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="145"/>
        <source>Check grid: largest residual (px)</source>
        <translation>Kontrollgitter: größtes Residuum (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="146"/>
        <source>Fit grid: RMS of row residuals (px)</source>
        <translation>Anpassungsgitter: RMS der Zeilenresiduen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="147"/>
        <source>Fit grid: RMS of column residuals (px)</source>
        <translation>Anpassungsgitter: RMS der Spaltenresiduen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="148"/>
        <source>Fit grid: largest residual (px)</source>
        <translation>Anpassungsgitter: größtes Residuum (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="149"/>
        <source>Check grid: RMS of row residuals (m)</source>
        <translation>Kontrollgitter: RMS der Zeilenresiduen (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="150"/>
        <source>Check grid: RMS of column residuals (m)</source>
        <translation>Kontrollgitter: RMS der Spaltenresiduen (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="151"/>
        <source>Lowest height fitted (m)</source>
        <translation>Niedrigste angepasste Höhe (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="152"/>
        <source>Highest height fitted (m)</source>
        <translation>Größte angepasste Höhe (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="109"/>
        <source>SAR image (for the output VRT)</source>
        <translation>SAR-Bild (für das Ausgabe-VRT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="117"/>
        <source>DEM setting the height range</source>
        <translation>DGM, das den Höhenbereich festlegt</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="132"/>
        <source>Largest check-grid residual accepted (px)</source>
        <translation>Größtes zulässiges Residuum des Kontrollgitters (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="171"/>
        <source>from the DEM {dem} ({datum}, converted to ellipsoidal) ± {m:g} m under the image; the DEM covers {pct:.0f} % of the footprint</source>
        <translation>aus dem DGM {dem} ({datum}, in ellipsoidische Höhen umgerechnet) ± {m:g} m unter dem Bild; das DGM deckt {pct:.0f} % der Bildfläche ab</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="196"/>
        <source>The SAR image {name} is {w} x {h} pixels but the metadata describes {mw} x {mh}: they do not belong together.</source>
        <translation>Das SAR-Bild {name} hat {w} x {h} Pixel, die Metadaten beschreiben aber {mw} x {mh}: Sie gehören nicht zusammen.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="153"/>
        <source>Column of the product where the outputs&apos; pixel grid starts (px)</source>
        <translation>Spalte des Produkts, an der das Pixelgitter der Ausgaben beginnt (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="154"/>
        <source>Row of the product where the outputs&apos; pixel grid starts (px)</source>
        <translation>Zeile des Produkts, an der das Pixelgitter der Ausgaben beginnt (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="214"/>
        <source>the product&apos;s</source>
        <translation>das des Produkts</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="218"/>
        <source>the window&apos;s: its pixel (0, 0) is the product&apos;s pixel ({c}, {r}); {w} x {h} px</source>
        <translation>das des Bildausschnitts: Sein Pixel (0, 0) ist das Pixel ({c}, {r}) des Produkts; {w} x {h} px</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="220"/>
        <source>Pixel grid of the RPC and the VRT: {}</source>
        <translation>Pixelgitter des RPC und des VRT: {}</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="66"/>
        <source>Builds the rigorous range-Doppler model of a SAR image from its product metadata (orbit state vectors, azimuth times, range sampling) and fits a terrain-independent 3rd-order RPC to it: a grid of virtual control points (Fit grid size x Fit grid size image points at Height layers heights over the height range) is localised through the rigorous model, and the 78 RPC coefficients are estimated by least squares with Tikhonov regularisation (weight chosen by generalised cross-validation). The RPC is checked on a separate grid offset by half a cell, never used in the fit; the report gives RMS, STD and maximum of the row and column residuals in pixels and metres. An RPC whose check grid misses the rigorous model by more than Largest check-grid residual (MAX_CHECK_ERROR_PX, default 0.1 px) is not written: the error says why and which Image window fits.

SAR product metadata (SAR_METADATA): Sentinel-1 SAFE (folder, manifest.safe or annotation XML; stripmap SLC and GRD), TerraSAR-X/TanDEM-X/PAZ level-1b XML, a SICD (versions 1.1-1.5: the NITF as Umbra, Capella and ICEYE deliver it, or the SICD XML beside its image; SICD Volume 3&apos;s projection), or the plugin&apos;s generic SAR JSON (written by the scene simulator). A SICD image&apos;s rows are range and its columns azimuth, as the file stores them; the RPC and the VRT keep that pixel grid.

Heights are ellipsoidal metres: give Lowest height and Highest height (HEIGHT_MIN, HEIGHT_MAX), or a DEM whose heights under the image, plus Margin around the DEM&apos;s heights (DEM_MARGIN), set the range. Vertical datum of the DEM (DEM_DATUM): auto (what the file declares; a DEM that declares nothing is taken as EGM96, as SRTM), ellipsoid, egm96, egm2008 (the Copernicus DEM).

Image window (WINDOW, col_off,row_off,width,height in pixels of the product; a fractional window is widened to whole pixels) fits part of the scene only, e.g. one polynomial set of an IW GRD. The window then becomes the image: every output is in the window&apos;s own pixel grid, whose pixel (0, 0) is the product&apos;s pixel (col_off, row_off). The RPC file has its LINE_OFF and SAMP_OFF moved by the window&apos;s offsets, and SAR image with the RPC (OUTPUT_RASTER) is a VRT of the window only (width x height pixels), its metadata recording the window (SARSTEREO_WINDOW) and the source raster (SARSTEREO_WINDOW_SOURCE); the block adjustment, epipolar curves, the point cloud and the plugin&apos;s tools take it as the image, and pixel coordinates read in it (tie points, residuals) are the window&apos;s. Results WINDOW_COL_OFF and WINDOW_ROW_OFF give the offsets (0 without a window). With the SAR image (SAR_RASTER: the measurement raster of the product, whose size must match the metadata), SAR image with the RPC (OUTPUT_RASTER) is a VRT of the image (or its window) carrying the RPC, which GDAL, gdalwarp -rpc and QGIS use directly (GCPs of the raster, such as a Sentinel-1 geolocation grid, are left out of the VRT so that the RPC is what GDAL and QGIS use).</source>
        <translation>Baut das strenge Range-Doppler-Modell eines SAR-Bildes aus seinen Produktmetadaten (Bahn-Zustandsvektoren, Azimutzeiten, Entfernungsabtastung) und passt ihm einen geländeunabhängigen RPC 3. Ordnung an: Ein Gitter virtueller Passpunkte (Größe des Anpassungsgitters x Größe des Anpassungsgitters Bildpunkte in Höhenschichten des Anpassungsgitters Höhen über den Höhenbereich) wird mit dem strengen Modell lokalisiert, und die 78 RPC-Koeffizienten werden nach kleinsten Quadraten mit Tikhonov-Regularisierung geschätzt (Gewicht nach verallgemeinerter Kreuzvalidierung). Der RPC wird an einem eigenen, um eine halbe Zelle versetzten Gitter geprüft, das nie in die Anpassung eingeht; der Bericht gibt RMS, STD und Maximum der Zeilen- und Spaltenresiduen in Pixeln und Metern. Ein RPC, dessen Kontrollgitter das strenge Modell um mehr als Größtes zulässiges Residuum des Kontrollgitters (MAX_CHECK_ERROR_PX, Vorgabe 0,1 px) verfehlt, wird nicht geschrieben: Die Fehlermeldung sagt, warum, und welcher Bildausschnitt passt.

SAR-Produktmetadaten (SAR_METADATA): Sentinel-1 SAFE (Ordner, manifest.safe oder Annotations-XML; Stripmap-SLC und GRD), TerraSAR-X/TanDEM-X/PAZ Level-1b-XML, ein SICD (Versionen 1.1-1.5: das NITF, wie Umbra, Capella und ICEYE es liefern, oder das SICD-XML neben seinem Bild; die Projektion aus SICD Volume 3) oder das generische SAR-JSON des Plugins (vom Szenensimulator geschrieben). Die Zeilen eines SICD-Bildes sind Entfernung, seine Spalten Azimut, wie die Datei sie speichert; RPC und VRT behalten dieses Pixelraster.

Höhen sind ellipsoidische Meter: Geben Sie Niedrigste Höhe und Größte Höhe an (HEIGHT_MIN, HEIGHT_MAX), oder ein DGM, dessen Höhen unter dem Bild zuzüglich Zuschlag zu den Höhen des DGM (DEM_MARGIN) den Bereich festlegen. Höhenbezug des DGM (DEM_DATUM): auto (was die Datei angibt; ein DGM ohne Angabe gilt als EGM96, wie SRTM), ellipsoid, egm96, egm2008 (das Copernicus-DGM).

Bildausschnitt (WINDOW, col_off,row_off,width,height in Pixeln des Produkts; ein Ausschnitt mit gebrochenen Werten wird auf ganze Pixel erweitert) passt nur einen Teil der Szene an, z. B. einen Polynomsatz eines IW-GRD. Der Ausschnitt wird dann zum Bild: Jede Ausgabe liegt im eigenen Pixelgitter des Ausschnitts, dessen Pixel (0, 0) das Pixel (col_off, row_off) des Produkts ist. In der RPC-Datei sind LINE_OFF und SAMP_OFF um die Versätze des Ausschnitts verschoben, und SAR-Bild mit RPC (OUTPUT_RASTER) ist ein VRT nur des Ausschnitts (width x height Pixel), dessen Metadaten den Ausschnitt (SARSTEREO_WINDOW) und das Quellraster (SARSTEREO_WINDOW_SOURCE) festhalten; Blockausgleichung, Epipolarkurven, Punktwolke und die Werkzeuge des Plugins verwenden es als Bild, und darin gelesene Pixelkoordinaten (Verknüpfungspunkte, Residuen) beziehen sich auf den Ausschnitt. Die Ergebnisse WINDOW_COL_OFF und WINDOW_ROW_OFF geben die Versätze an (0 ohne Ausschnitt). Mit dem SAR-Bild (SAR_RASTER: das Messraster des Produkts, dessen Größe zu den Metadaten passen muss) ist SAR-Bild mit RPC (OUTPUT_RASTER) ein VRT des Bildes (oder seines Ausschnitts) mit dem RPC, das GDAL, gdalwarp -rpc und QGIS direkt verwenden (GCPs des Rasters, etwa ein Sentinel-1-Geolokalisierungsgitter, werden nicht in das VRT übernommen, damit GDAL und QGIS den RPC verwenden).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="102"/>
        <source>SAR product metadata (SAFE folder or manifest.safe, annotation XML, TerraSAR-X XML, SICD NITF or XML, generic JSON)</source>
        <translation>SAR-Produktmetadaten (SAFE-Ordner oder manifest.safe, Annotations-XML, TerraSAR-X-XML, SICD-NITF oder -XML, generisches JSON)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sar_rpc.py" line="102"/>
        <source>SAR metadata (manifest.safe *.xml *.XML *.json *.nitf *.ntf *.NTF);;All files (*)</source>
        <translation>SAR-Metadaten (manifest.safe *.xml *.XML *.json *.nitf *.ntf *.NTF);;Alle Dateien (*)</translation>
    </message>
</context>
<context>
    <name>SarStereoAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="103"/>
        <source>This algorithm needs the Python package(s) {names}, which QGIS&apos;s Python does not have. Install them with: {command} and restart QGIS.</source>
        <translation>Dieser Algorithmus benötigt die Python-Pakete {names}, die im Python von QGIS fehlen. Installieren Sie sie mit: {command} und starten Sie QGIS neu.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="119"/>
        <source>Cancelled: no output was written.</source>
        <translation>Abgebrochen: Es wurde keine Ausgabe geschrieben.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="37"/>
        <source>Sensor models</source>
        <translation>Sensormodelle</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="40"/>
        <source>Simulation</source>
        <translation>Simulation</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="41"/>
        <source>Stereo geometry</source>
        <translation>Stereogeometrie</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="42"/>
        <source>Utilities</source>
        <translation>Werkzeuge</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="128"/>
        <source>Unexpected error ({kind}: {message}). This is a bug; please report it with the algorithm&apos;s log.</source>
        <translation>Unerwarteter Fehler ({kind}: {message}). Das ist ein Programmfehler; bitte melden Sie ihn mit dem Protokoll des Algorithmus.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="38"/>
        <source>Dense matching</source>
        <translation>Dichte Bildzuordnung</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="39"/>
        <source>Accuracy assessment</source>
        <translation>Genauigkeitsbewertung</translation>
    </message>
</context>
<context>
    <name>SarStereoLayers</name>
    <message>
        <location filename="../processing_provider/layers.py" line="28"/>
        <source>The layer {name} is read by the {provider} provider, not from a file GDAL opens; save it as a GeoTIFF first.</source>
        <translation>Der Layer {name} wird vom Anbieter {provider} gelesen, nicht aus einer Datei, die GDAL öffnet; speichern Sie ihn zuerst als GeoTIFF.</translation>
    </message>
    <message>
        <location filename="../processing_provider/layers.py" line="30"/>
        <source>Point {id}: {c}/{r} are not numbers.</source>
        <translation>Punkt {id}: {c}/{r} sind keine Zahlen.</translation>
    </message>
    <message>
        <location filename="../processing_provider/layers.py" line="31"/>
        <source>Point {id} has no point geometry, and the {what} have no pixel fields (they have {have}).</source>
        <translation>Punkt {id} hat keine Punktgeometrie, und die {what} haben keine Pixelfelder (vorhanden: {have}).</translation>
    </message>
    <message>
        <location filename="../processing_provider/layers.py" line="33"/>
        <source>none</source>
        <translation>keine</translation>
    </message>
    <message>
        <location filename="../processing_provider/layers.py" line="34"/>
        <source>The {what} table is empty.</source>
        <translation>Die Tabelle der {what} ist leer.</translation>
    </message>
    <message>
        <location filename="../processing_provider/layers.py" line="35"/>
        <source>fields {c}/{r}</source>
        <translation>Feldern {c}/{r}</translation>
    </message>
    <message>
        <location filename="../processing_provider/layers.py" line="36"/>
        <source>point geometries ({})</source>
        <translation>Punktgeometrien ({})</translation>
    </message>
</context>
<context>
    <name>SarStereoParameters</name>
    <message>
        <location filename="../processing_provider/algorithms/params.py" line="23"/>
        <source>The {what} could not be read.</source>
        <translation>Die Eingabe „{what}“ konnte nicht gelesen werden.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/params.py" line="24"/>
        <source>The {what} lacks the field(s) {missing}; it has {have}. Name the columns {need}.</source>
        <translation>In „{what}“ fehlen die Felder {missing}; vorhanden sind {have}. Benennen Sie die Spalten {need}.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/params.py" line="26"/>
        <source>Row {row} of the {what}: {field} = {value!r} is not a number.</source>
        <translation>Zeile {row} von „{what}“: {field} = {value!r} ist keine Zahl.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/params.py" line="27"/>
        <source>The {what} is empty.</source>
        <translation>„{what}“ ist leer.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/params.py" line="28"/>
        <source>Row {row} of the {what} has no value in field {field}.</source>
        <translation>Zeile {row} von „{what}“ hat keinen Wert im Feld {field}.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/params.py" line="29"/>
        <source>Row {row} of the {what}: {field} = {value!r} is neither yes/no, true/false nor 1/0.</source>
        <translation>Zeile {row} von „{what}“: {field} = {value!r} ist weder yes/no noch true/false noch 1/0.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/params.py" line="31"/>
        <source>The area of interest (AOI) is empty.</source>
        <translation>Das Interessengebiet (AOI) ist leer.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/params.py" line="32"/>
        <source>WINDOW = {w!r} is not col_off,row_off,width,height (four numbers in reference pixels).</source>
        <translation>WINDOW = {w!r} ist nicht col_off,row_off,Breite,Höhe (vier Zahlen in Referenzpixeln).</translation>
    </message>
</context>
<context>
    <name>SarStereoPointClouds</name>
    <message>
        <location filename="../processing_provider/algorithms/point_cloud_accuracy.py" line="34"/>
        <source>Point clouds ({patterns});;All files (*.*)</source>
        <translation>Punktwolken ({patterns});;Alle Dateien (*.*)</translation>
    </message>
</context>
<context>
    <name>SarStereoProvider</name>
    <message>
        <location filename="../processing_provider/provider.py" line="61"/>
        <source>SAR-Optical Stereo</source>
        <translation>SAR-Optik-Stereo</translation>
    </message>
    <message>
        <location filename="../processing_provider/provider.py" line="64"/>
        <source>SAR-Optical Stereo {version}</source>
        <translation>SAR-Optik-Stereo {version}</translation>
    </message>
    <message>
        <location filename="../processing_provider/provider.py" line="81"/>
        <source>Could not load the model {path}</source>
        <translation>Das Modell {path} konnte nicht geladen werden</translation>
    </message>
    <message>
        <location filename="../processing_provider/provider.py" line="20"/>
        <source>SAR-optical stereo: point cloud from a SAR and an optical image</source>
        <translation>SAR-Optik-Stereo: Punktwolke aus einem SAR- und einem optischen Bild</translation>
    </message>
</context>
<context>
    <name>SgmPointCloudAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="130"/>
        <source>SGM point cloud (dense matching along epipolar curves)</source>
        <translation>SGM-Punktwolke (dichte Bildzuordnung entlang der Epipolarkurven)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="203"/>
        <source>Reference image (with RPC)</source>
        <translation>Referenzbild (mit RPC)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="205"/>
        <source>Target image (with RPC)</source>
        <translation>Zielbild (mit RPC)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="206"/>
        <source>Lowest height (m, ellipsoidal)</source>
        <translation>Niedrigste Höhe (m, ellipsoidisch)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="208"/>
        <source>Highest height (m, ellipsoidal)</source>
        <translation>Größte Höhe (m, ellipsoidisch)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="210"/>
        <source>DEM (instead of the heights)</source>
        <translation>DGM (statt der Höhen)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="212"/>
        <source>Vertical datum of the DEM</source>
        <translation>Höhenbezug des DGM</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="213"/>
        <source>DEM margin (+- m)</source>
        <translation>Zuschlag zum DGM (+- m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="215"/>
        <source>Window (col_off,row_off,width,height in reference pixels)</source>
        <translation>Bildausschnitt (col_off,row_off,width,height in Referenzpixeln)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="217"/>
        <source>Area of interest</source>
        <translation>Untersuchungsgebiet</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="218"/>
        <source>Grid spacing (m; 0 = the reference&apos;s pixels)</source>
        <translation>Gitterweite (m; 0 = die Pixel des Referenzbildes)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="222"/>
        <source>Matching cost</source>
        <translation>Zuordnungskosten</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="223"/>
        <source>Weight of MI in the weighted cost (0..1)</source>
        <translation>Gewicht von MI in den gewichteten Kosten (0..1)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="227"/>
        <source>Aggregation paths</source>
        <translation>Aggregationspfade</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="230"/>
        <source>Small penalty P1 (cost units 0..63; empty = default)</source>
        <translation>Kleiner Strafterm P1 (Kosteneinheiten 0..63; leer = Vorgabe)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="237"/>
        <source>Left-right check</source>
        <translation>Links-Rechts-Prüfung</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="239"/>
        <source>Left-right threshold (height steps)</source>
        <translation>Schwelle der Links-Rechts-Prüfung (Höhenschritte)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="241"/>
        <source>Sub-pixel refinement</source>
        <translation>Subpixel-Verfeinerung</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="242"/>
        <source>Minimum region size (px; 0 = keep all)</source>
        <translation>Mindestgröße der Regionen (px; 0 = alle behalten)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="244"/>
        <source>Output CRS (empty = UTM zone)</source>
        <translation>Ausgabe-KBS (leer = UTM-Zone)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="248"/>
        <source>DSM resolution (CRS units; empty = grid spacing)</source>
        <translation>DOM-Auflösung (KBS-Einheiten; leer = Gitterweite)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="250"/>
        <source>Fill DSM holes up to (cells; 0 = none)</source>
        <translation>DOM-Lücken füllen bis (Zellen; 0 = keine)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="252"/>
        <source>Memory limit per tile (MB)</source>
        <translation>Speichergrenze je Kachel (MB)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="254"/>
        <source>Dask scheduler address (empty = run in QGIS)</source>
        <translation>Adresse des Dask-Schedulers (leer = in QGIS ausführen)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="256"/>
        <source>Point cloud (LAS)</source>
        <translation>Punktwolke (LAS)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="260"/>
        <source>DSM</source>
        <translation>DOM</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="262"/>
        <source>Height map in reference geometry</source>
        <translation>Höhenkarte in Referenzgeometrie</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="264"/>
        <source>Points (GeoPackage PointZ)</source>
        <translation>Punkte (GeoPackage PointZ)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="267"/>
        <source>Number of points</source>
        <translation>Anzahl der Punkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="268"/>
        <source>Fraction of reference pixels with a height</source>
        <translation>Anteil der Referenzpixel mit Höhe</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="280"/>
        <source>Give either a DEM (with DEM_MARGIN) or HEIGHT_MIN and HEIGHT_MAX, not both.</source>
        <translation>Geben Sie entweder ein DGM (mit DEM_MARGIN) oder HEIGHT_MIN und HEIGHT_MAX an, nicht beides.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="287"/>
        <source>No height range: give HEIGHT_MIN and HEIGHT_MAX (m, ellipsoidal), or a DEM with DEM_MARGIN.</source>
        <translation>Kein Höhenbereich: Geben Sie HEIGHT_MIN und HEIGHT_MAX (m, ellipsoidisch) oder ein DGM mit DEM_MARGIN an.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="322"/>
        <source>OUTPUT_CRS {crs} is geographic; the point cloud needs a projected CRS in metres (leave it empty for the scene&apos;s UTM zone).</source>
        <translation>OUTPUT_CRS {crs} ist geografisch; die Punktwolke braucht ein projiziertes KBS in Metern (leer lassen für die UTM-Zone der Szene).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="332"/>
        <source>Give both the reference and the target image.</source>
        <translation>Geben Sie das Referenz- und das Zielbild an.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="352"/>
        <source>{name} = {path}: give a {kind} file name.</source>
        <translation>{name} = {path}: Geben Sie einen Dateinamen mit der Endung {kind} an.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="355"/>
        <source>No output asked for: give OUTPUT_LAS, OUTPUT_DSM, OUTPUT_HEIGHT or OUTPUT_POINTS.</source>
        <translation>Keine Ausgabe angefordert: Geben Sie OUTPUT_LAS, OUTPUT_DSM, OUTPUT_HEIGHT oder OUTPUT_POINTS an.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="432"/>
        <source>This QGIS has no PDAL provider, so the LAS cannot be shown as a point cloud layer; the points are also written as a GeoPackage layer ({path}) and added to the map.</source>
        <translation>Dieses QGIS hat keinen PDAL-Provider, daher lässt sich die LAS-Datei nicht als Punktwolkenlayer anzeigen; die Punkte werden zusätzlich als GeoPackage-Layer ({path}) geschrieben und der Karte hinzugefügt.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="372"/>
        <source>Grid {w} x {h} (step {s:g} reference px) from ({c0:g}, {r0:g}); {n} heights {lo:.1f}..{hi:.1f} m every {dh:.3f} m; {t} tile(s) of at most {ts} px + {ov} px overlap, about {mb:.0f} MB each.</source>
        <translation>Gitter {w} x {h} (Schritt {s:g} Referenzpixel) ab ({c0:g}, {r0:g}); {n} Höhen {lo:.1f}..{hi:.1f} m alle {dh:.3f} m; {t} Kachel(n) von höchstens {ts} px + {ov} px Überlappung, je etwa {mb:.0f} MB.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="428"/>
        <source>DSM: {res:g} m cells, {f:.1f} % of them with points.</source>
        <translation>DOM: Zellen von {res:g} m, {f:.1f} % davon mit Punkten.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="225"/>
        <source>Census window (px: 3, 5 or 7)</source>
        <translation>Census-Fenster (px: 3, 5 oder 7)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="295"/>
        <source>CENSUS_WINDOW = {n}: the Census window is 3, 5 or 7 px (odd, and its n x n - 1 comparisons must fit 64 bits).</source>
        <translation>CENSUS_WINDOW = {n}: Das Census-Fenster ist 3, 5 oder 7 px groß (ungerade, und seine n x n - 1 Vergleiche müssen in 64 Bit passen).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="256"/>
        <source>LAS files (*.las);;LAZ files (*.laz)</source>
        <translation>LAS-Dateien (*.las);;LAZ-Dateien (*.laz)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="232"/>
        <source>Large penalty P2 (cost units 0..192; empty = default)</source>
        <translation>Großer Strafterm P2 (Kosteneinheiten 0..192; leer = Vorgabe)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="234"/>
        <source>P2 adaptation to the reference&apos;s gradient (0 = constant P2; empty = 0.3)</source>
        <translation>Anpassung von P2 an den Gradienten des Referenzbildes (0 = konstantes P2; leer = 0,3)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="246"/>
        <source>Output vertical datum (heights)</source>
        <translation>Höhenbezug der Ausgabe (Höhen)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="270"/>
        <source>Fraction of the heights at the ends of their range (outer 5 % each)</source>
        <translation>Anteil der Höhen an den Enden ihres Bereichs (je die äußeren 5 %)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="379"/>
        <source>Left-right check: LR_THRESHOLD {t:g} height step(s) = {m:.3f} m, the same everywhere in the window.</source>
        <translation>Links-Rechts-Prüfung: LR_THRESHOLD {t:g} Höhenschritt(e) = {m:.3f} m, überall im Bildausschnitt gleich.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="408"/>
        <source>{n} points ({v:.1f} % of the reference pixels with data) in {crs}; heights {z1:.1f}..{z99:.1f} m (1..99 %, {datum}); matching {tm:.1f} s, in all {tt:.1f} s; geometry interpolation within {e:.4f} px.</source>
        <translation>{n} Punkte ({v:.1f} % der Referenzpixel mit Daten) in {crs}; Höhen {z1:.1f}..{z99:.1f} m (1..99 %, {datum}); Zuordnung {tm:.1f} s, insgesamt {tt:.1f} s; Geometrie-Interpolation auf {e:.4f} px genau.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="416"/>
        <source>the DEM +- DEM_MARGIN</source>
        <translation>das DGM +- DEM_MARGIN</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="416"/>
        <source>HEIGHT_MIN..HEIGHT_MAX = {lo:g}..{hi:g} m</source>
        <translation>den Bereich HEIGHT_MIN..HEIGHT_MAX = {lo:g}..{hi:g} m</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="418"/>
        <source>The heights suggest that the range misses the terrain: {share:.1f} % of them lie in the outer 5 % of their pixel&apos;s height range at either end (an even spread would put {even:.1f} % there; with the terrain inside the range it is far less), and {valid:.1f} % of the pixels kept a height. These heights are probably wrong. Check {span}: widen it around the terrain (inside both RPCs&apos; validity), or give a DEM in the right vertical datum.</source>
        <translation>Die Höhen deuten darauf hin, dass der Bereich das Gelände verfehlt: {share:.1f} % von ihnen liegen in den äußeren 5 % des Höhenbereichs ihres Pixels an einem der beiden Enden (eine gleichmäßige Verteilung brächte {even:.1f} % dorthin; liegt das Gelände im Bereich, sind es weit weniger), und {valid:.1f} % der Pixel haben eine Höhe behalten. Diese Höhen sind wahrscheinlich falsch. Prüfen Sie {span}: Erweitern Sie den Bereich um das Gelände herum (innerhalb des Gültigkeitsbereichs beider RPCs) oder geben Sie ein DGM im richtigen Höhenbezug an.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="472"/>
        <source>points</source>
        <translation>Punkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="447"/>
        <source>Heights of the point cloud, DSM and points: WGS84 ellipsoidal heights (the LAS CRS is 3-D, its third axis the ellipsoidal height).</source>
        <translation>Höhen von Punktwolke, DOM und Punkten: ellipsoidische Höhen über WGS84 (das LAS-KBS ist dreidimensional, seine dritte Achse ist die ellipsoidische Höhe).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="449"/>
        <source>Heights of the point cloud, DSM and points: {name}, converted from the ellipsoidal heights through PROJ&apos;s geoid grid (their CRS is compound with {vertical}); the height map stays ellipsoidal.</source>
        <translation>Höhen von Punktwolke, DOM und Punkten: {name}, aus den ellipsoidischen Höhen über das Geoidgitter von PROJ umgerechnet (ihr KBS ist mit {vertical} zusammengesetzt); die Höhenkarte bleibt ellipsoidisch.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="469"/>
        <source>point cloud</source>
        <translation>Punktwolke</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="133"/>
        <source>Dense matching of a Reference image (REFERENCE_RASTER) against a Target image (TARGET_RASTER), both with RPCs (usually the SAR RPC VRT of sarstereo:sarrpc as the reference and the corrected optical VRT of sarstereo:blockadjustment as the target), without normal images: each reference pixel is matched over height hypotheses along its epipolar curve (the target position of every pixel and height comes from the RPC chain, interpolated to &lt;= 0.02 px), one target pixel apart, by semi-global matching; the winning hypothesis is the pixel&apos;s height.

Heights: Lowest and Highest height (HEIGHT_MIN, HEIGHT_MAX; m, WGS84 ellipsoidal) for every pixel, or a DEM (DEM, its Vertical datum DEM_DATUM: auto, ellipsoid, egm96 or egm2008) +- DEM margin (DEM_MARGIN, m, default 20 as in the paper) per pixel. Both must lie inside both RPCs&apos; height validity. Where: the whole reference image, a Window (WINDOW: col_off,row_off,width,height in reference pixels) or an Area of interest (AOI, an extent in any CRS, mapped into the reference through its RPC). Grid spacing (GRID_SPACING, m; 0 = the reference&apos;s own pixels) matches on a coarser grid (the paper used 1 m); heights and points stay exact in the original geometry.

Matching: Cost (COST): census (Census transform, Hamming distance; Census window CENSUS_WINDOW, px, 3, 5 or 7, default 7: the codes have 64 bits), mi (hierarchical mutual information: for very different radiometry) or weighted (ALPHA x MI + (1 - ALPHA) x Census; ALPHA 0..1); Paths (PATHS: 16 or 8 aggregation directions); Hierarchy levels (LEVELS, 1 = none; each level halves the grid and narrows the next one&apos;s heights); Small and large penalty (P1, P2, on the cost scale 0..63, P2 at most 192; empty = the engine&apos;s defaults: census 30 and 120, mi and weighted 20 and 80); P2 adaptation (P2_GAMMA, default 0.3, a fraction of the reference&apos;s robust grey range): P2 is lowered across the reference&apos;s edges, P2 / (1 + |dI| / P2_GAMMA), never below P1 + 1, whether P2 is given or not; 0 keeps P2 constant; Left-right check (LR_CHECK) with its threshold (LR_THRESHOLD, in height steps; the log gives a step in metres, the same over the whole window, and its length in target pixels): the same sweep in the target&apos;s geometry must agree; Sub-pixel refinement (SUBPIXEL: parabola, equiangular or none); Minimum region size (MIN_REGION_SIZE, px; 0 = keep all) removes small islands of heights. For SAR-optical pairs use COST=mi with LEVELS=3, P1=30, P2=192 (on the sample scene: median height error 1.1 m, against 13 m with census, which suits optical pairs).

Running: tiles with an overlap, each at most Memory limit (MEMORY_LIMIT_MB, MB, default 2048) by estimate; progress per tile, cancel between and inside tiles. With a Dask scheduler address (DASK_SCHEDULER, e.g. tcp://host:8786) the tiles run on that cluster (the workers need this plugin on their PYTHONPATH and dask/distributed installed); empty: in QGIS.

Outputs: Point cloud (OUTPUT_LAS, LAS 1.4, or LAZ where the name ends in .laz, in the Output CRS, OUTPUT_CRS, default the scene&apos;s UTM zone; z in m in the Output vertical datum, OUTPUT_VERTICAL_DATUM: ellipsoid (default, WGS84 ellipsoidal heights; the LAS CRS is 3-D with an ellipsoidal height axis), egm96 or egm2008 (geoid heights through PROJ&apos;s grid; the LAS CRS is compound with EGM96 height EPSG:5773 or EGM2008 height EPSG:3855, egm2008 needs us_nga_egm08_25.tif in PROJ&apos;s data folder); intensity from the reference; extra dimensions cost and target_intensity), DSM (OUTPUT_DSM, GeoTIFF in the same vertical datum, which its metadata and, for geoid heights, its CRS say, median height per cell of DSM resolution DSM_RESOLUTION in CRS units, default the matching grid&apos;s ground spacing; no-data where no point falls; DSM_FILL_HOLES fills holes of at most that many cells, default 0), Height map (OUTPUT_HEIGHT, float32 GeoTIFF in the reference&apos;s geometry with its RPC, no-data where no height; always ellipsoidal heights, as the RPCs take them), and optionally Points (OUTPUT_POINTS, GeoPackage PointZ, z in the output vertical datum). The DSM is added to the map; the LAS opens as a point cloud layer where QGIS has a PDAL provider, otherwise the GeoPackage layer is added. Results: N_POINTS, VALID_FRACTION (of the reference pixels that have data), RANGE_END_FRACTION (of the heights in the outer 5 % of their pixel&apos;s range at either end: where it exceeds 1.25 x an even spread&apos;s 10 %, or the heights spread as evenly as noise while fewer than half of the pixels kept one, the range probably misses the terrain and a warning says so).</source>
        <translation>Dichte Bildzuordnung eines Referenzbildes (REFERENCE_RASTER) mit einem Zielbild (TARGET_RASTER), beide mit RPCs (meist das SAR-RPC-VRT aus sarstereo:sarrpc als Referenz und das korrigierte optische VRT aus sarstereo:blockadjustment als Ziel), ohne Normalbilder: Jedes Referenzpixel wird über Höhenhypothesen entlang seiner Epipolarkurve zugeordnet (die Zielposition jedes Pixels in jeder Höhe liefert die RPC-Kette, auf &lt;= 0,02 px genau interpoliert), im Abstand von einem Zielpixel, mit Semi-Global Matching; die siegreiche Hypothese ist die Höhe des Pixels.

Höhen: Niedrigste und Größte Höhe (HEIGHT_MIN, HEIGHT_MAX; m, ellipsoidisch über WGS84) für jedes Pixel oder ein DGM (DEM, sein Höhenbezug DEM_DATUM: auto, ellipsoid, egm96 oder egm2008) +- Zuschlag zum DGM (DEM_MARGIN, m, Vorgabe 20 wie im Artikel) je Pixel. Beides muss im Höhen-Gültigkeitsbereich beider RPCs liegen. Bereich: das ganze Referenzbild, ein Bildausschnitt (WINDOW: col_off,row_off,width,height in Referenzpixeln) oder ein Untersuchungsgebiet (AOI, eine Ausdehnung in einem beliebigen KBS, über seinen RPC ins Referenzbild abgebildet). Gitterweite (GRID_SPACING, m; 0 = die eigenen Pixel des Referenzbildes) ordnet auf einem gröberen Gitter zu (der Artikel verwendete 1 m); Höhen und Punkte bleiben in der Originalgeometrie exakt.

Zuordnung: Zuordnungskosten (COST): census (Census-Transformation, Hamming-Distanz; Census-Fenster CENSUS_WINDOW, px, 3, 5 oder 7, Vorgabe 7: die Codes haben 64 Bit), mi (hierarchische Transinformation: für sehr unterschiedliche Radiometrie) oder weighted (ALPHA x MI + (1 - ALPHA) x Census; ALPHA 0..1); Aggregationspfade (PATHS: 16 oder 8 Aggregationsrichtungen); Hierarchiestufen (LEVELS, 1 = keine; jede Stufe halbiert das Gitter und grenzt die Höhen der nächsten ein); Kleiner und Großer Strafterm (P1, P2, auf der Kostenskala 0..63, P2 höchstens 192; leer = die Vorgaben des Rechenkerns: census 30 und 120, mi und weighted 20 und 80); Anpassung von P2 (P2_GAMMA, Vorgabe 0,3, ein Anteil des robusten Grauwertumfangs des Referenzbildes): P2 wird an Kanten des Referenzbildes abgesenkt, P2 / (1 + |dI| / P2_GAMMA), nie unter P1 + 1, ob P2 angegeben ist oder nicht; 0 hält P2 konstant; Links-Rechts-Prüfung (LR_CHECK) mit ihrer Schwelle (LR_THRESHOLD, in Höhenschritten; das Protokoll gibt einen Schritt in Metern an, im ganzen Bildausschnitt gleich, und seine Länge in Zielpixeln): Derselbe Durchlauf in der Geometrie des Zielbildes muss übereinstimmen; Subpixel-Verfeinerung (SUBPIXEL: parabola, equiangular oder none); Mindestgröße der Regionen (MIN_REGION_SIZE, px; 0 = alle behalten) entfernt kleine Höheninseln. Für SAR-Optik-Paare verwenden Sie COST=mi mit LEVELS=3, P1=30, P2=192 (in der Beispielszene: Median-Höhenfehler 1,1 m gegenüber 13 m mit census, das sich für optische Paare eignet).

Ausführung: Kacheln mit Überlappung, jede nach Schätzung höchstens so groß wie die Speichergrenze je Kachel (MEMORY_LIMIT_MB, MB, Vorgabe 2048); Fortschritt je Kachel, Abbruch zwischen und innerhalb der Kacheln. Mit einer Adresse des Dask-Schedulers (DASK_SCHEDULER, z. B. tcp://host:8786) laufen die Kacheln auf diesem Cluster (die Worker brauchen dieses Plugin in ihrem PYTHONPATH und ein installiertes dask/distributed); leer: in QGIS.

Ausgaben: Punktwolke (OUTPUT_LAS, LAS 1.4 oder LAZ, wenn der Name auf .laz endet, im Ausgabe-KBS, OUTPUT_CRS, Vorgabe die UTM-Zone der Szene; z in m im Höhenbezug der Ausgabe, OUTPUT_VERTICAL_DATUM: ellipsoid (Vorgabe, ellipsoidische Höhen über WGS84; das LAS-KBS ist dreidimensional mit einer ellipsoidischen Höhenachse), egm96 oder egm2008 (Geoidhöhen über das Gitter von PROJ; das LAS-KBS ist zusammengesetzt mit EGM96 height EPSG:5773 oder EGM2008 height EPSG:3855, egm2008 braucht us_nga_egm08_25.tif im Datenordner von PROJ); Intensität aus dem Referenzbild; Zusatzdimensionen cost und target_intensity), DOM (OUTPUT_DSM, GeoTIFF im selben Höhenbezug, den seine Metadaten und bei Geoidhöhen sein KBS angeben, Median der Höhen je Zelle der DOM-Auflösung DSM_RESOLUTION in KBS-Einheiten, Vorgabe die Bodenweite des Zuordnungsgitters; NoData, wo kein Punkt hineinfällt; DSM_FILL_HOLES füllt Lücken von höchstens so vielen Zellen, Vorgabe 0), Höhenkarte (OUTPUT_HEIGHT, float32-GeoTIFF in der Geometrie des Referenzbildes mit dessen RPC, NoData, wo keine Höhe vorliegt; stets ellipsoidische Höhen, wie die RPCs sie verwenden) und optional Punkte (OUTPUT_POINTS, GeoPackage PointZ, z im Höhenbezug der Ausgabe). Das DOM wird der Karte hinzugefügt; die LAS-Datei öffnet sich als Punktwolkenlayer, wenn QGIS einen PDAL-Provider hat, sonst wird der GeoPackage-Layer hinzugefügt. Ergebnisse: N_POINTS, VALID_FRACTION (Anteil an den Referenzpixeln, die Daten haben), RANGE_END_FRACTION (Anteil der Höhen in den äußeren 5 % des Bereichs ihres Pixels an einem der beiden Enden: Übersteigt er das 1,25-Fache der 10 % einer gleichmäßigen Verteilung oder verteilen sich die Höhen so gleichmäßig wie Rauschen, während weniger als die Hälfte der Pixel eine Höhe behalten hat, verfehlt der Bereich wahrscheinlich das Gelände, und eine Warnung weist darauf hin).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="184"/>
        <source>The outputs are written tile by tile as the tiles come: memory follows the tile, not the scene, and the LAS, under its temporary name (with .partial- in it) until the run ends, opens at any time as the cloud of the tiles done so far.</source>
        <translation>Die Ausgaben werden Kachel für Kachel geschrieben, sobald die Kacheln fertig sind: der Speicherbedarf richtet sich nach der Kachel, nicht nach der Szene, und das LAS lässt sich unter seinem vorläufigen Namen (mit .partial- darin) bis zum Ende des Laufs jederzeit als Punktwolke der bisher fertigen Kacheln öffnen.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="220"/>
        <source>Matched grid (whose pixels are matched)</source>
        <translation>Zuordnungsraster (wessen Pixel zugeordnet werden)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="193"/>
        <source>Matched grid (MATCH_GRID): whose pixels are matched: auto (default: the optical image of a SAR-optical pair, else the reference), reference or target (the roles swap; WINDOW and AOI still choose the ground, the height map and VALID_FRACTION follow the matched image). On the sample scene, with mutual information, the optical image&apos;s pixels gave 2.65 x the points within 1 m of the truth at a lower median error (0.97 against 1.08 m).</source>
        <translation>Zuordnungsraster (MATCH_GRID): wessen Pixel zugeordnet werden: auto (Standard: das optische Bild eines SAR-optischen Paars, sonst die Referenz), reference oder target (die Rollen werden getauscht; WINDOW und AOI wählen weiterhin das Gelände, die Höhenkarte und VALID_FRACTION folgen dem zugeordneten Bild). In der Beispielszene ergaben die Pixel des optischen Bildes mit Transinformation 2,65-mal so viele Punkte innerhalb 1 m der Wahrheit bei kleinerem Median des Fehlers (0,97 gegenüber 1,08 m).</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="383"/>
        <source>The pair holds a SAR image. Census compares SAR speckle with optical texture poorly: on the sample scene it gave a median height error of 13 m, mutual information (COST=mi LEVELS=3 P1=30 P2=192) 0.97 m. Consider those settings for SAR-optical pairs.</source>
        <translation>Das Paar enthält ein SAR-Bild. Census vergleicht SAR-Speckle schlecht mit optischer Textur: in der Beispielszene ergab es einen Median des Höhenfehlers von 13 m, Transinformation (COST=mi LEVELS=3 P1=30 P2=192) 0,97 m. Diese Einstellungen empfehlen sich für SAR-optische Paare.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="188"/>
        <source>Cost auto (the default): for a pair with a SAR image mi with LEVELS 3, P1 30 and P2 192 (where those are left empty), for other pairs census with LEVELS 1; the log says what it chose. On the sample scene (the optical image&apos;s pixels) that gave a median height error of 0.97 m, 51 % of the points within 1 m of the truth.</source>
        <translation>Kosten auto (Standard): für ein Paar mit einem SAR-Bild mi mit LEVELS 3, P1 30 und P2 192 (wo diese leer bleiben), für andere Paare census mit LEVELS 1; das Protokoll nennt die Wahl. In der Beispielszene (auf den Pixeln des optischen Bildes) ergab das einen Median des Höhenfehlers von 0,97 m, 51 % der Punkte innerhalb 1 m der Wahrheit.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/sgm_point_cloud.py" line="228"/>
        <source>Hierarchy levels (1 = none; empty = as COST=auto chooses, else 1)</source>
        <translation>Hierarchiestufen (1 = keine; leer = wie COST=auto wählt, sonst 1)</translation>
    </message>
</context>
<context>
    <name>SimulateSceneAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="73"/>
        <source>Simulate SAR-optical scene</source>
        <translation>SAR-Optik-Szene simulieren</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="113"/>
        <source>Random seed</source>
        <translation>Startwert des Zufallsgenerators</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="117"/>
        <source>SAR orbit pass</source>
        <translation>SAR-Überflugrichtung</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="118"/>
        <source>SAR look side</source>
        <translation>SAR-Blickseite</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="119"/>
        <source>SAR incidence angle at the scene centre (degrees)</source>
        <translation>SAR-Einfallswinkel in der Szenenmitte (Grad)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="122"/>
        <source>SAR pixel spacing, slant range and azimuth (m)</source>
        <translation>SAR-Pixelabstand, Schrägentfernung und Azimut (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="125"/>
        <source>SAR equivalent number of looks (0: no speckle)</source>
        <translation>Äquivalente Anzahl der SAR-Looks (0: kein Speckle)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="130"/>
        <source>Despeckle the SAR image (non-local means)</source>
        <translation>SAR-Bild entspeckeln (Non-Local-Means)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="134"/>
        <source>Optical off-nadir angle (degrees)</source>
        <translation>Optischer Off-Nadir-Winkel (Grad)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="137"/>
        <source>Azimuth of the optical satellite seen from the scene (degrees from north)</source>
        <translation>Azimut des optischen Satelliten von der Szene aus (Grad ab Nord)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="141"/>
        <source>Optical ground sample distance (m)</source>
        <translation>Optische Bodenauflösung (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="144"/>
        <source>Bias injected into the optical RPC, columns (px)</source>
        <translation>Bias im optischen RPC, Spalten (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="147"/>
        <source>Bias injected into the optical RPC, rows (px)</source>
        <translation>Bias im optischen RPC, Zeilen (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="150"/>
        <source>Tie point noise, standard deviation (optical px)</source>
        <translation>Rauschen der Verknüpfungspunkte, Standardabweichung (optische px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="153"/>
        <source>Tie point blunders</source>
        <translation>Grobe Fehler unter den Verknüpfungspunkten</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="156"/>
        <source>Output folder</source>
        <translation>Ausgabeordner</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="158"/>
        <source>SAR image (amplitude, slant range geometry)</source>
        <translation>SAR-Bild (Amplitude, Schrägentfernungsgeometrie)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="159"/>
        <source>SAR metadata (generic JSON)</source>
        <translation>SAR-Metadaten (generisches JSON)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="161"/>
        <source>Optical image with the delivered (biased) RPC</source>
        <translation>Optisches Bild mit dem gelieferten (verfälschten) RPC</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="162"/>
        <source>Optical image with the true RPC (VRT)</source>
        <translation>Optisches Bild mit dem wahren RPC (VRT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="163"/>
        <source>Truth DSM</source>
        <translation>Wahres DOM</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="163"/>
        <source>SRTM-like DEM (EGM96 heights)</source>
        <translation>SRTM-ähnliches DGM (EGM96-Höhen)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="164"/>
        <source>LiDAR-like reference cloud (LAS)</source>
        <translation>LiDAR-ähnliche Referenzpunktwolke (LAS)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="165"/>
        <source>Tie points (CSV)</source>
        <translation>Verknüpfungspunkte (CSV)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="165"/>
        <source>Truth (JSON)</source>
        <translation>Wahrheit (JSON)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="166"/>
        <source>Geometry report (HTML)</source>
        <translation>Geometriebericht (HTML)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="174"/>
        <source>Intersection angle of the lines of sight (degrees)</source>
        <translation>Schnittwinkel der Sichtstrahlen (Grad)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="175"/>
        <source>SAR parallax (px per m of height)</source>
        <translation>SAR-Parallaxe (px je Höhenmeter)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="176"/>
        <source>Optical parallax (px per m of height)</source>
        <translation>Optische Parallaxe (px je Höhenmeter)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="177"/>
        <source>Optical px per m along a SAR pixel&apos;s epipolar curve</source>
        <translation>Optische px je Meter entlang der Epipolarkurve eines SAR-Pixels</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="178"/>
        <source>Height precision for 0.5 px matching error (m)</source>
        <translation>Höhengenauigkeit bei 0,5 px Zuordnungsfehler (m)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="179"/>
        <source>Fraction of the scene both sensors see</source>
        <translation>Anteil der Szene, den beide Sensoren sehen</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="180"/>
        <source>Number of tie points</source>
        <translation>Anzahl der Verknüpfungspunkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="209"/>
        <source>SAR {sw} x {sh} px, optical {ow} x {oh} px; intersection angle {ang:.1f} deg; parallax {sp:.3f} SAR px/m, {op:.3f} optical px/m; height precision {hp:.2f} m for 0.5 px; both sensors see {jv:.0f} % of the scene; {n} tie points; {t:.1f} s</source>
        <translation>SAR {sw} x {sh} px, optisch {ow} x {oh} px; Schnittwinkel {ang:.1f} Grad; Parallaxe {sp:.3f} SAR-px/m, {op:.3f} optische px/m; Höhengenauigkeit {hp:.2f} m bei 0,5 px; beide Sensoren sehen {jv:.0f} % der Szene; {n} Verknüpfungspunkte; {t:.1f} s</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="115"/>
        <source>Your own DSM instead (projected CRS, metres)</source>
        <translation>Stattdessen Ihr eigenes DOM (projiziertes KBS, Meter)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="160"/>
        <source>SAR image with its RPC (VRT)</source>
        <translation>SAR-Bild mit seinem RPC (VRT)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="110"/>
        <source>Scene size (default: 1000 m x 1500 m; small: 200 m x 200 m; large: 4 km x 4 km)</source>
        <translation>Szenengröße (default: 1000 m x 1500 m; small: 200 m x 200 m; large: 4 km x 4 km)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="76"/>
        <source>Renders a SAR image and an optical image of one digital surface model through rigorous sensor models, with every truth known: a city DSM (terrain, streets, flat and gable-roofed buildings of 5-60 m, trees; deterministic for the Random seed, SEED) or Your own DSM (DSM: a projected raster in metres).

Scene size (PRESET): default (1000 m x 1500 m: SAR about 820 x 1690 px, optical about 1370 x 1700 px, 40 tie points; about 40 s), small (200 m x 200 m: about 190 x 250 and 275 x 260 px, 16 tie points; a few seconds) or large (4 km x 4 km on a 1 m DSM: SAR about 2830 x 4750 px, optical about 4880 x 4800 px, 60 tie points; about 1.5 min and 14 GB of memory: the scale test bed of the matching).

The SAR image is in slant-range geometry from a ~514 km sun-synchronous orbit: SAR orbit pass (SAR_PASS: descending or ascending), SAR look side (SAR_LOOK: right or left), incidence angle and pixel spacing as chosen; layover, foreshortening, shadow, double bounce, speckle with SAR equivalent number of looks (SAR_LOOKS). SAR radiometry (SAR_RADIOMETRY): basic (speckle on a mean backscatter per material) or vhr, closer to a VHR product (per-class texture, coherent point scatterers on roofs and facades, coherent double-bounce lines, a Hamming-weighted impulse response with correlated speckle; whole looks). Its metadata is written in the plugin's generic SAR JSON (sar.json), and sar_rpc.vrt is the SAR image with an RPC fitted to that model, as SAR RPC from product metadata (sarstereo:sarrpc) writes it. The optical pushbroom image (off-nadir angle, azimuth of the satellite seen from the scene, GSD as chosen; hidden surfaces removed, sun shading and cast shadows) has a vendor-like RPC fitted to the rigorous camera, into which the Bias injected into the optical RPC (BIAS_COL_PX, BIAS_ROW_PX, pixels) is added (optical_true.vrt carries the unbiased RPC).

Truth outputs: the DSM, tie points on roof corners (Tie point noise, TIE_POINT_NOISE_PX, on the optical coordinates; Tie point blunders, N_BLUNDERS, gross errors flagged only in truth.json), a LiDAR-like LAS cloud (~6 points per m²), an SRTM-like 30 m DEM (EGM96 heights), and a geometry report: intersection angle, parallax per metre of height, expected height precision, fraction of the scene both sensors see. Planning a real acquisition? Set the angles of the offered images and read the report.

Run from its dialog, it adds sar_rpc.vrt, optical.tif and dem.tif to the project: the epipolar and tie-point dock takes the pair and the DEM at once.</source>
        <translation>Rendert ein SAR-Bild und ein optisches Bild eines Oberflächenmodells mit strengen Sensormodellen, bei bekannter Wahrheit: ein Stadt-DOM (Gelände, Straßen, Flach- und Satteldachgebäude von 5-60 m, Bäume; bestimmt durch den Startwert des Zufallsgenerators, SEED) oder Ihr eigenes DOM (DSM: ein projiziertes Raster in Metern).

Szenengröße (PRESET): default (1000 m x 1500 m: SAR etwa 820 x 1690 px, optisch etwa 1370 x 1700 px, 40 Verknüpfungspunkte; etwa 40 s), small (200 m x 200 m: etwa 190 x 250 und 275 x 260 px, 16 Verknüpfungspunkte; wenige Sekunden) oder large (4 km x 4 km auf einem 1-m-DOM: SAR etwa 2830 x 4750 px, optisch etwa 4880 x 4800 px, 60 Verknüpfungspunkte; etwa 1,5 min und 14 GB Speicher: der Prüfstand der Zuordnung für große Szenen).

Das SAR-Bild liegt in Schrägentfernungsgeometrie aus einer sonnensynchronen Bahn in ~514 km Höhe: SAR-Überflugrichtung (SAR_PASS: descending oder ascending), SAR-Blickseite (SAR_LOOK: right oder left), Einfallswinkel und Pixelabstand nach Wahl; Layover, Verkürzung, Schatten, Doppelreflexion, Speckle mit Äquivalenter Anzahl der SAR-Looks (SAR_LOOKS). SAR-Radiometrie (SAR_RADIOMETRY): basic (Speckle auf einer mittleren Rückstreuung je Material) oder vhr, näher an einem VHR-Produkt (Textur je Klasse, kohärente Punktstreuer auf Dächern und Fassaden, kohärente Doppelreflexionslinien, eine Hamming-gewichtete Impulsantwort mit korreliertem Speckle; ganze Looks). Seine Metadaten werden im generischen SAR-JSON des Plugins geschrieben (sar.json), und sar_rpc.vrt ist das SAR-Bild mit einem an dieses Modell angepassten RPC, so wie SAR-RPC aus Produktmetadaten (sarstereo:sarrpc) ihn schreibt. Das optische Zeilenscanner-Bild (Off-Nadir-Winkel, Azimut des Satelliten von der Szene aus, Bodenauflösung nach Wahl; verdeckte Flächen entfernt, Sonnenschattierung und Schlagschatten) hat einen herstellerähnlichen RPC, an die strenge Kamera angepasst, dem der Bias im optischen RPC (BIAS_COL_PX, BIAS_ROW_PX, Pixel) hinzugefügt wird (optical_true.vrt trägt den unverfälschten RPC).

Wahrheitsausgaben: das DOM, Verknüpfungspunkte an Dachecken (Rauschen der Verknüpfungspunkte, TIE_POINT_NOISE_PX, auf den optischen Koordinaten; Grobe Fehler unter den Verknüpfungspunkten, N_BLUNDERS, nur in truth.json markiert), eine LiDAR-ähnliche LAS-Punktwolke (~6 Punkte je m²), ein SRTM-ähnliches 30-m-DGM (EGM96-Höhen) und ein Geometriebericht: Schnittwinkel, Parallaxe je Höhenmeter, erwartete Höhengenauigkeit, Anteil der Szene, den beide Sensoren sehen. Sie planen eine echte Aufnahme? Stellen Sie die Winkel der angebotenen Bilder ein und lesen Sie den Bericht.

Aus seinem Dialog gestartet, fügt der Algorithmus sar_rpc.vrt, optical.tif und dem.tif dem Projekt hinzu: Das Dock für Epipolarkurven und Verknüpfungspunkte übernimmt das Paar und das DGM sofort.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/simulate_scene.py" line="128"/>
        <source>SAR radiometry</source>
        <translation>SAR-Radiometrie</translation>
    </message>
</context>
<context>
    <name>TiePointController</name>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="72"/>
        <source>Along the epipolar curve a bias of the target image and a height error look alike, so the adjustment takes each point&apos;s height from elsewhere: its own h (typed into the table or loaded from a file), else the DEM (best for points on the ground), else the constant height.</source>
        <translation>Entlang der Epipolarkurve sind ein Bias des Zielbildes und ein Höhenfehler nicht zu unterscheiden; daher bezieht die Ausgleichung die Höhe jedes Punktes von außerhalb: sein eigenes h (in die Tabelle eingegeben oder aus einer Datei geladen), sonst das DGM (am besten für Punkte am Boden), sonst die konstante Höhe.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="150"/>
        <source>residuals</source>
        <translation>Residuen</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="189"/>
        <source>Click a point of the source image on the map: its epipolar curve and a suggested conjugate appear in the view below. Enter accepts the suggestion, a click in the view places the point by hand, Esc drops it. Select a row to see its curve: a click in the view then moves its target pixel, Del deletes it. Shift-click in the view: the curve back in the source image.</source>
        <translation>Klicken Sie in der Karte auf einen Punkt des Quellbildes: Seine Epipolarkurve und ein vorgeschlagener Gegenpunkt erscheinen in der Ansicht unten. Enter übernimmt den Vorschlag, ein Klick in die Ansicht setzt den Punkt von Hand, Esc verwirft ihn. Wählen Sie eine Zeile, um ihre Kurve zu sehen: Ein Klick in die Ansicht verschiebt dann ihr Zielpixel, Entf löscht sie. Umschalt-Klick in die Ansicht: die Kurve zurück im Quellbild.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="610"/>
        <source>Choose two images with sensor models first.</source>
        <translation>Wählen Sie zuerst zwei Bilder mit Sensormodellen.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="388"/>
        <source>The point cannot be transformed into the layer&apos;s coordinate reference system.</source>
        <translation>Der Punkt lässt sich nicht in das Koordinatenbezugssystem des Layers umrechnen.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="272"/>
        <source>The point ({col:.1f}, {row:.1f}) lies outside the source image ({w} x {h} px).</source>
        <translation>Der Punkt ({col:.1f}, {row:.1f}) liegt außerhalb des Quellbildes ({w} x {h} px).</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="285"/>
        <source>no epipolar curve: {detail}</source>
        <translation>keine Epipolarkurve: {detail}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="364"/>
        <source>No point to accept: click a point of the source image first.</source>
        <translation>Kein Punkt zum Übernehmen: Klicken Sie zuerst auf einen Punkt des Quellbildes.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="369"/>
        <source>Point {id} has no suggestion ({problem}); click its conjugate in the view below to place it by hand, or Esc to drop it.</source>
        <translation>Punkt {id} hat keinen Vorschlag ({problem}); klicken Sie in der Ansicht unten auf seinen Gegenpunkt, um ihn von Hand zu setzen, oder drücken Sie Esc, um ihn zu verwerfen.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="369"/>
        <source>none found</source>
        <translation>keiner gefunden</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="376"/>
        <source>Point {id}: the suggestion ({col:.2f}, {row:.2f}) accepted</source>
        <translation>Punkt {id}: Vorschlag ({col:.2f}, {row:.2f}) übernommen</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="382"/>
        <source>Click a point of the source image on the map first (or select a tie point in the table to move it).</source>
        <translation>Klicken Sie zuerst in der Karte auf einen Punkt des Quellbildes (oder wählen Sie einen Verknüpfungspunkt in der Tabelle, um ihn zu verschieben).</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="399"/>
        <source>Point {id} placed by hand at ({col:.2f}, {row:.2f})</source>
        <translation>Punkt {id} von Hand bei ({col:.2f}, {row:.2f}) gesetzt</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="410"/>
        <source>Point {id} moved to ({col:.2f}, {row:.2f})</source>
        <translation>Punkt {id} nach ({col:.2f}, {row:.2f}) verschoben</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="421"/>
        <source>Point {id} dropped. {ready}</source>
        <translation>Punkt {id} verworfen. {ready}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="440"/>
        <source>Point {id} selected (its curve is drawn): a click in the view below moves its target pixel, Del deletes it, Esc ends the selection.</source>
        <translation>Punkt {id} ausgewählt (seine Kurve ist eingezeichnet): Ein Klick in die Ansicht unten verschiebt sein Zielpixel, Entf löscht ihn, Esc beendet die Auswahl.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="459"/>
        <source>A pixel coordinate must be a number.</source>
        <translation>Eine Pixelkoordinate muss eine Zahl sein.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="481"/>
        <source>Deleted point(s) {ids}.</source>
        <translation>Punkt(e) {ids} gelöscht.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="507"/>
        <source>{source} does not fit in memory.</source>
        <translation>{source} passt nicht in den Arbeitsspeicher.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="512"/>
        <source>The DEM is not used: {problem}</source>
        <translation>Das DGM wird nicht verwendet: {problem}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="531"/>
        <source>the constant height {h:.1f} m</source>
        <translation>die konstante Höhe {h:.1f} m</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="532"/>
        <source>no constant height</source>
        <translation>keine konstante Höhe</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="534"/>
        <source>Points without h take their heights from {dem}, else {constant}.</source>
        <translation>Punkte ohne h erhalten ihre Höhen aus {dem}, sonst {constant}.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="539"/>
        <source>Points without h take {constant} (no DEM).</source>
        <translation>Punkte ohne h erhalten {constant} (kein DGM).</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="578"/>
        <source>Loaded {n} tie points from {path}; they are written to {store}.</source>
        <translation>{n} Verknüpfungspunkte aus {path} geladen; sie werden in {store} geschrieben.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="604"/>
        <source>Exported {n} tie points to {path}.</source>
        <translation>{n} Verknüpfungspunkte nach {path} exportiert.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="619"/>
        <source>The tie points are written to {path} from now on.</source>
        <translation>Die Verknüpfungspunkte werden ab jetzt in {path} geschrieben.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="631"/>
        <source>There is no tie point table.</source>
        <translation>Es gibt keine Verknüpfungspunkttabelle.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="686"/>
        <source>Adjustment: {error}</source>
        <translation>Ausgleichung: {error}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="689"/>
        <source>{model}: RMS {rms:.2f} px over {used} points.</source>
        <translation>{model}: RMS {rms:.2f} px über {used} Punkte.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="751"/>
        <source>{id}: {method} {score:.2f} · distinct {distinct:.2f} · Enter</source>
        <translation>{id}: {method} {score:.2f} · Eindeutigkeit {distinct:.2f} · Enter</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="808"/>
        <source>Point {id} at source pixel ({col:.1f}, {row:.1f})</source>
        <translation>Punkt {id} am Quellpixel ({col:.1f}, {row:.1f})</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="815"/>
        <source>{where}: no suggestion ({problem}). Click its conjugate in the view below to place it by hand, Esc drops it.</source>
        <translation>{where}: kein Vorschlag ({problem}). Klicken Sie in der Ansicht unten auf seinen Gegenpunkt, um ihn von Hand zu setzen; Esc verwirft ihn.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="817"/>
        <source>{where}: suggested conjugate ({col:.2f}, {row:.2f}) at {h:.1f} m, {method} {score:.3f}, distinctness {distinct:.2f} ({ms:.0f} ms). Enter accepts it, a click in the view below places the point by hand, Esc drops it.</source>
        <translation>{where}: vorgeschlagener Gegenpunkt ({col:.2f}, {row:.2f}) in {h:.1f} m Höhe, {method} {score:.3f}, Eindeutigkeit {distinct:.2f} ({ms:.0f} ms). Enter übernimmt ihn, ein Klick in die Ansicht unten setzt den Punkt von Hand, Esc verwirft ihn.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="829"/>
        <source>, on the curve at {h:.1f} m</source>
        <translation>, auf der Kurve in {h:.1f} m Höhe</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="831"/>
        <source> ({dist:.1f} px from it)</source>
        <translation> ({dist:.1f} px davon entfernt)</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="834"/>
        <source>; its height for the adjustment: its own h, {h:.1f} m.</source>
        <translation>; seine Höhe für die Ausgleichung: sein eigenes h, {h:.1f} m.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="836"/>
        <source>; its height for the adjustment: the DEM&apos;s, {h:.1f} m.</source>
        <translation>; seine Höhe für die Ausgleichung: die des DGM, {h:.1f} m.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="838"/>
        <source>; its height for the adjustment: the constant height, {h:.1f} m.</source>
        <translation>; seine Höhe für die Ausgleichung: die konstante Höhe, {h:.1f} m.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="840"/>
        <source>; it has no height (type its h into the table, or choose a DEM or a constant height).</source>
        <translation>; er hat keine Höhe (geben Sie sein h in die Tabelle ein oder wählen Sie ein DGM oder eine konstante Höhe).</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="812"/>
        <source>{where}: suggesting its conjugate along the curve... A click in the view below places the point by hand, Esc drops it.</source>
        <translation>{where}: der homologe Punkt wird entlang der Kurve gesucht ... Ein Klick in die Ansicht unten setzt den Punkt von Hand, Esc verwirft ihn.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="322"/>
        <source>The automatic tie points are still being found.</source>
        <translation>Die automatischen Verknüpfungspunkte werden noch gesucht.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="334"/>
        <source>Finding tie points automatically over the whole pair (a few seconds)...</source>
        <translation>Verknüpfungspunkte werden automatisch über das ganze Bildpaar gesucht (einige Sekunden) ...</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="340"/>
        <source>No automatic tie points: {problem}</source>
        <translation>Keine automatischen Verknüpfungspunkte: {problem}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/controller.py" line="353"/>
        <source>{n} tie points found automatically ({method}, {s:.1f} s; across the curves {across:+.2f} px); their heights for the adjustment: the DEM&apos;s, else the constant height. {summary}</source>
        <translation>{n} Verknüpfungspunkte automatisch gefunden ({method}, {s:.1f} s; quer zu den Kurven {across:+.2f} px); ihre Höhen für die Ausgleichung: die des DGM, sonst die konstante Höhe. {summary}</translation>
    </message>
</context>
<context>
    <name>TiePointPanel</name>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="94"/>
        <source>Adjustment model</source>
        <translation>Ausgleichungsmodell</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="99"/>
        <source>The correction of the target image&apos;s model: shift (2 coefficients), shift_drift (a shift and a drift with the image row, 4) or affine (6); computed again after every change</source>
        <translation>Die Korrektur des Modells des Zielbildes: shift (2 Koeffizienten), shift_drift (eine Verschiebung und eine Drift mit der Bildzeile, 4) oder affine (6); nach jeder Änderung neu berechnet</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="104"/>
        <source>Suggest by</source>
        <translation>Vorschlag nach</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="109"/>
        <source>How the suggested conjugate is scored along the epipolar curve: mutual information (mi), a descriptor of oriented gradients (cfog) or both</source>
        <translation>Wie der vorgeschlagene Gegenpunkt entlang der Epipolarkurve bewertet wird: Transinformation (Mutual Information, mi), ein Deskriptor orientierter Gradienten (cfog) oder beides (mi+cfog)</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="113"/>
        <source>window</source>
        <translation>Fenster</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="118"/>
        <source> px</source>
        <translation> Pixel</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="119"/>
        <source>Side of the source image&apos;s window compared along the curve (odd number of pixels)</source>
        <translation>Seitenlänge des Fensters im Quellbild, das entlang der Kurve verglichen wird (ungerade Pixelzahl)</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="127"/>
        <source>Heights of points without h:</source>
        <translation>Höhen der Punkte ohne h:</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="325"/>
        <source>DEM</source>
        <translation>DGM</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="135"/>
        <source>A DEM (a raster layer; its vertical datum as the file declares it, else EGM96) gives the heights of the points without h; empty: none. {why}</source>
        <translation>Ein DGM (ein Rasterlayer; sein Höhenbezug wie in der Datei angegeben, sonst EGM96) liefert die Höhen der Punkte ohne h; leer: keines. {why}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="140"/>
        <source>else</source>
        <translation>sonst</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="145"/>
        <source> m</source>
        <translation> Meter</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="148"/>
        <source>The constant height (m above the WGS84 ellipsoid) of the points with neither an h nor the DEM under them; at first the middle of the heights above. {why}</source>
        <translation>Die konstante Höhe (m über dem WGS84-Ellipsoid) der Punkte, die weder ein h noch das DGM unter sich haben; anfangs die Mitte des Höhenbereichs oben. {why}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="162"/>
        <source>ID</source>
        <translation>Nr.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="162"/>
        <source>The tie point&apos;s number</source>
        <translation>Die Nummer des Verknüpfungspunkts</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="163"/>
        <source>On</source>
        <translation>An</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="163"/>
        <source>Used by the adjustment (switched off points are kept)</source>
        <translation>Von der Ausgleichung verwendet (ausgeschaltete Punkte bleiben erhalten)</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="164"/>
        <source>Ref col</source>
        <translation>Ref.-Spalte</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="164"/>
        <source>Column in the reference (source) image, px</source>
        <translation>Spalte im Referenzbild (Quellbild), px</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="165"/>
        <source>Ref row</source>
        <translation>Ref.-Zeile</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="165"/>
        <source>Row in the reference (source) image, px</source>
        <translation>Zeile im Referenzbild (Quellbild), px</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="166"/>
        <source>Tgt col</source>
        <translation>Zielspalte</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="166"/>
        <source>Column in the target image, px</source>
        <translation>Spalte im Zielbild, px</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="167"/>
        <source>Tgt row</source>
        <translation>Zielzeile</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="167"/>
        <source>Row in the target image, px</source>
        <translation>Zeile im Zielbild, px</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="168"/>
        <source>h (m)</source>
        <translation>Höhe h (m)</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="168"/>
        <source>The point&apos;s own height, m above the WGS84 ellipsoid: typed in (double-click the cell) or loaded from a file; empty: the DEM&apos;s or the constant height is used. {why}</source>
        <translation>Die eigene Höhe des Punktes, m über dem WGS84-Ellipsoid: eingegeben (Doppelklick auf die Zelle) oder aus einer Datei geladen; leer: Die Höhe aus dem DGM oder die konstante Höhe wird verwendet. {why}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="174"/>
        <source>Res col</source>
        <translation>Res. Spalte</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="174"/>
        <source>Residual in the target image, columns (px): observed minus adjusted</source>
        <translation>Residuum im Zielbild, Spalten (px): beobachtet minus ausgeglichen</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="176"/>
        <source>Res row</source>
        <translation>Res. Zeile</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="176"/>
        <source>Residual in the target image, rows (px)</source>
        <translation>Residuum im Zielbild, Zeilen (px)</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="177"/>
        <source>Res (px)</source>
        <translation>Res. (px)</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="177"/>
        <source>Length of the residual, px of the target image</source>
        <translation>Länge des Residuums, in Pixeln des Zielbildes</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="178"/>
        <source>State</source>
        <translation>Status</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="178"/>
        <source>used, rejected (as an outlier) or off</source>
        <translation>verwendet, verworfen (als Ausreißer) oder aus</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="221"/>
        <source>Accept (Enter)</source>
        <translation>Übernehmen (Enter)</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="222"/>
        <source>Accept the suggested conjugate of the point clicked in the source image (Enter on a map does the same)</source>
        <translation>Den vorgeschlagenen Gegenpunkt des im Quellbild angeklickten Punktes übernehmen (Enter in einer Kartenansicht tut dasselbe)</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="224"/>
        <source>Delete</source>
        <translation>Löschen</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="225"/>
        <source>Delete the selected tie points (Del)</source>
        <translation>Die ausgewählten Verknüpfungspunkte löschen (Entf)</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="231"/>
        <source>Load…</source>
        <translation>Laden…</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="232"/>
        <source>Load tie points from a GeoPackage or a CSV file (fields ref_col, ref_row, tgt_col, tgt_row; id, enabled, h); they take the place of the table&apos;s points</source>
        <translation>Verknüpfungspunkte aus einem GeoPackage oder einer CSV-Datei laden (Felder ref_col, ref_row, tgt_col, tgt_row; id, enabled, h); sie ersetzen die Punkte der Tabelle</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="235"/>
        <source>Save as…</source>
        <translation>Speichern unter…</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="236"/>
        <source>Write the tie points to another GeoPackage and go on writing there</source>
        <translation>Die Verknüpfungspunkte in ein anderes GeoPackage schreiben und dort weiterschreiben</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="238"/>
        <source>Export CSV…</source>
        <translation>CSV exportieren…</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="239"/>
        <source>Write the tie points to a CSV file (with their ground points)</source>
        <translation>Die Verknüpfungspunkte in eine CSV-Datei schreiben (mit ihren Bodenpunkten)</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="240"/>
        <source>Run adjustment…</source>
        <translation>Ausgleichung starten…</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="241"/>
        <source>Open the Processing algorithm Block adjustment with these images, tie points, model and heights of the points without h (DEM, constant height): it writes the target image with the corrected RPC</source>
        <translation>Den Processing-Algorithmus Blockausgleichung mit diesen Bildern, Verknüpfungspunkten, dem Modell und den Höhen der Punkte ohne h (DGM, konstante Höhe) öffnen: Er schreibt das Zielbild mit dem korrigierten RPC</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="287"/>
        <source>placed: {how}</source>
        <translation>gesetzt: {how}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="289"/>
        <source>, score {score:.3f}</source>
        <translation>, Bewertung {score:.3f}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="303"/>
        <source>used</source>
        <translation>verwendet</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="303"/>
        <source>✗ rejected</source>
        <translation>✗ verworfen</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="303"/>
        <source>off</source>
        <translation>aus</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="349"/>
        <source>Its own height: {h:.2f} m (ellipsoidal).</source>
        <translation>Eigene Höhe: {h:.2f} m (ellipsoidisch).</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="351"/>
        <source>No height of its own (double-click to type one): the adjustment takes the DEM&apos;s, {h:.2f} m.</source>
        <translation>Keine eigene Höhe (Doppelklick zum Eingeben): Die Ausgleichung verwendet die des DGM, {h:.2f} m.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="354"/>
        <source>No height of its own (double-click to type one): the adjustment takes the constant height, {h:.2f} m.</source>
        <translation>Keine eigene Höhe (Doppelklick zum Eingeben): Die Ausgleichung verwendet die konstante Höhe, {h:.2f} m.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="357"/>
        <source>No height of its own (double-click to type one).</source>
        <translation>Keine eigene Höhe (Doppelklick zum Eingeben).</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="359"/>
        <source>On its epipolar curve at {h:.2f} m: for information only, the adjustment never uses it.</source>
        <translation>Auf seiner Epipolarkurve in {h:.2f} m Höhe: nur zur Information, die Ausgleichung verwendet diesen Wert nie.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="364"/>
        <source>the suggestion accepted</source>
        <translation>Vorschlag übernommen</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="364"/>
        <source>by hand</source>
        <translation>von Hand</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="365"/>
        <source>loaded from a file</source>
        <translation>aus einer Datei geladen</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="365"/>
        <source>moved or typed in</source>
        <translation>verschoben oder eingegeben</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="370"/>
        <source>Adjustment ({model}): {error}</source>
        <translation>Ausgleichung ({model}): {error}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="373"/>
        <source>No tie points yet: click a point of the source image on the map.</source>
        <translation>Noch keine Verknüpfungspunkte: Klicken Sie in der Karte auf einen Punkt des Quellbildes.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="377"/>
        <source>{model}: RMS {rms:.2f} px · {used} used, {n_rej} rejected{ids} · bias at the image centre {bc:+.2f}, {br:+.2f} px (col, row)</source>
        <translation>{model}: RMS {rms:.2f} px · {used} verwendet, {n_rej} verworfen{ids} · Bias in der Bildmitte {bc:+.2f}, {br:+.2f} px (Spalte, Zeile)</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="383"/>
        <source> · σ0 {s:.2f} px</source>
        <translation> · Sigma0 {s:.2f} px</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="385"/>
        <source>{n} own</source>
        <translation>{n} eigene</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="385"/>
        <source>{n} DEM</source>
        <translation>{n} aus DGM</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="386"/>
        <source>{n} constant</source>
        <translation>{n} konstant</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="389"/>
        <source> · heights: {parts}</source>
        <translation> · Höhen: {parts}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="415"/>
        <source>Saved as they are made to: {path}</source>
        <translation>Wird laufend gespeichert in: {path}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="412"/>
        <source>Not saved: no tie point table (choose two images).</source>
        <translation>Nicht gespeichert: keine Verknüpfungspunkttabelle (wählen Sie zwei Bilder).</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="171"/>
        <source>h used (m)</source>
        <translation>Verwendetes h (m)</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="171"/>
        <source>The height the adjustment takes for the point, m above the WGS84 ellipsoid, and where it comes from: own (the point&apos;s h), DEM, or constant (the constant height)</source>
        <translation>Die Höhe, die die Ausgleichung für den Punkt verwendet, m über dem WGS84-Ellipsoid, und ihre Herkunft: eigene (das h des Punktes), DGM oder konstant (die konstante Höhe)</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="325"/>
        <source>own</source>
        <translation>eigene</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="325"/>
        <source>constant</source>
        <translation>konstant</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="226"/>
        <source>Find automatically</source>
        <translation>Automatisch suchen</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/panel.py" line="227"/>
        <source>Find tie points over the whole pair without clicking (as sarstereo:tiepoints: structure windows for a SAR image, else SIFT features; the heights above, and the DEM where chosen) and add them to the table</source>
        <translation>Verknüpfungspunkte über das ganze Bildpaar ohne Klicken suchen (wie sarstereo:tiepoints: Strukturfenster für ein SAR-Bild, sonst SIFT-Merkmale; die Höhen oben und das DGM, wo gewählt) und der Tabelle hinzufügen</translation>
    </message>
</context>
<context>
    <name>TiePointStore</name>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="171"/>
        <source>Cannot write the tie points to {path}: {message}</source>
        <translation>Die Verknüpfungspunkte lassen sich nicht nach {path} schreiben: {message}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="207"/>
        <source>Cannot create the folder {folder}: {error}</source>
        <translation>Der Ordner {folder} lässt sich nicht anlegen: {error}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="212"/>
        <source>QGIS cannot open the tie point table of {path}.</source>
        <translation>QGIS kann die Verknüpfungspunkttabelle von {path} nicht öffnen.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="229"/>
        <source>Cannot add the fields {names} to the tie point table of {path}.</source>
        <translation>Die Felder {names} lassen sich nicht zur Verknüpfungspunkttabelle von {path} hinzufügen.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="257"/>
        <source>add tie point {id}</source>
        <translation>Hinzufügen von Verknüpfungspunkt {id}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="266"/>
        <source>change tie point {id}</source>
        <translation>Ändern von Verknüpfungspunkt {id}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="272"/>
        <source>delete tie points {ids}</source>
        <translation>Löschen der Verknüpfungspunkte {ids}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="288"/>
        <source>write the loaded tie points</source>
        <translation>Schreiben der geladenen Verknüpfungspunkte</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="316"/>
        <source>Cannot {what} in {path}{errors}.</source>
        <translation>Das {what} in {path} ist fehlgeschlagen{errors}.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="332"/>
        <source>Row {row} of {where} has no {field}.</source>
        <translation>Zeile {row} von {where} hat keinen Wert im Feld {field}.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="338"/>
        <source>Row {row} of {where}: {field} = {value!r} is not a number.</source>
        <translation>Zeile {row} von {where}: {field} = {value!r} ist keine Zahl.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="341"/>
        <source>Row {row} of {where}: {field} is not a finite number.</source>
        <translation>Zeile {row} von {where}: {field} ist keine endliche Zahl.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="359"/>
        <source>Row {row} of {where}: enabled = {value!r} is neither yes nor no.</source>
        <translation>Zeile {row} von {where}: enabled = {value!r} ist weder yes noch no.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="392"/>
        <source>The tie point file {path} does not exist.</source>
        <translation>Die Verknüpfungspunktdatei {path} existiert nicht.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="411"/>
        <source>The CSV file {path} lacks the field(s) {fields}; tie points need ref_col, ref_row, tgt_col and tgt_row (id, enabled and h are optional).</source>
        <translation>In der CSV-Datei {path} fehlen die Felder {fields}; Verknüpfungspunkte brauchen ref_col, ref_row, tgt_col und tgt_row (id, enabled und h sind optional).</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="417"/>
        <source>Cannot read {path}: {error}</source>
        <translation>{path} lässt sich nicht lesen: {error}</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="426"/>
        <source>GDAL cannot open {path} as a GeoPackage or vector file.</source>
        <translation>GDAL kann {path} nicht als GeoPackage oder Vektordatei öffnen.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="437"/>
        <source>{path} has no table with the fields ref_col, ref_row, tgt_col and tgt_row.</source>
        <translation>{path} enthält keine Tabelle mit den Feldern ref_col, ref_row, tgt_col und tgt_row.</translation>
    </message>
    <message>
        <location filename="../plugin/tiepoints/store.py" line="473"/>
        <source>Cannot write {path}: {error}</source>
        <translation>{path} lässt sich nicht schreiben: {error}</translation>
    </message>
</context>
<context>
    <name>TiePointsAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="216"/>
        <source>Automatic tie points</source>
        <translation>Automatische Verknüpfungspunkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="120"/>
        <source>Reference image (with RPC; usually the SAR image)</source>
        <translation>Referenzbild (mit RPC; meist das SAR-Bild)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="122"/>
        <source>Target image (with RPC; the one to be corrected)</source>
        <translation>Zielbild (mit RPC; das zu korrigierende)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="124"/>
        <source>Lowest height (m, ellipsoidal; or a DEM)</source>
        <translation>Niedrigste Höhe (m, ellipsoidisch; oder ein DGM)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="126"/>
        <source>Highest height (m, ellipsoidal; or a DEM)</source>
        <translation>Höchste Höhe (m, ellipsoidisch; oder ein DGM)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="128"/>
        <source>DEM</source>
        <translation>DGM</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="129"/>
        <source>Vertical datum of the DEM</source>
        <translation>Höhenbezug des DGM</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="130"/>
        <source>DEM margin (m, searched on either side of the DEM)</source>
        <translation>DGM-Spielraum (m, beiderseits des DGM durchsucht)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="139"/>
        <source>Method</source>
        <translation>Verfahren</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="140"/>
        <source>Maximum points</source>
        <translation>Höchstzahl der Punkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="142"/>
        <source>Window (col_off,row_off,width,height in reference pixels)</source>
        <translation>Fenster (col_off,row_off,Breite,Höhe in Referenzpixeln)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="144"/>
        <source>Area of interest</source>
        <translation>Interessengebiet</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="145"/>
        <source>Matching window (px, structure method)</source>
        <translation>Zuordnungsfenster (px, Strukturverfahren)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="147"/>
        <source>Margin across the curves (target px, structure method)</source>
        <translation>Suchbreite quer zu den Kurven (Zielpixel, Strukturverfahren)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="150"/>
        <source>Tie points</source>
        <translation>Verknüpfungspunkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="152"/>
        <source>Tie point report</source>
        <translation>Bericht der Verknüpfungspunkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="152"/>
        <source>HTML files (*.html)</source>
        <translation>HTML-Dateien (*.html)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="155"/>
        <source>Number of tie points</source>
        <translation>Anzahl der Verknüpfungspunkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="156"/>
        <source>Median across-curve offset in the target (px)</source>
        <translation>Median des Querversatzes zu den Kurven im Zielbild (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="158"/>
        <source>Robust sigma of the across-curve offsets (px)</source>
        <translation>Robustes Sigma der Querversätze (px)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="167"/>
        <source>Give both HEIGHT_MIN and HEIGHT_MAX (m, ellipsoidal), or a DEM.</source>
        <translation>Geben Sie HEIGHT_MIN und HEIGHT_MAX (m, ellipsoidisch) an, oder ein DGM.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="186"/>
        <source>Give both the reference and the target image.</source>
        <translation>Geben Sie Referenz- und Zielbild an.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="196"/>
        <source>tie point table</source>
        <translation>Tabelle der Verknüpfungspunkte</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="198"/>
        <source>Give either reference points to match (POINTS) or tie points already measured (TIE_POINTS), not both.</source>
        <translation>Geben Sie entweder zuzuordnende Referenzpunkte (POINTS) oder bereits gemessene Verknüpfungspunkte (TIE_POINTS) an, nicht beides.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="216"/>
        <source>reference ({})</source>
        <translation>Referenz ({})</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="216"/>
        <source>target ({})</source>
        <translation>Ziel ({})</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="240"/>
        <source>{n} tie points ({method}); across-curve offset in the target: median {m:+.3f} px, robust sigma {sg:.3f} px.</source>
        <translation>{n} Verknüpfungspunkte ({method}); Querversatz zu den Kurven im Zielbild: Median {m:+.3f} px, robustes Sigma {sg:.3f} px.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="83"/>
        <source>Finds tie points between a Reference image (REFERENCE_RASTER, usually the SAR image with the RPC of sarstereo:sarrpc) and a Target image (TARGET_RASTER, the optical image whose RPC sarstereo:blockadjustment corrects), both with RPCs, and writes the table blockadjustment reads (id, ref_col, ref_row, tgt_col, tgt_row, h, score, distinctness, method, plus across_px and h_matched), as CSV or GeoPackage.

Method (METHOD): features (SIFT features of both images, Lowe&apos;s ratio test and mutual matches, for two optical images), structure (for a SAR image: a window of Matching window px, MATCH_WINDOW, around each reference point mapped into the target at one height and searched along its epipolar curve, the height sweep, and Margin px, MARGIN_PX, across it, scored by oriented gradients), or auto (structure when either image is SAR, else features). Every match is then checked against the RPCs: its height is where it meets the reference pixel&apos;s epipolar curve, its across-curve offset must agree with a robust affine model of all the offsets (a target RPC bias moves every match across the curves by about the same amount).

Heights searched: Lowest and Highest height (HEIGHT_MIN, HEIGHT_MAX; m, ellipsoidal), or a DEM (DEM; its Vertical datum, DEM_DATUM: auto, ellipsoid, egm96 or egm2008) whose heights +- DEM margin (DEM_MARGIN, m) are searched; with a DEM the structure method leaves h empty (its windows match the ground at the DEM&apos;s height: give blockadjustment the same DEM), else h is the height where the point meets the curve. Reference points (POINTS, optional: a table with ref_col, ref_row or col, row, and id, or a point layer in the reference&apos;s display coordinates): the conjugates of these pixels are wanted (structure method); without it the algorithm chooses up to Maximum points (MAX_POINTS) itself, spread over a grid, where the reference shows strong two-dimensional structure (corners, line crossings). Window (WINDOW: col_off,row_off,width,height in reference pixels) or Area of interest (AOI) limit the search; the target window the RPCs predict is read.

The report (OUTPUT_REPORT) counts each step, gives the across-curve offset (median and robust sigma: the part of a bias the points alone determine) and draws the points on both images. Results: N_POINTS, ACROSS_MEDIAN_PX, ACROSS_SIGMA_PX.

Tie points already measured (TIE_POINTS, the blockadjustment table): nothing is matched; the points are checked against the RPCs (across_px, h_matched, the report) and written out unchanged (their h and enabled flags as given), so a model can take a user&apos;s table where there is one and find the points where there is none.</source>
        <translation>Sucht Verknüpfungspunkte zwischen einem Referenzbild (REFERENCE_RASTER, meist das SAR-Bild mit dem RPC von sarstereo:sarrpc) und einem Zielbild (TARGET_RASTER, das optische Bild, dessen RPC sarstereo:blockadjustment korrigiert), beide mit RPCs, und schreibt die Tabelle, die blockadjustment liest (id, ref_col, ref_row, tgt_col, tgt_row, h, score, distinctness, method, dazu across_px und h_matched), als CSV oder GeoPackage.

Verfahren (METHOD): features (SIFT-Merkmale beider Bilder, Lowes Quotiententest und gegenseitige Zuordnungen, für zwei optische Bilder), structure (für ein SAR-Bild: ein Fenster von Zuordnungsfenster px, MATCH_WINDOW, um jeden Referenzpunkt wird in einer Höhe ins Zielbild abgebildet und entlang seiner Epipolarkurve, der Höhendurchlauf, und Suchbreite px, MARGIN_PX, quer dazu verschoben, bewertet mit orientierten Gradienten) oder auto (structure, wenn eines der Bilder SAR ist, sonst features). Jede Zuordnung wird dann mit den RPCs geprüft: ihre Höhe ist dort, wo sie die Epipolarkurve des Referenzpixels trifft, ihr Querversatz zur Kurve muss zu einem robusten affinen Modell aller Querversätze passen (ein Versatz des Ziel-RPC verschiebt jede Zuordnung etwa gleich weit quer zu den Kurven).

Durchsuchte Höhen: Niedrigste und Höchste Höhe (HEIGHT_MIN, HEIGHT_MAX; m, ellipsoidisch) oder ein DGM (DEM, DEM_DATUM), dessen Höhen ± DGM-Spielraum (DEM_MARGIN, m) durchsucht werden (Höhenbezug des DGM, DEM_DATUM: auto, ellipsoid, egm96 oder egm2008); mit DGM lässt das Strukturverfahren h leer (seine Fenster ordnen den Boden in der Höhe des DGM zu: geben Sie blockadjustment dasselbe DGM), sonst ist h die Höhe, in der der Punkt die Kurve trifft. Referenzpunkte (POINTS, optional: eine Tabelle mit ref_col, ref_row oder col, row und id, oder eine Punktebene in den Anzeigekoordinaten der Referenz): die homologen Punkte dieser Pixel werden gesucht (Strukturverfahren); ohne sie wählt der Algorithmus bis zu Höchstzahl der Punkte (MAX_POINTS) selbst, über ein Raster verteilt, wo die Referenz starke zweidimensionale Struktur zeigt (Ecken, Linienkreuzungen). Fenster (WINDOW: col_off,row_off,Breite,Höhe in Referenzpixeln) oder Interessengebiet (AOI) begrenzen die Suche; gelesen wird das Zielfenster, das die RPCs vorhersagen.

Der Bericht (OUTPUT_REPORT) zählt jeden Schritt, gibt den Querversatz zu den Kurven an (Median und robustes Sigma: der Teil eines Versatzes, den die Punkte allein bestimmen) und zeichnet die Punkte auf beide Bilder. Ergebnisse: N_POINTS, ACROSS_MEDIAN_PX, ACROSS_SIGMA_PX.

Bereits gemessene Verknüpfungspunkte (TIE_POINTS, die Tabelle von blockadjustment): nichts wird zugeordnet; die Punkte werden mit den RPCs geprüft (across_px, h_matched, der Bericht) und unverändert ausgegeben (ihre h und enabled wie angegeben), so dass ein Modell die Tabelle eines Nutzers nehmen kann, wo es eine gibt, und die Punkte sucht, wo keine ist.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="132"/>
        <source>Reference points whose conjugates are wanted</source>
        <translation>Referenzpunkte, deren homologe Punkte gesucht sind</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="135"/>
        <source>Tie points already measured (checked and passed on, nothing matched)</source>
        <translation>Bereits gemessene Verknüpfungspunkte (geprüft und weitergegeben, nichts wird zugeordnet)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="177"/>
        <source>reference points (POINTS)</source>
        <translation>Referenzpunkte (POINTS)</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/tie_points.py" line="179"/>
        <source>{n} reference point(s) read from {how}.</source>
        <translation>{n} Referenzpunkt(e) gelesen aus {how}.</translation>
    </message>
</context>
</TS>
