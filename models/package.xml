<?xml version="1.0"?>
<!-- Lets Drake's PackageMap resolve package://groundplan/... to this folder:
     PackageMap().AddPackageXml(<this file>) or PopulateFromFolder(models/). -->
<package format="2">
  <name>groundplan</name>
  <version>0.1.0</version>
  <description>Robot and scene model files for groundplan.</description>
  <maintainer email="groundplan@example.invalid">groundplan</maintainer>
  <license>TBD</license>
</package>
