<?xml version="1.0"?>
<!DOCTYPE fdm_config [ <!ENTITY ext SYSTEM "file:///etc/passwd"> ]>
<fdm_config name="ext"><metrics>&ext;</metrics></fdm_config>
