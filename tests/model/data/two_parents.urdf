<?xml version="1.0"?>
<!-- Reproducer (issue 17): link "c" is the child of two joints; the loader must report it
     before urdfdom reads the tree. -->
<robot name="two_parents">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="j_ab" type="fixed">
    <parent link="a"/>
    <child link="b"/>
  </joint>
  <joint name="j_ac" type="fixed">
    <parent link="a"/>
    <child link="c"/>
  </joint>
  <joint name="j_bc" type="fixed">
    <parent link="b"/>
    <child link="c"/>
  </joint>
</robot>
