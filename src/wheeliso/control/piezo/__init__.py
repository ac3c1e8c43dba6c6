"""The piezo laminate: materials, the laminated beam element, patches, the layers on the
FE platform and the sensor/actuator loops they give (Zhou & Li 2012, Eqs. 9-23)."""
