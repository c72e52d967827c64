<!-- A valid map for the infeasible-mission case: one corridor 1-2-3-4, no siding. -->
<map name="corridor" width_m="0.8" height_m="0.2">
  <node id="1" x="0.0" y="0.1"/>
  <node id="2" x="0.2" y="0.1"/>
  <node id="3" x="0.4" y="0.1"/>
  <node id="4" x="0.6" y="0.1"/>
  <link from="1" to="2"/>
  <link from="2" to="3"/>
  <link from="3" to="4"/>
  <station id="1" node="1"/>
  <station id="2" node="4"/>
</map>
