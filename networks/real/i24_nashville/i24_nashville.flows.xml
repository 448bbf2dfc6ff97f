<?xml version="1.0" encoding="UTF-8"?>
<!-- Demand for the i24_nashville cut (input of duarouter; see README.md).
     0..600 s, constant rates in veh/h. Mainline 1500 veh/h/lane on 4 lanes (6000 veh/h) with 10 %
     trucks; 12 % of it leaves at the first off-ramp (signalised diamond interchange), 10 % of the
     rest at the second off-ramp. 450 veh/h join at the on-ramp. Cars: SUMO's default passenger car
     (Krauss), parameters written out. Trucks: 15 m, slower to accelerate and brake. Trucks do not
     use the 10 m link between the two signals of the interchange (a 15 m truck stopped there
     blocks both junctions). -->
<routes>
    <vType id="car"   vClass="passenger" carFollowModel="Krauss" accel="2.6" decel="4.5" emergencyDecel="9.0" sigma="0.5" tau="1.0" minGap="2.5" length="5.0" speedDev="0.1"/>
    <vType id="truck" vClass="truck"     carFollowModel="Krauss" accel="1.0" decel="3.0" emergencyDecel="6.0" sigma="0.5" tau="1.0" minGap="3.0" length="15.0" width="2.55" maxSpeed="29.06" speedDev="0.05"/>

    <!-- mainline, 4 lanes: 6000 veh/h -->
    <flow id="main_car"        type="car"   from="635462234" to="173720363#2"   begin="0" end="600" vehsPerHour="4277" departLane="best" departSpeed="max"/>
    <flow id="main_truck"      type="truck" from="635462234" to="173720363#2"   begin="0" end="600" vehsPerHour="475"  departLane="best" departSpeed="max"/>
    <flow id="off1_e_car"      type="car"   from="635462234" to="635462233"     begin="0" end="600" vehsPerHour="324"  departLane="best" departSpeed="max"/>
    <flow id="off1_e_truck"    type="truck" from="635462234" to="635462233"     begin="0" end="600" vehsPerHour="36"   departLane="best" departSpeed="max"/>
    <flow id="off1_w_car"      type="car"   from="635462234" to="-240000838#40" begin="0" end="600" vehsPerHour="360"  departLane="best" departSpeed="max"/>
    <flow id="off2_car"        type="car"   from="635462234" to="41888573"      begin="0" end="600" vehsPerHour="475"  departLane="best" departSpeed="max"/>
    <flow id="off2_truck"      type="truck" from="635462234" to="41888573"      begin="0" end="600" vehsPerHour="53"   departLane="best" departSpeed="max"/>

    <!-- cross street, west side: free right turn onto the on-ramp, or straight through both signals -->
    <flow id="w_ramp_car"      type="car"   from="240000838#40" to="173720363#2" begin="0" end="600" vehsPerHour="200" departLane="best" departSpeed="max"/>
    <flow id="w_ramp_truck"    type="truck" from="240000838#40" to="173720363#2" begin="0" end="600" vehsPerHour="25"  departLane="best" departSpeed="max"/>
    <flow id="w_ramp_off2_car" type="car"   from="240000838#40" to="41888573"    begin="0" end="600" vehsPerHour="25"  departLane="best" departSpeed="max"/>
    <flow id="w_thru_car"      type="car"   from="240000838#40" to="635462233"   begin="0" end="600" vehsPerHour="150" departLane="best" departSpeed="max"/>

    <!-- cross street, east side: left turn onto the on-ramp at signal 1913883938, or straight through -->
    <flow id="e_ramp_car"      type="car"   from="-635462233" to="173720363#2"   begin="0" end="600" vehsPerHour="180" departLane="best" departSpeed="max"/>
    <flow id="e_ramp_off2_car" type="car"   from="-635462233" to="41888573"      begin="0" end="600" vehsPerHour="20"  departLane="best" departSpeed="max"/>
    <flow id="e_thru_car"      type="car"   from="-635462233" to="-240000838#40" begin="0" end="600" vehsPerHour="150" departLane="best" departSpeed="max"/>
</routes>
