<?xml version="1.0" encoding="UTF-8"?>
<!-- Shop floor of Cruz (FEUP 2021), "Multi AGV Communication Failure Tolerant Industrial
     Supervisory System", Sec. 3.2.2 / Figs. 3.4, 3.5, 4.3, 5.6: 173 cm x 123 cm, 46 nodes,
     10 stations, links between 15.6 cm and 25.15 cm. Frame: origin top-left, X right, Y down, m.
     Reconstructed: the thesis figures survive only as garbled text, so node placement follows
     the label order of Fig. 5.6, the node/station statements of Ch. 4-5 and the Table 3.1 X
     coordinates of the y~0.2 row; see docs/thesis-notes.md. -->
<map name="shopfloor" width_m="1.73" height_m="1.23">
  <node id="1" x="1.33" y="1.21"/>
  <node id="2" x="0.94" y="0.61"/>
  <node id="3" x="1.13" y="0.61"/>
  <node id="4" x="0.76" y="0.61"/>
  <node id="5" x="0.28" y="0.61"/>
  <node id="6" x="1.13" y="0.77"/>
  <node id="7" x="1.58" y="1.00"/>
  <node id="8" x="0.76" y="1.00"/>
  <node id="9" x="1.33" y="1.00"/>
  <node id="10" x="1.33" y="0.77"/>
  <node id="11" x="1.33" y="0.22"/>
  <node id="12" x="1.13" y="0.22"/>
  <node id="13" x="1.33" y="0.42"/>
  <node id="14" x="0.76" y="0.42"/>
  <node id="15" x="0.76" y="0.77"/>
  <node id="16" x="0.94" y="0.77"/>
  <node id="17" x="1.33" y="0.61"/>
  <node id="18" x="0.94" y="0.22"/>
  <node id="19" x="0.76" y="0.22"/>
  <node id="20" x="0.58" y="1.00"/>
  <node id="21" x="0.58" y="1.21"/>
  <node id="22" x="0.58" y="0.77"/>
  <node id="23" x="0.37" y="0.77"/>
  <node id="24" x="0.40" y="0.22"/>
  <node id="25" x="0.58" y="0.22"/>
  <node id="26" x="0.08" y="0.22"/>
  <node id="27" x="0.236" y="0.22"/>
  <node id="28" x="0.08" y="0.42"/>
  <node id="29" x="0.08" y="0.61"/>
  <node id="30" x="0.08" y="1.00"/>
  <node id="31" x="0.58" y="0.04"/>
  <node id="32" x="0.28" y="0.42"/>
  <node id="33" x="1.33" y="0.04"/>
  <node id="34" x="1.58" y="0.04"/>
  <node id="35" x="1.58" y="0.22"/>
  <node id="36" x="1.58" y="0.42"/>
  <node id="37" x="1.58" y="0.61"/>
  <node id="38" x="1.58" y="0.77"/>
  <node id="39" x="0.94" y="1.00"/>
  <node id="40" x="1.13" y="1.00"/>
  <node id="41" x="1.13" y="0.42"/>
  <node id="42" x="0.94" y="0.42"/>
  <node id="43" x="0.33" y="1.00"/>
  <node id="44" x="0.58" y="0.61"/>
  <node id="45" x="0.58" y="0.42"/>
  <node id="46" x="0.08" y="0.77"/>
  <!-- row y=0.22 -->
  <link from="26" to="27"/>
  <link from="27" to="24"/>
  <link from="24" to="25"/>
  <link from="25" to="19"/>
  <link from="19" to="18"/>
  <link from="18" to="12"/>
  <link from="12" to="11"/>
  <link from="11" to="35"/>
  <!-- row y=0.42 -->
  <link from="14" to="42"/>
  <link from="42" to="41"/>
  <link from="41" to="13"/>
  <!-- row y=0.77 -->
  <link from="22" to="15"/>
  <link from="15" to="16"/>
  <link from="16" to="6"/>
  <link from="6" to="10"/>
  <link from="10" to="38"/>
  <!-- row y=1.00 (no 9-7 link: 40 is the only free neighbour of 9, Sec. 5.2.3) -->
  <link from="30" to="43"/>
  <link from="43" to="20"/>
  <link from="20" to="8"/>
  <link from="8" to="39"/>
  <link from="39" to="40"/>
  <link from="40" to="9"/>
  <!-- column x=0.08 -->
  <link from="26" to="28"/>
  <link from="28" to="29"/>
  <link from="29" to="46"/>
  <link from="46" to="30"/>
  <!-- column x=0.58 -->
  <link from="25" to="45"/>
  <link from="45" to="44"/>
  <link from="44" to="22"/>
  <link from="22" to="20"/>
  <!-- column x=0.76 (nodes 4 19 14 15 8, Sec. 5.2.2) -->
  <link from="19" to="14"/>
  <link from="14" to="4"/>
  <link from="4" to="15"/>
  <link from="15" to="8"/>
  <!-- column x=0.94 -->
  <link from="18" to="42"/>
  <link from="42" to="2"/>
  <link from="2" to="16"/>
  <link from="16" to="39"/>
  <!-- column x=1.13 -->
  <link from="12" to="41"/>
  <link from="6" to="40"/>
  <!-- column x=1.33 -->
  <link from="13" to="17"/>
  <link from="17" to="10"/>
  <link from="10" to="9"/>
  <!-- column x=1.58 -->
  <link from="35" to="36"/>
  <link from="36" to="37"/>
  <link from="37" to="38"/>
  <link from="38" to="7"/>
  <!-- dead-end spurs -->
  <link from="17" to="3"/>
  <link from="20" to="21"/>
  <link from="22" to="23"/>
  <link from="9" to="1"/>
  <link from="29" to="5"/>
  <link from="28" to="32"/>
  <link from="35" to="34"/>
  <link from="25" to="31"/>
  <link from="11" to="33"/>
  <!-- stations -->
  <station id="1" node="1"/>  <!-- dead end below node 9 (Sec. 5.2.2: station 1 is node 1) -->
  <station id="2" node="12"/>  <!-- row node (Sec. 5.2.2: station 2 is node 12) -->
  <station id="3" node="16"/>  <!-- row node (Sec. 5.2.1: station 3 is node 16) -->
  <station id="4" node="3"/>  <!-- dead end whose only neighbour is 17, reached from 10 (Sec. 5.2.3) -->
  <station id="5" node="18"/>  <!-- row node (Sec. 5.2.1: station 5 is node 18) -->
  <station id="6" node="21"/>  <!-- dead end below 20, vertical spur (robots start there at 90 / -90 deg) -->
  <station id="7" node="23"/>  <!-- dead end west of 22, beside the 15-22-20 corridor robot 1 uses (Sec. 4.1.1.5) -->
  <station id="8" node="34"/>  <!-- dead end above 35 -->
  <station id="9" node="5"/>  <!-- dead end east of 29 -->
  <station id="10" node="32"/>  <!-- dead end east of 28, next to station 9 -->
</map>
