<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.vhstudio.Studio</id>
  <metadata_license>CC0-1.0</metadata_license>
  <name>VH Studio</name>
  <summary>Author virtual-human animation from text</summary>
  <description>
    <p>
      A desktop studio for H-Anim virtual humans. Type a sentence such as "John waved while he
      walked to the door" and get a multi-track timeline: per character one track per body
      animation channel and per modality (speech with lip-sync visemes, facial expression,
      gesture), plus the scene's camera, lights and music chosen by an environment director.
    </p>
    <p>Features:</p>
    <ul>
      <li>Natural language to timeline, with temporal connectives as Allen relations</li>
      <li>Projects saved as EML, the Expression Markup Language</li>
      <li>A registration table that merges motions on the body's channels</li>
      <li>Speech synthesis with lip-sync, six facial expressions and gestures</li>
      <li>An off-screen 3D preview, and VRML97, X3D, BML and MOHO exports</li>
    </ul>
  </description>
  <launchable type="desktop-id">vh-studio.desktop</launchable>
  <icon type="stock">studio</icon>
  <categories>
    <category>Graphics</category>
    <category>3DGraphics</category>
    <category>Education</category>
  </categories>
  <provides>
    <binary>studio</binary>
    <mediatype>application/x-eml-project</mediatype>
  </provides>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2024-12-14"/>
  </releases>
</component>
