<?xml version="1.0" encoding="UTF-8"?>
<!-- Step 1 of the cut: split the 2096 m mainline edge 635462234 so that only its last ~690 m
     (upstream of the off-ramp diverge) is kept. The upstream piece is dropped in step 2. -->
<edges>
    <edge id="635462234">
        <split pos="1400" id="635462234_cut" idBefore="635462234_upstream" idAfter="635462234"/>
    </edge>
</edges>
