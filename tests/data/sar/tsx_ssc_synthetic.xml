<?xml version="1.0" encoding="UTF-8"?>
<!-- SYNTHETIC sample built from the TerraSAR-X Level 1b Product Format Specification (TX-GS-DD-3307)
     by tests/data/sar/make_terrasarx_samples.py; not a real product. -->
<level1Product xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <generalHeader fileName="synthetic_SSC.xml" fileVersion="1.0" status="SYNTHETIC">
    <itemName>LEVEL 1B PRODUCT</itemName>
    <mission>TSX-1</mission>
    <source>SYNTHETIC</source>
    <destination>tests</destination>
    <generationSystem version="synthetic">make_terrasarx_samples.py</generationSystem>
    <generationTime>2021-06-15T12:00:00.000000Z</generationTime>
    <referenceDocument>TX-GS-DD-3307</referenceDocument>
  </generalHeader>
  <productComponents>
    <imageData layerIndex="1">
      <polLayer>HH</polLayer>
      <file><location><host>.</host><path>IMAGEDATA</path>
        <filename>IMAGE_HH_SRA_strip_005.cos</filename></location></file>
    </imageData>
  </productComponents>
  <productInfo>
    <generationInfo><level1ProcessingFacility>SYNTHETIC</level1ProcessingFacility></generationInfo>
    <missionInfo>
      <mission>TSX-1</mission><orbitPhase>1</orbitPhase><orbitCycle>200</orbitCycle><absOrbit>62000</absOrbit>
      <relOrbit>42</relOrbit><numOrbitsInCycle>167</numOrbitsInCycle><orbitDirection>DESCENDING</orbitDirection>
    </missionInfo>
    <acquisitionInfo>
      <sensor>SAR</sensor><imagingMode>SM</imagingMode><lookDirection>RIGHT</lookDirection>
      <polarisationMode>SINGLE</polarisationMode><polarisationList><polLayer>HH</polLayer></polarisationList>
      <elevationBeamConfiguration>strip_005</elevationBeamConfiguration>
    </acquisitionInfo>
    <productVariantInfo>
      <productType>SSC______SM_S_SRA</productType><productVariant>SSC</productVariant>
      <projection>SLANTRANGE</projection><resolutionVariant>SE</resolutionVariant>
      <radiometricCorrection>CALIBRATED</radiometricCorrection>
    </productVariantInfo>
    <imageDataInfo>
      <pixelValueID>COMPLEX</pixelValueID>
      <imageRaster>
        <numberOfRows>15000</numberOfRows>
        <numberOfColumns>12000</numberOfColumns>
        <rowSpacing units="s">9.100207848747266e-09</rowSpacing>
        <columnSpacing units="s">0.00033195020746887966</columnSpacing>
        <groundRangeResolution>2.9</groundRangeResolution>
        <azimuthResolution>3.3</azimuthResolution>
        <azimuthLooks>1.0</azimuthLooks>
        <rangeLooks>1.0</rangeLooks>
      </imageRaster>
      <imageDataFormat>COSAR</imageDataFormat>
      <imageDataDepth>16</imageDataDepth>
    </imageDataInfo>
    <sceneInfo>
      <sceneID>synthetic-SSC</sceneID>
      <start><timeUTC>2021-06-15T05:30:12.345678Z</timeUTC></start>
      <stop><timeUTC>2021-06-15T05:30:17.324599Z</timeUTC></stop>
      <rangeTime><firstPixel>0.004069481961417455</firstPixel><lastPixel>0.004178675355394574</lastPixel></rangeTime>
      <sceneCenterCoord>
        <refRow>7500</refRow><refColumn>6000</refColumn>
        <lat>53.0996647206034</lat><lon>2.6741982375592728</lon>
        <azimuthTimeUTC>2021-06-15T05:30:14.834972Z</azimuthTimeUTC>
        <rangeTime>0.00412407410830209</rangeTime><incidenceAngle>32.757595</incidenceAngle>
      </sceneCenterCoord>
      <sceneCornerCoord>
        <refRow>1</refRow>
        <refColumn>1</refColumn>
        <lat>52.91871948837271</lat>
        <lon>2.500075035951251</lon>
        <rangeTime>0.004069481961417455</rangeTime>
        <incidenceAngle>31.412276</incidenceAngle>
      </sceneCornerCoord>
      <sceneCornerCoord>
        <refRow>1</refRow>
        <refColumn>12000</refColumn>
        <lat>52.970182257889675</lat>
        <lon>2.9421841005399356</lon>
        <rangeTime>0.004178675355394574</rangeTime>
        <incidenceAngle>34.043741</incidenceAngle>
      </sceneCornerCoord>
      <sceneCornerCoord>
        <refRow>15000</refRow>
        <refColumn>1</refColumn>
        <lat>53.22773213173626</lat>
        <lon>2.3966354630958837</lon>
        <rangeTime>0.004069481961417455</rangeTime>
        <incidenceAngle>31.390597</incidenceAngle>
      </sceneCornerCoord>
      <sceneCornerCoord>
        <refRow>15000</refRow>
        <refColumn>12000</refColumn>
        <lat>53.27937529337033</lat>
        <lon>2.8421251374313217</lon>
        <rangeTime>0.004178675355394574</rangeTime>
        <incidenceAngle>34.024081</incidenceAngle>
      </sceneCornerCoord>
      <sceneAverageHeight>250.0</sceneAverageHeight>
    </sceneInfo>
  </productInfo>
  <productSpecific>
    <complexImageInfo>
      <commonPRF>3012.5</commonPRF>
      <commonRSF>109887600.0</commonRSF>
      <slantRangeResolution>1.17</slantRangeResolution>
      <projectedSpacingAzimuth>2.39</projectedSpacingAzimuth>
      <projectedSpacingRange><groundNear>2.61</groundNear><groundFar>2.27</groundFar><slantRange>1.3640868396434176</slantRange></projectedSpacingRange>
      <imageCoordinateType>ZERODOPPLER</imageCoordinateType>
      <imageDataStartWith>EARLYAZNEARRG</imageDataStartWith>
      <quicklookDataStartWith>NEARRGEARLYAZ</quicklookDataStartWith>
    </complexImageInfo>
  </productSpecific>
  <platform>
    <orbit>
      <orbitHeader>
        <generationSystem version="synthetic">make_terrasarx_samples.py</generationSystem>
        <sensor>SINGLE</sensor>
        <accuracy>SCIE</accuracy>
        <stateVectorRefFrame>WGS84</stateVectorRefFrame>
        <stateVectorRefTime>UTC</stateVectorRefTime>
        <stateVecFormat>POSITION_VELOCITY</stateVecFormat>
        <numStateVectors>14</numStateVectors>
        <firstStateTime><firstStateTimeUTC>2021-06-15T05:29:10.000000Z</firstStateTimeUTC></firstStateTime>
        <lastStateTime><lastStateTimeUTC>2021-06-15T05:31:20.000000Z</lastStateTimeUTC></lastStateTime>
        <dataGapIndicator>NO</dataGapIndicator>
        <interpolationMethod>POLYNOMIAL</interpolationMethod>
      </orbitHeader>
      <stateVec maneuver="NO" num="1" qualInd="1">
        <timeUTC>2021-06-15T05:29:10.000000Z</timeUTC>
        <posX>4586191.189035249</posX>
        <posY>-17323.034981397486</posY>
        <posZ>5145787.673043213</posZ>
        <velX>-5575.207593669664</velX>
        <velY>-1793.3296549251359</velY>
        <velZ>4962.875200733202</velZ>
      </stateVec>
      <stateVec maneuver="NO" num="2" qualInd="1">
        <timeUTC>2021-06-15T05:29:20.000000Z</timeUTC>
        <posX>4530149.312903649</posX>
        <posY>-35214.124105738374</posY>
        <posZ>5195102.2756276</posZ>
        <velX>-5633.052384427742</velX>
        <velY>-1784.8379760527632</velY>
        <velZ>4899.94528159564</velZ>
      </stateVec>
      <stateVec maneuver="NO" num="3" qualInd="1">
        <timeUTC>2021-06-15T05:29:30.000000Z</timeUTC>
        <posX>4473532.4586822335</posX>
        <posY>-53018.7940441036</posY>
        <posZ>5243784.5907858955</posZ>
        <velX>-5690.201977432261</velX>
        <velY>-1776.0461612479958</velY>
        <velZ>4836.418998108405</velZ>
      </stateVec>
      <stateVec maneuver="NO" num="4" qualInd="1">
        <timeUTC>2021-06-15T05:29:40.000000Z</timeUTC>
        <posX>4416347.615228653</posX>
        <posY>-70734.05382113584</posY>
        <posZ>5291828.693472911</posZ>
        <velX>-5746.64901128178</velX>
        <velY>-1766.9562951341106</velY>
        <velZ>4772.304081951866</velZ>
      </stateVec>
      <stateVec maneuver="NO" num="5" qualInd="1">
        <timeUTC>2021-06-15T05:29:50.000000Z</timeUTC>
        <posX>4358601.844574332</posX>
        <posY>-88356.93354197258</posY>
        <posZ>5339228.736319253</posZ>
        <velX>-5802.386212783004</velX>
        <velY>-1757.570509122961</velY>
        <velZ>4707.608336447912</velZ>
      </stateVec>
      <stateVec maneuver="NO" num="6" qualInd="1">
        <timeUTC>2021-06-15T05:30:00.000000Z</timeUTC>
        <posX>4300302.281037618</posX>
        <posY>-105884.48485820167</posY>
        <posZ>5385978.950343008</posZ>
        <velX>-5857.406397900089</velX>
        <velY>-1747.8909810273617</velY>
        <velZ>4642.339635610228</velZ>
      </stateVec>
      <stateVec maneuver="NO" num="7" qualInd="1">
        <timeUTC>2021-06-15T05:30:10.000000Z</timeUTC>
        <posX>4241456.130327526</posX>
        <posY>-123313.78142990172</posY>
        <posZ>5432073.645651862</posZ>
        <velX>-5911.702472692548</velX>
        <velY>-1737.9199346664755</velY>
        <velZ>4576.505923185954</velZ>
      </stateVec>
      <stateVec maneuver="NO" num="8" qualInd="1">
        <timeUTC>2021-06-15T05:30:20.000000Z</timeUTC>
        <posX>4182070.668638128</posX>
        <posY>-140641.91938370487</posY>
        <posZ>5477507.212135618</posZ>
        <velX>-5965.2674342416885</velX>
        <velY>-1727.6596394642686</velY>
        <velZ>4510.115211688873</velZ>
      </stateVec>
      <stateVec maneuver="NO" num="9" qualInd="1">
        <timeUTC>2021-06-15T05:30:30.000000Z</timeUTC>
        <posX>4122153.2417337587</posX>
        <posY>-157866.01776680804</posY>
        <posZ>5522274.120148991</posZ>
        <velX>-6018.094371565413</velX>
        <velY>-1717.1124100410887</velY>
        <velZ>4443.175581424216</velZ>
      </stateVec>
      <stateVec maneuver="NO" num="10" qualInd="1">
        <timeUTC>2021-06-15T05:30:40.000000Z</timeUTC>
        <posX>4061711.264025126</posX>
        <posY>-174983.21899686632</posY>
        <posZ>5566368.921184609</posZ>
        <velX>-6070.176466521276</velX>
        <velY>-1706.2806057984517</velY>
        <velZ>4375.69517950522</velZ>
      </stateVec>
      <stateVec maneuver="NO" num="11" qualInd="1">
        <timeUTC>2021-06-15T05:30:50.000000Z</timeUTC>
        <posX>4000752.217636444</posX>
        <posY>-191990.6893077</posY>
        <posZ>5609786.248536144</posZ>
        <velX>-6121.506994697691</velX>
        <velY>-1695.1666304970831</velY>
        <velZ>4307.68221886156</velZ>
      </stateVec>
      <stateVec maneuver="NO" num="12" qualInd="1">
        <timeUTC>2021-06-15T05:31:00.000000Z</timeUTC>
        <posX>3939283.6514637177</posX>
        <posY>-208885.6191907502</posY>
        <posZ>5652520.817951489</posZ>
        <velX>-6172.079326293157</velX>
        <velY>-1683.7729318283025</velY>
        <velZ>4239.144977239763</velZ>
      </stateVec>
      <stateVec maneuver="NO" num="13" qualInd="1">
        <timeUTC>2021-06-15T05:31:10.000000Z</timeUTC>
        <posX>3877313.1802243013</posX>
        <posY>-225665.2238322133</posY>
        <posZ>5694567.428275889</posZ>
        <velX>-6221.886926983379</velX>
        <velY>-1672.1020009788012</velY>
        <velZ>4170.09179619574</velZ>
      </stateVec>
      <stateVec maneuver="NO" num="14" qualInd="1">
        <timeUTC>2021-06-15T05:31:20.000000Z</timeUTC>
        <posX>3814848.4834978385</posX>
        <posY>-242326.74354579093</posY>
        <posZ>5735920.962084967</posZ>
        <velX>-6270.923358776194</velX>
        <velY>-1660.1563721889052</velY>
        <velZ>4100.5310800795505</velZ>
      </stateVec>
    </orbit>
  </platform>
  <instrument>
    <radarParameters><centerFrequency>9650000000.0</centerFrequency></radarParameters>
    <settings>
      <polLayer>HH</polLayer><beamID>strip_005</beamID><RSF>109887600.0</RSF><rxBandwidth>150000000.0</rxBandwidth>
      <settingRecord><PRF>3012.5</PRF><echowindowPosition>0</echowindowPosition><echowindowLength>20000</echowindowLength></settingRecord>
    </settings>
  </instrument>
  <processing>
    <doppler>
      <dopplerCentroid layerIndex="1">
        <polLayer>HH</polLayer>
        <numberOfDopplerRecords>1</numberOfDopplerRecords>
        <dopplerEstimate>
          <timeUTC>2021-06-15T05:30:14.835138Z</timeUTC>
          <dopplerAtMidRange>35.0</dopplerAtMidRange>
          <combinedDoppler>
            <validityRangeMin>0.004069481961417455</validityRangeMin><validityRangeMax>0.004178675355394574</validityRangeMax>
            <referencePoint>0.004124078658406014</referencePoint>
            <polynomialDegree>1</polynomialDegree>
            <coefficient exponent="0">35.0</coefficient>
            <coefficient exponent="1">-2500000.0</coefficient>
          </combinedDoppler>
        </dopplerEstimate>
      </dopplerCentroid>
    </doppler>
  </processing>
</level1Product>
