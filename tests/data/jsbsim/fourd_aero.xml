<?xml version="1.0"?>
<aerodynamics>
  <axis name="LIFT">
    <function name="aero/coefficient/CLalpha">
      <sum>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <property>aero/alpha-rad</property> <value>5.5</value>
        </product>
        <product>
          <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <value>0.25</value>
        </product>
      </sum>
    </function>
  </axis>
  <axis name="PITCH">
    <function name="aero/coefficient/Cmq">
      <product>
        <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
        <property>metrics/cbarw-ft</property> <property>aero/ci2vel</property>
        <property>velocities/q-aero-rad_sec</property> <value>-12.0</value>
      </product>
    </function>
    <function name="aero/coefficient/Cm3">
      <product>
        <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
        <property>metrics/cbarw-ft</property>
        <table>
          <independentVar lookup="row">aero/alpha-deg</independentVar>
          <independentVar lookup="column">velocities/mach</independentVar>
          <independentVar lookup="table">aero/beta-rad</independentVar>
<independentVar lookup="axis4">aero/alpha-rad</independentVar>
          <tableData breakPoint="-0.1">
                  0.2   0.8
            -10   1.0   2.0
             10   3.0   4.0
          </tableData>
          <tableData breakPoint="0.1">
                  0.2   0.8
            -10   5.0   6.0
             10   7.0   8.0
          </tableData>
        </table>
      </product>
    </function>
  </axis>
</aerodynamics>
