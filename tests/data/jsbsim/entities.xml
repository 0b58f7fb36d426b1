<?xml version="1.0"?>
<!DOCTYPE system [
  <!ENTITY on  "1">
  <!ENTITY off "0">
]>
<system name="flat entities"><value>&on;</value><value>&off;</value></system>
