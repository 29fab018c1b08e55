<?xml version="1.0"?>
<!-- Reproducer (issue 17): three joints that close a cycle a -> b -> c -> a beside a
     proper root link with its child d (so every link has one
     parent and there is one root). urdfdom leaked memory parsing it (LeakSanitizer); the
     loader must report the cycle before urdfdom reads the tree. -->
<robot name="cyclic">
  <link name="root"/>
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <link name="d"/>
  <joint name="j_root" type="fixed">
    <parent link="root"/>
    <child link="d"/>
  </joint>
  <joint name="j_ab" type="continuous">
    <parent link="a"/>
    <child link="b"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="j_bc" type="continuous">
    <parent link="b"/>
    <child link="c"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="j_ca" type="continuous">
    <parent link="c"/>
    <child link="a"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
