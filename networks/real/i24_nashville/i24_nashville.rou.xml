<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-16T02:00:07.609845+00:00 by Eclipse SUMO duarouter 1.28.0
<duarouterConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/duarouterConfiguration.xsd">

    <input>
        <net-file value="i24_nashville.net.xml"/>
        <route-files value="i24_nashville.flows.xml"/>
    </input>

    <output>
        <output-file value="i24_nashville.rou.xml"/>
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
    <flow id="e_ramp_car" type="car" begin="0.00" end="600.00" perHour="180.00" departLane="best" departSpeed="max">
        <route edges="-635462233 -246744934#2 -246744934#1 180933392#0 180933392#1 173720363#1-AddedOnRampEdge 173720363#1 173720363#1-AddedOffRampEdge 173720363#2"/>
    </flow>
    <flow id="e_ramp_off2_car" type="car" begin="0.00" end="600.00" perHour="20.00" departLane="best" departSpeed="max">
        <route edges="-635462233 -246744934#2 -246744934#1 180933392#0 180933392#1 173720363#1-AddedOnRampEdge 173720363#1 173720363#1-AddedOffRampEdge 41888573"/>
    </flow>
    <flow id="e_thru_car" type="car" begin="0.00" end="600.00" perHour="150.00" departLane="best" departSpeed="max">
        <route edges="-635462233 -246744934#2 -246744934#1 -246744934#0 -240000838#40"/>
    </flow>
    <flow id="main_car" type="car" begin="0.00" end="600.00" perHour="4275.53" departLane="best" departSpeed="max">
        <route edges="635462234 173720363#0 173720363#1-AddedOnRampEdge 173720363#1 173720363#1-AddedOffRampEdge 173720363#2"/>
    </flow>
    <vType id="truck" length="15.00" minGap="3.00" maxSpeed="29.06" speedFactor="normc(1.00,0.05,0.20,2.00)" vClass="truck" width="2.55" carFollowModel="Krauss" accel="1.0" decel="3.0" emergencyDecel="6.0" sigma="0.5" tau="1.0"/>
    <flow id="main_truck" type="truck" begin="0.00" end="600.00" perHour="475.00" departLane="best" departSpeed="max">
        <route edges="635462234 173720363#0 173720363#1-AddedOnRampEdge 173720363#1 173720363#1-AddedOffRampEdge 173720363#2"/>
    </flow>
    <flow id="off1_e_car" type="car" begin="0.00" end="600.00" perHour="324.00" departLane="best" departSpeed="max">
        <route edges="635462234 19591000#0 19591000#1 635462233"/>
    </flow>
    <flow id="off1_e_truck" type="truck" begin="0.00" end="600.00" perHour="36.00" departLane="best" departSpeed="max">
        <route edges="635462234 19591000#0 19591000#1 635462233"/>
    </flow>
    <flow id="off1_w_car" type="car" begin="0.00" end="600.00" perHour="360.00" departLane="best" departSpeed="max">
        <route edges="635462234 19591000#0 19591003 -246744934#1 -246744934#0 -240000838#40"/>
    </flow>
    <flow id="off2_car" type="car" begin="0.00" end="600.00" perHour="475.00" departLane="best" departSpeed="max">
        <route edges="635462234 173720363#0 173720363#1-AddedOnRampEdge 173720363#1 173720363#1-AddedOffRampEdge 41888573"/>
    </flow>
    <flow id="off2_truck" type="truck" begin="0.00" end="600.00" perHour="53.00" departLane="best" departSpeed="max">
        <route edges="635462234 173720363#0 173720363#1-AddedOnRampEdge 173720363#1 173720363#1-AddedOffRampEdge 41888573"/>
    </flow>
    <flow id="w_ramp_car" type="car" begin="0.00" end="600.00" perHour="200.00" departLane="best" departSpeed="max">
        <route edges="240000838#40 173720376 180933392#1 173720363#1-AddedOnRampEdge 173720363#1 173720363#1-AddedOffRampEdge 173720363#2"/>
    </flow>
    <flow id="w_ramp_off2_car" type="car" begin="0.00" end="600.00" perHour="25.00" departLane="best" departSpeed="max">
        <route edges="240000838#40 173720376 180933392#1 173720363#1-AddedOnRampEdge 173720363#1 173720363#1-AddedOffRampEdge 41888573"/>
    </flow>
    <flow id="w_ramp_truck" type="truck" begin="0.00" end="600.00" perHour="25.00" departLane="best" departSpeed="max">
        <route edges="240000838#40 173720376 180933392#1 173720363#1-AddedOnRampEdge 173720363#1 173720363#1-AddedOffRampEdge 173720363#2"/>
    </flow>
    <flow id="w_thru_car" type="car" begin="0.00" end="600.00" perHour="150.00" departLane="best" departSpeed="max">
        <route edges="240000838#40 246744934#0 246744934#1 246744934#2 635462233"/>
    </flow>
</routes>
