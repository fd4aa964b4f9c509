<robot name="one">
  <link name="base"/> <link name="arm"/>
  <joint name="j" type="continuous"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 1"/><axis xyz="0 0 2"/></joint>
</robot>
