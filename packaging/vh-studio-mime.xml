<?xml version="1.0" encoding="UTF-8"?>
<!-- The studio's project files for the freedesktop shared MIME database: install it with
     `xdg-mime install packaging/vh-studio-mime.xml` (or copy it to
     ~/.local/share/mime/packages/ and run update-mime-database ~/.local/share/mime), so that
     file managers open .eml projects with vh-studio.desktop. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-eml-project">
    <comment>EML virtual-human animation project</comment>
    <sub-class-of type="application/xml"/>
    <generic-icon name="studio"/>
    <glob pattern="*.eml" weight="60"/>
    <root-XML namespaceURI="" localName="eml"/>
    <magic priority="60">
      <match type="string" value="&lt;eml" offset="0:256"/>
    </magic>
  </mime-type>
</mime-info>
