<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-16T02:00:07.474473+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <sumo-net-file value="step2_cut.net.xml"/>
        <connection-files value="i24_nashville.ramp.con.xml"/>
    </input>

    <output>
        <output-file value="i24_nashville.net.xml"/>
    </output>

    <processing>
        <geometry.min-radius.fix.railways value="false"/>
        <geometry.avoid-overlap value="false"/>
        <geometry.max-grade.fix value="false"/>
        <offset.disable-normalization value="true"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
        <junctions.corner-detail value="0"/>
        <junctions.limit-turn-speed value="-1.00"/>
    </junctions>

</netconvertConfiguration>
-->

<net version="1.20" avoidOverlap="0" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="-523953.70,-3968336.93" convBoundary="11935.52,12812.87,14681.22,15508.60" origBoundary="-86.734568,35.858761,-86.485704,36.081923" projParameter="+proj=utm +zone=16 +ellps=WGS84 +datum=WGS84 +units=m +no_defs"/>

    <type id="highway.motorway" priority="13" numLanes="2" speed="44.44" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" oneway="1"/>
    <type id="highway.motorway_link" priority="12" numLanes="1" speed="22.22" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" oneway="1"/>
    <type id="highway.secondary" priority="7" numLanes="2" speed="27.78" disallow="tram rail_urban rail rail_electric ship" oneway="0"/>

    <edge id=":1241356094_0" function="internal">
        <lane id=":1241356094_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="26.75" length="3.03" shape="12913.98,14740.13 12916.42,14738.32"/>
    </edge>
    <edge id=":1241356094_1" function="internal">
        <lane id=":1241356094_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="3.00" shape="12915.99,14742.71 12918.37,14740.86"/>
        <lane id=":1241356094_1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="3.00" shape="12917.96,14745.23 12920.33,14743.39"/>
        <lane id=":1241356094_1_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="3.00" shape="12919.92,14747.76 12922.28,14745.92"/>
        <lane id=":1241356094_1_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="3.00" shape="12921.89,14750.28 12924.24,14748.46"/>
    </edge>
    <edge id=":1241356304_0" function="internal">
        <lane id=":1241356304_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="4.67" shape="12355.68,14794.95 12356.36,14793.68 12357.12,14793.21 12357.95,14793.53 12358.86,14794.65"/>
    </edge>
    <edge id=":1241356401_0" function="internal">
        <lane id=":1241356401_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="26.75" length="23.78" shape="12480.40,15080.52 12486.42,15075.27 12490.77,15070.54 12493.98,15066.47 12496.58,15063.19"/>
    </edge>
    <edge id=":1241356401_1" function="internal">
        <lane id=":1241356401_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="23.76" shape="12480.40,15080.52 12499.30,15066.09"/>
        <lane id=":1241356401_1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="23.76" shape="12482.36,15083.04 12501.25,15068.62"/>
        <lane id=":1241356401_1_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="23.76" shape="12484.33,15085.57 12503.21,15071.16"/>
        <lane id=":1241356401_1_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="23.76" shape="12486.29,15088.10 12505.16,15073.70"/>
    </edge>
    <edge id=":173720363#1-AddedOffRampNode_0" function="internal">
        <lane id=":173720363#1-AddedOffRampNode_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="8.16" shape="14283.79,13452.72 14284.93,13450.48 14285.02,13448.59 14285.12,13446.70 14286.26,13444.46"/>
        <lane id=":173720363#1-AddedOffRampNode_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="8.16" shape="14283.79,13452.72 14288.76,13446.45"/>
        <lane id=":173720363#1-AddedOffRampNode_0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="8.16" shape="14286.30,13454.71 14291.27,13448.44"/>
        <lane id=":173720363#1-AddedOffRampNode_0_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="8.16" shape="14288.80,13456.70 14293.77,13450.43"/>
        <lane id=":173720363#1-AddedOffRampNode_0_4" index="4" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="8.16" shape="14291.31,13458.69 14296.28,13452.42"/>
    </edge>
    <edge id=":173720363#1-AddedOnRampNode_0" function="internal">
        <lane id=":173720363#1-AddedOnRampNode_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="8.00" shape="12993.20,14683.10 12999.53,14678.21"/>
        <lane id=":173720363#1-AddedOnRampNode_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="8.00" shape="12995.16,14685.63 13001.49,14680.74"/>
        <lane id=":173720363#1-AddedOnRampNode_0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="8.00" shape="12997.11,14688.17 13003.44,14683.27"/>
        <lane id=":173720363#1-AddedOnRampNode_0_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="8.00" shape="12999.07,14690.70 13005.40,14685.81"/>
    </edge>
    <edge id=":1844867719_0" function="internal">
        <lane id=":1844867719_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="26.75" length="3.17" shape="14344.99,13370.51 14345.58,13369.77 14345.96,13369.26 14346.32,13368.72 14346.83,13367.93"/>
    </edge>
    <edge id=":1844867719_1" function="internal">
        <lane id=":1844867719_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="3.23" shape="14347.50,13372.50 14349.47,13370.00"/>
        <lane id=":1844867719_1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="3.23" shape="14350.00,13374.49 14351.99,13371.97"/>
        <lane id=":1844867719_1_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="3.23" shape="14352.51,13376.48 14354.51,13373.93"/>
        <lane id=":1844867719_1_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="3.23" shape="14355.02,13378.47 14357.04,13375.90"/>
    </edge>
    <edge id=":1844879453_0" function="internal">
        <lane id=":1844879453_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="30.64" shape="12359.96,14874.60 12359.70,14866.32 12359.98,14857.42 12360.35,14849.47 12360.34,14843.98"/>
    </edge>
    <edge id=":1844879453_1" function="internal">
        <lane id=":1844879453_1_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="1.44" shape="12363.15,14874.31 12363.83,14873.04"/>
    </edge>
    <edge id=":1844879453_6" function="internal">
        <lane id=":1844879453_6_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="3.23" shape="12363.83,14873.04 12364.59,14872.57 12365.43,14872.89 12366.33,14874.01"/>
    </edge>
    <edge id=":1844879453_2" function="internal">
        <lane id=":1844879453_2_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="25.00" length="30.80" shape="12363.53,14843.68 12365.06,14849.66 12368.11,14858.32 12371.40,14866.92 12373.70,14872.72"/>
    </edge>
    <edge id=":1844879453_3" function="internal">
        <lane id=":1844879453_3_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="30.55" shape="12363.53,14843.68 12364.54,14849.07 12366.36,14856.83 12368.26,14865.52 12369.52,14873.72"/>
        <lane id=":1844879453_3_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="30.55" shape="12363.53,14843.68 12366.33,14874.01"/>
    </edge>
    <edge id=":1844879453_5" function="internal">
        <lane id=":1844879453_5_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="1.44" shape="12363.53,14843.68 12362.85,14844.95"/>
    </edge>
    <edge id=":1844879453_7" function="internal">
        <lane id=":1844879453_7_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="3.23" shape="12362.85,14844.95 12362.09,14845.42 12361.25,14845.10 12360.34,14843.98"/>
    </edge>
    <edge id=":1844879458_0" function="internal">
        <lane id=":1844879458_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="16.36" shape="12402.57,14899.34 12406.49,14900.01 12410.66,14900.76 12414.83,14901.29 12418.77,14901.28"/>
    </edge>
    <edge id=":1844879458_1" function="internal">
        <lane id=":1844879458_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="16.36" shape="12402.49,14902.87 12418.77,14901.28"/>
    </edge>
    <edge id=":1913883938_0" function="internal">
        <lane id=":1913883938_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="11.20" shape="12363.44,14912.25 12362.41,14901.10"/>
        <lane id=":1913883938_0_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="11.20" shape="12366.63,14911.96 12365.60,14900.81"/>
    </edge>
    <edge id=":1913883938_2" function="internal">
        <lane id=":1913883938_2_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="25.00" length="2.36" shape="12366.63,14911.96 12367.11,14909.65"/>
    </edge>
    <edge id=":1913883938_3" function="internal">
        <lane id=":1913883938_3_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="1.44" shape="12366.63,14911.96 12367.31,14910.69"/>
    </edge>
    <edge id=":1913883938_8" function="internal">
        <lane id=":1913883938_8_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="25.00" length="12.21" shape="12367.11,14909.65 12367.15,14909.46 12369.23,14907.52 12372.87,14906.11 12378.07,14905.26"/>
    </edge>
    <edge id=":1913883938_9" function="internal">
        <lane id=":1913883938_9_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="3.23" shape="12367.31,14910.69 12368.07,14910.22 12368.91,14910.54 12369.81,14911.66"/>
    </edge>
    <edge id=":1913883938_4" function="internal">
        <lane id=":1913883938_4_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="25.00" length="9.03" shape="12371.97,14900.22 12372.55,14902.63 12373.75,14904.27 12375.59,14905.15 12378.07,14905.26"/>
    </edge>
    <edge id=":1913883938_5" function="internal">
        <lane id=":1913883938_5_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="11.20" shape="12371.97,14900.22 12373.00,14911.37"/>
        <lane id=":1913883938_5_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="11.20" shape="12368.78,14900.51 12369.81,14911.66"/>
    </edge>
    <edge id=":1913883938_7" function="internal">
        <lane id=":1913883938_7_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="1.44" shape="12368.78,14900.51 12368.10,14901.78"/>
    </edge>
    <edge id=":1913883938_10" function="internal">
        <lane id=":1913883938_10_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="3.23" shape="12368.10,14901.78 12367.34,14902.25 12366.51,14901.93 12365.60,14900.81"/>
    </edge>
    <edge id=":203433320_0" function="internal">
        <lane id=":203433320_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="8.46" shape="12367.66,14967.38 12367.12,14958.89"/>
        <lane id=":203433320_0_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="8.46" shape="12370.85,14967.08 12370.32,14958.66"/>
    </edge>
    <edge id=":203433320_2" function="internal">
        <lane id=":203433320_2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="2.34" shape="12370.85,14967.08 12371.53,14965.81 12372.29,14965.33"/>
    </edge>
    <edge id=":203433320_8" function="internal">
        <lane id=":203433320_8_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="2.34" shape="12372.29,14965.33 12373.12,14965.66 12374.03,14966.78"/>
    </edge>
    <edge id=":203433320_3" function="internal">
        <lane id=":203433320_3_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="25.00" length="8.28" shape="12380.57,14959.26 12379.04,14961.21 12377.91,14962.61 12377.27,14964.14 12377.22,14966.48"/>
    </edge>
    <edge id=":203433320_4" function="internal">
        <lane id=":203433320_4_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="25.00" length="10.68" shape="12380.57,14959.26 12376.46,14964.24 12373.39,14965.81 12372.82,14965.29"/>
    </edge>
    <edge id=":203433320_9" function="internal">
        <lane id=":203433320_9_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="25.00" length="7.38" shape="12372.82,14965.29 12371.34,14963.95 12370.32,14958.66"/>
    </edge>
    <edge id=":203433320_5" function="internal">
        <lane id=":203433320_5_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="8.32" shape="12376.70,14958.20 12377.22,14966.48"/>
        <lane id=":203433320_5_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="8.32" shape="12373.51,14958.43 12374.03,14966.78"/>
    </edge>
    <edge id=":203433320_7" function="internal">
        <lane id=":203433320_7_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="4.67" shape="12373.51,14958.43 12372.80,14959.69 12372.03,14960.14 12371.20,14959.80 12370.32,14958.66"/>
    </edge>
    <edge id=":203433325_0" function="internal">
        <lane id=":203433325_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="16.42" shape="12440.24,14921.64 12436.39,14921.70 12432.36,14922.88 12428.36,14924.53 12424.61,14926.04"/>
    </edge>
    <edge id=":203433325_1" function="internal">
        <lane id=":203433325_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="16.45" shape="12440.24,14921.64 12436.31,14921.33 12432.08,14921.59 12427.84,14922.11 12423.87,14922.58"/>
    </edge>
    <edge id=":203433363_0" function="internal">
        <lane id=":203433363_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="10.87" shape="12365.26,14933.20 12364.37,14922.40"/>
        <lane id=":203433363_0_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="10.87" shape="12368.46,14932.97 12367.56,14922.10"/>
    </edge>
    <edge id=":203433363_2" function="internal">
        <lane id=":203433363_2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="1.44" shape="12368.46,14932.97 12369.17,14931.72"/>
    </edge>
    <edge id=":203433363_8" function="internal">
        <lane id=":203433363_8_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="3.23" shape="12369.17,14931.72 12369.94,14931.26 12370.76,14931.60 12371.65,14932.74"/>
    </edge>
    <edge id=":203433363_3" function="internal">
        <lane id=":203433363_3_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="25.00" length="8.94" shape="12379.95,14926.53 12377.56,14927.09 12375.92,14928.27 12375.01,14930.08 12374.84,14932.51"/>
    </edge>
    <edge id=":203433363_4" function="internal">
        <lane id=":203433363_4_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="25.00" length="14.45" shape="12379.95,14926.53 12374.72,14926.65 12370.91,14925.95 12368.52,14924.44 12367.56,14922.10"/>
    </edge>
    <edge id=":203433363_5" function="internal">
        <lane id=":203433363_5_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="11.00" shape="12373.93,14921.52 12374.84,14932.51"/>
        <lane id=":203433363_5_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="11.00" shape="12370.75,14921.81 12371.65,14932.74"/>
    </edge>
    <edge id=":203433363_7" function="internal">
        <lane id=":203433363_7_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="1.44" shape="12370.75,14921.81 12370.06,14923.08"/>
    </edge>
    <edge id=":203433363_9" function="internal">
        <lane id=":203433363_9_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="3.23" shape="12370.06,14923.08 12369.30,14923.55 12368.47,14923.22 12367.56,14922.10"/>
    </edge>
    <edge id=":203502847_0" function="internal">
        <lane id=":203502847_0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="4.67" shape="12390.04,15136.52 12389.36,15137.79 12388.60,15138.26 12387.77,15137.94 12386.86,15136.82"/>
    </edge>

    <edge id="-240000838#40" from="1844879453" to="1241356304" priority="7" type="highway.secondary">
        <lane id="-240000838#40_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="49.25" shape="12360.34,14843.98 12355.68,14794.95"/>
    </edge>
    <edge id="-246744934#0" from="1913883938" to="1844879453" priority="7" type="highway.secondary">
        <lane id="-246744934#0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="26.62" shape="12362.41,14901.10 12359.96,14874.60"/>
        <lane id="-246744934#0_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="26.62" shape="12365.60,14900.81 12363.15,14874.31"/>
    </edge>
    <edge id="-246744934#1" from="203433363" to="1913883938" priority="7" type="highway.secondary">
        <lane id="-246744934#1_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="10.19" shape="12364.37,14922.40 12363.44,14912.25"/>
        <lane id="-246744934#1_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="10.19" shape="12367.56,14922.10 12366.63,14911.96"/>
    </edge>
    <edge id="-246744934#2" from="203433320" to="203433363" priority="7" type="highway.secondary">
        <lane id="-246744934#2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="25.76" shape="12367.12,14958.89 12365.26,14933.20"/>
        <lane id="-246744934#2_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="25.76" shape="12370.32,14958.66 12368.46,14932.97"/>
    </edge>
    <edge id="-635462233" from="203502847" to="203433320" priority="7" type="highway.secondary">
        <lane id="-635462233_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="170.50" shape="12383.67,15137.12 12367.66,14967.38"/>
        <lane id="-635462233_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="170.50" shape="12386.86,15136.82 12370.85,14967.08"/>
    </edge>
    <edge id="173720363#0" from="1241356401" to="1241356094" priority="13" type="highway.motorway" spreadType="center" shape="12467.22,15096.83 12620.07,14979.22 12920.14,14745.56">
        <lane id="173720363#0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="527.48" shape="12499.30,15066.09 12617.13,14975.42 12915.99,14742.71"/>
        <lane id="173720363#0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="527.48" shape="12501.25,15068.62 12619.09,14977.95 12917.96,14745.23"/>
        <lane id="173720363#0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="527.48" shape="12503.21,15071.16 12621.05,14980.49 12919.92,14747.76"/>
        <lane id="173720363#0_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="527.48" shape="12505.16,15073.70 12623.01,14983.02 12921.89,14750.28"/>
    </edge>
    <edge id="173720363#1" from="173720363#1-AddedOnRampNode" to="173720363#1-AddedOffRampNode" priority="13" type="highway.motorway" spreadType="center" shape="12999.30,14684.45 13082.76,14620.02 13314.13,14441.35 13397.77,14377.28 13488.92,14306.49 13559.37,14252.88 13606.46,14215.00 13656.03,14173.51 13697.52,14137.23 13748.99,14090.22 13793.12,14047.71 13847.77,13992.55 13915.23,13919.81 13977.23,13847.42 14075.10,13723.89 14239.65,13516.01 14290.04,13452.57">
        <lane id="173720363#1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="1786.15" shape="12999.53,14678.21 13079.83,14616.22 13311.20,14437.55 13394.84,14373.48 13485.99,14302.68 13556.41,14249.10 13603.41,14211.29 13652.91,14169.86 13694.32,14133.65 13745.71,14086.72 13789.75,14044.29 13844.30,13989.23 13911.65,13916.62 13973.52,13844.37 14071.34,13720.91 14235.89,13513.03 14283.79,13452.72"/>
        <lane id="173720363#1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="1786.15" shape="13001.49,14680.74 13081.78,14618.75 13313.15,14440.08 13396.79,14376.01 13487.94,14305.22 13558.38,14251.62 13605.44,14213.76 13654.99,14172.29 13696.45,14136.04 13747.90,14089.05 13792.00,14046.57 13846.61,13991.44 13914.04,13918.75 13975.99,13846.40 14073.85,13722.90 14238.40,13515.02 14286.30,13454.71"/>
        <lane id="173720363#1_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="1786.15" shape="13003.44,14683.27 13083.74,14621.29 13315.11,14442.62 13398.75,14378.55 13489.90,14307.76 13560.36,14254.14 13607.48,14216.24 13657.07,14174.73 13698.59,14138.42 13750.08,14091.39 13794.24,14048.85 13848.93,13993.66 13916.42,13920.87 13978.47,13848.44 14076.35,13724.88 14240.90,13517.00 14288.80,13456.70"/>
        <lane id="173720363#1_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="1786.15" shape="13005.40,14685.81 13085.69,14623.82 13317.06,14445.15 13400.70,14381.08 13491.85,14310.30 13562.33,14256.66 13609.51,14218.71 13659.15,14177.16 13700.72,14140.81 13752.27,14093.72 13796.49,14051.13 13851.24,13995.87 13918.81,13923.00 13980.94,13850.47 14078.86,13726.87 14243.41,13518.99 14291.31,13458.69"/>
    </edge>
    <edge id="173720363#1-AddedOffRampEdge" from="173720363#1-AddedOffRampNode" to="1844867719" priority="13" type="highway.motorway" spreadType="center" shape="14288.78,13451.57 14350.98,13373.26">
        <lane id="173720363#1-AddedOffRampEdge_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="94.44" shape="14286.26,13444.46 14344.99,13370.51"/>
        <lane id="173720363#1-AddedOffRampEdge_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="94.44" shape="14288.76,13446.45 14347.50,13372.50"/>
        <lane id="173720363#1-AddedOffRampEdge_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="94.44" shape="14291.27,13448.44 14350.00,13374.49"/>
        <lane id="173720363#1-AddedOffRampEdge_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="94.44" shape="14293.77,13450.43 14352.51,13376.48"/>
        <lane id="173720363#1-AddedOffRampEdge_4" index="4" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="94.44" shape="14296.28,13452.42 14355.02,13378.47"/>
    </edge>
    <edge id="173720363#1-AddedOnRampEdge" from="1241356094" to="173720363#1-AddedOnRampNode" priority="13" type="highway.motorway" spreadType="center" shape="12919.16,14744.29 12998.32,14683.19">
        <lane id="173720363#1-AddedOnRampEdge_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="94.53" acceleration="1" shape="12916.42,14738.32 12991.25,14680.57"/>
        <lane id="173720363#1-AddedOnRampEdge_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="94.53" shape="12918.37,14740.86 12993.20,14683.10"/>
        <lane id="173720363#1-AddedOnRampEdge_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="94.53" shape="12920.33,14743.39 12995.16,14685.63"/>
        <lane id="173720363#1-AddedOnRampEdge_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="94.53" shape="12922.28,14745.92 12997.11,14688.17"/>
        <lane id="173720363#1-AddedOnRampEdge_4" index="4" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="94.53" shape="12924.24,14748.46 12999.07,14690.70"/>
    </edge>
    <edge id="173720363#2" from="1844867719" to="1844867707" priority="13" type="highway.motorway" spreadType="center" shape="14352.23,13374.26 14394.64,13319.93 14463.64,13232.85 14513.33,13167.11 14559.11,13103.22 14628.63,13001.15 14681.22,12916.72">
        <lane id="173720363#2_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="562.33" shape="14349.47,13370.00 14390.87,13316.96 14459.84,13229.91 14509.46,13164.26 14555.17,13100.47 14624.61,12998.53 14677.15,12914.18"/>
        <lane id="173720363#2_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="562.33" shape="14351.99,13371.97 14393.38,13318.94 14462.37,13231.87 14512.04,13166.16 14557.80,13102.30 14627.29,13000.28 14679.86,12915.87"/>
        <lane id="173720363#2_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="562.33" shape="14354.51,13373.93 14395.90,13320.92 14464.91,13233.83 14514.62,13168.06 14560.42,13104.14 14629.97,13002.02 14682.58,12917.57"/>
        <lane id="173720363#2_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="562.33" shape="14357.04,13375.90 14398.41,13322.90 14467.44,13235.79 14517.20,13169.96 14563.05,13105.97 14632.65,13003.77 14685.29,12919.26"/>
    </edge>
    <edge id="173720376" from="1844879453" to="1844879458" priority="12" type="highway.motorway_link" spreadType="center" shape="12361.81,14842.49 12376.18,14879.04 12383.10,14891.30 12392.49,14897.87 12417.08,14901.45">
        <lane id="173720376_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="42.51" shape="12373.70,14872.72 12376.18,14879.04 12383.10,14891.30 12392.49,14897.87 12402.57,14899.34"/>
    </edge>
    <edge id="180933392#0" from="1913883938" to="1844879458" priority="12" type="highway.motorway_link" spreadType="center">
        <lane id="180933392#0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="24.53" shape="12378.07,14905.26 12402.49,14902.87"/>
    </edge>
    <edge id="180933392#1" from="1844879458" to="1241356094" priority="12" type="highway.motorway_link" spreadType="center" shape="12417.08,14901.45 12652.41,14878.22 12703.87,14867.87 12747.57,14851.81 12785.95,14830.75 12915.25,14739.23">
        <lane id="180933392#1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="534.46" shape="12418.77,14901.28 12652.41,14878.22 12703.87,14867.87 12747.57,14851.81 12785.95,14830.75 12913.98,14740.13"/>
    </edge>
    <edge id="19591000#0" from="1241356401" to="203433325" priority="12" type="highway.motorway_link" spreadType="center" shape="12467.22,15096.83 12504.31,15054.34 12515.00,15038.84 12523.28,15016.82 12524.03,14992.06 12514.76,14966.35 12497.94,14945.51 12466.68,14926.65 12438.35,14921.28">
        <lane id="19591000#0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="196.40" shape="12496.58,15063.19 12504.31,15054.34 12515.00,15038.84 12523.28,15016.82 12524.03,14992.06 12514.76,14966.35 12497.94,14945.51 12466.68,14926.65 12440.24,14921.64"/>
    </edge>
    <edge id="19591000#1" from="203433325" to="203433320" priority="12" type="highway.motorway_link" spreadType="center" shape="12438.35,14921.28 12409.51,14931.28 12390.51,14944.85 12372.78,14970.55">
        <lane id="19591000#1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="56.83" shape="12424.61,14926.04 12409.51,14931.28 12390.51,14944.85 12380.57,14959.26"/>
    </edge>
    <edge id="19591003" from="203433325" to="203433363" priority="12" type="highway.motorway_link" spreadType="center">
        <lane id="19591003_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="44.10" shape="12423.87,14922.58 12379.95,14926.53"/>
    </edge>
    <edge id="240000838#40" from="1241356304" to="1844879453" priority="7" type="highway.secondary">
        <lane id="240000838#40_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="49.25" shape="12358.86,14794.65 12363.53,14843.68"/>
    </edge>
    <edge id="246744934#0" from="1844879453" to="1913883938" priority="7" type="highway.secondary">
        <lane id="246744934#0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="26.62" shape="12369.52,14873.72 12371.97,14900.22"/>
        <lane id="246744934#0_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="26.62" shape="12366.33,14874.01 12368.78,14900.51"/>
    </edge>
    <edge id="246744934#1" from="1913883938" to="203433363" priority="7" type="highway.secondary">
        <lane id="246744934#1_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="10.19" shape="12373.00,14911.37 12373.93,14921.52"/>
        <lane id="246744934#1_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="10.19" shape="12369.81,14911.66 12370.75,14921.81"/>
    </edge>
    <edge id="246744934#2" from="203433363" to="203433320" priority="7" type="highway.secondary">
        <lane id="246744934#2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="25.76" shape="12374.84,14932.51 12376.70,14958.20"/>
        <lane id="246744934#2_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="25.76" shape="12371.65,14932.74 12373.51,14958.43"/>
    </edge>
    <edge id="41888573" from="1844867719" to="1241354459" priority="12" type="highway.motorway_link" spreadType="center" shape="14345.97,13369.28 14421.35,13250.79 14434.87,13210.40 14441.60,13179.54 14445.67,13140.19 14444.55,13104.51 14442.71,13064.04 14443.87,13028.90 14451.73,12994.67 14487.98,12906.97 14494.65,12878.34 14492.39,12853.94 14466.47,12812.87">
        <lane id="41888573_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="596.43" shape="14346.83,13367.93 14421.35,13250.79 14434.87,13210.40 14441.60,13179.54 14445.67,13140.19 14444.55,13104.51 14442.71,13064.04 14443.87,13028.90 14451.73,12994.67 14487.98,12906.97 14494.65,12878.34 14492.39,12853.94 14466.47,12812.87"/>
    </edge>
    <edge id="635462233" from="203433320" to="203502847" priority="7" type="highway.secondary">
        <lane id="635462233_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="170.50" shape="12377.22,14966.48 12393.23,15136.22"/>
        <lane id="635462233_1" index="1" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="27.78" length="170.50" shape="12374.03,14966.78 12390.04,15136.52"/>
    </edge>
    <edge id="635462234" from="635462234_cut" to="1241356401" priority="13" type="highway.motorway" spreadType="center" shape="11935.52,15508.60 12043.73,15424.58 12243.49,15270.55 12467.22,15096.83">
        <lane id="635462234_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="692.92" shape="11932.58,15504.81 12040.79,15420.78 12240.55,15266.75 12480.40,15080.52"/>
        <lane id="635462234_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="692.92" shape="11934.54,15507.34 12042.75,15423.31 12242.51,15269.28 12482.36,15083.04"/>
        <lane id="635462234_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="692.92" shape="11936.50,15509.86 12044.71,15425.85 12244.47,15271.82 12484.33,15085.57"/>
        <lane id="635462234_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="31.29" length="692.92" shape="11938.46,15512.39 12046.67,15428.38 12246.43,15274.35 12486.29,15088.10"/>
    </edge>

    <tlLogic id="1913883938" type="static" programID="0" offset="0">
        <phase duration="72" state="GGggGGGg"/>
        <phase duration="6"  state="yyggyyyg"/>
        <phase duration="6"  state="rrGGrrrG"/>
        <phase duration="6"  state="rryyrrry"/>
    </tlLogic>
    <tlLogic id="203433363" type="static" programID="0" offset="0">
        <phase duration="39" state="GGgrrGGg"/>
        <phase duration="6"  state="yyyrryyy"/>
        <phase duration="39" state="rrrGGrrr"/>
        <phase duration="6"  state="rrryyrrr"/>
    </tlLogic>

    <junction id="1241354459" type="dead_end" x="14466.47" y="12812.87" incLanes="41888573_0" intLanes="" shape="14465.12,12813.72 14467.82,12812.02"/>
    <junction id="1241356094" type="priority" x="12920.14" y="14745.56" incLanes="180933392#1_0 173720363#0_0 173720363#0_1 173720363#0_2 173720363#0_3" intLanes=":1241356094_0_0 :1241356094_1_0 :1241356094_1_1 :1241356094_1_2 :1241356094_1_3" shape="12925.22,14749.72 12915.44,14737.06 12913.00,14738.86 12922.87,14751.54">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="1241356304" type="priority" x="12357.27" y="14794.80" incLanes="-240000838#40_0" intLanes=":1241356304_0_0" shape="12357.27,14794.80 12354.08,14795.10 12357.27,14794.80">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="1241356401" type="priority" x="12467.22" y="15096.83" incLanes="635462234_0 635462234_1 635462234_2 635462234_3" intLanes=":1241356401_0_0 :1241356401_1_0 :1241356401_1_1 :1241356401_1_2 :1241356401_1_3" shape="12506.13,15074.96 12498.33,15064.82 12497.79,15064.25 12495.38,15062.14 12479.42,15079.25 12487.27,15089.36">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="173720363#1-AddedOffRampNode" type="priority" x="14290.04" y="13452.57" incLanes="173720363#1_0 173720363#1_1 173720363#1_2 173720363#1_3" intLanes=":173720363#1-AddedOffRampNode_0_0 :173720363#1-AddedOffRampNode_0_1 :173720363#1-AddedOffRampNode_0_2 :173720363#1-AddedOffRampNode_0_3 :173720363#1-AddedOffRampNode_0_4" shape="14297.53,13453.41 14285.00,13443.46 14282.54,13451.72 14292.56,13459.68">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="173720363#1-AddedOnRampNode" type="priority" x="12999.30" y="14684.45" incLanes="173720363#1-AddedOnRampEdge_0 173720363#1-AddedOnRampEdge_1 173720363#1-AddedOnRampEdge_2 173720363#1-AddedOnRampEdge_3 173720363#1-AddedOnRampEdge_4" intLanes=":173720363#1-AddedOnRampNode_0_0 :173720363#1-AddedOnRampNode_0_1 :173720363#1-AddedOnRampNode_0_2 :173720363#1-AddedOnRampNode_0_3" shape="13006.37,14687.07 12998.55,14676.94 12990.27,14679.30 13000.04,14691.97">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="1844867707" type="dead_end" x="14681.22" y="12916.72" incLanes="173720363#2_0 173720363#2_1 173720363#2_2 173720363#2_3" intLanes="" shape="14675.79,12913.34 14686.65,12920.10"/>
    <junction id="1844867719" type="priority" x="14352.23" y="13374.26" incLanes="173720363#1-AddedOffRampEdge_0 173720363#1-AddedOffRampEdge_1 173720363#1-AddedOffRampEdge_2 173720363#1-AddedOffRampEdge_3 173720363#1-AddedOffRampEdge_4" intLanes=":1844867719_0_0 :1844867719_1_0 :1844867719_1_1 :1844867719_1_2 :1844867719_1_3" shape="14358.30,13376.89 14348.21,13369.01 14348.18,13368.79 14345.48,13367.07 14343.74,13369.51 14356.27,13379.46">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="1844879453" type="priority" x="12361.81" y="14842.49" incLanes="-246744934#0_0 -246744934#0_1 240000838#40_0" intLanes=":1844879453_0_0 :1844879453_6_0 :1844879453_2_0 :1844879453_3_0 :1844879453_3_1 :1844879453_7_0" shape="12358.37,14874.75 12371.11,14873.57 12372.21,14873.31 12375.19,14872.14 12365.12,14843.53 12358.75,14844.13">
        <request index="0" response="000000" foes="100000" cont="0"/>
        <request index="1" response="011000" foes="011000" cont="1"/>
        <request index="2" response="000000" foes="000000" cont="0"/>
        <request index="3" response="000000" foes="000010" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="000001" foes="000001" cont="1"/>
    </junction>
    <junction id="1844879458" type="priority" x="12417.08" y="14901.45" incLanes="173720376_0 180933392#0_0" intLanes=":1844879458_0_0 :1844879458_1_0" shape="12418.92,14902.88 12418.61,14899.69 12402.80,14897.75 12402.34,14900.92 12402.33,14901.28 12402.64,14904.47">
        <request index="0" response="00" foes="10" cont="0"/>
        <request index="1" response="01" foes="01" cont="0"/>
    </junction>
    <junction id="1913883938" type="traffic_light" x="12367.71" y="14906.27" incLanes="-246744934#1_0 -246744934#1_1 246744934#0_0 246744934#0_1" intLanes=":1913883938_0_0 :1913883938_0_1 :1913883938_8_0 :1913883938_9_0 :1913883938_4_0 :1913883938_5_0 :1913883938_5_1 :1913883938_10_0" shape="12361.85,14912.40 12374.59,14911.22 12378.22,14906.85 12377.91,14903.67 12373.56,14900.07 12360.82,14901.25">
        <request index="0" response="00000000" foes="10000000" cont="0"/>
        <request index="1" response="00000000" foes="10000000" cont="0"/>
        <request index="2" response="01110000" foes="01110000" cont="1"/>
        <request index="3" response="01100000" foes="01100000" cont="1"/>
        <request index="4" response="00000000" foes="00000100" cont="0"/>
        <request index="5" response="00000000" foes="00001100" cont="0"/>
        <request index="6" response="00000000" foes="00001100" cont="0"/>
        <request index="7" response="00000011" foes="00000011" cont="1"/>
    </junction>
    <junction id="203433320" type="priority" x="12372.78" y="14970.55" incLanes="-635462233_0 -635462233_1 19591000#1_0 246744934#2_0 246744934#2_1" intLanes=":203433320_0_0 :203433320_0_1 :203433320_8_0 :203433320_3_0 :203433320_9_0 :203433320_5_0 :203433320_5_1 :203433320_7_0" shape="12366.07,14967.53 12378.81,14966.32 12381.89,14960.16 12379.25,14958.35 12378.29,14958.09 12365.53,14959.01">
        <request index="0" response="00000000" foes="10010000" cont="0"/>
        <request index="1" response="00000000" foes="10010000" cont="0"/>
        <request index="2" response="01100000" foes="01100000" cont="1"/>
        <request index="3" response="00000000" foes="01100000" cont="0"/>
        <request index="4" response="00000011" foes="11100011" cont="1"/>
        <request index="5" response="00011000" foes="00011100" cont="0"/>
        <request index="6" response="00011000" foes="00011100" cont="0"/>
        <request index="7" response="00010011" foes="00010011" cont="0"/>
    </junction>
    <junction id="203433325" type="priority" x="12438.35" y="14921.28" incLanes="19591000#0_0" intLanes=":203433325_0_0 :203433325_1_0" shape="12439.94,14923.21 12440.54,14920.07 12423.73,14920.99 12424.01,14924.17 12424.09,14924.53 12425.14,14927.55">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="203433363" type="traffic_light" x="12369.66" y="14927.45" incLanes="-246744934#2_0 -246744934#2_1 19591003_0 246744934#1_0 246744934#1_1" intLanes=":203433363_0_0 :203433363_0_1 :203433363_8_0 :203433363_3_0 :203433363_4_0 :203433363_5_0 :203433363_5_1 :203433363_9_0" shape="12363.67,14933.32 12376.43,14932.39 12380.09,14928.12 12379.80,14924.93 12375.53,14921.37 12362.78,14922.54">
        <request index="0" response="00000000" foes="10010000" cont="0"/>
        <request index="1" response="00000000" foes="10010000" cont="0"/>
        <request index="2" response="01100000" foes="01100000" cont="1"/>
        <request index="3" response="01100000" foes="01100000" cont="0"/>
        <request index="4" response="01100011" foes="11100011" cont="0"/>
        <request index="5" response="00000000" foes="00011100" cont="0"/>
        <request index="6" response="00000000" foes="00011100" cont="0"/>
        <request index="7" response="00010011" foes="00010011" cont="1"/>
    </junction>
    <junction id="203502847" type="priority" x="12388.45" y="15136.67" incLanes="635462233_0 635462233_1" intLanes=":203502847_0_0" shape="12388.45,15136.67 12394.82,15136.07 12388.45,15136.67">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="635462234_cut" type="dead_end" x="11935.52" y="15508.60" incLanes="" intLanes="" shape="11939.45,15513.66 11931.59,15503.54"/>

    <junction id=":1844879453_6_0" type="internal" x="12363.83" y="14873.04" incLanes=":1844879453_1_0 240000838#40_0" intLanes=":1844879453_3_0 :1844879453_3_1"/>
    <junction id=":1844879453_7_0" type="internal" x="12362.85" y="14844.95" incLanes=":1844879453_5_0 -246744934#0_0" intLanes=":1844879453_0_0"/>
    <junction id=":1913883938_8_0" type="internal" x="12367.11" y="14909.65" incLanes=":1913883938_2_0 246744934#0_0 246744934#0_1" intLanes=":1913883938_4_0 :1913883938_5_0 :1913883938_5_1"/>
    <junction id=":1913883938_9_0" type="internal" x="12367.31" y="14910.69" incLanes=":1913883938_3_0 246744934#0_0 246744934#0_1" intLanes=":1913883938_5_0 :1913883938_5_1"/>
    <junction id=":1913883938_10_0" type="internal" x="12368.10" y="14901.78" incLanes=":1913883938_7_0 -246744934#1_0 -246744934#1_1" intLanes=":1913883938_0_0 :1913883938_0_1"/>
    <junction id=":203433320_8_0" type="internal" x="12372.29" y="14965.33" incLanes=":203433320_2_0 19591000#1_0 246744934#2_0 246744934#2_1" intLanes=":203433320_3_0 :203433320_5_0 :203433320_5_1"/>
    <junction id=":203433320_9_0" type="internal" x="12372.82" y="14965.29" incLanes=":203433320_4_0 -635462233_0 -635462233_1" intLanes=":203433320_0_0 :203433320_0_1 :203433320_5_0 :203433320_5_1 :203433320_7_0"/>
    <junction id=":203433363_8_0" type="internal" x="12369.17" y="14931.72" incLanes=":203433363_2_0 19591003_0 246744934#1_0 246744934#1_1" intLanes=":203433363_3_0 :203433363_5_0 :203433363_5_1"/>
    <junction id=":203433363_9_0" type="internal" x="12370.06" y="14923.08" incLanes=":203433363_7_0 -246744934#2_0 -246744934#2_1 19591003_0" intLanes=":203433363_0_0 :203433363_0_1 :203433363_4_0"/>

    <connection from="-240000838#40" to="240000838#40" fromLane="0" toLane="0" via=":1241356304_0_0" dir="t" state="M"/>
    <connection from="-246744934#0" to="-240000838#40" fromLane="0" toLane="0" via=":1844879453_0_0" dir="s" state="M"/>
    <connection from="-246744934#0" to="246744934#0" fromLane="1" toLane="1" via=":1844879453_1_0" dir="t" state="m"/>
    <connection from="-246744934#1" to="-246744934#0" fromLane="0" toLane="0" via=":1913883938_0_0" tl="1913883938" linkIndex="0" dir="s" state="O"/>
    <connection from="-246744934#1" to="-246744934#0" fromLane="1" toLane="1" via=":1913883938_0_1" tl="1913883938" linkIndex="1" dir="s" state="O"/>
    <connection from="-246744934#1" to="180933392#0" fromLane="1" toLane="0" via=":1913883938_2_0" tl="1913883938" linkIndex="2" dir="l" state="o"/>
    <connection from="-246744934#1" to="246744934#1" fromLane="1" toLane="1" via=":1913883938_3_0" tl="1913883938" linkIndex="3" dir="t" state="o"/>
    <connection from="-246744934#2" to="-246744934#1" fromLane="0" toLane="0" via=":203433363_0_0" tl="203433363" linkIndex="0" dir="s" state="O"/>
    <connection from="-246744934#2" to="-246744934#1" fromLane="1" toLane="1" via=":203433363_0_1" tl="203433363" linkIndex="1" dir="s" state="O"/>
    <connection from="-246744934#2" to="246744934#2" fromLane="1" toLane="1" via=":203433363_2_0" tl="203433363" linkIndex="2" dir="t" state="o"/>
    <connection from="-635462233" to="-246744934#2" fromLane="0" toLane="0" via=":203433320_0_0" dir="s" state="M"/>
    <connection from="-635462233" to="-246744934#2" fromLane="1" toLane="1" via=":203433320_0_1" dir="s" state="M"/>
    <connection from="-635462233" to="635462233" fromLane="1" toLane="1" via=":203433320_2_0" dir="t" state="m"/>
    <connection from="173720363#0" to="173720363#1-AddedOnRampEdge" fromLane="0" toLane="1" via=":1241356094_1_0" dir="s" state="M"/>
    <connection from="173720363#0" to="173720363#1-AddedOnRampEdge" fromLane="1" toLane="2" via=":1241356094_1_1" dir="s" state="M"/>
    <connection from="173720363#0" to="173720363#1-AddedOnRampEdge" fromLane="2" toLane="3" via=":1241356094_1_2" dir="s" state="M"/>
    <connection from="173720363#0" to="173720363#1-AddedOnRampEdge" fromLane="3" toLane="4" via=":1241356094_1_3" dir="s" state="M"/>
    <connection from="173720363#1" to="173720363#1-AddedOffRampEdge" fromLane="0" toLane="0" via=":173720363#1-AddedOffRampNode_0_0" dir="s" state="M"/>
    <connection from="173720363#1" to="173720363#1-AddedOffRampEdge" fromLane="0" toLane="1" via=":173720363#1-AddedOffRampNode_0_1" dir="s" state="M"/>
    <connection from="173720363#1" to="173720363#1-AddedOffRampEdge" fromLane="1" toLane="2" via=":173720363#1-AddedOffRampNode_0_2" dir="s" state="M"/>
    <connection from="173720363#1" to="173720363#1-AddedOffRampEdge" fromLane="2" toLane="3" via=":173720363#1-AddedOffRampNode_0_3" dir="s" state="M"/>
    <connection from="173720363#1" to="173720363#1-AddedOffRampEdge" fromLane="3" toLane="4" via=":173720363#1-AddedOffRampNode_0_4" dir="s" state="M"/>
    <connection from="173720363#1-AddedOffRampEdge" to="41888573" fromLane="0" toLane="0" via=":1844867719_0_0" dir="s" state="M"/>
    <connection from="173720363#1-AddedOffRampEdge" to="173720363#2" fromLane="1" toLane="0" via=":1844867719_1_0" dir="s" state="M"/>
    <connection from="173720363#1-AddedOffRampEdge" to="173720363#2" fromLane="2" toLane="1" via=":1844867719_1_1" dir="s" state="M"/>
    <connection from="173720363#1-AddedOffRampEdge" to="173720363#2" fromLane="3" toLane="2" via=":1844867719_1_2" dir="s" state="M"/>
    <connection from="173720363#1-AddedOffRampEdge" to="173720363#2" fromLane="4" toLane="3" via=":1844867719_1_3" dir="s" state="M"/>
    <connection from="173720363#1-AddedOnRampEdge" to="173720363#1" fromLane="1" toLane="0" via=":173720363#1-AddedOnRampNode_0_0" dir="s" state="M"/>
    <connection from="173720363#1-AddedOnRampEdge" to="173720363#1" fromLane="2" toLane="1" via=":173720363#1-AddedOnRampNode_0_1" dir="s" state="M"/>
    <connection from="173720363#1-AddedOnRampEdge" to="173720363#1" fromLane="3" toLane="2" via=":173720363#1-AddedOnRampNode_0_2" dir="s" state="M"/>
    <connection from="173720363#1-AddedOnRampEdge" to="173720363#1" fromLane="4" toLane="3" via=":173720363#1-AddedOnRampNode_0_3" dir="s" state="M"/>
    <connection from="173720376" to="180933392#1" fromLane="0" toLane="0" via=":1844879458_0_0" dir="s" state="M"/>
    <connection from="180933392#0" to="180933392#1" fromLane="0" toLane="0" via=":1844879458_1_0" dir="s" state="m"/>
    <connection from="180933392#1" to="173720363#1-AddedOnRampEdge" fromLane="0" toLane="0" via=":1241356094_0_0" dir="s" state="M"/>
    <connection from="19591000#0" to="19591000#1" fromLane="0" toLane="0" via=":203433325_0_0" dir="R" state="M"/>
    <connection from="19591000#0" to="19591003" fromLane="0" toLane="0" via=":203433325_1_0" dir="s" state="M"/>
    <connection from="19591000#1" to="635462233" fromLane="0" toLane="0" via=":203433320_3_0" dir="s" state="M"/>
    <connection from="19591000#1" to="-246744934#2" fromLane="0" toLane="1" via=":203433320_4_0" dir="l" state="m"/>
    <connection from="19591003" to="246744934#2" fromLane="0" toLane="0" via=":203433363_3_0" tl="203433363" linkIndex="3" dir="r" state="o"/>
    <connection from="19591003" to="-246744934#1" fromLane="0" toLane="1" via=":203433363_4_0" tl="203433363" linkIndex="4" dir="l" state="o"/>
    <connection from="240000838#40" to="173720376" fromLane="0" toLane="0" via=":1844879453_2_0" dir="R" state="M"/>
    <connection from="240000838#40" to="246744934#0" fromLane="0" toLane="0" via=":1844879453_3_0" dir="s" state="M"/>
    <connection from="240000838#40" to="246744934#0" fromLane="0" toLane="1" via=":1844879453_3_1" dir="s" state="M"/>
    <connection from="240000838#40" to="-240000838#40" fromLane="0" toLane="0" via=":1844879453_5_0" dir="t" state="m"/>
    <connection from="246744934#0" to="180933392#0" fromLane="0" toLane="0" via=":1913883938_4_0" tl="1913883938" linkIndex="4" dir="r" state="O"/>
    <connection from="246744934#0" to="246744934#1" fromLane="0" toLane="0" via=":1913883938_5_0" tl="1913883938" linkIndex="5" dir="s" state="O"/>
    <connection from="246744934#0" to="246744934#1" fromLane="1" toLane="1" via=":1913883938_5_1" tl="1913883938" linkIndex="6" dir="s" state="O"/>
    <connection from="246744934#0" to="-246744934#0" fromLane="1" toLane="1" via=":1913883938_7_0" tl="1913883938" linkIndex="7" dir="t" state="o"/>
    <connection from="246744934#1" to="246744934#2" fromLane="0" toLane="0" via=":203433363_5_0" tl="203433363" linkIndex="5" dir="s" state="O"/>
    <connection from="246744934#1" to="246744934#2" fromLane="1" toLane="1" via=":203433363_5_1" tl="203433363" linkIndex="6" dir="s" state="O"/>
    <connection from="246744934#1" to="-246744934#1" fromLane="1" toLane="1" via=":203433363_7_0" tl="203433363" linkIndex="7" dir="t" state="o"/>
    <connection from="246744934#2" to="635462233" fromLane="0" toLane="0" via=":203433320_5_0" dir="s" state="m"/>
    <connection from="246744934#2" to="635462233" fromLane="1" toLane="1" via=":203433320_5_1" dir="s" state="m"/>
    <connection from="246744934#2" to="-246744934#2" fromLane="1" toLane="1" via=":203433320_7_0" dir="t" state="m"/>
    <connection from="635462233" to="-635462233" fromLane="1" toLane="1" via=":203502847_0_0" dir="t" state="M"/>
    <connection from="635462234" to="19591000#0" fromLane="0" toLane="0" via=":1241356401_0_0" dir="R" state="M"/>
    <connection from="635462234" to="173720363#0" fromLane="0" toLane="0" via=":1241356401_1_0" dir="s" state="M"/>
    <connection from="635462234" to="173720363#0" fromLane="1" toLane="1" via=":1241356401_1_1" dir="s" state="M"/>
    <connection from="635462234" to="173720363#0" fromLane="2" toLane="2" via=":1241356401_1_2" dir="s" state="M"/>
    <connection from="635462234" to="173720363#0" fromLane="3" toLane="3" via=":1241356401_1_3" dir="s" state="M"/>

    <connection from=":1241356094_0" to="173720363#1-AddedOnRampEdge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1241356094_1" to="173720363#1-AddedOnRampEdge" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":1241356094_1" to="173720363#1-AddedOnRampEdge" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":1241356094_1" to="173720363#1-AddedOnRampEdge" fromLane="2" toLane="3" dir="s" state="M"/>
    <connection from=":1241356094_1" to="173720363#1-AddedOnRampEdge" fromLane="3" toLane="4" dir="s" state="M"/>
    <connection from=":1241356304_0" to="240000838#40" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":1241356401_0" to="19591000#0" fromLane="0" toLane="0" dir="R" state="M"/>
    <connection from=":1241356401_1" to="173720363#0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1241356401_1" to="173720363#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":1241356401_1" to="173720363#0" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":1241356401_1" to="173720363#0" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":173720363#1-AddedOffRampNode_0" to="173720363#1-AddedOffRampEdge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":173720363#1-AddedOffRampNode_0" to="173720363#1-AddedOffRampEdge" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":173720363#1-AddedOffRampNode_0" to="173720363#1-AddedOffRampEdge" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":173720363#1-AddedOffRampNode_0" to="173720363#1-AddedOffRampEdge" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":173720363#1-AddedOffRampNode_0" to="173720363#1-AddedOffRampEdge" fromLane="4" toLane="4" dir="s" state="M"/>
    <connection from=":173720363#1-AddedOnRampNode_0" to="173720363#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":173720363#1-AddedOnRampNode_0" to="173720363#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":173720363#1-AddedOnRampNode_0" to="173720363#1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":173720363#1-AddedOnRampNode_0" to="173720363#1" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":1844867719_0" to="41888573" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1844867719_1" to="173720363#2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1844867719_1" to="173720363#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":1844867719_1" to="173720363#2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":1844867719_1" to="173720363#2" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":1844879453_0" to="-240000838#40" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1844879453_1" to="246744934#0" fromLane="0" toLane="1" via=":1844879453_6_0" dir="t" state="m"/>
    <connection from=":1844879453_6" to="246744934#0" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":1844879453_2" to="173720376" fromLane="0" toLane="0" dir="R" state="M"/>
    <connection from=":1844879453_3" to="246744934#0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1844879453_3" to="246744934#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":1844879453_5" to="-240000838#40" fromLane="0" toLane="0" via=":1844879453_7_0" dir="t" state="m"/>
    <connection from=":1844879453_7" to="-240000838#40" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":1844879458_0" to="180933392#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1844879458_1" to="180933392#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1913883938_0" to="-246744934#0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1913883938_0" to="-246744934#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":1913883938_2" to="180933392#0" fromLane="0" toLane="0" via=":1913883938_8_0" dir="l" state="m"/>
    <connection from=":1913883938_8" to="180933392#0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":1913883938_3" to="246744934#1" fromLane="0" toLane="1" via=":1913883938_9_0" dir="t" state="m"/>
    <connection from=":1913883938_9" to="246744934#1" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":1913883938_4" to="180933392#0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":1913883938_5" to="246744934#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1913883938_5" to="246744934#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":1913883938_7" to="-246744934#0" fromLane="0" toLane="1" via=":1913883938_10_0" dir="t" state="m"/>
    <connection from=":1913883938_10" to="-246744934#0" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":203433320_0" to="-246744934#2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":203433320_0" to="-246744934#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":203433320_2" to="635462233" fromLane="0" toLane="1" via=":203433320_8_0" dir="t" state="m"/>
    <connection from=":203433320_8" to="635462233" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":203433320_3" to="635462233" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":203433320_4" to="-246744934#2" fromLane="0" toLane="1" via=":203433320_9_0" dir="l" state="m"/>
    <connection from=":203433320_9" to="-246744934#2" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":203433320_5" to="635462233" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":203433320_5" to="635462233" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":203433320_7" to="-246744934#2" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":203433325_0" to="19591000#1" fromLane="0" toLane="0" dir="R" state="M"/>
    <connection from=":203433325_1" to="19591003" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":203433363_0" to="-246744934#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":203433363_0" to="-246744934#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":203433363_2" to="246744934#2" fromLane="0" toLane="1" via=":203433363_8_0" dir="t" state="m"/>
    <connection from=":203433363_8" to="246744934#2" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":203433363_3" to="246744934#2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":203433363_4" to="-246744934#1" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":203433363_5" to="246744934#2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":203433363_5" to="246744934#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":203433363_7" to="-246744934#1" fromLane="0" toLane="1" via=":203433363_9_0" dir="t" state="m"/>
    <connection from=":203433363_9" to="-246744934#1" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":203502847_0" to="-635462233" fromLane="0" toLane="1" dir="t" state="M"/>

</net>
