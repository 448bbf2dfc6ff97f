<?xml version="1.0" encoding="UTF-8"?>
<!-- Demand for the i210_pasadena cut (input of duarouter; see README.md).
     0..600 s, constant rates in veh/h. Mainline 1500 veh/h/lane on 5 lanes, 10 % of it leaves at the
     San Rafael Avenue off-ramp; on-ramp inflows of Flow's I-210 example (500 veh/h) on the Colorado
     Freeway ramp and 400 veh/h through the ramp meter; light arterial traffic at the signalised
     ramp terminal. Drivers: SUMO's default passenger car (Krauss), parameters written out. -->
<routes>
    <vType id="car" vClass="passenger" carFollowModel="Krauss" accel="2.6" decel="4.5" emergencyDecel="9.0" sigma="0.5" tau="1.0" minGap="2.5" length="5.0" speedDev="0.1"/>

    <!-- mainline (Ventura Freeway, 5 lanes): 7500 veh/h -->
    <flow id="main"       type="car" from="119257914"  to="119257908#3" begin="0" end="600" vehsPerHour="6750" departLane="best" departSpeed="max"/>
    <flow id="main_off_r" type="car" from="119257914"  to="405551584"   begin="0" end="600" vehsPerHour="375"  departLane="best" departSpeed="max"/>
    <flow id="main_off_l" type="car" from="119257914"  to="-173365377"  begin="0" end="600" vehsPerHour="375"  departLane="best" departSpeed="max"/>

    <!-- on-ramp A (Colorado Freeway connector): 500 veh/h, 5 % of it to the off-ramp (Flow: 20/421) -->
    <flow id="rampA"      type="car" from="27414342#0" to="119257908#3" begin="0" end="600" vehsPerHour="475"  departLane="best" departSpeed="max"/>
    <flow id="rampA_off"  type="car" from="27414342#0" to="405551584"   begin="0" end="600" vehsPerHour="25"   departLane="best" departSpeed="max"/>

    <!-- on-ramp B (through the ramp meter, signal 15336477): 400 veh/h, 3 % to the off-ramp (Flow: 9/321) -->
    <flow id="rampB"      type="car" from="27414400"   to="119257908#3" begin="0" end="600" vehsPerHour="390"  departLane="best" departSpeed="max"/>
    <flow id="rampB_off"  type="car" from="27414400"   to="-173365377"  begin="0" end="600" vehsPerHour="10"   departLane="best" departSpeed="max"/>

    <!-- San Rafael Avenue through the signalised ramp terminal (signal 176888410) and onto on-ramp C -->
    <flow id="nw_thru"    type="car" from="173365377"  to="405551584"   begin="0" end="600" vehsPerHour="180"  departLane="best" departSpeed="max"/>
    <flow id="nw_ramp"    type="car" from="173365377"  to="119257908#3" begin="0" end="600" vehsPerHour="120"  departLane="best" departSpeed="max"/>
    <flow id="se_thru"    type="car" from="-405551584" to="-173365377"  begin="0" end="600" vehsPerHour="90"   departLane="best" departSpeed="max"/>
    <flow id="se_ramp"    type="car" from="-405551584" to="119257908#3" begin="0" end="600" vehsPerHour="60"   departLane="best" departSpeed="max"/>
</routes>
