<?xml version='1.0' encoding='utf-8'?>
<!DOCTYPE TS>
<TS version="2.1">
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
    <name>SarOpticalStereoPlugin</name>
    <message>
        <location filename="../plugin/main.py" line="55" />
        <source>Missing Python packages: {names}. The algorithms that need them are disabled. Install them into QGIS's Python with: {command}</source>
        <translation>Fehlende Python-Pakete: {names}. Die Algorithmen, die sie benötigen, sind deaktiviert. Installieren Sie sie in das Python von QGIS mit: {command}</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="69" />
        <source>SAR-Optical Stereo</source>
        <translation>SAR-Optik-Stereo</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="72" />
        <source>Processing algorithms</source>
        <translation>Processing-Algorithmen</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="72" />
        <source>Show the SAR-Optical Stereo algorithms in the Processing toolbox</source>
        <translation>Die Algorithmen von SAR-Optik-Stereo in der Processing-Werkzeugkiste anzeigen</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="76" />
        <source>Check installation…</source>
        <translation>Installation prüfen…</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="76" />
        <source>Check that numpy, GDAL, PROJ, numba, OpenCV and laspy work in QGIS's Python</source>
        <translation>Prüfen, ob numpy, GDAL, PROJ, numba, OpenCV und laspy im Python von QGIS funktionieren</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="81" />
        <source>Help</source>
        <translation>Hilfe</translation>
    </message>
    <message>
        <location filename="../plugin/main.py" line="81" />
        <source>Open the user guide</source>
        <translation>Das Benutzerhandbuch öffnen</translation>
    </message>
</context>
<context>
    <name>SarStereoAlgorithm</name>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="77" />
        <source>This algorithm needs the Python package(s) {names}, which QGIS's Python does not have. Install them with: {command} and restart QGIS.</source>
        <translation>Dieser Algorithmus benötigt die Python-Pakete {names}, die im Python von QGIS fehlen. Installieren Sie sie mit: {command} und starten Sie QGIS neu.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="92" />
        <source>Cancelled: no output was written.</source>
        <translation>Abgebrochen: Es wurde keine Ausgabe geschrieben.</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="29" />
        <source>Sensor models</source>
        <translation>Sensormodelle</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="30" />
        <source>Simulation</source>
        <translation>Simulation</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="31" />
        <source>Stereo geometry</source>
        <translation>Stereogeometrie</translation>
    </message>
    <message>
        <location filename="../processing_provider/algorithms/base.py" line="32" />
        <source>Utilities</source>
        <translation>Werkzeuge</translation>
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
</TS>