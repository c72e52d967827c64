<?xml version="1.0" encoding="UTF-8"?>
<!-- Warehouse for scale tests and benchmarks: 25 north-south aisles (x = 1, 3, ..., 49 m)
     crossed by 7 east-west cross-aisles (y = 1, 4, ..., 19 m); between cross-aisles the racks
     leave two single-lane aisle nodes. Links 1 m, axis-aligned. Stations on dead-end spurs:
     24 dock doors (y = 20 m), 12 pick points (y = 0 m), 8 side chargers.
     Origin top-left, X right, Y down, metres. -->
<map name="warehouse" width_m="51" height_m="21">
  <node id="1" x="1.0" y="1.0"/>
  <node id="2" x="1.0" y="2.0"/>
  <node id="3" x="1.0" y="3.0"/>
  <node id="4" x="1.0" y="4.0"/>
  <node id="5" x="1.0" y="5.0"/>
  <node id="6" x="1.0" y="6.0"/>
  <node id="7" x="1.0" y="7.0"/>
  <node id="8" x="1.0" y="8.0"/>
  <node id="9" x="1.0" y="9.0"/>
  <node id="10" x="1.0" y="10.0"/>
  <node id="11" x="1.0" y="11.0"/>
  <node id="12" x="1.0" y="12.0"/>
  <node id="13" x="1.0" y="13.0"/>
  <node id="14" x="1.0" y="14.0"/>
  <node id="15" x="1.0" y="15.0"/>
  <node id="16" x="1.0" y="16.0"/>
  <node id="17" x="1.0" y="17.0"/>
  <node id="18" x="1.0" y="18.0"/>
  <node id="19" x="1.0" y="19.0"/>
  <node id="20" x="2.0" y="1.0"/>
  <node id="21" x="2.0" y="4.0"/>
  <node id="22" x="2.0" y="7.0"/>
  <node id="23" x="2.0" y="10.0"/>
  <node id="24" x="2.0" y="13.0"/>
  <node id="25" x="2.0" y="16.0"/>
  <node id="26" x="2.0" y="19.0"/>
  <node id="27" x="3.0" y="1.0"/>
  <node id="28" x="3.0" y="2.0"/>
  <node id="29" x="3.0" y="3.0"/>
  <node id="30" x="3.0" y="4.0"/>
  <node id="31" x="3.0" y="5.0"/>
  <node id="32" x="3.0" y="6.0"/>
  <node id="33" x="3.0" y="7.0"/>
  <node id="34" x="3.0" y="8.0"/>
  <node id="35" x="3.0" y="9.0"/>
  <node id="36" x="3.0" y="10.0"/>
  <node id="37" x="3.0" y="11.0"/>
  <node id="38" x="3.0" y="12.0"/>
  <node id="39" x="3.0" y="13.0"/>
  <node id="40" x="3.0" y="14.0"/>
  <node id="41" x="3.0" y="15.0"/>
  <node id="42" x="3.0" y="16.0"/>
  <node id="43" x="3.0" y="17.0"/>
  <node id="44" x="3.0" y="18.0"/>
  <node id="45" x="3.0" y="19.0"/>
  <node id="46" x="4.0" y="1.0"/>
  <node id="47" x="4.0" y="4.0"/>
  <node id="48" x="4.0" y="7.0"/>
  <node id="49" x="4.0" y="10.0"/>
  <node id="50" x="4.0" y="13.0"/>
  <node id="51" x="4.0" y="16.0"/>
  <node id="52" x="4.0" y="19.0"/>
  <node id="53" x="5.0" y="1.0"/>
  <node id="54" x="5.0" y="2.0"/>
  <node id="55" x="5.0" y="3.0"/>
  <node id="56" x="5.0" y="4.0"/>
  <node id="57" x="5.0" y="5.0"/>
  <node id="58" x="5.0" y="6.0"/>
  <node id="59" x="5.0" y="7.0"/>
  <node id="60" x="5.0" y="8.0"/>
  <node id="61" x="5.0" y="9.0"/>
  <node id="62" x="5.0" y="10.0"/>
  <node id="63" x="5.0" y="11.0"/>
  <node id="64" x="5.0" y="12.0"/>
  <node id="65" x="5.0" y="13.0"/>
  <node id="66" x="5.0" y="14.0"/>
  <node id="67" x="5.0" y="15.0"/>
  <node id="68" x="5.0" y="16.0"/>
  <node id="69" x="5.0" y="17.0"/>
  <node id="70" x="5.0" y="18.0"/>
  <node id="71" x="5.0" y="19.0"/>
  <node id="72" x="6.0" y="1.0"/>
  <node id="73" x="6.0" y="4.0"/>
  <node id="74" x="6.0" y="7.0"/>
  <node id="75" x="6.0" y="10.0"/>
  <node id="76" x="6.0" y="13.0"/>
  <node id="77" x="6.0" y="16.0"/>
  <node id="78" x="6.0" y="19.0"/>
  <node id="79" x="7.0" y="1.0"/>
  <node id="80" x="7.0" y="2.0"/>
  <node id="81" x="7.0" y="3.0"/>
  <node id="82" x="7.0" y="4.0"/>
  <node id="83" x="7.0" y="5.0"/>
  <node id="84" x="7.0" y="6.0"/>
  <node id="85" x="7.0" y="7.0"/>
  <node id="86" x="7.0" y="8.0"/>
  <node id="87" x="7.0" y="9.0"/>
  <node id="88" x="7.0" y="10.0"/>
  <node id="89" x="7.0" y="11.0"/>
  <node id="90" x="7.0" y="12.0"/>
  <node id="91" x="7.0" y="13.0"/>
  <node id="92" x="7.0" y="14.0"/>
  <node id="93" x="7.0" y="15.0"/>
  <node id="94" x="7.0" y="16.0"/>
  <node id="95" x="7.0" y="17.0"/>
  <node id="96" x="7.0" y="18.0"/>
  <node id="97" x="7.0" y="19.0"/>
  <node id="98" x="8.0" y="1.0"/>
  <node id="99" x="8.0" y="4.0"/>
  <node id="100" x="8.0" y="7.0"/>
  <node id="101" x="8.0" y="10.0"/>
  <node id="102" x="8.0" y="13.0"/>
  <node id="103" x="8.0" y="16.0"/>
  <node id="104" x="8.0" y="19.0"/>
  <node id="105" x="9.0" y="1.0"/>
  <node id="106" x="9.0" y="2.0"/>
  <node id="107" x="9.0" y="3.0"/>
  <node id="108" x="9.0" y="4.0"/>
  <node id="109" x="9.0" y="5.0"/>
  <node id="110" x="9.0" y="6.0"/>
  <node id="111" x="9.0" y="7.0"/>
  <node id="112" x="9.0" y="8.0"/>
  <node id="113" x="9.0" y="9.0"/>
  <node id="114" x="9.0" y="10.0"/>
  <node id="115" x="9.0" y="11.0"/>
  <node id="116" x="9.0" y="12.0"/>
  <node id="117" x="9.0" y="13.0"/>
  <node id="118" x="9.0" y="14.0"/>
  <node id="119" x="9.0" y="15.0"/>
  <node id="120" x="9.0" y="16.0"/>
  <node id="121" x="9.0" y="17.0"/>
  <node id="122" x="9.0" y="18.0"/>
  <node id="123" x="9.0" y="19.0"/>
  <node id="124" x="10.0" y="1.0"/>
  <node id="125" x="10.0" y="4.0"/>
  <node id="126" x="10.0" y="7.0"/>
  <node id="127" x="10.0" y="10.0"/>
  <node id="128" x="10.0" y="13.0"/>
  <node id="129" x="10.0" y="16.0"/>
  <node id="130" x="10.0" y="19.0"/>
  <node id="131" x="11.0" y="1.0"/>
  <node id="132" x="11.0" y="2.0"/>
  <node id="133" x="11.0" y="3.0"/>
  <node id="134" x="11.0" y="4.0"/>
  <node id="135" x="11.0" y="5.0"/>
  <node id="136" x="11.0" y="6.0"/>
  <node id="137" x="11.0" y="7.0"/>
  <node id="138" x="11.0" y="8.0"/>
  <node id="139" x="11.0" y="9.0"/>
  <node id="140" x="11.0" y="10.0"/>
  <node id="141" x="11.0" y="11.0"/>
  <node id="142" x="11.0" y="12.0"/>
  <node id="143" x="11.0" y="13.0"/>
  <node id="144" x="11.0" y="14.0"/>
  <node id="145" x="11.0" y="15.0"/>
  <node id="146" x="11.0" y="16.0"/>
  <node id="147" x="11.0" y="17.0"/>
  <node id="148" x="11.0" y="18.0"/>
  <node id="149" x="11.0" y="19.0"/>
  <node id="150" x="12.0" y="1.0"/>
  <node id="151" x="12.0" y="4.0"/>
  <node id="152" x="12.0" y="7.0"/>
  <node id="153" x="12.0" y="10.0"/>
  <node id="154" x="12.0" y="13.0"/>
  <node id="155" x="12.0" y="16.0"/>
  <node id="156" x="12.0" y="19.0"/>
  <node id="157" x="13.0" y="1.0"/>
  <node id="158" x="13.0" y="2.0"/>
  <node id="159" x="13.0" y="3.0"/>
  <node id="160" x="13.0" y="4.0"/>
  <node id="161" x="13.0" y="5.0"/>
  <node id="162" x="13.0" y="6.0"/>
  <node id="163" x="13.0" y="7.0"/>
  <node id="164" x="13.0" y="8.0"/>
  <node id="165" x="13.0" y="9.0"/>
  <node id="166" x="13.0" y="10.0"/>
  <node id="167" x="13.0" y="11.0"/>
  <node id="168" x="13.0" y="12.0"/>
  <node id="169" x="13.0" y="13.0"/>
  <node id="170" x="13.0" y="14.0"/>
  <node id="171" x="13.0" y="15.0"/>
  <node id="172" x="13.0" y="16.0"/>
  <node id="173" x="13.0" y="17.0"/>
  <node id="174" x="13.0" y="18.0"/>
  <node id="175" x="13.0" y="19.0"/>
  <node id="176" x="14.0" y="1.0"/>
  <node id="177" x="14.0" y="4.0"/>
  <node id="178" x="14.0" y="7.0"/>
  <node id="179" x="14.0" y="10.0"/>
  <node id="180" x="14.0" y="13.0"/>
  <node id="181" x="14.0" y="16.0"/>
  <node id="182" x="14.0" y="19.0"/>
  <node id="183" x="15.0" y="1.0"/>
  <node id="184" x="15.0" y="2.0"/>
  <node id="185" x="15.0" y="3.0"/>
  <node id="186" x="15.0" y="4.0"/>
  <node id="187" x="15.0" y="5.0"/>
  <node id="188" x="15.0" y="6.0"/>
  <node id="189" x="15.0" y="7.0"/>
  <node id="190" x="15.0" y="8.0"/>
  <node id="191" x="15.0" y="9.0"/>
  <node id="192" x="15.0" y="10.0"/>
  <node id="193" x="15.0" y="11.0"/>
  <node id="194" x="15.0" y="12.0"/>
  <node id="195" x="15.0" y="13.0"/>
  <node id="196" x="15.0" y="14.0"/>
  <node id="197" x="15.0" y="15.0"/>
  <node id="198" x="15.0" y="16.0"/>
  <node id="199" x="15.0" y="17.0"/>
  <node id="200" x="15.0" y="18.0"/>
  <node id="201" x="15.0" y="19.0"/>
  <node id="202" x="16.0" y="1.0"/>
  <node id="203" x="16.0" y="4.0"/>
  <node id="204" x="16.0" y="7.0"/>
  <node id="205" x="16.0" y="10.0"/>
  <node id="206" x="16.0" y="13.0"/>
  <node id="207" x="16.0" y="16.0"/>
  <node id="208" x="16.0" y="19.0"/>
  <node id="209" x="17.0" y="1.0"/>
  <node id="210" x="17.0" y="2.0"/>
  <node id="211" x="17.0" y="3.0"/>
  <node id="212" x="17.0" y="4.0"/>
  <node id="213" x="17.0" y="5.0"/>
  <node id="214" x="17.0" y="6.0"/>
  <node id="215" x="17.0" y="7.0"/>
  <node id="216" x="17.0" y="8.0"/>
  <node id="217" x="17.0" y="9.0"/>
  <node id="218" x="17.0" y="10.0"/>
  <node id="219" x="17.0" y="11.0"/>
  <node id="220" x="17.0" y="12.0"/>
  <node id="221" x="17.0" y="13.0"/>
  <node id="222" x="17.0" y="14.0"/>
  <node id="223" x="17.0" y="15.0"/>
  <node id="224" x="17.0" y="16.0"/>
  <node id="225" x="17.0" y="17.0"/>
  <node id="226" x="17.0" y="18.0"/>
  <node id="227" x="17.0" y="19.0"/>
  <node id="228" x="18.0" y="1.0"/>
  <node id="229" x="18.0" y="4.0"/>
  <node id="230" x="18.0" y="7.0"/>
  <node id="231" x="18.0" y="10.0"/>
  <node id="232" x="18.0" y="13.0"/>
  <node id="233" x="18.0" y="16.0"/>
  <node id="234" x="18.0" y="19.0"/>
  <node id="235" x="19.0" y="1.0"/>
  <node id="236" x="19.0" y="2.0"/>
  <node id="237" x="19.0" y="3.0"/>
  <node id="238" x="19.0" y="4.0"/>
  <node id="239" x="19.0" y="5.0"/>
  <node id="240" x="19.0" y="6.0"/>
  <node id="241" x="19.0" y="7.0"/>
  <node id="242" x="19.0" y="8.0"/>
  <node id="243" x="19.0" y="9.0"/>
  <node id="244" x="19.0" y="10.0"/>
  <node id="245" x="19.0" y="11.0"/>
  <node id="246" x="19.0" y="12.0"/>
  <node id="247" x="19.0" y="13.0"/>
  <node id="248" x="19.0" y="14.0"/>
  <node id="249" x="19.0" y="15.0"/>
  <node id="250" x="19.0" y="16.0"/>
  <node id="251" x="19.0" y="17.0"/>
  <node id="252" x="19.0" y="18.0"/>
  <node id="253" x="19.0" y="19.0"/>
  <node id="254" x="20.0" y="1.0"/>
  <node id="255" x="20.0" y="4.0"/>
  <node id="256" x="20.0" y="7.0"/>
  <node id="257" x="20.0" y="10.0"/>
  <node id="258" x="20.0" y="13.0"/>
  <node id="259" x="20.0" y="16.0"/>
  <node id="260" x="20.0" y="19.0"/>
  <node id="261" x="21.0" y="1.0"/>
  <node id="262" x="21.0" y="2.0"/>
  <node id="263" x="21.0" y="3.0"/>
  <node id="264" x="21.0" y="4.0"/>
  <node id="265" x="21.0" y="5.0"/>
  <node id="266" x="21.0" y="6.0"/>
  <node id="267" x="21.0" y="7.0"/>
  <node id="268" x="21.0" y="8.0"/>
  <node id="269" x="21.0" y="9.0"/>
  <node id="270" x="21.0" y="10.0"/>
  <node id="271" x="21.0" y="11.0"/>
  <node id="272" x="21.0" y="12.0"/>
  <node id="273" x="21.0" y="13.0"/>
  <node id="274" x="21.0" y="14.0"/>
  <node id="275" x="21.0" y="15.0"/>
  <node id="276" x="21.0" y="16.0"/>
  <node id="277" x="21.0" y="17.0"/>
  <node id="278" x="21.0" y="18.0"/>
  <node id="279" x="21.0" y="19.0"/>
  <node id="280" x="22.0" y="1.0"/>
  <node id="281" x="22.0" y="4.0"/>
  <node id="282" x="22.0" y="7.0"/>
  <node id="283" x="22.0" y="10.0"/>
  <node id="284" x="22.0" y="13.0"/>
  <node id="285" x="22.0" y="16.0"/>
  <node id="286" x="22.0" y="19.0"/>
  <node id="287" x="23.0" y="1.0"/>
  <node id="288" x="23.0" y="2.0"/>
  <node id="289" x="23.0" y="3.0"/>
  <node id="290" x="23.0" y="4.0"/>
  <node id="291" x="23.0" y="5.0"/>
  <node id="292" x="23.0" y="6.0"/>
  <node id="293" x="23.0" y="7.0"/>
  <node id="294" x="23.0" y="8.0"/>
  <node id="295" x="23.0" y="9.0"/>
  <node id="296" x="23.0" y="10.0"/>
  <node id="297" x="23.0" y="11.0"/>
  <node id="298" x="23.0" y="12.0"/>
  <node id="299" x="23.0" y="13.0"/>
  <node id="300" x="23.0" y="14.0"/>
  <node id="301" x="23.0" y="15.0"/>
  <node id="302" x="23.0" y="16.0"/>
  <node id="303" x="23.0" y="17.0"/>
  <node id="304" x="23.0" y="18.0"/>
  <node id="305" x="23.0" y="19.0"/>
  <node id="306" x="24.0" y="1.0"/>
  <node id="307" x="24.0" y="4.0"/>
  <node id="308" x="24.0" y="7.0"/>
  <node id="309" x="24.0" y="10.0"/>
  <node id="310" x="24.0" y="13.0"/>
  <node id="311" x="24.0" y="16.0"/>
  <node id="312" x="24.0" y="19.0"/>
  <node id="313" x="25.0" y="1.0"/>
  <node id="314" x="25.0" y="2.0"/>
  <node id="315" x="25.0" y="3.0"/>
  <node id="316" x="25.0" y="4.0"/>
  <node id="317" x="25.0" y="5.0"/>
  <node id="318" x="25.0" y="6.0"/>
  <node id="319" x="25.0" y="7.0"/>
  <node id="320" x="25.0" y="8.0"/>
  <node id="321" x="25.0" y="9.0"/>
  <node id="322" x="25.0" y="10.0"/>
  <node id="323" x="25.0" y="11.0"/>
  <node id="324" x="25.0" y="12.0"/>
  <node id="325" x="25.0" y="13.0"/>
  <node id="326" x="25.0" y="14.0"/>
  <node id="327" x="25.0" y="15.0"/>
  <node id="328" x="25.0" y="16.0"/>
  <node id="329" x="25.0" y="17.0"/>
  <node id="330" x="25.0" y="18.0"/>
  <node id="331" x="25.0" y="19.0"/>
  <node id="332" x="26.0" y="1.0"/>
  <node id="333" x="26.0" y="4.0"/>
  <node id="334" x="26.0" y="7.0"/>
  <node id="335" x="26.0" y="10.0"/>
  <node id="336" x="26.0" y="13.0"/>
  <node id="337" x="26.0" y="16.0"/>
  <node id="338" x="26.0" y="19.0"/>
  <node id="339" x="27.0" y="1.0"/>
  <node id="340" x="27.0" y="2.0"/>
  <node id="341" x="27.0" y="3.0"/>
  <node id="342" x="27.0" y="4.0"/>
  <node id="343" x="27.0" y="5.0"/>
  <node id="344" x="27.0" y="6.0"/>
  <node id="345" x="27.0" y="7.0"/>
  <node id="346" x="27.0" y="8.0"/>
  <node id="347" x="27.0" y="9.0"/>
  <node id="348" x="27.0" y="10.0"/>
  <node id="349" x="27.0" y="11.0"/>
  <node id="350" x="27.0" y="12.0"/>
  <node id="351" x="27.0" y="13.0"/>
  <node id="352" x="27.0" y="14.0"/>
  <node id="353" x="27.0" y="15.0"/>
  <node id="354" x="27.0" y="16.0"/>
  <node id="355" x="27.0" y="17.0"/>
  <node id="356" x="27.0" y="18.0"/>
  <node id="357" x="27.0" y="19.0"/>
  <node id="358" x="28.0" y="1.0"/>
  <node id="359" x="28.0" y="4.0"/>
  <node id="360" x="28.0" y="7.0"/>
  <node id="361" x="28.0" y="10.0"/>
  <node id="362" x="28.0" y="13.0"/>
  <node id="363" x="28.0" y="16.0"/>
  <node id="364" x="28.0" y="19.0"/>
  <node id="365" x="29.0" y="1.0"/>
  <node id="366" x="29.0" y="2.0"/>
  <node id="367" x="29.0" y="3.0"/>
  <node id="368" x="29.0" y="4.0"/>
  <node id="369" x="29.0" y="5.0"/>
  <node id="370" x="29.0" y="6.0"/>
  <node id="371" x="29.0" y="7.0"/>
  <node id="372" x="29.0" y="8.0"/>
  <node id="373" x="29.0" y="9.0"/>
  <node id="374" x="29.0" y="10.0"/>
  <node id="375" x="29.0" y="11.0"/>
  <node id="376" x="29.0" y="12.0"/>
  <node id="377" x="29.0" y="13.0"/>
  <node id="378" x="29.0" y="14.0"/>
  <node id="379" x="29.0" y="15.0"/>
  <node id="380" x="29.0" y="16.0"/>
  <node id="381" x="29.0" y="17.0"/>
  <node id="382" x="29.0" y="18.0"/>
  <node id="383" x="29.0" y="19.0"/>
  <node id="384" x="30.0" y="1.0"/>
  <node id="385" x="30.0" y="4.0"/>
  <node id="386" x="30.0" y="7.0"/>
  <node id="387" x="30.0" y="10.0"/>
  <node id="388" x="30.0" y="13.0"/>
  <node id="389" x="30.0" y="16.0"/>
  <node id="390" x="30.0" y="19.0"/>
  <node id="391" x="31.0" y="1.0"/>
  <node id="392" x="31.0" y="2.0"/>
  <node id="393" x="31.0" y="3.0"/>
  <node id="394" x="31.0" y="4.0"/>
  <node id="395" x="31.0" y="5.0"/>
  <node id="396" x="31.0" y="6.0"/>
  <node id="397" x="31.0" y="7.0"/>
  <node id="398" x="31.0" y="8.0"/>
  <node id="399" x="31.0" y="9.0"/>
  <node id="400" x="31.0" y="10.0"/>
  <node id="401" x="31.0" y="11.0"/>
  <node id="402" x="31.0" y="12.0"/>
  <node id="403" x="31.0" y="13.0"/>
  <node id="404" x="31.0" y="14.0"/>
  <node id="405" x="31.0" y="15.0"/>
  <node id="406" x="31.0" y="16.0"/>
  <node id="407" x="31.0" y="17.0"/>
  <node id="408" x="31.0" y="18.0"/>
  <node id="409" x="31.0" y="19.0"/>
  <node id="410" x="32.0" y="1.0"/>
  <node id="411" x="32.0" y="4.0"/>
  <node id="412" x="32.0" y="7.0"/>
  <node id="413" x="32.0" y="10.0"/>
  <node id="414" x="32.0" y="13.0"/>
  <node id="415" x="32.0" y="16.0"/>
  <node id="416" x="32.0" y="19.0"/>
  <node id="417" x="33.0" y="1.0"/>
  <node id="418" x="33.0" y="2.0"/>
  <node id="419" x="33.0" y="3.0"/>
  <node id="420" x="33.0" y="4.0"/>
  <node id="421" x="33.0" y="5.0"/>
  <node id="422" x="33.0" y="6.0"/>
  <node id="423" x="33.0" y="7.0"/>
  <node id="424" x="33.0" y="8.0"/>
  <node id="425" x="33.0" y="9.0"/>
  <node id="426" x="33.0" y="10.0"/>
  <node id="427" x="33.0" y="11.0"/>
  <node id="428" x="33.0" y="12.0"/>
  <node id="429" x="33.0" y="13.0"/>
  <node id="430" x="33.0" y="14.0"/>
  <node id="431" x="33.0" y="15.0"/>
  <node id="432" x="33.0" y="16.0"/>
  <node id="433" x="33.0" y="17.0"/>
  <node id="434" x="33.0" y="18.0"/>
  <node id="435" x="33.0" y="19.0"/>
  <node id="436" x="34.0" y="1.0"/>
  <node id="437" x="34.0" y="4.0"/>
  <node id="438" x="34.0" y="7.0"/>
  <node id="439" x="34.0" y="10.0"/>
  <node id="440" x="34.0" y="13.0"/>
  <node id="441" x="34.0" y="16.0"/>
  <node id="442" x="34.0" y="19.0"/>
  <node id="443" x="35.0" y="1.0"/>
  <node id="444" x="35.0" y="2.0"/>
  <node id="445" x="35.0" y="3.0"/>
  <node id="446" x="35.0" y="4.0"/>
  <node id="447" x="35.0" y="5.0"/>
  <node id="448" x="35.0" y="6.0"/>
  <node id="449" x="35.0" y="7.0"/>
  <node id="450" x="35.0" y="8.0"/>
  <node id="451" x="35.0" y="9.0"/>
  <node id="452" x="35.0" y="10.0"/>
  <node id="453" x="35.0" y="11.0"/>
  <node id="454" x="35.0" y="12.0"/>
  <node id="455" x="35.0" y="13.0"/>
  <node id="456" x="35.0" y="14.0"/>
  <node id="457" x="35.0" y="15.0"/>
  <node id="458" x="35.0" y="16.0"/>
  <node id="459" x="35.0" y="17.0"/>
  <node id="460" x="35.0" y="18.0"/>
  <node id="461" x="35.0" y="19.0"/>
  <node id="462" x="36.0" y="1.0"/>
  <node id="463" x="36.0" y="4.0"/>
  <node id="464" x="36.0" y="7.0"/>
  <node id="465" x="36.0" y="10.0"/>
  <node id="466" x="36.0" y="13.0"/>
  <node id="467" x="36.0" y="16.0"/>
  <node id="468" x="36.0" y="19.0"/>
  <node id="469" x="37.0" y="1.0"/>
  <node id="470" x="37.0" y="2.0"/>
  <node id="471" x="37.0" y="3.0"/>
  <node id="472" x="37.0" y="4.0"/>
  <node id="473" x="37.0" y="5.0"/>
  <node id="474" x="37.0" y="6.0"/>
  <node id="475" x="37.0" y="7.0"/>
  <node id="476" x="37.0" y="8.0"/>
  <node id="477" x="37.0" y="9.0"/>
  <node id="478" x="37.0" y="10.0"/>
  <node id="479" x="37.0" y="11.0"/>
  <node id="480" x="37.0" y="12.0"/>
  <node id="481" x="37.0" y="13.0"/>
  <node id="482" x="37.0" y="14.0"/>
  <node id="483" x="37.0" y="15.0"/>
  <node id="484" x="37.0" y="16.0"/>
  <node id="485" x="37.0" y="17.0"/>
  <node id="486" x="37.0" y="18.0"/>
  <node id="487" x="37.0" y="19.0"/>
  <node id="488" x="38.0" y="1.0"/>
  <node id="489" x="38.0" y="4.0"/>
  <node id="490" x="38.0" y="7.0"/>
  <node id="491" x="38.0" y="10.0"/>
  <node id="492" x="38.0" y="13.0"/>
  <node id="493" x="38.0" y="16.0"/>
  <node id="494" x="38.0" y="19.0"/>
  <node id="495" x="39.0" y="1.0"/>
  <node id="496" x="39.0" y="2.0"/>
  <node id="497" x="39.0" y="3.0"/>
  <node id="498" x="39.0" y="4.0"/>
  <node id="499" x="39.0" y="5.0"/>
  <node id="500" x="39.0" y="6.0"/>
  <node id="501" x="39.0" y="7.0"/>
  <node id="502" x="39.0" y="8.0"/>
  <node id="503" x="39.0" y="9.0"/>
  <node id="504" x="39.0" y="10.0"/>
  <node id="505" x="39.0" y="11.0"/>
  <node id="506" x="39.0" y="12.0"/>
  <node id="507" x="39.0" y="13.0"/>
  <node id="508" x="39.0" y="14.0"/>
  <node id="509" x="39.0" y="15.0"/>
  <node id="510" x="39.0" y="16.0"/>
  <node id="511" x="39.0" y="17.0"/>
  <node id="512" x="39.0" y="18.0"/>
  <node id="513" x="39.0" y="19.0"/>
  <node id="514" x="40.0" y="1.0"/>
  <node id="515" x="40.0" y="4.0"/>
  <node id="516" x="40.0" y="7.0"/>
  <node id="517" x="40.0" y="10.0"/>
  <node id="518" x="40.0" y="13.0"/>
  <node id="519" x="40.0" y="16.0"/>
  <node id="520" x="40.0" y="19.0"/>
  <node id="521" x="41.0" y="1.0"/>
  <node id="522" x="41.0" y="2.0"/>
  <node id="523" x="41.0" y="3.0"/>
  <node id="524" x="41.0" y="4.0"/>
  <node id="525" x="41.0" y="5.0"/>
  <node id="526" x="41.0" y="6.0"/>
  <node id="527" x="41.0" y="7.0"/>
  <node id="528" x="41.0" y="8.0"/>
  <node id="529" x="41.0" y="9.0"/>
  <node id="530" x="41.0" y="10.0"/>
  <node id="531" x="41.0" y="11.0"/>
  <node id="532" x="41.0" y="12.0"/>
  <node id="533" x="41.0" y="13.0"/>
  <node id="534" x="41.0" y="14.0"/>
  <node id="535" x="41.0" y="15.0"/>
  <node id="536" x="41.0" y="16.0"/>
  <node id="537" x="41.0" y="17.0"/>
  <node id="538" x="41.0" y="18.0"/>
  <node id="539" x="41.0" y="19.0"/>
  <node id="540" x="42.0" y="1.0"/>
  <node id="541" x="42.0" y="4.0"/>
  <node id="542" x="42.0" y="7.0"/>
  <node id="543" x="42.0" y="10.0"/>
  <node id="544" x="42.0" y="13.0"/>
  <node id="545" x="42.0" y="16.0"/>
  <node id="546" x="42.0" y="19.0"/>
  <node id="547" x="43.0" y="1.0"/>
  <node id="548" x="43.0" y="2.0"/>
  <node id="549" x="43.0" y="3.0"/>
  <node id="550" x="43.0" y="4.0"/>
  <node id="551" x="43.0" y="5.0"/>
  <node id="552" x="43.0" y="6.0"/>
  <node id="553" x="43.0" y="7.0"/>
  <node id="554" x="43.0" y="8.0"/>
  <node id="555" x="43.0" y="9.0"/>
  <node id="556" x="43.0" y="10.0"/>
  <node id="557" x="43.0" y="11.0"/>
  <node id="558" x="43.0" y="12.0"/>
  <node id="559" x="43.0" y="13.0"/>
  <node id="560" x="43.0" y="14.0"/>
  <node id="561" x="43.0" y="15.0"/>
  <node id="562" x="43.0" y="16.0"/>
  <node id="563" x="43.0" y="17.0"/>
  <node id="564" x="43.0" y="18.0"/>
  <node id="565" x="43.0" y="19.0"/>
  <node id="566" x="44.0" y="1.0"/>
  <node id="567" x="44.0" y="4.0"/>
  <node id="568" x="44.0" y="7.0"/>
  <node id="569" x="44.0" y="10.0"/>
  <node id="570" x="44.0" y="13.0"/>
  <node id="571" x="44.0" y="16.0"/>
  <node id="572" x="44.0" y="19.0"/>
  <node id="573" x="45.0" y="1.0"/>
  <node id="574" x="45.0" y="2.0"/>
  <node id="575" x="45.0" y="3.0"/>
  <node id="576" x="45.0" y="4.0"/>
  <node id="577" x="45.0" y="5.0"/>
  <node id="578" x="45.0" y="6.0"/>
  <node id="579" x="45.0" y="7.0"/>
  <node id="580" x="45.0" y="8.0"/>
  <node id="581" x="45.0" y="9.0"/>
  <node id="582" x="45.0" y="10.0"/>
  <node id="583" x="45.0" y="11.0"/>
  <node id="584" x="45.0" y="12.0"/>
  <node id="585" x="45.0" y="13.0"/>
  <node id="586" x="45.0" y="14.0"/>
  <node id="587" x="45.0" y="15.0"/>
  <node id="588" x="45.0" y="16.0"/>
  <node id="589" x="45.0" y="17.0"/>
  <node id="590" x="45.0" y="18.0"/>
  <node id="591" x="45.0" y="19.0"/>
  <node id="592" x="46.0" y="1.0"/>
  <node id="593" x="46.0" y="4.0"/>
  <node id="594" x="46.0" y="7.0"/>
  <node id="595" x="46.0" y="10.0"/>
  <node id="596" x="46.0" y="13.0"/>
  <node id="597" x="46.0" y="16.0"/>
  <node id="598" x="46.0" y="19.0"/>
  <node id="599" x="47.0" y="1.0"/>
  <node id="600" x="47.0" y="2.0"/>
  <node id="601" x="47.0" y="3.0"/>
  <node id="602" x="47.0" y="4.0"/>
  <node id="603" x="47.0" y="5.0"/>
  <node id="604" x="47.0" y="6.0"/>
  <node id="605" x="47.0" y="7.0"/>
  <node id="606" x="47.0" y="8.0"/>
  <node id="607" x="47.0" y="9.0"/>
  <node id="608" x="47.0" y="10.0"/>
  <node id="609" x="47.0" y="11.0"/>
  <node id="610" x="47.0" y="12.0"/>
  <node id="611" x="47.0" y="13.0"/>
  <node id="612" x="47.0" y="14.0"/>
  <node id="613" x="47.0" y="15.0"/>
  <node id="614" x="47.0" y="16.0"/>
  <node id="615" x="47.0" y="17.0"/>
  <node id="616" x="47.0" y="18.0"/>
  <node id="617" x="47.0" y="19.0"/>
  <node id="618" x="48.0" y="1.0"/>
  <node id="619" x="48.0" y="4.0"/>
  <node id="620" x="48.0" y="7.0"/>
  <node id="621" x="48.0" y="10.0"/>
  <node id="622" x="48.0" y="13.0"/>
  <node id="623" x="48.0" y="16.0"/>
  <node id="624" x="48.0" y="19.0"/>
  <node id="625" x="49.0" y="1.0"/>
  <node id="626" x="49.0" y="2.0"/>
  <node id="627" x="49.0" y="3.0"/>
  <node id="628" x="49.0" y="4.0"/>
  <node id="629" x="49.0" y="5.0"/>
  <node id="630" x="49.0" y="6.0"/>
  <node id="631" x="49.0" y="7.0"/>
  <node id="632" x="49.0" y="8.0"/>
  <node id="633" x="49.0" y="9.0"/>
  <node id="634" x="49.0" y="10.0"/>
  <node id="635" x="49.0" y="11.0"/>
  <node id="636" x="49.0" y="12.0"/>
  <node id="637" x="49.0" y="13.0"/>
  <node id="638" x="49.0" y="14.0"/>
  <node id="639" x="49.0" y="15.0"/>
  <node id="640" x="49.0" y="16.0"/>
  <node id="641" x="49.0" y="17.0"/>
  <node id="642" x="49.0" y="18.0"/>
  <node id="643" x="49.0" y="19.0"/>
  <node id="644" x="2.0" y="20.0"/>
  <node id="645" x="4.0" y="20.0"/>
  <node id="646" x="6.0" y="20.0"/>
  <node id="647" x="8.0" y="20.0"/>
  <node id="648" x="10.0" y="20.0"/>
  <node id="649" x="12.0" y="20.0"/>
  <node id="650" x="14.0" y="20.0"/>
  <node id="651" x="16.0" y="20.0"/>
  <node id="652" x="18.0" y="20.0"/>
  <node id="653" x="20.0" y="20.0"/>
  <node id="654" x="22.0" y="20.0"/>
  <node id="655" x="24.0" y="20.0"/>
  <node id="656" x="26.0" y="20.0"/>
  <node id="657" x="28.0" y="20.0"/>
  <node id="658" x="30.0" y="20.0"/>
  <node id="659" x="32.0" y="20.0"/>
  <node id="660" x="34.0" y="20.0"/>
  <node id="661" x="36.0" y="20.0"/>
  <node id="662" x="38.0" y="20.0"/>
  <node id="663" x="40.0" y="20.0"/>
  <node id="664" x="42.0" y="20.0"/>
  <node id="665" x="44.0" y="20.0"/>
  <node id="666" x="46.0" y="20.0"/>
  <node id="667" x="48.0" y="20.0"/>
  <node id="668" x="3.0" y="0.0"/>
  <node id="669" x="7.0" y="0.0"/>
  <node id="670" x="11.0" y="0.0"/>
  <node id="671" x="15.0" y="0.0"/>
  <node id="672" x="19.0" y="0.0"/>
  <node id="673" x="23.0" y="0.0"/>
  <node id="674" x="27.0" y="0.0"/>
  <node id="675" x="31.0" y="0.0"/>
  <node id="676" x="35.0" y="0.0"/>
  <node id="677" x="39.0" y="0.0"/>
  <node id="678" x="43.0" y="0.0"/>
  <node id="679" x="47.0" y="0.0"/>
  <node id="680" x="0.0" y="5.0"/>
  <node id="681" x="50.0" y="5.0"/>
  <node id="682" x="0.0" y="8.0"/>
  <node id="683" x="50.0" y="8.0"/>
  <node id="684" x="0.0" y="11.0"/>
  <node id="685" x="50.0" y="11.0"/>
  <node id="686" x="0.0" y="14.0"/>
  <node id="687" x="50.0" y="14.0"/>
  <link from="1" to="2"/>
  <link from="1" to="20"/>
  <link from="2" to="3"/>
  <link from="3" to="4"/>
  <link from="4" to="5"/>
  <link from="4" to="21"/>
  <link from="5" to="6"/>
  <link from="6" to="7"/>
  <link from="7" to="8"/>
  <link from="7" to="22"/>
  <link from="8" to="9"/>
  <link from="9" to="10"/>
  <link from="10" to="11"/>
  <link from="10" to="23"/>
  <link from="11" to="12"/>
  <link from="12" to="13"/>
  <link from="13" to="14"/>
  <link from="13" to="24"/>
  <link from="14" to="15"/>
  <link from="15" to="16"/>
  <link from="16" to="17"/>
  <link from="16" to="25"/>
  <link from="17" to="18"/>
  <link from="18" to="19"/>
  <link from="19" to="26"/>
  <link from="20" to="27"/>
  <link from="21" to="30"/>
  <link from="22" to="33"/>
  <link from="23" to="36"/>
  <link from="24" to="39"/>
  <link from="25" to="42"/>
  <link from="26" to="45"/>
  <link from="26" to="644"/>
  <link from="27" to="28"/>
  <link from="27" to="46"/>
  <link from="28" to="29"/>
  <link from="29" to="30"/>
  <link from="30" to="31"/>
  <link from="30" to="47"/>
  <link from="31" to="32"/>
  <link from="32" to="33"/>
  <link from="33" to="34"/>
  <link from="33" to="48"/>
  <link from="34" to="35"/>
  <link from="35" to="36"/>
  <link from="36" to="37"/>
  <link from="36" to="49"/>
  <link from="37" to="38"/>
  <link from="38" to="39"/>
  <link from="39" to="40"/>
  <link from="39" to="50"/>
  <link from="40" to="41"/>
  <link from="41" to="42"/>
  <link from="42" to="43"/>
  <link from="42" to="51"/>
  <link from="43" to="44"/>
  <link from="44" to="45"/>
  <link from="45" to="52"/>
  <link from="46" to="53"/>
  <link from="47" to="56"/>
  <link from="48" to="59"/>
  <link from="49" to="62"/>
  <link from="50" to="65"/>
  <link from="51" to="68"/>
  <link from="52" to="71"/>
  <link from="52" to="645"/>
  <link from="53" to="54"/>
  <link from="53" to="72"/>
  <link from="54" to="55"/>
  <link from="55" to="56"/>
  <link from="56" to="57"/>
  <link from="56" to="73"/>
  <link from="57" to="58"/>
  <link from="58" to="59"/>
  <link from="59" to="60"/>
  <link from="59" to="74"/>
  <link from="60" to="61"/>
  <link from="61" to="62"/>
  <link from="62" to="63"/>
  <link from="62" to="75"/>
  <link from="63" to="64"/>
  <link from="64" to="65"/>
  <link from="65" to="66"/>
  <link from="65" to="76"/>
  <link from="66" to="67"/>
  <link from="67" to="68"/>
  <link from="68" to="69"/>
  <link from="68" to="77"/>
  <link from="69" to="70"/>
  <link from="70" to="71"/>
  <link from="71" to="78"/>
  <link from="72" to="79"/>
  <link from="73" to="82"/>
  <link from="74" to="85"/>
  <link from="75" to="88"/>
  <link from="76" to="91"/>
  <link from="77" to="94"/>
  <link from="78" to="97"/>
  <link from="78" to="646"/>
  <link from="79" to="80"/>
  <link from="79" to="98"/>
  <link from="80" to="81"/>
  <link from="81" to="82"/>
  <link from="82" to="83"/>
  <link from="82" to="99"/>
  <link from="83" to="84"/>
  <link from="84" to="85"/>
  <link from="85" to="86"/>
  <link from="85" to="100"/>
  <link from="86" to="87"/>
  <link from="87" to="88"/>
  <link from="88" to="89"/>
  <link from="88" to="101"/>
  <link from="89" to="90"/>
  <link from="90" to="91"/>
  <link from="91" to="92"/>
  <link from="91" to="102"/>
  <link from="92" to="93"/>
  <link from="93" to="94"/>
  <link from="94" to="95"/>
  <link from="94" to="103"/>
  <link from="95" to="96"/>
  <link from="96" to="97"/>
  <link from="97" to="104"/>
  <link from="98" to="105"/>
  <link from="99" to="108"/>
  <link from="100" to="111"/>
  <link from="101" to="114"/>
  <link from="102" to="117"/>
  <link from="103" to="120"/>
  <link from="104" to="123"/>
  <link from="104" to="647"/>
  <link from="105" to="106"/>
  <link from="105" to="124"/>
  <link from="106" to="107"/>
  <link from="107" to="108"/>
  <link from="108" to="109"/>
  <link from="108" to="125"/>
  <link from="109" to="110"/>
  <link from="110" to="111"/>
  <link from="111" to="112"/>
  <link from="111" to="126"/>
  <link from="112" to="113"/>
  <link from="113" to="114"/>
  <link from="114" to="115"/>
  <link from="114" to="127"/>
  <link from="115" to="116"/>
  <link from="116" to="117"/>
  <link from="117" to="118"/>
  <link from="117" to="128"/>
  <link from="118" to="119"/>
  <link from="119" to="120"/>
  <link from="120" to="121"/>
  <link from="120" to="129"/>
  <link from="121" to="122"/>
  <link from="122" to="123"/>
  <link from="123" to="130"/>
  <link from="124" to="131"/>
  <link from="125" to="134"/>
  <link from="126" to="137"/>
  <link from="127" to="140"/>
  <link from="128" to="143"/>
  <link from="129" to="146"/>
  <link from="130" to="149"/>
  <link from="130" to="648"/>
  <link from="131" to="132"/>
  <link from="131" to="150"/>
  <link from="132" to="133"/>
  <link from="133" to="134"/>
  <link from="134" to="135"/>
  <link from="134" to="151"/>
  <link from="135" to="136"/>
  <link from="136" to="137"/>
  <link from="137" to="138"/>
  <link from="137" to="152"/>
  <link from="138" to="139"/>
  <link from="139" to="140"/>
  <link from="140" to="141"/>
  <link from="140" to="153"/>
  <link from="141" to="142"/>
  <link from="142" to="143"/>
  <link from="143" to="144"/>
  <link from="143" to="154"/>
  <link from="144" to="145"/>
  <link from="145" to="146"/>
  <link from="146" to="147"/>
  <link from="146" to="155"/>
  <link from="147" to="148"/>
  <link from="148" to="149"/>
  <link from="149" to="156"/>
  <link from="150" to="157"/>
  <link from="151" to="160"/>
  <link from="152" to="163"/>
  <link from="153" to="166"/>
  <link from="154" to="169"/>
  <link from="155" to="172"/>
  <link from="156" to="175"/>
  <link from="156" to="649"/>
  <link from="157" to="158"/>
  <link from="157" to="176"/>
  <link from="158" to="159"/>
  <link from="159" to="160"/>
  <link from="160" to="161"/>
  <link from="160" to="177"/>
  <link from="161" to="162"/>
  <link from="162" to="163"/>
  <link from="163" to="164"/>
  <link from="163" to="178"/>
  <link from="164" to="165"/>
  <link from="165" to="166"/>
  <link from="166" to="167"/>
  <link from="166" to="179"/>
  <link from="167" to="168"/>
  <link from="168" to="169"/>
  <link from="169" to="170"/>
  <link from="169" to="180"/>
  <link from="170" to="171"/>
  <link from="171" to="172"/>
  <link from="172" to="173"/>
  <link from="172" to="181"/>
  <link from="173" to="174"/>
  <link from="174" to="175"/>
  <link from="175" to="182"/>
  <link from="176" to="183"/>
  <link from="177" to="186"/>
  <link from="178" to="189"/>
  <link from="179" to="192"/>
  <link from="180" to="195"/>
  <link from="181" to="198"/>
  <link from="182" to="201"/>
  <link from="182" to="650"/>
  <link from="183" to="184"/>
  <link from="183" to="202"/>
  <link from="184" to="185"/>
  <link from="185" to="186"/>
  <link from="186" to="187"/>
  <link from="186" to="203"/>
  <link from="187" to="188"/>
  <link from="188" to="189"/>
  <link from="189" to="190"/>
  <link from="189" to="204"/>
  <link from="190" to="191"/>
  <link from="191" to="192"/>
  <link from="192" to="193"/>
  <link from="192" to="205"/>
  <link from="193" to="194"/>
  <link from="194" to="195"/>
  <link from="195" to="196"/>
  <link from="195" to="206"/>
  <link from="196" to="197"/>
  <link from="197" to="198"/>
  <link from="198" to="199"/>
  <link from="198" to="207"/>
  <link from="199" to="200"/>
  <link from="200" to="201"/>
  <link from="201" to="208"/>
  <link from="202" to="209"/>
  <link from="203" to="212"/>
  <link from="204" to="215"/>
  <link from="205" to="218"/>
  <link from="206" to="221"/>
  <link from="207" to="224"/>
  <link from="208" to="227"/>
  <link from="208" to="651"/>
  <link from="209" to="210"/>
  <link from="209" to="228"/>
  <link from="210" to="211"/>
  <link from="211" to="212"/>
  <link from="212" to="213"/>
  <link from="212" to="229"/>
  <link from="213" to="214"/>
  <link from="214" to="215"/>
  <link from="215" to="216"/>
  <link from="215" to="230"/>
  <link from="216" to="217"/>
  <link from="217" to="218"/>
  <link from="218" to="219"/>
  <link from="218" to="231"/>
  <link from="219" to="220"/>
  <link from="220" to="221"/>
  <link from="221" to="222"/>
  <link from="221" to="232"/>
  <link from="222" to="223"/>
  <link from="223" to="224"/>
  <link from="224" to="225"/>
  <link from="224" to="233"/>
  <link from="225" to="226"/>
  <link from="226" to="227"/>
  <link from="227" to="234"/>
  <link from="228" to="235"/>
  <link from="229" to="238"/>
  <link from="230" to="241"/>
  <link from="231" to="244"/>
  <link from="232" to="247"/>
  <link from="233" to="250"/>
  <link from="234" to="253"/>
  <link from="234" to="652"/>
  <link from="235" to="236"/>
  <link from="235" to="254"/>
  <link from="236" to="237"/>
  <link from="237" to="238"/>
  <link from="238" to="239"/>
  <link from="238" to="255"/>
  <link from="239" to="240"/>
  <link from="240" to="241"/>
  <link from="241" to="242"/>
  <link from="241" to="256"/>
  <link from="242" to="243"/>
  <link from="243" to="244"/>
  <link from="244" to="245"/>
  <link from="244" to="257"/>
  <link from="245" to="246"/>
  <link from="246" to="247"/>
  <link from="247" to="248"/>
  <link from="247" to="258"/>
  <link from="248" to="249"/>
  <link from="249" to="250"/>
  <link from="250" to="251"/>
  <link from="250" to="259"/>
  <link from="251" to="252"/>
  <link from="252" to="253"/>
  <link from="253" to="260"/>
  <link from="254" to="261"/>
  <link from="255" to="264"/>
  <link from="256" to="267"/>
  <link from="257" to="270"/>
  <link from="258" to="273"/>
  <link from="259" to="276"/>
  <link from="260" to="279"/>
  <link from="260" to="653"/>
  <link from="261" to="262"/>
  <link from="261" to="280"/>
  <link from="262" to="263"/>
  <link from="263" to="264"/>
  <link from="264" to="265"/>
  <link from="264" to="281"/>
  <link from="265" to="266"/>
  <link from="266" to="267"/>
  <link from="267" to="268"/>
  <link from="267" to="282"/>
  <link from="268" to="269"/>
  <link from="269" to="270"/>
  <link from="270" to="271"/>
  <link from="270" to="283"/>
  <link from="271" to="272"/>
  <link from="272" to="273"/>
  <link from="273" to="274"/>
  <link from="273" to="284"/>
  <link from="274" to="275"/>
  <link from="275" to="276"/>
  <link from="276" to="277"/>
  <link from="276" to="285"/>
  <link from="277" to="278"/>
  <link from="278" to="279"/>
  <link from="279" to="286"/>
  <link from="280" to="287"/>
  <link from="281" to="290"/>
  <link from="282" to="293"/>
  <link from="283" to="296"/>
  <link from="284" to="299"/>
  <link from="285" to="302"/>
  <link from="286" to="305"/>
  <link from="286" to="654"/>
  <link from="287" to="288"/>
  <link from="287" to="306"/>
  <link from="288" to="289"/>
  <link from="289" to="290"/>
  <link from="290" to="291"/>
  <link from="290" to="307"/>
  <link from="291" to="292"/>
  <link from="292" to="293"/>
  <link from="293" to="294"/>
  <link from="293" to="308"/>
  <link from="294" to="295"/>
  <link from="295" to="296"/>
  <link from="296" to="297"/>
  <link from="296" to="309"/>
  <link from="297" to="298"/>
  <link from="298" to="299"/>
  <link from="299" to="300"/>
  <link from="299" to="310"/>
  <link from="300" to="301"/>
  <link from="301" to="302"/>
  <link from="302" to="303"/>
  <link from="302" to="311"/>
  <link from="303" to="304"/>
  <link from="304" to="305"/>
  <link from="305" to="312"/>
  <link from="306" to="313"/>
  <link from="307" to="316"/>
  <link from="308" to="319"/>
  <link from="309" to="322"/>
  <link from="310" to="325"/>
  <link from="311" to="328"/>
  <link from="312" to="331"/>
  <link from="312" to="655"/>
  <link from="313" to="314"/>
  <link from="313" to="332"/>
  <link from="314" to="315"/>
  <link from="315" to="316"/>
  <link from="316" to="317"/>
  <link from="316" to="333"/>
  <link from="317" to="318"/>
  <link from="318" to="319"/>
  <link from="319" to="320"/>
  <link from="319" to="334"/>
  <link from="320" to="321"/>
  <link from="321" to="322"/>
  <link from="322" to="323"/>
  <link from="322" to="335"/>
  <link from="323" to="324"/>
  <link from="324" to="325"/>
  <link from="325" to="326"/>
  <link from="325" to="336"/>
  <link from="326" to="327"/>
  <link from="327" to="328"/>
  <link from="328" to="329"/>
  <link from="328" to="337"/>
  <link from="329" to="330"/>
  <link from="330" to="331"/>
  <link from="331" to="338"/>
  <link from="332" to="339"/>
  <link from="333" to="342"/>
  <link from="334" to="345"/>
  <link from="335" to="348"/>
  <link from="336" to="351"/>
  <link from="337" to="354"/>
  <link from="338" to="357"/>
  <link from="338" to="656"/>
  <link from="339" to="340"/>
  <link from="339" to="358"/>
  <link from="340" to="341"/>
  <link from="341" to="342"/>
  <link from="342" to="343"/>
  <link from="342" to="359"/>
  <link from="343" to="344"/>
  <link from="344" to="345"/>
  <link from="345" to="346"/>
  <link from="345" to="360"/>
  <link from="346" to="347"/>
  <link from="347" to="348"/>
  <link from="348" to="349"/>
  <link from="348" to="361"/>
  <link from="349" to="350"/>
  <link from="350" to="351"/>
  <link from="351" to="352"/>
  <link from="351" to="362"/>
  <link from="352" to="353"/>
  <link from="353" to="354"/>
  <link from="354" to="355"/>
  <link from="354" to="363"/>
  <link from="355" to="356"/>
  <link from="356" to="357"/>
  <link from="357" to="364"/>
  <link from="358" to="365"/>
  <link from="359" to="368"/>
  <link from="360" to="371"/>
  <link from="361" to="374"/>
  <link from="362" to="377"/>
  <link from="363" to="380"/>
  <link from="364" to="383"/>
  <link from="364" to="657"/>
  <link from="365" to="366"/>
  <link from="365" to="384"/>
  <link from="366" to="367"/>
  <link from="367" to="368"/>
  <link from="368" to="369"/>
  <link from="368" to="385"/>
  <link from="369" to="370"/>
  <link from="370" to="371"/>
  <link from="371" to="372"/>
  <link from="371" to="386"/>
  <link from="372" to="373"/>
  <link from="373" to="374"/>
  <link from="374" to="375"/>
  <link from="374" to="387"/>
  <link from="375" to="376"/>
  <link from="376" to="377"/>
  <link from="377" to="378"/>
  <link from="377" to="388"/>
  <link from="378" to="379"/>
  <link from="379" to="380"/>
  <link from="380" to="381"/>
  <link from="380" to="389"/>
  <link from="381" to="382"/>
  <link from="382" to="383"/>
  <link from="383" to="390"/>
  <link from="384" to="391"/>
  <link from="385" to="394"/>
  <link from="386" to="397"/>
  <link from="387" to="400"/>
  <link from="388" to="403"/>
  <link from="389" to="406"/>
  <link from="390" to="409"/>
  <link from="390" to="658"/>
  <link from="391" to="392"/>
  <link from="391" to="410"/>
  <link from="392" to="393"/>
  <link from="393" to="394"/>
  <link from="394" to="395"/>
  <link from="394" to="411"/>
  <link from="395" to="396"/>
  <link from="396" to="397"/>
  <link from="397" to="398"/>
  <link from="397" to="412"/>
  <link from="398" to="399"/>
  <link from="399" to="400"/>
  <link from="400" to="401"/>
  <link from="400" to="413"/>
  <link from="401" to="402"/>
  <link from="402" to="403"/>
  <link from="403" to="404"/>
  <link from="403" to="414"/>
  <link from="404" to="405"/>
  <link from="405" to="406"/>
  <link from="406" to="407"/>
  <link from="406" to="415"/>
  <link from="407" to="408"/>
  <link from="408" to="409"/>
  <link from="409" to="416"/>
  <link from="410" to="417"/>
  <link from="411" to="420"/>
  <link from="412" to="423"/>
  <link from="413" to="426"/>
  <link from="414" to="429"/>
  <link from="415" to="432"/>
  <link from="416" to="435"/>
  <link from="416" to="659"/>
  <link from="417" to="418"/>
  <link from="417" to="436"/>
  <link from="418" to="419"/>
  <link from="419" to="420"/>
  <link from="420" to="421"/>
  <link from="420" to="437"/>
  <link from="421" to="422"/>
  <link from="422" to="423"/>
  <link from="423" to="424"/>
  <link from="423" to="438"/>
  <link from="424" to="425"/>
  <link from="425" to="426"/>
  <link from="426" to="427"/>
  <link from="426" to="439"/>
  <link from="427" to="428"/>
  <link from="428" to="429"/>
  <link from="429" to="430"/>
  <link from="429" to="440"/>
  <link from="430" to="431"/>
  <link from="431" to="432"/>
  <link from="432" to="433"/>
  <link from="432" to="441"/>
  <link from="433" to="434"/>
  <link from="434" to="435"/>
  <link from="435" to="442"/>
  <link from="436" to="443"/>
  <link from="437" to="446"/>
  <link from="438" to="449"/>
  <link from="439" to="452"/>
  <link from="440" to="455"/>
  <link from="441" to="458"/>
  <link from="442" to="461"/>
  <link from="442" to="660"/>
  <link from="443" to="444"/>
  <link from="443" to="462"/>
  <link from="444" to="445"/>
  <link from="445" to="446"/>
  <link from="446" to="447"/>
  <link from="446" to="463"/>
  <link from="447" to="448"/>
  <link from="448" to="449"/>
  <link from="449" to="450"/>
  <link from="449" to="464"/>
  <link from="450" to="451"/>
  <link from="451" to="452"/>
  <link from="452" to="453"/>
  <link from="452" to="465"/>
  <link from="453" to="454"/>
  <link from="454" to="455"/>
  <link from="455" to="456"/>
  <link from="455" to="466"/>
  <link from="456" to="457"/>
  <link from="457" to="458"/>
  <link from="458" to="459"/>
  <link from="458" to="467"/>
  <link from="459" to="460"/>
  <link from="460" to="461"/>
  <link from="461" to="468"/>
  <link from="462" to="469"/>
  <link from="463" to="472"/>
  <link from="464" to="475"/>
  <link from="465" to="478"/>
  <link from="466" to="481"/>
  <link from="467" to="484"/>
  <link from="468" to="487"/>
  <link from="468" to="661"/>
  <link from="469" to="470"/>
  <link from="469" to="488"/>
  <link from="470" to="471"/>
  <link from="471" to="472"/>
  <link from="472" to="473"/>
  <link from="472" to="489"/>
  <link from="473" to="474"/>
  <link from="474" to="475"/>
  <link from="475" to="476"/>
  <link from="475" to="490"/>
  <link from="476" to="477"/>
  <link from="477" to="478"/>
  <link from="478" to="479"/>
  <link from="478" to="491"/>
  <link from="479" to="480"/>
  <link from="480" to="481"/>
  <link from="481" to="482"/>
  <link from="481" to="492"/>
  <link from="482" to="483"/>
  <link from="483" to="484"/>
  <link from="484" to="485"/>
  <link from="484" to="493"/>
  <link from="485" to="486"/>
  <link from="486" to="487"/>
  <link from="487" to="494"/>
  <link from="488" to="495"/>
  <link from="489" to="498"/>
  <link from="490" to="501"/>
  <link from="491" to="504"/>
  <link from="492" to="507"/>
  <link from="493" to="510"/>
  <link from="494" to="513"/>
  <link from="494" to="662"/>
  <link from="495" to="496"/>
  <link from="495" to="514"/>
  <link from="496" to="497"/>
  <link from="497" to="498"/>
  <link from="498" to="499"/>
  <link from="498" to="515"/>
  <link from="499" to="500"/>
  <link from="500" to="501"/>
  <link from="501" to="502"/>
  <link from="501" to="516"/>
  <link from="502" to="503"/>
  <link from="503" to="504"/>
  <link from="504" to="505"/>
  <link from="504" to="517"/>
  <link from="505" to="506"/>
  <link from="506" to="507"/>
  <link from="507" to="508"/>
  <link from="507" to="518"/>
  <link from="508" to="509"/>
  <link from="509" to="510"/>
  <link from="510" to="511"/>
  <link from="510" to="519"/>
  <link from="511" to="512"/>
  <link from="512" to="513"/>
  <link from="513" to="520"/>
  <link from="514" to="521"/>
  <link from="515" to="524"/>
  <link from="516" to="527"/>
  <link from="517" to="530"/>
  <link from="518" to="533"/>
  <link from="519" to="536"/>
  <link from="520" to="539"/>
  <link from="520" to="663"/>
  <link from="521" to="522"/>
  <link from="521" to="540"/>
  <link from="522" to="523"/>
  <link from="523" to="524"/>
  <link from="524" to="525"/>
  <link from="524" to="541"/>
  <link from="525" to="526"/>
  <link from="526" to="527"/>
  <link from="527" to="528"/>
  <link from="527" to="542"/>
  <link from="528" to="529"/>
  <link from="529" to="530"/>
  <link from="530" to="531"/>
  <link from="530" to="543"/>
  <link from="531" to="532"/>
  <link from="532" to="533"/>
  <link from="533" to="534"/>
  <link from="533" to="544"/>
  <link from="534" to="535"/>
  <link from="535" to="536"/>
  <link from="536" to="537"/>
  <link from="536" to="545"/>
  <link from="537" to="538"/>
  <link from="538" to="539"/>
  <link from="539" to="546"/>
  <link from="540" to="547"/>
  <link from="541" to="550"/>
  <link from="542" to="553"/>
  <link from="543" to="556"/>
  <link from="544" to="559"/>
  <link from="545" to="562"/>
  <link from="546" to="565"/>
  <link from="546" to="664"/>
  <link from="547" to="548"/>
  <link from="547" to="566"/>
  <link from="548" to="549"/>
  <link from="549" to="550"/>
  <link from="550" to="551"/>
  <link from="550" to="567"/>
  <link from="551" to="552"/>
  <link from="552" to="553"/>
  <link from="553" to="554"/>
  <link from="553" to="568"/>
  <link from="554" to="555"/>
  <link from="555" to="556"/>
  <link from="556" to="557"/>
  <link from="556" to="569"/>
  <link from="557" to="558"/>
  <link from="558" to="559"/>
  <link from="559" to="560"/>
  <link from="559" to="570"/>
  <link from="560" to="561"/>
  <link from="561" to="562"/>
  <link from="562" to="563"/>
  <link from="562" to="571"/>
  <link from="563" to="564"/>
  <link from="564" to="565"/>
  <link from="565" to="572"/>
  <link from="566" to="573"/>
  <link from="567" to="576"/>
  <link from="568" to="579"/>
  <link from="569" to="582"/>
  <link from="570" to="585"/>
  <link from="571" to="588"/>
  <link from="572" to="591"/>
  <link from="572" to="665"/>
  <link from="573" to="574"/>
  <link from="573" to="592"/>
  <link from="574" to="575"/>
  <link from="575" to="576"/>
  <link from="576" to="577"/>
  <link from="576" to="593"/>
  <link from="577" to="578"/>
  <link from="578" to="579"/>
  <link from="579" to="580"/>
  <link from="579" to="594"/>
  <link from="580" to="581"/>
  <link from="581" to="582"/>
  <link from="582" to="583"/>
  <link from="582" to="595"/>
  <link from="583" to="584"/>
  <link from="584" to="585"/>
  <link from="585" to="586"/>
  <link from="585" to="596"/>
  <link from="586" to="587"/>
  <link from="587" to="588"/>
  <link from="588" to="589"/>
  <link from="588" to="597"/>
  <link from="589" to="590"/>
  <link from="590" to="591"/>
  <link from="591" to="598"/>
  <link from="592" to="599"/>
  <link from="593" to="602"/>
  <link from="594" to="605"/>
  <link from="595" to="608"/>
  <link from="596" to="611"/>
  <link from="597" to="614"/>
  <link from="598" to="617"/>
  <link from="598" to="666"/>
  <link from="599" to="600"/>
  <link from="599" to="618"/>
  <link from="600" to="601"/>
  <link from="601" to="602"/>
  <link from="602" to="603"/>
  <link from="602" to="619"/>
  <link from="603" to="604"/>
  <link from="604" to="605"/>
  <link from="605" to="606"/>
  <link from="605" to="620"/>
  <link from="606" to="607"/>
  <link from="607" to="608"/>
  <link from="608" to="609"/>
  <link from="608" to="621"/>
  <link from="609" to="610"/>
  <link from="610" to="611"/>
  <link from="611" to="612"/>
  <link from="611" to="622"/>
  <link from="612" to="613"/>
  <link from="613" to="614"/>
  <link from="614" to="615"/>
  <link from="614" to="623"/>
  <link from="615" to="616"/>
  <link from="616" to="617"/>
  <link from="617" to="624"/>
  <link from="618" to="625"/>
  <link from="619" to="628"/>
  <link from="620" to="631"/>
  <link from="621" to="634"/>
  <link from="622" to="637"/>
  <link from="623" to="640"/>
  <link from="624" to="643"/>
  <link from="624" to="667"/>
  <link from="625" to="626"/>
  <link from="626" to="627"/>
  <link from="627" to="628"/>
  <link from="628" to="629"/>
  <link from="629" to="630"/>
  <link from="629" to="681"/>
  <link from="630" to="631"/>
  <link from="631" to="632"/>
  <link from="632" to="633"/>
  <link from="632" to="683"/>
  <link from="633" to="634"/>
  <link from="634" to="635"/>
  <link from="635" to="636"/>
  <link from="635" to="685"/>
  <link from="636" to="637"/>
  <link from="637" to="638"/>
  <link from="638" to="639"/>
  <link from="638" to="687"/>
  <link from="639" to="640"/>
  <link from="640" to="641"/>
  <link from="641" to="642"/>
  <link from="642" to="643"/>
  <link from="668" to="27"/>
  <link from="669" to="79"/>
  <link from="670" to="131"/>
  <link from="671" to="183"/>
  <link from="672" to="235"/>
  <link from="673" to="287"/>
  <link from="674" to="339"/>
  <link from="675" to="391"/>
  <link from="676" to="443"/>
  <link from="677" to="495"/>
  <link from="678" to="547"/>
  <link from="679" to="599"/>
  <link from="680" to="5"/>
  <link from="682" to="8"/>
  <link from="684" to="11"/>
  <link from="686" to="14"/>
  <station id="1" node="644"/>
  <station id="2" node="645"/>
  <station id="3" node="646"/>
  <station id="4" node="647"/>
  <station id="5" node="648"/>
  <station id="6" node="649"/>
  <station id="7" node="650"/>
  <station id="8" node="651"/>
  <station id="9" node="652"/>
  <station id="10" node="653"/>
  <station id="11" node="654"/>
  <station id="12" node="655"/>
  <station id="13" node="656"/>
  <station id="14" node="657"/>
  <station id="15" node="658"/>
  <station id="16" node="659"/>
  <station id="17" node="660"/>
  <station id="18" node="661"/>
  <station id="19" node="662"/>
  <station id="20" node="663"/>
  <station id="21" node="664"/>
  <station id="22" node="665"/>
  <station id="23" node="666"/>
  <station id="24" node="667"/>
  <station id="25" node="668"/>
  <station id="26" node="669"/>
  <station id="27" node="670"/>
  <station id="28" node="671"/>
  <station id="29" node="672"/>
  <station id="30" node="673"/>
  <station id="31" node="674"/>
  <station id="32" node="675"/>
  <station id="33" node="676"/>
  <station id="34" node="677"/>
  <station id="35" node="678"/>
  <station id="36" node="679"/>
  <station id="37" node="680"/>
  <station id="38" node="681"/>
  <station id="39" node="682"/>
  <station id="40" node="683"/>
  <station id="41" node="684"/>
  <station id="42" node="685"/>
  <station id="43" node="686"/>
  <station id="44" node="687"/>
</map>
