<?xml version="1.0" encoding="UTF-8"?>
<!-- Experiments 2 and 3 (classic CBF sweep, P-CBF weighting): two P-CBF cars, both at 15 m/s, both
     10 m into their 286.33 m approach lanes, i.e. the same distance to the merge point (291.7 m along
     the lane centre lines). The main-road car is the ego, the ramp car the merger. sigma = 0: the SUMO
     model is not used for them (both are P-CBF controlled), it only keeps the vehicle types exact. -->
<routes>
    <vType id="car" length="5" minGap="2.5" accel="2.6" decel="4.5" emergencyDecel="9" maxSpeed="44"
           sigma="0" tau="1" speedFactor="1" speedDev="0"/>
    <route id="main" edges="main_in merge main_out"/>
    <route id="ramp" edges="ramp merge main_out"/>
    <vehicle id="ego" type="car" route="main" depart="0" departPos="10" departSpeed="15"/>
    <vehicle id="merger" type="car" route="ramp" depart="0" departPos="10" departSpeed="15"/>
</routes>
