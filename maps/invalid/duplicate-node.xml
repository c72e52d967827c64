<!-- expect: :5: duplicate node id 2 -->
<map name="invalid" width_m="1" height_m="1">
  <node id="1" x="0.0" y="0.0"/>
  <node id="2" x="0.2" y="0.0"/>
  <node id="2" x="0.4" y="0.4"/>
  <node id="3" x="0.2" y="0.2"/>
  <link from="1" to="2"/>
  <link from="2" to="3"/>
  <station id="1" node="1"/>
  <station id="2" node="3"/>
</map>
