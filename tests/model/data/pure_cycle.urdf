<?xml version="1.0"?>
<!-- Reproducer (issue 17): two links whose joints make each the parent of the other, so
     no link is the root; the loader must report the cycle before urdfdom reads the tree. -->
<robot name="pure_cycle">
  <link name="a"/>
  <link name="b"/>
  <joint name="j_ab" type="fixed">
    <parent link="a"/>
    <child link="b"/>
  </joint>
  <joint name="j_ba" type="fixed">
    <parent link="b"/>
    <child link="a"/>
  </joint>
</robot>
