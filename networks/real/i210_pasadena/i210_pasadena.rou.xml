<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-16T02:00:06.848091+00:00 by Eclipse SUMO duarouter 1.28.0
<duarouterConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/duarouterConfiguration.xsd">

    <input>
        <net-file value="i210_pasadena.net.xml"/>
        <route-files value="i210_pasadena.flows.xml"/>
    </input>

    <output>
        <output-file value="i210_pasadena.rou.xml"/>
    </output>

    <processing>
        <keep-flows value="true"/>
    </processing>

    <report>
        <no-step-log value="true"/>
    </report>

    <random_number>
        <seed value="42"/>
    </random_number>

</duarouterConfiguration>
-->

<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="car" length="5.00" minGap="2.50" speedFactor="normc(1.00,0.10,0.20,2.00)" vClass="passenger" carFollowModel="Krauss" accel="2.6" decel="4.5" emergencyDecel="9.0" sigma="0.5" tau="1.0"/>
    <flow id="main" type="car" begin="0.00" end="600.00" perHour="6754.22" departLane="best" departSpeed="max">
        <route edges="119257914 119257908#0 119257908#1-AddedOnRampEdge 119257908#1 119257908#1-AddedOffRampEdge 119257908#2 119257908#3"/>
    </flow>
    <flow id="main_off_l" type="car" begin="0.00" end="600.00" perHour="375.00" departLane="best" departSpeed="max">
        <route edges="119257914 119257908#0 119257908#1-AddedOnRampEdge 119257908#1 119257908#1-AddedOffRampEdge 173381935 406492897#0 406492897#1 -173381921 -405551582 -405551583 -173365377"/>
    </flow>
    <flow id="main_off_r" type="car" begin="0.00" end="600.00" perHour="375.00" departLane="best" departSpeed="max">
        <route edges="119257914 119257908#0 119257908#1-AddedOnRampEdge 119257908#1 119257908#1-AddedOffRampEdge 173381935 406492897#0 406492897#1 406492896 405551584"/>
    </flow>
    <flow id="nw_ramp" type="car" begin="0.00" end="600.00" perHour="120.00" departLane="best" departSpeed="max">
        <route edges="173365377 405551583 405551582 173381921 299391172#0 299391172#1 119257908#3"/>
    </flow>
    <flow id="nw_thru" type="car" begin="0.00" end="600.00" perHour="180.00" departLane="best" departSpeed="max">
        <route edges="173365377 405551583 405551582 173381921 406492896 405551584"/>
    </flow>
    <flow id="rampA" type="car" begin="0.00" end="600.00" perHour="475.00" departLane="best" departSpeed="max">
        <route edges="27414342#0 27414342#1-AddedOnRampEdge 27414342#1 119257908#1-AddedOnRampEdge 119257908#1 119257908#1-AddedOffRampEdge 119257908#2 119257908#3"/>
    </flow>
    <flow id="rampA_off" type="car" begin="0.00" end="600.00" perHour="25.00" departLane="best" departSpeed="max">
        <route edges="27414342#0 27414342#1-AddedOnRampEdge 27414342#1 119257908#1-AddedOnRampEdge 119257908#1 119257908#1-AddedOffRampEdge 173381935 406492897#0 406492897#1 406492896 405551584"/>
    </flow>
    <flow id="rampB" type="car" begin="0.00" end="600.00" perHour="389.99" departLane="best" departSpeed="max">
        <route edges="27414400 156415534 27414345 27414342#1-AddedOnRampEdge 27414342#1 119257908#1-AddedOnRampEdge 119257908#1 119257908#1-AddedOffRampEdge 119257908#2 119257908#3"/>
    </flow>
    <flow id="rampB_off" type="car" begin="0.00" end="600.00" perHour="10.00" departLane="best" departSpeed="max">
        <route edges="27414400 156415534 27414345 27414342#1-AddedOnRampEdge 27414342#1 119257908#1-AddedOnRampEdge 119257908#1 119257908#1-AddedOffRampEdge 173381935 406492897#0 406492897#1 -173381921 -405551582 -405551583 -173365377"/>
    </flow>
    <flow id="se_ramp" type="car" begin="0.00" end="600.00" perHour="60.00" departLane="best" departSpeed="max">
        <route edges="-405551584 -406492896 299391172#0 299391172#1 119257908#3"/>
    </flow>
    <flow id="se_thru" type="car" begin="0.00" end="600.00" perHour="90.00" departLane="best" departSpeed="max">
        <route edges="-405551584 -406492896 -173381921 -405551582 -405551583 -173365377"/>
    </flow>
</routes>
