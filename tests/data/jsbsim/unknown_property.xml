<?xml version="1.0"?>
<fdm_config name="tiny" version="2.0" release="ALPHA">
  <metrics>
    <wingarea unit="FT2"> 200.0 </wingarea>
    <wingspan unit="FT"> 30.0 </wingspan>
    <chord unit="FT"> 7.0 </chord>
    <location name="AERORP" unit="IN"> <x> 110 </x> <y> 0 </y> <z> 2 </z> </location>
  </metrics>
  <mass_balance>
    <ixx unit="SLUG*FT2"> 1000 </ixx> <iyy unit="SLUG*FT2"> 3000 </iyy> <izz unit="SLUG*FT2"> 3500 </izz>
    <emptywt unit="LBS"> 6000 </emptywt>
    <location name="CG" unit="IN"> <x> 100 </x> <y> 0 </y> <z> 0 </z> </location>
  </mass_balance>
  <aerodynamics file="unknown_aero"/>
</fdm_config>
