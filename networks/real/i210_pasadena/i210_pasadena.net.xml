<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-16T02:00:06.711214+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <sumo-net-file value="test2.net.xml"/>
        <node-files value="i210_pasadena.fix.nod.xml"/>
    </input>

    <output>
        <output-file value="i210_pasadena.net.xml"/>
        <output.street-names value="true"/>
    </output>

    <processing>
        <geometry.min-radius.fix.railways value="false"/>
        <geometry.avoid-overlap value="false"/>
        <geometry.max-grade.fix value="false"/>
        <offset.disable-normalization value="true"/>
    </processing>

    <edge_removal>
        <keep-edges.explicit value="119257914,119257908#0,119257908#1-AddedOnRampEdge,119257908#1,119257908#1-AddedOffRampEdge,119257908#2,119257908#3,27414342#0,27414342#1-AddedOnRampEdge,27414342#1,27414400,156415534,27414345,299391172#0,299391172#1,173381935,406492897#0,406492897#1,173381921,-173381921,406492896,-406492896,405551582,-405551582,405551583,-405551583,173365377,-173365377,405551584,-405551584"/>
    </edge_removal>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" avoidOverlap="0" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="-390179.01,-3777562.33" convBoundary="413.45,810.37,2163.41,1254.65" origBoundary="-118.190000,34.130000,-118.170000,34.150000" projParameter="+proj=utm +zone=11 +ellps=WGS84 +datum=WGS84 +units=m +no_defs"/>

    <type id="highway.motorway" priority="13" numLanes="2" speed="44.44" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" oneway="1"/>
    <type id="highway.motorway_link" priority="12" numLanes="1" speed="22.22" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" oneway="1"/>
    <type id="highway.secondary" priority="7" numLanes="2" speed="27.78" disallow="tram rail_urban rail rail_electric ship" oneway="0"/>

    <edge id=":119257908#1-AddedOffRampNode_0" function="internal">
        <lane id=":119257908#1-AddedOffRampNode_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="8.13" shape="1531.75,935.81 1534.21,936.33 1536.06,935.94 1537.91,935.55 1540.36,936.07"/>
        <lane id=":119257908#1-AddedOffRampNode_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="8.13" shape="1531.75,935.81 1539.08,939.01"/>
        <lane id=":119257908#1-AddedOffRampNode_0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="8.13" shape="1530.47,938.74 1537.80,941.94"/>
        <lane id=":119257908#1-AddedOffRampNode_0_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="8.13" shape="1529.19,941.67 1536.53,944.87"/>
        <lane id=":119257908#1-AddedOffRampNode_0_4" index="4" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="8.13" shape="1527.92,944.61 1535.25,947.81"/>
        <lane id=":119257908#1-AddedOffRampNode_0_5" index="5" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="8.13" shape="1526.64,947.54 1533.97,950.74"/>
    </edge>
    <edge id=":119257908#1-AddedOnRampNode_0" function="internal">
        <lane id=":119257908#1-AddedOnRampNode_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="8.13" shape="1297.24,867.95 1299.58,868.87 1300.90,870.21 1302.23,871.56 1304.57,872.48"/>
        <lane id=":119257908#1-AddedOnRampNode_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="8.13" shape="1296.69,871.10 1304.57,872.48"/>
        <lane id=":119257908#1-AddedOnRampNode_0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="8.13" shape="1296.13,874.25 1304.01,875.63"/>
        <lane id=":119257908#1-AddedOnRampNode_0_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="8.13" shape="1295.58,877.41 1303.46,878.78"/>
        <lane id=":119257908#1-AddedOnRampNode_0_4" index="4" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="8.13" shape="1295.03,880.56 1302.91,881.93"/>
        <lane id=":119257908#1-AddedOnRampNode_0_5" index="5" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="8.13" shape="1294.48,883.71 1302.36,885.09"/>
    </edge>
    <edge id=":15336477_0" function="internal">
        <lane id=":15336477_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="0.25" shape="449.48,935.92 449.40,935.91 449.37,935.88 449.37,935.83 449.41,935.76"/>
    </edge>
    <edge id=":16218731_0" function="internal">
        <lane id=":16218731_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="4.67" shape="1933.43,1047.92 1934.81,1047.51 1935.68,1047.71 1936.04,1048.53 1935.89,1049.96"/>
    </edge>
    <edge id=":1686591010_0" function="internal">
        <lane id=":1686591010_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="25.64" length="2.41" shape="1627.25,973.95 1629.49,974.84"/>
    </edge>
    <edge id=":1686591010_1" function="internal">
        <lane id=":1686591010_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="2.99" shape="1625.98,976.88 1628.37,977.91"/>
        <lane id=":1686591010_1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="2.99" shape="1624.70,979.82 1627.27,980.92"/>
        <lane id=":1686591010_1_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="2.99" shape="1623.42,982.75 1626.17,983.93"/>
        <lane id=":1686591010_1_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="2.99" shape="1622.14,985.68 1625.07,986.94"/>
        <lane id=":1686591010_1_4" index="4" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="2.99" shape="1620.86,988.62 1623.97,989.95"/>
    </edge>
    <edge id=":176888372_0" function="internal">
        <lane id=":176888372_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="5.40" shape="1913.76,1080.88 1910.15,1084.88"/>
        <lane id=":176888372_0_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="5.40" shape="1911.40,1078.72 1907.77,1082.74"/>
    </edge>
    <edge id=":176888372_2" function="internal">
        <lane id=":176888372_2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="1.44" shape="1911.40,1078.72 1910.00,1079.07"/>
    </edge>
    <edge id=":176888372_6" function="internal">
        <lane id=":176888372_6_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="3.23" shape="1910.00,1079.07 1909.14,1078.83 1908.81,1077.99 1909.03,1076.57"/>
    </edge>
    <edge id=":176888372_3" function="internal">
        <lane id=":176888372_3_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="6.58" shape="1900.63,1076.33 1902.16,1075.37 1903.64,1075.37 1905.12,1075.37 1906.66,1074.41"/>
        <lane id=":176888372_3_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="6.58" shape="1903.01,1078.47 1904.54,1077.51 1906.01,1077.51 1907.49,1077.52 1909.03,1076.57"/>
    </edge>
    <edge id=":176888372_5" function="internal">
        <lane id=":176888372_5_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="1.44" shape="1905.39,1080.61 1906.79,1080.25"/>
    </edge>
    <edge id=":176888372_7" function="internal">
        <lane id=":176888372_7_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="3.23" shape="1906.79,1080.25 1907.65,1080.49 1907.98,1081.32 1907.77,1082.74"/>
    </edge>
    <edge id=":176888378_0" function="internal">
        <lane id=":176888378_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="4.67" shape="1865.32,1131.71 1863.93,1132.11 1863.06,1131.91 1862.71,1131.09 1862.86,1129.65"/>
    </edge>
    <edge id=":176888410_0" function="internal">
        <lane id=":176888410_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="5.05" length="5.95" shape="1921.16,1072.78 1920.93,1073.52 1921.47,1074.44 1922.77,1075.53 1924.84,1076.78"/>
    </edge>
    <edge id=":176888410_1" function="internal">
        <lane id=":176888410_1_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="10.78" shape="1921.16,1072.78 1913.90,1080.73"/>
        <lane id=":176888410_1_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="10.78" shape="1918.81,1070.61 1911.53,1078.57"/>
    </edge>
    <edge id=":176888410_3" function="internal">
        <lane id=":176888410_3_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="1.44" shape="1918.81,1070.61 1917.41,1070.95"/>
    </edge>
    <edge id=":176888410_11" function="internal">
        <lane id=":176888410_11_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="3.23" shape="1917.41,1070.95 1916.55,1070.70 1916.23,1069.87 1916.45,1068.44"/>
    </edge>
    <edge id=":176888410_4" function="internal">
        <lane id=":176888410_4_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="8.26" length="10.25" shape="1904.29,1066.31 1907.71,1067.24 1910.49,1067.54 1912.62,1067.22 1914.10,1066.27"/>
    </edge>
    <edge id=":176888410_5" function="internal">
        <lane id=":176888410_5_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="23.11" shape="1904.29,1066.31 1910.89,1068.93 1916.48,1071.82 1921.11,1074.57 1924.84,1076.78"/>
    </edge>
    <edge id=":176888410_6" function="internal">
        <lane id=":176888410_6_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="7.19" length="14.88" shape="1903.29,1069.35 1908.60,1071.51 1911.75,1073.77 1912.72,1076.12 1911.53,1078.57"/>
    </edge>
    <edge id=":176888410_7" function="internal">
        <lane id=":176888410_7_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="10.81" shape="1906.80,1074.26 1914.10,1066.27"/>
        <lane id=":176888410_7_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="10.81" shape="1909.16,1076.42 1916.45,1068.44"/>
    </edge>
    <edge id=":176888410_9" function="internal">
        <lane id=":176888410_9_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="9.56" length="3.34" shape="1909.16,1076.42 1911.89,1074.48"/>
    </edge>
    <edge id=":176888410_10" function="internal">
        <lane id=":176888410_10_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="1.44" shape="1909.16,1076.42 1910.56,1076.07"/>
    </edge>
    <edge id=":176888410_12" function="internal">
        <lane id=":176888410_12_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="9.56" length="13.57" shape="1911.89,1074.48 1912.02,1074.39 1915.58,1073.77 1919.85,1074.57 1924.84,1076.78"/>
    </edge>
    <edge id=":176888410_13" function="internal">
        <lane id=":176888410_13_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="3.23" shape="1910.56,1076.07 1911.42,1076.31 1911.75,1077.15 1911.53,1078.57"/>
    </edge>
    <edge id=":1842086610_0" function="internal">
        <lane id=":1842086610_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="25.64" length="2.75" shape="2151.45,1236.61 2152.11,1237.09 2152.57,1237.41 2153.04,1237.71 2153.74,1238.13"/>
    </edge>
    <edge id=":1842086610_1" function="internal">
        <lane id=":1842086610_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="2.97" shape="2149.69,1239.40 2152.09,1240.88"/>
        <lane id=":1842086610_1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="2.97" shape="2147.98,1242.10 2150.44,1243.62"/>
        <lane id=":1842086610_1_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="2.97" shape="2146.27,1244.80 2148.79,1246.36"/>
        <lane id=":1842086610_1_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="2.97" shape="2144.56,1247.51 2147.14,1249.10"/>
        <lane id=":1842086610_1_4" index="4" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="2.97" shape="2142.84,1250.21 2145.50,1251.85"/>
    </edge>
    <edge id=":27414342#1-AddedOnRampNode_0" function="internal">
        <lane id=":27414342#1-AddedOnRampNode_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="8.00" shape="826.17,894.01 834.03,892.50"/>
    </edge>
    <edge id=":300944379_0" function="internal">
        <lane id=":300944379_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="0.31" shape="532.36,1037.46 532.72,1037.26"/>
        <lane id=":300944379_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="0.31" shape="533.95,1040.24 534.26,1040.06"/>
        <lane id=":300944379_0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="0.31" shape="535.54,1043.02 535.81,1042.87"/>
        <lane id=":300944379_0_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="0.31" shape="537.12,1045.80 537.35,1045.67"/>
        <lane id=":300944379_0_4" index="4" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="0.31" shape="538.71,1048.57 538.89,1048.47"/>
    </edge>
    <edge id=":300944436_0" function="internal">
        <lane id=":300944436_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="3.10" shape="1198.51,861.76 1201.88,861.95"/>
        <lane id=":300944436_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="3.10" shape="1198.40,864.96 1201.63,865.14"/>
        <lane id=":300944436_0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="3.10" shape="1198.29,868.16 1201.39,868.33"/>
        <lane id=":300944436_0_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="3.10" shape="1198.19,871.36 1201.14,871.52"/>
        <lane id=":300944436_0_4" index="4" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="3.10" shape="1198.08,874.56 1200.90,874.71"/>
    </edge>
    <edge id=":300944436_5" function="internal">
        <lane id=":300944436_5_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="25.64" length="3.51" shape="1198.61,858.69 1199.66,858.67 1200.37,858.66 1201.09,858.68 1202.13,858.76"/>
    </edge>
    <edge id=":300944703_0" function="internal">
        <lane id=":300944703_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="3.20" shape="729.45,905.14 732.65,905.14"/>
    </edge>
    <edge id=":300944703_1" function="internal">
        <lane id=":300944703_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="3.13" shape="729.48,902.03 732.61,901.94"/>
    </edge>
    <edge id=":300945599_0" function="internal">
        <lane id=":300945599_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="0.10" shape="521.95,1020.25 521.95,1020.25"/>
    </edge>
    <edge id=":4077324072_0" function="internal">
        <lane id=":4077324072_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="4.40" shape="1921.32,1067.57 1921.30,1072.63"/>
        <lane id=":4077324072_0_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="4.40" shape="1921.32,1067.57 1918.94,1070.46"/>
    </edge>
    <edge id=":4077324072_2" function="internal">
        <lane id=":4077324072_2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="1.44" shape="1921.32,1067.57 1919.94,1067.99"/>
    </edge>
    <edge id=":4077324072_6" function="internal">
        <lane id=":4077324072_6_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="3.23" shape="1919.94,1067.99 1919.07,1067.79 1918.70,1066.97 1918.85,1065.53"/>
    </edge>
    <edge id=":4077324072_3" function="internal">
        <lane id=":4077324072_3_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="3.49" shape="1914.23,1066.13 1916.39,1063.49"/>
        <lane id=":4077324072_3_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="3.49" shape="1916.59,1068.29 1918.85,1065.53"/>
    </edge>
    <edge id=":4077324072_5" function="internal">
        <lane id=":4077324072_5_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="1.44" shape="1916.59,1068.29 1917.99,1067.95"/>
    </edge>
    <edge id=":4077324072_7" function="internal">
        <lane id=":4077324072_7_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="3.23" shape="1917.99,1067.95 1918.85,1068.20 1919.17,1069.04 1918.94,1070.46"/>
    </edge>
    <edge id=":4077324073_0" function="internal">
        <lane id=":4077324073_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="7.85" shape="1893.58,1103.34 1888.45,1109.22"/>
        <lane id=":4077324073_0_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="7.85" shape="1891.20,1101.21 1886.01,1107.15"/>
    </edge>
    <edge id=":4077324073_2" function="internal">
        <lane id=":4077324073_2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="1.44" shape="1891.20,1101.21 1889.80,1101.56"/>
    </edge>
    <edge id=":4077324073_7" function="internal">
        <lane id=":4077324073_7_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="3.23" shape="1889.80,1101.56 1888.94,1101.33 1888.61,1100.50 1888.82,1099.07"/>
    </edge>
    <edge id=":4077324073_3" function="internal">
        <lane id=":4077324073_3_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="8.58" shape="1881.13,1103.01 1882.37,1100.78 1882.56,1098.87 1882.77,1096.98 1884.06,1094.79"/>
        <lane id=":4077324073_3_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="8.58" shape="1883.57,1105.08 1884.79,1102.87 1884.97,1100.98 1885.16,1099.10 1886.44,1096.93"/>
        <lane id=":4077324073_3_2" index="2" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="8.58" shape="1883.57,1105.08 1888.82,1099.07"/>
    </edge>
    <edge id=":4077324073_6" function="internal">
        <lane id=":4077324073_6_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="1.44" shape="1883.57,1105.08 1884.95,1104.69"/>
    </edge>
    <edge id=":4077324073_8" function="internal">
        <lane id=":4077324073_8_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="3.23" shape="1884.95,1104.69 1885.82,1104.90 1886.17,1105.72 1886.01,1107.15"/>
    </edge>
    <edge id=":4077324075_0" function="internal">
        <lane id=":4077324075_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="7.98" shape="1883.04,1115.59 1877.91,1121.68"/>
        <lane id=":4077324075_0_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="7.98" shape="1880.60,1113.52 1875.46,1119.62"/>
    </edge>
    <edge id=":4077324075_2" function="internal">
        <lane id=":4077324075_2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="1.44" shape="1880.60,1113.52 1879.22,1113.92"/>
    </edge>
    <edge id=":4077324075_6" function="internal">
        <lane id=":4077324075_6_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="3.23" shape="1879.22,1113.92 1878.35,1113.70 1878.00,1112.88 1878.17,1111.45"/>
    </edge>
    <edge id=":4077324075_3" function="internal">
        <lane id=":4077324075_3_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="8.83" shape="1868.10,1113.45 1870.07,1111.88 1871.91,1111.41 1873.74,1110.94 1875.73,1109.38"/>
        <lane id=":4077324075_3_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="8.83" shape="1870.55,1115.51 1872.52,1113.94 1874.35,1113.47 1876.19,1113.01 1878.17,1111.45"/>
    </edge>
    <edge id=":4077324075_5" function="internal">
        <lane id=":4077324075_5_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="1.44" shape="1873.00,1117.57 1874.39,1117.16"/>
    </edge>
    <edge id=":4077324075_7" function="internal">
        <lane id=":4077324075_7_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="3.65" length="3.23" shape="1874.39,1117.16 1875.26,1117.37 1875.61,1118.19 1875.46,1119.62"/>
    </edge>
    <edge id=":4085543692_0" function="internal">
        <lane id=":4085543692_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="8.19" shape="1825.22,1041.94 1827.58,1042.41 1829.28,1042.36 1830.97,1042.33 1833.32,1042.84"/>
        <lane id=":4085543692_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="8.19" shape="1825.22,1041.94 1827.42,1042.88 1828.78,1043.88 1830.13,1044.90 1832.31,1045.88"/>
    </edge>
    <edge id=":6871836457_0" function="internal">
        <lane id=":6871836457_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="0.47" shape="1925.01,1076.87 1924.60,1076.65"/>
    </edge>
    <edge id=":6871836459_0" function="internal">
        <lane id=":6871836459_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="0.30" shape="1903.57,1066.07 1903.85,1066.17"/>
        <lane id=":6871836459_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="0.30" shape="1902.57,1069.11 1902.85,1069.21"/>
    </edge>

    <edge id="-173365377" from="4077324075" to="176888378" name="San Rafael Avenue" priority="7" type="highway.secondary">
        <lane id="-173365377_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="15.78" shape="1877.91,1121.68 1867.77,1133.77">
            <param key="origId" value="173365377"/>
        </lane>
        <lane id="-173365377_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="15.78" shape="1875.46,1119.62 1865.32,1131.71">
            <param key="origId" value="173365377"/>
        </lane>
    </edge>
    <edge id="-173381921" from="176888410" to="176888372" name="San Rafael Avenue" priority="7" type="highway.secondary">
        <lane id="-173381921_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="0.20" shape="1913.90,1080.73 1913.76,1080.88">
            <param key="origId" value="173381921"/>
        </lane>
        <lane id="-173381921_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="0.20" shape="1911.53,1078.57 1911.40,1078.72">
            <param key="origId" value="173381921"/>
        </lane>
    </edge>
    <edge id="-405551582" from="176888372" to="4077324073" name="San Rafael Avenue" priority="7" type="highway.secondary">
        <lane id="-405551582_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="24.81" shape="1910.15,1084.88 1893.58,1103.34">
            <param key="origId" value="405551582"/>
        </lane>
        <lane id="-405551582_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="24.81" shape="1907.77,1082.74 1891.20,1101.21">
            <param key="origId" value="405551582"/>
        </lane>
    </edge>
    <edge id="-405551583" from="4077324073" to="4077324075" name="San Rafael Avenue" priority="7" type="highway.secondary">
        <lane id="-405551583_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="8.35" shape="1888.45,1109.22 1883.04,1115.59">
            <param key="origId" value="405551583"/>
        </lane>
        <lane id="-405551583_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="8.35" shape="1886.01,1107.15 1880.60,1113.52">
            <param key="origId" value="405551583"/>
        </lane>
    </edge>
    <edge id="-405551584" from="16218731" to="4077324072" name="San Rafael Avenue" priority="7" type="highway.secondary">
        <lane id="-405551584_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="22.86" shape="1935.89,1049.96 1921.32,1067.57">
            <param key="origId" value="405551584"/>
        </lane>
    </edge>
    <edge id="-406492896" from="4077324072" to="176888410" name="San Rafael Avenue" priority="7" type="highway.secondary">
        <lane id="-406492896_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="0.20" shape="1921.30,1072.63 1921.16,1072.78">
            <param key="origId" value="406492896"/>
        </lane>
        <lane id="-406492896_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="0.20" shape="1918.94,1070.46 1918.81,1070.61">
            <param key="origId" value="406492896"/>
        </lane>
    </edge>
    <edge id="119257908#0" from="300944379" to="300944436" name="Ventura Freeway" priority="13" type="highway.motorway" spreadType="center" shape="535.67,1042.94 598.58,1008.33 656.80,977.72 707.97,954.28 754.45,935.62 797.02,920.94 834.86,908.69 894.82,891.45 942.18,880.65 985.63,873.06 1032.27,868.59 1082.11,866.44 1147.80,866.46 1200.06,868.22">
        <lane id="119257908#0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="696.62" shape="532.72,1037.26 595.55,1002.69 653.98,971.97 705.44,948.40 752.21,929.62 794.99,914.87 832.99,902.57 893.22,885.25 940.92,874.37 984.77,866.71 1031.83,862.20 1081.97,860.04 1147.91,860.06 1198.51,861.76">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="696.62" shape="534.26,1040.06 597.06,1005.51 655.39,974.85 706.71,951.34 753.33,932.62 796.01,917.90 833.92,905.63 894.02,888.35 941.55,877.51 985.20,869.89 1032.05,865.40 1082.04,863.24 1147.85,863.26 1198.40,864.96">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="696.62" shape="535.81,1042.87 598.58,1008.33 656.80,977.72 707.97,954.28 754.45,935.62 797.02,920.94 834.86,908.69 894.82,891.45 942.18,880.65 985.63,873.06 1032.27,868.59 1082.11,866.44 1147.80,866.46 1198.29,868.16">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#0_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="696.62" shape="537.35,1045.67 600.10,1011.15 658.21,980.59 709.23,957.22 755.57,938.62 798.03,923.98 835.80,911.75 895.62,894.55 942.81,883.79 986.06,876.23 1032.49,871.78 1082.18,869.64 1147.75,869.66 1198.19,871.36">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#0_4" index="4" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="696.62" shape="538.89,1048.47 601.61,1013.97 659.62,983.47 710.50,960.16 756.69,941.62 799.05,927.01 836.73,914.81 896.42,897.65 943.44,886.93 986.49,879.41 1032.71,874.98 1082.25,872.84 1147.69,872.86 1198.08,874.56">
            <param key="origId" value="119257908"/>
        </lane>
    </edge>
    <edge id="119257908#1" from="119257908#1-AddedOnRampNode" to="119257908#1-AddedOffRampNode" name="Ventura Freeway" priority="13" type="highway.motorway" spreadType="center" shape="1299.52,878.09 1340.46,885.27 1513.43,934.80 1532.86,943.27">
        <lane id="119257908#1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="234.68" shape="1304.57,872.48 1341.90,879.02 1515.60,928.76 1531.75,935.81">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="234.68" shape="1304.01,875.63 1341.18,882.15 1514.51,931.78 1530.47,938.74">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#1_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="234.68" shape="1303.46,878.78 1340.46,885.27 1513.43,934.80 1529.19,941.67">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#1_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="234.68" shape="1302.91,881.93 1339.74,888.39 1512.35,937.82 1527.92,944.61">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#1_4" index="4" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="234.68" shape="1302.36,885.09 1339.02,891.52 1511.26,940.84 1526.64,947.54">
            <param key="origId" value="119257908"/>
        </lane>
    </edge>
    <edge id="119257908#1-AddedOffRampEdge" from="119257908#1-AddedOffRampNode" to="1686591010" name="Ventura Freeway" priority="13" type="highway.motorway" spreadType="center" shape="1533.50,941.81 1625.17,981.77">
        <lane id="119257908#1-AddedOffRampEdge_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="94.79" shape="1540.36,936.07 1627.25,973.95">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#1-AddedOffRampEdge_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="94.79" shape="1539.08,939.01 1625.98,976.88">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#1-AddedOffRampEdge_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="94.79" shape="1537.80,941.94 1624.70,979.82">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#1-AddedOffRampEdge_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="94.79" shape="1536.53,944.87 1623.42,982.75">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#1-AddedOffRampEdge_4" index="4" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="94.79" shape="1535.25,947.81 1622.14,985.68">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#1-AddedOffRampEdge_5" index="5" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="94.79" shape="1533.97,950.74 1620.86,988.62">
            <param key="origId" value="119257908"/>
        </lane>
    </edge>
    <edge id="119257908#1-AddedOnRampEdge" from="300944436" to="119257908#1-AddedOnRampNode" name="Ventura Freeway" priority="13" type="highway.motorway" spreadType="center" shape="1200.19,866.63 1244.57,870.05 1284.39,873.82 1299.80,876.52">
        <lane id="119257908#1-AddedOnRampEdge_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="94.83" acceleration="1" shape="1202.13,858.76 1245.25,862.08 1285.46,865.89 1297.24,867.95">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#1-AddedOnRampEdge_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="94.83" shape="1201.88,861.95 1244.98,865.27 1285.03,869.06 1296.69,871.10">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#1-AddedOnRampEdge_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="94.83" shape="1201.63,865.14 1244.71,868.46 1284.60,872.23 1296.13,874.25">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#1-AddedOnRampEdge_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="94.83" shape="1201.39,868.33 1244.43,871.64 1284.18,875.41 1295.58,877.41">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#1-AddedOnRampEdge_4" index="4" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="94.83" shape="1201.14,871.52 1244.16,874.83 1283.75,878.58 1295.03,880.56">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#1-AddedOnRampEdge_5" index="5" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="94.83" shape="1200.90,874.71 1243.89,878.02 1283.32,881.75 1294.48,883.71">
            <param key="origId" value="119257908"/>
        </lane>
    </edge>
    <edge id="119257908#2" from="1686591010" to="1842086610" name="Ventura Freeway" priority="13" type="highway.motorway" spreadType="center" shape="1624.53,983.23 1869.78,1087.77 1994.87,1149.00 2147.59,1245.64">
        <lane id="119257908#2_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="583.25" shape="1628.37,977.91 1872.44,1081.95 1998.00,1143.41 2149.69,1239.40">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#2_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="583.25" shape="1627.27,980.92 1871.11,1084.86 1996.43,1146.20 2147.98,1242.10">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#2_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="583.25" shape="1626.17,983.93 1869.78,1087.77 1994.87,1149.00 2146.27,1244.80">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#2_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="583.25" shape="1625.07,986.94 1868.45,1090.68 1993.31,1151.80 2144.56,1247.51">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#2_4" index="4" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="583.25" shape="1623.97,989.95 1867.12,1093.59 1991.74,1154.59 2142.84,1250.21">
            <param key="origId" value="119257908"/>
        </lane>
    </edge>
    <edge id="119257908#3" from="1842086610" to="632089468" name="Ventura Freeway" priority="13" type="highway.motorway" spreadType="center" shape="2148.42,1244.27 2163.41,1253.28">
        <lane id="119257908#3_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="16.10" acceleration="1" shape="2153.74,1238.13 2167.53,1246.42">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#3_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="16.10" shape="2152.09,1240.88 2165.89,1249.17">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#3_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="16.10" shape="2150.44,1243.62 2164.24,1251.91">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#3_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="16.10" shape="2148.79,1246.36 2162.59,1254.65">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#3_4" index="4" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="16.10" shape="2147.14,1249.10 2160.94,1257.40">
            <param key="origId" value="119257908"/>
        </lane>
        <lane id="119257908#3_5" index="5" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="16.10" shape="2145.50,1251.85 2159.29,1260.14">
            <param key="origId" value="119257908"/>
        </lane>
    </edge>
    <edge id="119257914" from="300944378" to="300944379" name="Ventura Freeway" priority="13" type="highway.motorway" spreadType="center">
        <lane id="119257914_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="61.43" shape="479.03,1067.93 532.36,1037.46">
            <param key="origId" value="119257914"/>
        </lane>
        <lane id="119257914_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="61.43" shape="480.61,1070.71 533.95,1040.24">
            <param key="origId" value="119257914"/>
        </lane>
        <lane id="119257914_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="61.43" shape="482.20,1073.49 535.54,1043.02">
            <param key="origId" value="119257914"/>
        </lane>
        <lane id="119257914_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="61.43" shape="483.79,1076.27 537.12,1045.80">
            <param key="origId" value="119257914"/>
        </lane>
        <lane id="119257914_4" index="4" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="29.06" length="61.43" shape="485.37,1079.05 538.71,1048.57">
            <param key="origId" value="119257914"/>
        </lane>
    </edge>
    <edge id="156415534" from="300945599" to="15336477" priority="12" type="highway.motorway_link" spreadType="center" shape="521.95,1020.25 540.01,1008.22 558.07,995.41 568.23,984.26 572.07,974.76 573.50,962.14 572.58,950.34 569.27,938.55 562.84,929.17 552.45,920.63 542.10,915.23 528.62,913.03 514.38,913.98 498.33,920.51 471.55,931.77 449.11,935.99">
        <lane id="156415534_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="239.22" shape="521.95,1020.25 540.01,1008.22 558.07,995.41 568.23,984.26 572.07,974.76 573.50,962.14 572.58,950.34 569.27,938.55 562.84,929.17 552.45,920.63 542.10,915.23 528.62,913.03 514.38,913.98 498.33,920.51 471.55,931.77 449.48,935.92">
            <param key="origId" value="156415534"/>
        </lane>
    </edge>
    <edge id="173365377" from="176888378" to="4077324075" name="San Rafael Avenue" priority="7" type="highway.secondary">
        <lane id="173365377_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="15.78" shape="1857.96,1125.54 1868.10,1113.45">
            <param key="origId" value="173365377"/>
        </lane>
        <lane id="173365377_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="15.78" shape="1860.41,1127.59 1870.55,1115.51">
            <param key="origId" value="173365377"/>
        </lane>
        <lane id="173365377_2" index="2" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="15.78" shape="1862.86,1129.65 1873.00,1117.57">
            <param key="origId" value="173365377"/>
        </lane>
    </edge>
    <edge id="173381921" from="176888372" to="176888410" name="San Rafael Avenue" priority="7" type="highway.secondary">
        <lane id="173381921_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="0.20" shape="1906.66,1074.41 1906.80,1074.26">
            <param key="origId" value="173381921"/>
        </lane>
        <lane id="173381921_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="0.20" shape="1909.03,1076.57 1909.16,1076.42">
            <param key="origId" value="173381921"/>
        </lane>
    </edge>
    <edge id="173381935" from="1686591010" to="4085543692" priority="12" type="highway.motorway_link" spreadType="center" shape="1628.36,974.43 1750.27,1018.97 1829.03,1043.11">
        <lane id="173381935_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="206.98" shape="1629.49,974.84 1750.27,1018.97 1825.22,1041.94">
            <param key="origId" value="173381935"/>
        </lane>
    </edge>
    <edge id="27414342#0" from="300944442" to="300944703" name="Colorado Freeway" priority="12" type="highway.motorway_link" spreadType="center" shape="413.45,810.37 445.29,825.75 489.06,846.51 526.42,860.26 566.15,873.99 620.13,887.54 670.12,897.99 705.00,903.10 731.11,901.96">
        <lane id="27414342#0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="332.13" shape="413.45,810.37 445.29,825.75 489.06,846.51 526.42,860.26 566.15,873.99 620.13,887.54 670.12,897.99 705.00,903.10 729.48,902.03">
            <param key="origId" value="27414342"/>
        </lane>
    </edge>
    <edge id="27414342#1" from="27414342#1-AddedOnRampNode" to="300944436" name="Colorado Freeway" priority="12" type="highway.motorway_link" spreadType="center" shape="830.10,893.26 888.38,882.06 948.41,871.13 1008.48,864.14 1074.13,861.00 1200.80,858.65">
        <lane id="27414342#1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="367.07" shape="834.03,892.50 888.38,882.06 948.41,871.13 1008.48,864.14 1074.13,861.00 1198.61,858.69">
            <param key="origId" value="27414342"/>
        </lane>
    </edge>
    <edge id="27414342#1-AddedOnRampEdge" from="300944703" to="27414342#1-AddedOnRampNode" name="Colorado Freeway" priority="12" type="highway.motorway_link" spreadType="center" shape="731.13,903.56 767.40,903.13 813.85,894.75 829.80,891.68">
        <lane id="27414342#1-AddedOnRampEdge_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="94.21" acceleration="1" shape="732.61,901.94 767.25,901.53 813.56,893.18 825.57,890.87">
            <param key="origId" value="27414342"/>
        </lane>
        <lane id="27414342#1-AddedOnRampEdge_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="94.21" shape="732.65,905.14 767.55,904.73 814.14,896.32 826.17,894.01">
            <param key="origId" value="27414342"/>
        </lane>
    </edge>
    <edge id="27414345" from="15336477" to="300944703" priority="12" type="highway.motorway_link" spreadType="center" shape="449.11,935.99 469.81,920.33 491.55,911.74 511.88,902.97 532.38,896.44 561.61,891.37 586.92,890.29 615.45,893.90 661.45,901.24 695.52,904.78 731.15,905.16">
        <lane id="27414345_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="291.13" shape="449.41,935.76 469.81,920.33 491.55,911.74 511.88,902.97 532.38,896.44 561.61,891.37 586.92,890.29 615.45,893.90 661.45,901.24 695.52,904.78 729.45,905.14">
            <param key="origId" value="27414345"/>
        </lane>
    </edge>
    <edge id="27414400" from="300945586" to="300945599" priority="12" type="highway.motorway_link" spreadType="center">
        <lane id="27414400_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="60.54" shape="473.29,1056.26 521.95,1020.25">
            <param key="origId" value="27414400"/>
        </lane>
    </edge>
    <edge id="299391172#0" from="176888410" to="6871836457" priority="12" type="highway.motorway_link" spreadType="center">
        <lane id="299391172#0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="0.20" shape="1924.84,1076.78 1925.01,1076.87">
            <param key="origId" value="299391172"/>
        </lane>
    </edge>
    <edge id="299391172#1" from="6871836457" to="1842086610" priority="12" type="highway.motorway_link" spreadType="center" shape="1924.60,1076.65 1964.36,1098.40 2152.54,1237.41">
        <lane id="299391172#1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="277.93" shape="1924.60,1076.65 1964.36,1098.40 2151.45,1236.61">
            <param key="origId" value="299391172"/>
        </lane>
    </edge>
    <edge id="405551582" from="4077324073" to="176888372" name="San Rafael Avenue" priority="7" type="highway.secondary">
        <lane id="405551582_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="24.81" shape="1884.06,1094.79 1900.63,1076.33">
            <param key="origId" value="405551582"/>
        </lane>
        <lane id="405551582_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="24.81" shape="1886.44,1096.93 1903.01,1078.47">
            <param key="origId" value="405551582"/>
        </lane>
        <lane id="405551582_2" index="2" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="24.81" shape="1888.82,1099.07 1905.39,1080.61">
            <param key="origId" value="405551582"/>
        </lane>
    </edge>
    <edge id="405551583" from="4077324075" to="4077324073" name="San Rafael Avenue" priority="7" type="highway.secondary">
        <lane id="405551583_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="8.35" shape="1875.73,1109.38 1881.13,1103.01">
            <param key="origId" value="405551583"/>
        </lane>
        <lane id="405551583_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="8.35" shape="1878.17,1111.45 1883.57,1105.08">
            <param key="origId" value="405551583"/>
        </lane>
    </edge>
    <edge id="405551584" from="4077324072" to="16218731" name="San Rafael Avenue" priority="7" type="highway.secondary">
        <lane id="405551584_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="22.86" shape="1916.39,1063.49 1930.96,1045.88">
            <param key="origId" value="405551584"/>
        </lane>
        <lane id="405551584_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="22.86" shape="1918.85,1065.53 1933.43,1047.92">
            <param key="origId" value="405551584"/>
        </lane>
    </edge>
    <edge id="406492896" from="176888410" to="4077324072" name="San Rafael Avenue" priority="7" type="highway.secondary">
        <lane id="406492896_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="0.20" shape="1914.10,1066.27 1914.23,1066.13">
            <param key="origId" value="406492896"/>
        </lane>
        <lane id="406492896_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="0.20" shape="1916.45,1068.44 1916.59,1068.29">
            <param key="origId" value="406492896"/>
        </lane>
    </edge>
    <edge id="406492897#0" from="4085543692" to="6871836459" priority="12" type="highway.motorway_link" spreadType="center">
        <lane id="406492897#0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="73.99" shape="1833.32,1042.84 1903.57,1066.07">
            <param key="origId" value="406492897"/>
        </lane>
        <lane id="406492897#0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="73.99" shape="1832.31,1045.88 1902.57,1069.11">
            <param key="origId" value="406492897"/>
        </lane>
    </edge>
    <edge id="406492897#1" from="6871836459" to="176888410" priority="12" type="highway.motorway_link" spreadType="center">
        <lane id="406492897#1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="0.46" shape="1903.85,1066.17 1904.29,1066.31">
            <param key="origId" value="406492897"/>
        </lane>
        <lane id="406492897#1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="0.46" shape="1902.85,1069.21 1903.29,1069.35">
            <param key="origId" value="406492897"/>
        </lane>
    </edge>

    <tlLogic id="15336477" type="static" programID="0" offset="0">
        <phase duration="80" state="G"/>
        <phase duration="5"  state="y"/>
        <phase duration="5"  state="r"/>
    </tlLogic>
    <tlLogic id="176888410" type="static" programID="0" offset="0">
        <phase duration="39" state="GGGgrrrGGgg"/>
        <phase duration="6"  state="yyyyrrryyyy"/>
        <phase duration="39" state="rrrrGGGrrrr"/>
        <phase duration="6"  state="rrrryyyrrrr"/>
    </tlLogic>

    <junction id="119257908#1-AddedOffRampNode" type="priority" x="1532.86" y="943.27" incLanes="119257908#1_0 119257908#1_1 119257908#1_2 119257908#1_3 119257908#1_4" intLanes=":119257908#1-AddedOffRampNode_0_0 :119257908#1-AddedOffRampNode_0_1 :119257908#1-AddedOffRampNode_0_2 :119257908#1-AddedOffRampNode_0_3 :119257908#1-AddedOffRampNode_0_4 :119257908#1-AddedOffRampNode_0_5" shape="1533.33,952.21 1541.00,934.61 1537.89,934.16 1535.50,934.79 1534.13,934.84 1532.39,934.34 1526.00,949.01">
        <request index="0" response="000000" foes="000000" cont="0"/>
        <request index="1" response="000000" foes="000000" cont="0"/>
        <request index="2" response="000000" foes="000000" cont="0"/>
        <request index="3" response="000000" foes="000000" cont="0"/>
        <request index="4" response="000000" foes="000000" cont="0"/>
        <request index="5" response="000000" foes="000000" cont="0"/>
    </junction>
    <junction id="119257908#1-AddedOnRampNode" type="priority" x="1299.52" y="878.09" incLanes="119257908#1-AddedOnRampEdge_0 119257908#1-AddedOnRampEdge_1 119257908#1-AddedOnRampEdge_2 119257908#1-AddedOnRampEdge_3 119257908#1-AddedOnRampEdge_4 119257908#1-AddedOnRampEdge_5" intLanes=":119257908#1-AddedOnRampNode_0_0 :119257908#1-AddedOnRampNode_0_1 :119257908#1-AddedOnRampNode_0_2 :119257908#1-AddedOnRampNode_0_3 :119257908#1-AddedOnRampNode_0_4 :119257908#1-AddedOnRampNode_0_5" shape="1302.08,886.66 1304.84,870.90 1302.00,869.56 1300.36,867.71 1299.24,866.92 1297.51,866.37 1294.20,885.29">
        <request index="0" response="000010" foes="000010" cont="0"/>
        <request index="1" response="000000" foes="000001" cont="0"/>
        <request index="2" response="000000" foes="000000" cont="0"/>
        <request index="3" response="000000" foes="000000" cont="0"/>
        <request index="4" response="000000" foes="000000" cont="0"/>
        <request index="5" response="000000" foes="000000" cont="0"/>
    </junction>
    <junction id="15336477" type="traffic_light" x="449.11" y="935.99" incLanes="156415534_0" intLanes=":15336477_0_0" shape="450.08,937.27 448.14,934.71 449.41,937.56 448.81,934.42">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="16218731" type="priority" x="1934.66" y="1048.94" incLanes="405551584_0 405551584_1" intLanes=":16218731_0_0" shape="1934.66,1048.94 1929.73,1044.86 1934.66,1048.94">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="1686591010" type="priority" x="1624.53" y="983.23" incLanes="119257908#1-AddedOffRampEdge_0 119257908#1-AddedOffRampEdge_1 119257908#1-AddedOffRampEdge_2 119257908#1-AddedOffRampEdge_3 119257908#1-AddedOffRampEdge_4 119257908#1-AddedOffRampEdge_5" intLanes=":1686591010_0_0 :1686591010_1_0 :1686591010_1_1 :1686591010_1_2 :1686591010_1_3 :1686591010_1_4" shape="1623.42,991.45 1630.04,973.34 1627.89,972.48 1620.22,990.09">
        <request index="0" response="000000" foes="000000" cont="0"/>
        <request index="1" response="000000" foes="000000" cont="0"/>
        <request index="2" response="000000" foes="000000" cont="0"/>
        <request index="3" response="000000" foes="000000" cont="0"/>
        <request index="4" response="000000" foes="000000" cont="0"/>
        <request index="5" response="000000" foes="000000" cont="0"/>
    </junction>
    <junction id="176888372" type="priority" x="1909.25" y="1078.70" incLanes="-173381921_0 -173381921_1 405551582_0 405551582_1 405551582_2" intLanes=":176888372_0_0 :176888372_0_1 :176888372_6_0 :176888372_3_0 :176888372_3_1 :176888372_7_0" shape="1916.67,1080.06 1907.21,1071.44 1904.54,1073.14 1903.31,1073.34 1902.09,1073.55 1900.81,1074.08 1899.43,1075.26 1911.34,1085.95">
        <request index="0" response="000000" foes="100000" cont="0"/>
        <request index="1" response="000000" foes="100000" cont="0"/>
        <request index="2" response="011000" foes="011000" cont="1"/>
        <request index="3" response="000000" foes="000100" cont="0"/>
        <request index="4" response="000000" foes="000100" cont="0"/>
        <request index="5" response="000011" foes="000011" cont="1"/>
    </junction>
    <junction id="176888378" type="priority" x="1864.09" y="1130.68" incLanes="-173365377_0 -173365377_1" intLanes=":176888378_0_0" shape="1864.09,1130.68 1868.99,1134.79 1864.09,1130.68">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="176888410" type="traffic_light" x="1915.60" y="1071.73" incLanes="-406492896_0 -406492896_1 406492897#1_0 406492897#1_1 173381921_0 173381921_1" intLanes=":176888410_0_0 :176888410_1_0 :176888410_1_1 :176888410_11_0 :176888410_4_0 :176888410_5_0 :176888410_6_0 :176888410_7_0 :176888410_7_1 :176888410_12_0 :176888410_13_0" shape="1924.48,1078.41 1926.01,1075.60 1925.21,1070.74 1915.80,1062.07 1904.79,1064.79 1902.79,1070.87 1903.89,1075.08 1913.35,1083.70">
        <request index="0"  response="00000100000" foes="01000100000" cont="0"/>
        <request index="1"  response="00001100000" foes="11001100000" cont="0"/>
        <request index="2"  response="00001100000" foes="11001100000" cont="0"/>
        <request index="3"  response="00110000000" foes="00110000000" cont="1"/>
        <request index="4"  response="00000000000" foes="00110000000" cont="0"/>
        <request index="5"  response="01000000000" foes="01110000111" cont="0"/>
        <request index="6"  response="01000000000" foes="11110000110" cont="0"/>
        <request index="7"  response="00001110000" foes="00001111000" cont="0"/>
        <request index="8"  response="00001110000" foes="00001111000" cont="0"/>
        <request index="9"  response="00001100111" foes="00001100111" cont="1"/>
        <request index="10" response="00001000110" foes="00001000110" cont="1"/>
    </junction>
    <junction id="1842086610" type="priority" x="2147.59" y="1245.64" incLanes="299391172#1_0 119257908#2_0 119257908#2_1 119257908#2_2 119257908#2_3 119257908#2_4" intLanes=":1842086610_0_0 :1842086610_1_0 :1842086610_1_1 :1842086610_1_2 :1842086610_1_3 :1842086610_1_4" shape="2144.67,1253.22 2154.56,1236.76 2153.71,1236.24 2153.41,1236.05 2153.12,1235.85 2152.78,1235.60 2152.31,1235.25 2141.99,1251.56">
        <request index="0" response="000000" foes="000000" cont="0"/>
        <request index="1" response="000000" foes="000000" cont="0"/>
        <request index="2" response="000000" foes="000000" cont="0"/>
        <request index="3" response="000000" foes="000000" cont="0"/>
        <request index="4" response="000000" foes="000000" cont="0"/>
        <request index="5" response="000000" foes="000000" cont="0"/>
    </junction>
    <junction id="27414342#1-AddedOnRampNode" type="priority" x="830.10" y="893.26" incLanes="27414342#1-AddedOnRampEdge_0 27414342#1-AddedOnRampEdge_1" intLanes=":27414342#1-AddedOnRampNode_0_0" shape="834.33,894.08 833.73,890.93 830.59,890.69 828.40,889.54 827.07,889.19 825.27,889.29 826.47,895.58">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="300944378" type="dead_end" x="482.20" y="1073.49" incLanes="" intLanes="" shape="486.17,1080.44 478.23,1066.54"/>
    <junction id="300944379" type="priority" x="535.67" y="1042.94" incLanes="119257914_0 119257914_1 119257914_2 119257914_3 119257914_4" intLanes=":300944379_0_0 :300944379_0_1 :300944379_0_2 :300944379_0_3 :300944379_0_4" shape="539.66,1049.87 531.95,1035.86 531.57,1036.07 539.50,1049.96">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="300944436" type="priority" x="1200.06" y="868.22" incLanes="119257908#0_0 119257908#0_1 119257908#0_2 119257908#0_3 119257908#0_4 27414342#1_0" intLanes=":300944436_0_0 :300944436_0_1 :300944436_0_2 :300944436_0_3 :300944436_0_4 :300944436_5_0" shape="1200.77,876.30 1202.25,857.16 1200.92,857.07 1200.46,857.06 1200.00,857.06 1198.67,857.09 1198.02,876.16">
        <request index="0" response="000000" foes="000000" cont="0"/>
        <request index="1" response="000000" foes="000000" cont="0"/>
        <request index="2" response="000000" foes="000000" cont="0"/>
        <request index="3" response="000000" foes="000000" cont="0"/>
        <request index="4" response="000000" foes="000000" cont="0"/>
        <request index="5" response="000000" foes="000000" cont="0"/>
    </junction>
    <junction id="300944442" type="dead_end" x="413.45" y="810.37" incLanes="" intLanes="" shape="412.75,811.81 414.15,808.93"/>
    <junction id="300944703" type="priority" x="731.15" y="905.16" incLanes="27414345_0 27414342#0_0" intLanes=":300944703_0_0 :300944703_1_0" shape="732.67,906.74 732.59,900.34 729.50,900.43 729.43,906.74">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="300945586" type="dead_end" x="473.29" y="1056.26" incLanes="" intLanes="" shape="474.24,1057.55 472.34,1054.97"/>
    <junction id="300945599" type="priority" x="521.95" y="1020.25" incLanes="27414400_0" intLanes=":300945599_0_0" shape="522.91,1021.53 521.14,1018.87 520.93,1019.02 522.83,1021.59">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="4077324072" type="priority" x="1917.58" y="1069.58" incLanes="-405551584_0 406492896_0 406492896_1" intLanes=":4077324072_0_0 :4077324072_0_1 :4077324072_6_0 :4077324072_3_0 :4077324072_3_1 :4077324072_7_0" shape="1922.55,1068.59 1915.15,1062.47 1910.18,1068.17 1919.60,1076.84">
        <request index="0" response="000000" foes="100000" cont="0"/>
        <request index="1" response="000000" foes="100000" cont="0"/>
        <request index="2" response="011000" foes="011000" cont="1"/>
        <request index="3" response="000000" foes="000100" cont="0"/>
        <request index="4" response="000000" foes="000100" cont="0"/>
        <request index="5" response="000011" foes="000011" cont="1"/>
    </junction>
    <junction id="4077324073" type="priority" x="1887.35" y="1103.10" incLanes="-405551582_0 -405551582_1 405551583_0 405551583_1" intLanes=":4077324073_0_0 :4077324073_0_1 :4077324073_7_0 :4077324073_3_0 :4077324073_3_1 :4077324073_3_2 :4077324073_8_0" shape="1894.77,1104.41 1882.86,1093.73 1881.43,1096.57 1881.35,1097.82 1881.29,1099.08 1880.91,1100.43 1879.91,1101.98 1889.67,1110.26">
        <request index="0" response="0000000" foes="1000000" cont="0"/>
        <request index="1" response="0000000" foes="1000000" cont="0"/>
        <request index="2" response="0111000" foes="0111000" cont="1"/>
        <request index="3" response="0000000" foes="0000100" cont="0"/>
        <request index="4" response="0000000" foes="0000100" cont="0"/>
        <request index="5" response="0000000" foes="0000100" cont="0"/>
        <request index="6" response="0000011" foes="0000011" cont="1"/>
    </junction>
    <junction id="4077324075" type="priority" x="1876.80" y="1115.53" incLanes="-405551583_0 -405551583_1 173365377_0 173365377_1 173365377_2" intLanes=":4077324075_0_0 :4077324075_0_1 :4077324075_6_0 :4077324075_3_0 :4077324075_3_1 :4077324075_7_0" shape="1884.26,1116.63 1874.51,1108.34 1871.90,1110.13 1869.47,1110.63 1868.21,1111.20 1866.88,1112.42 1879.13,1122.71">
        <request index="0" response="000000" foes="100000" cont="0"/>
        <request index="1" response="000000" foes="100000" cont="0"/>
        <request index="2" response="011000" foes="011000" cont="1"/>
        <request index="3" response="000000" foes="000100" cont="0"/>
        <request index="4" response="000000" foes="000100" cont="0"/>
        <request index="5" response="000011" foes="000011" cont="1"/>
    </junction>
    <junction id="4085543692" type="priority" x="1829.03" y="1043.11" incLanes="173381935_0" intLanes=":4085543692_0_0 :4085543692_0_1" shape="1831.81,1047.40 1833.82,1041.32 1830.85,1040.78 1829.76,1040.84 1828.67,1040.90 1827.38,1040.81 1825.69,1040.41 1824.75,1043.47 1827.44,1044.73 1828.29,1045.40 1829.13,1046.08 1830.22,1046.75">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="632089468" type="dead_end" x="2162.59" y="1254.65" incLanes="119257908#3_0 119257908#3_1 119257908#3_2 119257908#3_3 119257908#3_4 119257908#3_5" intLanes="" shape="2168.36,1245.05 2158.47,1261.51"/>
    <junction id="6871836457" type="priority" x="1924.60" y="1076.65" incLanes="299391172#0_0" intLanes=":6871836457_0_0" shape="1923.83,1078.05 1925.37,1075.25 1923.83,1078.05">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="6871836459" type="priority" x="1903.21" y="1067.64" incLanes="406492897#0_0 406492897#0_1" intLanes=":6871836459_0_0 :6871836459_0_1" shape="1902.35,1070.73 1904.36,1064.65 1904.07,1064.55 1902.06,1070.63">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>

    <junction id=":176888372_6_0" type="internal" x="1910.00" y="1079.07" incLanes=":176888372_2_0 405551582_0 405551582_1" intLanes=":176888372_3_0 :176888372_3_1"/>
    <junction id=":176888372_7_0" type="internal" x="1906.79" y="1080.25" incLanes=":176888372_5_0 -173381921_0 -173381921_1" intLanes=":176888372_0_0 :176888372_0_1"/>
    <junction id=":176888410_11_0" type="internal" x="1917.41" y="1070.95" incLanes=":176888410_3_0 173381921_0 173381921_1 406492897#1_0" intLanes=":176888410_4_0 :176888410_7_0 :176888410_7_1"/>
    <junction id=":176888410_12_0" type="internal" x="1911.89" y="1074.48" incLanes=":176888410_9_0 -406492896_0 -406492896_1" intLanes=":176888410_0_0 :176888410_1_0 :176888410_1_1 :176888410_5_0 :176888410_6_0"/>
    <junction id=":176888410_13_0" type="internal" x="1910.56" y="1076.07" incLanes=":176888410_10_0 -406492896_0 -406492896_1 406492897#1_1" intLanes=":176888410_1_0 :176888410_1_1 :176888410_6_0"/>
    <junction id=":4077324072_6_0" type="internal" x="1919.94" y="1067.99" incLanes=":4077324072_2_0 406492896_0 406492896_1" intLanes=":4077324072_3_0 :4077324072_3_1"/>
    <junction id=":4077324072_7_0" type="internal" x="1917.99" y="1067.95" incLanes=":4077324072_5_0 -405551584_0" intLanes=":4077324072_0_0 :4077324072_0_1"/>
    <junction id=":4077324073_7_0" type="internal" x="1889.80" y="1101.56" incLanes=":4077324073_2_0 405551583_0 405551583_1" intLanes=":4077324073_3_0 :4077324073_3_1 :4077324073_3_2"/>
    <junction id=":4077324073_8_0" type="internal" x="1884.95" y="1104.69" incLanes=":4077324073_6_0 -405551582_0 -405551582_1" intLanes=":4077324073_0_0 :4077324073_0_1"/>
    <junction id=":4077324075_6_0" type="internal" x="1879.22" y="1113.92" incLanes=":4077324075_2_0 173365377_0 173365377_1" intLanes=":4077324075_3_0 :4077324075_3_1"/>
    <junction id=":4077324075_7_0" type="internal" x="1874.39" y="1117.16" incLanes=":4077324075_5_0 -405551583_0 -405551583_1" intLanes=":4077324075_0_0 :4077324075_0_1"/>

    <connection from="-173365377" to="173365377" fromLane="1" toLane="2" via=":176888378_0_0" dir="t" state="M"/>
    <connection from="-173381921" to="-405551582" fromLane="0" toLane="0" via=":176888372_0_0" dir="s" state="M"/>
    <connection from="-173381921" to="-405551582" fromLane="1" toLane="1" via=":176888372_0_1" dir="s" state="M"/>
    <connection from="-173381921" to="173381921" fromLane="1" toLane="1" via=":176888372_2_0" dir="t" state="m"/>
    <connection from="-405551582" to="-405551583" fromLane="0" toLane="0" via=":4077324073_0_0" dir="s" state="M"/>
    <connection from="-405551582" to="-405551583" fromLane="1" toLane="1" via=":4077324073_0_1" dir="s" state="M"/>
    <connection from="-405551582" to="405551582" fromLane="1" toLane="2" via=":4077324073_2_0" dir="t" state="m"/>
    <connection from="-405551583" to="-173365377" fromLane="0" toLane="0" via=":4077324075_0_0" dir="s" state="M"/>
    <connection from="-405551583" to="-173365377" fromLane="1" toLane="1" via=":4077324075_0_1" dir="s" state="M"/>
    <connection from="-405551583" to="405551583" fromLane="1" toLane="1" via=":4077324075_2_0" dir="t" state="m"/>
    <connection from="-405551584" to="-406492896" fromLane="0" toLane="0" via=":4077324072_0_0" dir="s" state="M"/>
    <connection from="-405551584" to="-406492896" fromLane="0" toLane="1" via=":4077324072_0_1" dir="s" state="M"/>
    <connection from="-405551584" to="405551584" fromLane="0" toLane="1" via=":4077324072_2_0" dir="t" state="m"/>
    <connection from="-406492896" to="299391172#0" fromLane="0" toLane="0" via=":176888410_0_0" tl="176888410" linkIndex="0" dir="r" state="o"/>
    <connection from="-406492896" to="-173381921" fromLane="0" toLane="0" via=":176888410_1_0" tl="176888410" linkIndex="1" dir="s" state="o"/>
    <connection from="-406492896" to="-173381921" fromLane="1" toLane="1" via=":176888410_1_1" tl="176888410" linkIndex="2" dir="s" state="o"/>
    <connection from="-406492896" to="406492896" fromLane="1" toLane="1" via=":176888410_3_0" tl="176888410" linkIndex="3" dir="t" state="o"/>
    <connection from="119257908#0" to="119257908#1-AddedOnRampEdge" fromLane="0" toLane="1" via=":300944436_0_0" dir="s" state="M"/>
    <connection from="119257908#0" to="119257908#1-AddedOnRampEdge" fromLane="1" toLane="2" via=":300944436_0_1" dir="s" state="M"/>
    <connection from="119257908#0" to="119257908#1-AddedOnRampEdge" fromLane="2" toLane="3" via=":300944436_0_2" dir="s" state="M"/>
    <connection from="119257908#0" to="119257908#1-AddedOnRampEdge" fromLane="3" toLane="4" via=":300944436_0_3" dir="s" state="M"/>
    <connection from="119257908#0" to="119257908#1-AddedOnRampEdge" fromLane="4" toLane="5" via=":300944436_0_4" dir="s" state="M"/>
    <connection from="119257908#1" to="119257908#1-AddedOffRampEdge" fromLane="0" toLane="0" via=":119257908#1-AddedOffRampNode_0_0" dir="s" state="M"/>
    <connection from="119257908#1" to="119257908#1-AddedOffRampEdge" fromLane="0" toLane="1" via=":119257908#1-AddedOffRampNode_0_1" dir="s" state="M"/>
    <connection from="119257908#1" to="119257908#1-AddedOffRampEdge" fromLane="1" toLane="2" via=":119257908#1-AddedOffRampNode_0_2" dir="s" state="M"/>
    <connection from="119257908#1" to="119257908#1-AddedOffRampEdge" fromLane="2" toLane="3" via=":119257908#1-AddedOffRampNode_0_3" dir="s" state="M"/>
    <connection from="119257908#1" to="119257908#1-AddedOffRampEdge" fromLane="3" toLane="4" via=":119257908#1-AddedOffRampNode_0_4" dir="s" state="M"/>
    <connection from="119257908#1" to="119257908#1-AddedOffRampEdge" fromLane="4" toLane="5" via=":119257908#1-AddedOffRampNode_0_5" dir="s" state="M"/>
    <connection from="119257908#1-AddedOffRampEdge" to="173381935" fromLane="0" toLane="0" via=":1686591010_0_0" dir="s" state="M"/>
    <connection from="119257908#1-AddedOffRampEdge" to="119257908#2" fromLane="1" toLane="0" via=":1686591010_1_0" dir="s" state="M"/>
    <connection from="119257908#1-AddedOffRampEdge" to="119257908#2" fromLane="2" toLane="1" via=":1686591010_1_1" dir="s" state="M"/>
    <connection from="119257908#1-AddedOffRampEdge" to="119257908#2" fromLane="3" toLane="2" via=":1686591010_1_2" dir="s" state="M"/>
    <connection from="119257908#1-AddedOffRampEdge" to="119257908#2" fromLane="4" toLane="3" via=":1686591010_1_3" dir="s" state="M"/>
    <connection from="119257908#1-AddedOffRampEdge" to="119257908#2" fromLane="5" toLane="4" via=":1686591010_1_4" dir="s" state="M"/>
    <connection from="119257908#1-AddedOnRampEdge" to="119257908#1" fromLane="0" toLane="0" via=":119257908#1-AddedOnRampNode_0_0" dir="s" state="m"/>
    <connection from="119257908#1-AddedOnRampEdge" to="119257908#1" fromLane="1" toLane="0" via=":119257908#1-AddedOnRampNode_0_1" dir="s" state="M"/>
    <connection from="119257908#1-AddedOnRampEdge" to="119257908#1" fromLane="2" toLane="1" via=":119257908#1-AddedOnRampNode_0_2" dir="s" state="M"/>
    <connection from="119257908#1-AddedOnRampEdge" to="119257908#1" fromLane="3" toLane="2" via=":119257908#1-AddedOnRampNode_0_3" dir="s" state="M"/>
    <connection from="119257908#1-AddedOnRampEdge" to="119257908#1" fromLane="4" toLane="3" via=":119257908#1-AddedOnRampNode_0_4" dir="s" state="M"/>
    <connection from="119257908#1-AddedOnRampEdge" to="119257908#1" fromLane="5" toLane="4" via=":119257908#1-AddedOnRampNode_0_5" dir="s" state="M"/>
    <connection from="119257908#2" to="119257908#3" fromLane="0" toLane="1" via=":1842086610_1_0" dir="s" state="M"/>
    <connection from="119257908#2" to="119257908#3" fromLane="1" toLane="2" via=":1842086610_1_1" dir="s" state="M"/>
    <connection from="119257908#2" to="119257908#3" fromLane="2" toLane="3" via=":1842086610_1_2" dir="s" state="M"/>
    <connection from="119257908#2" to="119257908#3" fromLane="3" toLane="4" via=":1842086610_1_3" dir="s" state="M"/>
    <connection from="119257908#2" to="119257908#3" fromLane="4" toLane="5" via=":1842086610_1_4" dir="s" state="M"/>
    <connection from="119257914" to="119257908#0" fromLane="0" toLane="0" via=":300944379_0_0" dir="s" state="M"/>
    <connection from="119257914" to="119257908#0" fromLane="1" toLane="1" via=":300944379_0_1" dir="s" state="M"/>
    <connection from="119257914" to="119257908#0" fromLane="2" toLane="2" via=":300944379_0_2" dir="s" state="M"/>
    <connection from="119257914" to="119257908#0" fromLane="3" toLane="3" via=":300944379_0_3" dir="s" state="M"/>
    <connection from="119257914" to="119257908#0" fromLane="4" toLane="4" via=":300944379_0_4" dir="s" state="M"/>
    <connection from="156415534" to="27414345" fromLane="0" toLane="0" via=":15336477_0_0" tl="15336477" linkIndex="0" dir="t" state="O"/>
    <connection from="173365377" to="405551583" fromLane="0" toLane="0" via=":4077324075_3_0" dir="s" state="M"/>
    <connection from="173365377" to="405551583" fromLane="1" toLane="1" via=":4077324075_3_1" dir="s" state="M"/>
    <connection from="173365377" to="-173365377" fromLane="2" toLane="1" via=":4077324075_5_0" dir="t" state="m"/>
    <connection from="173381921" to="406492896" fromLane="0" toLane="0" via=":176888410_7_0" tl="176888410" linkIndex="7" dir="s" state="o"/>
    <connection from="173381921" to="406492896" fromLane="1" toLane="1" via=":176888410_7_1" tl="176888410" linkIndex="8" dir="s" state="o"/>
    <connection from="173381921" to="299391172#0" fromLane="1" toLane="0" via=":176888410_9_0" tl="176888410" linkIndex="9" dir="l" state="o"/>
    <connection from="173381921" to="-173381921" fromLane="1" toLane="1" via=":176888410_10_0" tl="176888410" linkIndex="10" dir="t" state="o"/>
    <connection from="173381935" to="406492897#0" fromLane="0" toLane="0" via=":4085543692_0_0" dir="s" state="M"/>
    <connection from="173381935" to="406492897#0" fromLane="0" toLane="1" via=":4085543692_0_1" dir="s" state="M"/>
    <connection from="27414342#0" to="27414342#1-AddedOnRampEdge" fromLane="0" toLane="0" via=":300944703_1_0" dir="s" state="M"/>
    <connection from="27414342#1" to="119257908#1-AddedOnRampEdge" fromLane="0" toLane="0" via=":300944436_5_0" dir="s" state="M"/>
    <connection from="27414342#1-AddedOnRampEdge" to="27414342#1" fromLane="1" toLane="0" via=":27414342#1-AddedOnRampNode_0_0" dir="s" state="M"/>
    <connection from="27414345" to="27414342#1-AddedOnRampEdge" fromLane="0" toLane="1" via=":300944703_0_0" dir="s" state="M"/>
    <connection from="27414400" to="156415534" fromLane="0" toLane="0" via=":300945599_0_0" dir="s" state="M"/>
    <connection from="299391172#0" to="299391172#1" fromLane="0" toLane="0" via=":6871836457_0_0" dir="s" state="M"/>
    <connection from="299391172#1" to="119257908#3" fromLane="0" toLane="0" via=":1842086610_0_0" dir="s" state="M"/>
    <connection from="405551582" to="173381921" fromLane="0" toLane="0" via=":176888372_3_0" dir="s" state="M"/>
    <connection from="405551582" to="173381921" fromLane="1" toLane="1" via=":176888372_3_1" dir="s" state="M"/>
    <connection from="405551582" to="-405551582" fromLane="2" toLane="1" via=":176888372_5_0" dir="t" state="m"/>
    <connection from="405551583" to="405551582" fromLane="0" toLane="0" via=":4077324073_3_0" dir="s" state="M"/>
    <connection from="405551583" to="405551582" fromLane="1" toLane="1" via=":4077324073_3_1" dir="s" state="M"/>
    <connection from="405551583" to="405551582" fromLane="1" toLane="2" via=":4077324073_3_2" dir="s" state="M"/>
    <connection from="405551583" to="-405551583" fromLane="1" toLane="1" via=":4077324073_6_0" dir="t" state="m"/>
    <connection from="405551584" to="-405551584" fromLane="1" toLane="0" via=":16218731_0_0" dir="t" state="M"/>
    <connection from="406492896" to="405551584" fromLane="0" toLane="0" via=":4077324072_3_0" dir="s" state="M"/>
    <connection from="406492896" to="405551584" fromLane="1" toLane="1" via=":4077324072_3_1" dir="s" state="M"/>
    <connection from="406492896" to="-406492896" fromLane="1" toLane="1" via=":4077324072_5_0" dir="t" state="m"/>
    <connection from="406492897#0" to="406492897#1" fromLane="0" toLane="0" via=":6871836459_0_0" dir="s" state="M"/>
    <connection from="406492897#0" to="406492897#1" fromLane="1" toLane="1" via=":6871836459_0_1" dir="s" state="M"/>
    <connection from="406492897#1" to="406492896" fromLane="0" toLane="0" via=":176888410_4_0" tl="176888410" linkIndex="4" dir="r" state="O"/>
    <connection from="406492897#1" to="299391172#0" fromLane="0" toLane="0" via=":176888410_5_0" tl="176888410" linkIndex="5" dir="s" state="O"/>
    <connection from="406492897#1" to="-173381921" fromLane="1" toLane="1" via=":176888410_6_0" tl="176888410" linkIndex="6" dir="l" state="O"/>

    <connection from=":119257908#1-AddedOffRampNode_0" to="119257908#1-AddedOffRampEdge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":119257908#1-AddedOffRampNode_0" to="119257908#1-AddedOffRampEdge" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":119257908#1-AddedOffRampNode_0" to="119257908#1-AddedOffRampEdge" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":119257908#1-AddedOffRampNode_0" to="119257908#1-AddedOffRampEdge" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":119257908#1-AddedOffRampNode_0" to="119257908#1-AddedOffRampEdge" fromLane="4" toLane="4" dir="s" state="M"/>
    <connection from=":119257908#1-AddedOffRampNode_0" to="119257908#1-AddedOffRampEdge" fromLane="5" toLane="5" dir="s" state="M"/>
    <connection from=":119257908#1-AddedOnRampNode_0" to="119257908#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":119257908#1-AddedOnRampNode_0" to="119257908#1" fromLane="1" toLane="0" dir="s" state="M"/>
    <connection from=":119257908#1-AddedOnRampNode_0" to="119257908#1" fromLane="2" toLane="1" dir="s" state="M"/>
    <connection from=":119257908#1-AddedOnRampNode_0" to="119257908#1" fromLane="3" toLane="2" dir="s" state="M"/>
    <connection from=":119257908#1-AddedOnRampNode_0" to="119257908#1" fromLane="4" toLane="3" dir="s" state="M"/>
    <connection from=":119257908#1-AddedOnRampNode_0" to="119257908#1" fromLane="5" toLane="4" dir="s" state="M"/>
    <connection from=":15336477_0" to="27414345" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":16218731_0" to="-405551584" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":1686591010_0" to="173381935" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1686591010_1" to="119257908#2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1686591010_1" to="119257908#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":1686591010_1" to="119257908#2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":1686591010_1" to="119257908#2" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":1686591010_1" to="119257908#2" fromLane="4" toLane="4" dir="s" state="M"/>
    <connection from=":176888372_0" to="-405551582" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":176888372_0" to="-405551582" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":176888372_2" to="173381921" fromLane="0" toLane="1" via=":176888372_6_0" dir="t" state="m"/>
    <connection from=":176888372_6" to="173381921" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":176888372_3" to="173381921" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":176888372_3" to="173381921" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":176888372_5" to="-405551582" fromLane="0" toLane="1" via=":176888372_7_0" dir="t" state="m"/>
    <connection from=":176888372_7" to="-405551582" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":176888378_0" to="173365377" fromLane="0" toLane="2" dir="t" state="M"/>
    <connection from=":176888410_0" to="299391172#0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":176888410_1" to="-173381921" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":176888410_1" to="-173381921" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":176888410_3" to="406492896" fromLane="0" toLane="1" via=":176888410_11_0" dir="t" state="m"/>
    <connection from=":176888410_11" to="406492896" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":176888410_4" to="406492896" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":176888410_5" to="299391172#0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":176888410_6" to="-173381921" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":176888410_7" to="406492896" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":176888410_7" to="406492896" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":176888410_9" to="299391172#0" fromLane="0" toLane="0" via=":176888410_12_0" dir="l" state="m"/>
    <connection from=":176888410_12" to="299391172#0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":176888410_10" to="-173381921" fromLane="0" toLane="1" via=":176888410_13_0" dir="t" state="m"/>
    <connection from=":176888410_13" to="-173381921" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":1842086610_0" to="119257908#3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1842086610_1" to="119257908#3" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":1842086610_1" to="119257908#3" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":1842086610_1" to="119257908#3" fromLane="2" toLane="3" dir="s" state="M"/>
    <connection from=":1842086610_1" to="119257908#3" fromLane="3" toLane="4" dir="s" state="M"/>
    <connection from=":1842086610_1" to="119257908#3" fromLane="4" toLane="5" dir="s" state="M"/>
    <connection from=":27414342#1-AddedOnRampNode_0" to="27414342#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":300944379_0" to="119257908#0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":300944379_0" to="119257908#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":300944379_0" to="119257908#0" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":300944379_0" to="119257908#0" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":300944379_0" to="119257908#0" fromLane="4" toLane="4" dir="s" state="M"/>
    <connection from=":300944436_0" to="119257908#1-AddedOnRampEdge" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":300944436_0" to="119257908#1-AddedOnRampEdge" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":300944436_0" to="119257908#1-AddedOnRampEdge" fromLane="2" toLane="3" dir="s" state="M"/>
    <connection from=":300944436_0" to="119257908#1-AddedOnRampEdge" fromLane="3" toLane="4" dir="s" state="M"/>
    <connection from=":300944436_0" to="119257908#1-AddedOnRampEdge" fromLane="4" toLane="5" dir="s" state="M"/>
    <connection from=":300944436_5" to="119257908#1-AddedOnRampEdge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":300944703_0" to="27414342#1-AddedOnRampEdge" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":300944703_1" to="27414342#1-AddedOnRampEdge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":300945599_0" to="156415534" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4077324072_0" to="-406492896" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4077324072_0" to="-406492896" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":4077324072_2" to="405551584" fromLane="0" toLane="1" via=":4077324072_6_0" dir="t" state="m"/>
    <connection from=":4077324072_6" to="405551584" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":4077324072_3" to="405551584" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4077324072_3" to="405551584" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":4077324072_5" to="-406492896" fromLane="0" toLane="1" via=":4077324072_7_0" dir="t" state="m"/>
    <connection from=":4077324072_7" to="-406492896" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":4077324073_0" to="-405551583" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4077324073_0" to="-405551583" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":4077324073_2" to="405551582" fromLane="0" toLane="2" via=":4077324073_7_0" dir="t" state="m"/>
    <connection from=":4077324073_7" to="405551582" fromLane="0" toLane="2" dir="t" state="M"/>
    <connection from=":4077324073_3" to="405551582" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4077324073_3" to="405551582" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":4077324073_3" to="405551582" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":4077324073_6" to="-405551583" fromLane="0" toLane="1" via=":4077324073_8_0" dir="t" state="m"/>
    <connection from=":4077324073_8" to="-405551583" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":4077324075_0" to="-173365377" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4077324075_0" to="-173365377" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":4077324075_2" to="405551583" fromLane="0" toLane="1" via=":4077324075_6_0" dir="t" state="m"/>
    <connection from=":4077324075_6" to="405551583" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":4077324075_3" to="405551583" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4077324075_3" to="405551583" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":4077324075_5" to="-173365377" fromLane="0" toLane="1" via=":4077324075_7_0" dir="t" state="m"/>
    <connection from=":4077324075_7" to="-173365377" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":4085543692_0" to="406492897#0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4085543692_0" to="406492897#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":6871836457_0" to="299391172#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":6871836459_0" to="406492897#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":6871836459_0" to="406492897#1" fromLane="1" toLane="1" dir="s" state="M"/>

</net>
