<?xml version="1.0" encoding="UTF-8"?>
<!-- Experiment 1 (style prediction): the target (the paper's blue car) on the main road, two ramp cars
     (yellow and red) ahead of it in distance to the merge point, and an observer 50 m behind the
     target on the main road. All at 15 m/s; every car may brake at up to 9 m/s² (its emergencyDecel),
     so that the target can follow its own P-CBF row as the row first binds. -->
<routes>
    <vType id="car" length="5" minGap="2.5" accel="2.6" decel="9" emergencyDecel="9" maxSpeed="44"
           sigma="0" tau="1" speedFactor="1" speedDev="0"/>
    <route id="main" edges="main_in merge main_out"/>
    <route id="ramp" edges="ramp merge main_out"/>
    <vehicle id="ramp1" type="car" route="ramp" depart="0" departPos="100" departSpeed="15"/>
    <vehicle id="ramp2" type="car" route="ramp" depart="0" departPos="80" departSpeed="15"/>
    <vehicle id="target" type="car" route="main" depart="0" departPos="70" departSpeed="15"/>
    <vehicle id="observer" type="car" route="main" depart="0" departPos="20" departSpeed="15"/>
</routes>
