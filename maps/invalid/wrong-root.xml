<!-- expect: :2: the root element must be <map>, found <graph> -->
<graph name="invalid" width_m="1" height_m="1">
  <node id="1" x="0.0" y="0.0"/>
  <node id="2" x="0.2" y="0.0"/>
  <node id="3" x="0.2" y="0.2"/>
  <link from="1" to="2"/>
  <link from="2" to="2"/>
  <station id="1" node="1"/>
  <station id="2" node="3"/>
</graph>
