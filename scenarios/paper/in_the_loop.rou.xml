<?xml version="1.0" encoding="UTF-8"?>
<!-- Experiment 4 (prediction in the loop). slow: a SUMO-driven car (not automated) that starts at
     3 m/s far up the ramp and accelerates at 1 m/s^2 to 20 m/s; the merger (P-CBF) catches up with it
     in the first seconds, which is the interaction the ego observes. ego: main road, 2 m behind the
     merger in distance to the merge point. -->
<routes>
    <vType id="car" length="5" minGap="2.5" accel="2.6" decel="4.5" emergencyDecel="9" maxSpeed="44"
           sigma="0" tau="1" speedFactor="1" speedDev="0"/>
    <vType id="slow" length="5" minGap="2.5" accel="1.0" decel="4.5" emergencyDecel="9" maxSpeed="20"
           sigma="0" tau="1" speedFactor="1" speedDev="0"/>
    <route id="main" edges="main_in merge main_out"/>
    <route id="ramp" edges="ramp merge main_out"/>
    <vehicle id="slow" type="slow" route="ramp" depart="0" departPos="141.8" departSpeed="3"/>
    <vehicle id="merger" type="car" route="ramp" depart="0" departPos="20" departSpeed="15"/>
    <vehicle id="ego" type="car" route="main" depart="0" departPos="18" departSpeed="15"/>
</routes>
