<?xml version="1.0" encoding="UTF-8"?>
<!-- Node patch applied while cutting: node 16218731 (San Rafael Avenue / Colorado Boulevard signal)
     keeps only the two San Rafael Avenue edge stubs after the cut, so its signal is removed
     and it becomes a plain boundary node. -->
<nodes>
    <node id="16218731" type="priority"/>
</nodes>
