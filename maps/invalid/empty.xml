<!-- expect: :2: the map has no nodes -->
<map name="empty" width_m="1" height_m="1">
</map>
