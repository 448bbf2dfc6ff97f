<?xml version="1.0" encoding="UTF-8"?>
<!-- Step 3 of the cut: lane connections around the lanes that `netconvert ramps.set 173720363#1`
     added (an acceleration lane at the on-ramp merge, 173720363#1-AddedOnRampEdge, and a
     deceleration lane at the second off-ramp, 173720363#1-AddedOffRampEdge). The loaded
     network's explicit connections were kept unshifted, which would put the on-ramp and mainline
     lane 0 onto the same lane and leave the leftmost lane before the off-ramp a dead end. This
     rewires them the way netconvert builds ramps from scratch: mainline lanes shift one to the
     left onto the added lane's edge, the on-ramp feeds only the acceleration lane, the
     deceleration lane (lane 0) leads only to the off-ramp. -->
<connections>
    <delete from="180933392#1" to="173720363#1-AddedOnRampEdge" fromLane="0" toLane="1"/>
    <delete from="173720363#0" to="173720363#1-AddedOnRampEdge" fromLane="0" toLane="0"/>
    <delete from="173720363#0" to="173720363#1-AddedOnRampEdge" fromLane="1" toLane="1"/>
    <delete from="173720363#0" to="173720363#1-AddedOnRampEdge" fromLane="2" toLane="2"/>
    <delete from="173720363#0" to="173720363#1-AddedOnRampEdge" fromLane="3" toLane="3"/>
    <connection from="173720363#0" to="173720363#1-AddedOnRampEdge" fromLane="0" toLane="1"/>
    <connection from="173720363#0" to="173720363#1-AddedOnRampEdge" fromLane="1" toLane="2"/>
    <connection from="173720363#0" to="173720363#1-AddedOnRampEdge" fromLane="2" toLane="3"/>
    <connection from="173720363#0" to="173720363#1-AddedOnRampEdge" fromLane="3" toLane="4"/>
    <delete from="173720363#1-AddedOffRampEdge" to="173720363#2" fromLane="0" toLane="0"/>
    <delete from="173720363#1-AddedOffRampEdge" to="173720363#2" fromLane="1" toLane="1"/>
    <delete from="173720363#1-AddedOffRampEdge" to="173720363#2" fromLane="2" toLane="2"/>
    <delete from="173720363#1-AddedOffRampEdge" to="173720363#2" fromLane="3" toLane="3"/>
    <connection from="173720363#1-AddedOffRampEdge" to="173720363#2" fromLane="1" toLane="0"/>
    <connection from="173720363#1-AddedOffRampEdge" to="173720363#2" fromLane="2" toLane="1"/>
    <connection from="173720363#1-AddedOffRampEdge" to="173720363#2" fromLane="3" toLane="2"/>
    <connection from="173720363#1-AddedOffRampEdge" to="173720363#2" fromLane="4" toLane="3"/>
</connections>
