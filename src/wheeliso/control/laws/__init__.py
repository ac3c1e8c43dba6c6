"""Control laws on the sensor/actuator loops: the :class:`~wheeliso.control.laws.law.ControlLaw`
protocol, velocity feedback, output feedback (PPF, LQG, H2), anti-windup, margins, the
closed loop and its exact time responses."""
