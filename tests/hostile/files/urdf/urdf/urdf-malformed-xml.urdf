<?xml version="1.0"?>
<robot name="x">
  <link name="base_link">
  <joint name="a"
