<?xml version="1.0" encoding="UTF-8"?>
<!-- shared-mime-info: BVH motion capture, known by its extension in any case and by the
     HIERARCHY keyword that starts every BVH file (after an optional byte order mark). -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-bvh">
    <comment>BVH motion capture</comment>
    <acronym>BVH</acronym>
    <expanded-acronym>Biovision Hierarchy</expanded-acronym>
    <sub-class-of type="text/plain"/>
    <generic-icon name="kinema"/>
    <glob pattern="*.bvh" case-sensitive="false"/>
    <magic priority="60">
      <match type="string" value="HIERARCHY" offset="0:3"/>
    </magic>
  </mime-type>
</mime-info>
