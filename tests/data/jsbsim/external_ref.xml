<?xml version="1.0"?>
<fdm_config name="ext">
  <metrics>&ext;</metrics>
</fdm_config>
