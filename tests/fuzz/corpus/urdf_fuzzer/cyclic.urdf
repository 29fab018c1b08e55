<robot name="cycle">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="ab" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="bc" type="continuous"><parent link="b"/><child link="c"/><limit velocity="1" effort="1"/></joint>
  <joint name="ca" type="prismatic"><parent link="c"/><child link="a"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" velocity="1" effort="1"/></joint>
</robot>
